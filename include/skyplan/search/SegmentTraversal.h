#pragma once
/// \file SegmentTraversal.h
/// The one exact routine behind line of sight, safety cost and shortcutting (method.md §2-§3):
/// walks every cell a straight segment touches, grazed edges and corners included, and measures
/// how much of its length lies in buffer cells from its crossings of cell faces.

#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <cstddef>

namespace skyplan {

struct SegmentInfo {
  bool free = false;          ///< touches no obstacle cell and stays inside the grid
  double length = 0.0;        ///< |pq|, metres
  double buffer_length = 0.0; ///< metres of pq inside buffer cells (valid when free)
  std::size_t cells = 0;      ///< cells visited (for statistics)
};

/// Full traversal: obstacle test plus buffer length. Stops early at the first obstacle cell.
SegmentInfo traverseSegment(const VoxelGrid& grid, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& q);
/// Line of sight only: true when the segment touches no obstacle cell (and stays in the grid).
bool lineOfSight(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q);
/// Safety cost of a segment, 0.5 x its length inside buffer cells; +infinity when not free.
double segmentSafetyCost(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q);

/// A line-of-sight backend (the exact voxel walk, or FCL's swept sphere in the OMPL adapters).
class SegmentChecker {
 public:
  virtual ~SegmentChecker() = default;
  /// True when the straight motion p -> q is collision free. Must be thread-safe.
  virtual bool visible(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const = 0;
};

/// The exact voxel walk as a SegmentChecker.
class VoxelWalkChecker : public SegmentChecker {
 public:
  explicit VoxelWalkChecker(const VoxelGrid& grid) : grid_(grid) {}
  bool visible(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const override {
    return lineOfSight(grid_, p, q);
  }

 private:
  const VoxelGrid& grid_;
};

}  // namespace skyplan
