#pragma once
/// \file MapGeo.h
/// A map's georeference as a transform: the GeoFrame of an UrbanMap (its MapGeoreference), and the
/// WGS84 view of world points that every output carrying waypoints uses.

#include "skyplan/geo/GeoFrame.h"
#include "skyplan/io/QueryFile.h"
#include "skyplan/map/UrbanMap.h"

#include <Eigen/Core>

#include <optional>
#include <string>

namespace skyplan {

/// The map's GeoFrame, or std::nullopt when the map has no CRS. Throws GeoError when the CRS is
/// not usable (the message names where the CRS came from, MapGeoreference::origin).
std::optional<GeoFrame> mapGeoFrame(const UrbanMap& map);

/// A world point on the Earth: latitude, longitude, altitude in the map's vertical datum (AMSL)
/// and above the map's ground (AGL).
struct GeoWaypoint {
  double lat = 0.0, lon = 0.0;
  double alt_amsl = 0.0;
  double alt_agl = 0.0;
};

/// The WGS84 view of a world point in a map's frame (frame from mapGeoFrame(map)).
GeoWaypoint toGeoWaypoint(const GeoFrame& frame, const MapGeoreference& georef,
                          const Eigen::Vector3d& world);

/// The world point of a problem's start / goal on a map: the x/y/z form through
/// resolveProblemPoint (problem.frame), the WGS84 form (ProblemGeoPoint) through the map's
/// GeoFrame, its altitude over the map's ground (problem.altitude = agl: z = ground_z + alt) or
/// in its vertical datum (amsl: z = alt - offset.z). Throws ConfigError naming the file and line
/// where the WGS84 point was given when the map has no CRS, or when PROJ cannot place it.
Eigen::Vector3d resolveProblemStart(const ProblemConfig& problem, const UrbanMap& map);
Eigen::Vector3d resolveProblemGoal(const ProblemConfig& problem, const UrbanMap& map);

/// The world point of a WGS84 position on a map (`altitude`: "agl" or "amsl", as
/// ProblemConfig::altitude). Throws GeoError (no CRS: the message says so).
Eigen::Vector3d worldOfGeo(const UrbanMap& map, double lat, double lon, double alt,
                           const std::string& altitude);
/// worldOfGeo with the map's frame already made (mapGeoFrame): making one costs PROJ a database
/// look-up, so loops over many points make it once.
Eigen::Vector3d worldOfGeo(const GeoFrame& frame, const MapGeoreference& georef, double lat,
                           double lon, double alt, const std::string& altitude);

/// A query's start or goal (skyplan/io/QueryFile.h) as a world point: the x/y/z form in the
/// problem frame (resolveProblemPoint), the WGS84 form through `frame` (mapGeoFrame(map), made once
/// for a whole file) with `altitude` "agl" or "amsl" (worldOfGeo). Returns "" and sets `out`, or
/// says why the point cannot be placed (no CRS, PROJ's refusal), for the query's error line.
std::string resolveQueryPoint(const QueryPoint& point, const ProblemConfig& problem,
                              const UrbanMap& map, const std::optional<GeoFrame>& frame,
                              const std::string& altitude, Eigen::Vector3d& out);

}  // namespace skyplan
