#include "skyplan/source/MapSource.h"

#include "config/Text.h"
#include "skyplan/config/Numbers.h"
#include "map/MapFileUtil.h"
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/geo/GeoFrame.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/map/CityGenerator.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/Geofence.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

namespace skyplan {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string fmtPoint(const Eigen::Vector3d& p) {
  return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
}

}  // namespace

std::optional<MapSourceKind> mapSourceKind(const std::string& source) {
  const std::string low = text::lower(source);
  if (low == "generate") return MapSourceKind::Generate;
  if (endsWith(low, ".bt") || endsWith(low, ".ot")) return MapSourceKind::OctoMap;
  if (endsWith(low, ".3dmap")) return MapSourceKind::MovingAi3D;
  if (endsWith(low, ".map")) return MapSourceKind::MovingAi2D;
  if (endsWith(low, ".geojson")) return MapSourceKind::GeoJson;
  if (endsWith(low, ".json")) return MapSourceKind::CityJson;  // also .city.json
  return std::nullopt;
}

std::optional<MapSourceKind> mapFileKind(const std::string& path) {
  const auto kind = mapSourceKind(path);
  if (kind == MapSourceKind::Generate) return std::nullopt;
  return kind;
}

bool isCityModelKind(MapSourceKind kind) {
  switch (kind) {
    case MapSourceKind::CityJson:
    case MapSourceKind::GeoJson:
      return true;
    case MapSourceKind::Generate:
    case MapSourceKind::OctoMap:
    case MapSourceKind::MovingAi3D:
    case MapSourceKind::MovingAi2D:
      return false;
  }
  return false;
}

