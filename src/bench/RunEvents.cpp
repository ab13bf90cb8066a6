#include "RunEvents.h"

#include "GuardedPlanner.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/ompl/GridPlanner.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>
#include <ompl/util/Time.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace skyplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

const std::vector<std::string>& bestCostProgressProperties() {
  static const std::vector<std::string> names{"best cost REAL", "best cost DOUBLE"};
  return names;
}

namespace planbench {

namespace {

/// Thrown from the pre-run event to leave Benchmark::benchmark() on a stop request (not a
/// std::runtime_error, which Benchmark would catch and report, then go on).
struct BenchmarkStopped {};

double toDouble(const std::string& s) {
  try {
    std::size_t pos = 0;
    const double v = std::stod(s, &pos);
    return v;
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

RunEvents::RunEvents(SkyplanBenchmark& bench, og::SimpleSetup& ss, const BenchProblem& problem,
                     const BenchmarkConfig& config, const RunOptions& options,
                     const std::vector<PlannerInstance>& instances, const std::string& log_path)
    : bench_(bench), ss_(ss), problem_(problem), config_(config), options_(options),
      log_path_(log_path), results_(instances.size()),
      progress_(options.progress, options.progress_in_place,
                instances.size() * config.benchmark.run_count, config.benchmark.time_limit),
      runs_started_(instances.size(), 0), last_checkpoint_(std::chrono::steady_clock::now()) {
  for (std::size_t i = 0; i < instances.size(); ++i) {
    results_[i].type = instances[i].spec.type;
    results_[i].label = instances[i].label;
    results_[i].grid_planner =
        dynamic_cast<const GridPlanner*>(&unwrap(instances[i].planner)) != nullptr;
    index_of_[instances[i].planner.get()] = i;
  }
}

bool RunEvents::stopRequested() const { return options_.stop && options_.stop->load() != 0; }

void RunEvents::run(BenchmarkReport& report) {
  bench_.setPreRunEvent([this](const ob::PlannerPtr& planner) { preRun(planner); });
  bench_.setPostRunEvent([this](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
    postRun(planner, run);
  });
  const BenchmarkSettings& s = config_.benchmark;
  ot::Benchmark::Request request;
  request.maxTime = omplTimeLimit(s.time_limit);  // no int64 overflow in OMPL
  request.maxMem = s.mem_limit;
  request.runCount = s.run_count;
  request.timeBetweenUpdates = s.update_interval;
  request.displayProgress = false;  // planbench's own display goes to stderr, not stdout
  request.saveConsoleOutput = false;
  request.simplify = false;  // done in the post-run event for every planner (see the header)
  // OMPL silences its output handler during the runs and restores it at the end; a stop
  // leaves benchmark() early, so the handler is restored here.
  ompl::msg::OutputHandler* const outputHandler = ompl::msg::getOutputHandler();
  try {
    bench_.benchmark(request);
  } catch (const BenchmarkStopped&) {
    ompl::msg::useOutputHandler(outputHandler);
    if (checkpoint_error_) std::rethrow_exception(checkpoint_error_);
  } catch (...) {
    ompl::msg::useOutputHandler(outputHandler);
    throw;
  }
  report.runs_planned = results_.size() * s.run_count;
  report.runs_done = runs_done_;
  report.interrupted = stopRequested();
  if (report.interrupted) {
    std::vector<std::size_t> keep;
    for (const auto& r : results_) keep.push_back(r.runs.size());
    bench_.truncateRuns(keep);
    progress_.interrupted(runs_done_, report.runs_planned);
  } else {
    progress_.finish();
  }
  bench_.sanitizePropertyNames();
  collectProgress();
}

void RunEvents::preRun(const ob::PlannerPtr& planner) {
  const std::size_t i = index_of_.at(planner.get());
  if (stopRequested()) throw BenchmarkStopped{};
  if (options_.runs_started) options_.runs_started->store(true);
  const auto now = std::chrono::steady_clock::now();
  if (runs_done_ > runs_checkpointed_ &&
      (runs_started_[i] == 0 || now - last_checkpoint_ >= std::chrono::seconds(1))) {
    try {
      writeFileAtomically(log_path_, bench_.partialLogText());
    } catch (const OutputError&) {
      // E.g. the disk filled up: stop now rather than run on to a log that cannot be written.
      checkpoint_error_ = std::current_exception();
      throw BenchmarkStopped{};
    }
    runs_checkpointed_ = runs_done_;
    last_checkpoint_ = std::chrono::steady_clock::now();
  }
  progress_.run(results_[i].label, runs_started_[i]++, config_.benchmark.run_count, i,
                results_.size());
  static_cast<GuardedPlanner&>(*planner).startClock();  // last: the run starts next
}

void RunEvents::postRun(const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
  const std::size_t i = index_of_.at(planner.get());
  if (stopRequested()) return;  // cut short: dropped from the figures and the log
  RunFigures f;
  f.time = toDouble(run["time REAL"]);
  f.solved = ss_.haveExactSolutionPath();
  if (const auto* grid = dynamic_cast<const GridPlanner*>(&unwrap(planner))) {
    f.expansions = grid->lastResult().expansions;
    f.los_checks = grid->lastResult().los_checks;
    f.search_seconds = grid->lastResult().planning_seconds;
    run["search time REAL"] = formatNumber(f.search_seconds, 10);
  } else {
    f.expansions = static_cast<std::size_t>(std::max(0.0, toDouble(run["graph states INTEGER"])));
    const auto& mv = problem_.si->getMotionValidator();
    f.los_checks = mv->getValidMotionCount() + mv->getInvalidMotionCount();
  }
  run["expansions INTEGER"] = std::to_string(f.expansions);
  run["line of sight checks INTEGER"] = std::to_string(f.los_checks);
  if (ss_.haveSolutionPath()) pathFigures(f, run);
  results_[i].runs.push_back(std::move(f));
  ++runs_done_;
}

void RunEvents::pathFigures(RunFigures& f, ot::Benchmark::RunProperties& run) {
  f.approximate = !f.solved;
  const og::PathGeometric& path = ss_.getSolutionPath();
  f.waypoints = toWaypoints(path);
  f.metrics = computePathMetrics(problem_.map->grid, f.waypoints, problem_.gamma,
                                 &problem_.checker->distanceField());
  f.objective_cost = path.cost(problem_.objective).value();
  run["flight cost REAL"] = formatNumber(f.metrics.flight_cost, 12);
  run["safety cost REAL"] = formatNumber(f.metrics.safety_cost, 12);
  run["solution cost REAL"] = formatNumber(f.objective_cost, 12);
  run["path nodes INTEGER"] = std::to_string(f.metrics.path_nodes);
  run["direction changes INTEGER"] = std::to_string(f.metrics.turns);
  run["total turn angle REAL"] = formatNumber(f.metrics.total_turn_deg, 10);
  run["largest turn angle REAL"] = formatNumber(f.metrics.max_turn_deg, 10);
  run["smallest clearance REAL"] = formatNumber(f.metrics.min_clearance, 10);
  if (config_.benchmark.simplify != Simplify::Off && f.solved) simplifiedFigures(f, path, run);
}

void RunEvents::simplifiedFigures(RunFigures& f, const og::PathGeometric& path,
                                  ot::Benchmark::RunProperties& run) {
  const Simplify mode = config_.benchmark.simplify;
  // The simplifier on a copy, the same for every planner (see the header).
  og::PathGeometric copy(path);
  const auto t0 = ompl::time::now();
  simplifyPath(copy, mode, ss_.getProblemDefinition()->getGoal(), problem_.objective,
               ob::timedPlannerTerminationCondition(std::min(1.0, config_.benchmark.time_limit)));
  const double used = ompl::time::seconds(ompl::time::now() - t0);
  const std::vector<Eigen::Vector3d> pts = toWaypoints(copy);
  const PathMetrics sm = computePathMetrics(problem_.map->grid, pts, problem_.gamma,
                                            &problem_.checker->distanceField());
  f.simplified = true;
  f.simplified_flight_cost = sm.flight_cost;
  f.simplified_nodes = sm.path_nodes;
  const std::string label = simplifiedLabel(mode);  // "length-simplified", ...
  const std::string stem = mode == Simplify::Cost ? "cost" : "length";
  run[stem + "-simplification time REAL"] = formatNumber(used, 10);
  run[label + " solution length REAL"] = formatNumber(copy.length(), 12);
  run[label + " solution smoothness REAL"] = formatNumber(copy.smoothness(), 10);
  run[label + " solution clearance REAL"] = formatNumber(copy.clearance(), 10);
  run[label + " solution segments INTEGER"] = std::to_string(copy.getStateCount() - 1);
  run[label + " correct solution BOOLEAN"] = copy.check() ? "1" : "0";
  run[label + " flight cost REAL"] = formatNumber(sm.flight_cost, 12);
  run[label + " path nodes INTEGER"] = std::to_string(sm.path_nodes);
}

void RunEvents::collectProgress() {
  const auto& exp = bench_.getRecordedExperimentData();
  for (std::size_t i = 0; i < exp.planners.size() && i < results_.size(); ++i) {
    const auto& data = exp.planners[i].runsProgressData;
    for (std::size_t r = 0; r < data.size() && r < results_[i].runs.size(); ++r) {
      for (const auto& sample : data[r]) {
        const auto t = sample.find("time REAL");
        auto c = sample.end();
        for (const std::string& name : bestCostProgressProperties())
          if (c == sample.end()) c = sample.find(name);
        if (t == sample.end() || c == sample.end()) continue;
        const double cost = toDouble(c->second);
        if (std::isfinite(cost)) results_[i].runs[r].progress.emplace_back(toDouble(t->second), cost);
      }
    }
  }
}

}  // namespace planbench
}  // namespace skyplan
