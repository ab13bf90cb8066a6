// Moving AI 2D `.map` / `.map.scen` readers (one-layer grids), their bad input, the `.map`
// source of [map], and the conservative resampling of `.3dmap` / `.map` to map.resolution.
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include "common/TestUtil.h"

#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace skyplan;

namespace {

std::string tmpFile(const std::string& name, const std::string& content) {
  const std::string p = std::string(SKYPLAN_BINARY_DIR) + "/test_moving_ai_2d_" + name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

MapConfig configFor(const std::string& text) {
  return parseMapConfig(ConfigFile::parse(text, std::string(SKYPLAN_BINARY_DIR) + "/x.cfg"));
}

}  // namespace

TEST(MovingAi2D, CellConventionAndCharacters) {
  // Row y counted from the top is grid j = y; column x is i = x; one layer.
  const auto p = tmpFile("chars.map",
                         "type octile\nheight 3\nwidth 5\nmap\n"
                         ".G S@\n"  // a space is not a map character: replaced below
                         ".....\n"
                         "OTW..\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { readMovingAi2DMap(p); }, {p + ":5:", "column 3", "' '"});
  const auto q = tmpFile("chars2.map",
                         "type octile\r\nheight 3\r\nwidth 5\r\nmap\r\n.GSS@\r\n.....\r\nOTW..\r\n\r\n");
  const VoxelGrid g = readMovingAi2DMap(q);
  EXPECT_EQ(g.nx(), 5);
  EXPECT_EQ(g.ny(), 3);
  EXPECT_EQ(g.nz(), 1);
  EXPECT_EQ(g.resolution(), 1.0);
  const char* rows[] = {".GSS@", ".....", "OTW.."};
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      const char c = rows[y][x];
      const bool blocked = c == '@' || c == 'O' || c == 'T' || c == 'W';
      EXPECT_EQ(g.at(x, y, 0), blocked ? Voxel::Obstacle : Voxel::Free) << x << " " << y;
    }
  EXPECT_EQ(g.counts().obstacle, 4u);
  // Width and height in either order.
  const auto r = tmpFile("order.map", "type octile\nwidth 2\nheight 1\nmap\n.@\n");
  const VoxelGrid h = readMovingAi2DMap(r);
  EXPECT_EQ(h.nx(), 2);
  EXPECT_EQ(h.ny(), 1);
  EXPECT_EQ(h.at(1, 0, 0), Voxel::Obstacle);
}

TEST(MovingAi2D, ScenarioColumns) {
  const auto p = tmpFile("a.map.scen",
                         "version 1\n"
                         "0\ta.map\t5\t3\t0\t1\t4\t2\t4.41421356\n"
                         "\n"
                         "3 a.map 5 3 1 1 2 1 1\n");  // blanks accepted too
  const MovingAiScenario sc = readMovingAi2DScenario(p);
  EXPECT_EQ(sc.map_name, "a.map");
  EXPECT_EQ(sc.map_path, std::string(SKYPLAN_BINARY_DIR) + "/a.map");
  ASSERT_EQ(sc.problems.size(), 2u);
  EXPECT_EQ(sc.problems[0].bucket, 0);
  EXPECT_EQ(sc.problems[0].map_width, 5);
  EXPECT_EQ(sc.problems[0].map_height, 3);
  EXPECT_EQ(sc.problems[0].start, (CellIndex{0, 1, 0}));
  EXPECT_EQ(sc.problems[0].goal, (CellIndex{4, 2, 0}));
  EXPECT_DOUBLE_EQ(sc.problems[0].optimal_cost, 4.41421356);
  EXPECT_EQ(sc.problems[0].line, 2);
  EXPECT_EQ(sc.problems[1].bucket, 3);
  EXPECT_EQ(sc.problems[1].line, 4);
  const auto v10 = tmpFile("v10.map.scen", "version 1.0\n");
  EXPECT_TRUE(readMovingAi2DScenario(v10).problems.empty());

  const VoxelGrid g(5, 3, 1, 1.0);
  EXPECT_NO_THROW(checkMovingAi2DScenario(sc, g, p));
  const VoxelGrid wrong(5, 4, 1, 1.0);
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { checkMovingAi2DScenario(sc, wrong, p); }, {p + ":2:", "5 x 3", "5 x 4"});
  const auto out = tmpFile("out.map.scen", "version 1\n0\ta.map\t5\t3\t0\t1\t5\t2\t4\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { checkMovingAi2DScenario(readMovingAi2DScenario(out), g, out); },
              {out + ":2:", "goal (5, 2)", "outside"});
}

