// Deadline benchmark: on data/city1k.cfg (or the config given), every skyplan planner
// must return within 10 ms of its termination condition firing. For each deadline, each planner
// solves the config's corner-to-corner query (too long to finish within the short deadlines, so
// the deadline is what stops it) and a few shorter queries; the overshoot is the wall time from
// the call to its return minus the deadline (negative: it finished earlier). Planners:
//   - GridSearch traditional / improved, directly, with SearchLimits::time_limit_seconds;
//   - OMPL ImprovedAStar / GridAStar through Planner::solve with a timed
//     PlannerTerminationCondition (ompl::base::timedPlannerTerminationCondition).
// Prints one row per deadline and planner and the worst overshoot per planner; exits 1 when a
// worst case exceeds the 10 ms budget.
//
// Through planbench: runBenchmark, planbench's own code path (ompl::tools::Benchmark,
// its run thread and termination condition, planbench's guard, pre- and post-run events), on the
// same config with the grid planners `improved_astar` and `astar` (registered as themselves plus a
// clock around their solve()) for the deadlines of --planbench-deadlines, --planbench-runs runs
// each. Per run: "time REAL" (Benchmark's own figure, the one the log holds) minus the limit, and
// the wall time of the planner's solve() call minus the limit. The same 10 ms budget, exit 1 over.
//
//   skyplan_deadline_bench [CONFIG] [--deadlines 1,2,5,...] [--repeats N]
//                          [--planbench-deadlines 10,20,50,100] [--planbench-runs N]
#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {

using Clock = std::chrono::steady_clock;
namespace ob = ompl::base;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Query {
  Eigen::Vector3d start, goal;
};

/// A grid planner with a clock around its solve(): the wall time of each call, in order.
template <class Base>
class TimedSolve : public Base {
 public:
  TimedSolve(const ob::SpaceInformationPtr& si, std::shared_ptr<std::vector<double>> walls)
      : Base(si), walls_(std::move(walls)) {}
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    const auto t0 = Clock::now();
    const ob::PlannerStatus st = Base::solve(ptc);
    walls_->push_back(since(t0));
    return st;
  }

 private:
  std::shared_ptr<std::vector<double>> walls_;
};

/// Overshoot on a shared machine is mostly waiting for a core: says how busy it was.
void printLoad() {
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    double l1 = 0, l5 = 0;
    if (std::fscanf(f, "%lf %lf", &l1, &l5) == 2)
      std::printf("load average %.2f (1 min), %.2f (5 min) on %u cores\n", l1, l5,
                  std::thread::hardware_concurrency());
    std::fclose(f);
  }
}

bool parseList(const char* text, std::vector<double>& out) {
  out.clear();
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    double v = 0;
    if (!skyplan::parseFiniteDouble(tok, v) || v <= 0) {
      std::fprintf(stderr, "deadline_bench: bad deadline '%s' (positive milliseconds)\n", tok.c_str());
      return false;
    }
    out.push_back(v);
  }
  return !out.empty();
}

}  // namespace