namespace {

/// Generate: the random city, keeping `keep_free` (and their cells) out of buildings and out of
/// the buffer. The buffer is applied by the caller.
void generateMap(const MapConfig& config, const std::vector<Eigen::Vector3d>& keep_free,
                 const std::string& keep_words, UrbanMap& map) {
  const double voxels = double(config.nx) * double(config.ny) * double(config.nz);
  if (voxels * 2.0 / 1e6 > config.mem_limit_mb) {
    throw GridError("a generated " + std::to_string(config.nx) + "x" + std::to_string(config.ny) +
                    "x" + std::to_string(config.nz) + " grid would need more than mem_limit = " +
                    formatNumber(config.mem_limit_mb) + " MB");
  }
  const double margin = config.buffer + config.resolution;
  GeneratedCity city = generateCity(config, keep_free, margin);
  map.grid = std::move(city.grid);
  map.buildings = std::move(city.buildings);
  map.density = city.density;
  std::ostringstream d;
  d << "generated " << config.nx << "x" << config.ny << "x" << config.nz << ", density "
    << config.density << ", seed " << config.seed;
  if (!keep_free.empty()) d << "; the generator keeps " << keep_words << " free";
  map.description = d.str();
}

/// The Moving AI .3dmap / .map reader, resampled when the config asks. Moving AI voxels / cells
/// are 1 m; they are resampled (conservatively) only when the config gives another resolution. A
/// 2D .map is one layer, resampled in x and y only.
void loadMovingAi(const MapConfig& config, bool two_d, std::size_t maxVoxels, UrbanMap& map) {
  map.grid = two_d ? readMovingAi2DMap(config.source_path, maxVoxels)
                   : readMovingAiMap(config.source_path, maxVoxels);
  if (config.resolution_given && config.resolution != 1.0) {
    bool partial = false;
    map.grid = resampleMovingAiGrid(map.grid, config.resolution, two_d, maxVoxels,
                                    config.source_path, &partial);
    map.description += ", resampled from 1 m to " + formatNumber(map.grid.resolution()) +
                       " m cells (a cell is obstacle if any blocked voxel overlaps it)";
    if (partial) {
      map.warnings.push_back(config.source_path + ": its size is not a multiple of " +
                             formatNumber(map.grid.resolution()) +
                             " m: the cells reaching beyond it (at the far faces) are obstacle");
    }
  } else {
    map.description += ", 1 m cells";
  }
  if (two_d) map.description += ", one layer (z in [0, " + formatNumber(map.grid.resolution()) + "))";
}

/// The OctoMap .bt / .ot reader; mem_limit bounds the whole load (file, grid, buffer transform).
void loadOctoMapSource(const MapConfig& config, UrbanMap& map) {
  OctoMapLoadOptions o;
  o.unknown = config.unknown;
  o.resolution = config.resolution_given ? config.resolution : 0.0;
  o.mem_limit_mb = config.mem_limit_mb;
  o.buffer_m = config.buffer;
  OctoMapScan scan = loadOctoMap(config.source_path, o);
  map.grid = std::move(scan.grid);
  map.description = describeOctoMapScan(config.source_path, scan);
}

/// A voxel file (OctoMap, Moving AI; `kind` nullopt: a file of no known kind, which only a
/// MapConfig made in code can hold): the file's text is held while the grid is filled, so both
/// count against mem_limit. The buffer is applied by the caller.
void loadVoxelFile(const MapConfig& config, std::optional<MapSourceKind> kind, UrbanMap& map) {
  const char* what = kind == MapSourceKind::MovingAi3D   ? "Moving AI .3dmap map"
                     : kind == MapSourceKind::MovingAi2D ? "Moving AI .map map"
                                                         : "OctoMap file";
  const double text = double(detail::inputFileSize(config.source_path, what));
  const double limit = config.mem_limit_mb * 1e6;
  if (text > limit) {
    throw MapError(config.source_path + ": this " + detail::megabytes(text) +
                   " map file is larger than map.mem_limit = " + detail::megabytes(limit) +
                   " (its text alone would exceed it)");
  }
  const std::size_t maxVoxels = static_cast<std::size_t>(
      std::min({double(VoxelGrid::kMaxVoxels), limit / 2.0, limit - text}));
  map.description = config.source_path;
  if (!kind) {
    throw MapError(config.source_path +
                   ": CityJSON / GeoJSON map sources are not available in this build yet");
  }
  switch (*kind) {
    case MapSourceKind::MovingAi3D:
    case MapSourceKind::MovingAi2D:
      loadMovingAi(config, *kind == MapSourceKind::MovingAi2D, maxVoxels, map);
      break;
    case MapSourceKind::OctoMap:
      loadOctoMapSource(config, map);
      break;
    case MapSourceKind::Generate:
    case MapSourceKind::CityJson:
    case MapSourceKind::GeoJson:
      throw std::logic_error("loadVoxelFile: not a voxel file kind");
  }
  map.density = footprintDensity(map.grid);
  if (map.description.empty()) map.description = config.source_path;
}

/// The kind buildMap reads: a parsed config names "generate" in `source`, a file in
/// `source_path`.
std::optional<MapSourceKind> buildKind(const MapConfig& config) {
  if (config.source == "generate") return MapSourceKind::Generate;
  return mapFileKind(config.source_path);
}

/// The georeference of a voxel or generated map: [map] crs and origin, the CRS's own vertical
/// datum or [map] vertical_datum (default EGM96), the ground at [map] ground_z or the grid's floor.
MapGeoreference configGeoreference(const MapConfig& config, const VoxelGrid& grid) {
  MapGeoreference g;
  if (config.crs.empty()) return g;
  g.crs = config.crs;
  g.offset = config.crs_origin;
  g.origin = config.crs_where.empty() ? "[map] crs" : config.crs_where;
  g.ground_z = config.ground_z_given ? config.ground_z : grid.origin().z();
  std::string own;
  try {
    own = GeoFrame(config.crs).verticalDatum();
  } catch (const GeoError& e) {
    throw MapError(g.origin + ": " + e.what());
  }
  g.vertical_datum = !own.empty() ? own : !config.vertical_datum.empty() ? config.vertical_datum
                                                                         : "EGM96";
  return g;
}

UrbanMap buildMapUnguarded(const MapConfig& config, const std::vector<Eigen::Vector3d>& keep_free,
                           const std::string& keep_words) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  UrbanMap map;
  map.config = config;
  const std::optional<MapSourceKind> kind = buildKind(config);
  if (kind && isCityModelKind(*kind)) {
    // CityJSON / GeoJSON: the loader makes the buffer itself, from the buildings only (its
    // terrain makes none), so no buffer is applied here.
    map = loadCityModel(config);
  } else {
    if (kind == MapSourceKind::Generate) {
      generateMap(config, keep_free, keep_words, map);
    } else {
      loadVoxelFile(config, kind, map);
    }
    applySafetyBuffer(map.grid, config.buffer);
    map.georef = configGeoreference(config, map.grid);
  }
  // Geofences and the airspace band, for every kind, after the source's buffer (and after the
  // map's georeference is known: WGS84 fences go through it).
  applyGeofences(map);
  map.build_seconds = seconds();
  return map;
}

