#pragma once
/// \file UrbanMap.h
/// A built map: the safety voxel grid plus what it was made from (buildings, source, figures),
/// and the [map] / [problem] sections of a config file that describe it.

#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/Geofence.h"
#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace skyplan {

/// Thrown when a map source cannot be read or built (the message names the file).
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a file source's unknown space is treated (OctoMap's "unknown" cells). A UAV must not fly
/// into space nobody has seen, so the default is Obstacle.
enum class UnknownPolicy { Obstacle, Free };

/// One building as an axis-aligned block in world metres: footprint [x0, x1) x [y0, y1), from
/// z = base up to z = top.
struct Building {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double base = 0, top = 0;
};

/// The [map] section (docs/formats.md lists every key and its default).
struct MapConfig {
  std::string source = "generate";  ///< "generate" or a file (.bt .ot .3dmap .map .json .geojson)
  std::string source_path;          ///< source resolved against the config file's folder
  int nx = 100, ny = 100, nz = 20;  ///< cells (generate)
  double resolution = 1.0;          ///< metres per cell
  /// True when the config gave map.resolution: file sources with a native resolution (.bt, .ot,
  /// .3dmap, .map) are resampled to it only then, else they keep the file's own.
  bool resolution_given = false;
  double density = 0.25;            ///< footprint coverage (generate)
  std::uint64_t seed = 1;
  double footprint_min = 3.0, footprint_max = 10.0;  ///< building side range, metres
  double height_min = 4.0, height_max = 20.0;        ///< building height range, metres
  double spacing = 1.0;             ///< free gap kept between buildings, metres (generate)
  double buffer = 1.0;              ///< safety buffer width, metres (0: none)
  UnknownPolicy unknown = UnknownPolicy::Obstacle;
  double mem_limit_mb = 8192.0;     ///< refuse maps whose grid would need more
  // City-model sources (.json / .city.json / .geojson); read by parseCityMapKeys
  // (skyplan/city/CityModelLoader.h), listed in docs/formats.md.
  double storey_height = 3.0;       ///< GeoJSON: metres per level ([map] level_height / storey_height)
  double headroom = 20.0;           ///< free air kept above the highest roof, metres
  std::string ground = "auto";      ///< auto | terrain | lowest (building base)
  double lod = 0.0;                 ///< CityJSON LOD to use; 0: the highest LOD1/LOD2
  double margin = 0.0;              ///< free border around the extent, metres
  std::string extent = "file";      ///< file (the file's extent) | buildings (their box only)
  double max_height = 500.0;        ///< a roof higher above the ground is refused, metres
  std::string height_key;           ///< GeoJSON: property read first as the height ("" none)
  std::string missing_height = "error";  ///< GeoJSON footprint without height: error|skip|metres
  double missing_height_metres = 0.0;    ///< the height when missing_height = "metres"
  // Georeference (docs/formats.md, "Coordinates"); checked with PROJ by parseMapConfig.
  std::string crs;                  ///< [map] crs, canonical ("EPSG:NNNN"); "" none
  std::string crs_where;            ///< "file:line: [map] crs" of crs, for messages
  Eigen::Vector3d crs_origin = Eigen::Vector3d::Zero();  ///< [map] origin: CRS coords of world 0
  std::string vertical_datum;       ///< [map] vertical_datum; "" the CRS's own, else EGM96
  bool ground_z_given = false;      ///< [map] ground_z given (voxel and generated maps)
  double ground_z = 0.0;            ///< [map] ground_z: world z of the ground
  double ground_altitude = 0.0;     ///< [map] ground_altitude: GeoJSON ground, metres AMSL
  bool ground_altitude_given = false;
  // [geofence.NAME] and [airspace] (skyplan/source/Geofence.h), as written in the config.
  std::vector<Geofence> geofences;
  AirspaceLimits airspace;
};

/// A start or goal given in WGS84 ([problem] start.lat / start.lon / start.alt, or
/// `skyplan plan --start-geo`): resolved to a world point on the built map by
/// resolveProblemStart / resolveProblemGoal (skyplan/source/MapGeo.h), with the map's CRS.
struct ProblemGeoPoint {
  bool given = false;
  double lat = 0.0, lon = 0.0, alt = 0.0;  ///< degrees; metres (ProblemConfig::altitude)
  std::string file;  ///< where it was given, for messages: the config file, or the option
  int line = 0;      ///< its line (0: the command line)
};

