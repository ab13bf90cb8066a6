// Benchmark of the search core: improved against traditional A* on data/city25.cfg, the
// traditional A*'s expansion rate (city25 and Simple.3dmap), a corner-to-corner query on
// data/city1k.cfg, and the ablation table (each ingredient switched off in turn; lazy against
// eager line of sight). Prints figures; asserts nothing.
//
//   skyplan_search_bench [--repeats N] [--no-city1k] [--data DIR]
#include "skyplan/config/ConfigFile.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

using namespace skyplan;

namespace {

struct Query {
  UrbanMap map;
  Eigen::Vector3d start, goal;
};

Query loadQuery(const std::string& cfg_path) {
  const ConfigFile cfg = ConfigFile::load(cfg_path);
  MapConfig mc = parseMapConfig(cfg);
  const ProblemConfig pc = parseProblemConfig(cfg);
  Query q;
  q.map = buildConfigMap(mc, pc);
  q.start = resolveProblemPoint(pc, q.map, pc.start);
  q.goal = resolveProblemPoint(pc, q.map, pc.goal);
  return q;
}

struct Stats {
  double median_s = 0, min_s = 0;
  int runs = 0;          ///< how many runs the median and min are of
  const char* cap = "";  ///< why it stopped before the runs asked for ("" when it did not)
  SearchResult last;
};

/// Median and min over up to `repeats` runs. To bound the benchmark's time it stops early: after
/// the third run when a run took over 50 ms, and after any run that took over 5 s. Stats says
/// how many runs it made and which rule stopped it.
Stats repeat(GridSearch& search, const Query& q, const SearchParams& p, int repeats,
             const SearchLimits& limits = {}) {
  std::vector<double> t;
  Stats st;
  for (int r = 0; r < repeats; ++r) {
    st.last = search.plan(q.start, q.goal, p, limits);
    t.push_back(st.last.planning_seconds);
    if (r + 1 == repeats) break;
    if (st.last.planning_seconds > 5.0) {
      st.cap = "capped: a run took > 5 s";
      break;
    }
    if (st.last.planning_seconds > 0.05 && r >= 2) {
      st.cap = "capped: a run took > 50 ms";
      break;
    }
  }
  st.median_s = median(t);
  st.min_s = *std::min_element(t.begin(), t.end());
  st.runs = int(t.size());
  return st;
}

/// "median of 3 runs (capped: a run took > 50 ms)", or "median of 21 runs".
std::string runsNote(const Stats& s, const char* what = "median") {
  std::string note = std::string(what) + " of " + std::to_string(s.runs) +
                     (s.runs == 1 ? " run" : " runs");
  if (*s.cap) note += std::string(" (") + s.cap + ")";
  return note;
}

void printRow(const char* name, const Stats& s) {
  const SearchResult& r = s.last;
  std::string runs = std::to_string(s.runs);
  if (*s.cap) runs += std::string(" (") + s.cap + ")";
  std::printf("  %-28s %-7s %10.3f %10.3f %10zu %9zu %6zu %10.4f %10.4f %8.4f %5zu  %s\n", name,
              toString(r.status), s.median_s * 1e3, s.min_s * 1e3, r.expansions, r.los_checks,
              r.metrics.path_nodes, r.metrics.length, r.metrics.flight_cost, r.metrics.safety_cost,
              r.metrics.turns, runs.c_str());
}

void header() {
  std::printf("  %-28s %-7s %10s %10s %10s %9s %6s %10s %10s %8s %5s  %s\n", "planner", "status",
              "median ms", "min ms", "expansions", "los", "nodes", "length m", "flight", "safety",
              "turns", "runs (median and min are of)");
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 21;
  bool city1k = true;
  std::string data = SKYPLAN_DATA_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--no-city1k") {
      city1k = false;
    } else if (a == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--repeats N] [--no-city1k] [--data DIR]\n", argv[0]);
      return 2;
    }
  }
  try {
    // ---- city25: improved against traditional, and the ablation table ----
    const Query q = loadQuery(data + "/city25.cfg");
    std::printf("data/city25.cfg: %s, start (%.2f %.2f %.2f) goal (%.2f %.2f %.2f), up to %d runs a "
                "row (after 3 when a run takes > 50 ms, after 1 when a run takes > 5 s)\n",
                q.map.description.c_str(), q.start.x(), q.start.y(), q.start.z(), q.goal.x(),
                q.goal.y(), q.goal.z(), repeats);
    GridSearch search(q.map.grid);
    header();
    const Stats imp = repeat(search, q, SearchParams::improved(), repeats);
    const Stats fast = repeat(search, q, SearchParams::fast(), repeats);
    const Stats precise = repeat(search, q, SearchParams::precise(), repeats);
    const Stats trad = repeat(search, q, SearchParams::traditional(), repeats);
    printRow("improved A* (paper defaults)", imp);
    printRow("improved A*, fast preset", fast);
    printRow("improved A*, precise preset", precise);
    printRow("traditional A*", trad);
    for (const auto& [name, st] : {std::pair<const char*, const Stats*>{"paper defaults", &imp},
                                   std::pair<const char*, const Stats*>{"fast preset", &fast},
                                   std::pair<const char*, const Stats*>{"precise preset", &precise}})
      std::printf("  improved (%s): %s %.3f ms (target <= 1 ms), %zu nodes (target <= 11), "
                  "flight cost %.4f vs traditional %.4f (target: below)\n",
                  name, runsNote(*st).c_str(), st->median_s * 1e3, st->last.metrics.path_nodes,
                  st->last.metrics.flight_cost, trad.last.metrics.flight_cost);

    std::printf("\nablation on data/city25.cfg (each ingredient of the improved A* off in turn):\n");
    header();
    struct Variant {
      const char* name;
      SearchParams p;
    };
    std::vector<Variant> variants;
    variants.push_back({"improved (lazy LOS)", SearchParams::improved()});
    {
      SearchParams p = SearchParams::improved();
      p.line_of_sight = LineOfSightMode::Eager;
      variants.push_back({"improved, eager LOS", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.adaptive_weights = false;
      variants.push_back({"- adaptive weights", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.line_of_sight = LineOfSightMode::Off;
      variants.push_back({"- line of sight", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.shortcut = false;
      variants.push_back({"- shortcut", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.line_of_sight = LineOfSightMode::Eager;
      p.shortcut = false;
      variants.push_back({"- shortcut, eager LOS", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.gamma = 0.0;
      variants.push_back({"- safety cost (gamma 0)", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.alpha_max = 1.0;
      variants.push_back({"alpha_max 1 (beta adaptive)", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.goal_line_of_sight = true;
      variants.push_back({"+ goal line of sight", p});
    }
    {
      SearchParams p = SearchParams::improved();
      p.refine = true;
      variants.push_back({"paper + refine", p});
    }
    variants.push_back({"fast preset (lazy)", SearchParams::fast()});
    {
      SearchParams p = SearchParams::fast();
      p.refine = false;
      variants.push_back({"fast preset - refine", p});
    }
    {
      SearchParams p = SearchParams::fast();
      p.stride = 1;
      variants.push_back({"fast preset, stride 1", p});
    }
    {
      SearchParams p = SearchParams::fast();
      p.stride = 1;
      p.beta0 = p.beta_min = 1.3;
      variants.push_back({"beta 1.3, stride 1 (old)", p});
    }
    variants.push_back({"precise preset", SearchParams::precise()});
    {
      SearchParams p = SearchParams::precise();
      p.stride = 1;
      variants.push_back({"precise preset, stride 1", p});
    }
    {
      SearchParams p = SearchParams::fast();
      p.line_of_sight = LineOfSightMode::Eager;
      variants.push_back({"fast preset, eager LOS", p});
    }
    {
      SearchParams p = SearchParams::fast();
      p.line_of_sight = LineOfSightMode::Off;
      variants.push_back({"fast preset - line of sight", p});
    }
    {
      SearchParams p = SearchParams::fast();
      p.shortcut = false;
      variants.push_back({"fast preset - shortcut", p});
    }
    {
      SearchParams p = SearchParams::fast();
      p.gamma = 0.0;
      variants.push_back({"fast preset - safety cost", p});
    }
    variants.push_back({"traditional (all off)", SearchParams::traditional()});
    for (const Variant& v : variants) printRow(v.name, repeat(search, q, v.p, repeats));
    std::printf("  (flight cost = length + gamma x safety, gamma = 1; the gamma-0 row's flight "
                "column is its own objective, i.e. its length)\n");

    // ---- expansion rate of the traditional A* ----
    // Rates from the median query time (city25) and the median of five passes over the first
    // 2000 Simple.3dmap problems: robust to the other tenants of a shared machine.
    std::printf("\ntraditional A* expansion rate:\n");
    {
      std::vector<double> secs;
      std::size_t exps = 0;
      for (int r = 0; r < repeats; ++r) {
        const SearchResult res = search.plan(q.start, q.goal, SearchParams::traditional());
        secs.push_back(res.planning_seconds);
        exps = res.expansions;
      }
      const double med = median(secs);
      std::printf("  city25 query: %zu expansions per query, median of %zu runs %.2f ms: %.2f M "
                  "expansions/s (best run %.2f M/s)\n",
                  exps, secs.size(), med * 1e3, double(exps) / med / 1e6, double(exps) / *std::min_element(secs.begin(), secs.end()) / 1e6);
    }
    {
      const VoxelGrid g = readMovingAiMap(data + "/Simple.3dmap");
      const MovingAiScenario sc = readMovingAiScenario(data + "/Simple.3dmap.3dscen");
      GridSearch s2(g);
      SearchParams p = SearchParams::traditional();
      p.gamma = 0.0;
      p.heuristic = HeuristicType::Octile;
      std::vector<double> pass_secs;
      std::size_t exps = 0;
      const std::size_t n = std::min<std::size_t>(sc.problems.size(), 2000);
      for (int pass = 0; pass < 5; ++pass) {
        double secs = 0;
        exps = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const auto& pr = sc.problems[i];
          const SearchResult res = s2.plan(g.cellCenter(pr.start), g.cellCenter(pr.goal), p);
          secs += res.planning_seconds;
          exps += res.expansions;
        }
        pass_secs.push_back(secs);
      }
      const double secs = median(pass_secs);
      std::printf("  Simple.3dmap, first %zu problems: %zu expansions, median of %zu passes %.3f s: "
                  "%.2f M expansions/s\n",
                  n, exps, pass_secs.size(), secs, double(exps) / secs / 1e6);
      // A query that must flood: the expansion rate without the heuristic's help.
      SearchParams flood = p;
      double fsecs = 0;
      std::size_t fexps = 0;
      for (std::size_t i = 0; i < 20; ++i) {
        const auto& pr = sc.problems[sc.problems.size() - 1 - i];  // the longest problems
        const SearchResult res = s2.plan(g.cellCenter(pr.start), g.cellCenter(pr.goal), flood);
        fsecs += res.planning_seconds;
        fexps += res.expansions;
      }
      std::printf("  Simple.3dmap, 20 longest problems: %zu expansions, %.3f s (one pass), %.2f M "
                  "expansions/s\n",
                  fexps, fsecs, double(fexps) / fsecs / 1e6);
    }

    // ---- city1k corner to corner ----
    if (city1k) {
      std::printf("\ndata/city1k.cfg (building the map) ...\n");
      std::fflush(stdout);
      const Query big = loadQuery(data + "/city1k.cfg");
      std::printf("  %s, built in %.2f s\n", big.map.description.c_str(), big.map.build_seconds);
      GridSearch s3(big.map.grid);
      header();
      const int r3 = std::max(1, std::min(repeats, 5));
      SearchLimits lim;
      lim.time_limit_seconds = 60.0;
      printRow("improved A*, fast preset", repeat(s3, big, SearchParams::fast(), r3));
      printRow("improved A*, precise preset", repeat(s3, big, SearchParams::precise(), r3));
      {
        SearchParams p = SearchParams::fast();
        p.stride = 1;
        printRow("fast preset, stride 1", repeat(s3, big, p, r3));
      }
      {
        SearchParams p = SearchParams::fast();
        p.line_of_sight = LineOfSightMode::Eager;
        printRow("fast preset, eager LOS", repeat(s3, big, p, r3));
      }
      printRow("improved (paper defaults)", repeat(s3, big, SearchParams::improved(), 1, lim));
      printRow("traditional A*", repeat(s3, big, SearchParams::traditional(), 1, lim));
      std::printf("  (up to %d runs a row; 1 run and a 60 s time limit per query for the last "
                  "two rows)\n",
                  r3);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "search_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
