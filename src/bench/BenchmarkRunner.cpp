#include "skyplan/bench/BenchmarkRunner.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/GridPlanner.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/OctoMapValidityChecker.h"
#include "skyplan/ompl/SafetyCostObjective.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/io/SceneFile.h"
#include "skyplan/source/MapSource.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

namespace skyplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

namespace {

std::string num(double v, int precision = 6) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

/// ompl::tools::Benchmark with two repairs for the log: property names reach SQL as column
/// names in ompl_benchmark_statistics, so characters other than letters, digits, '_' and ' '
/// (e.g. "line-of-sight checks") become spaces; and OMPL 1.5.2 writes an empty OMPL_VERSION,
/// so the first line gets the version from OMPL_VERSION_VALUE.
class SkyplanBenchmark : public ot::Benchmark {
 public:
  using ot::Benchmark::Benchmark;

  void sanitizePropertyNames() {
    for (auto& planner : exp_.planners) {
      for (auto& run : planner.runs) run = sanitized(run);
      for (auto& name : planner.progressPropertyNames) name = sanitizeName(name);
      for (auto& runProgress : planner.runsProgressData)
        for (auto& sample : runProgress) sample = sanitized(sample);
    }
  }

  bool saveResultsToStream(std::ostream& out) const override {
    std::ostringstream text;
    if (!ot::Benchmark::saveResultsToStream(text)) return false;
    std::string s = text.str();
    const std::string empty = "OMPL version \n";
    if (s.compare(0, empty.size(), empty) == 0) {
      s = "OMPL version " + omplVersionString() + "\n" + s.substr(empty.size());
    }
    out << s;
    return out.good();
  }

  /// The log text as saveResultsToStream writes it ("" when OMPL has nothing to save).
  std::string logText() {
    sanitizePropertyNames();  // idempotent; Benchmark only appends runs
    std::ostringstream text;
    return saveResultsToStream(text) ? text.str() : std::string();
  }

  /// The log of the runs done so far, while benchmark() is still running.
  std::string partialLogText() {
    exp_.totalDuration = ompl::time::seconds(ompl::time::now() - exp_.startTime);
    return logText();
  }

  /// Keeps the first keep[i] runs of planner i (drops a run cut short by a stop request).
  void truncateRuns(const std::vector<std::size_t>& keep) {
    for (std::size_t i = 0; i < exp_.planners.size() && i < keep.size(); ++i) {
      auto& p = exp_.planners[i];
      if (p.runs.size() > keep[i]) p.runs.resize(keep[i]);
      if (p.runsProgressData.size() > keep[i]) p.runsProgressData.resize(keep[i]);
    }
  }

  static std::string omplVersionString() {
    const int v = OMPL_VERSION_VALUE;
    return std::to_string(v / 1000000) + "." + std::to_string(v / 1000 % 1000) + "." +
           std::to_string(v % 1000);
  }

 private:
  static std::string sanitizeName(const std::string& name) {
    std::string out = name;
    for (char& c : out)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != ' ') c = ' ';
    return out;
  }
  static std::map<std::string, std::string> sanitized(const std::map<std::string, std::string>& m) {
    std::map<std::string, std::string> out;
    for (const auto& [k, v] : m) out[sanitizeName(k)] = v;
    return out;
  }
};

/// Progress display: one line per planner switch, or an in-place line per run on a terminal.
class ProgressLine {
 public:
  ProgressLine(std::ostream* os, bool inPlace, std::size_t total, double timeLimit)
      : os_(os), in_place_(inPlace), total_(total), time_limit_(timeLimit),
        start_(std::chrono::steady_clock::now()) {}

