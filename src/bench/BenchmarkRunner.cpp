#include "skyplan/bench/BenchmarkRunner.h"

#include "BenchProblem.h"
#include "GuardedPlanner.h"
#include "PlannerArenaLog.h"
#include "RunEvents.h"
#include "SavedPaths.h"
#include "Statistics.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/ompl/UrbanSpace.h"

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <filesystem>

namespace skyplan {

using namespace planbench;

namespace {

/// The report's fields known before anything runs.
BenchmarkReport startReport(const BenchmarkConfig& config) {
  BenchmarkReport report;
  report.config_file = config.file;
  report.settings = config.benchmark;
  report.objective = config.problem.objective;
  report.experiment = config.problem.name.empty()
                          ? std::filesystem::path(config.file).stem().string()
                          : config.problem.name;
  return report;
}

/// OMPL's seed can be set once per process, before any sampling (later calls only complain).
void seedOmplOnce(const BenchmarkSettings& settings) {
  static bool seeded = false;
  if (settings.seed && !seeded) {
    ompl::RNG::setSeed(*settings.seed);
    seeded = true;
  }
}

/// Quiets OMPL (LOG_WARN) while the figures are collected (Benchmark silences it during runs
/// anyway); restores its log level when it goes.
class QuietOmpl {
 public:
  QuietOmpl() : level_(ompl::msg::getLogLevel()) { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
  ~QuietOmpl() { ompl::msg::setLogLevel(level_); }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;

 private:
  ompl::msg::LogLevel level_;
};

}  // namespace

BenchmarkReport runBenchmark(const BenchmarkConfig& config, const RunOptions& options) {
  const auto wallStart = std::chrono::steady_clock::now();
  const PlannerRegistry defaultRegistry =
      options.registry ? PlannerRegistry() : skyplanPlannerRegistry();
  const PlannerRegistry& registry = options.registry ? *options.registry : defaultRegistry;
  BenchmarkReport report = startReport(config);
  seedOmplOnce(config.benchmark);
  const QuietOmpl quiet;

  // 1. Every planner's parameters, checked before the map is built (fast failure, file:line).
  instantiatePlanners(config, registry, makeProbeSpaceInformation());
  // The output folder: created, probed and locked now, so that a read-only or full disk, or a
  // second planbench on the same folder, fails before any work instead of after every run.
  const std::filesystem::path outDir(config.benchmark.output);
  const OutputFolderLock outputLock(outDir.string(), "planbench");
  report.log_path = (outDir / (safeName(report.experiment) + ".log")).string();

  // 2. The map, its start and goal, and the one space information every planner shares.
  const BenchProblem problem = buildBenchProblem(config, options.progress);
  report.map_description = problem.map->description;
  report.map_build_seconds = problem.map->build_seconds;
  report.map_warnings = problem.map->warnings;
  // export_paths: a geographic format needs the map's CRS (the map's own, e.g. CityJSON's, counts),
  // so it is refused here, before any run, with the reason writeMission would give.
  if (!problem.map->georef.georeferenced())
    for (const ExportFormat f : config.benchmark.export_paths)
      if (needsGeo(f))
        throw ConfigError(config.file, config.benchmark.export_paths_line,
                          std::string("key 'benchmark.export_paths'") +
                              (config.benchmark.export_paths_from_cli ? " (from the command line)"
                                                                      : "") +
                              ": " + missingGeoReason(f));
  ompl::geometric::SimpleSetup ss(problem.si);
  ss.setOptimizationObjective(problem.objective);
  setStartAndGoal(ss, problem.start, problem.goal);

  // 3. The planners, each behind the crash guard, in one Benchmark.
  std::vector<PlannerInstance> instances = instantiatePlanners(config, registry, problem.si);
  ss.setup();  // SimpleSetup picks a planner of its own here; Benchmark never runs it
  guardPlanners(instances, ss.getProblemDefinition(), options.stop, config.benchmark.time_limit);
  SkyplanBenchmark bench(ss, report.experiment);
  for (const auto& inst : instances) bench.addPlanner(inst.planner);
  recordProblem(bench, config, problem);

  // 4. The runs, and the figures of each.
  RunEvents runs(bench, ss, problem, config, options, instances, report.log_path);
  runs.run(report);

  // 5. The outputs, each written atomically (into the folder locked above).
  writeFinalLog(bench, report);
  report.planners = runs.takeResults();
  if (config.benchmark.save_paths != SavePaths::None && !report.log_path.empty()) {
    report.scene_path = (outDir / (safeName(report.experiment) + ".scene.json")).string();
    writeSavedPaths(report.scene_path, config, *problem.map, problem.start, problem.goal,
                    report.planners);
  }
  if (!config.benchmark.export_paths.empty() && !report.log_path.empty())
    writeExportedPaths((outDir / "paths").string(), config, report.experiment, *problem.map,
                       report.planners, report.exported_paths, report.export_warnings);
  summarizeReport(report);
  report.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  return report;
}

}  // namespace skyplan
