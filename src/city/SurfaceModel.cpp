#include "skyplan/city/SurfaceModel.h"

#include <algorithm>
#include <limits>

namespace skyplan {

namespace {

/// The plane of a polygon: z(x, y) = c - (nx (x - px) + ny (y - py)) / nz, from Newell's normal
/// (robust for nearly planar, non-convex rings).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double zmin = 0.0, zmax = 0.0;
  bool horizontal_enough = false;  ///< false for vertical (wall) or degenerate polygons

  double at(double x, double y) const {
    const double z =
        point.z() - (normal.x() * (x - point.x()) + normal.y() * (y - point.y())) / normal.z();
    return std::clamp(z, zmin, zmax);
  }
};

/// A cell index from a double, clamped to [-1, n] (so that empty ranges stay empty).
int toIndex(double v, int n) {
  return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(n)));
}

Plane planeOf(const CityPolygon& polygon) {
  Plane p;
  const auto& ring = polygon.rings.front();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  p.zmin = std::numeric_limits<double>::infinity();
  p.zmax = -p.zmin;
  for (std::size_t a = 0; a < ring.size(); ++a) {
    const Eigen::Vector3d& u = ring[a];
    const Eigen::Vector3d& v = ring[(a + 1) % ring.size()];
    p.normal += Eigen::Vector3d((u.y() - v.y()) * (u.z() + v.z()), (u.z() - v.z()) * (u.x() + v.x()),
                                (u.x() - v.x()) * (u.y() + v.y()));
    centroid += u;
    p.zmin = std::min(p.zmin, u.z());
    p.zmax = std::max(p.zmax, u.z());
  }
  p.point = centroid / static_cast<double>(ring.size());
  const double len = p.normal.norm();
  // A wall's xy projection has no area: its normal has no z component (up to rounding).
  p.horizontal_enough = len > 0.0 && std::abs(p.normal.z()) > 1e-9 * len;
  return p;
}

}  // namespace

void rasterisePolygon(const CityPolygon& polygon, const ColumnGrid& grid,
                      const std::function<void(std::size_t, double)>& visit) {
  if (polygon.rings.empty() || polygon.rings.front().size() < 3) return;
  const Plane plane = planeOf(polygon);
  if (!plane.horizontal_enough) return;
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  for (const auto& ring : polygon.rings)
    for (const auto& v : ring) {
      ylo = std::min(ylo, v.y());
      yhi = std::max(yhi, v.y());
    }
  const double r = grid.resolution;
  // Rows whose centre y0 + (j + 0.5) r lies in [ylo, yhi] (clamped as doubles first: a far
  // away polygon must not overflow an int).
  const int j0 = toIndex(std::ceil((ylo - grid.y0) / r - 0.5), grid.ny);
  const int j1 = toIndex(std::floor((yhi - grid.y0) / r - 0.5), grid.ny);
  std::vector<double> xs;
  for (int j = std::max(j0, 0); j <= std::min(j1, grid.ny - 1); ++j) {
    const double yc = grid.y0 + (j + 0.5) * r;
    xs.clear();
    for (const auto& ring : polygon.rings) {
      for (std::size_t a = 0; a < ring.size(); ++a) {
        const Eigen::Vector3d& u = ring[a];
        const Eigen::Vector3d& v = ring[(a + 1) % ring.size()];
        // Half-open rule: a vertex exactly on the scanline counts for one edge only.
        if ((u.y() <= yc) != (v.y() <= yc))
          xs.push_back(u.x() + (yc - u.y()) * (v.x() - u.x()) / (v.y() - u.y()));
      }
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t s = 0; s + 1 < xs.size(); s += 2) {
      // Columns whose centre x0 + (i + 0.5) r lies in [xs[s], xs[s+1]).
      const int i0 = toIndex(std::ceil((xs[s] - grid.x0) / r - 0.5), grid.nx);
      const int i1 = toIndex(std::ceil((xs[s + 1] - grid.x0) / r - 0.5) - 1.0, grid.nx);
      for (int i = std::max(i0, 0); i <= std::min(i1, grid.nx - 1); ++i)
        visit(grid.index(i, j), plane.at(grid.x0 + (i + 0.5) * r, yc));
    }
  }
}

SurfaceModel rasteriseCityModel(const CityModel& model, const ColumnGrid& grid) {
  SurfaceModel sm;
  sm.grid = grid;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  sm.top.assign(grid.size(), nan);
  sm.base.assign(grid.size(), nan);
  sm.ground.assign(grid.size(), nan);
  sm.footprint_cells.assign(model.buildings.size(), 0);
  // stamp[c] = 1 + the last building that covered column c, to count each footprint cell once.
  std::vector<std::uint32_t> stamp(grid.size(), 0);
  for (std::size_t b = 0; b < model.buildings.size(); ++b) {
    const auto id = static_cast<std::uint32_t>(b + 1);
    std::size_t& cells = sm.footprint_cells[b];
    for (const auto& poly : model.buildings[b].polygons) {
      rasterisePolygon(poly, grid, [&](std::size_t c, double z) {
        const float zf = static_cast<float>(z);
        if (std::isnan(sm.top[c])) {
          sm.top[c] = sm.base[c] = zf;
          ++sm.covered_columns;
        } else {
          sm.top[c] = std::max(sm.top[c], zf);
          sm.base[c] = std::min(sm.base[c], zf);
        }
        if (stamp[c] != id) {
          stamp[c] = id;
          ++cells;
        }
      });
    }
  }
  for (const auto& poly : model.terrain)
    rasterisePolygon(poly, grid, [&](std::size_t c, double z) {
      const float zf = static_cast<float>(z);
      sm.ground[c] = std::isnan(sm.ground[c]) ? zf : std::max(sm.ground[c], zf);
    });
  return sm;
}

}  // namespace skyplan
