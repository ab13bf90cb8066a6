// The map layer's part of UrbanMap.h: the [problem] and [vehicle] sections and the figures of a
// built grid. Reading [map] and building the map it names is the source layer's
// (src/source/MapSourceConfig.cpp, src/source/MapSource.cpp), which knows every source kind.
#include "skyplan/map/UrbanMap.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <tuple>

namespace skyplan {

namespace {

std::string lowerStr(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

}  // namespace

VehicleConfig parseVehicleConfig(const ConfigFile& cfg) {
  VehicleConfig v;
  v.uav_radius = cfg.getDoubleOr("vehicle.uav_radius", v.uav_radius);
  if (v.uav_radius < 0.0)
    cfg.fail("vehicle.uav_radius", "must be a finite number of metres >= 0, got " +
                                       cfg.getString("vehicle.uav_radius"));
  for (auto [key, field, unit] : {std::tuple<const char*, double*, const char*>{
                                      "vehicle.max_speed", &v.max_speed, "m/s"},
                                  {"vehicle.max_accel", &v.max_accel, "m/s^2"},
                                  {"vehicle.max_climb", &v.max_climb, "m/s"},
                                  {"vehicle.max_descent", &v.max_descent, "m/s"}}) {
    *field = cfg.getDoubleOr(key, *field);
    if (!(*field > 0.0))
      cfg.fail(key, std::string("must be a finite number > 0 (") + unit + "), got " +
                        cfg.getString(key));
  }
  return v;
}

ProblemConfig parseProblemConfig(const ConfigFile& cfg) {
  ProblemConfig p;
  p.name = cfg.getStringOr("problem.name", p.name);
  auto point = [&](const std::string& what, bool& has, Eigen::Vector3d& out) {
    const char* axes[] = {"x", "y", "z"};
    int n = 0;
    for (int a = 0; a < 3; ++a) n += cfg.has("problem." + what + "." + axes[a]) ? 1 : 0;
    if (n == 0) return;
    for (int a = 0; a < 3; ++a) {
      const std::string key = "problem." + what + "." + axes[a];
      if (!cfg.has(key)) {
        const std::string other = "problem." + what + "." + axes[a == 0 ? 1 : 0];
        cfg.fail(cfg.has(other) ? other : "problem." + what + ".z",
                 "incomplete " + what + ": " + key + " is missing (give x, y and z)");
      }
      out[a] = cfg.getDouble(key);
    }
    has = true;
  };
  // The WGS84 form (lat, lon, alt): all three or none, and never with the x/y/z form.
  auto geoPoint = [&](const std::string& what, bool& has, ProblemGeoPoint& out) {
    const char* keys[] = {"lat", "lon", "alt"};
    std::string first;
    for (const char* k : keys)
      if (first.empty() && cfg.has("problem." + what + "." + k)) first = "problem." + what + "." + k;
    if (first.empty()) return;
    if (has)
      cfg.fail(first, "mixed forms: " + what + " is given both as x/y/z and as lat/lon/alt "
                      "(keep one)");
    for (const char* k : keys) {
      const std::string key = "problem." + what + "." + k;
      if (!cfg.has(key))
        cfg.fail(first, "incomplete " + what + ": " + key + " is missing (give lat, lon and alt)");
    }
    out.lat = cfg.getDouble("problem." + what + ".lat");
    out.lon = cfg.getDouble("problem." + what + ".lon");
    out.alt = cfg.getDouble("problem." + what + ".alt");
    if (!(std::abs(out.lat) <= 90.0))
      cfg.fail("problem." + what + ".lat", "a latitude must be in [-90, 90] degrees");
    if (!(std::abs(out.lon) <= 180.0))
      cfg.fail("problem." + what + ".lon", "a longitude must be in [-180, 180] degrees");
    if (!(std::abs(out.alt) <= 1e5))
      cfg.fail("problem." + what + ".alt", "absurd altitude (more than 100 km)");
    const ConfigEntry* e = cfg.find(first);
    out.file = cfg.name();
    out.line = e ? e->line : 0;
    out.given = true;
    has = true;
  };
  point("start", p.has_start, p.start);
  point("goal", p.has_goal, p.goal);
  geoPoint("start", p.has_start, p.start_geo);
  geoPoint("goal", p.has_goal, p.goal_geo);
  if (cfg.has("problem.altitude")) {
    p.altitude = lowerStr(cfg.getString("problem.altitude"));
    if (p.altitude != "agl" && p.altitude != "amsl")
      cfg.fail("problem.altitude", "expected 'agl' (above the map's ground) or 'amsl' (above the "
                                   "map's vertical datum), got '" + p.altitude + "'");
  }
  if (cfg.has("problem.objective")) {
    p.objective = lowerStr(cfg.getString("problem.objective"));
    if (p.objective != "flight_cost" && p.objective != "length")
      cfg.fail("problem.objective", "expected 'flight_cost' or 'length', got '" + p.objective + "'");
  }
  if (cfg.has("problem.frame")) {
    p.frame = lowerStr(cfg.getString("problem.frame"));
    if (p.frame != "source" && p.frame != "map")
      cfg.fail("problem.frame", "expected 'source' or 'map', got '" + p.frame + "'");
  }
  return p;
}

double footprintDensity(const VoxelGrid& grid) {
  if (grid.empty()) return 0.0;
  std::vector<std::uint8_t> col(std::size_t(grid.nx()) * std::size_t(grid.ny()), 0);
  const std::uint8_t* c = grid.data();
  const std::size_t slice = col.size();
  for (int k = 0; k < grid.nz(); ++k)
    for (std::size_t i = 0; i < slice; ++i)
      if (c[std::size_t(k) * slice + i] == static_cast<std::uint8_t>(Voxel::Obstacle)) col[i] = 1;
  std::size_t n = 0;
  for (auto v : col) n += v;
  return double(n) / double(slice);
}

Eigen::Vector3d resolveProblemPoint(const ProblemConfig& problem, const UrbanMap& map,
                                    const Eigen::Vector3d& point) {
  if (problem.frame == "map") return map.grid.origin() + point;
  return point;
}

}  // namespace skyplan
