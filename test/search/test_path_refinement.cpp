// The waypoint refinement (PathRefinement.h): never costlier, never infeasible, never more nodes;
// the endpoints stay; it does lower the cost where a cell-centre path bends too early; bad
// options throw; the stop callback and a foreign segment checker are honoured; and the search's
// `refine` switch does what it says.
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/search/PathRefinement.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

using namespace skyplan;
using Path = std::vector<Eigen::Vector3d>;

namespace {

double flightCost(const VoxelGrid& g, const Path& p, double gamma = 1.0) {
  double c = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const SegmentInfo s = traverseSegment(g, p[i - 1], p[i]);
    if (!s.free) return std::numeric_limits<double>::infinity();
    c += s.length + gamma * 0.5 * s.buffer_length;
  }
  return c;
}

bool feasible(const VoxelGrid& g, const Path& p) {
  for (std::size_t i = 1; i < p.size(); ++i)
    if (!lineOfSight(g, p[i - 1], p[i])) return false;
  return true;
}

/// A 20 x 20 x 4 grid with one 6 x 6 building in the middle and its one-cell buffer.
VoxelGrid blockGrid() {
  VoxelGrid g(20, 20, 4, 1.0, Eigen::Vector3d::Zero());
  for (int k = 0; k < 4; ++k)
    for (int j = 7; j < 13; ++j)
      for (int i = 7; i < 13; ++i) g.set(i, j, k, Voxel::Obstacle);
  applySafetyBuffer(g, 1.0, 1);
  return g;
}

VoxelGrid randomCity(std::mt19937& rng) {
  VoxelGrid g(24, 24, 6, 1.0, Eigen::Vector3d(-3.0, 2.0, 0.0));
  std::uniform_int_distribution<int> pos(1, 20), side(1, 4), height(1, 6);
  for (int b = 0; b < 18; ++b) {
    const int x = pos(rng), y = pos(rng), w = side(rng), d = side(rng), h = height(rng);
    for (int k = 0; k < h; ++k)
      for (int j = y; j < std::min(24, y + d); ++j)
        for (int i = x; i < std::min(24, x + w); ++i) g.set(i, j, k, Voxel::Obstacle);
  }
  applySafetyBuffer(g, 1.0, 1);
  return g;
}

}  // namespace

TEST(PathRefinement, LowersTheCostOfACellCentrePathRoundACorner) {
  const VoxelGrid g = blockGrid();
  // Round the building's buffer ring (cells 6..13) by the centre (5.5, 14.5) of the free cell
  // diagonally off its corner: the cheapest bend lies on the ring's corner point (6, 14).
  Path p = {{12.5, 17.5, 1.5}, {5.5, 14.5, 1.5}, {2.5, 5.5, 1.5}};
  ASSERT_TRUE(feasible(g, p));
  const double before = flightCost(g, p);
  const RefineStats st = refinePath(g, p);
  EXPECT_EQ(p.size(), 3u);
  EXPECT_EQ(p.front(), Eigen::Vector3d(12.5, 17.5, 1.5));
  EXPECT_EQ(p.back(), Eigen::Vector3d(2.5, 5.5, 1.5));
  EXPECT_GT(st.moves, 0u);
  // With a prohibitive safety weight the bend settles on the ring's corner (within two of the
  // last steps); with gamma = 1 it may cut a sliver of buffer where that is cheaper.
  Path q = {{12.5, 17.5, 1.5}, {5.5, 14.5, 1.5}, {2.5, 5.5, 1.5}};
  RefineOptions o;
  o.gamma = 100.0;
  refinePath(g, q, o);
  EXPECT_NEAR(q[1].x(), 6.0, 0.25);
  EXPECT_NEAR(q[1].y(), 14.0, 0.25);
  EXPECT_LT(flightCost(g, q, 100.0), flightCost(g, {p.front(), {5.5, 14.5, 1.5}, p.back()}, 100.0));
  EXPECT_TRUE(feasible(g, p));
  EXPECT_NEAR(st.cost_before, before, 1e-9);
  EXPECT_NEAR(st.cost_after, flightCost(g, p), 1e-9);
  EXPECT_LT(st.cost_after, before - 0.05);
  EXPECT_GT(st.moves, 0u);
  EXPECT_GT(st.segment_checks, 0u);
}

TEST(PathRefinement, NeverCostlierNeverInfeasibleNeverLonger) {
  std::mt19937 rng(7);
  int improved = 0, runs = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const VoxelGrid g = randomCity(rng);
    GridSearch search(g);
    std::uniform_real_distribution<double> ux(-2.5, 20.5), uy(2.5, 25.5), uz(0.5, 5.5);
    for (int q = 0; q < 6; ++q) {
      const Eigen::Vector3d s(ux(rng), uy(rng), uz(rng)), t(ux(rng), uy(rng), uz(rng));
      for (const SearchParams& base : {SearchParams::traditional(), SearchParams::improved()}) {
        SearchParams sp = base;
        sp.refine = false;
        const SearchResult r = search.plan(s, t, sp);
        if (!r.solved()) continue;
        Path p = r.waypoints;
        for (const double gamma : {0.0, 1.0, 3.0}) {
          Path q2 = p;
          RefineOptions o;
          o.gamma = gamma;
          const RefineStats st = refinePath(g, q2, o);
          ++runs;
          ASSERT_EQ(q2.size(), p.size());
          ASSERT_EQ(q2.front(), p.front());
          ASSERT_EQ(q2.back(), p.back());
          ASSERT_TRUE(feasible(g, q2));
          ASSERT_LE(flightCost(g, q2, gamma), flightCost(g, p, gamma) + 1e-9);
          ASSERT_NEAR(st.cost_after, flightCost(g, q2, gamma), 1e-9);
          if (st.cost_after < st.cost_before - 1e-6) ++improved;
        }
      }
    }
  }
  EXPECT_GT(runs, 200);
  EXPECT_GT(improved, runs / 4);  // it does something on most bent paths
}

