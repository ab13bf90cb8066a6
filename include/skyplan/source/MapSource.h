#pragma once
/// \file MapSource.h
/// The map-source layer: the step from a [map] section to a built map. It names the source
/// kinds a config can choose (map.source), tells which kind a source is, and, in
/// src/source/MapSource.cpp, sends each kind to the reader that loads it and applies the safety
/// buffer. The entry points stay declared with the map types in skyplan/map/UrbanMap.h and are
/// implemented here: parseMapConfig, configWarnings, unknownMapProblemKeys
/// (src/source/MapSourceConfig.cpp), buildMap and buildConfigMap (src/source/MapSource.cpp).
///
/// Layering (checked by the ctest `layering.includes`): map/ (grid, buffer, distance field, the
/// voxel-file readers, the generator) includes nothing of city/ or source/; city/ (CityJSON,
/// GeoJSON, the city-model loader) may use map/; source/ uses both and is the only place that
/// knows every kind. A new source kind is an enumerator here, a branch in mapSourceKind, and a
/// case in each switch over MapSourceKind (the compiler, -Wswitch with -Werror, names every
/// switch that misses it).

#include <optional>
#include <string>

namespace skyplan {

/// What map.source chose. The kind is the file's extension (case-insensitive); which reader a
/// kind goes to is fixed in the library, so this is a closed enum and not a registry.
enum class MapSourceKind {
  Generate,    ///< "generate": the random city generator (map/CityGenerator.h)
  OctoMap,     ///< .bt, .ot (map/OctoMapIO.h)
  MovingAi3D,  ///< .3dmap, a Moving AI 3D voxel map (map/MovingAiIO.h)
  MovingAi2D,  ///< .map, a Moving AI 2D grid map, one layer (map/MovingAiIO.h)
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

}  // namespace skyplan
