#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/map/CityGenerator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

using skyplan::CellIndex;
using skyplan::Voxel;
using skyplan::VoxelGrid;

namespace {

/// Brute force, in metres and independent of the library's threshold arithmetic: a
/// non-obstacle cell is buffer when the Euclidean distance from its centre to the nearest
/// obstacle cube is <= width (inclusive; a relative 1e-9 absorbs the rounding of exact ties).
VoxelGrid bruteForce(const VoxelGrid& in, double width) {
  VoxelGrid out = in;
  out.clearBuffer();
  const double r = in.resolution();
  std::vector<CellIndex> obstacles;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in.at(i) == Voxel::Obstacle) obstacles.push_back(in.cellOf(i));
  for (std::size_t idx = 0; idx < in.size(); ++idx) {
    if (in.at(idx) == Voxel::Obstacle) continue;
    const Eigen::Vector3d p = in.cellCenter(in.cellOf(idx));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& o : obstacles) {
      const Eigen::Vector3d lo = in.origin() + Eigen::Vector3d(o.i, o.j, o.k) * r;
      const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(r);
      best = std::min(best, (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm());
    }
    out.set(idx, best <= width * (1.0 + 1e-9) ? Voxel::Buffer : Voxel::Free);
  }
  return out;
}

VoxelGrid randomGrid(std::uint64_t seed, int nx, int ny, int nz, int per_mille, double r = 1.0) {
  skyplan::CityRng rng(seed);
  VoxelGrid g(nx, ny, nz, r);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (rng.uniformInt(0, 999) < per_mille) g.set(i, Voxel::Obstacle);
  return g;
}

}  // namespace

TEST(SafetyBuffer, EqualsBruteForceOnRandomGrids) {
  // Widths covering the window scan with the uint8 store (<= 7.9 cells) and the uint16 store;
  // sparse and dense grids; one and two threads. (The envelope passes: next test.)
  const double widths[] = {0.5, 1.0, 1.5, 2.0, 2.3, 3.0, 4.5, 6.0, 9.0};
  std::uint64_t seed = 11;
  for (double w : widths) {
    for (int pm : {2, 20, 150}) {
      for (unsigned threads : {1u, 2u}) {
        const VoxelGrid g = randomGrid(seed++, 23, 17, 13, pm);
        VoxelGrid fast = g;
        skyplan::applySafetyBuffer(fast, w, threads);
        const VoxelGrid slow = bruteForce(g, w);
        ASSERT_TRUE(fast == slow) << "width " << w << " density " << pm << "/1000";
      }
    }
  }
}

TEST(SafetyBuffer, WideBuffersUseTheEnvelopeAndEqualBruteForce) {
  // Widths over 16.5 cells switch to the lower-envelope passes; 130 cells needs the uint32 store.
  std::uint64_t seed = 500;
  for (double w : {17.0, 21.5, 130.0}) {
    for (int pm : {1, 8}) {
      const VoxelGrid g = randomGrid(seed++, 45, 38, 21, pm);
      VoxelGrid fast = g;
      skyplan::applySafetyBuffer(fast, w, 2);
      ASSERT_TRUE(fast == bruteForce(g, w)) << "width " << w;
    }
  }
  // A point obstacle far from the other corner: the envelope must still say "free" there.
  VoxelGrid g(60, 60, 3, 1.0);
  g.set(0, 0, 0, Voxel::Obstacle);
  skyplan::applySafetyBuffer(g, 40.0);
  EXPECT_TRUE(g == bruteForce(g, 40.0));
  EXPECT_EQ(g.at(59, 59, 2), Voxel::Free);
  EXPECT_EQ(g.at(27, 27, 2), Voxel::Buffer);
}

TEST(SafetyBuffer, NonUnitResolutionAndThinGrids) {
  for (double w : {0.25, 0.6, 1.2}) {
    const VoxelGrid g = randomGrid(99, 31, 1, 9, 30, 0.5);
    VoxelGrid fast = g;
    skyplan::applySafetyBuffer(fast, w);
    EXPECT_TRUE(fast == bruteForce(g, w)) << w;
    const VoxelGrid h = randomGrid(98, 1, 1, 40, 50, 0.3);
    VoxelGrid fh = h;
    skyplan::applySafetyBuffer(fh, w);
    EXPECT_TRUE(fh == bruteForce(h, w)) << w;
  }
  // Widths of 1.5 and 3.5 cells whose ratio to the resolution rounds below the exact value in
  // binary (2 x 0.15 / 0.1 is 2.9999999999999996): the cells exactly at the width, 2 and 4 cells
  // along an axis, are still buffer (the rule is inclusive).
  std::uint64_t seed = 700;
  for (const auto& [w, r] : {std::pair{0.15, 0.1}, std::pair{0.35, 0.1}, std::pair{0.3, 0.2},
                             std::pair{0.7, 0.2}}) {
    const VoxelGrid g = randomGrid(seed++, 19, 15, 11, 20, r);
    VoxelGrid fast = g;
    skyplan::applySafetyBuffer(fast, w);
    EXPECT_TRUE(fast == bruteForce(g, w)) << w << " at " << r;
  }
}

TEST(SafetyBuffer, Fig2RingForOneCell) {
  // A 3x3 footprint building 4 cells high; a one-cell buffer is exactly the 26-neighbour ring
  // (corners included) and caps the roof.
  VoxelGrid g(12, 12, 8, 1.0);
  g.fillBox({4, 4, 0}, {6, 6, 3}, Voxel::Obstacle);
  skyplan::applySafetyBuffer(g, 1.0);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) {
        const bool inside = i >= 4 && i <= 6 && j >= 4 && j <= 6 && k <= 3;
        const bool ring = !inside && i >= 3 && i <= 7 && j >= 3 && j <= 7 && k <= 4;
        const Voxel want = inside ? Voxel::Obstacle : ring ? Voxel::Buffer : Voxel::Free;
        ASSERT_EQ(g.at(i, j, k), want) << i << " " << j << " " << k;
      }
  // The roof cap and the corner of the ring.
  EXPECT_EQ(g.at(5, 5, 4), Voxel::Buffer);
  EXPECT_EQ(g.at(3, 3, 4), Voxel::Buffer);
  EXPECT_EQ(g.at(5, 5, 5), Voxel::Free);
  // No buffer from the ground or the edges: a grid without obstacles stays free.
  VoxelGrid empty(5, 5, 5, 1.0);
  skyplan::applySafetyBuffer(empty, 1.0);
  EXPECT_EQ(empty.counts().free, empty.size());
}

TEST(SafetyBuffer, WidthZeroAndRecompute) {
  VoxelGrid g(10, 10, 5, 1.0);
  g.fillBox({4, 4, 0}, {5, 5, 2}, Voxel::Obstacle);
  skyplan::applySafetyBuffer(g, 2.0);
  EXPECT_GT(g.counts().buffer, 0u);
  skyplan::applySafetyBuffer(g, 0.0);
  EXPECT_EQ(g.counts().buffer, 0u);
  EXPECT_EQ(g.counts().obstacle, 12u);
  EXPECT_THROW(skyplan::applySafetyBuffer(g, -1.0), skyplan::GridError);
  EXPECT_THROW(skyplan::applySafetyBuffer(g, NAN), skyplan::GridError);
}
