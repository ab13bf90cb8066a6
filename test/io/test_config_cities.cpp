// The paper's cities built from their config files through the map sources (parseMapConfig,
// buildMap, buildConfigMap): density, free and connected start and goal, the published city25
// bytes. The generator alone is tested in test/map/test_city_generator.cpp (skyplan::core).
#include "skyplan/map/CityGenerator.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <string>

using skyplan::ConfigFile;
using skyplan::Voxel;
using skyplan::VoxelGrid;

namespace {

std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }

std::uint64_t fnv1a(const VoxelGrid& g) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < g.size(); ++i) {
    h ^= g.data()[i];
    h *= 1099511628211ULL;
  }
  return h;
}

/// 6-connected flood fill through non-obstacle cells (stricter than any 26-connected planner).
bool connected(const VoxelGrid& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  skyplan::CellIndex s, t;
  if (!g.worldToCell(a, s) || !g.worldToCell(b, t)) return false;
  if (g.isObstacle(s.i, s.j, s.k) || g.isObstacle(t.i, t.j, t.k)) return false;
  std::vector<std::uint8_t> seen(g.size(), 0);
  std::deque<skyplan::CellIndex> q{s};
  seen[g.index(s)] = 1;
  const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!q.empty()) {
    const auto c = q.front();
    q.pop_front();
    if (c == t) return true;
    for (const auto& o : d) {
      const skyplan::CellIndex n{c.i + o[0], c.j + o[1], c.k + o[2]};
      if (g.isObstacle(n.i, n.j, n.k) || seen[g.index(n)]) continue;
      seen[g.index(n)] = 1;
      q.push_back(n);
    }
  }
  return false;
}

}  // namespace

TEST(CityGenerator, PaperCitiesReachDensityKeepStartGoalFreeAndConnect) {
  for (const char* name : {"city05.cfg", "city10.cfg", "city15.cfg", "city20.cfg", "city25.cfg"}) {
    SCOPED_TRACE(name);
    const ConfigFile cfg = ConfigFile::load(data(name));
    const auto mc = skyplan::parseMapConfig(cfg);
    const auto pc = skyplan::parseProblemConfig(cfg);
    EXPECT_TRUE(skyplan::unknownMapProblemKeys(cfg).empty());
    ASSERT_TRUE(pc.has_start && pc.has_goal);
    const auto map = skyplan::buildMap(mc, {pc.start, pc.goal});
    EXPECT_EQ(map.grid.nx(), 100);
    EXPECT_EQ(map.grid.nz(), 20);
    EXPECT_NEAR(map.density, mc.density, 0.005);  // the issue's +-0.5 percentage points
    EXPECT_NEAR(skyplan::footprintDensity(map.grid), map.density, 1e-12);
    EXPECT_EQ(map.grid.atPoint(pc.start), Voxel::Free);
    EXPECT_EQ(map.grid.atPoint(pc.goal), Voxel::Free);
    EXPECT_TRUE(connected(map.grid, pc.start, pc.goal));
    // The seeds are chosen so that the straight start-goal line is blocked (the paper's improved
    // A* paths have 7-11 nodes at every density): sample it every centimetre.
    bool blocked = false;
    for (int s = 0; s <= 12000 && !blocked; ++s)
      blocked = map.grid.atPoint(pc.start + (pc.goal - pc.start) * (s / 12000.0)) == Voxel::Obstacle;
    EXPECT_TRUE(blocked);
    // The buildings are exactly the obstacle voxels.
    std::size_t vox = 0;
    for (const auto& b : map.buildings)
      vox += std::size_t(std::lround((b.x1 - b.x0) * (b.y1 - b.y0) * (b.top - b.base)));
    EXPECT_EQ(vox, map.grid.counts().obstacle);
  }
}

TEST(CityGenerator, RegressionHashOfCity25) {
  // Regression (named as such): the bytes of data/city25.cfg's map are fixed for all platforms
  // and standard libraries; a change here changes every published figure.
  const ConfigFile cfg = ConfigFile::load(data("city25.cfg"));
  const auto pc = skyplan::parseProblemConfig(cfg);
  const auto map = skyplan::buildMap(skyplan::parseMapConfig(cfg), {pc.start, pc.goal});
  EXPECT_EQ(fnv1a(map.grid), 16795299981946127332ULL);
  EXPECT_EQ(map.buildings.size(), 55u);
}

TEST(CityGenerator, ConfigMapKeepsTheFilesStartAndGoalAndSaysSo) {
  const ConfigFile cfg = ConfigFile::load(data("city25.cfg"));
  const auto mc = skyplan::parseMapConfig(cfg);
  const auto pc = skyplan::parseProblemConfig(cfg);
  const auto map = skyplan::buildConfigMap(mc, pc);
  EXPECT_EQ(fnv1a(map.grid), 16795299981946127332ULL);  // the published city25 map
  EXPECT_TRUE(map.grid == skyplan::buildMap(mc, {pc.start, pc.goal}).grid);
  const std::string says = "; the generator keeps the file's start and goal free";
  ASSERT_GE(map.description.size(), says.size());
  EXPECT_EQ(map.description.substr(map.description.size() - says.size()), says) << map.description;
  // Only the points the file gives; none: no keep-free zone and nothing said.
  skyplan::ProblemConfig only_start = pc;
  only_start.has_goal = false;
  const auto a = skyplan::buildConfigMap(mc, only_start);
  EXPECT_TRUE(a.grid == skyplan::buildMap(mc, {pc.start}).grid);
  EXPECT_NE(a.description.find("keeps the file's start free"), std::string::npos) << a.description;
  const auto none = skyplan::buildConfigMap(mc, skyplan::ProblemConfig{});
  EXPECT_TRUE(none.grid == skyplan::buildMap(mc).grid);
  EXPECT_EQ(none.description.find("keeps"), std::string::npos) << none.description;
  // buildMap names the points it was given.
  const auto given = skyplan::buildMap(mc, {pc.start, pc.goal});
  EXPECT_NE(given.description.find("keeps (5.5, 5.5, 1.5) and (89.5, 89.5, 1.5) free"),
            std::string::npos)
      << given.description;
  // A file source keeps nothing free and says nothing.
  const auto file = skyplan::buildConfigMap(
      skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = Simple.3dmap\n", data("x.cfg"))), pc);
  EXPECT_EQ(file.description.find("keeps"), std::string::npos) << file.description;
}
