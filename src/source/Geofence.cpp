#include "skyplan/source/Geofence.h"

#include "config/Text.h"
#include "skyplan/city/SurfaceModel.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/source/MapGeo.h"

// Boost.Geometry's validity check: its robustness code trips GCC's -Wmaybe-uninitialized at -O3
// (a false positive inside Boost); silenced for this header and its use below only.
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wmaybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

namespace skyplan {

namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;

const std::vector<std::string>& fenceKeys() {
  static const std::vector<std::string> k{"polygon", "frame", "floor", "ceiling", "altitude", "kind"};
  return k;
}
const std::vector<std::string>& airspaceKeys() {
  static const std::vector<std::string> k{"floor", "ceiling", "altitude"};
  return k;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

/// Why a ring (already without its closing point and repeated points) is not a simple polygon
/// of positive area, or "" when it is one.
std::string ringProblem(const std::vector<Eigen::Vector2d>& pts) {
  // All points on one line (the farthest point from the first spans the line).
  const Eigen::Vector2d p0 = pts.front();
  Eigen::Vector2d p1 = p0;
  for (const auto& p : pts)
    if ((p - p0).squaredNorm() > (p1 - p0).squaredNorm()) p1 = p;
  const Eigen::Vector2d d = p1 - p0;
  bool line = true;
  for (const auto& p : pts) {
    const Eigen::Vector2d e = p - p0;
    line = line && std::abs(d.x() * e.y() - d.y() * e.x()) <= 1e-12 * d.squaredNorm();
  }
  if (line) return "the points enclose no area (they lie on one line)";
  BgPolygon poly;
  for (const auto& p : pts) poly.outer().emplace_back(p.x(), p.y());
  bg::correct(poly);  // orientation and closure
  // A symmetric bow-tie has no signed area, so is_valid's first failure is its orientation:
  // ask for crossings first.
  bool crosses = false;
  try {
    crosses = bg::intersects(poly);
  } catch (const bg::exception&) {
    crosses = true;
  }
  if (crosses) return "the ring crosses or touches itself";
  bg::validity_failure_type failure = bg::no_failure;
  if (bg::is_valid(poly, failure)) return "";
  switch (failure) {
    case bg::failure_self_intersections:
      return "the ring crosses or touches itself";
    case bg::failure_spikes:
      return "the ring has a spike (an edge that turns straight back)";
    case bg::failure_wrong_topological_dimension:
    case bg::failure_few_points:
      return "the points enclose no area (they lie on one line)";
    default: {
      std::string message;
      bg::is_valid(poly, message);
      return "not a valid polygon (" + message + ")";
    }
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// The points of a polygon value: "a b, a b, ...", each pair two finite numbers.
std::vector<Eigen::Vector2d> parsePolygon(const ConfigFile& cfg, const ConfigEntry& e,
                                          GeofenceFrame frame) {
  const auto fail = [&](const std::string& m) {
    throw ConfigError(cfg.name(), e.line, "key '" + e.key + "': " + m);
  };
  const std::string pair = frame == GeofenceFrame::Wgs84 ? "'lat lon'" : "'x y'";
  std::vector<Eigen::Vector2d> pts;
  std::string part;
  std::istringstream in(e.value);
  int n = 0;
  while (std::getline(in, part, ',')) {
    ++n;
    std::istringstream words(part);
    std::vector<std::string> tok;
    std::string w;
    while (words >> w) tok.push_back(w);
    if (tok.size() != 2) {
      fail("point " + std::to_string(n) + " ('" + text::trim(part) + "'): expected " + pair +
           " (two numbers; points are separated by commas)");
    }
    double a = 0, b = 0;
    if (!parseFiniteDouble(tok[0], a) || !parseFiniteDouble(tok[1], b))
      fail("point " + std::to_string(n) + " ('" + text::trim(part) + "'): expected two finite numbers");
    if (frame == GeofenceFrame::Wgs84) {
      if (a < -90.0 || a > 90.0)
        fail("point " + std::to_string(n) + ": latitude " + formatNumber(a) +
             " is outside [-90, 90] (points are 'lat lon')");
      if (b < -180.0 || b > 180.0)
        fail("point " + std::to_string(n) + ": longitude " + formatNumber(b) + " is outside [-180, 180]");
    } else if (std::abs(a) > 1e9 || std::abs(b) > 1e9) {
      fail("point " + std::to_string(n) + ": coordinate beyond 10^9 m");
    }
    pts.emplace_back(a, b);
  }
  if (!e.value.empty() && e.value.back() == ',') fail("a trailing ',' with no point after it");
  if (pts.empty()) fail("empty polygon: expected " + pair + " points separated by commas");
  // An explicitly closed ring: drop the closing point. Repeated consecutive points say nothing.
  if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  std::vector<Eigen::Vector2d> ring;
  for (const auto& p : pts)
    if (ring.empty() || ring.back() != p) ring.push_back(p);
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  std::vector<Eigen::Vector2d> distinct = ring;
  std::sort(distinct.begin(), distinct.end(), [](const auto& u, const auto& v) {
    return u.x() < v.x() || (u.x() == v.x() && u.y() < v.y());
  });
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() < 3) {
    fail("a polygon needs at least 3 distinct points, got " + std::to_string(distinct.size()));
  }
  // Validate in a plane: (lon, lat) or (x, y).
  std::vector<Eigen::Vector2d> plane;
  for (const auto& p : ring)
    plane.push_back(frame == GeofenceFrame::Wgs84 ? Eigen::Vector2d(p.y(), p.x()) : p);
  const std::string why = ringProblem(plane);
  if (!why.empty()) fail(why);
  return ring;
}

double parseMetres(const ConfigFile& cfg, const ConfigEntry& e) {
  double v = 0.0;
  if (!parseFiniteDouble(e.value, v))
    throw ConfigError(cfg.name(), e.line, "key '" + e.key + "': expected a finite number of metres, got '" + e.value + "'");
  if (std::abs(v) > 1e6)
    throw ConfigError(cfg.name(), e.line, "key '" + e.key + "': absurd altitude " + formatNumber(v) + " m (beyond 1000 km)");
  return v;
}

AltitudeReference parseAltitude(const ConfigFile& cfg, const ConfigEntry& e) {
  const std::string v = text::lower(e.value);
  if (v == "agl") return AltitudeReference::Agl;
  if (v == "amsl") return AltitudeReference::Amsl;
  throw ConfigError(cfg.name(), e.line, "key '" + e.key + "': expected 'agl' (above the map's ground) or 'amsl' (above mean sea level), got '" + e.value + "'");
}

/// An unknown key of a fence or the airspace: an error (a misspelt ceiling must not be
/// dropped), with the nearest known key.
[[noreturn]] void unknownKey(const ConfigFile& cfg, const ConfigEntry& e, const std::string& section,
                             const std::string& bare, const std::vector<std::string>& keys) {
  const std::string near = nearestName(bare, keys);
  throw ConfigError(cfg.name(), e.line,
                    "unknown key '" + bare + "' in [" + section + "]" +
                        (near.empty() ? "" : "; did you mean '" + near + "'?") + " (its keys are " +
                        joined(keys) + ")");
}

const char* refName(AltitudeReference r) { return r == AltitudeReference::Agl ? "AGL" : "AMSL"; }

}  // namespace

void parseGeofenceConfig(const ConfigFile& cfg, MapConfig& m) {
  std::map<std::string, std::size_t> byName;  // fence name -> index in m.geofences
  for (const ConfigSection& h : cfg.headers()) {
    const std::string& sec = h.name;
    const std::string base = sec.substr(0, sec.find('.'));
    if (base == "geofence") {
      if (sec.size() <= 9) {
        throw ConfigError(cfg.name(), h.line, "section [geofence] needs a name: write [geofence.NAME]");
      }
      const std::string name = sec.substr(9);
      if (name.find('.') != std::string::npos)
        throw ConfigError(cfg.name(), h.line, "geofence name '" + name + "' contains a '.': write [geofence.NAME] with a NAME without dots");
      Geofence f;
      f.name = name;
      f.file = cfg.name();
      f.line = h.line;
      byName[name] = m.geofences.size();
      m.geofences.push_back(f);
      continue;
    }
    if (base == "airspace") {
      if (sec != "airspace")
        throw ConfigError(cfg.name(), h.line, "section [" + sec + "]: the altitude limits are one section, [airspace]");
      m.airspace.file = cfg.name();
      m.airspace.line = h.line;
      continue;
    }
    // A misspelt fence or airspace section would be ignored: an error, not a warning.
    const bool fenceLike = base.rfind("geofence", 0) == 0 || editDistance(base, "geofence") <= 2 ||
                           base.rfind("geofences", 0) == 0;
    const bool airLike = base.rfind("airspace", 0) == 0 || editDistance(base, "airspace") <= 2;
    if (fenceLike || airLike) {
      throw ConfigError(cfg.name(), h.line,
                        "unknown section [" + sec + "]; did you mean " +
                            (fenceLike ? std::string("[geofence.NAME]") : std::string("[airspace]")) +
                            "? (a misspelt geofence or altitude limit would be ignored)");
    }
  }
  // Frames first: the polygon's pairs are read in its fence's frame.
  for (const ConfigEntry& e : cfg.entries()) {
    if (e.key.rfind("geofence.", 0) != 0) continue;
    const std::string rest = e.key.substr(9);
    const auto dot = rest.find('.');
    const std::string name = rest.substr(0, dot);
    const auto it = byName.find(name);
    if (dot == std::string::npos || it == byName.end()) {
      throw ConfigError(cfg.name(), e.line, "key '" + e.key + "' names no [geofence." + name + "] section");
    }
    Geofence& f = m.geofences[it->second];
    const std::string bare = rest.substr(dot + 1);
    if (std::find(fenceKeys().begin(), fenceKeys().end(), bare) == fenceKeys().end())
      unknownKey(cfg, e, "geofence." + name, bare, fenceKeys());
    cfg.markUsed(e.key);
    if (bare == "frame") {
      const std::string v = text::lower(e.value);
      if (v == "wgs84") f.frame = GeofenceFrame::Wgs84;
      else if (v == "map") f.frame = GeofenceFrame::Map;
      else if (v == "source") f.frame = GeofenceFrame::Source;
      else
        throw ConfigError(cfg.name(), e.line, "key '" + e.key + "': expected 'wgs84' (lat lon degrees), 'map' (metres from the map's origin corner) or 'source' (the source's own coordinates), got '" + e.value + "'");
    } else if (bare == "altitude") {
      f.altitude = parseAltitude(cfg, e);
    } else if (bare == "kind") {
      const std::string v = text::lower(e.value);
      if (v != "exclusion")
        throw ConfigError(cfg.name(), e.line, "key '" + e.key + "': only 'exclusion' fences (no-fly zones) are supported, got '" + e.value + "'; bound the flight with [airspace] and exclusion fences");
    } else if (bare == "floor") {
      f.floor = parseMetres(cfg, e);
      f.has_floor = true;
      f.floor_line = e.line;
    } else if (bare == "ceiling") {
      f.ceiling = parseMetres(cfg, e);
      f.has_ceiling = true;
      f.ceiling_line = e.line;
    }
  }
  for (const ConfigEntry& e : cfg.entries()) {
    if (e.key.rfind("geofence.", 0) != 0) continue;
    const std::string rest = e.key.substr(9);
    const auto dot = rest.find('.');
    if (rest.substr(dot + 1) != "polygon") continue;
    Geofence& f = m.geofences[byName.at(rest.substr(0, dot))];
    f.polygon = parsePolygon(cfg, e, f.frame);
    f.polygon_line = e.line;
  }
  for (const Geofence& f : m.geofences) {
    if (f.polygon.empty())
      throw ConfigError(cfg.name(), f.line, "[geofence." + f.name + "] has no polygon: give polygon = lat lon, lat lon, lat lon, ... (or x y pairs with frame = map / source)");
    if (f.has_floor && f.has_ceiling && !(f.floor < f.ceiling))
      throw ConfigError(cfg.name(), f.floor_line, "[geofence." + f.name + "]: floor " + formatNumber(f.floor) + " m is not below its ceiling " + formatNumber(f.ceiling) + " m");
  }
  // [airspace]
  AirspaceLimits& a = m.airspace;
  for (const ConfigEntry& e : cfg.section("airspace")) {
    const std::string bare = e.key.substr(9);
    if (std::find(airspaceKeys().begin(), airspaceKeys().end(), bare) == airspaceKeys().end())
      unknownKey(cfg, e, "airspace", bare, airspaceKeys());
  }
  if (cfg.has("airspace.altitude")) {
    a.altitude = parseAltitude(cfg, *cfg.find("airspace.altitude"));
    cfg.markUsed("airspace.altitude");
  }
  if (cfg.has("airspace.floor")) {
    a.floor = parseMetres(cfg, *cfg.find("airspace.floor"));
    a.has_floor = true;
    a.floor_line = cfg.find("airspace.floor")->line;
    cfg.markUsed("airspace.floor");
  }
  if (cfg.has("airspace.ceiling")) {
    a.ceiling = parseMetres(cfg, *cfg.find("airspace.ceiling"));
    a.has_ceiling = true;
    a.ceiling_line = cfg.find("airspace.ceiling")->line;
    cfg.markUsed("airspace.ceiling");
  }
  if (a.file.empty()) a.file = cfg.name();
  if (a.line > 0 && !a.given())
    throw ConfigError(cfg.name(), a.line, "[airspace] gives neither ceiling nor floor (metres)");
  if (a.has_floor && a.has_ceiling && !(a.floor < a.ceiling))
    throw ConfigError(cfg.name(), a.floor_line, "[airspace]: floor " + formatNumber(a.floor) + " m is not below the ceiling " + formatNumber(a.ceiling) + " m");
}

namespace {

/// The world z of an altitude of a fence or the airspace.
double worldZ(const UrbanMap& map, AltitudeReference ref, double v, const std::string& file, int line,
              const std::string& what) {
  if (ref == AltitudeReference::Agl) return map.georef.ground_z + v;
  if (!map.georef.georeferenced())
    throw ConfigError(file, line, what + ": altitude = amsl needs a georeferenced map, and this map (" + map.description + ") has no CRS; use altitude = agl");
  return v - map.georef.offset.z();
}

std::string range(double a, double b) { return "[" + formatNumber(a) + ", " + formatNumber(b) + "]"; }

/// Cells [lo, hi) of a grid axis (origin o, cell r, n cells) whose interval overlaps (a, b) by
/// more than 1e-9 of a cell.
std::pair<int, int> overlapCells(double a, double b, double o, double r, int n) {
  const double lo = std::isfinite(a) ? std::floor((a - o) / r + 1e-9) : -1.0;
  const double hi = std::isfinite(b) ? std::ceil((b - o) / r - 1e-9) : double(n) + 1.0;
  return {int(std::clamp(lo, 0.0, double(n))), int(std::clamp(hi, 0.0, double(n)))};
}

}  // namespace

void applyGeofences(UrbanMap& map) {
  map.geofences = map.config.geofences;
  map.airspace = map.config.airspace;
  if (map.geofences.empty() && !map.airspace.given()) return;
  VoxelGrid& g = map.grid;
  const double r = g.resolution();
  const Eigen::Vector3d o = g.origin(), top = g.maxCorner();
  std::optional<GeoFrame> frame;
  const auto geoFrame = [&](const Geofence& f) -> const GeoFrame& {
    if (!frame) {
      const std::string what = "[geofence." + f.name + "]";
      if (!map.georef.georeferenced())
        throw ConfigError(f.file, f.line, what + ": a WGS84 fence needs a georeferenced map, and this map (" + map.description + ") has no CRS; give the polygon with frame = map or frame = source");
      try {
        frame = mapGeoFrame(map);
      } catch (const GeoError& e) {
        throw ConfigError(f.file, f.line, what + ": " + e.what());
      }
    }
    return *frame;
  };

  struct Raster {
    std::vector<std::size_t> columns;
    int k0 = 0, k1 = 0;
  };
  std::vector<Raster> rasters(map.geofences.size());
  const ColumnGrid cols{o.x(), o.y(), g.nx(), g.ny(), r};
  int bi0 = g.nx(), bi1 = -1, bj0 = g.ny(), bj1 = -1, bk0 = g.nz(), bk1 = -1;
  for (std::size_t n = 0; n < map.geofences.size(); ++n) {
    Geofence& f = map.geofences[n];
    const std::string what = "[geofence." + f.name + "]";
    f.ring.clear();
    if (f.frame == GeofenceFrame::Wgs84) {
      // Edges are straight in latitude / longitude; in the map's projection they bend (by
      // centimetres over kilometres), so each is densified into pieces of at most one cell.
      const GeoFrame& gf = geoFrame(f);
      const double alt = map.georef.offset.z();
      try {
        const std::size_t m = f.polygon.size();
        for (std::size_t a = 0; a < m; ++a) {
          const Eigen::Vector2d& u = f.polygon[a];
          const Eigen::Vector2d& v = f.polygon[(a + 1) % m];
          const Eigen::Vector3d wu = gf.fromWgs84({u.x(), u.y(), alt});
          const Eigen::Vector3d wv = gf.fromWgs84({v.x(), v.y(), alt});
          const double pieces = std::ceil((wv - wu).head<2>().norm() / r);
          if (!(pieces <= 1e6) || f.ring.size() > 4000000)
            throw ConfigError(f.file, f.polygon_line, what + ": the polygon's edges are too long for the map's resolution (more than 4 million cells of outline)");
          const int steps = std::max(1, int(pieces));
          f.ring.push_back(wu.head<2>());
          for (int s = 1; s < steps; ++s) {
            const Eigen::Vector2d p = u + (v - u) * (double(s) / steps);
            f.ring.push_back(gf.fromWgs84({p.x(), p.y(), alt}).head<2>());
          }
        }
      } catch (const GeoError& e) {
        throw ConfigError(f.file, f.polygon_line, what + ": " + e.what());
      }
    } else {
      const Eigen::Vector2d shift = f.frame == GeofenceFrame::Map ? Eigen::Vector2d(o.head<2>()) : Eigen::Vector2d::Zero();
      for (const auto& p : f.polygon) f.ring.push_back(p + shift);
    }
    f.z_floor = f.has_floor ? worldZ(map, f.altitude, f.floor, f.file, f.floor_line, what)
                            : -std::numeric_limits<double>::infinity();
    f.z_ceiling = f.has_ceiling ? worldZ(map, f.altitude, f.ceiling, f.file, f.ceiling_line, what)
                                : std::numeric_limits<double>::infinity();
    CityPolygon poly;
    poly.rings.emplace_back();
    for (const auto& p : f.ring) poly.rings.back().emplace_back(p.x(), p.y(), 0.0);
    Raster& ras = rasters[n];
    rasterisePolygon(poly, cols, [&](std::size_t c, double, double) { ras.columns.push_back(c); });
    std::sort(ras.columns.begin(), ras.columns.end());
    ras.columns.erase(std::unique(ras.columns.begin(), ras.columns.end()), ras.columns.end());
    std::tie(ras.k0, ras.k1) = overlapCells(f.z_floor, f.z_ceiling, o.z(), r, g.nz());
    Eigen::Vector2d lo = f.ring.front(), hi = f.ring.front();
    for (const auto& p : f.ring) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (ras.columns.empty() || ras.k0 >= ras.k1) {
      throw ConfigError(f.file, f.line,
                        what + " lies entirely outside the map: the fence spans x " + range(lo.x(), hi.x()) +
                            ", y " + range(lo.y(), hi.y()) + ", z " + range(f.z_floor, f.z_ceiling) +
                            " and the map x " + range(o.x(), top.x()) + ", y " + range(o.y(), top.y()) +
                            ", z " + range(o.z(), top.z()) + " (world metres)" +
                            (f.frame == GeofenceFrame::Map ? "; frame = map counts from the map's origin corner" : ""));
    }
    if (lo.x() < o.x() || lo.y() < o.y() || hi.x() > top.x() || hi.y() > top.y())
      map.warnings.push_back(f.file + ":" + std::to_string(f.line) + ": " + what +
                             " extends beyond the map; only its part inside the map is an obstacle");
    f.cells = ras.columns.size() * std::size_t(ras.k1 - ras.k0);
    for (std::size_t c : ras.columns) {
      const int i = int(c % std::size_t(g.nx())), j = int(c / std::size_t(g.nx()));
      bi0 = std::min(bi0, i);
      bi1 = std::max(bi1, i);
      bj0 = std::min(bj0, j);
      bj1 = std::max(bj1, j);
    }
    bk0 = std::min(bk0, ras.k0);
    bk1 = std::max(bk1, ras.k1 - 1);
  }

  // Fence cells and their buffer: in a box around them (padded by the buffer), so that the
  // source's own buffer (a city model's is made from buildings only, not the terrain) is kept.
  if (!rasters.empty()) {
    const double width = map.config.buffer;
    const int pad = width > 0.0 ? int(std::ceil(width / r)) + 1 : 0;
    const int i0 = std::max(0, bi0 - pad), i1 = std::min(g.nx() - 1, bi1 + pad);
    const int j0 = std::max(0, bj0 - pad), j1 = std::min(g.ny() - 1, bj1 + pad);
    const int k0 = std::max(0, bk0 - pad), k1 = std::min(g.nz() - 1, bk1 + pad);
    VoxelGrid box(i1 - i0 + 1, j1 - j0 + 1, k1 - k0 + 1, r,
                  o + Eigen::Vector3d(i0 * r, j0 * r, k0 * r), Voxel::Free);
    for (const Raster& ras : rasters)
      for (std::size_t c : ras.columns) {
        const int i = int(c % std::size_t(g.nx())), j = int(c / std::size_t(g.nx()));
        for (int k = ras.k0; k < ras.k1; ++k) box.set(i - i0, j - j0, k - k0, Voxel::Obstacle);
      }
    if (width > 0.0) applySafetyBuffer(box, width);
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const Voxel b = box.at(i - i0, j - j0, k - k0);
          if (b == Voxel::Obstacle || (b == Voxel::Buffer && g.at(i, j, k) == Voxel::Free)) g.set(i, j, k, b);
        }
  }

  // The airspace band, last and without a buffer: the layers a cell of which reaches outside.
  AirspaceLimits& a = map.airspace;
  if (a.given()) {
    a.z_floor = a.has_floor ? worldZ(map, a.altitude, a.floor, a.file, a.floor_line, "[airspace]")
                            : -std::numeric_limits<double>::infinity();
    a.z_ceiling = a.has_ceiling ? worldZ(map, a.altitude, a.ceiling, a.file, a.ceiling_line, "[airspace]")
                                : std::numeric_limits<double>::infinity();
    const double lo = std::isfinite(a.z_floor) ? std::ceil((a.z_floor - o.z()) / r - 1e-9) : 0.0;
    const double hi = std::isfinite(a.z_ceiling) ? std::floor((a.z_ceiling - o.z()) / r + 1e-9) : double(g.nz());
    const int kLo = int(std::clamp(lo, 0.0, double(g.nz())));
    const int kHi = int(std::clamp(hi, 0.0, double(g.nz())));
    if (kLo >= kHi) {
      throw ConfigError(a.file, a.line,
                        "[airspace]: the band z " + range(a.z_floor, a.z_ceiling) +
                            " (world metres) leaves no layer of the map free: its cells span z " +
                            range(o.z(), top.z()) + " in layers of " + formatNumber(r) + " m" +
                            (a.altitude == AltitudeReference::Agl ? " (the ground is at z " + formatNumber(map.georef.ground_z) + ")" : ""));
    }
    const std::size_t layer = std::size_t(g.nx()) * std::size_t(g.ny());
    std::uint8_t* cells = g.data();
    for (int k = 0; k < g.nz(); ++k) {
      if (k >= kLo && k < kHi) continue;
      std::fill_n(cells + std::size_t(k) * layer, layer, static_cast<std::uint8_t>(Voxel::Obstacle));
      a.cells += layer;
    }
  }
  const std::string s = geofenceSummary(map);
  if (!s.empty()) map.description += (map.description.empty() ? "" : "; ") + s;
}

std::string geofenceSummary(const UrbanMap& map) {
  std::string out;
  const auto z = [](double v) { return formatNumber(v); };
  for (const Geofence& f : map.geofences) {
    const bool lo = std::isfinite(f.z_floor), hi = std::isfinite(f.z_ceiling);
    out += (out.empty() ? "" : "; ") + std::string("geofence ") + f.name + ": " + std::to_string(f.cells) +
           " cells (" + (lo && hi ? "z " + z(f.z_floor) + " to " + z(f.z_ceiling)
                         : lo     ? "z " + z(f.z_floor) + " up"
                         : hi     ? "up to z " + z(f.z_ceiling)
                                  : "all heights") + ")";
  }
  const AirspaceLimits& a = map.airspace;
  if (a.given()) {
    out += (out.empty() ? "" : "; ") + std::string("airspace:");
    if (a.has_floor) out += " floor " + z(a.floor) + " m " + refName(a.altitude) + " (z " + z(a.z_floor) + ")";
    if (a.has_ceiling) out += std::string(a.has_floor ? "," : "") + " ceiling " + z(a.ceiling) + " m " + refName(a.altitude) + " (z " + z(a.z_ceiling) + ")";
    out += ", " + std::to_string(a.cells) + " cells outside";
  }
  return out;
}

}  // namespace skyplan
