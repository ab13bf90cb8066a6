#pragma once
/// \file MapGeo.h
/// A map's georeference as a transform: the GeoFrame of an UrbanMap (its MapGeoreference), and the
/// WGS84 view of world points that every output carrying waypoints uses.

#include "skyplan/geo/GeoFrame.h"
#include "skyplan/map/UrbanMap.h"

#include <Eigen/Core>

#include <optional>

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

}  // namespace skyplan
