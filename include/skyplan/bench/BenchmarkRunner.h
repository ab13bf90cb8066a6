#pragma once
/// \file BenchmarkRunner.h
/// planbench's benchmark: the paper's improved A*, the traditional A* and OMPL's sampling-based
/// planners on the same city, through ompl::tools::Benchmark, so the result is an ordinary OMPL
/// benchmark log that `ompl_benchmark_statistics` turns into a Planner Arena database.
///
/// Fairness: every planner is created on one SpaceInformation (a 3D RealVectorStateSpace over
/// the map's box, skyplan's OctoMapValidityChecker and FclMotionValidator) with one objective
/// (`flight_cost`: SafetyCostObjective, gamma 1; or `length`), and every run is judged by the same
/// figures, computed from its path with computePathMetrics (docs/method.md §4). The objective's
/// cost threshold is 0, so no anytime planner stops early: each runs for the whole time limit.
///
/// Simplification (`simplify = length | cost`, see Simplify) applies to every planner alike, the
/// A* planners included: simplifyPath runs on a copy of each solved path after the run, and its
/// figures go into columns named by the simplifier that ran: "length-simplified ..." (OMPL's
/// PathSimplifier::simplify, length-driven) or "cost-simplified ..." (only its objective-aware
/// shortcutPath): solution length, smoothness, clearance, segments, correct solution, flight
/// cost, path nodes, and "length-simplification time" / "cost-simplification time". The
/// planner's own figures (and the summary's other columns) are of the path the planner returned,
/// so that planning time and cost belong together.
///
/// Best-cost progress: OMPL's planners publish it as "best cost REAL" (RRT*, PRM, ..., and
/// skyplan's grid planners) or "best cost DOUBLE" (BIT*, ABIT*, AIT* in OMPL 1.5.2); both are
/// read (bestCostProgressProperties), so the time-to-cost figure sees every planner's progress.
///
/// Extra run properties (beyond OMPL's): flight cost, safety cost, solution cost (the
/// objective's), path nodes, direction changes, total / largest turn angle (degrees), smallest
/// clearance (m), expansions and line-of-sight checks; for the grid planners also "search time"
/// (the search's own share of "time"). For skyplan's grid planners these are
/// the search's own counts; for OMPL's planners expansions are the planner-graph states and
/// line-of-sight checks the motion-validator calls of the run (Benchmark's own two checks of
/// the final path included). Experiment parameters: the map's source, size, resolution,
/// density, seed, buffer, the problem, the objective and OMPL_VERSION_VALUE.

#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/PlannerRegistry.h"
#include "skyplan/config/Numbers.h"  // median, used with these figures
#include "skyplan/search/SearchTypes.h"

#include <Eigen/Core>
#include <ompl/base/Goal.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace skyplan {

/// OMPL's planners plus skyplan's `improved_astar` (ImprovedAStar) and `astar` (GridAStar).
PlannerRegistry skyplanPlannerRegistry();

/// One run as planbench judges it.
struct RunFigures {
  bool solved = false;       ///< exact solution (OMPL's "solved")
  bool approximate = false;  ///< an approximate solution only
  double time = 0.0;         ///< Benchmark's "time", seconds
  double objective_cost = std::numeric_limits<double>::quiet_NaN();  ///< objective's cost
  PathMetrics metrics;       ///< of the planner's own path
  std::size_t expansions = 0;
  std::size_t los_checks = 0;
  double search_seconds = 0.0;  ///< grid planners: the search's own time (in `time`)
  bool simplified = false;
  double simplified_flight_cost = std::numeric_limits<double>::quiet_NaN();
  std::size_t simplified_nodes = 0;
  std::vector<Eigen::Vector3d> waypoints;  ///< the planner's own path (solved runs)
  /// "best cost" progress samples (time s, objective cost); empty for planners without it.
  std::vector<std::pair<double, double>> progress;
};

struct PlannerResult {
  std::string type;      ///< registry name
  std::string label;     ///< planner name (the log's name without "geometric_")
  bool grid_planner = false;  ///< skyplan's improved / traditional A*
  std::vector<RunFigures> runs;
};

/// Per planner: the summary printed on stdout. Medians and bests are over solved runs.
struct PlannerSummary {
  std::string type, label;
  std::size_t runs = 0, solved = 0;
  double success_rate = 0.0;
  double median_time = std::numeric_limits<double>::quiet_NaN();
  double best_time = std::numeric_limits<double>::quiet_NaN();
  double median_cost = std::numeric_limits<double>::quiet_NaN();  ///< flight cost
  double best_cost = std::numeric_limits<double>::quiet_NaN();
  double median_length = std::numeric_limits<double>::quiet_NaN();
  double median_nodes = std::numeric_limits<double>::quiet_NaN();
  double median_turns = std::numeric_limits<double>::quiet_NaN();
  double median_simplified_cost = std::numeric_limits<double>::quiet_NaN();
};

