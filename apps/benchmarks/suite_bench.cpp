// The query suite behind SearchParams::fast(): corner-to-corner queries on generated
// cities of several densities and seeds, not the one data/city25.cfg query. For each planner
// configuration it prints the planning time, the flight cost against a near-optimal reference
// (Lazy Theta* with alpha = beta = 1, i.e. F = G + gamma S + H: any-angle, cost-driven, slow),
// how often it beats the traditional A*'s cost, and its path nodes. Prints figures; asserts
// nothing.
//
//   skyplan_suite_bench [--densities 0.15,0.2,0.25] [--seeds N] [--queries N] [--paper]
//
// The cities are data/city25.cfg's [map] with the density and seed replaced (seeds 101...);
// queries start within 10 m of one corner and end within 10 m of the opposite one, 1.5-3.5 m
// above the ground, alternating the two diagonals. --paper adds the paper's weights (slow).
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace skyplan;

namespace {

struct Config {
  std::string name;
  SearchParams params;
};

struct Tally {
  std::vector<double> ms, ratio;
  std::vector<std::size_t> nodes;
  int below_traditional = 0, solved = 0, failed = 0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> densities = {0.15, 0.20, 0.25};
  int seeds = 4, queries = 4;
  bool paper = false;
  std::string data = SKYPLAN_DATA_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--densities" && i + 1 < argc) {
      densities.clear();
      std::stringstream ss(argv[++i]);
      std::string item;
      while (std::getline(ss, item, ',')) densities.push_back(std::atof(item.c_str()));
    } else if (a == "--seeds" && i + 1 < argc) {
      seeds = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--queries" && i + 1 < argc) {
      queries = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--paper") {
      paper = true;
    } else if (a == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: %s [--densities a,b,...] [--seeds N] [--queries N] [--paper] [--data DIR]\n",
                   argv[0]);
      return 2;
    }
  }
  std::vector<Config> configs;
  configs.push_back({"fast preset (stride 2, beta 1.2)", SearchParams::fast()});
  {
    SearchParams p = SearchParams::fast();
    p.refine = false;
    configs.push_back({"fast preset - refine", p});
  }
  configs.push_back({"precise preset (beta 1.1)", SearchParams::precise()});
  {
    SearchParams p = SearchParams::precise();
    p.refine = false;
    configs.push_back({"precise preset - refine", p});
  }
  // Other weights on the lattice, and on every cell (stride 1; beta 1.3 was the fast preset
  // before the lattice).
  for (const int stride : {2, 1}) {
    for (const double beta : {1.5, 1.3, 1.2, 1.1, 1.05}) {
      if (stride == 2 && (beta == 1.2 || beta == 1.1)) continue;  // the presets above
      SearchParams p = SearchParams::fast();
      p.stride = stride;
      p.beta0 = p.beta_min = beta;
      char name[64];
      std::snprintf(name, sizeof name, "stride %d, beta %.3g, refine", stride, beta);
      configs.push_back({name, p});
    }
  }
  if (paper) {
    configs.push_back({"paper's weights", SearchParams::improved()});
    SearchParams p = SearchParams::improved();
    p.refine = true;
    configs.push_back({"paper's weights + refine", p});
  }
  configs.push_back({"traditional A*", SearchParams::traditional()});
  SearchParams reference = SearchParams::improved();
  reference.adaptive_weights = false;
  std::vector<Tally> tally(configs.size());
  int n_queries = 0;
  try {
    const ConfigFile cfg = ConfigFile::load(data + "/city25.cfg");
    for (const double density : densities) {
      for (int s = 0; s < seeds; ++s) {
        MapConfig mc = parseMapConfig(cfg);
        mc.density = density;
        mc.seed = std::uint64_t(101 + s);
        const UrbanMap map = buildMap(mc, {});
        const VoxelGrid& g = map.grid;
        GridSearch search(g);
        std::mt19937 rng(std::uint32_t(1000 * density + s));
        auto pick = [&](double x0, double y0) {
          for (;;) {
            const Eigen::Vector3d p(x0 + double(rng() % 10) + 0.5, y0 + double(rng() % 10) + 0.5,
                                    double(rng() % 3) + 1.5);
            CellIndex c;
            if (g.worldToCell(p, c) && g.at(c) == Voxel::Free) return p;
          }
        };
        const double far_x = g.nx() - 12.0, far_y = g.ny() - 12.0;
        for (int q = 0; q < queries; ++q) {
          const bool main_diagonal = q % 2 == 0;
          const Eigen::Vector3d start = main_diagonal ? pick(2, 2) : pick(2, far_y);
          const Eigen::Vector3d goal = main_diagonal ? pick(far_x, far_y) : pick(far_x, 2);
          const SearchResult ref = search.plan(start, goal, reference);
          const SearchResult trad = search.plan(start, goal, SearchParams::traditional());
          if (!ref.solved() || !trad.solved()) continue;
          ++n_queries;
          for (std::size_t c = 0; c < configs.size(); ++c) {
            const SearchResult r = search.plan(start, goal, configs[c].params);
            Tally& t = tally[c];
            if (!r.solved()) {
              ++t.failed;
              continue;
            }
            ++t.solved;
            t.ms.push_back(r.planning_seconds * 1e3);
            t.ratio.push_back(r.metrics.flight_cost / ref.metrics.flight_cost);
            t.nodes.push_back(r.metrics.path_nodes);
            if (r.metrics.flight_cost < trad.metrics.flight_cost - 1e-9) ++t.below_traditional;
          }
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skyplan_suite_bench: %s\n", e.what());
    return 1;
  }
  std::printf("%d corner-to-corner queries on %zu x %d generated 100 x 100 x 20 cities (densities",
              n_queries, densities.size(), seeds);
  for (double d : densities) std::printf(" %.2f", d);
  std::printf("); cost ratio = flight cost / reference (alpha = beta = 1 Lazy Theta*); "
              "median / p90 / ratio / nodes are over each planner's solved queries, one run each "
              "(their count is the denominator of '< trad A*')\n");
  std::printf("  %-32s %9s %9s %8s %8s %8s %10s %6s %6s %6s\n", "planner", "median ms", "p90 ms",
              "ratio", "med.", "max", "< trad A*", "nodes", "max", "<= 11");
  for (std::size_t c = 0; c < configs.size(); ++c) {
    const Tally& t = tally[c];
    if (t.ratio.empty()) continue;
    double mean = 0.0, nodes = 0.0;
    std::size_t max_nodes = 0;
    int le11 = 0;
    for (double r : t.ratio) mean += r;
    for (std::size_t n : t.nodes) {
      nodes += double(n);
      max_nodes = std::max(max_nodes, n);
      le11 += n <= 11;
    }
    mean /= double(t.ratio.size());
    nodes /= double(t.nodes.size());
    std::printf("  %-32s %9.3f %9.3f %8.4f %8.4f %8.4f %6d/%-3d %6.1f %6zu %3d/%-3d%s\n",
                configs[c].name.c_str(), quantile(t.ms, 0.5), quantile(t.ms, 0.9), mean,
                quantile(t.ratio, 0.5), quantile(t.ratio, 1.0), t.below_traditional, t.solved,
                nodes, max_nodes, le11, t.solved, t.failed ? "  (some failed)" : "");
  }
  return 0;
}
