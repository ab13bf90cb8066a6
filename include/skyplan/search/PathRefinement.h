#pragma once
/// \file PathRefinement.h
/// Cost-aware waypoint relaxation: a post-processing stage of skyplan's own (not in the paper),
/// run after the paper's shortcut when SearchParams::refine is set.
///
/// The searches put every waypoint on a cell centre, so a path bends half a cell away from where
/// the cheapest path would: at the corner of a buffer ring, on the edge of a roof. The refinement
/// moves each interior waypoint, in turn, to a nearby point where the two segments that meet there
/// cost less (flight cost: length + gamma x safety cost, both exact from the voxel walk), keeping
/// both segments collision free. Moves are tried along the chord of its neighbours (the direction
/// that straightens the path) and along the six axes, with a step that halves from one cell to
/// 1/8 cell. The start and goal points never move and no waypoint is ever added, so the path
/// keeps its node count, never gets costlier and stays feasible under the same rules as the search
/// (the segment checker, when one is given, decides collisions; the voxel walk measures the cost).
///
/// It is a local method: it improves a path within its corridor and does not find another one.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SegmentTraversal.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <vector>

namespace skyplan {

struct RefineOptions {
  double gamma = 1.0;           ///< safety cost weight of the flight cost
  double initial_step = 1.0;    ///< first step, in cells
  double final_step = 1.0 / 8;  ///< last step, in cells
  int max_sweeps = 4;           ///< passes over the waypoints per step size
  /// Collision backend; nullptr: the exact voxel walk (obstacle cells only).
  const SegmentChecker* checker = nullptr;
  /// Polled between passes; true stops the refinement (the path stays valid).
  std::function<bool()> stop;
};

struct RefineStats {
  double cost_before = 0.0;  ///< flight cost of the path given
  double cost_after = 0.0;   ///< flight cost of the refined path
  std::size_t moves = 0;     ///< accepted waypoint moves
  std::size_t segment_checks = 0;  ///< segments walked
  bool stopped = false;      ///< the stop callback ended it early
};

/// Refines `waypoints` in place (see the file comment). A path of fewer than three waypoints, or
/// one that is not feasible to begin with, is left unchanged. Throws std::invalid_argument for
/// non-finite or non-positive steps, final_step > initial_step, negative gamma or sweeps.
RefineStats refinePath(const VoxelGrid& grid, std::vector<Eigen::Vector3d>& waypoints,
                       const RefineOptions& options = {});

}  // namespace skyplan
