// data/city25.cfg in og::SimpleSetup: skyplan's planners and OMPL's own all solve on skyplan's
// map and objective; every path passes the FCL motion validator segment by segment; the reported
// cost equals the objective's cost of the path.
#include "OmplTestUtil.h"

#include "skyplan/ompl/FclMotionValidator.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/SafetyCostObjective.h"
#include "skyplan/ompl/UrbanSpace.h"

#include <ompl/config.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

namespace skyplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Case {
  std::string name;
  std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)> make;
  double time;  // seconds: sampling planners get a short budget (<= 1 s); the grid planners
               // finish long before their generous limit (it only guards a loaded machine)
};

std::vector<Case> cases() {
  return {
      {"ImprovedAStar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<ImprovedAStar>(si); }, 60.0},
      {"GridAStar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<GridAStar>(si); }, 60.0},
      {"RRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); }, 1.0},
      {"PRM", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }, 1.0},
      {"BITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::BITstar>(si); }, 1.0},
      {"InformedRRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::InformedRRTstar>(si); }, 1.0},
      {"FMT",
       [](const ob::SpaceInformationPtr& si) {
         auto fmt = std::make_shared<og::FMT>(si);
         fmt->setNumSamples(400);  // FMT* is batch: fewer samples keep it well inside its budget
         return fmt;
       },
       2.0},
      {"LazyPRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRMstar>(si); }, 1.0},
  };
}

class City25 : public ::testing::TestWithParam<std::size_t> {};

TEST_P(City25, SolvesWithAValidPathAndTheObjectivesCost) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const Case c = cases()[GetParam()];
#if defined(__SANITIZE_ADDRESS__) && OMPL_VERSION_VALUE < 1006000
  // OMPL 1.5's LazyPRM leaks the states it samples during solve (ompl/ompl#833, fixed by
  // ompl/ompl#909 in 1.6): LeakSanitizer would fail this run for OMPL's leak, not ours.
  if (c.name == "LazyPRMstar") GTEST_SKIP() << "OMPL 1.5 LazyPRM leak (ompl/ompl#833)";
#endif
  const auto map = test::city25();
  auto ss = createSimpleSetup(map, {});
  setStartAndGoal(*ss, {5.5, 5.5, 1.5}, {89.5, 89.5, 1.5});
  ss->setPlanner(c.make(ss->getSpaceInformation()));
  const ob::PlannerStatus st = ss->solve(c.time);
  ASSERT_EQ(st, ob::PlannerStatus::EXACT_SOLUTION) << c.name << ": " << st.asString();
  const og::PathGeometric& path = ss->getSolutionPath();
  const auto si = ss->getSpaceInformation();
  // Every segment passes a fresh FCL motion validator (point UAV), every state is valid.
  FclMotionValidator fcl(si, map, 0.0);
  for (std::size_t i = 0; i < path.getStateCount(); ++i) EXPECT_TRUE(si->isValid(path.getState(i)));
  for (std::size_t i = 1; i < path.getStateCount(); ++i)
    EXPECT_TRUE(fcl.checkMotion(path.getState(i - 1), path.getState(i))) << c.name << " segment " << i;
  // The reported cost is the objective's cost of the returned path (summation order may differ
  // between planners: 1e-9 relative covers rounding over ~100 segments).
  // OMPL's FMT* adds its path without a cost (opt_ stays null): nothing reported to compare.
  const auto& sols = ss->getProblemDefinition()->getSolutions();
  ASSERT_FALSE(sols.empty());
  const double cost = path.cost(ss->getOptimizationObjective()).value();
  EXPECT_TRUE(std::isfinite(cost));
  const bool ours = c.name == "ImprovedAStar" || c.name == "GridAStar";
  if (ours) {
    EXPECT_TRUE(sols.front().opt_) << c.name;
  }
  if (sols.front().opt_) {
    EXPECT_NEAR(sols.front().cost_.value(), cost, 1e-9 * cost) << c.name;
  }
  // Sanity: no path is shorter than the straight line (117.4 m at z = 1.5).
  EXPECT_GE(cost, (Eigen::Vector3d(89.5, 89.5, 1.5) - Eigen::Vector3d(5.5, 5.5, 1.5)).norm());
}

// The planners in ompl::tools::Benchmark (addPlanner and addPlannerAllocator): they solve, the
// progress property is recorded and the motion validator's counters give a valid segment fraction.
TEST(City25Benchmark, GridPlannersRunInToolsBenchmark) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  auto ss = createSimpleSetup(test::city25(), {});
  setStartAndGoal(*ss, {5.5, 5.5, 1.5}, {89.5, 89.5, 1.5});
  ompl::tools::Benchmark bench(*ss, "city25");
  bench.addPlanner(std::make_shared<ImprovedAStar>(ss->getSpaceInformation()));
  bench.addPlannerAllocator(
      [](const ob::SpaceInformationPtr& si) { return std::make_shared<GridAStar>(si); });
  bench.benchmark(ompl::tools::Benchmark::Request(60.0, 4096.0, 1, 0.05, false, false, false));
  const auto& exp = bench.getRecordedExperimentData();
  ASSERT_EQ(exp.planners.size(), 2u);
  for (const auto& p : exp.planners) {
    ASSERT_EQ(p.runs.size(), 1u) << p.name;
    EXPECT_EQ(p.runs[0].at("solved BOOLEAN"), "1") << p.name;
    EXPECT_NE(std::find(p.progressPropertyNames.begin(), p.progressPropertyNames.end(),
                        "best cost REAL"),
              p.progressPropertyNames.end())
        << p.name;
    const double fraction = std::stod(p.runs[0].at("valid segment fraction REAL"));
    EXPECT_GT(fraction, 0.0) << p.name;
    EXPECT_LE(fraction, 1.0) << p.name;
  }
}

}  // namespace

// Fixed seed for the sampling planners, set once before any sampler exists.
class SeedEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { ompl::RNG::setSeed(42); }
};
const auto* const seed_env = ::testing::AddGlobalTestEnvironment(new SeedEnvironment);

namespace {

INSTANTIATE_TEST_SUITE_P(Planners, City25, ::testing::Range<std::size_t>(0, cases().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& i) {
                           return cases()[i.param].name;
                         });

}  // namespace
}  // namespace skyplan
