#include "skyplan/bench/PaperTable.h"

#include "skyplan/config/ConfigFile.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapSource.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace skyplan {

namespace {

PaperRunFigures bestOf(GridSearch& search, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                       const SearchParams& params, unsigned runs) {
  PaperRunFigures f;
  std::vector<double> times;
  std::vector<Eigen::Vector3d> first;
  for (unsigned r = 0; r < runs; ++r) {
    const SearchResult res = search.plan(start, goal, params);
    if (!res.solved()) {
      f.status = res.status;
      f.message = res.message;
      return f;
    }
    times.push_back(res.planning_seconds);
    if (r == 0) {
      first = res.waypoints;
    } else if (res.waypoints.size() != first.size() ||
               !std::equal(first.begin(), first.end(), res.waypoints.begin(),
                           [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                             return a == b;
                           })) {
      f.same_path_every_run = false;
    }
    if (r == 0 || res.planning_seconds < f.best_seconds) {
      f.status = res.status;
      f.path_nodes = res.metrics.path_nodes;
      f.length = res.metrics.length;
      f.flight_cost = res.metrics.flight_cost;
      f.best_seconds = res.planning_seconds;
      f.expansions = res.expansions;
    }
  }
  f.median_seconds = median(times);
  return f;
}

/// Seconds with four significant digits (our times are milliseconds, the paper's seconds).
std::string seconds(double v) { return formatNumber(v, 4); }

}  // namespace

const std::vector<PaperReferenceRow>& paperTable1() {
  static const std::vector<PaperReferenceRow> rows{
      {0.05, 85, 118.9477, 5.4797, 7, 115.8948, 0.2404},
      {0.10, 85, 118.9477, 5.0338, 8, 116.0125, 0.5037},
      {0.15, 85, 119.5834, 8.9334, 7, 116.0844, 1.1005},
      {0.20, 85, 120.2191, 8.4649, 11, 116.6239, 1.4091},
      {0.25, 85, 120.8548, 14.5524, 11, 116.6689, 0.4349},
  };
  return rows;
}

const PaperReferenceRow* paperRowFor(double density) {
  for (const auto& r : paperTable1())
    if (std::abs(r.density - density) < 1e-6) return &r;
  return nullptr;
}

std::vector<PaperRow> runPaperTable(const std::vector<std::string>& files, unsigned runs,
                                    std::ostream* progress) {
  if (runs == 0) throw std::invalid_argument("runPaperTable: runs must be at least 1");
  std::vector<PaperRow> rows;
  for (const auto& file : files) {
    const ConfigFile cfg = ConfigFile::load(file);
    const ProblemConfig problem = parseProblemConfig(cfg);
    if (!problem.has_start)
      cfg.fail("problem.start.x", "[problem] has no start: set start.x, start.y and start.z");
    if (!problem.has_goal)
      cfg.fail("problem.goal.x", "[problem] has no goal: set goal.x, goal.y and goal.z");
    const MapConfig mc = parseMapConfig(cfg);
    const UrbanMap map = buildConfigMap(mc, problem);
    const Eigen::Vector3d start = resolveProblemStart(problem, map);
    const Eigen::Vector3d goal = resolveProblemGoal(problem, map);

    PaperRow row;
    row.config = file;
    row.name = problem.name;
    row.density = mc.density;
    row.measured_density = map.density;
    row.runs = runs;
    row.paper = paperRowFor(mc.density);
    GridSearch search(map.grid);
    row.astar = bestOf(search, start, goal, SearchParams::traditional(), runs);
    row.improved = bestOf(search, start, goal, SearchParams::paper(), runs);
    if (progress) {
      *progress << "planbench --paper: " << file << ": A* " << seconds(row.astar.best_seconds)
                << " s, improved A* " << seconds(row.improved.best_seconds) << " s (best of "
                << runs << ")\n"
                << std::flush;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string formatPaperTable(const std::vector<PaperRow>& rows) {
  std::ostringstream os;
  os << "| density | A* nodes | A* length m | A* time s | improved A* nodes | improved A* length m "
        "| improved A* time s |\n";
  os << "|---|---|---|---|---|---|---|\n";
  auto withPaper = [](const std::string& ours, const std::string& paper, bool has) {
    return has ? ours + " (" + paper + ")" : ours;
  };
  for (const auto& r : rows) {
    const PaperReferenceRow* p = r.paper;
    const bool has = p != nullptr;
    os << "| " << formatFixed(100.0 * r.density, 0) << " %";
    auto figures = [&](const PaperRunFigures& f, int pn, double pl, double pt) {
      if (!f.solved()) {
        os << " | " << toString(f.status) << " | - | -";
        return;
      }
      os << " | " << withPaper(std::to_string(f.path_nodes), std::to_string(pn), has) << " | "
         << withPaper(formatFixed(f.length, 4), formatFixed(pl, 4), has) << " | "
         << withPaper(seconds(f.best_seconds), formatFixed(pt, 4), has);
    };
    figures(r.astar, has ? p->astar_nodes : 0, has ? p->astar_length : 0, has ? p->astar_time : 0);
    figures(r.improved, has ? p->improved_nodes : 0, has ? p->improved_length : 0,
            has ? p->improved_time : 0);
    os << " |\n";
  }
  const unsigned runs = rows.empty() ? 0 : rows.front().runs;
  os << "\nOurs (paper's in parentheses): best (fastest) of " << runs
     << " runs per planner on skyplan's generated maps, 26-connected grid, gamma = 1, "
        "alpha = beta = 1.5; the paper's: MATLAB R2019a on its own maps, start and goal "
        "unpublished.\n";
  return os.str();
}

}  // namespace skyplan
