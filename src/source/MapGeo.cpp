#include "skyplan/source/MapGeo.h"

namespace skyplan {

std::optional<GeoFrame> mapGeoFrame(const UrbanMap& map) {
  const MapGeoreference& g = map.georef;
  if (!g.georeferenced()) return std::nullopt;
  try {
    return GeoFrame(g.crs, g.offset);
  } catch (const GeoError& e) {
    throw GeoError((g.origin.empty() ? std::string("the map's CRS") : g.origin) + ": " + e.what());
  }
}

GeoWaypoint toGeoWaypoint(const GeoFrame& frame, const MapGeoreference& georef,
                          const Eigen::Vector3d& world) {
  const GeoPoint p = frame.toWgs84(world);
  return GeoWaypoint{p.lat, p.lon, p.alt, world.z() - georef.ground_z};
}

Eigen::Vector3d worldOfGeo(const UrbanMap& map, double lat, double lon, double alt,
                           const std::string& altitude) {
  const std::optional<GeoFrame> frame = mapGeoFrame(map);
  if (!frame)
    throw GeoError("the map" + (map.description.empty() ? std::string() : " (" + map.description + ")") +
                   " has no coordinate reference system, so a WGS84 position cannot be placed "
                   "on it (give [map] crs, or the point in the map frame)");
  return worldOfGeo(*frame, map.georef, lat, lon, alt, altitude);
}

Eigen::Vector3d worldOfGeo(const GeoFrame& frame, const MapGeoreference& g, double lat,
                           double lon, double alt, const std::string& altitude) {
  // AGL: over the map's ground, whose altitude in the vertical datum is ground_z + offset.z.
  const double amsl = altitude == "amsl" ? alt : g.ground_z + g.offset.z() + alt;
  return frame.fromWgs84(GeoPoint{lat, lon, amsl});
}

namespace {

Eigen::Vector3d resolveEnd(const ProblemConfig& problem, const UrbanMap& map,
                           const ProblemGeoPoint& geo, const Eigen::Vector3d& point,
                           const char* what) {
  if (!geo.given) return resolveProblemPoint(problem, map, point);
  try {
    return worldOfGeo(map, geo.lat, geo.lon, geo.alt, problem.altitude);
  } catch (const GeoError& e) {
    throw ConfigError(geo.file, geo.line, std::string(what) + " in WGS84: " + e.what());
  }
}

}  // namespace

Eigen::Vector3d resolveProblemStart(const ProblemConfig& problem, const UrbanMap& map) {
  return resolveEnd(problem, map, problem.start_geo, problem.start, "start");
}

Eigen::Vector3d resolveProblemGoal(const ProblemConfig& problem, const UrbanMap& map) {
  return resolveEnd(problem, map, problem.goal_geo, problem.goal, "goal");
}

std::string resolveQueryPoint(const QueryPoint& point, const ProblemConfig& problem,
                              const UrbanMap& map, const std::optional<GeoFrame>& frame,
                              const std::string& altitude, Eigen::Vector3d& out) {
  if (!point.geo) {
    out = resolveProblemPoint(problem, map, point.xyz);
    return "";
  }
  if (!frame)
    return "a WGS84 point needs a map with a CRS (set [map] crs, see docs/formats.md); this map "
           "has none";
  try {
    out = worldOfGeo(*frame, map.georef, point.lat, point.lon, point.alt, altitude);
  } catch (const GeoError& e) {
    return e.what();
  }
  return "";
}

}  // namespace skyplan
