// The exact voxel walk against independent references: an exact rational "segment meets closed
// cube" test for grazing segments, a tolerance-bracketed slab test for random segments, and dense
// sampling for the buffer length.
#include "skyplan/search/SegmentTraversal.h"

#include "skyplan/search/GridSearch.h"
#include "skyplan/search/SegmentCost.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <tuple>
#include <vector>

using namespace skyplan;

namespace {

using Key = std::tuple<int, int, int>;

std::set<Key> toSet(const std::vector<CellIndex>& cells) {
  std::set<Key> s;
  for (const auto& c : cells) s.insert({c.i, c.j, c.k});
  return s;
}

VoxelGrid randomGrid(std::mt19937& rng, int n, double p_obstacle, double p_buffer,
                     double resolution = 1.0, Eigen::Vector3d origin = Eigen::Vector3d::Zero()) {
  VoxelGrid g(n, n + 1, n - 1, resolution, origin);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double x = u(rng);
    g.set(i, x < p_obstacle ? Voxel::Obstacle : (x < p_obstacle + p_buffer ? Voxel::Buffer : Voxel::Free));
  }
  return g;
}

/// Exact test for a segment given in doubled grid units (integers): does A + t d, t in [0, 1],
/// meet the closed cube [2c, 2c + 2] on every axis at a common t? Rational interval intersection.
bool meetsCubeExact(const std::int64_t A[3], const std::int64_t B[3], const int c[3]) {
  // Keep t as a fraction num/den with den > 0; start with [0/1, 1/1].
  std::int64_t lo_n = 0, lo_d = 1, hi_n = 1, hi_d = 1;
  for (int ax = 0; ax < 3; ++ax) {
    const std::int64_t d = B[ax] - A[ax];
    const std::int64_t lo = 2 * std::int64_t(c[ax]), hi = lo + 2;
    if (d == 0) {
      if (A[ax] < lo || A[ax] > hi) return false;
      continue;
    }
    std::int64_t n0 = lo - A[ax], n1 = hi - A[ax], den = d;
    if (den < 0) {
      den = -den;
      n0 = -n0;
      n1 = -n1;
      std::swap(n0, n1);
    }
    // interval [n0/den, n1/den]
    if (n0 * lo_d > lo_n * den) {
      lo_n = n0;
      lo_d = den;
    }
    if (n1 * hi_d < hi_n * den) {
      hi_n = n1;
      hi_d = den;
    }
  }
  return lo_n * hi_d <= hi_n * lo_d;
}

/// Slab test of a segment against the closed cube of cell c grown by `grow` grid units
/// (negative: shrunk).
bool meetsCubeSlab(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const CellIndex& c,
                   double grow) {
  double t0 = 0.0, t1 = 1.0;
  const int ci[3] = {c.i, c.j, c.k};
  for (int ax = 0; ax < 3; ++ax) {
    const double lo = ci[ax] - grow, hi = ci[ax] + 1 + grow;
    const double d = b[ax] - a[ax];
    if (std::abs(d) < 1e-300) {
      if (a[ax] < lo || a[ax] > hi) return false;
      continue;
    }
    double ta = (lo - a[ax]) / d, tb = (hi - a[ax]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

std::set<Key> bruteSlab(const VoxelGrid& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        double grow) {
  std::set<Key> s;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        if (meetsCubeSlab(a, b, {i, j, k}, grow)) s.insert({i, j, k});
  return s;
}

}  // namespace

// Grazing segments: endpoints on the half-cell lattice (cell centres, faces, edges, corners),
// so segments run exactly through edges and corners and along faces. Reference: exact rational
// arithmetic. The walk's touch set must be *equal* to it.
TEST(SegmentTraversal, GrazingSegmentsMatchExactClosedCubeTest) {
  std::mt19937 rng(7);
  // Dyadic resolution and origin make world <-> grid conversion exact for these points.
  for (const double res : {1.0, 0.5}) {
    const Eigen::Vector3d origin = res == 1.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(-3.25, 1.5, 0.75);
    VoxelGrid g = randomGrid(rng, 9, 0.2, 0.3, res, origin);
    std::uniform_int_distribution<int> hx(0, 2 * g.nx()), hy(0, 2 * g.ny()), hz(0, 2 * g.nz());
    std::uniform_int_distribution<int> small(-4, 4);
    int grazing_cases = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      std::int64_t A[3] = {hx(rng), hy(rng), hz(rng)};
      std::int64_t B[3];
      if (trial % 2 == 0) {
        // Short moves with small integer steps: many exact edge / corner passes.
        B[0] = std::clamp<std::int64_t>(A[0] + 2 * small(rng), 0, 2 * g.nx());
        B[1] = std::clamp<std::int64_t>(A[1] + 2 * small(rng), 0, 2 * g.ny());
        B[2] = std::clamp<std::int64_t>(A[2] + 2 * small(rng), 0, 2 * g.nz());
      } else {
        B[0] = hx(rng);
        B[1] = hy(rng);
        B[2] = hz(rng);
      }
      const Eigen::Vector3d p = origin + Eigen::Vector3d(A[0], A[1], A[2]) * (0.5 * res);
      const Eigen::Vector3d q = origin + Eigen::Vector3d(B[0], B[1], B[2]) * (0.5 * res);
      std::set<Key> exact;
      bool exact_blocked = false;
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i) {
            const int c[3] = {i, j, k};
            if (meetsCubeExact(A, B, c)) {
              exact.insert({i, j, k});
              if (g.at(i, j, k) == Voxel::Obstacle) exact_blocked = true;
            }
          }
      const std::set<Key> walked = toSet(touchedCells(g, p, q));
      ASSERT_EQ(walked, exact) << "segment " << p.transpose() << " -> " << q.transpose();
      EXPECT_EQ(lineOfSight(g, p, q), !exact_blocked) << p.transpose() << " -> " << q.transpose();
      // Count segments that touch a cell no interior sample lies in (a graze).
      std::set<Key> sampled;
      for (int s = 1; s < 200; ++s) {
        const CellIndex c = g.worldToCell(p + (q - p) * (s / 200.0));
        sampled.insert({c.i, c.j, c.k});
      }
      for (const Key& c : exact)
        if (!sampled.count(c)) {
          ++grazing_cases;
          break;
        }
    }
    EXPECT_GT(grazing_cases, 100);  // the sample really exercises grazes
  }
}

