#pragma once
// Private to the OMPL adapters: GridPlanner's repair of a found path (GridPlanner.h). Every
// segment is checked with si->checkMotion (e.g. the FclMotionValidator with a UAV radius); the
// cell of the first contact of a failing one is blocked in the planner's own grid (the fallback
// grid, or a private copy of a map's grid) and the search runs again.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SegmentTraversal.h"

#include <ompl/base/SpaceInformation.h>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace skyplan {

/// The repairs of one query (one start): the check of a path and the blocking of cells, with a
/// budget of 100 000 blocked cells.
class PathRepair {
 public:
  /// `si` must outlive this object; its state space a RealVectorStateSpace of dimension `dim`.
  PathRepair(const ompl::base::SpaceInformation* si, unsigned int dim) : si_(si), dim_(dim) {}

  /// The first segment waypoints[i - 1] -> waypoints[i] that fails si->checkMotion, as i (0 when
  /// every segment passes). Then `hit` is the point a quarter of `resolution` past the segment's
  /// last valid state (its end at most): the cell to block.
  std::size_t firstInvalidSegment(const std::vector<Eigen::Vector3d>& waypoints, double resolution,
                                  Eigen::Vector3d& hit) const;

  /// Makes the cell of `hit` an obstacle in `grid`. False, and the grid unchanged, when that
  /// cannot repair anything: `hit` outside the grid, its cell already an obstacle, or the budget
  /// spent.
  bool block(VoxelGrid& grid, const Eigen::Vector3d& hit);

  /// Line of sight on a repaired copy of a map's grid: the voxel walk on the copy (it knows the
  /// blocked cells) and, when `also` is given (the FCL backend), that too. Both must outlive it.
  static std::unique_ptr<SegmentChecker> repairedChecker(const VoxelGrid& copy,
                                                         const SegmentChecker* also);

 private:
  const ompl::base::SpaceInformation* si_;
  unsigned int dim_;
  std::size_t repairs_ = 0;
};

}  // namespace skyplan
