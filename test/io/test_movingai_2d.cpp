// Moving AI 2D benchmarks: on seeded random `.map` files whose `.map.scen` optima come from an
// independent brute-force Dijkstra (8-connected, octile costs, no corner cutting), the reader
// plus the traditional A* in benchmark mode reproduce every optimum, and `skyplan scen` reports
// them solved at optimum; corner cutting or passable trees would not.
#include "common/TestUtil.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/search/GridSearch.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace skyplan;

namespace {

struct Map2D {
  int w = 0, h = 0;
  std::vector<std::string> rows;  ///< rows[y][x]
  bool free(int x, int y) const {
    if (x < 0 || y < 0 || x >= w || y >= h) return false;
    const char c = rows[std::size_t(y)][std::size_t(x)];
    return c == '.' || c == 'G' || c == 'S';
  }
};

/// Random map: a border-free field of '.', 'G', 'S' with '@', 'T', 'W', 'O' obstacles.
Map2D randomMap(std::mt19937& rng, int w, int h, double fill) {
  Map2D m;
  m.w = w;
  m.h = h;
  std::bernoulli_distribution b(fill);
  const char passable[] = {'.', '.', '.', 'G', 'S'};
  const char blocked[] = {'@', '@', 'T', 'W', 'O'};
  std::uniform_int_distribution<int> pick(0, 4);
  for (int y = 0; y < h; ++y) {
    std::string r;
    for (int x = 0; x < w; ++x) r += b(rng) ? blocked[pick(rng)] : passable[pick(rng)];
    m.rows.push_back(r);
  }
  return m;
}

std::string mapText(const Map2D& m) {
  std::ostringstream os;
  os << "type octile\nheight " << m.h << "\nwidth " << m.w << "\nmap\n";
  for (const auto& r : m.rows) os << r << "\n";
  return os.str();
}

/// Single-source Dijkstra on the octile graph without corner cutting (independent of the search
/// core): distances from (sx, sy) to every cell, infinity where unreachable.
std::vector<double> dijkstra(const Map2D& m, int sx, int sy, bool corner_cutting = false) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(std::size_t(m.w) * m.h, inf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  d[std::size_t(sy * m.w + sx)] = 0.0;
  pq.push({0.0, sy * m.w + sx});
  while (!pq.empty()) {
    const auto [du, u] = pq.top();
    pq.pop();
    if (du > d[std::size_t(u)]) continue;
    const int x = u % m.w, y = u / m.w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int nx = x + dx, ny = y + dy;
        if (!m.free(nx, ny)) continue;
        if (dx && dy && !corner_cutting && (!m.free(x + dx, y) || !m.free(x, y + dy))) continue;
        const double nd = du + ((dx && dy) ? std::sqrt(2.0) : 1.0);
        if (nd < d[std::size_t(ny * m.w + nx)]) {
          d[std::size_t(ny * m.w + nx)] = nd;
          pq.push({nd, ny * m.w + nx});
        }
      }
  }
  return d;
}

struct Written {
  std::string map_path, scen_path;
  std::vector<double> optima;  ///< as printed in the file (8 decimals)
  std::vector<double> corner_cut;  ///< the same problems with corner cutting allowed
};

/// Writes NAME.map and NAME.map.scen with `n` reachable problems in the Moving AI layout.
Written writeBenchmark(std::mt19937& rng, const Map2D& m, const std::string& name, int n) {
  Written out;
  out.map_path = std::string(SKYPLAN_BINARY_DIR) + "/" + name + ".map";
  out.scen_path = out.map_path + ".scen";
  std::ofstream(out.map_path, std::ios::binary) << mapText(m);
  std::ostringstream scen;
  scen << "version 1\n";
  std::uniform_int_distribution<int> X(0, m.w - 1), Y(0, m.h - 1);
  int made = 0;
  for (int tries = 0; made < n && tries < 100 * n; ++tries) {
    const int sx = X(rng), sy = Y(rng), gx = X(rng), gy = Y(rng);
    if (!m.free(sx, sy) || !m.free(gx, gy)) continue;
    const double opt = dijkstra(m, sx, sy)[std::size_t(gy * m.w + gx)];
    if (!std::isfinite(opt)) continue;
    char line[256];
    std::snprintf(line, sizeof line, "%d\t%s.map\t%d\t%d\t%d\t%d\t%d\t%d\t%.8f\n", int(opt / 4),
                  name.c_str(), m.w, m.h, sx, sy, gx, gy, opt);
    scen << line;
    out.optima.push_back(std::strtod(std::strrchr(line, '\t') + 1, nullptr));
    out.corner_cut.push_back(dijkstra(m, sx, sy, true)[std::size_t(gy * m.w + gx)]);
    ++made;
  }
  std::ofstream(out.scen_path, std::ios::binary) << scen.str();
  return out;
}

SearchParams benchmarkParams() {
  SearchParams p = SearchParams::traditional();
  p.gamma = 0.0;
  p.heuristic = HeuristicType::Octile;
  return p;
}

/// `skyplan ARGS` with stderr merged into the output.
using skyplan::testutil::CliRun;

CliRun run(const std::string& args) {
  return skyplan::testutil::runCommand(std::string(SKYPLAN_BINARY_DIR) + "/apps/skyplan/skyplan " +
                                       args + " 2>&1");
}

}  // namespace