/// What a load needs, as far as the config and the file's size tell, for the out-of-memory
/// message: the generated grid, or the file's text (JSON: with its parsed document).
std::string loadNeeds(const MapConfig& config) {
  const std::optional<MapSourceKind> kind = buildKind(config);
  if (kind == MapSourceKind::Generate) {
    const double voxels = double(config.nx) * double(config.ny) * double(config.nz);
    return "needed about " + detail::megabytes(voxels * 2.0) + " for the " + std::to_string(config.nx) +
           "x" + std::to_string(config.ny) + "x" + std::to_string(config.nz) +
           " grid and its safety buffer";
  }
  try {
    const double size = double(detail::inputFileSize(config.source_path, "map file"));
    if (kind == MapSourceKind::MovingAi3D) {
      // The grid its header declares ("voxel X Y Z" on the first line).
      std::ifstream in(config.source_path);
      std::string word;
      double x = 0, y = 0, z = 0;
      if (in >> word >> x >> y >> z && word == "voxel")
        return "needed about " + detail::megabytes(size + x * y * z) + " for the file's text and its " +
               formatNumber(x) + "x" + formatNumber(y) + "x" + formatNumber(z) + " grid, then " + detail::megabytes(2 * x * y * z) +
               " for the grid and its safety buffer";
    }
    if (kind && isCityModelKind(*kind))
      return "needed about " + detail::megabytes(size * detail::kJsonLoadFactor) +
             " for the file's text and parsed document, then its grid";
    return "needed about " + detail::megabytes(size) + " for the file's text, plus its grid";
  } catch (const MapError&) {
    return "the size it needed is unknown";
  }
}

/// buildMap with the words that name the kept-free points in a generated map's description.
UrbanMap buildMapSaying(const MapConfig& config, const std::vector<Eigen::Vector3d>& keep_free,
                        const std::string& keep_words) {
  // An allocation failure anywhere in a load is a MapError naming the source, not a bare
  // std::bad_alloc (std::length_error: a size past what a container can hold).
  const std::string name = config.source == "generate" ? "generated map" : config.source_path;
  try {
    return buildMapUnguarded(config, keep_free, keep_words);
  } catch (const detail::OutOfMemoryError&) {  // a reader's: say what the whole load needs
    throw MapError(name + ": out of memory while building the map: " + loadNeeds(config) +
                   " (map.mem_limit = " + detail::megabytes(config.mem_limit_mb * 1e6) + ")");
  } catch (const std::bad_alloc&) {
    throw MapError(name + ": out of memory while building the map: " + loadNeeds(config) +
                   " (map.mem_limit = " + detail::megabytes(config.mem_limit_mb * 1e6) + ")");
  } catch (const std::length_error& e) {
    throw MapError(name + ": out of memory while building the map (" + e.what() + "): " +
                   loadNeeds(config));
  }
}

}  // namespace

UrbanMap buildMap(const MapConfig& config, const std::vector<Eigen::Vector3d>& keep_free) {
  std::string words;
  for (std::size_t i = 0; i < keep_free.size(); ++i) {
    if (i > 0) words += i + 1 == keep_free.size() ? " and " : ", ";
    words += fmtPoint(keep_free[i]);
  }
  return buildMapSaying(config, keep_free, words);
}

UrbanMap buildConfigMap(const MapConfig& config, const ProblemConfig& file_problem) {
  std::vector<Eigen::Vector3d> keep;
  if (config.source == "generate") {
    // A generated map's origin is 0, so the problem's two frames agree before the map exists;
    // its georeference depends on the config alone, so a WGS84 point resolves before it too.
    UrbanMap frame;
    frame.config = config;
    frame.georef = configGeoreference(config, frame.grid);
    if (file_problem.has_start) keep.push_back(resolveProblemStart(file_problem, frame));
    if (file_problem.has_goal) keep.push_back(resolveProblemGoal(file_problem, frame));
  }
  const char* words = file_problem.has_start && file_problem.has_goal ? "the file's start and goal"
                      : file_problem.has_start                        ? "the file's start"
                                                                      : "the file's goal";
  return buildMapSaying(config, keep, words);
}

}  // namespace skyplan
