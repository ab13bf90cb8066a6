#pragma once
// The exact check of a path against geofence prisms (skyplan/map/Geofence.h), on the fences'
// world polygons and z ranges, not through the grid: shared by the geofence tests of the search
// (test/source) and of the OMPL planners (test/ompl).

#include "skyplan/map/Geofence.h"

#include <Eigen/Core>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cmath>
#include <vector>

namespace skyplan {
namespace testutil {

using FencePoint = boost::geometry::model::d2::point_xy<double>;
using FencePolygon = boost::geometry::model::polygon<FencePoint>;

inline FencePolygon fencePolygon(const std::vector<Eigen::Vector2d>& ring) {
  FencePolygon p;
  for (const auto& v : ring) p.outer().emplace_back(v.x(), v.y());
  boost::geometry::correct(p);
  return p;
}

/// True when the segment a-b passes through the fence's prism: its part strictly inside the z
/// interval (z_floor, z_ceiling) meets the closed polygon.
inline bool segmentEntersPrism(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Geofence& f) {
  double t0 = 0.0, t1 = 1.0;
  const double dz = b.z() - a.z();
  const auto clip = [&](double zlim, bool below) {  // keep the t where z < zlim (below) or z > zlim
    if (!std::isfinite(zlim)) return;
    if (dz == 0.0) {
      if (below ? !(a.z() < zlim) : !(a.z() > zlim)) t1 = -1.0;
      return;
    }
    const double t = (zlim - a.z()) / dz;
    if ((dz > 0) == below) t1 = std::min(t1, t);
    else t0 = std::max(t0, t);
  };
  clip(f.z_ceiling, true);
  clip(f.z_floor, false);
  if (t0 >= t1) return false;
  const Eigen::Vector3d p = a + (b - a) * t0, q = a + (b - a) * t1;
  boost::geometry::model::linestring<FencePoint> l;
  l.emplace_back(p.x(), p.y());
  l.emplace_back(q.x(), q.y());
  return boost::geometry::intersects(l, fencePolygon(f.ring));
}

}  // namespace testutil
}  // namespace skyplan
