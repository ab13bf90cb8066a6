#pragma once
/// \file Geofence.h
/// Geofences and altitude limits as plain data (docs/formats.md, "Geofences and altitude
/// limits"): what a config's [geofence.NAME] and [airspace] sections say, and, once a map is
/// built, where that lies in the map's world frame. skyplan/source/Geofence.h parses them and
/// makes them obstacles of the safety map; this header only holds the data, so that the core
/// (UrbanMap) can carry it without knowing PROJ or the config layer's rules.

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace skyplan {

/// The frame of a fence's polygon: WGS84 latitude/longitude (degrees), the map frame (metres
/// from the map's origin corner, like problem.frame = map) or the source frame (the source
/// file's own metric coordinates, the world frame).
enum class GeofenceFrame { Wgs84, Map, Source };

/// What a fence's or the airspace's altitudes are measured from: above the map's ground
/// (MapGeoreference::ground_z) or above mean sea level (the map's vertical datum).
enum class AltitudeReference { Agl, Amsl };

/// One no-fly zone: a vertical prism over a simple polygon, from `floor` up to `ceiling`.
struct Geofence {
  std::string name;  ///< NAME of [geofence.NAME]
  std::string file;  ///< the config file, for messages
  int line = 0;      ///< line of the section header
  int polygon_line = 0, floor_line = 0, ceiling_line = 0;
  GeofenceFrame frame = GeofenceFrame::Wgs84;
  AltitudeReference altitude = AltitudeReference::Agl;
  /// The polygon as written, without a repeated closing point: (lat, lon) for Wgs84, (x, y)
  /// otherwise. At least 3 distinct points, a simple ring.
  std::vector<Eigen::Vector2d> polygon;
  bool has_floor = false, has_ceiling = false;  ///< absent: unbounded below / above
  double floor = 0.0, ceiling = 0.0;            ///< metres, in `altitude`'s reference

  // Filled when the fence is applied to a built map (applyGeofences):
  std::vector<Eigen::Vector2d> ring;  ///< the polygon in world x, y (WGS84 edges densified)
  double z_floor = -std::numeric_limits<double>::infinity();   ///< world z of the floor
  double z_ceiling = std::numeric_limits<double>::infinity();  ///< world z of the ceiling
  std::size_t cells = 0;  ///< grid cells it made obstacle (before the buffer)
};

/// The [airspace] section: a band [floor, ceiling] every route must stay inside.
struct AirspaceLimits {
  std::string file;
  int line = 0;  ///< line of the [airspace] header; 0: no [airspace] section
  int floor_line = 0, ceiling_line = 0;
  AltitudeReference altitude = AltitudeReference::Agl;
  bool has_floor = false, has_ceiling = false;
  double floor = 0.0, ceiling = 0.0;  ///< metres, in `altitude`'s reference
  bool given() const { return has_floor || has_ceiling; }

  // Filled when applied to a built map:
  double z_floor = -std::numeric_limits<double>::infinity();
  double z_ceiling = std::numeric_limits<double>::infinity();
  std::size_t cells = 0;  ///< grid cells outside the band (made obstacle)
};

}  // namespace skyplan