  void run(const std::string& planner, unsigned run, unsigned runs, std::size_t index,
           std::size_t planners) {
    ++done_;
    if (!os_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double worst = double(total_ - done_ + 1) * time_limit_;
    std::ostringstream line;
    line << "planbench: [" << std::setw(3) << int(100.0 * double(done_ - 1) / double(total_))
         << "%] planner " << index + 1 << "/" << planners << " " << planner << ", run "
         << run + 1 << "/" << runs << "  (" << std::fixed << std::setprecision(1) << elapsed
         << " s elapsed, at most " << worst << " s left)";
    if (in_place_) {
      *os_ << "\r" << line.str() << "\x1b[K" << std::flush;
    } else if (run == 0) {
      *os_ << line.str() << "\n" << std::flush;
    }
  }

  void finish() {
    if (!os_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::ostringstream line;
    line << "planbench: [100%] " << total_ << " runs in " << std::fixed << std::setprecision(1)
         << elapsed << " s";
    if (in_place_) *os_ << "\r" << line.str() << "\x1b[K\n" << std::flush;
    else *os_ << line.str() << "\n" << std::flush;
  }

 private:
  std::ostream* os_;
  bool in_place_;
  std::size_t total_, done_ = 0;
  double time_limit_;
  std::chrono::steady_clock::time_point start_;
};

double toDouble(const std::string& s) {
  try {
    std::size_t pos = 0;
    const double v = std::stod(s, &pos);
    return v;
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

std::string pointText(const Eigen::Vector3d& p) {
  return num(p.x()) + " " + num(p.y()) + " " + num(p.z());
}

std::string safeName(const std::string& name) {
  std::string out;
  for (char c : name)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c
                                                                                           : '_';
  return out.empty() ? std::string("planbench") : out;
}

/// save_paths: every solved run (all) or each planner's cheapest one (shortest) as a scene file.
void writeSavedPaths(const std::string& path, const BenchmarkConfig& config, const UrbanMap& map,
                     const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     const std::vector<PlannerResult>& results) {
  std::vector<ScenePath> paths;
  auto add = [&](const PlannerResult& p, const RunFigures& r) {
    ScenePath sp;
    sp.planner = p.label;
    sp.status = "solved";
    sp.waypoints = r.waypoints;
    sp.metrics = r.metrics;
    sp.planning_seconds = r.time;
    sp.expansions = r.expansions;
    sp.los_checks = r.los_checks;
    paths.push_back(std::move(sp));
  };
  for (const auto& p : results) {
    const RunFigures* best = nullptr;
    for (const auto& r : p.runs) {
      if (!r.solved) continue;
      if (config.benchmark.save_paths == SavePaths::All) add(p, r);
      else if (!best || r.metrics.flight_cost < best->metrics.flight_cost) best = &r;
    }
    if (best) add(p, *best);
  }
  writeScene(path, map, config.file, start, goal, paths);
}

/// The flight cost for the benchmark: SafetyCostObjective, except that a blocked motion costs a
/// large finite amount (kBlockedMotionCost + its length) instead of +infinity. Lazy planners
/// (LazyPRM*) weigh roadmap edges before checking them; with infinite weights their graph
/// search cannot route through an unchecked edge and OMPL 1.5.2's LazyPRM throws "Could not
/// find solution path". No valid path contains a blocked motion, so solution costs are the same.
class BenchFlightCostObjective : public SafetyCostObjective {
 public:
  static constexpr double kBlockedMotionCost = 1e9;
  using SafetyCostObjective::SafetyCostObjective;
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const ob::Cost c = SafetyCostObjective::motionCost(s1, s2);
    if (std::isfinite(c.value())) return c;
    return ob::Cost(kBlockedMotionCost + si_->distance(s1, s2));
  }
};

/// Runs a planner and turns any exception its solve() throws into a CRASH status. OMPL 1.5.2's
/// Benchmark aborts the process (a joinable progress thread is destroyed) when a planner with
/// progress properties throws; behind this guard the run is logged as crashed instead.
/// Parameters and progress properties are the inner planner's own (shared, not copied).
///
/// The deadline: Benchmark hands solve() a termination condition that a helper thread evaluates
/// only every 0.1 s (Planner::solve(fn, 0.1) in its RunPlanner), so on its own a planner learns
/// of the time limit 0.1 s or more after it passed. The guard adds its own deadline, read from
/// the clock at every check: `time_limit` seconds from startClock() (called at the end of the
/// pre-run event, just before Benchmark starts its "time" clock) or, without that, from the
/// call to solve().
class GuardedPlanner : public ob::Planner {
 public:
  using Clock = std::chrono::steady_clock;
  GuardedPlanner(ob::PlannerPtr inner, const std::atomic<int>* stop, double time_limit)
      : ob::Planner(inner->getSpaceInformation(), inner->getName()), inner_(std::move(inner)),
        stop_(stop), time_limit_(time_limit) {
    specs_ = inner_->getSpecs();
    params_ = inner_->params();
    plannerProgressProperties_ = inner_->getPlannerProgressProperties();
  }
  const ob::PlannerPtr& inner() const { return inner_; }
  const std::string& lastError() const { return last_error_; }
  /// Starts the next solve()'s time limit now.
  void startClock() { clock_start_ = Clock::now(); }

  void setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) override {
    ob::Planner::setProblemDefinition(pdef);
    inner_->setProblemDefinition(pdef);
  }
  void setup() override {
    if (!inner_->isSetup()) inner_->setup();
    ob::Planner::setup();
    setName(inner_->getName());  // e.g. BIT* renames itself kBITstar in setup()
    specs_ = inner_->getSpecs();
    plannerProgressProperties_ = inner_->getPlannerProgressProperties();
  }
  void clear() override {
    ob::Planner::clear();
    inner_->clear();
    last_error_.clear();
  }
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    const Clock::time_point start = clock_start_.value_or(Clock::now());
    clock_start_.reset();
    try {
      const std::atomic<int>* stop = stop_;
      // A limit too long for a clock duration is left to Benchmark's own condition.
      const bool timed = time_limit_ < 1e6;
      const Clock::time_point deadline =
          timed ? start + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(time_limit_))
                : Clock::time_point::max();
      return inner_->solve(ob::PlannerTerminationCondition([&ptc, stop, timed, deadline] {
        return ptc() || (stop && stop->load() != 0) || (timed && Clock::now() >= deadline);
      }));
    } catch (const std::exception& e) {
      last_error_ = e.what();
      OMPL_ERROR("%s: %s", getName().c_str(), e.what());
      return ob::PlannerStatus::CRASH;
    } catch (...) {
      last_error_ = "unknown exception";
      OMPL_ERROR("%s: unknown exception", getName().c_str());
      return ob::PlannerStatus::CRASH;
    }
  }
  void getPlannerData(ob::PlannerData& data) const override { inner_->getPlannerData(data); }

