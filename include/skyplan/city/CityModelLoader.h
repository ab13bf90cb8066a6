#pragma once
/// \file CityModelLoader.h
/// Builds the flight map of a real city: reads a CityJSON or GeoJSON file, rasterises it to a
/// surface model at the configured resolution, and turns that into the voxel safety map.
///
/// The grid keeps the file's metric frame: its origin is the minimum xy corner of the file's
/// extent (`[map] extent = file`: CityJSON metadata.geographicalExtent, else all its vertices;
/// `buildings`: the buildings' box), less `[map] margin`, snapped down to a multiple of the
/// resolution, and z = the ground (the lowest terrain height over the grid, or the lowest
/// building base: `[map] ground`); nz reaches `[map] headroom`
/// metres above the highest roof. A column covered by a building (SurfaceModel.h: its closed
/// square meets the building) is obstacle from the ground up to the cell whose closed box meets
/// the roof (cell k when k r <= roof - z0: the safety invariant of docs/method.md §1); the buffer is
/// made by the buildings only, and the terrain (cells below it) is obstacle that makes no
/// buffer, as the ground plane of the method.

#include "skyplan/city/CityModel.h"
#include "skyplan/city/SurfaceModel.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace skyplan {

/// Figures of a built city map (everything in the source file's frame, metres).
struct CityMapReport {
  std::string file, format, crs;
  std::size_t buildings = 0;           ///< Building objects with geometry (parts merged)
  std::size_t parts = 0;               ///< BuildingPart objects
  std::size_t blocks = 0;              ///< Building / BuildingPart entries that were rasterised
  std::size_t skipped_geometries = 0;  ///< unsupported geometries skipped (see warnings)
  double z_min = 0.0, z_max = 0.0;     ///< lowest base and highest roof of all buildings
  double height_min = 0.0, height_max = 0.0;  ///< per building: highest roof - lowest base
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< grid origin
  std::string ground;                  ///< "terrain" or "lowest building base"
  std::string projection;              ///< GeoJSON only
  double projection_scale_error = 0.0;
  SurfaceModel surface;                ///< the rasterised surface model
  double read_seconds = 0.0, raster_seconds = 0.0, voxel_seconds = 0.0, buffer_seconds = 0.0;
  std::vector<std::string> warnings;
};

/// True for sources this area reads: .json, .city.json, .geojson (case-insensitive).
bool isCityModelSource(const std::string& path);

/// Reads a city model file: .geojson is GeoJSON; .json is CityJSON or GeoJSON by its "type".
/// Throws MapError.
CityModel readCityModelFile(const std::string& path, const CityReadOptions& options = {});

/// Reads the [map] keys of city sources into `config` (level_height / storey_height, headroom,
/// ground, lod, margin, extent, max_height, height_key, missing_height); throws ConfigError
/// (file:line) for bad values. Called by parseMapConfig.
void parseCityMapKeys(const ConfigFile& cfg, MapConfig& config);

/// Builds the map (grid with its buffer, buildings, density, description, warnings) of a model
/// already read. Throws MapError (no buildings, grid over mem_limit, ground = terrain without
/// terrain) or GridError.
UrbanMap buildCityMap(const CityModel& model, const MapConfig& config,
                      CityMapReport* report = nullptr);

/// Reads config.source_path and builds its map (buffer included). Throws MapError / GridError.
UrbanMap loadCityModel(const MapConfig& config, CityMapReport* report = nullptr);

}  // namespace skyplan