TEST(MovingAi2D, DetectsTheKindByHeaderThenName) {
  EXPECT_TRUE(isMovingAi2DMap(tmpFile("k1.txt", "type octile\n")));
  EXPECT_FALSE(isMovingAi2DMap(tmpFile("k2.map", "voxel 1 1 1\n")));  // the header wins
  EXPECT_TRUE(isMovingAi2DMap("/nonexistent/x.map"));
  EXPECT_FALSE(isMovingAi2DMap("/nonexistent/x.3dmap"));
}

TEST(MovingAi2D, BadInput) {
  const std::string H = "type octile\nheight 2\nwidth 3\nmap\n";
  skyplan::testutil::expectThrowWith<skyplan::MapError>([] { readMovingAi2DMap("/nonexistent/x.map"); }, {"/nonexistent/x.map"});
  skyplan::testutil::expectThrowWith<skyplan::MapError>([] { readMovingAi2DMap(SKYPLAN_BINARY_DIR); }, {"directory"});
  struct Case {
    std::string name, text;
    std::vector<std::string> frags;
  };
  const std::vector<Case> cases = {
      {"empty.map", "", {"empty"}},
      {"blank.map", "\n \n", {"no 'type octile' header"}},
      {"nul.map", std::string("type octile\n\0", 13), {"NUL"}},
      {"type.map", "type hex\nheight 1\nwidth 1\nmap\n.\n", {":1:", "unsupported map type 'hex'"}},
      {"notype.map", "height 1\nwidth 1\nmap\n.\n", {":1:", "expected 'type octile'"}},
      {"h0.map", "type octile\nheight 0\nwidth 3\nmap\n", {":2:", "height 0", "1 to 10^6"}},
      {"hx.map", "type octile\nheight two\nwidth 3\nmap\n", {":2:", "expected 'height N'"}},
      {"h2.map", "type octile\nheight 2\nheight 2\nwidth 3\nmap\n", {":3:", "height twice"}},
      {"now.map", "type octile\nheight 2\nmap\n", {":3:", "lacks its width"}},
      {"junk.map", "type octile\nheight 2\nwidth 3\nsize 4\nmap\n", {":4:", "bad .map header line"}},
      {"nomap.map", "type octile\nheight 2\nwidth 3\n", {"header ends before its 'map' line"}},
      {"short.map", H + "...\n..\n", {":6:", "row 1 has 2 characters", "width 3"}},
      {"long.map", H + "....\n...\n", {":5:", "row 0 has 4 characters"}},
      {"rows.map", H + "...\n..\n", {":6:", "row 1 has 2 characters"}},
      {"rows2.map", "type octile\nheight 3\nwidth 2\nmap\n..\n..\n", {":6:", "ends after 2 map rows", "height 3"}},
      {"blankrow.map", "type octile\nheight 3\nwidth 2\nmap\n..\n\n..\n", {":6:", "row 1 has 0 characters"}},
      {"claim.map", "type octile\nheight 40000\nwidth 40000\nmap\n...\n", {":4:", "40000 x 40000 cells, more than the file's"}},
      {"extra.map", H + "...\n...\n.@.\n", {":7:", "extra line"}},
      {"char.map", H + "...\n.x.\n", {":6:", "column 2", "'x'"}},
      {"tab.map", H + "...\n.\t.\n", {":6:", "0x09"}},
      {"huge.map", "type octile\nheight 1000000\nwidth 1000000\nmap\n", {":4:", "limit"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto p = tmpFile(c.name, c.text);
    std::vector<std::string> frags = c.frags;
    frags.push_back(p);
    skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { readMovingAi2DMap(p); }, frags);
  }
  const std::vector<Case> scens = {
      {"empty.map.scen", "", {"empty"}},
      {"blank.map.scen", "\n", {"no 'version 1' line"}},
      {"ver.map.scen", "version 2\n", {":1:", "expected 'version 1'"}},
      {"cols.map.scen", "version 1\n0\ta.map\t5\t3\t0\t1\t4\t2\n", {":2:", "9 tab-separated"}},
      {"neg.map.scen", "version 1\n0\ta.map\t5\t3\t-1\t1\t4\t2\t3\n", {":2:", "bad problem line"}},
      {"num.map.scen", "version 1\n0\ta.map\t5\t3\t0\t1\t4\t2\tx\n", {":2:", "bad problem line"}},
      {"inf.map.scen", "version 1\n0\ta.map\t5\t3\t0\t1\t4\t2\tinf\n", {":2:", "bad problem line"}},
      {"noname.map.scen", "version 1\n0\t\t5\t3\t0\t1\t4\t2\t3\n", {":2:", "bad problem line"}},
      {"two.map.scen", "version 1\n0\ta.map\t5\t3\t0\t1\t4\t2\t3\n0\tb.map\t5\t3\t0\t1\t4\t2\t3\n",
       {":3:", "names map 'b.map'", "'a.map'"}},
      {"3d.map.scen", "version 1\nSimple.3dmap\n1 2 3 4 5 6 7.5 1\n", {":2:", "bad problem line"}},
  };
  for (const Case& c : scens) {
    SCOPED_TRACE(c.name);
    const auto p = tmpFile(c.name, c.text);
    std::vector<std::string> frags = c.frags;
    frags.push_back(p);
    skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { readMovingAi2DScenario(p); }, frags);
  }
}