 private:
  ob::PlannerPtr inner_;
  const std::atomic<int>* stop_;
  double time_limit_;
  std::optional<Clock::time_point> clock_start_;
  std::string last_error_;
};

/// Thrown from the pre-run event to leave Benchmark::benchmark() on a stop request (not a
/// std::runtime_error, which Benchmark would catch and report, then go on).
struct BenchmarkStopped {};

const ob::Planner& unwrap(const ob::PlannerPtr& p) {
  if (const auto* g = dynamic_cast<const GuardedPlanner*>(p.get())) return *g->inner();
  return *p;
}

}  // namespace

PlannerRegistry skyplanPlannerRegistry() {
  PlannerRegistry r = PlannerRegistry::ompl();
  r.add("improved_astar",
        "skyplan improved A* (Chen et al.): adaptive weights, safety cost, line of sight, shortcut",
        [](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
          return std::make_shared<ImprovedAStar>(si);
        });
  r.add("astar", "skyplan traditional A* (the paper's baseline), 26-connected grid",
        [](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
          return std::make_shared<GridAStar>(si);
        });
  return r;
}

const std::vector<std::string>& bestCostProgressProperties() {
  static const std::vector<std::string> names{"best cost REAL", "best cost DOUBLE"};
  return names;
}

std::string simplifiedLabel(Simplify mode) {
  switch (mode) {
    case Simplify::Length: return "length-simplified";
    case Simplify::Cost: return "cost-simplified";
    default: return "";
  }
}

