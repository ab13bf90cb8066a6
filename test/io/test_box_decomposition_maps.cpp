// The obstacle box decomposition on maps the readers and map sources build: a generated city's
// buildings, a Moving AI voxel map. Random grids and the voxel fallback: test/map.
#include "common/BoxPaint.h"
#include "skyplan/map/BoxDecomposition.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include <tuple>

#include <cmath>

using skyplan::Voxel;
using skyplan::VoxelGrid;
using skyplan::testutil::obstaclesOnly;
using skyplan::testutil::paint;

TEST(BoxDecomposition, GeneratedCityUsesBuildings) {
  for (const auto& [density, seed, buffer] :
       {std::tuple{0.05, 5, 1.0}, std::tuple{0.15, 15, 0.0}, std::tuple{0.25, 25, 1.0}}) {
    skyplan::MapConfig mc;
    mc.density = density;
    mc.seed = std::uint64_t(seed);
    mc.buffer = buffer;
    const auto map = skyplan::buildMap(mc, {});
    const auto boxes = skyplan::obstacleBoxes(map);
    ASSERT_GT(map.buildings.size(), 0u) << seed;
    EXPECT_EQ(boxes.size(), map.buildings.size()) << seed;
    EXPECT_TRUE(paint(map.grid, boxes) == obstaclesOnly(map.grid)) << seed;
  }
}

TEST(BoxDecomposition, GreedyIsExactOnVoxelMaps) {
  const auto g = skyplan::readMovingAiMap(std::string(SKYPLAN_DATA_DIR) + "/Simple.3dmap");
  const auto boxes = skyplan::obstacleBoxes(g);
  EXPECT_LT(boxes.size(), 512u);  // merged, not one per voxel
  EXPECT_TRUE(paint(g, boxes) == g);
}
