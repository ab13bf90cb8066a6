#pragma once
// Shared fixtures of the OMPL adapter tests: the paper's city25 map and a small hand-made one.

#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace skyplan {
namespace test {

inline std::shared_ptr<const UrbanMap> city25() {
  static std::shared_ptr<const UrbanMap> map = [] {
    // As the tools build it: start and goal are kept out of the generated buildings.
    const ConfigFile cfg = ConfigFile::load(std::string(SKYPLAN_DATA_DIR) + "/city25.cfg");
    const ProblemConfig problem = parseProblemConfig(cfg);
    return std::make_shared<const UrbanMap>(
        buildMap(parseMapConfig(cfg), {problem.start, problem.goal}));
  }();
  return map;
}

/// 20 x 12 x 8 cells of 0.5 m at origin (100, -50, 10): two blocks, one-cell buffer. A wall
/// x in [104, 105) blocks everything below z = 13 (cells k < 6) between y = -50 and -45 (j < 10).
inline std::shared_ptr<const UrbanMap> smallMap() {
  auto map = std::make_shared<UrbanMap>();
  map->grid = VoxelGrid(20, 12, 8, 0.5, Eigen::Vector3d(100, -50, 10));
  map->grid.fillBox({8, 0, 0}, {9, 9, 5}, Voxel::Obstacle);
  map->grid.fillBox({14, 6, 0}, {16, 8, 3}, Voxel::Obstacle);
  applySafetyBuffer(map->grid, 0.5, 1);
  map->description = "test map";
  return map;
}

/// Exact distance from p to the nearest obstacle cube of the grid (brute force).
inline double bruteClearance(const VoxelGrid& g, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        if (g.at(i, j, k) != Voxel::Obstacle) continue;
        const Eigen::Vector3d lo = g.origin() + g.resolution() * Eigen::Vector3d(i, j, k);
        const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(g.resolution());
        const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
        best = std::min(best, d.norm());
      }
  return best;
}

/// Distance from p to the nearest obstacle cube within `reach` metres (+inf if none there).
inline double localClearance(const VoxelGrid& g, const Eigen::Vector3d& p, double reach) {
  const double r = g.resolution();
  const CellIndex c = g.worldToCell(p);
  const int n = static_cast<int>(std::ceil(reach / r)) + 1;
  double best = std::numeric_limits<double>::infinity();
  for (int k = c.k - n; k <= c.k + n; ++k)
    for (int j = c.j - n; j <= c.j + n; ++j)
      for (int i = c.i - n; i <= c.i + n; ++i) {
        if (!g.inBounds(i, j, k) || g.at(i, j, k) != Voxel::Obstacle) continue;
        const Eigen::Vector3d lo = g.origin() + r * Eigen::Vector3d(i, j, k);
        const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(r);
        best = std::min(best, (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm());
      }
  return best;
}

}  // namespace test
}  // namespace skyplan
