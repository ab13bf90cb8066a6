#pragma once
/// \file MissionExport.h
/// Mission exports that ground stations and GIS tools load (docs/formats.md, "Exports"): a
/// QGroundControl plan (`.plan`), the `QGC WPL 110` text mission (`.waypoints`), GeoJSON, KML and
/// the sampled trajectory as CSV. The input is already converted: each point carries its map
/// coordinates and, when the map has a CRS, its WGS84 latitude/longitude and altitudes. A mission
/// without latitude/longitude exports only the metric format (.csv); the geographic formats are
/// refused with an ExportError saying why.

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace skyplan {

/// A mission that cannot be written in the asked format (unknown extension, a geographic format
/// without latitude/longitude, non-finite or out-of-range values). The message names the file.
/// Failures of the write itself are OutputError (skyplan/config/AtomicFile.h).
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One waypoint of the route.
struct MissionPoint {
  Eigen::Vector3d map = Eigen::Vector3d::Zero();  ///< map frame, metres
  bool has_geo = false;                           ///< lat/lon/alt_* below are set
  double lat = 0.0, lon = 0.0;                    ///< WGS84 degrees
  double alt_amsl = 0.0;  ///< metres above mean sea level (Mission::vertical_datum)
  double alt_agl = 0.0;   ///< metres above the map's ground beneath the point
};

/// One sample of the timed trajectory.
struct MissionSample {
  double t = 0.0;                                      ///< seconds from the start
  Eigen::Vector3d map = Eigen::Vector3d::Zero();       ///< map frame, metres
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< map frame, m/s
  bool has_geo = false;
  double lat = 0.0, lon = 0.0, alt_amsl = 0.0;
};

/// A geofence polygon for the .plan file: vertices as (latitude, longitude), not closed (the
/// last vertex is not a copy of the first).
struct FencePolygon {
  std::vector<std::pair<double, double>> ring;
  bool inclusion = true;  ///< true: stay inside; false: stay out
};

/// The altitude reference of the mission items (.plan / .waypoints frame, KML altitudeMode).
enum class MissionAltitude {
  Amsl,  ///< above mean sea level: MAV_FRAME_GLOBAL (0), KML absolute
  Home,  ///< above the home position (the ground below waypoint 0): MAV_FRAME_GLOBAL_RELATIVE_ALT
         ///< (3); KML relativeToGround with each point's height above the map's ground
};

/// The autopilot family written as the .plan's firmwareType (MAV_AUTOPILOT).
enum class Autopilot { Generic = 0, ArduPilot = 3, Px4 = 12 };

struct Mission {
  std::vector<MissionPoint> waypoints;  ///< at least one; waypoint 0 is the start (home)
  std::vector<double> leg_speeds;       ///< m/s for leg i -> i+1 (size waypoints-1), or empty
  std::vector<MissionSample> samples;   ///< the trajectory, time-ordered; may be empty
  std::vector<FencePolygon> fences;     ///< written to the .plan's geoFence; may be empty
  MissionAltitude altitude = MissionAltitude::Amsl;
  Autopilot autopilot = Autopilot::Generic;
  bool land = true;             ///< end with MAV_CMD_NAV_LAND at the last waypoint
  double default_speed = 5.0;   ///< m/s, the .plan's hoverSpeed/cruiseSpeed without leg speeds
  std::string vertical_datum;   ///< e.g. "EGM96"; written to the KML/GeoJSON metadata
  std::string crs;              ///< the map's CRS, e.g. "EPSG:28992"; metadata only
  std::string name;             ///< the KML document / GeoJSON name
};

enum class ExportFormat { QgcPlan, QgcWpl, GeoJson, Kml, Csv };

/// The format of `path` by its extension, case-insensitive (.plan, .waypoints, .geojson, .kml,
/// .csv); nullopt for any other.
std::optional<ExportFormat> exportFormatOf(const std::string& path);
/// Whether the format needs latitude/longitude (all but Csv).
bool needsGeo(ExportFormat format);
/// The format's extension with its dot, e.g. ".plan".
std::string extensionOf(ExportFormat format);
/// "the known extensions are .plan, .waypoints, .geojson, .kml, .csv"-style list.
std::string knownExportExtensions();
/// Why a mission without latitude/longitude cannot be written in `format` (a geographic one):
/// "the map has no CRS (set [map] crs = EPSG:NNNN and its origin): .plan needs latitude/longitude;
/// the metric formats need none: .csv". Tools use it to refuse such an export before planning.
std::string missingGeoReason(ExportFormat format);

/// The mission as the text of the format. Throws ExportError, its message starting with
/// `what` (the file name, for messages) and a colon.
std::string missionText(const Mission& mission, ExportFormat format, const std::string& what);

/// Writes the mission to `path` in the format of its extension, atomically (an existing file
/// stays as it was on any failure). Throws ExportError for the content, OutputError for the write.
void writeMission(const Mission& mission, const std::string& path);

}  // namespace skyplan
