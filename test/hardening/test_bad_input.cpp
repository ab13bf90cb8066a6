// Rows of the bad-input matrix (docs/bad-input.md) that the area tests do not already cover:
// paths that cannot be read (through a file), truncated files of every format, start / goal
// cases through the `skyplan plan` tool, and the planners' statuses for the query cases.
#include "HardeningUtil.h"

#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/city/GeoJson.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"

#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace skyplan {
namespace {

using namespace hardening;

// A path through a regular file (ENOTDIR): unreadable for every user, root included (root reads
// files of any mode, so chmod 000 tests nothing here).
TEST(BadInput, UnreadablePathIsATypedErrorNamingIt) {
  const std::string file = write("plain_file", "x\n");
  const std::string cfg = file + "/a.cfg", bt = file + "/a.bt", mai = file + "/a.3dmap",
                    scen = file + "/a.3dscen", cj = file + "/a.city.json", gj = file + "/a.geojson";
  expectThrowWith<ConfigError>([&] { ConfigFile::load(cfg); }, {cfg}, "config");
  expectThrowWith<MapError>([&] { readOctoMap(bt, UnknownPolicy::Obstacle); }, {bt}, "bt");
  expectThrowWith<MapError>([&] { readMovingAiMap(mai); }, {mai}, "3dmap");
  expectThrowWith<MapError>([&] { readMovingAiScenario(scen); }, {scen}, "3dscen");
  expectThrowWith<MapError>([&] { readCityJson(cj); }, {cj}, "cityjson");
  expectThrowWith<MapError>([&] { readGeoJson(gj); }, {gj}, "geojson");
  expectThrowWith<MapError>([&] { readCityModelFile(cj); }, {cj}, "city model");
}

// Empty and directory for the city and octree readers through buildMap (the config path).
TEST(BadInput, EmptyAndDirectorySourcesThroughBuildMap) {
  for (const std::string ext : {".bt", ".ot", ".3dmap", ".city.json", ".geojson", ".json"}) {
    const std::string empty = write("empty" + ext, "");
    MapConfig mc;
    mc.source = mc.source_path = empty;
    expectThrowWith<MapError>([&] { buildMap(mc); }, {empty}, "empty " + ext);
  }
  MapConfig mc;
  // A directory under a map file name: buildMap dispatches by the name, the reader refuses it.
  const std::string dir = tmp("dir.bt");
  std::system(("mkdir -p " + dir).c_str());
  mc.source = mc.source_path = dir;
  expectThrowWith<MapError>([&] { buildMap(mc); }, {dir, "directory"}, "directory .bt");
  const std::string cdir = tmp("dir.city.json");
  std::system(("mkdir -p " + cdir).c_str());
  mc.source = mc.source_path = cdir;
  expectThrowWith<MapError>([&] { buildMap(mc); }, {cdir, "directory"}, "directory city");
}

// Truncations of a real file of every format: each is either refused with a typed error naming
// the file, or (only for line formats cut at a line end, which no reader can tell from a
// shorter file) read; never a crash, hang or other exception.
struct Cut {
  std::string name;
  std::string bytes;
};
std::vector<Cut> truncations(const std::string& source, const std::string& ext) {
  const std::string all = slurp(source);
  std::vector<Cut> out;
  for (double f : {0.001, 0.1, 0.37, 0.5, 0.9, 0.999}) {
    const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(f * all.size()));
    out.push_back({"trunc_" + std::to_string(n) + ext, all.substr(0, n)});
  }
  return out;
}

TEST(BadInput, TruncatedOctoMapIsRefused) {
  for (const Cut& c : truncations(data("geb079.bt"), ".bt")) {
    const std::string p = write(c.name, c.bytes);
    // Binary: every cut loses nodes the header counts, so every cut must be refused.
    expectThrowWith<MapError>([&] { readOctoMap(p, UnknownPolicy::Obstacle); }, {p}, c.name);
  }
}

TEST(BadInput, TruncatedOtIsRefused) {
  // A small .ot written by OctoMap itself (via a grid -> OcTree -> write).
  VoxelGrid g(8, 8, 4, 0.5);
  g.fillBox({2, 2, 0}, {4, 5, 2}, Voxel::Obstacle);
  const std::string ot = tmp("small.ot");
  ASSERT_TRUE(toOcTree(g, true)->write(ot));
  ASSERT_NO_THROW(readOctoMap(ot, UnknownPolicy::Obstacle));
  for (const Cut& c : truncations(ot, ".ot")) {
    const std::string p = write(c.name, c.bytes);
    expectThrowWith<MapError>([&] { readOctoMap(p, UnknownPolicy::Obstacle); }, {p}, c.name);
  }
}