void simplifyPath(og::PathGeometric& path, Simplify mode, const ob::GoalPtr& goal,
                  const ob::OptimizationObjectivePtr& objective,
                  const ob::PlannerTerminationCondition& ptc) {
  if (mode == Simplify::Off) return;
  og::PathSimplifier simplifier(path.getSpaceInformation(), goal, objective);
  if (mode == Simplify::Length) {
    simplifier.simplify(path, ptc);
    return;
  }
  // shortcutPath (OMPL 1.5.2) compares the objective's cost of the stretch between two points of
  // the path with that of the straight motion and skips the shortcut when the stretch is cheaper;
  // the objective's motion costs are additive along a segment, so no kept shortcut raises the
  // path's cost. It makes (state count) attempts per call: call it again while that pays.
  double cost = path.cost(objective).value();
  for (unsigned idle = 0; idle < 5 && !ptc;) {
    simplifier.shortcutPath(path);
    const double now = path.cost(objective).value();
    if (now < cost) {
      cost = now;
      idle = 0;
    } else {
      ++idle;
    }
  }
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<PlannerSummary> summarize(const std::vector<PlannerResult>& planners) {
  std::vector<PlannerSummary> out;
  for (const auto& p : planners) {
    PlannerSummary s;
    s.type = p.type;
    s.label = p.label;
    s.runs = p.runs.size();
    std::vector<double> times, costs, lengths, nodes, turns, simplified;
    for (const auto& r : p.runs) {
      if (!r.solved) continue;
      ++s.solved;
      times.push_back(r.time);
      costs.push_back(r.metrics.flight_cost);
      lengths.push_back(r.metrics.length);
      nodes.push_back(double(r.metrics.path_nodes));
      turns.push_back(double(r.metrics.turns));
      if (r.simplified) simplified.push_back(r.simplified_flight_cost);
    }
    s.success_rate = s.runs ? double(s.solved) / double(s.runs) : 0.0;
    if (s.solved) {
      s.median_time = median(times);
      s.best_time = *std::min_element(times.begin(), times.end());
      s.median_cost = median(costs);
      s.best_cost = *std::min_element(costs.begin(), costs.end());
      s.median_length = median(lengths);
      s.median_nodes = median(nodes);
      s.median_turns = median(turns);
      s.median_simplified_cost = median(simplified);
    }
    out.push_back(s);
  }
  return out;
}

ReferenceFigures referenceFigures(const std::vector<PlannerResult>& planners, double timeLimit,
                                  const std::string& label) {
  ReferenceFigures f;
  f.time_limit = timeLimit;
  const PlannerResult* ref = nullptr;
  for (const auto& p : planners)
    if (label.empty() ? p.type == "improved_astar" : p.label == label) {
      ref = &p;
      break;
    }
  if (!ref) return f;
  f.reference_label = ref->label;
  std::vector<double> costs, times;
  for (const auto& r : ref->runs)
    if (r.solved) {
      costs.push_back(r.objective_cost);
      times.push_back(r.time);
    }
  if (costs.empty()) return f;
  f.available = true;
  f.reference_cost = median(costs);
  f.reference_time = median(times);
  std::vector<double> search;
  for (const auto& r : ref->runs)
    if (r.solved) search.push_back(r.search_seconds);
  f.reference_search_time = median(search);
  f.reference_runs = costs.size();
  f.best_cost = std::numeric_limits<double>::infinity();
  for (const auto& p : planners)
    for (const auto& r : p.runs)
      if (r.solved && r.objective_cost < f.best_cost) {
        f.best_cost = r.objective_cost;
        f.best_label = p.label;
      }
  f.gap_percent = 100.0 * (f.reference_cost - f.best_cost) / f.best_cost;
  // The first moment an OMPL planner's best cost is at most improved A*'s: from its "best cost"
  // progress samples, or, where the samples miss it, the end of a run whose path gets there.
  // A relative 1e-9 allows for the rounding of costs printed into the progress samples.
  const double target = f.reference_cost * (1.0 + 1e-9);
  f.reach_time = std::numeric_limits<double>::infinity();
  for (const auto& p : planners) {
    if (p.grid_planner) continue;
    f.ompl_planners += p.runs.empty() ? 0 : 1;
    f.ompl_runs += p.runs.size();
    for (const auto& r : p.runs) {
      double t = std::numeric_limits<double>::infinity();
      for (const auto& [time, cost] : r.progress)
        if (cost <= target) {
          t = time;
          break;
        }
      if (r.solved && r.objective_cost <= target) t = std::min(t, r.time);
      if (t < f.reach_time) {
        f.reach_time = t;
        f.reach_label = p.label;
      }
    }
  }
  f.reached = std::isfinite(f.reach_time);
  f.ceiling = timeLimit / std::max(f.reference_time, 1e-9);
  f.search_ceiling = timeLimit / std::max(f.reference_search_time, 1e-9);
  if (f.reached) {
    f.time_ratio = f.reach_time / std::max(f.reference_time, 1e-9);
    f.near_ceiling = f.time_ratio >= ReferenceFigures::kNearCeiling * f.ceiling;
  } else {
    f.reach_time = 0.0;
  }
  return f;
}

BenchmarkReport runBenchmark(const BenchmarkConfig& config, const RunOptions& options) {
  const auto wallStart = std::chrono::steady_clock::now();
  const PlannerRegistry defaultRegistry =
      options.registry ? PlannerRegistry() : skyplanPlannerRegistry();
  const PlannerRegistry& registry = options.registry ? *options.registry : defaultRegistry;
  BenchmarkReport report;
  report.config_file = config.file;
  report.settings = config.benchmark;
  report.objective = config.problem.objective;
  report.experiment = config.problem.name.empty()
                          ? std::filesystem::path(config.file).stem().string()
                          : config.problem.name;

  // OMPL's seed can be set once per process, before any sampling (later calls only complain).
  static bool seeded = false;
  if (config.benchmark.seed && !seeded) {
    ompl::RNG::setSeed(*config.benchmark.seed);
    seeded = true;
  }
  // Quiet OMPL while the figures are collected (Benchmark silences it during runs anyway).
  const ompl::msg::LogLevel oldLevel = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  struct RestoreLog {
    ompl::msg::LogLevel level;
    ~RestoreLog() { ompl::msg::setLogLevel(level); }
  } restoreLog{oldLevel};

  // 1. Check every planner's parameters before the map is built (fast failure, file:line).
  instantiatePlanners(config, registry, makeProbeSpaceInformation());

  // The output folder: created, probed and locked now, so that a read-only or full disk, or a
  // second planbench on the same folder, fails before any work instead of after every run.
  const std::filesystem::path outDir(config.benchmark.output);
  const OutputFolderLock outputLock(outDir.string(), "planbench");
  report.log_path = (outDir / (safeName(report.experiment) + ".log")).string();

  // 2. The map and the one space information every planner shares.
  // The config file's own start and goal (a generated map keeps them free and says so).
  auto map = std::make_shared<UrbanMap>(buildConfigMap(config.map, config.problem));
  report.map_description = map->description;
  report.map_build_seconds = map->build_seconds;
  report.map_warnings = map->warnings;
  // Say at once what the map source skipped, before the (long) benchmark starts.
  if (options.progress)
    for (const std::string& w : map->warnings) *options.progress << "planbench: warning: " << w << "\n";
  const Eigen::Vector3d start = resolveProblemPoint(config.problem, *map, config.problem.start);
  const Eigen::Vector3d goal = resolveProblemPoint(config.problem, *map, config.problem.goal);

  UrbanSpaceOptions spaceOptions;
  spaceOptions.objective = config.problem.objective;
  spaceOptions.uav_radius = config.vehicle.uav_radius;  // [vehicle] uav_radius
  ob::SpaceInformationPtr si = createSpaceInformation(map, spaceOptions);
  auto checker = std::dynamic_pointer_cast<OctoMapValidityChecker>(si->getStateValidityChecker());
  if (!checker) throw BenchmarkError("the space information has no skyplan validity checker");
  ob::OptimizationObjectivePtr objective =
      config.problem.objective == "flight_cost"
          ? std::make_shared<BenchFlightCostObjective>(si, map, spaceOptions.gamma)
          : createObjective(si, map, spaceOptions);
  // Threshold 0: no cost satisfies it, so anytime planners use their whole time limit.
  objective->setCostThreshold(ob::Cost(0.0));

  // The search core's rule for a start and goal, with its message, as `skyplan plan` gives it
  // (outside the map, inside an obstacle, on an obstacle's face): a cancelled query checks them
  // first, then stops at its first poll (a few hundred expansions).
  {
    GridSearch endpoints(map->grid);
    SearchLimits stop;
    stop.cancel = [] { return true; };
    const SearchResult r = endpoints.plan(start, goal, SearchParams::traditional(), stop);
    if (r.status == SearchStatus::InvalidStart || r.status == SearchStatus::InvalidGoal)
      throw BenchmarkError(config.file + ": " + r.message);
  }
  auto pointIssue = [&](const Eigen::Vector3d& p) -> std::string {
    if (!map->grid.contains(p)) return "is outside the map";
    if (!checker->isValidPoint(p)) return "is inside an obstacle";
    return "";
  };
  if (const std::string s = pointIssue(start); !s.empty())
    throw BenchmarkError(config.file + ": start (" + pointText(start) + ") " + s);
  if (const std::string s = pointIssue(goal); !s.empty())
    throw BenchmarkError(config.file + ": goal (" + pointText(goal) + ") " + s);

  og::SimpleSetup ss(si);
  ss.setOptimizationObjective(objective);
  setStartAndGoal(ss, start, goal);

  std::vector<PlannerInstance> instances = instantiatePlanners(config, registry, si);
  ss.setup();  // SimpleSetup picks a planner of its own here; Benchmark never runs it
  // Guard every planner, set it up now and take its final name (the log's name).
  for (auto& inst : instances) {
    auto guarded = std::make_shared<GuardedPlanner>(inst.planner, options.stop,
                                                    config.benchmark.time_limit);
    guarded->setProblemDefinition(ss.getProblemDefinition());
    guarded->setup();
    inst.planner = guarded;
    inst.label = guarded->getName();
  }

  SkyplanBenchmark bench(ss, report.experiment);
  for (const auto& inst : instances) bench.addPlanner(inst.planner);

  const MapConfig& mc = map->config;
  bench.addExperimentParameter("map_source", "TEXT", mc.source);
  bench.addExperimentParameter("map_description", "TEXT", map->description);
  bench.addExperimentParameter(
      "map_size", "TEXT",
      std::to_string(map->grid.nx()) + "x" + std::to_string(map->grid.ny()) + "x" +
          std::to_string(map->grid.nz()));
  bench.addExperimentParameter("map_resolution", "REAL", num(map->grid.resolution(), 10));
  bench.addExperimentParameter("map_density", "REAL", num(map->density, 10));
  bench.addExperimentParameter("uav_radius", "REAL", num(config.vehicle.uav_radius, 10));
  bench.addExperimentParameter("map_target_density", "REAL", num(mc.density, 10));
  bench.addExperimentParameter("map_seed", "INTEGER", std::to_string(mc.seed));
  bench.addExperimentParameter("map_buffer", "REAL", num(mc.buffer, 10));
  bench.addExperimentParameter("ompl_version", "INTEGER", std::to_string(OMPL_VERSION_VALUE));
  bench.addExperimentParameter("objective", "TEXT", config.problem.objective);
  bench.addExperimentParameter("start", "TEXT", pointText(start));
  bench.addExperimentParameter("goal", "TEXT", pointText(goal));
  bench.addExperimentParameter("simplify", "TEXT", toString(config.benchmark.simplify));

  // Results as planbench judges them, one PlannerResult per instance.
  std::vector<PlannerResult> results(instances.size());
  std::map<const ob::Planner*, std::size_t> indexOf;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    results[i].type = instances[i].spec.type;
    results[i].label = instances[i].label;
    results[i].grid_planner =
        dynamic_cast<const GridPlanner*>(&unwrap(instances[i].planner)) != nullptr;
    indexOf[instances[i].planner.get()] = i;
  }

  ProgressLine progress(options.progress, options.progress_in_place,
                        instances.size() * config.benchmark.run_count, config.benchmark.time_limit);
  std::vector<unsigned> runsStarted(instances.size(), 0);
  auto stopRequested = [&] { return options.stop && options.stop->load() != 0; };
  // Checkpoints: the log of the runs done so far, at each planner switch and otherwise at most
  // once a second, so that a process killed mid-benchmark leaves what it measured.
  auto lastCheckpoint = std::chrono::steady_clock::now();
  std::size_t runsDone = 0, runsCheckpointed = 0;
  std::exception_ptr checkpointError;
  bench.setPreRunEvent([&](const ob::PlannerPtr& planner) {
    const std::size_t i = indexOf.at(planner.get());
    if (stopRequested()) throw BenchmarkStopped{};
    if (options.runs_started) options.runs_started->store(true);
    const auto now = std::chrono::steady_clock::now();
    if (runsDone > runsCheckpointed &&
        (runsStarted[i] == 0 || now - lastCheckpoint >= std::chrono::seconds(1))) {
      try {
        writeFileAtomically(report.log_path, bench.partialLogText());
      } catch (const OutputError&) {
        // E.g. the disk filled up: stop now rather than run on to a log that cannot be written.
        checkpointError = std::current_exception();
        throw BenchmarkStopped{};
      }
      runsCheckpointed = runsDone;
      lastCheckpoint = std::chrono::steady_clock::now();
    }
    progress.run(results[i].label, runsStarted[i]++, config.benchmark.run_count, i,
                 instances.size());
    static_cast<GuardedPlanner&>(*planner).startClock();  // last: the run starts next
  });

  const double gamma = config.problem.objective == "flight_cost" ? spaceOptions.gamma : 1.0;
  const DistanceField& distance = checker->distanceField();
  bench.setPostRunEvent([&](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
    const std::size_t i = indexOf.at(planner.get());
    if (stopRequested()) return;  // cut short: dropped from the figures and the log
    RunFigures f;
    f.time = toDouble(run["time REAL"]);
    f.solved = ss.haveExactSolutionPath();
    const auto* grid = dynamic_cast<const GridPlanner*>(&unwrap(planner));
    if (grid) {
      f.expansions = grid->lastResult().expansions;
      f.los_checks = grid->lastResult().los_checks;
      f.search_seconds = grid->lastResult().planning_seconds;
      run["search time REAL"] = num(f.search_seconds, 10);
    } else {
      f.expansions = static_cast<std::size_t>(std::max(0.0, toDouble(run["graph states INTEGER"])));
      const auto& mv = si->getMotionValidator();
      f.los_checks = mv->getValidMotionCount() + mv->getInvalidMotionCount();
    }
    run["expansions INTEGER"] = std::to_string(f.expansions);
    run["line of sight checks INTEGER"] = std::to_string(f.los_checks);
    if (ss.haveSolutionPath()) {
      f.approximate = !f.solved;
      const og::PathGeometric& path = ss.getSolutionPath();
      f.waypoints = toWaypoints(path);
      f.metrics = computePathMetrics(map->grid, f.waypoints, gamma, &distance);
      f.objective_cost = path.cost(objective).value();
      run["flight cost REAL"] = num(f.metrics.flight_cost, 12);
      run["safety cost REAL"] = num(f.metrics.safety_cost, 12);
      run["solution cost REAL"] = num(f.objective_cost, 12);
      run["path nodes INTEGER"] = std::to_string(f.metrics.path_nodes);
      run["direction changes INTEGER"] = std::to_string(f.metrics.turns);
      run["total turn angle REAL"] = num(f.metrics.total_turn_deg, 10);
      run["largest turn angle REAL"] = num(f.metrics.max_turn_deg, 10);
      run["smallest clearance REAL"] = num(f.metrics.min_clearance, 10);
      const Simplify mode = config.benchmark.simplify;
      if (mode != Simplify::Off && f.solved) {
        // The simplifier on a copy, the same for every planner (see the header).
        og::PathGeometric copy(path);
        const auto t0 = ompl::time::now();
        simplifyPath(copy, mode, ss.getProblemDefinition()->getGoal(), objective,
                     ob::timedPlannerTerminationCondition(
                         std::min(1.0, config.benchmark.time_limit)));
        const double used = ompl::time::seconds(ompl::time::now() - t0);
        const std::vector<Eigen::Vector3d> pts = toWaypoints(copy);
        const PathMetrics sm = computePathMetrics(map->grid, pts, gamma, &distance);
        f.simplified = true;
        f.simplified_flight_cost = sm.flight_cost;
        f.simplified_nodes = sm.path_nodes;
        const std::string label = simplifiedLabel(mode);  // "length-simplified", ...
        const std::string stem = mode == Simplify::Cost ? "cost" : "length";
        run[stem + "-simplification time REAL"] = num(used, 10);
        run[label + " solution length REAL"] = num(copy.length(), 12);
        run[label + " solution smoothness REAL"] = num(copy.smoothness(), 10);
        run[label + " solution clearance REAL"] = num(copy.clearance(), 10);
        run[label + " solution segments INTEGER"] = std::to_string(copy.getStateCount() - 1);
        run[label + " correct solution BOOLEAN"] = copy.check() ? "1" : "0";
        run[label + " flight cost REAL"] = num(sm.flight_cost, 12);
        run[label + " path nodes INTEGER"] = std::to_string(sm.path_nodes);
      }
    }
    results[i].runs.push_back(std::move(f));
    ++runsDone;
  });

  ot::Benchmark::Request request;
  request.maxTime = omplTimeLimit(config.benchmark.time_limit);  // no int64 overflow in OMPL
  request.maxMem = config.benchmark.mem_limit;
  request.runCount = config.benchmark.run_count;
  request.timeBetweenUpdates = config.benchmark.update_interval;
  request.displayProgress = false;  // planbench's own display goes to stderr, not stdout
  request.saveConsoleOutput = false;
  request.simplify = false;  // done in the post-run event for every planner (see the header)
  // OMPL silences its output handler during the runs and restores it at the end; a stop
  // leaves benchmark() early, so the handler is restored here.
  ompl::msg::OutputHandler* const outputHandler = ompl::msg::getOutputHandler();
  try {
    bench.benchmark(request);
  } catch (const BenchmarkStopped&) {
    ompl::msg::useOutputHandler(outputHandler);
    if (checkpointError) std::rethrow_exception(checkpointError);
  } catch (...) {
    ompl::msg::useOutputHandler(outputHandler);
    throw;
  }
  report.runs_planned = instances.size() * config.benchmark.run_count;
  report.runs_done = runsDone;
  report.interrupted = stopRequested();
  if (report.interrupted) {
    std::vector<std::size_t> keep;
    for (const auto& r : results) keep.push_back(r.runs.size());
    bench.truncateRuns(keep);
    if (options.progress)
      *options.progress << (options.progress_in_place ? "\n" : "") << "planbench: interrupted after "
                        << runsDone << " of " << report.runs_planned << " runs\n" << std::flush;
  } else {
    progress.finish();
  }
  bench.sanitizePropertyNames();

  // Best-cost progress of each run, from the samples Benchmark collected.
  const auto& exp = bench.getRecordedExperimentData();
  for (std::size_t i = 0; i < exp.planners.size() && i < results.size(); ++i) {
    const auto& data = exp.planners[i].runsProgressData;
    for (std::size_t r = 0; r < data.size() && r < results[i].runs.size(); ++r) {
      for (const auto& sample : data[r]) {
        const auto t = sample.find("time REAL");
        auto c = sample.end();
        for (const std::string& name : bestCostProgressProperties())
          if (c == sample.end()) c = sample.find(name);
        if (t == sample.end() || c == sample.end()) continue;
        const double cost = toDouble(c->second);
        if (std::isfinite(cost)) results[i].runs[r].progress.emplace_back(toDouble(t->second), cost);
      }
    }
  }

  // Outputs, each written atomically (into the folder locked above). A stop before the first
  // run ended writes nothing, so that an earlier log of the same name is kept.
  if (report.interrupted && runsDone == 0) {
    report.log_path.clear();
  } else {
    const std::string logText = report.interrupted ? bench.partialLogText() : bench.logText();
    if (logText.empty())
      throw BenchmarkError("OMPL recorded no benchmark data for '" + report.log_path + "'");
    writeFileAtomically(report.log_path, logText);
  }

  if (config.benchmark.save_paths != SavePaths::None && !report.log_path.empty()) {
    report.scene_path = (outDir / (safeName(report.experiment) + ".scene.json")).string();
    writeSavedPaths(report.scene_path, config, *map, start, goal, results);
  }

  report.planners = std::move(results);
  report.summaries = summarize(report.planners);
  report.reference = referenceFigures(report.planners, config.benchmark.time_limit);
  for (const auto& p : report.planners)
    if (p.type == "improved_astar")
      report.references.push_back(
          referenceFigures(report.planners, config.benchmark.time_limit, p.label));
  report.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  return report;
}