// Random (non-lattice) segments: the walk must contain every cell the segment meets with a
// margin of 1e-7 cells and nothing farther than 1e-7 cells away (the walk snaps at 1e-9 cells;
// 1e-7 leaves room for the rounding of the reference's own slab arithmetic).
// Five seeded grids (sizes, resolutions and origins differ), 300 segments on each.
TEST(SegmentTraversal, RandomSegmentsBracketedBySlabTests) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int map = 0; map < 5; ++map) {
    const int n = 6 + 3 * map;
    const double res = std::array<double, 5>{0.7, 1.0, 0.25, 2.0, 0.1}[std::size_t(map)];
    const VoxelGrid g = randomGrid(rng, n, 0.15, 0.3, res,
                                   Eigen::Vector3d(40 * u(rng) - 20, 40 * u(rng) - 20, 10 * u(rng) - 5));
    std::uniform_real_distribution<double> ux(0.0, g.nx()), uy(0.0, g.ny()), uz(0.0, g.nz());
    for (int trial = 0; trial < 300; ++trial) {
      const Eigen::Vector3d a(ux(rng), uy(rng), uz(rng)), b(ux(rng), uy(rng), uz(rng));
      const Eigen::Vector3d p = g.origin() + a * g.resolution(), q = g.origin() + b * g.resolution();
      const std::set<Key> walked = toSet(touchedCells(g, p, q));
      const std::set<Key> inner = bruteSlab(g, a, b, -1e-7), outer = bruteSlab(g, a, b, 1e-7);
      for (const Key& c : inner)
        ASSERT_TRUE(walked.count(c)) << "map " << map << ": missed a cell the segment crosses";
      for (const Key& c : walked)
        ASSERT_TRUE(outer.count(c)) << "map " << map << ": visited a cell the segment misses";
    }
  }
}

