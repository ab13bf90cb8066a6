#pragma once
/// \file DistanceField.h
/// Clearance queries: the exact Euclidean distance from any point to the nearest obstacle cell's
/// solid cube (OMPL's StateValidityChecker::clearance(), the reports' smallest clearance).
///
/// Method: a max-pyramid of the obstacle cells (each level halves every axis: a block is set
/// when any cell under it is an obstacle) searched best-first by the distance from the query
/// point to each block's box. Distances to blocks are lower bounds of the distances to the cells
/// under them, so the first obstacle cell taken from the queue is the nearest one: exact, with
/// no discretisation of the query point. Memory: about 1.15 bytes per voxel. Build: linear in the
/// voxel count.

#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace skyplan {

class DistanceField {
 public:
  DistanceField() = default;
  /// Takes a snapshot of the grid's obstacle cells (buffer and free are both "not obstacle").
  explicit DistanceField(const VoxelGrid& grid);

  /// Exact Euclidean distance (metres) from p to the nearest obstacle cube; 0 inside (or on the
  /// surface of) one. Space outside the grid is not an obstacle here. +infinity when the grid
  /// has no obstacle cell (or p is not finite). Thread-safe.
  double distance(const Eigen::Vector3d& p) const;
  /// As distance(); also gives the nearest obstacle cell (unchanged when none).
  double distance(const Eigen::Vector3d& p, CellIndex& nearest) const;

  bool hasObstacles() const { return has_obstacles_; }
  int nx() const { return n_.empty() ? 0 : n_[0][0]; }
  int ny() const { return n_.empty() ? 0 : n_[0][1]; }
  int nz() const { return n_.empty() ? 0 : n_[0][2]; }
  double resolution() const { return resolution_; }
  const Eigen::Vector3d& origin() const { return origin_; }

 private:
  std::size_t index(int level, int i, int j, int k) const {
    const auto& n = n_[std::size_t(level)];
    return (std::size_t(k) * std::size_t(n[1]) + std::size_t(j)) * std::size_t(n[0]) + std::size_t(i);
  }
  double resolution_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  bool has_obstacles_ = false;
  std::vector<std::array<int, 3>> n_;           ///< block counts per level (level 0: cells)
  std::vector<std::vector<std::uint8_t>> occ_;  ///< occupancy per level
};

}  // namespace skyplan