TEST(MovingAi2DScen, RandomMapsReproduceBruteForceOptima) {
  std::mt19937 rng(424242);
  int problems = 0, cut_cheaper = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int w = 8 + 9 * trial, h = 5 + 7 * trial;
    const Map2D m = randomMap(rng, w, h, 0.12 + 0.03 * (trial % 4));
    const Written wr = writeBenchmark(rng, m, "test_movingai_2d_r" + std::to_string(trial), 60);
    const VoxelGrid g = readMovingAi2DMap(wr.map_path);
    const MovingAiScenario sc = readMovingAi2DScenario(wr.scen_path);
    ASSERT_EQ(sc.problems.size(), wr.optima.size());
    ASSERT_NO_THROW(checkMovingAi2DScenario(sc, g, wr.scen_path));
    EXPECT_EQ(sc.map_path, wr.map_path);
    GridSearch search(g);
    for (std::size_t i = 0; i < sc.problems.size(); ++i) {
      const MovingAiProblem& pr = sc.problems[i];
      const SearchResult r = search.plan(g.cellCenter(pr.start), g.cellCenter(pr.goal), benchmarkParams());
      ASSERT_TRUE(r.solved()) << wr.scen_path << ":" << pr.line << ": " << r.message;
      EXPECT_NEAR(r.metrics.length, pr.optimal_cost, 1e-6) << wr.scen_path << ":" << pr.line;
      EXPECT_DOUBLE_EQ(pr.optimal_cost, wr.optima[i]);
      cut_cheaper += wr.corner_cut[i] < pr.optimal_cost - 1e-6;
      ++problems;
    }
  }
  EXPECT_GT(problems, 400);
  // The rule matters: with corner cutting many of these problems would be cheaper.
  EXPECT_GT(cut_cheaper, problems / 10);
}

TEST(MovingAi2DScen, SkyplanScenReportsAllAtOptimum) {
  std::mt19937 rng(99);
  const Map2D m = randomMap(rng, 48, 33, 0.2);
  const Written wr = writeBenchmark(rng, m, "test_movingai_2d_cli", 80);
  ASSERT_EQ(wr.optima.size(), 80u);
  CliRun r = run("scen --map " + wr.map_path + " --scen " + wr.scen_path + " --json");
  ASSERT_EQ(r.rc, 0) << r.out.substr(0, 800);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dimensions"], 2);
  EXPECT_EQ(j["problems"], 80);
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_EQ(j["unsolved"], 0);
  EXPECT_LT(j["max_abs_error"].get<double>(), 1e-6);
  EXPECT_EQ(j["results"][0]["start"][2], 0);
  r = run("scen --map " + wr.map_path + " --scen " + wr.scen_path + " --quiet");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("summary: 80 problems, 0 mismatches (0 unsolved)"), std::string::npos) << r.out;

  // A wrong optimum is a mismatch (exit 1); a scenario for another size is a MapError (exit 1).
  std::ifstream in(wr.scen_path);
  std::stringstream all;
  all << in.rdbuf();
  std::string text = all.str();
  const std::string bad = std::string(SKYPLAN_BINARY_DIR) + "/test_movingai_2d_cli_bad.map.scen";
  const auto last_tab = text.rfind('\t');
  std::ofstream(bad, std::ios::binary) << text.substr(0, last_tab + 1) << "1.00000000\n";
  r = run("scen --map " + wr.map_path + " --scen " + bad + " --quiet");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("MISMATCH"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 mismatches"), std::string::npos) << r.out;
  const std::string size = std::string(SKYPLAN_BINARY_DIR) + "/test_movingai_2d_cli_size.map.scen";
  std::ofstream(size, std::ios::binary)
      << "version 1\n0\ttest_movingai_2d_cli.map\t48\t34\t0\t0\t1\t1\t1.41421356\n";
  r = run("scen --map " + wr.map_path + " --scen " + size);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find(size + ":2: the problem is for a 48 x 34 map"), std::string::npos) << r.out;
  // A 3D scenario given with a 2D map: refused at its first problem line.
  r = run("scen --map " + wr.map_path + " --scen " + std::string(SKYPLAN_DATA_DIR) +
          "/Simple.3dmap.3dscen");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("Simple.3dmap.3dscen:2: bad problem line"), std::string::npos) << r.out;
}

// The one-layer map in the UAV planner's terms: z must lie in the layer [0, 1).
TEST(MovingAi2DScen, PointsOutsideTheLayerAreInvalid) {
  std::mt19937 rng(5);
  Map2D m = randomMap(rng, 20, 10, 0.0);
  const Written wr = writeBenchmark(rng, m, "test_movingai_2d_layer", 1);
  const VoxelGrid g = readMovingAi2DMap(wr.map_path);
  GridSearch search(g);
  SearchResult r = search.plan({0.5, 0.5, 0.5}, {19.5, 9.5, 0.5}, benchmarkParams());
  ASSERT_TRUE(r.solved());
  EXPECT_NEAR(r.metrics.length, 9 * std::sqrt(2.0) + 10, 1e-9);
  r = search.plan({0.5, 0.5, 1.5}, {19.5, 9.5, 0.5}, benchmarkParams());
  EXPECT_EQ(r.status, SearchStatus::InvalidStart);
}
