#include "skyplan/city/SurfaceModel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace skyplan {

namespace {

/// Slack, in cells, added on every side of every comparison that decides whether geometry
/// touches a column: rounding in (x - x0) / r may then add a column, never drop one.
constexpr double kSlack = 1e-9;

/// The polygon's plane z(x, y) = d - (nx x + ny y) / nz (Newell's normal, robust for nearly
/// planar and non-convex rings), the z range of its outer ring, and how far any vertex of any
/// ring lies from the plane in z (added to every height bound so that nearly planar rings stay
/// conservative).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double zmin = 0.0, zmax = 0.0;
  double deviation = 0.0;
  bool usable = false;  ///< false for vertical (wall) or degenerate polygons: use [zmin, zmax]

  double at(double x, double y) const {
    return point.z() - (normal.x() * (x - point.x()) + normal.y() * (y - point.y())) / normal.z();
  }
};

Plane planeOf(const CityPolygon& polygon) {
  Plane p;
  p.zmin = std::numeric_limits<double>::infinity();
  p.zmax = -p.zmin;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  const auto& outer = polygon.rings.front();
  for (std::size_t a = 0; a < outer.size(); ++a) {
    const Eigen::Vector3d& u = outer[a];
    const Eigen::Vector3d& v = outer[(a + 1) % outer.size()];
    p.normal += Eigen::Vector3d((u.y() - v.y()) * (u.z() + v.z()), (u.z() - v.z()) * (u.x() + v.x()),
                                (u.x() - v.x()) * (u.y() + v.y()));
  }
  for (const auto& ring : polygon.rings)
    for (const auto& u : ring) {
      centroid += u;
      ++n;
      p.zmin = std::min(p.zmin, u.z());
      p.zmax = std::max(p.zmax, u.z());
    }
  p.point = centroid / static_cast<double>(n);
  const double len = p.normal.norm();
  // A wall's xy projection has no area: its normal has no z component (up to rounding). Such
  // planes, and steep ones whose z would be ill-conditioned, take the ring's whole z range.
  p.usable = len > 0.0 && std::isfinite(len) && std::abs(p.normal.z()) > 1e-6 * len;
  if (p.usable) {
    for (const auto& ring : polygon.rings)
      for (const auto& u : ring) p.deviation = std::max(p.deviation, std::abs(u.z() - p.at(u.x(), u.y())));
    if (!std::isfinite(p.deviation)) p.usable = false;
  }
  return p;
}

/// Closed column range [lo, hi] of the cells along one axis whose closed interval
/// [o + i r, o + (i + 1) r] meets [a, b]; empty (lo > hi) when none of the n cells does.
struct Range {
  int lo = 0, hi = -1;
};

Range cellsMeeting(double a, double b, double origin, double r, int n) {
  const double u = (a - origin) / r, v = (b - origin) / r;
  // Clamp as doubles first: far-away geometry must not overflow an int.
  const double lo = std::max(0.0, std::ceil(std::min(u - 1.0 - kSlack, double(n))));
  const double hi = std::min(double(n) - 1.0, std::floor(std::max(v + kSlack, -1.0)));
  Range rg;
  if (!(lo <= hi)) return rg;  // also false for NaN
  rg.lo = static_cast<int>(lo);
  rg.hi = static_cast<int>(hi);
  return rg;
}

/// Height bounds of the polygon over one closed column square: the plane's extremes at the
/// square's corners (a linear function peaks at a corner), kept within the ring's z range and
/// widened by the rings' deviation from the plane; walls and degenerate polygons: their z range.
void heightOver(const Plane& p, double x0, double y0, double x1, double y1, double& lo, double& hi) {
  if (!p.usable) {
    lo = p.zmin;
    hi = p.zmax;
    return;
  }
  const std::array<double, 4> z = {p.at(x0, y0), p.at(x1, y0), p.at(x0, y1), p.at(x1, y1)};
  const auto [mn, mx] = std::minmax_element(z.begin(), z.end());
  lo = std::clamp(*mn - p.deviation, p.zmin, p.zmax);
  hi = std::clamp(*mx + p.deviation, p.zmin, p.zmax);
  if (std::isnan(lo) || std::isnan(hi)) {
    lo = p.zmin;
    hi = p.zmax;
  }
}

