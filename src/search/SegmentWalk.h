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
// Coordinates within kSnap grid units of a cell face are snapped onto it, and crossings of
// different axes closer than kSnap are merged into one edge/corner event: both only ever add
// touched cells, so rounding can never make the walk miss a cell.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SegmentCost.h"
#include "skyplan/search/SegmentTraversal.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace skyplan {
namespace detail {

/// Snapping distance in grid units (1e-9 cells: far below any meaningful geometry, far above the
/// rounding of world -> grid conversions).
constexpr double kSnap = 1e-9;

struct WalkResult {
  bool free = true;             ///< no touched obstacle cell, inside the grid's closed box
  bool inside = true;           ///< the segment lies inside the grid's closed box
  double length = 0.0;          ///< |pq| in metres
  double buffer_length = 0.0;   ///< metres in buffer cells (of the part inside the grid)
  std::size_t buffer_entries = 0;  ///< pieces entering a buffer cell after the first cell
  std::size_t cells = 0;        ///< pieces walked

  SegmentCost cost() const { return SegmentCost{length, buffer_length}; }
};

inline double snapCoord(double u) {
  const double r = std::nearbyint(u);
  return std::abs(u - r) <= kSnap ? r : u;
}

/// Walks p -> q. `touch(i, j, k)` is called for every in-grid cell the closed segment touches
/// (possibly more than once). With stop_at_obstacle the walk returns at the first obstacle cell;
/// without it, it walks the whole (grid-clipped) segment, still measuring buffer length.
template <class Touch>
WalkResult walkSegment(const VoxelGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                       bool stop_at_obstacle, Touch&& touch) {
  WalkResult out;
  out.length = (q - p).norm();
  if (!p.allFinite() || !q.allFinite() || grid.empty()) {
    out.free = out.inside = false;
    return out;
  }
  const int n[3] = {grid.nx(), grid.ny(), grid.nz()};
  const double inv_r = 1.0 / grid.resolution();
  const Eigen::Vector3d& o = grid.origin();
  double a[3], b[3];
  for (int ax = 0; ax < 3; ++ax) {
    a[ax] = snapCoord((p[ax] - o[ax]) * inv_r);
    b[ax] = snapCoord((q[ax] - o[ax]) * inv_r);
  }
  // Clip to the closed grid box (Liang-Barsky); a segment leaving it is not free.
  double t0 = 0.0, t1 = 1.0;
  for (int ax = 0; ax < 3; ++ax) {
    const double lo = std::min(a[ax], b[ax]), hi = std::max(a[ax], b[ax]);
    if (lo < 0.0 || hi > double(n[ax])) out.inside = false;
  }
  if (!out.inside) {
    out.free = false;
    if (stop_at_obstacle) return out;
    for (int ax = 0; ax < 3; ++ax) {
      const double d = b[ax] - a[ax];
      if (d == 0.0) {
        if (a[ax] < 0.0 || a[ax] > double(n[ax])) return out;
        continue;
      }
      double ta = (0.0 - a[ax]) / d, tb = (double(n[ax]) - a[ax]) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return out;
    double A[3], B[3];
    for (int ax = 0; ax < 3; ++ax) {
      const double d = b[ax] - a[ax];
      A[ax] = std::clamp(snapCoord(a[ax] + t0 * d), 0.0, double(n[ax]));
      B[ax] = std::clamp(snapCoord(a[ax] + t1 * d), 0.0, double(n[ax]));
    }
    for (int ax = 0; ax < 3; ++ax) {
      a[ax] = A[ax];
      b[ax] = B[ax];
    }
  }
  const double piece_scale = out.length * (t1 - t0);  // metres per unit of the local parameter

  auto cellClass = [&](int i, int j, int k) -> int {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) return -1;
    return static_cast<int>(grid.at(i, j, k));
  };
  // Visits the product of per-axis candidate lists; false when an obstacle stops the walk.
  auto visitBox = [&](const int lo[3], const int hi[3]) -> bool {
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const int c = cellClass(i, j, k);
          if (c < 0) continue;  // outside: only met on the grid's boundary (segment is inside)
          touch(i, j, k);
          if (c == static_cast<int>(Voxel::Obstacle)) {
            out.free = false;
            if (stop_at_obstacle) return false;
          }
        }
    return true;
  };
  // Touch set of a single point: both cells along every axis where it lies on a face.
  auto visitPoint = [&](const double u[3]) -> bool {
    int lo[3], hi[3];
    for (int ax = 0; ax < 3; ++ax) {
      const double f = std::floor(u[ax]);
      hi[ax] = static_cast<int>(f);
      lo[ax] = (u[ax] == f) ? hi[ax] - 1 : hi[ax];
    }
    return visitBox(lo, hi);
  };

  if (!visitPoint(a)) return out;