std::string formatTimeToCost(const ReferenceFigures& f, const std::string& unit) {
  // Ratios: whole numbers from 1000 up (num() would print 1e+04), else four digits.
  auto ratio = [](double v) {
    std::ostringstream r;
    if (v >= 1000.0) r << std::fixed << std::setprecision(0);
    else r << std::setprecision(4);
    r << v;
    return r.str();
  };
  std::ostringstream os;
  os << "  first OMPL planner to reach its " << unit << ": ";
  if (f.reached) {
    os << f.reach_label << " after " << std::fixed << std::setprecision(3) << f.reach_time
       << std::defaultfloat << " s = " << ratio(f.time_ratio)
       << " x its planning time ("
       << ratio(f.reach_time / std::max(f.reference_search_time, 1e-9))
       << " x its search alone)\n";
  } else {
    os << "not reached in " << num(f.time_limit) << " s: ratio >= ceiling\n";
  }
  os << "    ceiling " << ratio(f.ceiling) << " x = " << num(f.time_limit) << " s limit / "
     << num(f.reference_time, 4) << " s (" << ratio(f.search_ceiling)
     << " x against its search alone)";
  if (f.near_ceiling)
    os << "; at " << num(100.0 * f.time_ratio / f.ceiling, 3)
       << " % of it: near the ceiling, the time limit bounds this figure (later is not reached)";
  os << "\n    over the runs: the earliest of " << f.ompl_runs << " runs of " << f.ompl_planners
     << " OMPL planner" << (f.ompl_planners == 1 ? "" : "s") << " (more runs can only lower it)"
     << " against the median of " << f.reference_runs << " solved " << f.reference_label
     << " run" << (f.reference_runs == 1 ? "" : "s") << "\n";
  return os.str();
}

