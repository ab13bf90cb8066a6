#include "skyplan/map/UrbanMap.h"

#include "skyplan/city/CityModelLoader.h"
#include "skyplan/map/CityGenerator.h"
#include "skyplan/map/MovingAiIO.h"
#include "skyplan/map/OctoMapIO.h"
#include "skyplan/map/SafetyBuffer.h"
#include "map/MapFileUtil.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <new>
#include <stdexcept>
#include <sstream>

namespace skyplan {

namespace {

std::string lowerStr(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// The folder part of a path ("" for a bare file name).
std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::pair<double, double> readRange(const ConfigFile& cfg, const std::string& key,
                                    std::pair<double, double> fallback) {
  if (!cfg.has(key)) return fallback;
  const auto v = cfg.getDoubles(key, 2);
  if (!(v[0] > 0.0)) cfg.fail(key, "the minimum must be > 0, got " + num(v[0]));
  if (v[0] > v[1]) cfg.fail(key, "expected 'min max' with min <= max, got " + num(v[0]) + " " + num(v[1]));
  if (v[1] > 1e6) cfg.fail(key, "the maximum " + num(v[1]) + " m is absurd (more than 1000 km)");
  return {v[0], v[1]};
}

}  // namespace

MapConfig parseMapConfig(const ConfigFile& cfg) {
  MapConfig m;
  m.source = cfg.getStringOr("map.source", m.source);
  if (m.source.empty()) cfg.fail("map.source", "empty value: expected 'generate' or a map file");
  {
    const std::string low = lowerStr(m.source);
    const bool known = low == "generate" || endsWith(low, ".bt") || endsWith(low, ".ot") ||
                       endsWith(low, ".3dmap") || endsWith(low, ".map") ||
                       endsWith(low, ".json") || endsWith(low, ".geojson");
    if (!known) {
      cfg.fail("map.source", "unknown source '" + m.source +
                                 "': expected 'generate' or a file ending in .bt, .ot, .3dmap, "
                                 ".map, .json, .city.json or .geojson");
    }
    if (low == "generate") {
      m.source = "generate";
    } else {
      m.source_path = (m.source.front() == '/') ? m.source : folderOf(cfg.name()) + m.source;
    }
  }
  if (cfg.has("map.size")) {
    const auto v = cfg.getDoubles("map.size", 3);
    for (double d : v) {
      if (d != std::floor(d)) cfg.fail("map.size", "cell counts must be whole numbers, got " + num(d));
      if (d < 1) cfg.fail("map.size", "cell counts must be >= 1, got " + num(d));
      if (d > 1e7) cfg.fail("map.size", "cell count " + num(d) + " is absurd (more than 10^7)");
    }
    m.nx = int(v[0]);
    m.ny = int(v[1]);
    m.nz = int(v[2]);
  }
  m.resolution = cfg.getDoubleOr("map.resolution", m.resolution);
  m.resolution_given = cfg.has("map.resolution");
  if (m.resolution_given && (endsWith(lowerStr(m.source), ".3dmap") || endsWith(lowerStr(m.source), ".map"))) {
    long long p = 0, q = 0;  // Moving AI maps are resampled exactly (MovingAiIO.h)
    if (m.resolution > 0.0 && !resolutionFraction(m.resolution, p, q))
      cfg.fail("map.resolution", "a Moving AI map is resampled exactly, so the resolution must be a "
                                 "fraction p/q with q <= 1000 (e.g. 0.25, 1.5 or 2), got " +
                                 num(m.resolution));
  }
  if (!(m.resolution > 0.0)) cfg.fail("map.resolution", "must be > 0 metres, got " + num(m.resolution));
  if (m.resolution > 1e4) cfg.fail("map.resolution", "absurd value " + num(m.resolution) + " m (more than 10 km)");
  m.density = cfg.getDoubleOr("map.density", m.density);
  if (!(m.density >= 0.0 && m.density <= 0.9))
    cfg.fail("map.density", "must be between 0 and 0.9 (a fraction, not a percentage), got " + num(m.density));
  if (cfg.has("map.seed")) {
    const long long s = cfg.getInt("map.seed");
    if (s < 0) cfg.fail("map.seed", "must be an unsigned integer, got " + std::to_string(s));
    m.seed = static_cast<std::uint64_t>(s);
  }
  std::tie(m.footprint_min, m.footprint_max) =
      readRange(cfg, "map.footprint", {m.footprint_min, m.footprint_max});
  std::tie(m.height_min, m.height_max) = readRange(cfg, "map.height", {m.height_min, m.height_max});
  m.spacing = cfg.getDoubleOr("map.spacing", m.spacing);
  if (!(m.spacing >= 0.0)) cfg.fail("map.spacing", "must be >= 0 metres, got " + num(m.spacing));
  if (m.spacing > 1e6) cfg.fail("map.spacing", "absurd value " + num(m.spacing));
  m.buffer = cfg.getDoubleOr("map.buffer", m.buffer);
  if (!(m.buffer >= 0.0)) cfg.fail("map.buffer", "must be >= 0 metres (0: no buffer), got " + num(m.buffer));
  if (m.buffer / m.resolution > 4096.0)
    cfg.fail("map.buffer", "absurd width " + num(m.buffer) + " m (more than 4096 cells)");
  if (cfg.has("map.unknown")) {
    const std::string u = lowerStr(cfg.getString("map.unknown"));
    if (u == "obstacle") {
      m.unknown = UnknownPolicy::Obstacle;
    } else if (u == "free") {
      m.unknown = UnknownPolicy::Free;
    } else {
      cfg.fail("map.unknown", "expected 'obstacle' or 'free', got '" + u + "'");
    }
  }
  m.mem_limit_mb = cfg.getDoubleOr("map.mem_limit", m.mem_limit_mb);
  if (!(m.mem_limit_mb > 0.0)) cfg.fail("map.mem_limit", "must be > 0 MB, got " + num(m.mem_limit_mb));
  if (m.source == "generate") {
    const double voxels = double(m.nx) * double(m.ny) * double(m.nz);
    if (voxels > double(VoxelGrid::kMaxVoxels))
      cfg.fail("map.size", "the grid would have " + num(voxels) + " voxels (limit 2^34)");
    const double mb = voxels * 2.0 / 1e6;  // grid plus the buffer transform's byte per voxel
    if (mb > m.mem_limit_mb) {
      cfg.fail("map.size", "the grid would need about " + num(std::round(mb)) +
                               " MB, more than map.mem_limit = " + num(m.mem_limit_mb) + " MB");
    }
  }
  parseCityMapKeys(cfg, m);  // storey_height, headroom, ground, lod, margin, extent (city area)
  return m;
}

VehicleConfig parseVehicleConfig(const ConfigFile& cfg) {
  VehicleConfig v;
  v.uav_radius = cfg.getDoubleOr("vehicle.uav_radius", v.uav_radius);
  if (v.uav_radius < 0.0)
    cfg.fail("vehicle.uav_radius", "must be a finite number of metres >= 0, got " +
                                       cfg.getString("vehicle.uav_radius"));
  return v;
}

ProblemConfig parseProblemConfig(const ConfigFile& cfg) {
  ProblemConfig p;
  p.name = cfg.getStringOr("problem.name", p.name);
  auto point = [&](const std::string& what, bool& has, Eigen::Vector3d& out) {
    const char* axes[] = {"x", "y", "z"};
    int n = 0;
    for (int a = 0; a < 3; ++a) n += cfg.has("problem." + what + "." + axes[a]) ? 1 : 0;
    if (n == 0) return;
    for (int a = 0; a < 3; ++a) {
      const std::string key = "problem." + what + "." + axes[a];
      if (!cfg.has(key)) {
        const std::string other = "problem." + what + "." + axes[a == 0 ? 1 : 0];
        cfg.fail(cfg.has(other) ? other : "problem." + what + ".z",
                 "incomplete " + what + ": " + key + " is missing (give x, y and z)");
      }
      out[a] = cfg.getDouble(key);
    }
    has = true;
  };
  point("start", p.has_start, p.start);
  point("goal", p.has_goal, p.goal);
  if (cfg.has("problem.objective")) {
    p.objective = lowerStr(cfg.getString("problem.objective"));
    if (p.objective != "flight_cost" && p.objective != "length")
      cfg.fail("problem.objective", "expected 'flight_cost' or 'length', got '" + p.objective + "'");
  }
  if (cfg.has("problem.frame")) {
    p.frame = lowerStr(cfg.getString("problem.frame"));
    if (p.frame != "source" && p.frame != "map")
      cfg.fail("problem.frame", "expected 'source' or 'map', got '" + p.frame + "'");
  }
  return p;
}

std::vector<ConfigNote> configWarnings(const ConfigFile& cfg) {
  std::vector<ConfigNote> out = unknownConfigKeys(cfg);
  // Which source the file chose (parseMapConfig's rules; "generate" when absent).
  const std::string source = lowerStr(cfg.has("map.source") ? cfg.find("map.source")->value
                                                            : std::string("generate"));
  const bool generated = source == "generate";
  const bool octomap = endsWith(source, ".bt") || endsWith(source, ".ot");
  const bool movingAi = endsWith(source, ".3dmap") || endsWith(source, ".map");
  const bool geojson = endsWith(source, ".geojson");
  const std::string kind = generated  ? "a generated map"
                           : octomap  ? "an OctoMap source"
                           : movingAi ? "a Moving AI source"
                           : geojson  ? "a GeoJSON source"
                                      : "a city-model source";
  struct Rule {
    std::vector<const char*> keys;
    bool ignored;
    const char* applies;
  };
  const std::vector<Rule> rules = {
      {{"size", "density", "seed", "footprint", "height", "spacing"}, !generated,
       "generated maps only (map.source = generate)"},
      {{"unknown"}, !octomap,
       "OctoMap sources only (.bt, .ot: the only maps with unknown space)"},
      {{"extent", "margin", "headroom", "ground", "lod", "level_height", "storey_height",
        "height_key", "missing_height", "max_height"},
       generated || octomap || movingAi, "city-model sources only (.json, .city.json, .geojson)"},
      {{"lod"}, geojson, "CityJSON sources only: a GeoJSON footprint has no LOD"},
  };
  for (const Rule& r : rules) {
    if (!r.ignored) continue;
    for (const char* k : r.keys) {
      const ConfigEntry* e = cfg.find(std::string("map.") + k);
      if (!e || e->line == 0) continue;
      out.push_back({cfg.name(), e->line,
                     "key 'map." + std::string(k) + "' is ignored with " + kind +
                         ": it applies to " + r.applies});
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ConfigNote& a, const ConfigNote& b) { return a.line < b.line; });
  return out;
}

std::vector<std::string> unknownMapProblemKeys(const ConfigFile& cfg) {
  std::vector<std::string> out;
  for (const ConfigNote& n : configWarnings(cfg)) out.push_back(n.text());
  return out;
}

double footprintDensity(const VoxelGrid& grid) {
  if (grid.empty()) return 0.0;
  std::vector<std::uint8_t> col(std::size_t(grid.nx()) * std::size_t(grid.ny()), 0);
  const std::uint8_t* c = grid.data();
  const std::size_t slice = col.size();
  for (int k = 0; k < grid.nz(); ++k)
    for (std::size_t i = 0; i < slice; ++i)
      if (c[std::size_t(k) * slice + i] == static_cast<std::uint8_t>(Voxel::Obstacle)) col[i] = 1;
  std::size_t n = 0;
  for (auto v : col) n += v;
  return double(n) / double(slice);
}

namespace {

std::string fmtPoint(const Eigen::Vector3d& p) {
  return "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")";
}

UrbanMap buildMapUnguarded(const MapConfig& config, const std::vector<Eigen::Vector3d>& keep_free,
                           const std::string& keep_words) {
  const auto t0 = std::chrono::steady_clock::now();
  UrbanMap map;
  map.config = config;
  if (config.source == "generate") {
    const double voxels = double(config.nx) * double(config.ny) * double(config.nz);
    if (voxels * 2.0 / 1e6 > config.mem_limit_mb) {
      throw GridError("a generated " + std::to_string(config.nx) + "x" + std::to_string(config.ny) +
                      "x" + std::to_string(config.nz) + " grid would need more than mem_limit = " +
                      num(config.mem_limit_mb) + " MB");
    }
    // Keep start and goal (and their cells) out of buildings and out of the buffer.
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
  } else if (isCityModelSource(config.source_path)) {
    // CityJSON / GeoJSON (city/CityModelLoader.h): the loader makes the buffer itself, from the
    // buildings only (its terrain makes none), so this branch returns here.
    map = loadCityModel(config);
    map.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return map;
  } else {
    const std::string low = lowerStr(config.source_path);
    // The file's text is held while the grid is filled: both count against mem_limit.
    const double text = double(detail::inputFileSize(
        config.source_path, endsWith(low, ".3dmap") ? "Moving AI .3dmap map"
                            : endsWith(low, ".map")  ? "Moving AI .map map"
                                                     : "OctoMap file"));
    const double limit = config.mem_limit_mb * 1e6;
    if (text > limit) {
      throw MapError(config.source_path + ": this " + detail::megabytes(text) +
                     " map file is larger than map.mem_limit = " + detail::megabytes(limit) +
                     " (its text alone would exceed it)");
    }
    const std::size_t maxVoxels = static_cast<std::size_t>(
        std::min({double(VoxelGrid::kMaxVoxels), limit / 2.0, limit - text}));
    map.description = config.source_path;
    if (endsWith(low, ".3dmap") || endsWith(low, ".map")) {
      // Moving AI voxels / cells are 1 m; resampled (conservatively) only when the config asks
      // for another resolution. A 2D .map is one layer, resampled in x and y only.
      const bool two_d = !endsWith(low, ".3dmap");
      map.grid = two_d ? readMovingAi2DMap(config.source_path, maxVoxels)
                       : readMovingAiMap(config.source_path, maxVoxels);
      if (config.resolution_given && config.resolution != 1.0) {
        bool partial = false;
        map.grid = resampleMovingAiGrid(map.grid, config.resolution, two_d, maxVoxels,
                                        config.source_path, &partial);
        map.description += ", resampled from 1 m to " + num(map.grid.resolution()) +
                           " m cells (a cell is obstacle if any blocked voxel overlaps it)";
        if (partial) {
          map.warnings.push_back(config.source_path + ": its size is not a multiple of " +
                                 num(map.grid.resolution()) +
                                 " m: the cells reaching beyond it (at the far faces) are obstacle");
        }
      } else {
        map.description += ", 1 m cells";
      }
      if (two_d) map.description += ", one layer (z in [0, " + num(map.grid.resolution()) + "))";
    } else if (endsWith(low, ".bt") || endsWith(low, ".ot")) {
      OctoMapLoadOptions o;  // mem_limit bounds the whole load (file, grid, buffer transform)
      o.unknown = config.unknown;
      o.resolution = config.resolution_given ? config.resolution : 0.0;
      o.mem_limit_mb = config.mem_limit_mb;
      o.buffer_m = config.buffer;
      OctoMapScan scan = loadOctoMap(config.source_path, o);
      map.grid = std::move(scan.grid);
      map.description = describeOctoMapScan(config.source_path, scan);
    } else {
      throw MapError(config.source_path +
                     ": CityJSON / GeoJSON map sources are not available in this build yet");
    }
    map.density = footprintDensity(map.grid);
    if (map.description.empty()) map.description = config.source_path;
  }
  applySafetyBuffer(map.grid, config.buffer);
  map.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

/// What a load needs, as far as the config and the file's size tell, for the out-of-memory
/// message: the generated grid, or the file's text (JSON: with its parsed document).
std::string loadNeeds(const MapConfig& config) {
  if (config.source == "generate") {
    const double voxels = double(config.nx) * double(config.ny) * double(config.nz);
    return "needed about " + detail::megabytes(voxels * 2.0) + " for the " + std::to_string(config.nx) +
           "x" + std::to_string(config.ny) + "x" + std::to_string(config.nz) +
           " grid and its safety buffer";
  }
  try {
    const double size = double(detail::inputFileSize(config.source_path, "map file"));
    if (endsWith(lowerStr(config.source_path), ".3dmap")) {
      // The grid its header declares ("voxel X Y Z" on the first line).
      std::ifstream in(config.source_path);
      std::string word;
      double x = 0, y = 0, z = 0;
      if (in >> word >> x >> y >> z && word == "voxel")
        return "needed about " + detail::megabytes(size + x * y * z) + " for the file's text and its " +
               num(x) + "x" + num(y) + "x" + num(z) + " grid, then " + detail::megabytes(2 * x * y * z) +
               " for the grid and its safety buffer";
    }
    if (isCityModelSource(config.source_path))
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
    // A generated map's origin is 0, so the problem's two frames agree before the map exists.
    if (file_problem.has_start) keep.push_back(file_problem.start);
    if (file_problem.has_goal) keep.push_back(file_problem.goal);
  }
  const char* words = file_problem.has_start && file_problem.has_goal ? "the file's start and goal"
                      : file_problem.has_start                        ? "the file's start"
                                                                      : "the file's goal";
  return buildMapSaying(config, keep, words);
}

Eigen::Vector3d resolveProblemPoint(const ProblemConfig& problem, const UrbanMap& map,
                                    const Eigen::Vector3d& point) {
  if (problem.frame == "map") return map.grid.origin() + point;
  return point;
}

}  // namespace skyplan
