#include "skyplan/map/VoxelGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using skyplan::CellIndex;
using skyplan::GridError;
using skyplan::Voxel;
using skyplan::VoxelGrid;

TEST(VoxelGrid, WorldCellRoundTrip) {
  const VoxelGrid g(7, 5, 3, 0.5, Eigen::Vector3d(-1.0, 2.0, 10.0));
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const CellIndex c{i, j, k};
        const Eigen::Vector3d p = g.cellCenter(c);
        CellIndex back;
        ASSERT_TRUE(g.worldToCell(p, back));
        EXPECT_EQ(back, c);
        EXPECT_EQ(g.cellOf(g.index(c)), c);
      }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Vector3d p = g.origin() + Eigen::Vector3d(u(rng) * 3.5, u(rng) * 2.5, u(rng) * 1.5);
    CellIndex c;
    ASSERT_TRUE(g.worldToCell(p, c));
    const Eigen::Vector3d d = (p - g.cellCenter(c)).cwiseAbs();
    EXPECT_LE(d.maxCoeff(), 0.25 + 1e-12);
  }
}

TEST(VoxelGrid, OutsideIsBlocked) {
  VoxelGrid g(4, 4, 4, 1.0);
  EXPECT_FALSE(g.contains(Eigen::Vector3d(4.0, 1.0, 1.0)));  // upper face is outside
  EXPECT_TRUE(g.contains(Eigen::Vector3d(0.0, 0.0, 0.0)));
  EXPECT_EQ(g.atPoint(Eigen::Vector3d(-0.1, 1, 1)), Voxel::Obstacle);
  EXPECT_EQ(g.atPoint(Eigen::Vector3d(NAN, 1, 1)), Voxel::Obstacle);
  EXPECT_TRUE(g.isObstacle(-1, 0, 0));
  EXPECT_FALSE(g.isObstacle(0, 0, 0));
}

TEST(VoxelGrid, FillBoxAndCounts) {
  VoxelGrid g(10, 10, 5, 1.0);
  g.fillBox({2, 2, 0}, {3, 4, 2}, Voxel::Obstacle);
  g.fillBox({8, 8, 3}, {20, 20, 20}, Voxel::Buffer);  // clipped
  const auto n = g.counts();
  EXPECT_EQ(n.obstacle, 2u * 3u * 3u);
  EXPECT_EQ(n.buffer, 2u * 2u * 2u);
  EXPECT_EQ(n.free, g.size() - n.obstacle - n.buffer);
  g.clearBuffer();
  EXPECT_EQ(g.counts().buffer, 0u);
}

TEST(VoxelGrid, AbsurdSizesAreRefused) {
  EXPECT_THROW(VoxelGrid(0, 1, 1, 1.0), GridError);
  EXPECT_THROW(VoxelGrid(-5, 1, 1, 1.0), GridError);
  EXPECT_THROW(VoxelGrid(1 << 20, 1 << 20, 1 << 20, 1.0), GridError);
  EXPECT_THROW(VoxelGrid(2, 2, 2, 0.0), GridError);
  EXPECT_THROW(VoxelGrid(2, 2, 2, NAN), GridError);
  EXPECT_THROW(VoxelGrid(2, 2, 2, 1.0, Eigen::Vector3d(INFINITY, 0, 0)), GridError);
}
