// OctoMapValidityChecker and SafetyCostObjective on small and real maps.
#include "OmplTestUtil.h"

#include "skyplan/ompl/OctoMapValidityChecker.h"
#include "skyplan/ompl/SafetyCostObjective.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/search/SegmentTraversal.h"

#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>
#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <random>

namespace skyplan {
namespace {

namespace ob = ompl::base;

TEST(OctoMapValidityChecker, ObstacleVoxelsAndBoundsAreInvalidBufferIsValid) {
  const auto map = test::smallMap();
  const auto si = createSpaceInformation(map, {});
  const auto* vc = dynamic_cast<const OctoMapValidityChecker*>(si->getStateValidityChecker().get());
  ASSERT_NE(vc, nullptr);
  EXPECT_EQ(vc->getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::EXACT);
  const VoxelGrid& g = map->grid;
  std::size_t buffer = 0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const auto s = makeState(si, g.cellCenter(i, j, k));
        EXPECT_EQ(si->isValid(s.get()), g.at(i, j, k) != Voxel::Obstacle) << i << " " << j << " " << k;
        buffer += g.at(i, j, k) == Voxel::Buffer;
      }
  EXPECT_GT(buffer, 0u);
  EXPECT_FALSE(si->isValid(makeState(si, Eigen::Vector3d(99.9, -49, 13)).get()));
  EXPECT_FALSE(si->isValid(makeState(si, Eigen::Vector3d(101, -49, 14.01)).get()));
  EXPECT_TRUE(si->isValid(makeState(si, Eigen::Vector3d(101, -49, 13.99)).get()));
}

TEST(OctoMapValidityChecker, ClearanceIsTheExactDistance) {
  const auto map = test::smallMap();
  const auto si = createSpaceInformation(map, {});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 300; ++n) {
    const Eigen::Vector3d p = map->grid.origin() +
                              (map->grid.maxCorner() - map->grid.origin())
                                  .cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const auto s = makeState(si, p);
    double d = -1.0;
    si->getStateValidityChecker()->isValid(s.get(), d);
    // Both are exact closed forms of the same distance; 1e-9 m covers rounding.
    EXPECT_NEAR(si->getStateValidityChecker()->clearance(s.get()), test::bruteClearance(map->grid, p), 1e-9);
    EXPECT_NEAR(d, test::bruteClearance(map->grid, p), 1e-9);
  }
}

TEST(OctoMapValidityChecker, OctreeHoldsTheObstacleVoxelsInTheLocalFrame) {
  const auto map = test::smallMap();
  const auto si = createSpaceInformation(map, {});
  const auto* vc = dynamic_cast<const OctoMapValidityChecker*>(si->getStateValidityChecker().get());
  const auto& tree = vc->localOcTree();
  ASSERT_TRUE(tree);
  const VoxelGrid& g = map->grid;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const Eigen::Vector3d c = g.cellCenter(i, j, k) - g.origin();
        const octomap::OcTreeNode* node = tree->search(c.x(), c.y(), c.z());
        const bool occupied = node != nullptr && tree->isNodeOccupied(node);
        EXPECT_EQ(occupied, g.at(i, j, k) == Voxel::Obstacle) << i << " " << j << " " << k;
      }
}

TEST(OctoMapValidityChecker, WrongSpaceThrows) {
  const auto map = test::smallMap();
  auto so3 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::SO3StateSpace>());
  EXPECT_THROW(OctoMapValidityChecker(so3, map), ompl::Exception);
  auto r2 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(2));
  EXPECT_THROW(OctoMapValidityChecker(r2, map), ompl::Exception);
  auto r3 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(3));
  EXPECT_THROW(OctoMapValidityChecker(r3, nullptr), ompl::Exception);
}

TEST(SafetyCostObjective, MotionCostIsLengthPlusGammaTimesSafetyCost) {
  const auto map = test::city25();
  const auto si = createSpaceInformation(map, {});
  const SafetyCostObjective obj(si, map, 2.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t with_buffer = 0;
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d p(100 * u(rng), 100 * u(rng), 20 * u(rng));
    const Eigen::Vector3d q = p + Eigen::Vector3d::Random() * 5.0;
    const auto a = makeState(si, p), b = makeState(si, q);
    const SegmentInfo seg = traverseSegment(map->grid, p, q);
    const double c = obj.motionCost(a.get(), b.get()).value();
    if (!seg.free) {  // blocked: the formula along the whole segment, finite (for LazyPRM*)
      EXPECT_DOUBLE_EQ(c, (q - p).norm() + 2.0 * 0.5 * bufferLengthAlong(map->grid, p, q));
      continue;
    }
    EXPECT_DOUBLE_EQ(c, seg.length + 2.0 * 0.5 * seg.buffer_length);
    EXPECT_DOUBLE_EQ(obj.safetyCost(a.get(), b.get()), 0.5 * seg.buffer_length);
    EXPECT_LE(obj.motionCostHeuristic(a.get(), b.get()).value(), c);
    with_buffer += seg.buffer_length > 0.0;
  }
  EXPECT_GT(with_buffer, 20u);
  EXPECT_THROW(SafetyCostObjective(si, map, -1.0), ompl::Exception);
  EXPECT_THROW(SafetyCostObjective(si, nullptr, 1.0), ompl::Exception);
}

TEST(SafetyCostObjective, PathCostEqualsTheSearchCoreFlightCost) {
  const auto map = test::city25();
  const auto si = createSpaceInformation(map, {});
  auto obj = std::make_shared<SafetyCostObjective>(si, map, 1.0);
  GridSearch search(map->grid);
  const auto res = search.plan({5.5, 5.5, 1.5}, {89.5, 89.5, 1.5});
  ASSERT_TRUE(res.solved()) << res.message;
  ompl::geometric::PathGeometric path(si);
  for (const auto& w : res.waypoints) path.append(makeState(si, w).get());
  // Same segment routine, summed in the same order: equal to rounding.
  EXPECT_NEAR(path.cost(obj).value(), res.metrics.flight_cost, 1e-9 * res.metrics.flight_cost);
  // Cost-to-go: the Euclidean distance to the goal, a lower bound of the remaining cost.
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(makeState(si, res.waypoints.front()), makeState(si, res.waypoints.back()));
  const double h = obj->costToGo(path.getState(0), pdef->getGoal().get()).value();
  EXPECT_NEAR(h, (res.waypoints.back() - res.waypoints.front()).norm(), 1e-9);
  EXPECT_LE(h, res.metrics.flight_cost);
}

}  // namespace
}  // namespace skyplan