std::string formatSummary(const BenchmarkReport& report) {
  std::ostringstream os;
  const auto& s = report.settings;
  os << "planbench: " << report.experiment << " (" << report.config_file << "), "
     << report.map_description << "\n";
  os << "objective " << report.objective << "; " << s.run_count << " runs per planner, "
     << num(s.time_limit) << " s per run; simplify " << toString(s.simplify)
     << (s.simplify == Simplify::Length ? " (OMPL's length-driven PathSimplifier::simplify)"
         : s.simplify == Simplify::Cost  ? " (OMPL's objective-aware shortcutPath only)"
                                         : "")
     << "\n\n";
  auto cell = [](double v, int prec) {
    if (std::isnan(v)) return std::string("-");
    std::ostringstream c;
    c << std::fixed << std::setprecision(prec) << v;
    return c.str();
  };
  const bool simp = s.simplify != Simplify::Off;
  os << "| planner | success | median time s | best time s | median flight cost | best flight cost"
        " | median length m | median nodes | median turns |"
     << (simp ? " median " + simplifiedLabel(s.simplify) + " flight cost |" : "") << "\n";
  os << "|---|---|---|---|---|---|---|---|---|" << (simp ? "---|" : "") << "\n";
  for (const auto& p : report.summaries) {
    os << "| " << p.label << " | " << p.solved << "/" << p.runs << " ("
       << cell(100.0 * p.success_rate, 0) << " %) | " << cell(p.median_time, 4) << " | "
       << cell(p.best_time, 4) << " | " << cell(p.median_cost, 3) << " | " << cell(p.best_cost, 3)
       << " | " << cell(p.median_length, 3) << " | " << cell(p.median_nodes, 0) << " | "
       << cell(p.median_turns, 0) << " |";
    if (simp) os << " " << cell(p.median_simplified_cost, 3) << " |";
    os << "\n";
  }
  const std::string unit = report.objective == "length" ? "length" : "flight cost";
  if (report.references.empty()) {
    os << "\nimproved A* figures: improved_astar did not run\n";
  }
  for (const ReferenceFigures& f : report.references) {
    os << "\n";
    if (!f.available) {
      os << f.reference_label << ": no path, no figures\n";
      continue;
    }
    os << "improved A* (" << f.reference_label << "): " << unit << " " << cell(f.reference_cost, 3)
       << " in " << cell(f.reference_time, 4) << " s (its search alone: "
       << cell(f.reference_search_time, 4) << " s)\n";
    os << "  best " << unit << " of any planner in " << num(f.time_limit) << " s: "
       << cell(f.best_cost, 3) << " (" << f.best_label << "); " << f.reference_label << " is "
       << cell(f.gap_percent, 2) << " % above it\n";
    os << formatTimeToCost(f, unit);
  }
  if (report.interrupted)
    os << "\ninterrupted: " << report.runs_done << " of " << report.runs_planned
       << " runs done; the figures and the log cover those\n";
  if (report.log_path.empty())
    os << "\nlog: none written (no run finished)\n";
  else
    os << "\nlog: " << report.log_path << " (Planner Arena database: ompl_benchmark_statistics "
       << report.log_path << " -d " << report.experiment << ".db)\n";
  if (!report.scene_path.empty()) os << "paths: " << report.scene_path << "\n";
  os << "total " << cell(report.total_seconds, 1) << " s\n";
  return os.str();
}

}  // namespace skyplan
