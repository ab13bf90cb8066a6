#pragma once
// The flight cost of the grid search (method.md §3; private to the search area): gamma and the
// reading of eq. (4) in one place, and the checked segment that every line-of-sight step, the
// shortcut and the goal connections cost by.

#include "search/SegmentWalk.h"
#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SearchTypes.h"
#include "skyplan/search/SegmentCost.h"
#include "skyplan/search/SegmentTraversal.h"

#include <Eigen/Core>

#include <cstddef>

namespace skyplan {
namespace gridsearch {

/// Flight cost G + gamma S and the safety cost S of a segment or a move, for one query.
struct CostModel {
  double gamma = 1.0;  ///< SearchParams::gamma (validated there)
  SafetyCostMode mode = SafetyCostMode::PerMetre;
  double start_goal = 0.0;  ///< D, the start-goal distance: the per-node reading's charge is D / 2

  double flight(double g, double s) const { return flightCostOf(g, s, gamma); }

  /// Safety cost of a walked segment under the chosen reading of eq. (4).
  double ofWalk(const detail::WalkResult& w) const {
    if (mode == SafetyCostMode::PerNode) return 0.5 * start_goal * double(w.buffer_entries);
    return w.cost().safety();
  }
  /// Flight cost of a walked segment: flight(length, ofWalk).
  double flightOfWalk(const detail::WalkResult& w) const { return flight(w.length, ofWalk(w)); }
  /// Safety cost of a move of `length` between two neighbouring cell centres: half of the
  /// segment lies in each cell (the crossed face, edge or corner has measure zero); the per-node
  /// reading charges entering a buffer cell.
  double ofCellMove(double length, bool from_buffer, bool to_buffer) const {
    if (mode == SafetyCostMode::PerNode) return to_buffer ? 0.5 * start_goal : 0.0;
    return 0.25 * length * double(int(from_buffer) + int(to_buffer));
  }
};

/// Checked segments: line of sight through the chosen backend (SegmentChecker or the exact
/// voxel walk) and, when p sees q, the segment's length and safety cost; counts the checks.
class Sight {
 public:
  Sight(const VoxelGrid& grid, const CostModel& cost) : grid_(grid), cost_(cost) {}
  void setChecker(const SegmentChecker* checker) { checker_ = checker; }
  const SegmentChecker* checker() const { return checker_; }

  bool segment(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double& dg, double& ds) {
    ++checks;
    detail::WalkResult w;
    if (!detail::walkMotion(grid_, checker_, p, q, w)) return false;
    dg = w.length;
    ds = cost_.ofWalk(w);
    return true;
  }

  std::size_t checks = 0;  ///< segments checked in this query

 private:
  const VoxelGrid& grid_;
  const CostModel& cost_;
  const SegmentChecker* checker_ = nullptr;
};

}  // namespace gridsearch
}  // namespace skyplan
