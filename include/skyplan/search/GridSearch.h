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