/// The through-planbench section; false when a worst case is over the budget (or it failed).
bool planbenchSection(const std::string& config, const std::vector<double>& deadlines_ms, int runs) {
  using namespace skyplan;
  std::printf("\nthrough planbench (runBenchmark: ompl::tools::Benchmark, planbench's guard and "
              "events), %d runs per planner and deadline\n", runs);
  printLoad();
  std::printf("  time REAL over = Benchmark's \"time REAL\" (the log's) - limit; solve over = wall "
              "time of the planner's solve() call - limit\n");
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("skyplan_deadline_bench_" + std::to_string(::getpid()));
  const std::vector<std::pair<std::string, std::string>> planners = {{"improved_astar", "ImprovedAStar"},
                                                                     {"astar", "GridAStar"}};
  std::map<std::string, std::shared_ptr<std::vector<double>>> walls;
  PlannerRegistry registry = skyplanPlannerRegistry();
  for (const auto& [type, label] : planners) {
    auto w = std::make_shared<std::vector<double>>();
    walls[label] = w;
    const std::string desc = registry.entry(type).description;
    if (type == "improved_astar")
      registry.add(type, desc, [w](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
        return std::make_shared<TimedSolve<ImprovedAStar>>(si, w);
      });
    else
      registry.add(type, desc, [w](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
        return std::make_shared<TimedSolve<GridAStar>>(si, w);
      });
  }
  std::printf("\n%-24s %9s %5s %18s %18s %18s %7s\n", "planner", "deadline", "runs",
              "mean REAL over ms", "worst REAL over ms", "worst solve over ms", "solved");
  std::map<std::string, std::pair<double, double>> worst;  // label -> (ms over, at deadline ms)
  for (const auto& p : planners) worst[p.second] = {-1e300, 0};
  bool failed = false;
  for (double dl_ms : deadlines_ms) {
    for (auto& [label, w] : walls) w->clear();
    BenchmarkReport report;
    try {
      BenchmarkOverrides o;
      std::ostringstream limit;
      limit.precision(17);
      limit << dl_ms / 1000.0;
      o.time_limit = limit.str();
      o.runs = std::to_string(runs);
      o.output = out.string();
      o.planners = std::vector<std::string>{planners[0].first, planners[1].first};
      const BenchmarkConfig cfg = loadBenchmarkConfig(config, registry, o);
      report = runBenchmark(cfg, RunOptions{nullptr, false, &registry, nullptr, nullptr});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "deadline_bench: planbench at %g ms: %s\n", dl_ms, e.what());
      failed = true;
      break;
    }
    for (const PlannerResult& p : report.planners) {
      const std::vector<double>& w = *walls[p.label];
      double sum = 0, wr = -1e300, ws = -1e300;
      int solved = 0;
      for (std::size_t r = 0; r < p.runs.size(); ++r) {
        const double over = p.runs[r].time * 1000.0 - dl_ms;
        sum += over;
        wr = std::max(wr, over);
        if (r < w.size()) ws = std::max(ws, w[r] * 1000.0 - dl_ms);
        solved += p.runs[r].solved;
      }
      const int n = int(p.runs.size());
      std::printf("%-24s %6.0f ms %5d %18.2f %18.2f %18.2f %4d/%d\n", p.label.c_str(), dl_ms, n,
                  n ? sum / n : 0.0, wr, ws, solved, n);
      std::fflush(stdout);
      const double wmax = std::max(wr, ws);
      if (wmax > worst[p.label].first) worst[p.label] = {wmax, dl_ms};
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
  std::printf("\nworst overshoot through planbench, time REAL or solve call (budget 10 ms):\n");
  bool ok = !failed;
  for (const auto& [type, label] : planners) {
    const bool met = worst[label].first <= 10.0;
    ok = ok && met;
    std::printf("  %-24s %8.2f ms (deadline %g ms)  %s\n", label.c_str(), worst[label].first,
                worst[label].second, met ? "ok" : "OVER BUDGET");
  }
  return ok;
}

int main(int argc, char** argv) {
  using namespace skyplan;
  std::string config = std::string(SKYPLAN_DATA_DIR) + "/city1k.cfg";
  std::vector<double> deadlines_ms = {1, 2, 5, 10, 20, 50, 100, 200, 500};
  std::vector<double> planbench_deadlines_ms = {10, 20, 50, 100};
  int repeats = 3, planbench_runs = 5;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--deadlines" && a + 1 < argc) {
      if (!parseList(argv[++a], deadlines_ms)) return 2;
    } else if (arg == "--planbench-deadlines" && a + 1 < argc) {
      if (!parseList(argv[++a], planbench_deadlines_ms)) return 2;
    } else if (arg == "--repeats" && a + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++a]));
    } else if (arg == "--planbench-runs" && a + 1 < argc) {
      planbench_runs = std::max(1, std::atoi(argv[++a]));
    } else if (!arg.empty() && arg[0] != '-') {
      config = arg;
    } else {
      std::fprintf(stderr,
                   "usage: skyplan_deadline_bench [CONFIG] [--deadlines 1,2,5] [--repeats N]\n"
                   "                              [--planbench-deadlines 10,20] [--planbench-runs N]\n");
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  printLoad();
  std::shared_ptr<const UrbanMap> map;
  std::vector<Query> queries;
  try {
    const ConfigFile cfg = ConfigFile::load(config);
    const ProblemConfig problem = parseProblemConfig(cfg);
    if (!problem.has_start || !problem.has_goal) cfg.fail("problem.start.x", "the config needs a start and a goal");
    const auto t0 = Clock::now();
    map = std::make_shared<const UrbanMap>(buildConfigMap(parseMapConfig(cfg), problem));
    std::printf("map: %s, %dx%dx%d cells, built in %.1f s\n", map->description.c_str(), map->grid.nx(),
                map->grid.ny(), map->grid.nz(), since(t0));
    const Eigen::Vector3d s = resolveProblemPoint(problem, *map, problem.start);
    const Eigen::Vector3d g = resolveProblemPoint(problem, *map, problem.goal);
    queries.push_back({s, g});
    queries.push_back({g, s});
    queries.push_back({s, 0.5 * (s + g)});  // a mid-length query: finishes under the long deadlines
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deadline_bench: error: %s\n", e.what());
    return 1;
  }

  auto t0 = Clock::now();
  const ob::SpaceInformationPtr si = createSpaceInformation(map, {});
  const ob::OptimizationObjectivePtr objective = createObjective(si, map, {});
  std::printf("OMPL space information (validity checker, octree, FCL) in %.1f s\n", since(t0));

  GridSearch search(map->grid);
  auto improved_planner = std::make_shared<ImprovedAStar>(si);
  improved_planner->setPreset("paper");  // the same search as "GridSearch improved"
  auto grid_planner = std::make_shared<GridAStar>(si);
  const std::vector<std::string> names = {"GridSearch traditional", "GridSearch improved",
                                          "OMPL ImprovedAStar", "OMPL GridAStar"};
  // Returns {seconds from the call to its return, solved}.
  auto runOnce = [&](int planner, const Query& q, double deadline) -> std::pair<double, bool> {
    if (planner < 2) {
      SearchLimits limits;
      limits.time_limit_seconds = deadline;
      const SearchParams params = planner == 0 ? SearchParams::traditional() : SearchParams::improved();
      const auto start = Clock::now();
      const SearchResult r = search.plan(q.start, q.goal, params, limits);
      return {since(start), r.solved()};
    }
    ob::Planner& p = planner == 2 ? static_cast<ob::Planner&>(*improved_planner)
                                  : static_cast<ob::Planner&>(*grid_planner);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(makeState(si, q.start), makeState(si, q.goal));
    pdef->setOptimizationObjective(objective);
    p.clear();
    p.setProblemDefinition(pdef);
    p.setup();  // outside the timed call, as a caller that prepares its planner does
    // The termination condition's clock starts with the call, as in SimpleSetup::solve(seconds).
    const auto start = Clock::now();
    const ob::PlannerStatus st = p.solve(ob::timedPlannerTerminationCondition(deadline));
    return {since(start), st == ob::PlannerStatus::EXACT_SOLUTION};
  };
  // Warm-up (page allocation of the searches, first-touch of the grid) outside the figures.
  for (int planner = 0; planner < 4; ++planner) runOnce(planner, queries[0], 0.05);

  std::printf("\n%-24s %9s %7s %13s %13s %7s\n", "planner", "deadline", "runs", "mean over ms",
              "worst over ms", "solved");
  std::map<int, std::pair<double, double>> worst;  // planner -> (overshoot ms, at deadline ms)
  for (int planner = 0; planner < 4; ++planner) worst[planner] = {-1e300, 0};
  for (double dl_ms : deadlines_ms) {
    for (int planner = 0; planner < 4; ++planner) {
      double sum = 0, w = -1e300;
      int runs = 0, solved = 0;
      for (int r = 0; r < repeats; ++r)
        for (const Query& q : queries) {
          const auto [secs, ok] = runOnce(planner, q, dl_ms / 1000.0);
          const double over = secs * 1000.0 - dl_ms;
          sum += over;
          w = std::max(w, over);
          ++runs;
          solved += ok;
          // Only runs the deadline stopped count as overshoot; a run that finished first is
          // below the deadline and lowers nothing but the mean.
        }
      std::printf("%-24s %7.0f ms %7d %13.2f %13.2f %4d/%d\n", names[planner].c_str(), dl_ms, runs,
                  sum / runs, w, solved, runs);
      std::fflush(stdout);
      if (w > worst[planner].first) worst[planner] = {w, dl_ms};
    }
  }
  std::printf("\nworst overshoot past the deadline (budget 10 ms):\n");
  bool ok = true;
  for (int planner = 0; planner < 4; ++planner) {
    const bool met = worst[planner].first <= 10.0;
    ok = ok && met;
    std::printf("  %-24s %8.2f ms (deadline %g ms)  %s\n", names[planner].c_str(), worst[planner].first,
                worst[planner].second, met ? "ok" : "OVER BUDGET");
  }
  if (!planbenchSection(config, planbench_deadlines_ms, planbench_runs)) ok = false;
  return ok ? 0 : 1;
}
