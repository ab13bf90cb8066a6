#pragma once
/// \file MapMission.h
/// A planned route as a mission for the exports (skyplan/io/MissionExport.h): its waypoints in the
/// map frame and, on a map with a CRS, in WGS84 with altitudes above the vertical datum and the
/// map's ground; the trajectory's leg speeds and samples when one was made; the map's geofences as
/// exclusion polygons in latitude / longitude.

#include "skyplan/io/MissionExport.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/trajectory/Trajectory.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace skyplan {

/// The mission of `waypoints` (world metres, at least one) on `map`. `trajectory` may be null (no
/// leg speeds, no samples). Throws GeoError when the map's CRS cannot place a point.
Mission missionOf(const UrbanMap& map, const std::vector<Eigen::Vector3d>& waypoints,
                  const Trajectory* trajectory, MissionAltitude altitude = MissionAltitude::Home,
                  const std::string& name = "skyplan route");

}  // namespace skyplan