TEST(MovingAi2D, MapSourceIsOneLayer) {
  const auto p = tmpFile("src.map", "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n");
  const MapConfig cfg = configFor("[map]\nsource = test_moving_ai_2d_src.map\nbuffer = 0\n");
  EXPECT_EQ(cfg.source_path, p);
  EXPECT_FALSE(cfg.resolution_given);
  const UrbanMap m = buildMap(cfg);
  EXPECT_EQ(m.grid, readMovingAi2DMap(p));
  EXPECT_NE(m.description.find("one layer (z in [0, 1))"), std::string::npos) << m.description;
  // Upper-case extension, absolute path.
  EXPECT_NO_THROW(configFor("[map]\nsource = /x/B.MAP\n"));
  // Still refused: an unknown extension (the message lists .map).
  try {
    configFor("[map]\nsource = a.mapx\n");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(".3dmap, .map,"), std::string::npos) << e.what();
  }
}

// ---- Resampling ------------------------------------------------------------------------------

namespace {

struct RandomMap {
  int nx, ny, nz;
  std::vector<CellIndex> blocked;
  std::string text;
};

RandomMap randomMap(std::mt19937& rng, int max_side, double fill) {
  std::uniform_int_distribution<int> side(1, max_side);
  RandomMap m{side(rng), side(rng), side(rng), {}, {}};
  std::bernoulli_distribution b(fill);
  std::ostringstream os;
  os << "voxel " << m.nx << " " << m.ny << " " << m.nz << "\n";
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i)
        if (b(rng)) {
          m.blocked.push_back({i, j, k});
          os << i << " " << j << " " << k << "\n";
        }
  m.text = os.str();
  return m;
}

/// Brute force from the definition: coarse cell c of side p/q spans [c p/q, (c+1) p/q), voxel v
/// spans [v, v+1); they overlap with positive length iff c p < (v+1) q and v q < (c+1) p. A cell
/// is obstacle when, on every axis, it overlaps a blocked voxel, or when it reaches past n
/// ((c+1) p > n q) on some axis.
std::vector<std::uint8_t> bruteForce(const RandomMap& m, long long p, long long q, int cx, int cy,
                                     int cz, bool keep_layers) {
  std::vector<std::uint8_t> out(std::size_t(cx) * cy * cz, 0);
  auto id = [&](int i, int j, int k) { return (std::size_t(k) * cy + j) * cx + i; };
  const long long n[3] = {m.nx, m.ny, m.nz};
  const int c[3] = {cx, cy, cz};
  for (int k = 0; k < cz; ++k)
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        const long long ci[3] = {i, j, k};
        bool blocked = false;
        for (int a = 0; a < 3; ++a) {
          const bool layer = keep_layers && a == 2;
          if (!layer && (ci[a] + 1) * p > n[a] * q) blocked = true;
        }
        for (const CellIndex& v : m.blocked) {
          if (blocked) break;
          const long long vi[3] = {v.i, v.j, v.k};
          bool all = true;
          for (int a = 0; a < 3 && all; ++a) {
            if (keep_layers && a == 2) {
              all = vi[a] == ci[a];
            } else {
              all = ci[a] * p < (vi[a] + 1) * q && vi[a] * q < (ci[a] + 1) * p;
            }
          }
          blocked = all;
        }
        out[id(i, j, k)] = blocked ? 1 : 0;
      }
  (void)c;
  return out;
}

}  // namespace

