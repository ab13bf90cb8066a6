// skyplan scen: Moving AI benchmark problems with the traditional A* in benchmark mode
// (gamma 0, no buffer, octile heuristic, 26-connected step costs 1 / sqrt 2 / sqrt 3, no corner
// cutting), each cost compared with the listed optimum. 3D: .3dmap + .3dscen; 2D: .map +
// .map.scen, read as one layer, where the same search is the benchmark's octile rule.
#include "Command.h"

#include "skyplan/io/MovingAiIO.h"
#include "skyplan/search/GridSearch.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

namespace po = boost::program_options;
using namespace skyplan;

namespace {

int run(int argc, char** argv) {
  po::options_description opts(
      "skyplan scen --map FILE.3dmap --scen FILE.3dscen [options]\n"
      "skyplan scen --map FILE.map --scen FILE.map.scen [options]   (2D, one layer)\n"
      "Runs Moving AI problems with the traditional A* in benchmark mode and compares each cost\n"
      "with the listed optimum. Exit status: 0 when every problem matches, 1 otherwise or for a\n"
      "bad file, 2 for usage.\noptions");
  std::string map_path, scen_path;
  long long first = -1;
  double tolerance = 1e-4;
  opts.add_options()("help,h", "this help")("map", po::value(&map_path), ".3dmap file, or a 2D .map (told by its header)")(
      "scen", po::value(&scen_path), ".3dscen file (.map.scen for a 2D map)")(
      "first", po::value(&first), "only the first N problems")(
      "tolerance", po::value(&tolerance)->default_value(1e-4), "largest |cost - optimum| that matches")(
      "json", "print one JSON object (summary and per-problem results)")(
      "quiet", "text mode: print only mismatches and the summary");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(opts).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "skyplan scen: " << e.what() << "\n" << opts << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  if (map_path.empty() || scen_path.empty()) {
    std::cerr << "skyplan scen: --map and --scen are required\n" << opts << "\n";
    return 2;
  }
  if (vm.count("first") && first < 0) {
    std::cerr << "skyplan scen: --first must be >= 0, got " << first << "\n";
    return 2;
  }
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
    std::cerr << "skyplan scen: --tolerance must be a finite number >= 0\n";
    return 2;
  }
  const bool json = vm.count("json") > 0, quiet = vm.count("quiet") > 0;

  // Bad files throw MapError naming the file (and line); main() prints it and exits 1.
  const bool two_d = isMovingAi2DMap(map_path);
  const VoxelGrid grid = two_d ? readMovingAi2DMap(map_path) : readMovingAiMap(map_path);
  const MovingAiScenario scen =
      two_d ? readMovingAi2DScenario(scen_path) : readMovingAiScenario(scen_path);
  if (two_d) checkMovingAi2DScenario(scen, grid, scen_path);
  std::size_t n = scen.problems.size();
  if (first >= 0) n = std::min<std::size_t>(n, std::size_t(first));

  SearchParams p = SearchParams::traditional();
  p.gamma = 0.0;
  p.heuristic = HeuristicType::Octile;
  GridSearch search(grid);

  nlohmann::json results = nlohmann::json::array();
  std::size_t mismatches = 0, unsolved = 0, expansions = 0;
  double max_err = 0.0, search_seconds = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  if (!json && !quiet) std::printf("#  line  start -> goal  optimum  cost  error  expansions  ms\n");
  for (std::size_t i = 0; i < n; ++i) {
    const MovingAiProblem& pr = scen.problems[i];
    const SearchResult r = search.plan(grid.cellCenter(pr.start), grid.cellCenter(pr.goal), p);
    search_seconds += r.planning_seconds;
    expansions += r.expansions;
    const double cost = r.solved() ? r.metrics.length : std::numeric_limits<double>::infinity();
    const double err = std::abs(cost - pr.optimal_cost);
    const bool ok = r.solved() && err <= tolerance;
    if (!r.solved()) ++unsolved;
    if (!ok) ++mismatches;
    if (std::isfinite(err)) max_err = std::max(max_err, err);
    if (json) {
      nlohmann::json o;
      o["line"] = pr.line;
      o["start"] = {pr.start.i, pr.start.j, pr.start.k};
      o["goal"] = {pr.goal.i, pr.goal.j, pr.goal.k};
      o["optimum"] = pr.optimal_cost;
      o["status"] = toString(r.status);
      if (r.solved()) o["cost"] = cost;
      o["match"] = ok;
      o["expansions"] = r.expansions;
      o["seconds"] = r.planning_seconds;
      results.push_back(std::move(o));
    } else if (!quiet || !ok) {
      std::printf("%zu  %d  (%d %d %d) -> (%d %d %d)  %.8f  %.8f  %.2e  %zu  %.3f%s\n", i + 1,
                  pr.line, pr.start.i, pr.start.j, pr.start.k, pr.goal.i, pr.goal.j, pr.goal.k,
                  pr.optimal_cost, cost, err, r.expansions, r.planning_seconds * 1e3,
                  ok ? "" : (r.solved() ? "  MISMATCH" : "  UNSOLVED"));
    }
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = search_seconds > 0.0 ? double(expansions) / search_seconds : 0.0;
  if (json) {
    nlohmann::json j;
    j["map"] = map_path;
    j["dimensions"] = two_d ? 2 : 3;
    j["scen"] = scen_path;
    j["problems"] = n;
    j["mismatches"] = mismatches;
    j["unsolved"] = unsolved;
    j["max_abs_error"] = max_err;
    j["tolerance"] = tolerance;
    j["total_seconds"] = total;
    j["search_seconds"] = search_seconds;
    j["expansions"] = expansions;
    j["expansions_per_second"] = rate;
    j["results"] = std::move(results);
    std::cout << j.dump(1) << "\n";
  } else {
    std::printf("summary: %zu problems, %zu mismatches (%zu unsolved), max |cost - optimum| %.3e, "
                "%.3f s total (%.3f s searching), %zu expansions, %.2f M expansions/s\n",
                n, mismatches, unsolved, max_err, total, search_seconds, expansions, rate / 1e6);
  }
  return mismatches == 0 ? 0 : 1;
}

const skyplan_app::RegisterCommand reg("scen", "run Moving AI 3D or 2D benchmark problems (traditional A*)",
                                       run);

}  // namespace