/// The [problem] section, as in OMPL.app.
struct ProblemConfig {
  std::string name;
  bool has_start = false, has_goal = false;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  std::string objective = "flight_cost";  ///< flight_cost | length
  /// Frame of start/goal: "source" (world = the source file's own metric coordinates; for
  /// generated maps the same as "map") or "map" (offsets from the map's origin corner).
  std::string frame = "source";
  /// WGS84 forms of start and goal; has_start / has_goal are true for them too, and then
  /// start / goal are not used (a point has either form, never both).
  ProblemGeoPoint start_geo, goal_geo;
  /// What a WGS84 altitude is over: "agl" (the map's ground, MapGeoreference::ground_z) or
  /// "amsl" (the map's vertical datum, MapGeoreference::vertical_datum).
  std::string altitude = "agl";
};

/// The [vehicle] section (docs/formats.md): the UAV the tools plan for.
struct VehicleConfig {
  /// Metres, a finite number >= 0 (default 0, a point UAV): the radius of the sphere swept along
  /// every path segment (FclMotionValidator / FclSegmentChecker) by `skyplan plan` and planbench.
  double uav_radius = 0.0;
  // The trajectory's limits (skyplan/trajectory/Trajectory.h VehicleLimits, whose defaults these
  // are): finite numbers > 0, used by `skyplan plan --trajectory`.
  double max_speed = 10.0;   ///< m/s, norm of the velocity
  double max_accel = 2.5;    ///< m/s^2, norm of the acceleration
  double max_climb = 3.0;    ///< m/s upward
  double max_descent = 2.0;  ///< m/s downward
};

// parseMapConfig, buildMap, buildConfigMap, configWarnings and unknownMapProblemKeys are declared
// in skyplan/source/MapSource.h with the layer that implements them (src/source/): this header
// declares only what the map area (skyplan::core) implements.

/// Reads and validates [vehicle]; throws ConfigError (file:line) for any bad value.
VehicleConfig parseVehicleConfig(const ConfigFile& cfg);
/// Reads and validates [problem]; throws ConfigError (file:line) for any bad value.
ProblemConfig parseProblemConfig(const ConfigFile& cfg);

/// Where a map lies on the Earth (docs/formats.md, "Coordinates"). Plain data, so that the core
/// stays free of PROJ: skyplan/source/MapGeo.h makes the GeoFrame (skyplan/geo/GeoFrame.h) that
/// transforms world points to WGS84 and back. An empty `crs` means the map is not georeferenced.
struct MapGeoreference {
  std::string crs;  ///< e.g. "EPSG:7415", a PROJ string or WKT; "" when the map has none
  /// CRS coordinates of the world origin: crs coordinates = world + offset.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  /// The datum altitudes above mean sea level refer to (e.g. "NAP", "EGM96"); world z + offset.z
  /// is a height in it.
  std::string vertical_datum;
  /// World z of the ground, for heights above ground level (AGL = z - ground_z).
  double ground_z = 0.0;
  /// Where the georeference came from, for messages (e.g. "CityJSON metadata.referenceSystem").
  std::string origin;
  bool georeferenced() const { return !crs.empty(); }
};

struct UrbanMap {
  VoxelGrid grid;                   ///< the safety map: obstacle / buffer / free
  std::vector<Building> buildings;  ///< for generated and city-model maps; empty for voxel files
  MapConfig config;
  double density = 0.0;             ///< fraction of ground footprint cells covered by buildings
  double build_seconds = 0.0;
  std::string description;          ///< e.g. "generated 100x100x20, seed 1" or the file name
  std::vector<std::string> warnings;  ///< non-fatal problems of the source (skipped geometry, ...)
  MapGeoreference georef;             ///< the map's CRS; empty crs when it has none
  /// The config's geofences and airspace band in the world frame, as applied to `grid`
  /// (skyplan/source/Geofence.h, applyGeofences); empty / not given when the config has none.
  std::vector<Geofence> geofences;
  AirspaceLimits airspace;
};

/// Start and goal in world coordinates: adds the map's origin when problem.frame is "map".
Eigen::Vector3d resolveProblemPoint(const ProblemConfig& problem, const UrbanMap& map,
                                    const Eigen::Vector3d& point);

/// Fraction of the grid's ground columns (i, j) that hold at least one obstacle cell.
double footprintDensity(const VoxelGrid& grid);

}  // namespace skyplan
