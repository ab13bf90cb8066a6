#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/BoxDecomposition.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <vector>

#include <cmath>
#include <string>

using skyplan::ConfigError;
using skyplan::ConfigFile;

namespace {

std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }

/// Expects parseMapConfig/parseProblemConfig to fail at `line` with a message containing `frag`.
void expectConfigError(const std::string& text, int line, const std::string& frag) {
  SCOPED_TRACE(text);
  const ConfigFile cfg = ConfigFile::parse(text, "dir/t.cfg");
  try {
    skyplan::parseMapConfig(cfg);
    skyplan::parseProblemConfig(cfg);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.file(), "dir/t.cfg");
    EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(MapConfig, DefaultsAndKeys) {
  const ConfigFile cfg = ConfigFile::parse(
      "[problem]\nname = t\nstart.x = 1\nstart.y = 2\nstart.z = 3\nobjective = length\n"
      "[map]\nsize = 10 20 5\nresolution = 0.5\ndensity = 0.1\nseed = 7\nfootprint = 2 4\n"
      "height = 1 2\nspacing = 0\nbuffer = 0\nunknown = free\nmem_limit = 100\n"
      "[benchmark]\ntime_limit = 5\n[planner]\nrrtstar =\n",
      "dir/t.cfg");
  const auto m = skyplan::parseMapConfig(cfg);
  const auto p = skyplan::parseProblemConfig(cfg);
  EXPECT_EQ(m.source, "generate");
  EXPECT_EQ(m.nx, 10);
  EXPECT_EQ(m.ny, 20);
  EXPECT_EQ(m.nz, 5);
  EXPECT_EQ(m.resolution, 0.5);
  EXPECT_EQ(m.seed, 7u);
  EXPECT_EQ(m.footprint_max, 4.0);
  EXPECT_EQ(m.unknown, skyplan::UnknownPolicy::Free);
  EXPECT_EQ(m.mem_limit_mb, 100.0);
  EXPECT_TRUE(p.has_start);
  EXPECT_FALSE(p.has_goal);
  EXPECT_EQ(p.start, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.objective, "length");
  // [benchmark] and [planner] are known sections: no warnings about them; `unknown` is read
  // (a file source would use it) but a generated map has no unknown space: it says so.
  const auto known = skyplan::unknownMapProblemKeys(cfg);
  ASSERT_EQ(known.size(), 1u);
  EXPECT_EQ(known[0].rfind("dir/t.cfg:16: key 'map.unknown' is ignored with a generated map", 0), 0u) << known[0];
  const ConfigFile typo = ConfigFile::parse("[map]\ndensty = 0.2\n[problem]\nstrat.x = 1\n[planner]\nfoo = 1\n", "x.cfg");
  skyplan::parseMapConfig(typo);
  skyplan::parseProblemConfig(typo);
  const auto w = skyplan::unknownMapProblemKeys(typo);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "x.cfg:2: unknown key 'map.densty' (ignored); did you mean 'map.density'?");
  EXPECT_EQ(w[1], "x.cfg:4: unknown key 'problem.strat.x' (ignored); did you mean 'problem.start.x'?");
}

TEST(MapConfig, KeysTheSourceIgnoresWarn) {
  struct Case {
    std::string source;
    std::vector<std::string> ignored;  // of the keys below
  };
  const std::string keys[] = {"size", "density", "seed", "footprint", "height", "spacing",
                              "unknown", "lod", "level_height", "extent", "resolution", "buffer"};
  const std::vector<std::string> gen{"size", "density", "seed", "footprint", "height", "spacing"};
  const std::vector<std::string> city{"lod", "level_height", "extent"};
  auto plus = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const std::vector<Case> cases = {
      {"generate", plus({"unknown"}, city)},
      {"a.bt", plus(gen, city)},
      {"a.OT", plus(gen, city)},
      {"a.3dmap", plus(plus(gen, {"unknown"}), city)},
      {"a.map", plus(plus(gen, {"unknown"}), city)},
      {"a.json", plus(gen, {"unknown"})},
      {"a.city.json", plus(gen, {"unknown"})},
      {"a.geojson", plus(gen, {"unknown", "lod"})},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.source);
    std::string text = "[map]\nsource = " + c.source + "\n";
    const std::string values[] = {"4 4 4", "0.1", "2", "2 3", "2 3", "1", "free", "2.2", "3",
                                  "buildings", "1", "0.5"};
    for (std::size_t i = 0; i < std::size(keys); ++i) text += keys[i] + " = " + values[i] + "\n";
    const ConfigFile cfg = ConfigFile::parse(text, "s.cfg");
    skyplan::parseMapConfig(cfg);
    const auto notes = skyplan::configWarnings(cfg);
    std::vector<std::string> got;
    for (const auto& n : notes) {
      EXPECT_EQ(n.file, "s.cfg");
      const std::string key = n.message.substr(5, n.message.find('\'', 5) - 5);  // "key 'map.K' ..."
      got.push_back(key.substr(4));
      // At the key's own line.
      EXPECT_EQ(n.line, cfg.find(key)->line) << n.message;
      EXPECT_NE(n.message.find("is ignored with "), std::string::npos) << n.message;
      EXPECT_NE(n.message.find(": it applies to "), std::string::npos) << n.message;
    }
    std::vector<std::string> want = c.ignored;
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
  }
  // The message says which source and what the key is for.
  const ConfigFile bt = ConfigFile::parse("[map]\nsource = a.bt\nseed = 3\n", "bt.cfg");
  EXPECT_EQ(skyplan::unknownMapProblemKeys(bt),
            std::vector<std::string>{"bt.cfg:3: key 'map.seed' is ignored with an OctoMap source: it "
                                     "applies to generated maps only (map.source = generate)"});
  // A key the source ignores from the command line (line 0) is the tool's own: no warning.
  ConfigFile cli = ConfigFile::parse("[map]\nsource = a.bt\n", "cli.cfg");
  cli.set("map.seed", "3");
  EXPECT_TRUE(skyplan::configWarnings(cli).empty());
}

