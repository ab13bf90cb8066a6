#pragma once
// Private to the bench area: the problem every planner of a planbench run shares.
#include "PlannerArenaLog.h"

#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/OctoMapValidityChecker.h"

#include <Eigen/Core>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>

#include <memory>
#include <ostream>
#include <string>

namespace skyplan {
namespace planbench {

/// The map, its start and goal, the one space information every planner is created on and the
/// objective every run is judged by.
struct BenchProblem {
  std::shared_ptr<UrbanMap> map;
  Eigen::Vector3d start, goal;
  ompl::base::SpaceInformationPtr si;
  std::shared_ptr<OctoMapValidityChecker> checker;
  ompl::base::OptimizationObjectivePtr objective;
  double gamma = 1.0;  ///< of the flight cost in the path figures (1 for `length`)
};

/// Builds the map (its warnings go to `progress` at once, unless it is nullptr), resolves the
/// config file's start and goal, creates the space information and the objective (`flight_cost`:
/// FiniteSafetyCostObjective; cost threshold 0), and checks start and goal as `skyplan plan` does.
/// Throws MapError / GridError for a map that cannot be built, BenchmarkError for an invalid
/// start or goal.
BenchProblem buildBenchProblem(const BenchmarkConfig& config, std::ostream* progress);

/// The experiment parameters of the log: the map's source, size, resolution, density, seed,
/// buffer, the vehicle, the problem, the objective and OMPL_VERSION_VALUE.
void recordProblem(SkyplanBenchmark& bench, const BenchmarkConfig& config,
                   const BenchProblem& problem);

/// "x y z", six significant digits each.
std::string pointText(const Eigen::Vector3d& p);

}  // namespace planbench
}  // namespace skyplan
