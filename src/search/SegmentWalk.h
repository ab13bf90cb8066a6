#pragma once
// The exact voxel walk behind SegmentTraversal.h (private to the search area).
//
// A 3D DDA (Amanatides & Woo 1987) in grid units, with two additions:
//  * closed-cube contact: a cell counts as touched when the segment meets its *closed* cube, so a
//    segment through an edge or a corner visits every cell meeting there, and a segment lying in
//    a cell face visits the cells on both sides (a graze is a touch; method.md §3);
//  * an exact measure: the segment is cut at its crossings of cell faces, and each piece's length
//    is charged to the cell whose half-open span holds it (the VoxelGrid convention), which gives
//    the metres inside buffer cells.
// The walk is three stages: clip (SegmentClip.h), traversal (CellTraversal.h), visitors
// (WalkVisitors.h). Coordinates within kSnap grid units of a cell face are snapped onto it, and crossings of
// different axes closer than kSnap are merged into one edge/corner event: both only ever add
// touched cells, so rounding can never make the walk miss a cell.

#include "search/CellTraversal.h"
#include "search/SegmentClip.h"
#include "search/WalkVisitors.h"
#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SegmentCost.h"
#include "skyplan/search/SegmentTraversal.h"

#include <Eigen/Core>

#include <cstddef>
#include <type_traits>

namespace skyplan {
namespace detail {

struct WalkResult {
  bool free = true;             ///< no touched obstacle cell, inside the grid's closed box
  bool inside = true;           ///< the segment lies inside the grid's closed box
  double length = 0.0;          ///< |pq| in metres
  double buffer_length = 0.0;   ///< metres in buffer cells (of the part inside the grid)
  std::size_t buffer_entries = 0;  ///< pieces entering a buffer cell after the first cell
  std::size_t cells = 0;        ///< pieces walked

  SegmentCost cost() const { return SegmentCost{length, buffer_length}; }
};

/// Walks p -> q: clip (SegmentClip.h), traversal (CellTraversal.h) and the contact test and
/// buffer measure per cell (WalkVisitors.h). `touch(i, j, k)` is called for every in-grid cell
/// the closed segment touches (possibly more than once). With stop_at_obstacle the walk returns
/// at the first obstacle cell; without it, it walks the whole (grid-clipped) segment, still
/// measuring buffer length.
template <class Touch>
WalkResult walkSegment(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                       bool stop_at_obstacle, Touch&& touch) {
  WalkResult out;
  out.length = (q - p).norm();
  if (!p.allFinite() || !q.allFinite() || grid.empty()) {
    out.free = out.inside = false;
    return out;
  }
  GridSegment s = toGridUnits(grid, p, q);
  if (!s.inside) {
    // A segment leaving the box is not free.
    out.free = out.inside = false;
    if (stop_at_obstacle || !clipToBox(s)) return out;
  }
  ContactTest<std::remove_reference_t<Touch>> contact{grid, s.n, stop_at_obstacle, touch};
  BufferMeasure measure{out.length * (s.t1 - s.t0)};
  ContactAndMeasure<std::remove_reference_t<Touch>> visitor{contact, measure};
  const bool walked = traverseCells(s, visitor);
  out.free = out.free && contact.free;
  out.buffer_length = measure.length;
  out.buffer_entries = measure.entries;
  if (walked) out.cells = measure.pieces;
  return out;
}

struct NoTouch {
  void operator()(int, int, int) const {}
};

/// A planning motion p -> q: true when it is free, with its walk (length, buffer length) in `w`.
/// With a `checker` (e.g. FCL's swept sphere) the checker decides freedom and the walk only
/// measures; without one the walk decides too, stopping at the first obstacle cell.
inline bool walkMotion(const VoxelGrid& grid, const SegmentChecker* checker,
                       const Eigen::Vector3d& p, const Eigen::Vector3d& q, WalkResult& w) {
  if (checker) {
    if (!checker->visible(p, q)) return false;
    w = walkSegment(grid, p, q, false, NoTouch{});
    return true;
  }
  w = walkSegment(grid, p, q, true, NoTouch{});
  return w.free;
}

}  // namespace detail
}  // namespace skyplan