TEST(MapConfig, SourcesResolveAgainstTheConfigFolder) {
  const auto m = skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = maps/a.bt\n", "/x/y/t.cfg"));
  EXPECT_EQ(m.source_path, "/x/y/maps/a.bt");
  const auto abs = skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = /m/a.3dmap\n", "t.cfg"));
  EXPECT_EQ(abs.source_path, "/m/a.3dmap");
  const auto bare = skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = a.ot\n", "t.cfg"));
  EXPECT_EQ(bare.source_path, "a.ot");
  // A .3dmap next to a config (the config need not exist: only its folder matters).
  const auto mc = skyplan::parseMapConfig(
      ConfigFile::parse("[map]\nsource = Simple.3dmap\nbuffer = 0\n", data("virtual.cfg")));
  const auto map = skyplan::buildMap(mc);
  EXPECT_EQ(map.grid.counts().obstacle, 512u);
  EXPECT_EQ(map.grid.counts().buffer, 0u);
  EXPECT_GT(map.density, 0.0);
}

TEST(MapConfig, BadValuesNameFileAndLine) {
  expectConfigError("[map]\n\nresolution = -1\n", 3, "map.resolution");
  expectConfigError("[map]\nresolution = nan\n", 2, "finite");
  expectConfigError("[map]\nresolution = 0\n", 2, "> 0");
  expectConfigError("[map]\ndensity = 25\n", 2, "0.9");
  expectConfigError("[map]\ndensity = -0.1\n", 2, "map.density");
  expectConfigError("[map]\nbuffer = -1\n", 2, "map.buffer");
  expectConfigError("[map]\nbuffer = inf\n", 2, "finite");
  expectConfigError("[map]\nspacing = -2\n", 2, "map.spacing");
  expectConfigError("[map]\nseed = -3\n", 2, "unsigned");
  expectConfigError("[map]\nseed = 1.5\n", 2, "integer");
  expectConfigError("[map]\nsize = 0 10 10\n", 2, ">= 1");
  expectConfigError("[map]\nsize = 10 10\n", 2, "3 numbers");
  expectConfigError("[map]\nsize = 10.5 10 10\n", 2, "whole");
  expectConfigError("[map]\nsize = 100000 100000 100000\n", 2, "2^34");
  expectConfigError("[map]\nsize = 5000 5000 200\n", 2, "mem_limit");
  expectConfigError("[map]\nfootprint = 10 3\n", 2, "min <= max");
  expectConfigError("[map]\nheight = -1 3\n", 2, "> 0");
  expectConfigError("[map]\nunknown = maybe\n", 2, "obstacle");
  expectConfigError("[map]\nsource = city.obj\n", 2, "unknown source");
  expectConfigError("[map]\nsource =\n", 2, "empty");
  expectConfigError("[map]\nmem_limit = 0\n", 2, "map.mem_limit");
  expectConfigError("[problem]\nstart.x = 1\nstart.y = 2\n", 2, "start.z is missing");
  expectConfigError("[problem]\ngoal.x = 1\ngoal.y = nan\ngoal.z = 1\n", 3, "finite");
  expectConfigError("[problem]\nobjective = speed\n", 2, "flight_cost");
  expectConfigError("[problem]\nframe = gps\n", 2, "source");
}

TEST(MapConfig, BadSourceFilesAreMapErrors) {
  auto build = [](const std::string& src) {
    return skyplan::buildMap(skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = " + src + "\n", "t.cfg")));
  };
  EXPECT_THROW(build("/nonexistent/m.bt"), skyplan::MapError);
  EXPECT_THROW(build("/nonexistent/m.3dmap"), skyplan::MapError);
  EXPECT_THROW(build(std::string(SKYPLAN_DATA_DIR) + "/city25.cfg.bt"), skyplan::MapError);
  // A config (text) given as an octree.
  try {
    skyplan::buildMap(skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = city25.cfg.ot\n", data("x.cfg"))));
    FAIL();
  } catch (const skyplan::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("city25.cfg.ot"), std::string::npos);
  }
}

TEST(UrbanMap, OctreeSourcesWithBufferAndFrames) {
  const auto cfg = ConfigFile::parse(
      "[problem]\nframe = map\nstart.x = 1\nstart.y = 1\nstart.z = 1\n"
      "[map]\nsource = mbzirc_challenge3.bt\nbuffer = 0.4\nunknown = free\n",
      data("virtual.cfg"));
  const auto map = skyplan::buildMap(skyplan::parseMapConfig(cfg));
  const auto pc = skyplan::parseProblemConfig(cfg);
  EXPECT_GT(map.grid.counts().buffer, 0u);
  EXPECT_TRUE(map.buildings.empty());
  EXPECT_EQ(skyplan::resolveProblemPoint(pc, map, pc.start), map.grid.origin() + Eigen::Vector3d(1, 1, 1));
  // Box decomposition of a real voxel map is exact.
  const auto boxes = skyplan::obstacleBoxes(map);
  double vol = 0;
  for (const auto& b : boxes) vol += (b[3] - b[0]) * (b[4] - b[1]) * (b[5] - b[2]);
  const double r = map.grid.resolution();
  EXPECT_NEAR(vol / (r * r * r), double(map.grid.counts().obstacle), 1e-6 * vol / (r * r * r));
}