// Buffer length and obstacle contact against dense sampling of the segment.
// Four seeded grids (sizes, resolutions, origins and densities differ), 100 segments on each.
TEST(SegmentTraversal, BufferLengthMatchesDenseSampling) {
  std::mt19937 rng(3);
  const int N = 20000;
  int free_segments = 0, blocked_segments = 0;
  for (int map = 0; map < 4; ++map) {
    const VoxelGrid g = randomGrid(rng, 7 + 2 * map, 0.02 + 0.02 * map, 0.3 + 0.05 * map,
                                   std::array<double, 4>{0.5, 1.0, 0.2, 1.5}[std::size_t(map)],
                                   Eigen::Vector3d(2.0 - 3 * map, 3.0 + map, -1.0 + 0.5 * map));
    std::uniform_real_distribution<double> ux(0.0, g.nx()), uy(0.0, g.ny()), uz(0.0, g.nz());
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::Vector3d p = g.origin() + Eigen::Vector3d(ux(rng), uy(rng), uz(rng)) * g.resolution();
      const Eigen::Vector3d q = g.origin() + Eigen::Vector3d(ux(rng), uy(rng), uz(rng)) * g.resolution();
      const SegmentInfo info = traverseSegment(g, p, q);
      double sampled = 0.0;
      bool sample_in_obstacle = false;
      for (int s = 0; s < N; ++s) {
        const Eigen::Vector3d x = p + (q - p) * ((s + 0.5) / N);
        const Voxel v = g.atPoint(x);
        if (v == Voxel::Buffer) sampled += info.length / N;
        if (v == Voxel::Obstacle) sample_in_obstacle = true;
      }
      if (sample_in_obstacle) {
        EXPECT_FALSE(info.free);
      }
      EXPECT_DOUBLE_EQ(info.length, (q - p).norm());
      // Whole-segment measure, independent of the obstacle stop.
      const double along = bufferLengthAlong(g, p, q);
      // Each face crossing can misassign at most one sample interval of length len/N.
      const double crossings = (q - p).cwiseAbs().sum() / g.resolution() + 3.0;
      EXPECT_NEAR(along, sampled, crossings * info.length / N + 1e-12);
      if (info.free) {
        ++free_segments;
        EXPECT_NEAR(info.buffer_length, along, 1e-12);
        EXPECT_NEAR(segmentSafetyCost(g, p, q), 0.5 * info.buffer_length, 1e-12);
      } else {
        ++blocked_segments;
        EXPECT_TRUE(std::isinf(segmentSafetyCost(g, p, q)));
      }
    }
  }
  EXPECT_GT(free_segments, 40);
  EXPECT_GT(blocked_segments, 40);
}

// The one composition of a segment's cost: segmentCost measures the whole geometry (as
// bufferLengthAlong does), equals the obstacle-stopping walk on free segments bit for bit, and
// composes length + gamma x 0.5 x buffer metres; a path's figures are the sums, composed alike.
TEST(SegmentTraversal, SegmentCostComposesTheFlightCost) {
  std::mt19937 rng(13);
  int free_segments = 0, blocked_segments = 0;
  for (int map = 0; map < 3; ++map) {
    const VoxelGrid g = randomGrid(rng, 8 + 3 * map, 0.03 * map, 0.35, 0.5 + 0.5 * map,
                                   Eigen::Vector3d(-1.0 + map, 2.0, 0.25 * map));
    // Some endpoints a little outside the grid: the measure is of the clipped part.
    std::uniform_real_distribution<double> ux(-0.5, g.nx() + 0.5), uy(-0.5, g.ny() + 0.5),
        uz(-0.5, g.nz() + 0.5);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<Eigen::Vector3d> wp;
      for (int k = 0; k < 4; ++k)
        wp.push_back(g.origin() + Eigen::Vector3d(ux(rng), uy(rng), uz(rng)) * g.resolution());
      double length = 0.0, safety = 0.0;
      for (std::size_t k = 1; k < wp.size(); ++k) {
        const Eigen::Vector3d &p = wp[k - 1], &q = wp[k];
        const SegmentCost c = segmentCost(g, p, q);
        EXPECT_EQ(c.length, (q - p).norm());
        EXPECT_EQ(c.buffer_length, bufferLengthAlong(g, p, q));
        EXPECT_EQ(c.safety(), 0.5 * c.buffer_length);
        for (double gamma : {0.0, 1.0, 2.5, 10.0})
          EXPECT_EQ(c.flight(gamma), c.length + gamma * 0.5 * c.buffer_length);
        const SegmentInfo info = traverseSegment(g, p, q);
        if (info.free) {
          ++free_segments;
          EXPECT_EQ(info.cost().buffer_length, c.buffer_length);
          EXPECT_EQ(segmentSafetyCost(g, p, q), c.safety());
        } else {
          ++blocked_segments;
        }
        length += c.length;
        safety += c.safety();
      }
      const PathMetrics m = computePathMetrics(g, wp, 2.0);
      EXPECT_EQ(m.length, length);
      EXPECT_EQ(m.safety_cost, safety);
      EXPECT_EQ(m.flight_cost, flightCostOf(length, safety, 2.0));
      EXPECT_EQ(m.flight_cost, length + 2.0 * safety);
    }
  }
  EXPECT_GT(free_segments, 100);
  EXPECT_GT(blocked_segments, 100);
}

