// Deadline benchmark (issue 8): on data/city1k.cfg (or the config given), every skyplan planner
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
//   skyplan_deadline_bench [CONFIG] [--deadlines 1,2,5,...] [--repeats N]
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
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
namespace ob = ompl::base;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Query {
  Eigen::Vector3d start, goal;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace skyplan;
  std::string config = std::string(SKYPLAN_DATA_DIR) + "/city1k.cfg";
  std::vector<double> deadlines_ms = {1, 2, 5, 10, 20, 50, 100, 200, 500};
  int repeats = 3;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--deadlines" && a + 1 < argc) {
      deadlines_ms.clear();
      std::stringstream ss(argv[++a]);
      std::string tok;
      while (std::getline(ss, tok, ',')) {
        double v = 0;
        if (!parseFiniteDouble(tok, v) || v <= 0) {
          std::fprintf(stderr, "deadline_bench: bad deadline '%s' (positive milliseconds)\n", tok.c_str());
          return 2;
        }
        deadlines_ms.push_back(v);
      }
    } else if (arg == "--repeats" && a + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++a]));
    } else if (!arg.empty() && arg[0] != '-') {
      config = arg;
    } else {
      std::fprintf(stderr, "usage: skyplan_deadline_bench [CONFIG] [--deadlines 1,2,5] [--repeats N]\n");
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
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
  return ok ? 0 : 1;
}