  int cur[3], step[3];
  bool face[3];
  double t_next[3], t_delta[3], inv_dir[3];
  for (int ax = 0; ax < 3; ++ax) {
    double d = b[ax] - a[ax];
    if (std::abs(d) <= kSnap) d = 0.0;  // parallel within snapping: treat as constant
    face[ax] = false;
    // The crossings' parameters take a product, not a quotient (a division per crossing was the
    // walk's largest cost); the one-ulp difference is far below kSnap.
    inv_dir[ax] = d != 0.0 ? 1.0 / d : 0.0;
    if (d > 0.0) {
      step[ax] = 1;
      cur[ax] = static_cast<int>(std::floor(a[ax]));
      t_delta[ax] = 1.0 / d;
      t_next[ax] = (double(cur[ax] + 1) - a[ax]) / d;
    } else if (d < 0.0) {
      step[ax] = -1;
      cur[ax] = static_cast<int>(std::ceil(a[ax])) - 1;
      t_delta[ax] = -1.0 / d;
      t_next[ax] = (double(cur[ax]) - a[ax]) / d;
    } else {
      step[ax] = 0;
      const double f = std::floor(a[ax]);
      cur[ax] = static_cast<int>(f);
      face[ax] = (a[ax] == f);
      t_delta[ax] = std::numeric_limits<double>::infinity();
      t_next[ax] = std::numeric_limits<double>::infinity();
    }
  }
  const bool any_face = face[0] || face[1] || face[2];
  const Voxel buffer = Voxel::Buffer;

  double t = 0.0;
  int prev_cell_class = -2;
  std::size_t pieces = 0;
  for (;;) {
    const double tmin = std::min(t_next[0], std::min(t_next[1], t_next[2]));
    const double t_end = std::min(tmin, 1.0);
    // The piece [t, t_end] lies in cell `cur` (and its face partners).
    {
      int lo[3], hi[3];
      for (int ax = 0; ax < 3; ++ax) {
        hi[ax] = cur[ax];
        lo[ax] = face[ax] ? cur[ax] - 1 : cur[ax];
      }
      const bool in_grid = cur[0] >= 0 && cur[1] >= 0 && cur[2] >= 0 && cur[0] < n[0] &&
                           cur[1] < n[1] && cur[2] < n[2];
      Voxel v;
      if (!any_face && in_grid) {
        // The common case: one cell, read once for the touch test and the measure.
        v = grid.at(cur[0], cur[1], cur[2]);
        touch(cur[0], cur[1], cur[2]);
        if (v == Voxel::Obstacle) {
          out.free = false;
          if (stop_at_obstacle) return out;
        }
      } else {
        if (any_face) {
          if (!visitBox(lo, hi)) return out;
        } else {
          const int c = cellClass(cur[0], cur[1], cur[2]);
          if (c >= 0) {
            touch(cur[0], cur[1], cur[2]);
            if (c == static_cast<int>(Voxel::Obstacle)) {
              out.free = false;
              if (stop_at_obstacle) return out;
            }
          }
        }
        // Measure: the half-open cell holding the piece (clamped at the grid's upper faces).
        int ci[3];
        for (int ax = 0; ax < 3; ++ax) ci[ax] = std::clamp(cur[ax], 0, n[ax] - 1);
        v = grid.at(ci[0], ci[1], ci[2]);
      }
      const double len = (t_end - t) * piece_scale;
      if (v == buffer) {
        out.buffer_length += len;
        if (pieces > 0 && prev_cell_class != static_cast<int>(buffer) && len > 0.0)
          ++out.buffer_entries;
      }
      prev_cell_class = static_cast<int>(v);
      ++pieces;
    }
    if (tmin >= 1.0) break;
    // A crossing event at tmin: every axis within kSnap of its next face crosses now.
    int lo[3], hi[3];
    int crossing = 0;
    bool cross[3];
    for (int ax = 0; ax < 3; ++ax) {
      cross[ax] = step[ax] != 0 && (t_next[ax] - tmin) <= kSnap * t_delta[ax];
      if (cross[ax]) ++crossing;
    }
    if (crossing + (face[0] ? 1 : 0) + (face[1] ? 1 : 0) + (face[2] ? 1 : 0) >= 2) {
      // Edge or corner: the event point touches every cell meeting there.
      for (int ax = 0; ax < 3; ++ax) {
        if (cross[ax]) {
          lo[ax] = std::min(cur[ax], cur[ax] + step[ax]);
          hi[ax] = std::max(cur[ax], cur[ax] + step[ax]);
        } else {
          hi[ax] = cur[ax];
          lo[ax] = face[ax] ? cur[ax] - 1 : cur[ax];
        }
      }
      if (!visitBox(lo, hi)) return out;
    }
    for (int ax = 0; ax < 3; ++ax) {
      if (cross[ax]) {
        cur[ax] += step[ax];
        // Recomputed from the face, not accumulated: corner events of long segments must stay
        // within kSnap of each other.
        const int face_index = step[ax] > 0 ? cur[ax] + 1 : cur[ax];
        t_next[ax] = (double(face_index) - a[ax]) * inv_dir[ax];
      }
    }
    t = tmin;
  }
  out.cells = pieces;
  visitPoint(b);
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
