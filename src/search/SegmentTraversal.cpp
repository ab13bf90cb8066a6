#include "skyplan/search/SegmentTraversal.h"

#include "search/SegmentWalk.h"

#include <algorithm>
#include <limits>

namespace skyplan {

SegmentInfo traverseSegment(const VoxelGrid& grid, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& q) {
  const detail::WalkResult w = detail::walkSegment(grid, p, q, true, detail::NoTouch{});
  SegmentInfo info;
  info.free = w.free;
  info.length = w.length;
  info.buffer_length = w.buffer_length;
  info.cells = w.cells;
  return info;
}

bool lineOfSight(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return detail::walkSegment(grid, p, q, true, detail::NoTouch{}).free;
}

double segmentSafetyCost(const VoxelGrid& grid, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& q) {
  const detail::WalkResult w = detail::walkSegment(grid, p, q, true, detail::NoTouch{});
  if (!w.free) return std::numeric_limits<double>::infinity();
  return w.cost().safety();
}

SegmentCost segmentCost(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return detail::walkSegment(grid, p, q, false, detail::NoTouch{}).cost();
}

std::vector<CellIndex> touchedCells(const VoxelGrid& grid, const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& q) {
  std::vector<std::size_t> idx;
  detail::walkSegment(grid, p, q, false,
                      [&](int i, int j, int k) { idx.push_back(grid.index(i, j, k)); });
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  std::vector<CellIndex> cells;
  cells.reserve(idx.size());
  for (std::size_t i : idx) cells.push_back(grid.cellOf(i));
  return cells;
}

double bufferLengthAlong(const VoxelGrid& grid, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& q) {
  return detail::walkSegment(grid, p, q, false, detail::NoTouch{}).buffer_length;
}

}  // namespace skyplan