/// One crossing of a scanline by a ring edge: where, which ring, and its direction (+1 when the
/// edge goes up in y), for the even-odd and the non-zero winding readings.
struct Crossing {
  double x;
  int ring;
  int dir;
};

}  // namespace

void rasterisePolygon(const CityPolygon& polygon, const ColumnGrid& grid,
                      const std::function<void(std::size_t, double, double)>& visit) {
  if (polygon.rings.empty() || polygon.rings.front().empty()) return;
  for (const auto& ring : polygon.rings)
    for (const auto& v : ring)
      if (!v.allFinite()) return;  // the readers refuse such vertices; never guess here
  const Plane plane = planeOf(polygon);
  const double r = grid.resolution;
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const auto& ring : polygon.rings)
    for (const auto& v : ring) {
      xlo = std::min(xlo, v.x());
      xhi = std::max(xhi, v.x());
      ylo = std::min(ylo, v.y());
      yhi = std::max(yhi, v.y());
    }
  const Range rows = cellsMeeting(ylo, yhi, grid.y0, r, grid.ny);
  const Range cols = cellsMeeting(xlo, xhi, grid.x0, r, grid.nx);
  if (rows.lo > rows.hi || cols.lo > cols.hi) return;

  // Columns touched in each row of the polygon's box, as a bitmap over that box: the boundary
  // (every ring edge, a closed segment) marks every column whose closed square it meets; the
  // interior marks the columns whose centre lies inside. A closed square that no edge meets
  // lies wholly inside or wholly outside the polygon, so these two sets are exactly the columns
  // whose closed square meets the closed polygon.
  const int w = cols.hi - cols.lo + 1;
  const int h = rows.hi - rows.lo + 1;
  std::vector<std::uint8_t> mark(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  auto markRun = [&](int j, double xa, double xb) {
    const Range rc = cellsMeeting(xa, xb, grid.x0, r, grid.nx);
    const int a = std::max(rc.lo, cols.lo), b = std::min(rc.hi, cols.hi);
    std::uint8_t* row = mark.data() + static_cast<std::size_t>(j - rows.lo) * static_cast<std::size_t>(w);
    for (int i = a; i <= b; ++i) row[i - cols.lo] = 1;
  };

  // 1. Boundary: per edge, per row slab [y0 + j r, y0 + (j + 1) r] it meets, the x interval
  // of the edge inside the slab.
  for (const auto& ring : polygon.rings) {
    const std::size_t n = ring.size();
    for (std::size_t a = 0; a < n; ++a) {
      const Eigen::Vector3d& u = ring[a];
      const Eigen::Vector3d& v = ring[(a + 1) % n];
      const Range er = cellsMeeting(std::min(u.y(), v.y()), std::max(u.y(), v.y()), grid.y0, r, grid.ny);
      const double dy = v.y() - u.y();
      for (int j = std::max(er.lo, rows.lo); j <= std::min(er.hi, rows.hi); ++j) {
        double xa = std::min(u.x(), v.x()), xb = std::max(u.x(), v.x());
        if (dy != 0.0) {
          // Parameters where the edge enters and leaves the slab, widened by the slack.
          const double s0 = grid.y0 + (j - kSlack) * r, s1 = grid.y0 + (j + 1 + kSlack) * r;
          double t0 = (s0 - u.y()) / dy, t1 = (s1 - u.y()) / dy;
          if (t0 > t1) std::swap(t0, t1);
          t0 = std::max(t0, 0.0);
          t1 = std::min(t1, 1.0);
          if (t0 > t1) continue;
          const double p0 = u.x() + t0 * (v.x() - u.x()), p1 = u.x() + t1 * (v.x() - u.x());
          xa = std::max(xa, std::min(p0, p1));
          xb = std::min(xb, std::max(p0, p1));
        }
        markRun(j, xa, xb);
      }
    }
  }

  // 2. Interior: per row, the scanline through the column centres. A point is inside when the
  // even-odd reading of all rings says so, or the non-zero winding of the outer ring does while
  // no hole winds around it: for valid polygons both are "outer minus holes"; for
  // self-intersecting (bow-tie) or looped rings their union keeps every region either encloses.
  std::vector<Crossing> xs;
  std::vector<int> hole_winding(polygon.rings.size(), 0);
  for (int j = rows.lo; j <= rows.hi; ++j) {
    const double yc = grid.y0 + (j + 0.5) * r;
    xs.clear();
    for (std::size_t q = 0; q < polygon.rings.size(); ++q) {
      const auto& ring = polygon.rings[q];
      const std::size_t n = ring.size();
      for (std::size_t a = 0; a < n; ++a) {
        const Eigen::Vector3d& u = ring[a];
        const Eigen::Vector3d& v = ring[(a + 1) % n];
        // Half-open rule: a vertex exactly on the scanline counts for one edge only.
        if ((u.y() <= yc) != (v.y() <= yc))
          xs.push_back({u.x() + (yc - u.y()) * (v.x() - u.x()) / (v.y() - u.y()), static_cast<int>(q),
                        v.y() > u.y() ? 1 : -1});
      }
    }
    if (xs.size() < 2) continue;
    std::sort(xs.begin(), xs.end(), [](const Crossing& a, const Crossing& b) { return a.x < b.x; });
    std::fill(hole_winding.begin(), hole_winding.end(), 0);
    int parity = 0, outer = 0, holes_around = 0;
    for (std::size_t s = 0; s + 1 < xs.size(); ++s) {
      const Crossing& c = xs[s];
      parity ^= 1;
      if (c.ring == 0) {
        outer += c.dir;
      } else {
        int& hw = hole_winding[static_cast<std::size_t>(c.ring)];
        const bool was = hw != 0;
        hw += c.dir;
        holes_around += (hw != 0) - (was ? 1 : 0);
      }
      const bool inside = parity == 1 || (outer != 0 && holes_around == 0);
      if (!inside || !(xs[s + 1].x > c.x)) continue;
      // Columns whose centre x0 + (i + 0.5) r lies in [c.x, next.x].
      const double ca = std::ceil((c.x - grid.x0) / r - 0.5 - kSlack);
      const double cb = std::floor((xs[s + 1].x - grid.x0) / r - 0.5 + kSlack);
      const int a = static_cast<int>(std::max(ca, double(cols.lo)));
      const int b = static_cast<int>(std::min(cb, double(cols.hi)));
      std::uint8_t* row = mark.data() + static_cast<std::size_t>(j - rows.lo) * static_cast<std::size_t>(w);
      for (int i = a; i <= b; ++i) row[i - cols.lo] = 1;
    }
  }

  // 3. Heights of the marked columns.
  for (int j = rows.lo; j <= rows.hi; ++j) {
    const std::uint8_t* row = mark.data() + static_cast<std::size_t>(j - rows.lo) * static_cast<std::size_t>(w);
    const double sy0 = grid.y0 + j * r, sy1 = sy0 + r;
    for (int i = cols.lo; i <= cols.hi; ++i) {
      if (!row[i - cols.lo]) continue;
      const double sx0 = grid.x0 + i * r;
      double lo = 0.0, hi = 0.0;
      heightOver(plane, sx0, sy0, sx0 + r, sy1, lo, hi);
      visit(grid.index(i, j), lo, hi);
    }
  }
}

namespace {

/// The float at or above v (top surfaces) / at or below v (bases): storage must not lower a
/// roof or raise a floor.
float floatUp(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
float floatDown(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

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
      rasterisePolygon(poly, grid, [&](std::size_t c, double zlo, double zhi) {
        const float top = floatUp(zhi), base = floatDown(zlo);
        if (std::isnan(sm.top[c])) {
          sm.top[c] = top;
          sm.base[c] = base;
          ++sm.covered_columns;
        } else {
          sm.top[c] = std::max(sm.top[c], top);
          sm.base[c] = std::min(sm.base[c], base);
        }
        if (stamp[c] != id) {
          stamp[c] = id;
          ++cells;
        }
      });
    }
  }
  for (const auto& poly : model.terrain)
    rasterisePolygon(poly, grid, [&](std::size_t c, double, double zhi) {
      const float zf = floatUp(zhi);
      sm.ground[c] = std::isnan(sm.ground[c]) ? zf : std::max(sm.ground[c], zf);
    });
  return sm;
}

}  // namespace skyplan