// Every move between neighbouring cell centres is free exactly when the box it spans has no
// obstacle (the Moving AI rule), and its buffer length is half of it per buffer end cell.
TEST(SegmentTraversal, NeighbourMovesFollowTheBoxRule) {
  std::mt19937 rng(5);
  VoxelGrid g = randomGrid(rng, 8, 0.3, 0.3);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        if (g.at(i, j, k) == Voxel::Obstacle) continue;
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              if (!di && !dj && !dk) continue;
              const int i2 = i + di, j2 = j + dj, k2 = k + dk;
              bool box_free = g.inBounds(i2, j2, k2);
              for (int c = std::min(k, k2); box_free && c <= std::max(k, k2); ++c)
                for (int b = std::min(j, j2); box_free && b <= std::max(j, j2); ++b)
                  for (int a = std::min(i, i2); box_free && a <= std::max(i, i2); ++a)
                    if (g.at(a, b, c) == Voxel::Obstacle) box_free = false;
              const SegmentInfo s = traverseSegment(g, g.cellCenter(i, j, k), g.cellCenter(i2, j2, k2));
              ASSERT_EQ(s.free, box_free);
              if (s.free) {
                const double half = 0.5 * s.length;
                const double expect = half * (g.at(i, j, k) == Voxel::Buffer) +
                                      half * (g.at(i2, j2, k2) == Voxel::Buffer);
                EXPECT_NEAR(s.buffer_length, expect, 1e-12);
              }
            }
      }
}

TEST(SegmentTraversal, GridBoundaryAndDegenerateSegments) {
  VoxelGrid g(4, 4, 4, 1.0);
  // Along the ground plane and along the outer faces: inside the closed box, free.
  EXPECT_TRUE(lineOfSight(g, {0.5, 0.5, 0.0}, {3.5, 3.5, 0.0}));
  EXPECT_TRUE(lineOfSight(g, {4.0, 0.5, 0.5}, {4.0, 3.5, 3.5}));
  // Leaving the grid: blocked.
  EXPECT_FALSE(lineOfSight(g, {0.5, 0.5, 0.5}, {4.5, 0.5, 0.5}));
  EXPECT_FALSE(lineOfSight(g, {0.5, 0.5, 0.5}, {0.5, 0.5, -0.1}));
  EXPECT_FALSE(lineOfSight(g, {0.5, 0.5, 0.5}, {NAN, 0.5, 0.5}));
  // A point segment.
  const SegmentInfo pt = traverseSegment(g, {1.5, 1.5, 1.5}, {1.5, 1.5, 1.5});
  EXPECT_TRUE(pt.free);
  EXPECT_EQ(pt.length, 0.0);
  // Two diagonal obstacles: a segment through their shared edge is blocked (no slipping through).
  g.set(1, 2, 0, Voxel::Obstacle);
  g.set(2, 1, 0, Voxel::Obstacle);
  EXPECT_FALSE(lineOfSight(g, {1.5, 1.5, 0.5}, {2.5, 2.5, 0.5}));
  EXPECT_FALSE(lineOfSight(g, {0.5, 0.5, 0.5}, {3.5, 3.5, 0.5}));
  // A segment lying in a face of an obstacle cell touches it.
  g.set(1, 1, 2, Voxel::Obstacle);
  EXPECT_FALSE(lineOfSight(g, {0.5, 2.0, 2.5}, {3.5, 2.0, 2.5}));
  EXPECT_TRUE(lineOfSight(g, {0.5, 2.01, 2.5}, {3.5, 2.01, 2.5}));
  // Buffer length along a face is charged to the upper cell (the half-open convention).
  VoxelGrid h(3, 3, 3, 1.0);
  h.set(1, 1, 1, Voxel::Buffer);
  EXPECT_NEAR(traverseSegment(h, {0.0, 1.0, 1.5}, {3.0, 1.0, 1.5}).buffer_length, 1.0, 1e-12);
  EXPECT_NEAR(traverseSegment(h, {0.0, 2.0, 1.5}, {3.0, 2.0, 1.5}).buffer_length, 0.0, 1e-12);
}

// A segment of thousands of cells through exact lattice corners still sees its grazes.
TEST(SegmentTraversal, LongSegmentsKeepCornerGrazes) {
  VoxelGrid g(3000, 3, 3, 1.0);
  // p2 -> q2 has y = 0.5 + x / 1000: it meets y = 1 exactly at x = 500, a cell edge, passing
  // from cell (499, 0) to (500, 1) and grazing (499, 1). p -> q is the same line shifted by half
  // a cell in x: it meets y = 1 at x = 500.5 and never touches (499, 1).
  const Eigen::Vector3d p(0.5, 0.5, 1.5), q(2000.5, 2.5, 1.5);
  const Eigen::Vector3d p2(0.0, 0.5, 1.5), q2(2000.0, 2.5, 1.5);
  g.set(499, 1, 1, Voxel::Obstacle);
  EXPECT_TRUE(lineOfSight(g, p, q));
  EXPECT_FALSE(lineOfSight(g, p2, q2));
}
