// planbench's two simplifiers (simplify = length | cost, simplifyPath) on random maps and
// queries, on the paths of three planners (improved A*, traditional A*, RRT-Connect), judged by
// the project's flight cost (computePathMetrics): the cost simplifier never raises it and keeps
// the path valid with its start and goal; OMPL's length-driven one may raise it, and the test
// prints how often it did.
#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>

using namespace skyplan;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

double flightCost(const UrbanMap& map, const og::PathGeometric& path) {
  return computePathMetrics(map.grid, toWaypoints(path), 1.0, nullptr).flight_cost;
}

}  // namespace

TEST(BenchSimplify, CostSimplifierNeverRaisesTheFlightCostTheLengthOneMay) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct Count {
    int paths = 0, raised = 0, lowered = 0;
    double worst = 0.0;  // largest relative rise
  };
  std::map<std::string, Count> length, cost;
  int cases = 0;
  for (int m = 0; m < 6; ++m) {
    MapConfig mc;
    mc.nx = 36 + int(unit(rng) * 16);
    mc.ny = 36 + int(unit(rng) * 16);
    mc.nz = 10;
    mc.density = 0.10 + 0.15 * unit(rng);
    mc.seed = rng() % 100000 + 1;
    mc.height_min = 3.0;
    mc.height_max = 9.0;
    for (int q = 0; q < 2; ++q) {
      // Near opposite corners (random corner pair), low over the ground, kept free.
      const bool flip = unit(rng) < 0.5;
      auto corner = [&](bool high) {
        const double x = (high ? mc.nx - 5.0 : 1.0) + 3.0 * unit(rng);
        const double y = ((high != flip) ? mc.ny - 5.0 : 1.0) + 3.0 * unit(rng);
        return Eigen::Vector3d(std::floor(x) + 0.5, std::floor(y) + 0.5,
                               std::floor(1.0 + 3.0 * unit(rng)) + 0.5);
      };
      const Eigen::Vector3d start = corner(false), goal = corner(true);
      auto map = std::make_shared<const UrbanMap>(buildMap(mc, {start, goal}));
      for (const std::string planner : {"improved_astar", "astar", "rrtconnect"}) {
        auto ss = createSimpleSetup(map);
        const ob::SpaceInformationPtr si = ss->getSpaceInformation();
        if (planner == "improved_astar") ss->setPlanner(std::make_shared<ImprovedAStar>(si));
        else if (planner == "astar") ss->setPlanner(std::make_shared<GridAStar>(si));
        else ss->setPlanner(std::make_shared<og::RRTConnect>(si));
        setStartAndGoal(*ss, start, goal);
        if (!ss->solve(2.0) || !ss->haveExactSolutionPath()) continue;
        const og::PathGeometric& path = ss->getSolutionPath();
        const double before = flightCost(*map, path);
        ++cases;
        const ob::GoalPtr g = ss->getProblemDefinition()->getGoal();
        const ob::OptimizationObjectivePtr obj = ss->getOptimizationObjective();
        const std::string where = "map seed " + std::to_string(mc.seed) + ", " + planner +
                                  ", start (" + std::to_string(start.x()) + ", " +
                                  std::to_string(start.y()) + ")";

        og::PathGeometric off(path);
        simplifyPath(off, Simplify::Off, g, obj, ob::timedPlannerTerminationCondition(1.0));
        EXPECT_EQ(off.getStateCount(), path.getStateCount()) << where;
        EXPECT_DOUBLE_EQ(flightCost(*map, off), before) << where;

        for (const Simplify mode : {Simplify::Length, Simplify::Cost}) {
          og::PathGeometric copy(path);
          simplifyPath(copy, mode, g, obj, ob::timedPlannerTerminationCondition(1.0));
          const double after = flightCost(*map, copy);
          Count& c = (mode == Simplify::Cost ? cost : length)[planner];
          ++c.paths;
          if (after > before * (1.0 + 1e-9)) ++c.raised;
          if (after < before * (1.0 - 1e-9)) ++c.lowered;
          c.worst = std::max(c.worst, after / before - 1.0);
          if (mode != Simplify::Cost) continue;
          // Rounding aside (the segment costs are sums of exact cell crossings), never higher.
          EXPECT_LE(after, before * (1.0 + 1e-9)) << where;
          EXPECT_TRUE(copy.check()) << where;
          const auto w = toWaypoints(copy);
          ASSERT_GE(w.size(), 2u);
          EXPECT_EQ(w.front(), start) << where;
          EXPECT_EQ(w.back(), goal) << where;
        }
      }
    }
  }
  ASSERT_GE(cases, 24) << "too few solved queries to say anything";
  int raisedByLength = 0;
  for (const auto& [planner, c] : length) {
    std::cout << "length-simplified " << planner << ": raised the flight cost on " << c.raised
              << " of " << c.paths << " paths (lowered " << c.lowered << "), worst +"
              << 100.0 * c.worst << " %\n";
    raisedByLength += c.raised;
  }
  for (const auto& [planner, c] : cost)
    std::cout << "cost-simplified " << planner << ": raised the flight cost on " << c.raised
              << " of " << c.paths << " paths (lowered " << c.lowered << "), largest relative "
              << "change upwards " << c.worst << "\n";
  // What the label warns about: the length-driven simplifier does raise the flight cost of the
  // cost-aware improved A* paths.
  EXPECT_GT(length["improved_astar"].raised, 0);
  EXPECT_GT(raisedByLength, 0);
  for (const auto& [planner, c] : cost) EXPECT_EQ(c.raised, 0) << planner;
}