TEST(PathRefinement, LeavesShortAndInfeasiblePathsAlone) {
  const VoxelGrid g = blockGrid();
  Path two = {{1.5, 1.5, 1.5}, {18.5, 1.5, 1.5}};
  const Path two0 = two;
  EXPECT_EQ(refinePath(g, two).moves, 0u);
  EXPECT_EQ(two, two0);
  Path through = {{1.5, 10.5, 1.5}, {10.5, 10.5, 1.5}, {18.5, 10.5, 1.5}};  // through the building
  const Path through0 = through;
  const RefineStats st = refinePath(g, through);
  EXPECT_EQ(st.moves, 0u);
  EXPECT_EQ(through, through0);
  EXPECT_FALSE(std::isfinite(st.cost_before));
}

TEST(PathRefinement, RejectsBadOptions) {
  const VoxelGrid g = blockGrid();
  Path p = {{12.5, 17.5, 1.5}, {5.5, 14.5, 1.5}, {2.5, 5.5, 1.5}};
  auto bad = [&](auto set) {
    RefineOptions o;
    set(o);
    EXPECT_THROW(refinePath(g, p, o), std::invalid_argument);
  };
  bad([](RefineOptions& o) { o.initial_step = 0.0; });
  bad([](RefineOptions& o) { o.initial_step = std::nan(""); });
  bad([](RefineOptions& o) { o.final_step = -1.0; });
  bad([](RefineOptions& o) { o.final_step = 2.0; });  // above initial_step
  bad([](RefineOptions& o) { o.gamma = -1.0; });
  bad([](RefineOptions& o) { o.max_sweeps = -1; });
}

TEST(PathRefinement, HonoursStopAndTheSegmentChecker) {
  const VoxelGrid g = blockGrid();
  const Path p0 = {{12.5, 17.5, 1.5}, {5.5, 14.5, 1.5}, {2.5, 5.5, 1.5}};
  ASSERT_TRUE(feasible(g, p0));
  {
    Path p = p0;
    RefineOptions o;
    o.stop = [] { return true; };
    const RefineStats st = refinePath(g, p, o);
    EXPECT_TRUE(st.stopped);
    EXPECT_EQ(st.moves, 0u);
    EXPECT_EQ(p, p0);
  }
  // A checker that refuses every segment with an end right of x = 5.5 (other than the start):
  // the middle waypoint may not move towards the corner at x = 6, which the voxel walk allows.
  struct LeftOf : SegmentChecker {
    static bool ok(const Eigen::Vector3d& v) { return v.x() <= 5.5 || v.y() >= 17.0; }
    bool visible(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
      return ok(a) && ok(b);
    }
  } checker;
  Path p = p0;
  RefineOptions o;
  o.checker = &checker;
  const RefineStats st = refinePath(g, p, o);
  EXPECT_LE(p[1].x(), 5.5);
  EXPECT_GT(st.moves, 0u);  // it still moved down the allowed side
  EXPECT_TRUE(checker.visible(p[0], p[1]) && checker.visible(p[1], p[2]));
  EXPECT_TRUE(feasible(g, p));
}

TEST(PathRefinement, SearchSwitch) {
  std::mt19937 rng(11);
  int lower = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const VoxelGrid g = randomCity(rng);
    GridSearch search(g);
    const Eigen::Vector3d s(-2.5, 2.5, 0.5), t(20.5, 25.5, 0.5);
    SearchParams off = SearchParams::fast();
    off.refine = false;
    const SearchResult a = search.plan(s, t, off);
    const SearchResult b = search.plan(s, t, SearchParams::fast());
    ASSERT_EQ(a.status, b.status);
    if (!a.solved()) continue;
    EXPECT_LE(b.metrics.flight_cost, a.metrics.flight_cost + 1e-9);
    EXPECT_LE(b.metrics.path_nodes, a.metrics.path_nodes);
    EXPECT_TRUE(feasible(g, b.waypoints));
    EXPECT_EQ(b.waypoints.front(), s);
    EXPECT_EQ(b.waypoints.back(), t);
    if (b.metrics.flight_cost < a.metrics.flight_cost - 1e-6) ++lower;
  }
  EXPECT_GT(lower, 0);
  // The paper's configuration does not refine.
  EXPECT_FALSE(SearchParams::improved().refine);
  EXPECT_FALSE(SearchParams::traditional().refine);
  EXPECT_TRUE(SearchParams::fast().refine);
}
