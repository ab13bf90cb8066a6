#pragma once
/// \file MapSource.h
/// The map-source layer: the step from a [map] section to a built map. It names the source
/// kinds a config can choose (map.source), tells which kind a source is, and, in
/// src/source/MapSource.cpp, sends each kind to the reader that loads it and applies the safety
/// buffer. The entry points are declared here (the map types stay in skyplan/map/UrbanMap.h) and
/// implemented in src/source/: parseMapConfig, configWarnings, unknownMapProblemKeys
/// (src/source/MapSourceConfig.cpp), buildMap and buildConfigMap (src/source/MapSource.cpp).
///
/// Layering (checked by the ctest `layering.includes`): map/ (grid, buffer, distance field, the
/// generator; skyplan::core) includes nothing of io/, city/ or source/; io/ (the voxel-file
/// readers) and city/ (CityJSON, GeoJSON, the city-model loader) may use map/; source/ uses all
/// three and is the only place that knows every kind (io, city and source are skyplan::io). A new source kind is an enumerator here, a branch in mapSourceKind, and a
/// case in each switch over MapSourceKind (the compiler, -Wswitch with -Werror, names every
/// switch that misses it).

#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace skyplan {

/// What map.source chose. The kind is the file's extension (case-insensitive); which reader a
/// kind goes to is fixed in the library, so this is a closed enum and not a registry.
enum class MapSourceKind {
  Generate,    ///< "generate": the random city generator (map/CityGenerator.h)
  OctoMap,     ///< .bt, .ot (io/OctoMapIO.h)
  MovingAi3D,  ///< .3dmap, a Moving AI 3D voxel map (io/MovingAiIO.h)
  MovingAi2D,  ///< .map, a Moving AI 2D grid map, one layer (io/MovingAiIO.h)
  CityJson,    ///< .json, .city.json: CityJSON, or GeoJSON by its "type" (city/CityModelLoader.h)
  GeoJson,     ///< .geojson (city/CityModelLoader.h)
};

/// The kind of a map.source value: "generate" (any case) or a file name or path by its
/// extension; std::nullopt for anything else (parseMapConfig refuses it with a ConfigError).
std::optional<MapSourceKind> mapSourceKind(const std::string& source);

/// The kind of a file source (MapConfig::source_path): mapSourceKind, except that a file is never
/// Generate (a file named "generate" is of no known kind).
std::optional<MapSourceKind> mapFileKind(const std::string& path);

/// True for the kinds read by the city area (CityJson, GeoJson): their loader makes the safety
/// buffer itself, from the buildings only.
bool isCityModelKind(MapSourceKind kind);

/// Reads and validates [map]; throws ConfigError (file:line) for any bad value.
MapConfig parseMapConfig(const ConfigFile& cfg);
/// Builds the map a config describes: generates or loads, then applies the safety buffer.
/// `keep_free` points are kept out of generated buildings (file sources ignore them); a generated
/// map that keeps any says so in its description ("...; the generator keeps (x, y, z) free").
/// Tools build through buildConfigMap instead, so that their maps depend on the config only.
/// Throws MapError (file problems) or GridError (impossible sizes).
UrbanMap buildMap(const MapConfig& config, const std::vector<Eigen::Vector3d>& keep_free = {});

/// The map of a config file: buildMap, where a generated map keeps the file's own [problem]
/// start and goal free (those it gives) and says so in its description ("...; the generator keeps
/// the file's start and goal free"). Pass the [problem] section as parsed from the file, never
/// with command-line overrides: the map then depends on the config file only, and a start given
/// elsewhere inside a building is refused as inside an obstacle instead of clearing the building.
UrbanMap buildConfigMap(const MapConfig& config, const ProblemConfig& file_problem);

/// The warnings every tool prints for a config file, the same whichever tool reads it:
/// unknownConfigKeys (unknown sections and keys, with did-you-mean; skyplan/config/ConfigFile.h)
/// and the [map] keys that the file's source ignores, at their lines: generator keys (size,
/// density, seed, footprint, height, spacing) with a file source, `unknown` with any source but
/// OctoMap, city-model keys (extent, margin, headroom, ground, lod, level_height, ...) with a
/// generated, OctoMap or Moving AI source, and `lod` with a .geojson source. Sorted by line.
/// Throws ConfigError as parseMapConfig does for a bad map.source.
std::vector<ConfigNote> configWarnings(const ConfigFile& cfg);
/// configWarnings as "file:line: message" lines (what skyplan map / plan / probe print).
std::vector<std::string> unknownMapProblemKeys(const ConfigFile& cfg);

}  // namespace skyplan