TEST(MovingAiResample, MatchesBruteForceAtManyResolutions) {
  std::mt19937 rng(20261215);
  struct R {
    double res;
    long long p, q;
  };
  const std::vector<R> rs = {{2, 2, 1},     {3, 3, 1},     {0.5, 1, 2}, {1.5, 3, 2},
                             {2.5, 5, 2},   {0.75, 3, 4},  {0.3, 3, 10}, {1.2, 6, 5},
                             {4.0 / 3, 4, 3}, {7, 7, 1}};
  int maps = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const RandomMap m = randomMap(rng, 11, trial % 3 == 0 ? 0.02 : 0.15);
    const auto path = tmpFile("rs" + std::to_string(trial) + ".3dmap", m.text);
    const VoxelGrid fine = readMovingAiMap(path);
    for (const R& r : rs) {
      SCOPED_TRACE(path + " at " + std::to_string(r.res));
      bool partial = false;
      const VoxelGrid g = resampleMovingAiGrid(fine, r.res, false, std::size_t(1) << 30, path, &partial);
      EXPECT_DOUBLE_EQ(g.resolution(), double(r.p) / double(r.q));
      EXPECT_EQ(g.nx(), (m.nx * r.q + r.p - 1) / r.p);
      EXPECT_EQ(g.ny(), (m.ny * r.q + r.p - 1) / r.p);
      EXPECT_EQ(g.nz(), (m.nz * r.q + r.p - 1) / r.p);
      EXPECT_EQ(partial, (m.nx * r.q) % r.p != 0 || (m.ny * r.q) % r.p != 0 ||
                             (m.nz * r.q) % r.p != 0);
      const auto want = bruteForce(m, r.p, r.q, g.nx(), g.ny(), g.nz(), false);
      std::size_t diff = 0;
      for (std::size_t c = 0; c < g.size(); ++c)
        diff += (g.at(c) == Voxel::Obstacle) != (want[c] == 1);
      EXPECT_EQ(diff, 0u);
      // Property: a point inside a blocked voxel never lies in a free cell.
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (const CellIndex& v : m.blocked)
        for (int s = 0; s < 4; ++s) {
          const Eigen::Vector3d pt(v.i + u(rng), v.j + u(rng), v.k + u(rng));
          ASSERT_EQ(g.atPoint(pt), Voxel::Obstacle) << pt.transpose();
        }
      // Exact refinement: at 1/q (q integer) the blocked cells are exactly the voxels' q^3 sub-cells.
      if (r.p == 1) {
        EXPECT_FALSE(partial);
        EXPECT_EQ(g.counts().obstacle, m.blocked.size() * std::size_t(r.q * r.q * r.q));
      }
    }
    ++maps;
  }
  EXPECT_EQ(maps, 12);
}

TEST(MovingAiResample, TwoDimensionalKeepsItsLayer) {
  std::mt19937 rng(7);
  std::bernoulli_distribution b(0.2);
  for (int trial = 0; trial < 6; ++trial) {
    const int W = 5 + trial * 3, H = 4 + trial * 2;
    RandomMap m{W, H, 1, {}, {}};
    std::ostringstream os;
    os << "type octile\nheight " << H << "\nwidth " << W << "\nmap\n";
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const bool blk = b(rng);
        if (blk) m.blocked.push_back({x, y, 0});
        os << (blk ? (x % 2 ? 'T' : '@') : '.');
      }
      os << "\n";
    }
    const auto path = tmpFile("rs2d" + std::to_string(trial) + ".map", os.str());
    for (const double res : {2.0, 0.5, 1.5}) {
      const MapConfig cfg = configFor("[map]\nsource = test_moving_ai_2d_rs2d" +
                                      std::to_string(trial) + ".map\nbuffer = 0\nresolution = " +
                                      std::to_string(res) + "\n");
      EXPECT_TRUE(cfg.resolution_given);
      const UrbanMap um = buildMap(cfg);
      const VoxelGrid& g = um.grid;
      EXPECT_EQ(g.nz(), 1);
      EXPECT_DOUBLE_EQ(g.resolution(), res);
      const long long p = res == 1.5 ? 3 : res == 2.0 ? 2 : 1, q = res == 0.5 ? 2 : p == 3 ? 2 : 1;
      const auto want = bruteForce(m, p, q, g.nx(), g.ny(), 1, true);
      for (std::size_t c = 0; c < g.size(); ++c)
        EXPECT_EQ(g.at(c) == Voxel::Obstacle, want[c] == 1) << path << " res " << res << " cell " << c;
      EXPECT_NE(um.description.find("resampled from 1 m to"), std::string::npos) << um.description;
      EXPECT_NE(um.description.find("one layer (z in [0, " + std::string(res == 2.0 ? "2" : res == 0.5 ? "0.5" : "1.5") + "))"),
                std::string::npos) << um.description;
    }
  }
}

