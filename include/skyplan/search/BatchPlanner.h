#pragma once
/// \file BatchPlanner.h
/// Many queries on one map, on every core: planMany runs each query with its own GridSearch per
/// worker thread (the grid is shared read-only) and returns the results in input order. A query
/// that fails (invalid start, no path, its time limit) is a result like any other; it never stops
/// the batch. The results do not depend on the number of threads: each query is answered as a
/// fresh GridSearch would answer it (the per-query memory a GridSearch reuses never changes an
/// answer), whichever worker takes it.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SearchTypes.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <vector>

namespace skyplan {

class DistanceField;

/// One start / goal pair, in world coordinates.
struct PlanQuery {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
};

struct BatchOptions {
  /// Worker threads; 0: std::thread::hardware_concurrency() (at least 1). Never more threads than
  /// queries.
  unsigned threads = 0;
  SearchParams params = SearchParams::fast();
  /// Applied to each query on its own (a query's time limit counts from its own start).
  SearchLimits limits;
  /// Called after each finished query with (finished, total), from the worker that finished it,
  /// under a lock (calls never overlap); may be empty. Keep it cheap.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Plans every query and returns one SearchResult per query, in input order. `clearance`, when
/// given, fills PathMetrics::min_clearance (it is read-only and shared). Throws
/// std::invalid_argument for invalid params (SearchParams::validate), before any query runs.
std::vector<SearchResult> planMany(const VoxelGrid& grid, const std::vector<PlanQuery>& queries,
                                   const BatchOptions& options = {},
                                   const DistanceField* clearance = nullptr);

/// The number of threads planMany uses for `queries` queries with `requested` (0: hardware).
unsigned batchThreads(unsigned requested, std::size_t queries);

}  // namespace skyplan