TEST(BadInput, TruncatedJsonIsRefusedWithLine) {
  for (const auto& [src, ext] : {std::pair<std::string, std::string>{data("rotterdam_subset.json"), ".city.json"},
                                 {std::string(SKYPLAN_DATA_DIR) + "/../test/city/data/footprints.geojson", ".geojson"}}) {
    for (const Cut& c : truncations(src, ext)) {
      const std::string p = write(c.name, c.bytes);
      // JSON cut anywhere before its last byte is not JSON: refused, with where it ends.
      if (ext == ".geojson")
        expectThrowWith<MapError>([&] { readGeoJson(p); }, {p}, c.name);
      else
        expectThrowWith<MapError>([&] { readCityJson(p); }, {p}, c.name);
    }
  }
}

// Found by fuzz_geojson: a number too large for a double escaped the readers as nlohmann's
// out_of_range (std::terminate in a tool). Now a MapError naming the file.
TEST(BadInput, JsonNumberOverflowIsAMapError) {
  const std::string gj = write("overflow.geojson",
                               "{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\","
                               "\"properties\":{\"height\":1E999},\"geometry\":null}]}");
  expectThrowWith<MapError>([&] { readGeoJson(gj); }, {gj, "invalid JSON", "overflow"}, "geojson");
  const std::string cj = write("overflow.city.json",
                               "{\"type\":\"CityJSON\",\"version\":\"2.0\",\"CityObjects\":{},"
                               "\"vertices\":[[1E999,0,0]]}");
  expectThrowWith<MapError>([&] { readCityJson(cj); }, {cj, "invalid JSON", "overflow"}, "cityjson");
}