/// The headline figures (gap to the best cost, time to reach its cost) of one improved A* instance.
struct ReferenceFigures {
  bool available = false;        ///< improved A* ran and solved
  std::string reference_label;
  double reference_cost = 0.0;   ///< its objective cost (median over solved runs)
  double reference_time = 0.0;   ///< its planning time (median over solved runs), s
  double reference_search_time = 0.0;  ///< of which its grid search alone (median), s
  double best_cost = 0.0;        ///< lowest objective cost any run of any planner found
  std::string best_label;
  double gap_percent = 0.0;      ///< 100 (reference_cost - best_cost) / best_cost
  bool reached = false;          ///< some OMPL planner reached reference_cost
  std::string reach_label;       ///< the first one to get there
  double reach_time = 0.0;       ///< s from the start of its run
  double time_ratio = 0.0;       ///< reach_time / reference_time
  double time_limit = 0.0;
  /// The largest time_ratio a run can show: time_limit / reference_time (and against the search
  /// alone). A planner that gets there only after the limit counts as not reached, so a ratio
  /// at or near the ceiling says "about the limit" more than it measures the planners.
  double ceiling = 0.0;
  double search_ceiling = 0.0;
  bool near_ceiling = false;     ///< reached, with time_ratio >= kNearCeiling x ceiling
  static constexpr double kNearCeiling = 0.9;
  /// What the ratio is over: reach_time is the earliest (minimum) over ompl_runs runs of
  /// ompl_planners OMPL planners, so more runs can only lower it; reference_time the median of
  /// reference_runs solved improved A* runs.
  std::size_t ompl_runs = 0;
  std::size_t ompl_planners = 0;
  std::size_t reference_runs = 0;
};

struct BenchmarkReport {
  std::string experiment;     ///< the problem's name
  std::string config_file;
  std::string objective;
  std::string map_description;
  std::vector<std::string> map_warnings;  ///< what the map source skipped (e.g. CityJSON geometry)
  double map_build_seconds = 0.0;
  std::string log_path;       ///< the OMPL benchmark log written
  std::string scene_path;     ///< the saved paths (empty when save_paths = none)
  std::vector<std::string> exported_paths;   ///< export_paths: the mission files written
  std::vector<std::string> export_warnings;  ///< e.g. a trajectory that is not collision free
  double total_seconds = 0.0;
  bool interrupted = false;      ///< stopped by RunOptions::stop: the figures cover runs_done
  std::size_t runs_done = 0;     ///< complete runs, over all planners
  std::size_t runs_planned = 0;  ///< planners x run_count
  BenchmarkSettings settings;
  std::vector<PlannerResult> planners;
  std::vector<PlannerSummary> summaries;
  ReferenceFigures reference;                ///< for the first improved_astar instance
  std::vector<ReferenceFigures> references;  ///< for every improved_astar instance
};

struct RunOptions {
  /// Where the progress display goes (nullptr: none). planbench uses std::cerr.
  std::ostream* progress = nullptr;
  /// Rewrite the progress line in place (a terminal) instead of one line per planner.
  bool progress_in_place = false;
  /// The planners by name (nullptr: skyplanPlannerRegistry()); add your own planners here.
  const PlannerRegistry* registry = nullptr;
  /// A stop request (e.g. set by a SIGINT handler; nullptr: none). Once it is non-zero the run in
  /// progress ends at once (its planner's termination condition) and is dropped, no further run
  /// starts, and the runs done so far are written and returned with report.interrupted set.
  const std::atomic<int>* stop = nullptr;
  /// Set to true just before the first run starts (nullptr: not reported). Until then nothing
  /// has been measured, so a signal handler may end the process at once (planbench does).
  std::atomic<bool>* runs_started = nullptr;
};

/// Thrown when the benchmark cannot run or its outputs cannot be written.
class BenchmarkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Builds the map, sets up the space, runs every planner `run_count` times, writes the log (and
/// the saved paths) atomically into `settings.output`, and returns the figures. The output folder
/// is created, probed and locked (OutputFolderLock) before the map is built; the log is also
/// written between runs (at each planner switch, at most once a second otherwise), so a process
/// killed mid-benchmark (a planner crashing with a signal, SIGKILL) leaves the runs before. Throws
/// ConfigError for a bad planner parameter (file:line) or a geographic export_paths format on a
/// map without a CRS (at the key's line, once the map is built and before any run), MapError / GridError for a map that
/// cannot be built, BenchmarkError for an invalid start or goal, OutputError for an output folder
/// or file that cannot be written, or a folder in use by another planbench.
BenchmarkReport runBenchmark(const BenchmarkConfig& config, const RunOptions& options = {});

/// Summaries from planner results (used by runBenchmark; public for tests and other front ends).
std::vector<PlannerSummary> summarize(const std::vector<PlannerResult>& planners);
/// Figures for the planner labelled `label` (empty: the first improved_astar instance).
ReferenceFigures referenceFigures(const std::vector<PlannerResult>& planners, double time_limit,
                                  const std::string& label = "");

/// The stdout summary: one table row per planner, then the improved-A* figures.
std::string formatSummary(const BenchmarkReport& report);
/// The summary's time-to-cost lines for one improved A* instance (`unit`: "flight cost" or
/// "length"): the first OMPL planner to reach its cost and the ratio (or "not reached ...:
/// ratio >= ceiling"), the ceiling beside it, and the runs it is the earliest / median of.
std::string formatTimeToCost(const ReferenceFigures& figures, const std::string& unit);

/// The progress property names read as a planner's best cost so far: "best cost REAL" and
/// "best cost DOUBLE" (OMPL 1.5.2 uses both; see the file comment).
const std::vector<std::string>& bestCostProgressProperties();

/// Simplifies `path` in place as planbench's `simplify` does (Simplify): `Length` runs OMPL's
/// PathSimplifier::simplify; `Cost` only its shortcutPath, which keeps a shortcut only when the
/// objective's cost of the stretch it replaces is not lower, repeated until five calls in a row
/// lower the path's cost no further; `Off` leaves it alone. Both stop at `ptc`.
void simplifyPath(ompl::geometric::PathGeometric& path, Simplify mode,
                  const ompl::base::GoalPtr& goal,
                  const ompl::base::OptimizationObjectivePtr& objective,
                  const ompl::base::PlannerTerminationCondition& ptc);

/// "length-simplified" / "cost-simplified" ("" for Off): the log's and the summary's label.
std::string simplifiedLabel(Simplify mode);

}  // namespace skyplan
