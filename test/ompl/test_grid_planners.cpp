// ImprovedAStar / GridAStar as OMPL planners: the solve/clear contract (OMPL's PlannerTest),
// parameters, statuses for misuse, planner data, and the fallback on problems skyplan did not build.
#include "OmplTestUtil.h"

#include "skyplan/ompl/FclMotionValidator.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/SafetyCostObjective.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>

namespace skyplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Alloc = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::vector<std::pair<std::string, Alloc>>& planners() {
  static const std::vector<std::pair<std::string, Alloc>> list = {
      {"ImprovedAStar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<ImprovedAStar>(si); }},
      {"GridAStar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<GridAStar>(si); }}};
  return list;
}

std::shared_ptr<og::SimpleSetup> citySetup() {
  auto ss = createSimpleSetup(test::city25(), {});
  setStartAndGoal(*ss, {5.5, 5.5, 1.5}, {89.5, 89.5, 1.5});
  return ss;
}

// The free cell centre of city25 nearest to p at the same height (a shorter, faster query).
Eigen::Vector3d freeNear(const Eigen::Vector3d& p) {
  const VoxelGrid& g = test::city25()->grid;
  const CellIndex c = g.worldToCell(p);
  for (int r = 0; r < 50; ++r)
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di)
        if (g.inBounds(c.i + di, c.j + dj, c.k) && g.at(c.i + di, c.j + dj, c.k) == Voxel::Free)
          return g.cellCenter(c.i + di, c.j + dj, c.k);
  return p;
}

// A mid-range query on city25 (about 55 m): the OMPL contract test's 1 s budgets stay ample.
std::shared_ptr<og::SimpleSetup> cityShortSetup() {
  auto ss = createSimpleSetup(test::city25(), {});
  setStartAndGoal(*ss, {5.5, 5.5, 1.5}, freeNear({45.5, 40.5, 1.5}));
  return ss;
}

// A plain 2D problem built without skyplan: [0, 10]^2 with a disc of radius 2 at (5, 5).
std::shared_ptr<og::SimpleSetup> discSetup2D() {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 10.0);
  auto ss = std::make_shared<og::SimpleSetup>(space);
  ss->setStateValidityChecker([](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return std::hypot(v[0] - 5.0, v[1] - 5.0) > 2.0;
  });
  ob::ScopedState<> a(space), b(space);
  a[0] = 1.0; a[1] = 1.0;
  b[0] = 9.0; b[1] = 9.0;
  ss->setStartAndGoalStates(a, b);
  return ss;
}

// The same in 3D: [0, 10]^3, a ball of radius 2.5 at the centre.
std::shared_ptr<og::SimpleSetup> ballSetup3D() {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  space->setBounds(0.0, 10.0);
  auto ss = std::make_shared<og::SimpleSetup>(space);
  ss->setStateValidityChecker([](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return std::hypot(v[0] - 5.0, v[1] - 5.0, v[2] - 5.0) > 2.5;
  });
  ob::ScopedState<> a(space), b(space);
  a[0] = 2.0; a[1] = 2.0; a[2] = 2.0;
  b[0] = 8.0; b[1] = 8.0; b[2] = 8.0;
  ss->setStartAndGoalStates(a, b);
  return ss;
}

bool pathValid(const og::SimpleSetup& ss) {
  const auto& path = const_cast<og::SimpleSetup&>(ss).getSolutionPath();
  const auto& si = ss.getSpaceInformation();
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    if (!si->isValid(path.getState(i))) return false;
  for (std::size_t i = 1; i < path.getStateCount(); ++i)
    if (!si->checkMotion(path.getState(i - 1), path.getState(i))) return false;
  return true;
}

// OMPL's tests/base/PlannerTest.h testSolveAndClear, with GoogleTest checks.
void solveAndClear(const ob::PlannerPtr& planner) {
  planner->clear();
  EXPECT_TRUE(bool(planner->solve(ob::timedPlannerTerminationCondition(1.0))));
  planner->clear();
  EXPECT_TRUE(bool(planner->solve(ob::timedPlannerTerminationCondition(1.0))));
  EXPECT_TRUE(bool(planner->solve(ob::timedPlannerTerminationCondition(1.0))));
  planner->clear();
  planner->solve(ob::plannerAlwaysTerminatingCondition());
  planner->solve(0.001);
  planner->solve(0.01);
  bool solved = bool(planner->solve(0.1));
  if (!solved) solved = bool(planner->solve(ob::timedPlannerTerminationCondition(1.0)));
  EXPECT_TRUE(solved);
  planner->clear();
  planner->clear();
  planner->clear();
  planner->getProblemDefinition()->isStraightLinePathValid();
}

class GridPlanners : public ::testing::TestWithParam<std::size_t> {
 protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); }
  const std::string& name() const { return planners()[GetParam()].first; }
  ob::PlannerPtr make(const ob::SpaceInformationPtr& si) const { return planners()[GetParam()].second(si); }
};