TEST(BadInput, TruncatedLineFormatsAreRefusedOrReadNeverCrash) {
  int refused = 0;
  const VoxelGrid whole = readMovingAiMap(data("Simple.3dmap"));
  for (const Cut& c : truncations(data("Simple.3dmap"), ".3dmap")) {
    const std::string p = write(c.name, c.bytes);
    try {
      const VoxelGrid g = readMovingAiMap(p);
      // The header survived: the same size, a shorter voxel list.
      EXPECT_EQ(g.nx(), whole.nx()) << c.name;
      EXPECT_LE(g.counts().obstacle, whole.counts().obstacle) << c.name;
    } catch (const MapError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(refused, 0);  // a cut inside the header or mid-number is refused
  refused = 0;
  for (const Cut& c : truncations(data("Simple.3dmap.3dscen"), ".3dscen")) {
    const std::string p = write(c.name, c.bytes);
    try {
      (void)readMovingAiScenario(p);
    } catch (const MapError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(p + ":"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(refused, 0);
  for (const Cut& c : truncations(data("city25.cfg"), ".cfg")) {
    try {
      const ConfigFile cfg = ConfigFile::parse(c.bytes, c.name);
      (void)parseMapConfig(cfg);
      (void)parseProblemConfig(cfg);
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), c.name);
    }
  }
}

// Start / goal cases of the library: statuses, never a throw.
TEST(BadInput, QueryCasesGiveStatuses) {
  VoxelGrid g(20, 10, 6, 1.0);
  g.fillBox({8, 0, 0}, {9, 9, 5}, Voxel::Obstacle);  // a wall: the right side is unreachable
  g.fillBox({3, 3, 0}, {4, 4, 2}, Voxel::Obstacle);  // a building
  g.fillBox({2, 2, 0}, {5, 5, 3}, Voxel::Buffer);
  g.fillBox({3, 3, 0}, {4, 4, 2}, Voxel::Obstacle);
  GridSearch search(g);
  const Eigen::Vector3d free_pt(0.5, 8.5, 0.5), buffer_pt(2.5, 2.5, 0.5);
  for (const SearchParams& p : {SearchParams::traditional(), SearchParams::improved()}) {
    SearchResult r = search.plan(buffer_pt, free_pt, p);  // start in the buffer: plans
    EXPECT_EQ(r.status, SearchStatus::Solved);
    EXPECT_GT(r.metrics.safety_cost, 0.0);
    r = search.plan(free_pt, {3.5, 3.5, 0.5}, p);  // goal in a building
    EXPECT_EQ(r.status, SearchStatus::InvalidGoal);
    EXPECT_NE(r.message.find("goal"), std::string::npos) << r.message;
    r = search.plan({-1, 0.5, 0.5}, free_pt, p);
    EXPECT_EQ(r.status, SearchStatus::InvalidStart);
    EXPECT_NE(r.message.find("outside"), std::string::npos) << r.message;
    r = search.plan(free_pt, {15.5, 5.5, 0.5}, p);  // behind the wall
    EXPECT_EQ(r.status, SearchStatus::NoPath);
    EXPECT_FALSE(r.message.empty());
    r = search.plan(free_pt, free_pt, p);  // equal: a zero-length path
    EXPECT_EQ(r.status, SearchStatus::Solved);
    EXPECT_EQ(r.metrics.length, 0.0);
    r = search.plan({INFINITY, 1, 1}, free_pt, p);
    EXPECT_EQ(r.status, SearchStatus::InvalidStart);
  }
}

#ifdef SKYPLAN_TOOL
std::string planConfig(const std::string& name, const std::string& start, const std::string& goal) {
  // A 30 x 12 x 6 generated map whose buildings are kept clear of the query points; tiny and fast.
  return write(name,
               "[problem]\nname = t\n" + start + goal +
                   "[map]\nsize = 30 12 6\nresolution = 1\ndensity = 0.0\nbuffer = 1\n");
}
std::string pt(const char* which, double x, double y, double z) {
  return std::string(which) + ".x = " + std::to_string(x) + "\n" + which + ".y = " +
         std::to_string(y) + "\n" + which + ".z = " + std::to_string(z) + "\n";
}

TEST(BadInputTool, PlanStartGoalCases) {
  const std::string tool = std::string(SKYPLAN_TOOL) + " plan --config ";
  // Outside the map: exit 1, the message names the start and says outside.
  ToolRun r = runTool(tool, planConfig("out.cfg", pt("start", -5, 1.5, 1.5), pt("goal", 20.5, 5.5, 1.5)));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("start"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside"), std::string::npos) << r.err;
  // Equal start and goal: solved, a zero-length path.
  r = runTool(tool, planConfig("eq.cfg", pt("start", 5.5, 5.5, 1.5), pt("goal", 5.5, 5.5, 1.5)));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("length 0.0000"), std::string::npos) << r.out;
  // Unknown planner: exit 2 and the list of the known ones.
  r = runTool(tool, planConfig("ok.cfg", pt("start", 5.5, 5.5, 1.5), pt("goal", 20.5, 5.5, 1.5)) +
                        " --planner dstar");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("dstar"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("improved"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("astar"), std::string::npos) << r.err;
  // Missing goal: exit 1 naming the config.
  const std::string nogoal = planConfig("nogoal.cfg", pt("start", 5.5, 5.5, 1.5), "");
  r = runTool(tool, nogoal);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(nogoal), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("goal"), std::string::npos) << r.err;
  // Missing config file: exit 1 naming it.
  r = runTool(tool, tmp("nonexistent.cfg"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nonexistent.cfg"), std::string::npos) << r.err;
}

TEST(BadInputTool, PlanInBuildingOrBufferAndUnreachable) {
  // A .3dmap map with a known wall; [map] buffer 1 makes a buffer ring around it.
  std::string m = "voxel 20 10 4\n";
  for (int j = 0; j < 10; ++j)
    for (int k = 0; k < 4; ++k) m += "10 " + std::to_string(j) + " " + std::to_string(k) + "\n";
  write("wall.3dmap", m);
  auto cfg = [&](const std::string& name, const std::string& start, const std::string& goal) {
    return write(name, "[problem]\n" + start + goal + "[map]\nsource = hardening_wall.3dmap\nbuffer = 1\n");
  };
  const std::string tool = std::string(SKYPLAN_TOOL) + " plan --config ";
  // Inside the wall: exit 1, "start" and "obstacle".
  ToolRun r = runTool(tool, cfg("inwall.cfg", pt("start", 10.5, 5.5, 1.5), pt("goal", 2.5, 5.5, 1.5)));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("start"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("obstacle"), std::string::npos) << r.err;
  // In the buffer (cell 9 borders the wall): a warning, then a plan (exit 0).
  r = runTool(tool, cfg("inbuf.cfg", pt("start", 9.5, 5.5, 1.5), pt("goal", 2.5, 5.5, 1.5)));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("buffer"), std::string::npos) << r.err;
  // Behind the wall (full height): unreachable, exit 1 with a message.
  r = runTool(tool, cfg("unreach.cfg", pt("start", 2.5, 5.5, 1.5), pt("goal", 17.5, 5.5, 1.5)));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no_path"), std::string::npos) << r.out;
  EXPECT_FALSE(r.err.empty());
}
#endif

}  // namespace
}  // namespace skyplan
