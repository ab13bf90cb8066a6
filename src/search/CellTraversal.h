#pragma once
// Traversal: the cells a grid-unit segment passes, in order, as pieces between face crossings
// and the edge/corner events between them (private to the search area; the second stage of the
// voxel walk in SegmentWalk.h). A 3D DDA (Amanatides & Woo 1987) with closed-cube contact:
// crossings of different axes closer than kSnap are merged into one edge/corner event, which only
// ever adds touched cells.

#include "search/SegmentClip.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skyplan {
namespace detail {

/// Walks s.a -> s.b and calls, in order:
///  - v.point(u): the start point u (grid units);
///  - v.piece(cur, face, any_face, t, t_end): the piece [t, t_end] of the local parameter lies in
///    cell `cur`; face[ax] says it lies in the face between cur and cur - 1 along ax (any_face:
///    on some axis);
///  - v.event(lo, hi): an edge or corner at a crossing, touching every cell of the box lo..hi;
///  - v.point(b) once the last piece is walked (its answer is ignored).
/// Each call answers false to stop the walk. Returns true when every piece was walked.
template <class Visitor>
inline bool traverseCells(const GridSegment& s, Visitor& v) {
  const double* a = s.a;
  const double* b = s.b;
  if (!v.point(a)) return false;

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

  double t = 0.0;
  for (;;) {
    const double tmin = std::min(t_next[0], std::min(t_next[1], t_next[2]));
    const double t_end = std::min(tmin, 1.0);
    if (!v.piece(cur, face, any_face, t, t_end)) return false;
    if (tmin >= 1.0) break;
    // A crossing event at tmin: every axis within kSnap of its next face crosses now.
    int crossing = 0;
    bool cross[3];
    for (int ax = 0; ax < 3; ++ax) {
      cross[ax] = step[ax] != 0 && (t_next[ax] - tmin) <= kSnap * t_delta[ax];
      if (cross[ax]) ++crossing;
    }
    if (crossing + (face[0] ? 1 : 0) + (face[1] ? 1 : 0) + (face[2] ? 1 : 0) >= 2) {
      // Edge or corner: the event point touches every cell meeting there.
      int lo[3], hi[3];
      for (int ax = 0; ax < 3; ++ax) {
        if (cross[ax]) {
          lo[ax] = std::min(cur[ax], cur[ax] + step[ax]);
          hi[ax] = std::max(cur[ax], cur[ax] + step[ax]);
        } else {
          hi[ax] = cur[ax];
          lo[ax] = face[ax] ? cur[ax] - 1 : cur[ax];
        }
      }
      if (!v.event(lo, hi)) return false;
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
  v.point(b);
  return true;
}

}  // namespace detail
}  // namespace skyplan
