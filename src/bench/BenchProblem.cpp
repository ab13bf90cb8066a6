#include "BenchProblem.h"

#include "skyplan/config/Numbers.h"
#include "skyplan/ompl/FiniteSafetyCostObjective.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapSource.h"

#include <ompl/config.h>

namespace skyplan {
namespace planbench {

namespace ob = ompl::base;

std::string pointText(const Eigen::Vector3d& p) {
  return formatNumber(p.x()) + " " + formatNumber(p.y()) + " " + formatNumber(p.z());
}

BenchProblem buildBenchProblem(const BenchmarkConfig& config, std::ostream* progress) {
  BenchProblem b;
  // The config file's own start and goal (a generated map keeps them free and says so).
  b.map = std::make_shared<UrbanMap>(buildConfigMap(config.map, config.problem));
  const UrbanMap& map = *b.map;
  // Say at once what the map source skipped, before the (long) benchmark starts.
  if (progress)
    for (const std::string& w : map.warnings) *progress << "planbench: warning: " << w << "\n";
  b.start = resolveProblemStart(config.problem, map);  // x/y/z or WGS84 ([problem] start.lat)
  b.goal = resolveProblemGoal(config.problem, map);

  UrbanSpaceOptions spaceOptions;
  spaceOptions.objective = config.problem.objective;
  spaceOptions.uav_radius = config.vehicle.uav_radius;  // [vehicle] uav_radius
  b.si = createSpaceInformation(b.map, spaceOptions);
  b.checker = std::dynamic_pointer_cast<OctoMapValidityChecker>(b.si->getStateValidityChecker());
  if (!b.checker) throw BenchmarkError("the space information has no skyplan validity checker");
  b.objective = config.problem.objective == "flight_cost"
                    ? std::make_shared<FiniteSafetyCostObjective>(b.si, b.map, spaceOptions.gamma)
                    : createObjective(b.si, b.map, spaceOptions);
  // Threshold 0: no cost satisfies it, so anytime planners use their whole time limit.
  b.objective->setCostThreshold(ob::Cost(0.0));
  b.gamma = config.problem.objective == "flight_cost" ? spaceOptions.gamma : 1.0;

  // The search core's rule for a start and goal, with its message, as `skyplan plan` gives it
  // (outside the map, inside an obstacle, on an obstacle's face): a cancelled query checks them
  // first, then stops at its first poll (a few hundred expansions).
  {
    GridSearch endpoints(map.grid);
    SearchLimits stop;
    stop.cancel = [] { return true; };
    const SearchResult r = endpoints.plan(b.start, b.goal, SearchParams::traditional(), stop);
    if (r.status == SearchStatus::InvalidStart || r.status == SearchStatus::InvalidGoal)
      throw BenchmarkError(config.file + ": " + r.message);
  }
  auto pointIssue = [&](const Eigen::Vector3d& p) -> std::string {
    if (!map.grid.contains(p)) return "is outside the map";
    if (!b.checker->isValidPoint(p)) return "is inside an obstacle";
    return "";
  };
  if (const std::string s = pointIssue(b.start); !s.empty())
    throw BenchmarkError(config.file + ": start (" + pointText(b.start) + ") " + s);
  if (const std::string s = pointIssue(b.goal); !s.empty())
    throw BenchmarkError(config.file + ": goal (" + pointText(b.goal) + ") " + s);
  return b;
}

void recordProblem(SkyplanBenchmark& bench, const BenchmarkConfig& config,
                   const BenchProblem& problem) {
  const UrbanMap& map = *problem.map;
  const MapConfig& mc = map.config;
  bench.addExperimentParameter("map_source", "TEXT", mc.source);
  bench.addExperimentParameter("map_description", "TEXT", map.description);
  bench.addExperimentParameter(
      "map_size", "TEXT",
      std::to_string(map.grid.nx()) + "x" + std::to_string(map.grid.ny()) + "x" +
          std::to_string(map.grid.nz()));
  bench.addExperimentParameter("map_resolution", "REAL", formatNumber(map.grid.resolution(), 10));
  bench.addExperimentParameter("map_density", "REAL", formatNumber(map.density, 10));
  bench.addExperimentParameter("uav_radius", "REAL", formatNumber(config.vehicle.uav_radius, 10));
  bench.addExperimentParameter("map_target_density", "REAL", formatNumber(mc.density, 10));
  bench.addExperimentParameter("map_seed", "INTEGER", std::to_string(mc.seed));
  bench.addExperimentParameter("map_buffer", "REAL", formatNumber(mc.buffer, 10));
  bench.addExperimentParameter("ompl_version", "INTEGER", std::to_string(OMPL_VERSION_VALUE));
  bench.addExperimentParameter("objective", "TEXT", config.problem.objective);
  bench.addExperimentParameter("start", "TEXT", pointText(problem.start));
  bench.addExperimentParameter("goal", "TEXT", pointText(problem.goal));
  bench.addExperimentParameter("simplify", "TEXT", toString(config.benchmark.simplify));
}

}  // namespace planbench
}  // namespace skyplan
