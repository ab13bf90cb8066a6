#pragma once
/// \file SegmentCost.h
/// The flight cost of a segment (method.md §2, eq. 3-4), composed in one place for the grid
/// search, the shortcut, the path figures and the OMPL objective:
///
///   safety cost S = 0.5 x (metres inside buffer cells)
///   flight cost   = length + gamma x S
///
/// A path's figures sum length and S over its segments and compose the flight cost of the sums
/// with the same flightCostOf.

#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

namespace skyplan {

/// Safety cost of `buffer_metres` metres inside buffer cells (eq. 4, the per-metre reading).
constexpr double safetyCostOf(double buffer_metres) { return 0.5 * buffer_metres; }
/// Flight cost G + gamma x S of a length G and a safety cost S (eq. 3).
constexpr double flightCostOf(double length, double safety, double gamma) {
  return length + gamma * safety;
}

/// The cost terms of one segment.
struct SegmentCost {
  double length = 0.0;         ///< |pq|, metres
  double buffer_length = 0.0;  ///< metres of pq inside buffer cells

  /// Safety cost, 0.5 x buffer_length.
  constexpr double safety() const { return safetyCostOf(buffer_length); }
  /// Flight cost, length + gamma x safety().
  constexpr double flight(double gamma) const { return flightCostOf(length, safety(), gamma); }
};

/// The cost terms of p -> q along its whole geometry (clipped to the grid), obstacle cells
/// included: for figures of finished paths and for objectives that cost blocked motions too.
/// For a free segment this is exactly what the obstacle-stopping walk measures.
SegmentCost segmentCost(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q);

}  // namespace skyplan
