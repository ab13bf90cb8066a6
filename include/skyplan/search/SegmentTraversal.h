#pragma once
/// \file SegmentTraversal.h
/// The one exact routine behind line of sight, safety cost and shortcutting (method.md §2-§3):
/// walks every cell a straight segment touches, grazed edges and corners included, and measures
/// how much of its length lies in buffer cells from its crossings of cell faces.
///
/// Rules (exact, with a snapping tolerance of 1e-9 cells that only ever adds touched cells):
///  - a cell is touched when the segment meets its closed cube: a segment through an edge or a
///    corner touches every cell meeting there, one lying in a face touches both sides;
///  - the segment must lie inside the grid's closed box (it may run along the boundary);
///  - each piece between face crossings is charged to the cell whose half-open span holds it
///    (VoxelGrid's convention), which gives the metres inside buffer cells.
/// For a move between neighbouring cell centres this is exactly the Moving AI no-corner-cutting
/// rule: the move is free iff every cell of the box it spans is not an obstacle.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SegmentCost.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace skyplan {

struct SegmentInfo {
  bool free = false;          ///< touches no obstacle cell and stays inside the grid
  double length = 0.0;        ///< |pq|, metres
  double buffer_length = 0.0; ///< metres of pq inside buffer cells (valid when free)
  std::size_t cells = 0;      ///< cells visited (for statistics)

  SegmentCost cost() const { return SegmentCost{length, buffer_length}; }
};

/// Full traversal: obstacle test plus buffer length. Stops early at the first obstacle cell.
SegmentInfo traverseSegment(const VoxelGrid& grid, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& q);
/// Line of sight only: true when the segment touches no obstacle cell (and stays in the grid).
bool lineOfSight(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q);
/// Safety cost of a segment (SegmentCost::safety); +infinity when not free.
double segmentSafetyCost(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q);

/// Every in-grid cell whose *closed* cube the segment meets (sorted by linear index, unique), the
/// obstacle cells included: the touch set the walk above decides by. For tests and diagnostics.
std::vector<CellIndex> touchedCells(const VoxelGrid& grid, const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& q);
/// Metres of pq inside buffer cells, walking the whole segment (clipped to the grid) even through
/// obstacle cells; for figures of paths that other planners made.
double bufferLengthAlong(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q);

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
