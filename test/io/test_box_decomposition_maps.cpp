// The obstacle box decomposition on maps the readers and map sources build: a generated city's
// buildings, a Moving AI voxel map. Random grids and the voxel fallback: test/map.
#include "skyplan/map/BoxDecomposition.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include <tuple>

#include <cmath>

using skyplan::Voxel;
using skyplan::VoxelGrid;

namespace {

/// Paints the boxes into a grid like `g`; fails on overlap.
VoxelGrid paint(const VoxelGrid& g, const std::vector<skyplan::ObstacleBox>& boxes) {
  VoxelGrid out(g.nx(), g.ny(), g.nz(), g.resolution(), g.origin());
  for (const auto& b : boxes) {
    const auto lo = out.worldToCell(Eigen::Vector3d(b[0], b[1], b[2]) + Eigen::Vector3d::Constant(0.25 * g.resolution()));
    const auto hi = out.worldToCell(Eigen::Vector3d(b[3], b[4], b[5]) - Eigen::Vector3d::Constant(0.25 * g.resolution()));
    for (int k = lo.k; k <= hi.k; ++k)
      for (int j = lo.j; j <= hi.j; ++j)
        for (int i = lo.i; i <= hi.i; ++i) {
          EXPECT_TRUE(out.inBounds(i, j, k));
          EXPECT_NE(out.at(i, j, k), Voxel::Obstacle) << "overlap at " << i << " " << j << " " << k;
          out.set(i, j, k, Voxel::Obstacle);
        }
  }
  return out;
}

VoxelGrid obstaclesOnly(const VoxelGrid& g) {
  VoxelGrid o = g;
  o.clearBuffer();
  return o;
}

}  // namespace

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