TEST(MovingAiResample, AbsentOrOneIsTodaysMapBitForBit) {
  const std::string data = std::string(SKYPLAN_DATA_DIR) + "/";
  VoxelGrid today = readMovingAiMap(data + "Simple.3dmap");
  applySafetyBuffer(today, 1.0);
  for (const std::string extra : {"", "resolution = 1\n", "resolution = 1.0\n"}) {
    const MapConfig cfg = configFor("[map]\nsource = " + data + "Simple.3dmap\n" + extra);
    EXPECT_EQ(cfg.resolution_given, !extra.empty());
    const UrbanMap m = buildMap(cfg);
    EXPECT_TRUE(m.grid == today) << extra;
    EXPECT_TRUE(m.warnings.empty());
    EXPECT_NE(m.description.find("1 m cells"), std::string::npos) << m.description;
  }
  // Coarser: 105 x 132 x 105 voxels at 2 m -> 53 x 66 x 53 cells, the far x and z faces partial.
  const UrbanMap m2 =
      buildMap(configFor("[map]\nsource = " + data + "Simple.3dmap\nresolution = 2\nbuffer = 0\n"));
  EXPECT_EQ(m2.grid.nx(), 53);
  EXPECT_EQ(m2.grid.ny(), 66);
  EXPECT_EQ(m2.grid.nz(), 53);
  ASSERT_EQ(m2.warnings.size(), 1u);
  EXPECT_NE(m2.warnings[0].find("not a multiple of 2 m"), std::string::npos) << m2.warnings[0];
  EXPECT_NE(m2.description.find("resampled from 1 m to 2 m cells"), std::string::npos);
  const VoxelGrid fine = readMovingAiMap(data + "Simple.3dmap");
  for (std::size_t c = 0; c < fine.size(); ++c)
    if (fine.at(c) == Voxel::Obstacle) {
      const CellIndex v = fine.cellOf(c);
      ASSERT_EQ(m2.grid.at(v.i / 2, v.j / 2, v.k / 2), Voxel::Obstacle);
    }
}

TEST(MovingAiResample, BadResolutions) {
  const VoxelGrid g(4, 4, 4, 1.0);
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { resampleMovingAiGrid(g, 0.0007, false, 1u << 30, "m.3dmap"); },
              {"m.3dmap", "not a fraction p/q"});
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { resampleMovingAiGrid(g, 3.14159265358979, false, 1u << 30, "m.3dmap"); },
              {"m.3dmap", "not a fraction p/q"});
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { resampleMovingAiGrid(g, 0.01, false, 1000, "m.3dmap"); },
              {"m.3dmap", "400 x 400 x 400", "limit of 1000"});
  // Through the config: refused at its line; the memory limit applies to the resampled size.
  try {
    configFor("[map]\nsource = a.3dmap\nresolution = 3.14159265358979\n");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("fraction p/q"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(configFor("[map]\nsource = a.bt\nresolution = 3.14159265358979\n"));
  const auto p = tmpFile("big.3dmap", "voxel 100 100 100\n1 1 1\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] {
    buildMap(configFor("[map]\nsource = test_moving_ai_2d_big.3dmap\nresolution = 0.1\nmem_limit = 100\n"));
  }, {p, "more than the limit"});
}
