#include "skyplan/map/BoxDecomposition.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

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
  skyplan::MapConfig mc;
  mc.density = 0.25;
  mc.seed = 25;
  const auto map = skyplan::buildMap(mc, {});
  const auto boxes = skyplan::obstacleBoxes(map);
  EXPECT_EQ(boxes.size(), map.buildings.size());
  EXPECT_TRUE(paint(map.grid, boxes) == obstaclesOnly(map.grid));
}

TEST(BoxDecomposition, GreedyIsExactOnVoxelMaps) {
  const auto g = skyplan::readMovingAiMap(std::string(SKYPLAN_DATA_DIR) + "/Simple.3dmap");
  const auto boxes = skyplan::obstacleBoxes(g);
  EXPECT_LT(boxes.size(), 512u);  // merged, not one per voxel
  EXPECT_TRUE(paint(g, boxes) == g);
  // Random voxels, odd geometry.
  VoxelGrid r(13, 7, 5, 0.5, Eigen::Vector3d(-1, 2, 3));
  for (std::size_t i = 0; i < r.size(); ++i)
    if ((i * 2654435761u) % 7 < 3) r.set(i, Voxel::Obstacle);
  EXPECT_TRUE(paint(r, skyplan::obstacleBoxes(r)) == r);
}

TEST(BoxDecomposition, InconsistentBuildingsFallBackToVoxels) {
  skyplan::UrbanMap map;
  map.grid = VoxelGrid(10, 10, 4, 1.0);
  map.grid.fillBox({1, 1, 0}, {2, 2, 1}, Voxel::Obstacle);
  map.grid.set(7, 7, 0, Voxel::Obstacle);  // not a building
  map.buildings.push_back({1, 1, 3, 3, 0, 2});
  const auto boxes = skyplan::obstacleBoxes(map);
  EXPECT_TRUE(paint(map.grid, boxes) == map.grid);
}
