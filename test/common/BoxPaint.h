#pragma once
// Shared by the box decomposition tests (test/map on random grids, test/io on built maps): paints
// obstacle boxes back into a grid, and a grid's obstacles without its buffer.
#include "skyplan/map/BoxDecomposition.h"
#include "skyplan/map/VoxelGrid.h"

#include <gtest/gtest.h>

#include <vector>

namespace skyplan {
namespace testutil {

/// Paints the boxes into a grid like `g`; fails on overlap.
inline VoxelGrid paint(const VoxelGrid& g, const std::vector<ObstacleBox>& boxes) {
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

inline VoxelGrid obstaclesOnly(const VoxelGrid& g) {
  VoxelGrid o = g;
  o.clearBuffer();
  return o;
}

}  // namespace testutil
}  // namespace skyplan
