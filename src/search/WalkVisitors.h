#pragma once
// Visitors: what the voxel walk does per cell (private to the search area; the third stage of
// SegmentWalk.h): the contact test (touched cells, obstacles) and the buffer measure (each piece
// charged to the cell whose half-open span holds it, the VoxelGrid convention).

#include "skyplan/map/VoxelGrid.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace skyplan {
namespace detail {

/// The contact test: calls touch(i, j, k) for every in-grid cell met and notes an obstacle
/// among them; each call answers false when the walk must stop (an obstacle, with stop set).
template <class Touch>
struct ContactTest {
  const VoxelGrid& grid;
  const int* n;  ///< cells per axis
  bool stop_at_obstacle;
  Touch& touch;
  bool free = true;  ///< no touched obstacle cell so far

  /// A cell's class, or -1 outside the grid.
  int cellClass(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) return -1;
    return static_cast<int>(grid.at(i, j, k));
  }
  /// An in-grid cell whose voxel `v` is known.
  bool cell(int i, int j, int k, Voxel v) {
    touch(i, j, k);
    if (v == Voxel::Obstacle) {
      free = false;
      if (stop_at_obstacle) return false;
    }
    return true;
  }
  /// Every cell of the box lo..hi (per-axis candidate lists).
  bool box(const int lo[3], const int hi[3]) {
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const int c = cellClass(i, j, k);
          if (c < 0) continue;  // outside: only met on the grid's boundary (segment is inside)
          if (!cell(i, j, k, static_cast<Voxel>(c))) return false;
        }
    return true;
  }
  /// The touch set of a single point: both cells along every axis where it lies on a face.
  bool point(const double u[3]) {
    int lo[3], hi[3];
    for (int ax = 0; ax < 3; ++ax) {
      const double f = std::floor(u[ax]);
      hi[ax] = static_cast<int>(f);
      lo[ax] = (u[ax] == f) ? hi[ax] - 1 : hi[ax];
    }
    return box(lo, hi);
  }
};

/// The buffer measure: metres inside buffer cells and the pieces entering one.
struct BufferMeasure {
  double scale;  ///< metres per unit of the local parameter
  double length = 0.0;
  std::size_t entries = 0;  ///< pieces entering a buffer cell after the first piece
  std::size_t pieces = 0;
  int prev_cell_class = -2;

  /// The piece [t, t_end] lies in a cell of class v.
  void add(Voxel v, double t, double t_end) {
    const double len = (t_end - t) * scale;
    if (v == Voxel::Buffer) {
      length += len;
      if (pieces > 0 && prev_cell_class != static_cast<int>(Voxel::Buffer) && len > 0.0)
        ++entries;
    }
    prev_cell_class = static_cast<int>(v);
    ++pieces;
  }
};

/// Both per traversal call (CellTraversal.h's visitor): a piece is contact-tested on every cell
/// it touches and measured in the half-open cell holding it.
template <class Touch>
struct ContactAndMeasure {
  ContactTest<Touch>& contact;
  BufferMeasure& measure;

  bool point(const double u[3]) { return contact.point(u); }
  bool event(const int lo[3], const int hi[3]) { return contact.box(lo, hi); }
  bool piece(const int cur[3], const bool face[3], bool any_face, double t, double t_end) {
    const int* n = contact.n;
    const VoxelGrid& grid = contact.grid;
    const bool in_grid = cur[0] >= 0 && cur[1] >= 0 && cur[2] >= 0 && cur[0] < n[0] &&
                         cur[1] < n[1] && cur[2] < n[2];
    Voxel v;
    if (!any_face && in_grid) {
      // The common case: one cell, read once for the contact test and the measure.
      v = grid.at(cur[0], cur[1], cur[2]);
      if (!contact.cell(cur[0], cur[1], cur[2], v)) return false;
    } else {
      if (any_face) {
        int lo[3], hi[3];
        for (int ax = 0; ax < 3; ++ax) {
          hi[ax] = cur[ax];
          lo[ax] = face[ax] ? cur[ax] - 1 : cur[ax];
        }
        if (!contact.box(lo, hi)) return false;
      } else {
        const int c = contact.cellClass(cur[0], cur[1], cur[2]);
        if (c >= 0 && !contact.cell(cur[0], cur[1], cur[2], static_cast<Voxel>(c))) return false;
      }
      // Measure: the half-open cell holding the piece (clamped at the grid's upper faces).
      int ci[3];
      for (int ax = 0; ax < 3; ++ax) ci[ax] = std::clamp(cur[ax], 0, n[ax] - 1);
      v = grid.at(ci[0], ci[1], ci[2]);
    }
    measure.add(v, t, t_end);
    return true;
  }
};

}  // namespace detail
}  // namespace skyplan