TEST_P(GridPlanners, SolveAndClearContractOnTheMap) {
  auto ss = cityShortSetup();
  auto planner = make(ss->getSpaceInformation());
  planner->setProblemDefinition(ss->getProblemDefinition());
  planner->setup();
  EXPECT_TRUE(planner->as<GridPlanner>()->usesMap());
  solveAndClear(planner);
}

TEST_P(GridPlanners, SolveAndClearContractOnTheFallback) {
  for (auto ss : {discSetup2D(), ballSetup3D()}) {
    ss->setup();
    auto planner = make(ss->getSpaceInformation());
    // 20 cells a side: the contract's 1 s budgets stay ample on a loaded machine.
    planner->params().setParam("resolution", "0.5");
    planner->setProblemDefinition(ss->getProblemDefinition());
    planner->setup();
    EXPECT_FALSE(planner->as<GridPlanner>()->usesMap());
    solveAndClear(planner);
  }
}

TEST_P(GridPlanners, FallbackPathsAreValidAndCostTheirLength) {
  for (auto ss : {discSetup2D(), ballSetup3D()}) {
    ss->setPlanner(make(ss->getSpaceInformation()));
    ss->getPlanner()->params().setParam("resolution", "0.25");
    ASSERT_EQ(ss->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(pathValid(*ss));
    const auto& path = ss->getSolutionPath();
    const auto sols = ss->getProblemDefinition()->getSolutions();  // a copy
    const auto& sol = sols.front();
    // No objective was set: the planner installs path length, and reports the path's cost.
    EXPECT_NEAR(sol.cost_.value(), path.length(), 1e-9 * path.length());
    // Straight line 2D 8 sqrt(2) = 11.3 through the disc; around it is longer but not absurdly.
    const double straight = ss->getSpaceInformation()->distance(
        ss->getProblemDefinition()->getStartState(0),
        ss->getProblemDefinition()->getGoal()->as<ob::GoalState>()->getState());
    EXPECT_GT(path.length(), straight);
    EXPECT_LT(path.length(), 1.3 * straight);
  }
}

TEST_P(GridPlanners, FallbackRepairsObstaclesBetweenCellCentres) {
  // A wall x in [4.9, 5.1] with a gap at y in [8, 9.5]: at resolution 0.25 the cell centres
  // (4.875, 5.125) miss it, so only si->checkMotion sees it; the planner must block the cells it
  // reports and go through the gap.
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 10.0);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return !(v[0] >= 4.9 && v[0] <= 5.1 && (v[1] < 8.0 || v[1] > 9.5));
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.005);  // 0.07 m steps
  ob::ScopedState<> a(space), b(space);
  a[0] = 1.0; a[1] = 2.0;
  b[0] = 9.0; b[1] = 2.0;
  ss.setStartAndGoalStates(a, b);
  ss.setPlanner(make(ss.getSpaceInformation()));
  ss.getPlanner()->params().setParam("resolution", "0.25");
  ASSERT_EQ(ss.solve(30.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(pathValid(ss));
  double max_y = 0.0;
  for (const auto& w : toWaypoints(ss.getSolutionPath())) max_y = std::max(max_y, w.y());
  EXPECT_GT(max_y, 7.9);  // it went round by the gap
}

TEST_P(GridPlanners, ParametersAreDeclaredAndValidated) {
  auto ss = citySetup();
  auto planner = make(ss->getSpaceInformation());
  for (const char* p : {"alpha", "beta", "alpha_max", "beta_min", "gamma", "adaptive_weights",
                        "line_of_sight", "shortcut", "refine", "stride", "heuristic",
                        "safety_mode", "los_backend", "resolution"})
    EXPECT_TRUE(planner->params().hasParam(p)) << p;
  EXPECT_TRUE(planner->params().setParam("alpha", "2.5"));
  EXPECT_DOUBLE_EQ(planner->as<GridPlanner>()->getAlpha(), 2.5);
  EXPECT_TRUE(planner->params().setParam("line_of_sight", "eager"));
  EXPECT_EQ(planner->as<GridPlanner>()->getLineOfSight(), "eager");
  EXPECT_TRUE(planner->params().setParam("shortcut", "0"));
  EXPECT_FALSE(planner->as<GridPlanner>()->getShortcut());
  EXPECT_THROW(planner->as<GridPlanner>()->setAlpha(0.5), ompl::Exception);
  EXPECT_THROW(planner->as<GridPlanner>()->setLineOfSight("sometimes"), ompl::Exception);
  EXPECT_THROW(planner->as<GridPlanner>()->setLosBackend("gpu"), ompl::Exception);
  EXPECT_THROW(planner->as<GridPlanner>()->setBetaMin(0.0), ompl::Exception);
  EXPECT_TRUE(planner->params().setParam("stride", "2"));
  EXPECT_EQ(planner->as<GridPlanner>()->getStride(), 2);
  EXPECT_THROW(planner->params().setParam("stride", "3"), ompl::Exception);
  EXPECT_THROW(planner->as<GridPlanner>()->setStride(0), ompl::Exception);
  EXPECT_EQ(planner->as<GridPlanner>()->getStride(), 2);
  std::map<std::string, std::string> all;
  planner->params().getParams(all);
  EXPECT_EQ(all.at("heuristic"), "euclidean");
}

TEST_P(GridPlanners, MisuseGivesStatusesOrExceptions) {
  // A state space of the wrong type or dimension: ompl::Exception from setup().
  auto se3space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds b3(3);
  b3.setLow(0.0);
  b3.setHigh(1.0);
  se3space->setBounds(b3);
  auto se3 = std::make_shared<ob::SpaceInformation>(se3space);
  se3->setStateValidityChecker([](const ob::State*) { return true; });
  se3->setup();
  EXPECT_THROW(make(se3)->setup(), ompl::Exception);
  auto r4 = std::make_shared<ob::RealVectorStateSpace>(4);
  r4->setBounds(0, 1);
  auto si4 = std::make_shared<ob::SpaceInformation>(r4);
  si4->setStateValidityChecker([](const ob::State*) { return true; });
  si4->setup();
  EXPECT_THROW(make(si4)->setup(), ompl::Exception);

  const auto map = test::city25();
  {  // no start
    auto ss = createSimpleSetup(map, {});
    ss->setGoalState(makeState(ss->getSpaceInformation(), {89.5, 89.5, 1.5}));
    ss->setPlanner(make(ss->getSpaceInformation()));
    EXPECT_EQ(ss->solve(1.0), ob::PlannerStatus::INVALID_START);
  }
  {  // goal outside the bounds: answered at once, not after the time limit
    auto ss = createSimpleSetup(map, {});
    setStartAndGoal(*ss, {5.5, 5.5, 1.5}, {89.5, 89.5, 25.0});
    ss->setPlanner(make(ss->getSpaceInformation()));
    EXPECT_EQ(ss->solve(10.0), ob::PlannerStatus::INVALID_GOAL);
    EXPECT_LT(ss->getLastPlanComputationTime(), 1.0);
  }
  {  // start inside a building
    auto ss = createSimpleSetup(map, {});
    Eigen::Vector3d inside = Eigen::Vector3d::Zero();
    const VoxelGrid& g = map->grid;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (g.at(i) == Voxel::Obstacle) {
        inside = g.cellCenter(g.cellOf(i));
        break;
      }
    setStartAndGoal(*ss, inside, {89.5, 89.5, 1.5});
    ss->setPlanner(make(ss->getSpaceInformation()));
    EXPECT_EQ(ss->solve(1.0), ob::PlannerStatus::INVALID_START);
  }
  {  // no path: the goal is walled in (fallback problem, 2D)
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    space->setBounds(0.0, 10.0);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([](const ob::State* s) {
      const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
      const double r = std::hypot(v[0] - 8.0, v[1] - 8.0);
      return r < 1.0 || r > 1.5;  // a ring around the goal
    });
    ob::ScopedState<> a(space), b(space);
    a[0] = 1.0; a[1] = 1.0;
    b[0] = 8.0; b[1] = 8.0;
    ss.setStartAndGoalStates(a, b);
    ss.setPlanner(make(ss.getSpaceInformation()));
    ss.getPlanner()->params().setParam("resolution", "0.1");
    const ob::PlannerStatus st = ss.solve(5.0);
#if OMPL_VERSION_VALUE >= 1006000
    EXPECT_EQ(st, ob::PlannerStatus::INFEASIBLE);
#else
    EXPECT_EQ(st, ob::PlannerStatus::ABORT);
#endif
  }
}

TEST_P(GridPlanners, PlannerDataProgressAndReportedCost) {
  auto ss = citySetup();
  ss->setPlanner(make(ss->getSpaceInformation()));
  ss->setup();
  auto props = ss->getPlanner()->getPlannerProgressProperties();
  ASSERT_EQ(props.count("best cost REAL"), 1u);
  EXPECT_EQ(props.at("best cost REAL")(), "inf");
  ASSERT_EQ(ss->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
  const auto& path = ss->getSolutionPath();
  const ob::Cost cost = path.cost(ss->getOptimizationObjective());
  const auto sols = ss->getProblemDefinition()->getSolutions();  // a copy
    const auto& sol = sols.front();
  EXPECT_EQ(sol.plannerName_, name());
  EXPECT_DOUBLE_EQ(sol.cost_.value(), cost.value());
  EXPECT_NEAR(std::stod(props.at("best cost REAL")()), cost.value(), 1e-6 * cost.value());
  // The planner's own figures agree with the objective: same segment routine.
  const auto& res = ss->getPlanner()->as<GridPlanner>()->lastResult();
  EXPECT_NEAR(res.metrics.flight_cost, cost.value(), 1e-9 * cost.value());
  ob::PlannerData data(ss->getSpaceInformation());
  ss->getPlannerData(data);
  EXPECT_EQ(data.numVertices(), path.getStateCount());
  EXPECT_EQ(data.numEdges(), path.getStateCount() - 1);
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_EQ(data.numGoalVertices(), 1u);
  EXPECT_TRUE(pathValid(*ss));
}

TEST_P(GridPlanners, GammaComesFromTheObjective) {
  auto ss = citySetup();
  ss->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(ss->getSpaceInformation()));
  ss->setPlanner(make(ss->getSpaceInformation()));
  ASSERT_EQ(ss->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
  const double length = ss->getSolutionPath().length();
  EXPECT_DOUBLE_EQ(ss->getProblemDefinition()->getSolutions().front().cost_.value(),
                   ss->getSolutionPath().cost(ss->getOptimizationObjective()).value());
  EXPECT_NEAR(ss->getProblemDefinition()->getSolutions().front().cost_.value(), length, 1e-9 * length);
}

TEST_P(GridPlanners, SolvesInPlannerAllocatorAndWithBothLosBackends) {
  std::vector<std::vector<Eigen::Vector3d>> paths;
  for (const char* backend : {"voxel", "fcl"}) {
    auto ss = cityShortSetup();
    const std::string b = backend;
    const Alloc alloc = planners()[GetParam()].second;
    ss->setPlannerAllocator([alloc, b](const ob::SpaceInformationPtr& si) {
      auto p = alloc(si);
      p->params().setParam("los_backend", b);
      return p;
    });
    ASSERT_EQ(ss->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION) << backend;
    EXPECT_TRUE(pathValid(*ss));
    paths.push_back(toWaypoints(ss->getSolutionPath()));
  }
  // For a point UAV both backends decide line of sight alike, so the paths are the same.
  ASSERT_EQ(paths[0].size(), paths[1].size());
  for (std::size_t i = 0; i < paths[0].size(); ++i) EXPECT_LT((paths[0][i] - paths[1][i]).norm(), 1e-12);
}

TEST_P(GridPlanners, UavRadiusPathsPassTheSweptSphere) {
  UrbanSpaceOptions opt;
  opt.uav_radius = 0.4;
  auto ss = createSimpleSetup(test::city25(), opt);
  setStartAndGoal(*ss, {5.5, 5.5, 1.5}, {89.5, 89.5, 1.5});
  ss->setPlanner(make(ss->getSpaceInformation()));
  ss->getPlanner()->params().setParam("los_backend", "fcl");
  ASSERT_EQ(ss->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(pathValid(*ss));  // si->checkMotion is the radius-0.4 FclMotionValidator
}

// A repaired run (the voxel search's path fails the radius-0.8 swept sphere, so solve() blocks
// cells in a copy of the grid) leaves the planner set up after clear(): the next solve(), the
// timed call in ompl::tools::Benchmark, does no setup() work and finds the same path again.
TEST_P(GridPlanners, ClearAfterARepairKeepsTheSetupAndThePath) {
  UrbanSpaceOptions opt;
  opt.uav_radius = 0.8;
  auto ss = createSimpleSetup(test::city25(), opt);
  setStartAndGoal(*ss, {5.5, 5.5, 1.5}, {89.5, 89.5, 1.5});
  const ob::PlannerPtr planner = make(ss->getSpaceInformation());
  ss->setPlanner(planner);
  ss->setup();
  const auto& mv = ss->getSpaceInformation()->getMotionValidator();
  std::vector<std::vector<Eigen::Vector3d>> paths;
  for (int run = 0; run < 2; ++run) {
    planner->clear();
    ss->getProblemDefinition()->clearSolutionPaths();
    mv->resetMotionCounter();
    EXPECT_TRUE(planner->isSetup()) << "run " << run;
    ASSERT_EQ(planner->solve(ob::timedPlannerTerminationCondition(60.0)),
              ob::PlannerStatus::EXACT_SOLUTION);
    // In map mode with the voxel backend only the final check calls the motion validator: a
    // rejected motion means a repair happened.
    ASSERT_GT(mv->getInvalidMotionCount(), 0u) << "run " << run << ": no repair, nothing tested";
    EXPECT_TRUE(pathValid(*ss));
    std::vector<Eigen::Vector3d> w;
    const auto& path = ss->getSolutionPath();
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const double* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>()->values;
      w.emplace_back(v[0], v[1], v[2]);
    }
    paths.push_back(std::move(w));
  }
  ASSERT_EQ(paths[0].size(), paths[1].size());
  for (std::size_t i = 0; i < paths[0].size(); ++i) EXPECT_EQ(paths[0][i], paths[1][i]) << i;
}

INSTANTIATE_TEST_SUITE_P(Both, GridPlanners, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<std::size_t>& i) {
                           return planners()[i.param].first;
                         });

// ImprovedAStar defaults to the fast preset (SearchParams::fast()); the paper's configuration is
// one setting away (preset = paper: SearchParams::paper(), the field defaults of SearchParams).
TEST(ImprovedAStarPreset, DefaultIsFastAndPaperIsOneSettingAway) {
  auto ss = citySetup();
  auto planner = std::make_shared<ImprovedAStar>(ss->getSpaceInformation());
  std::string v;
  ASSERT_TRUE(planner->params().getParam("preset", v));
  EXPECT_EQ(v, "fast");
  EXPECT_EQ(planner->getStride(), 2);
  EXPECT_TRUE(planner->getRefine());
  EXPECT_TRUE(planner->params().setParam("preset", "paper"));
  EXPECT_DOUBLE_EQ(planner->getAlpha(), 1.5);
  EXPECT_DOUBLE_EQ(planner->getBeta(), 1.5);
  EXPECT_DOUBLE_EQ(planner->getAlphaMax(), 1.5);
  EXPECT_DOUBLE_EQ(planner->getBetaMin(), 1.0);
  EXPECT_EQ(planner->getStride(), 1);
  EXPECT_FALSE(planner->getRefine());
  EXPECT_EQ(planner->getPreset(), "paper");
  // SearchParams{} stays the paper's (what the Table 1 and the paper's tests build on).
  const SearchParams d{}, p = SearchParams::paper();
  EXPECT_EQ(d.alpha0, 1.5);
  EXPECT_EQ(d.beta0, 1.5);
  EXPECT_EQ(d.stride, 1);
  EXPECT_FALSE(d.refine);
  EXPECT_EQ(p.alpha_max, d.alpha_max);
  EXPECT_EQ(SearchParams::improved().beta_min, p.beta_min);
  // The default solves city25 as the search core's fast preset does, the paper preset as paper().
  ss->setPlanner(planner);
  ASSERT_EQ(ss->solve(30.0), ob::PlannerStatus::EXACT_SOLUTION);
  GridSearch core(test::city25()->grid);
  const Eigen::Vector3d a(5.5, 5.5, 1.5), b(89.5, 89.5, 1.5);
  EXPECT_EQ(planner->lastResult().expansions, core.plan(a, b, SearchParams::paper()).expansions);
  auto fresh = std::make_shared<ImprovedAStar>(ss->getSpaceInformation());
  ss->setPlanner(fresh);
  ss->clear();
  ASSERT_EQ(ss->solve(30.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(fresh->lastResult().waypoints, core.plan(a, b, SearchParams::fast()).waypoints);
}

// `preset` sets every search parameter of the improved A* at once; it reads back as the preset
// it equals, `custom` once another parameter departs from it; an unknown name throws. The fast
// preset solves city25 the way the search core's SearchParams::fast() does.
TEST(ImprovedAStarPreset, SetsTheSearchParametersAtOnce) {
  auto ss = citySetup();
  auto planner = std::make_shared<ImprovedAStar>(ss->getSpaceInformation());
  planner->setPreset("paper");
  EXPECT_EQ(planner->getPreset(), "paper");
  EXPECT_TRUE(planner->params().setParam("preset", "fast"));
  EXPECT_EQ(planner->getStride(), 2);
  EXPECT_DOUBLE_EQ(planner->getBeta(), 1.2);
  EXPECT_DOUBLE_EQ(planner->getBetaMin(), 1.2);
  EXPECT_DOUBLE_EQ(planner->getAlphaMax(), 1.0);
  EXPECT_TRUE(planner->getRefine());
  EXPECT_EQ(planner->getPreset(), "fast");
  planner->setPreset("precise");
  EXPECT_DOUBLE_EQ(planner->getBeta(), 1.1);
  EXPECT_EQ(planner->getPreset(), "precise");
  planner->setBeta(1.25);
  EXPECT_EQ(planner->getPreset(), "custom");
  EXPECT_THROW(planner->setPreset("quick"), ompl::Exception);
  EXPECT_DOUBLE_EQ(planner->getBeta(), 1.25);  // unchanged by the refused name

  planner->setPreset("fast");
  ss->setPlanner(planner);
  ASSERT_EQ(ss->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  GridSearch core(test::city25()->grid);
  const SearchResult ref = core.plan({5.5, 5.5, 1.5}, {89.5, 89.5, 1.5}, SearchParams::fast());
  EXPECT_EQ(planner->lastResult().waypoints, ref.waypoints);
  EXPECT_EQ(planner->lastResult().expansions, ref.expansions);
}

// Each planner runs its algorithm by name: GridAStar the traditional A*, ImprovedAStar the
// improved A* (whatever its preset). GridAStar does not read the weights; an improved-only
// switch turned on there is refused when it solves (the contradiction named), where
// ImprovedAStar takes it.
TEST(GridPlannerAlgorithm, EachPlannerRunsItsNamedAlgorithm) {
  auto ss = cityShortSetup();
  const auto si = ss->getSpaceInformation();
  const Eigen::Vector3d a(5.5, 5.5, 1.5), b = freeNear({45.5, 40.5, 1.5});
  GridSearch core(test::city25()->grid);
  const SearchResult ref = core.plan(a, b, SearchParams::traditional());
  ASSERT_TRUE(ref.solved());

  auto astar = std::make_shared<GridAStar>(si);
  EXPECT_EQ(astar->algorithm(), SearchAlgorithm::TraditionalAStar);
  EXPECT_EQ(astar->searchParams().algorithm, SearchAlgorithm::TraditionalAStar);
  auto improved = std::make_shared<ImprovedAStar>(si);
  EXPECT_EQ(improved->algorithm(), SearchAlgorithm::ImprovedAStar);
  for (const char* preset : {"paper", "fast", "precise"}) {
    improved->setPreset(preset);
    EXPECT_EQ(improved->algorithm(), SearchAlgorithm::ImprovedAStar) << preset;
  }

  // The weights are declared but not read: the same path and expansions as the core's.
  EXPECT_TRUE(astar->params().setParam("alpha", "3"));
  EXPECT_TRUE(astar->params().setParam("beta", "2"));
  EXPECT_TRUE(astar->params().setParam("beta_min", "0.5"));
  ss->setPlanner(astar);
  ASSERT_EQ(ss->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(astar->lastResult().waypoints, ref.waypoints);
  EXPECT_EQ(astar->lastResult().expansions, ref.expansions);

  // Improved-only switches: refused by GridAStar, taken by ImprovedAStar.
  const std::pair<const char*, const char*> bad[] = {
      {"adaptive_weights", "1"}, {"line_of_sight", "lazy"}, {"line_of_sight", "eager"},
      {"stride", "2"}};
  for (const auto& [name, value] : bad) {
    auto s2 = cityShortSetup();
    auto p = std::make_shared<GridAStar>(s2->getSpaceInformation());
    EXPECT_TRUE(p->params().setParam(name, value)) << name;
    s2->setPlanner(p);
    try {
      s2->solve(10.0);
      ADD_FAILURE() << name << " = " << value << " was not refused";
    } catch (const ompl::Exception& e) {
      EXPECT_NE(std::string(e.what()).find("traditional A*"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    auto s3 = cityShortSetup();
    auto q = std::make_shared<ImprovedAStar>(s3->getSpaceInformation());
    EXPECT_TRUE(q->params().setParam(name, value)) << name;
    s3->setPlanner(q);
    EXPECT_EQ(s3->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION) << name << " = " << value;
  }

  // ImprovedAStar with every pop-changing ingredient off keeps its name and finds what the
  // traditional A* finds (the same loop answers both).
  auto s4 = cityShortSetup();
  auto plain = std::make_shared<ImprovedAStar>(s4->getSpaceInformation());
  for (const auto& [name, value] : {std::pair<const char*, const char*>{"adaptive_weights", "0"},
                                    {"line_of_sight", "off"}, {"stride", "1"},
                                    {"shortcut", "0"}, {"refine", "0"}})
    EXPECT_TRUE(plain->params().setParam(name, value)) << name;
  EXPECT_EQ(plain->algorithm(), SearchAlgorithm::ImprovedAStar);
  EXPECT_EQ(plain->getPreset(), "custom");
  s4->setPlanner(plain);
  ASSERT_EQ(s4->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(plain->lastResult().waypoints, ref.waypoints);
  EXPECT_EQ(plain->lastResult().expansions, ref.expansions);
}

}  // namespace
}  // namespace skyplan
