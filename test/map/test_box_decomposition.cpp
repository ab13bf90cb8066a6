// The obstacle box decomposition (skyplan::core alone): exact, without overlap, on random
// grids, and the voxel fallback for buildings that do not match the grid. On generated cities
// and Moving AI maps (through the readers and map sources): test/io/test_box_decomposition_maps.cpp.
#include "common/BoxPaint.h"
#include "skyplan/map/BoxDecomposition.h"
#include "skyplan/map/UrbanMap.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

using skyplan::Voxel;
using skyplan::VoxelGrid;
using skyplan::testutil::obstaclesOnly;
using skyplan::testutil::paint;

// Seeded random grids (sizes 1..14 a side, resolutions 0.25..2 m, origins off zero, densities
// 0..100 %, scattered voxels or overlapping random blocks, some buffer cells): the boxes paint
// back exactly the obstacle cells, without overlap, and never more boxes than obstacle cells.
TEST(BoxDecomposition, GreedyIsExactOnRandomGrids) {
  std::mt19937 rng(20261215);
  auto pick = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  std::size_t merged = 0;
  for (int m = 0; m < 60; ++m) {
    VoxelGrid r(pick(1, 14), pick(1, 14), pick(1, 8), std::array<double, 4>{0.25, 0.5, 1.0, 2.0}[pick(0, 3)],
                Eigen::Vector3d(uni(-20, 20), uni(-20, 20), uni(-5, 5)));
    if (m % 2 == 0) {
      const double p = m % 10 == 0 ? 1.0 : uni(0.0, 0.8);
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double u = uni(0, 1);
        r.set(i, u < p ? Voxel::Obstacle : u < p + 0.1 ? Voxel::Buffer : Voxel::Free);
      }
    } else {
      for (int b = pick(0, 8); b > 0; --b) {
        const int i0 = pick(0, r.nx() - 1), j0 = pick(0, r.ny() - 1), k0 = pick(0, r.nz() - 1);
        r.fillBox({i0, j0, k0}, {pick(i0, r.nx() - 1), pick(j0, r.ny() - 1), pick(k0, r.nz() - 1)},
                  Voxel::Obstacle);
      }
    }
    const auto boxes = skyplan::obstacleBoxes(r);
    const std::size_t obstacles = r.counts().obstacle;
    ASSERT_TRUE(paint(r, boxes) == obstaclesOnly(r)) << "grid " << m;
    ASSERT_LE(boxes.size(), obstacles) << "grid " << m;
    if (boxes.size() < obstacles) ++merged;
  }
  EXPECT_GT(merged, 20u);  // merging happens, not one box per voxel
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
