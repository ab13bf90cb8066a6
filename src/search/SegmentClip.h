#pragma once
// Clip: a segment in the grid's units, snapped, and cut to the grid's closed box (private to the
// search area; the first stage of the voxel walk in SegmentWalk.h).

#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace skyplan {
namespace detail {

/// Snapping distance in grid units (1e-9 cells: far below any meaningful geometry, far above the
/// rounding of world -> grid conversions).
constexpr double kSnap = 1e-9;

inline double snapCoord(double u) {
  const double r = std::nearbyint(u);
  return std::abs(u - r) <= kSnap ? r : u;
}

/// p -> q in grid units (cell (i, j, k) spans [i, i+1] x [j, j+1] x [k, k+1]).
struct GridSegment {
  int n[3];                   ///< the grid's cells per axis: the box is [0, n]
  double a[3], b[3];          ///< endpoints, snapped; the clipped part's after clipToBox
  double t0 = 0.0, t1 = 1.0;  ///< the part walked, as parameters of the original segment
  bool inside = true;         ///< the whole segment lies in the closed box
};

/// The endpoints in grid units, each coordinate within kSnap of a cell face snapped onto it.
inline GridSegment toGridUnits(const VoxelGrid& grid, const Eigen::Vector3d& p,
                               const Eigen::Vector3d& q) {
  GridSegment s;
  s.n[0] = grid.nx();
  s.n[1] = grid.ny();
  s.n[2] = grid.nz();
  const double inv_r = 1.0 / grid.resolution();
  const Eigen::Vector3d& o = grid.origin();
  for (int ax = 0; ax < 3; ++ax) {
    s.a[ax] = snapCoord((p[ax] - o[ax]) * inv_r);
    s.b[ax] = snapCoord((q[ax] - o[ax]) * inv_r);
  }
  for (int ax = 0; ax < 3; ++ax) {
    const double lo = std::min(s.a[ax], s.b[ax]), hi = std::max(s.a[ax], s.b[ax]);
    if (lo < 0.0 || hi > double(s.n[ax])) s.inside = false;
  }
  return s;
}

/// Cuts a segment that leaves the box to its part inside (Liang-Barsky), the new endpoints
/// snapped and clamped onto the box; false when no part of it is inside.
inline bool clipToBox(GridSegment& s) {
  double t0 = 0.0, t1 = 1.0;
  for (int ax = 0; ax < 3; ++ax) {
    const double d = s.b[ax] - s.a[ax];
    if (d == 0.0) {
      if (s.a[ax] < 0.0 || s.a[ax] > double(s.n[ax])) return false;
      continue;
    }
    double ta = (0.0 - s.a[ax]) / d, tb = (double(s.n[ax]) - s.a[ax]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return false;
  double A[3], B[3];
  for (int ax = 0; ax < 3; ++ax) {
    const double d = s.b[ax] - s.a[ax];
    A[ax] = std::clamp(snapCoord(s.a[ax] + t0 * d), 0.0, double(s.n[ax]));
    B[ax] = std::clamp(snapCoord(s.a[ax] + t1 * d), 0.0, double(s.n[ax]));
  }
  for (int ax = 0; ax < 3; ++ax) {
    s.a[ax] = A[ax];
    s.b[ax] = B[ax];
  }
  s.t0 = t0;
  s.t1 = t1;
  return true;
}

}  // namespace detail
}  // namespace skyplan
