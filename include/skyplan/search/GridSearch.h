#pragma once
/// \file GridSearch.h
/// The search core: traditional A* and the paper's improved A* (Chen et al., sections 3.1-3.2.5)
/// on a VoxelGrid. Knows nothing of OMPL. One GridSearch per map and thread; its per-query memory
/// is reused across queries.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SearchTypes.h"
#include "skyplan/search/SegmentTraversal.h"

#include <Eigen/Core>

#include <memory>

namespace skyplan {

class DistanceField;

/// \brief Traditional and improved A* on a voxel safety map.
///
/// Reference: Chen et al., "Three-dimensional path planning of UAV in complex urban
/// environment" (sections 3.1-3.2.5); docs/method.md §2-§4 fixes the reading used here.
///
/// Nodes are cell centres, 26-connected; a diagonal move is legal only when every cell of the box
/// it spans is not an obstacle (the Moving AI rule); cells outside the grid are blocked. The
/// query's start and goal are continuous points: the path begins and ends exactly at them, with
/// the segments to and from their cells' centres (or line-of-sight jumps) costed exactly.
/// Costs: G = length, S = 0.5 x metres inside buffer cells (SafetyCostMode::PerMetre), and the
/// flight cost G + gamma S is what every candidate parent is compared by.
///
/// - **Traditional A\*** (SearchAlgorithm::TraditionalAStar, SearchParams::traditional()):
///   priority G + gamma S + H, no line of sight, no post-processing. With a Euclidean or octile H it is optimal for the flight cost
///   (equal to Dijkstra on the same graph); with gamma = 0, no buffer and the octile heuristic it
///   reproduces the Moving AI 3D benchmark's optimal costs.
/// - **Improved A\*** (SearchParams::improved(), the paper's values): priority
///   F = alpha(n) G + beta(n) H + gamma S with alpha(n) = min(alpha0^(1 - H/D), alpha_max),
///   beta(n) = max(beta0^(H/D), beta_min), H/D clamped to [0, 1] (D = start-goal distance);
///   line-of-sight expansion (Lazy Theta* by default, Theta* with LineOfSightMode::Eager);
///   the cost-aware shortcut post-processing. This priority is not admissible: paths are
///   near-optimal, not optimal. Each ingredient switches off alone (adaptive_weights,
///   line_of_sight, shortcut, gamma = 0). With all three of adaptive weights, line of sight
///   and the lattice off its priority is the traditional A*'s, and the traditional A*'s faster
///   loop answers it (the same pops and path, up to entries equal in both F and G); it is still
///   the improved A* by name.
///
/// The algorithm is SearchParams::algorithm; the traditional A* with an improved-only switch on
/// (adaptive_weights, line_of_sight, stride 2, goal_line_of_sight) is refused by validate().
///
/// Lazy Theta* here: a neighbour s' of the expanded node s takes parent(s) as its parent with
/// the length of the direct segment and, as the estimate of its safety cost, that of the grid
/// path it replaces; when s' is expanded the segment is walked (line of sight and exact safety
/// cost) and, when it is blocked or costlier than estimated, s' takes its best expanded
/// neighbour instead if that is cheaper. Theta* (eager) walks parent(s) -> s' at every
/// relaxation and keeps the cheaper of the two parents.
///
/// Stride 2 (SearchParams::stride, skyplan's own): the same search on the lattice of the cells
/// whose indices are all even, whose 26 moves c -> c + 2d are pairs of collinear cell moves (same
/// box rule, exact buffer measure); the start and goal points connect to the lattice cells within
/// one cell of their own by checked segments, and the goal point is a node of its own. When the
/// lattice does not connect them the search runs again on every cell, so it is as complete as
/// stride 1. Line of sight, shortcut and refinement use the exact map as always.
///
/// Parameters (SearchParams): alpha0 = beta0 = 1.5 and gamma = 1 (the paper), alpha_max =
/// alpha0, beta_min = 1; SearchParams::fast() is a greedy preset (see there) for when planning
/// time matters more than cost.
///
/// Termination: SearchLimits are polled every 256 expansions (and between shortcut passes); a
/// stopped search returns Timeout / Cancelled within a few milliseconds. Memory: node state is
/// kept in pages of 8x8x8 cells allocated on first touch and reused by later queries through a
/// generation counter (no clearing, no reallocation per query): 28 bytes per touched cell for
/// the improved A*, 20 for the traditional A* (own pages: a GridSearch that runs both keeps both).
/// Not thread-safe: one GridSearch per thread (the grid may be shared).
class GridSearch {
 public:
  /// The grid must outlive the search. `clearance`, when given, fills PathMetrics::min_clearance.
  explicit GridSearch(const VoxelGrid& grid, const DistanceField* clearance = nullptr);
  ~GridSearch();
  GridSearch(const GridSearch&) = delete;
  GridSearch& operator=(const GridSearch&) = delete;

  /// Plans from `start` to `goal` (continuous points; the path begins and ends exactly there).
  /// Never throws for a bad query: the status says what was wrong. Throws std::invalid_argument
  /// only for invalid params (SearchParams::validate).
  SearchResult plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                    const SearchParams& params = SearchParams::improved(),
                    const SearchLimits& limits = {});

  /// Replaces the line-of-sight backend (nullptr: the exact voxel walk). Safety costs always come
  /// from the voxel walk. The checker must outlive the search.
  void setSegmentChecker(const SegmentChecker* checker);

  const VoxelGrid& grid() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Figures of method.md §4 for any waypoint list on a grid (used for OMPL planners' paths too).
PathMetrics computePathMetrics(const VoxelGrid& grid, const std::vector<Eigen::Vector3d>& waypoints,
                               double gamma = 1.0, const DistanceField* clearance = nullptr);

}  // namespace skyplan
