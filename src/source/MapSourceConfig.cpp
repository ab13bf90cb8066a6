// The [map] section of a config file: parseMapConfig reads it and refuses a source of no known
// kind; configWarnings names the keys the chosen kind ignores. Both classify the source with
// mapSourceKind (skyplan/source/MapSource.h), the same as buildMap.
#include "skyplan/map/UrbanMap.h"

#include "config/Text.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/geo/GeoFrame.h"

#include "skyplan/city/CityModelLoader.h"
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/source/MapSource.h"
#include "skyplan/source/Geofence.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

namespace skyplan {

namespace {

std::string lowerStr(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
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
  if (!(v[0] > 0.0)) cfg.fail(key, "the minimum must be > 0, got " + formatNumber(v[0]));
  if (v[0] > v[1]) cfg.fail(key, "expected 'min max' with min <= max, got " + formatNumber(v[0]) + " " + formatNumber(v[1]));
  if (v[1] > 1e6) cfg.fail(key, "the maximum " + formatNumber(v[1]) + " m is absurd (more than 1000 km)");
  return {v[0], v[1]};
}

/// [map] crs, origin, vertical_datum, ground_z, ground_altitude (docs/formats.md,
/// "Coordinates"): the CRS is checked with PROJ here, so that a bad one names its line.
void parseGeoreferenceKeys(const ConfigFile& cfg, MapSourceKind kind, MapConfig& m) {
  const bool city = isCityModelKind(kind);
  const bool geojson = kind == MapSourceKind::GeoJson;
  if (cfg.has("map.crs")) {
    if (geojson)
      cfg.fail("map.crs", "a GeoJSON source is WGS84 longitude/latitude (RFC 7946) and skyplan "
                          "chooses its metric frame (a local transverse Mercator): [map] crs does "
                          "not apply (remove it)");
    m.crs = canonicalCrsName(text::trim(cfg.getString("map.crs")));
    if (m.crs.empty()) cfg.fail("map.crs", "empty value: expected a CRS such as EPSG:28992");
    const ConfigEntry* e = cfg.find("map.crs");
    m.crs_where = cfg.name() + (e && e->line > 0 ? ":" + std::to_string(e->line) : std::string()) +
                  ": [map] crs";
  }
  if (cfg.has("map.origin")) {
    if (city)
      cfg.fail("map.origin", std::string("the world frame of a ") +
                                 (geojson ? "GeoJSON source is the local projection skyplan "
                                            "chooses"
                                          : "CityJSON source is its CRS's own coordinates") +
                                 ": [map] origin does not apply (remove it)");
    if (m.crs.empty()) cfg.fail("map.origin", "needs [map] crs (the CRS the origin is in)");
    const auto v = cfg.getDoubles("map.origin", 3);
    m.crs_origin = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (!m.crs.empty()) {
    try {
      const GeoFrame frame(m.crs, m.crs_origin);
      frame.toWgs84(Eigen::Vector3d::Zero());  // the origin must lie in the CRS's domain
    } catch (const GeoError& e) {
      cfg.fail(cfg.has("map.origin") && std::string(e.what()).find("cannot transform") !=
                                            std::string::npos
                   ? "map.origin"
                   : "map.crs",
               e.what());
    }
  }
  if (cfg.has("map.vertical_datum")) {
    m.vertical_datum = text::trim(cfg.getString("map.vertical_datum"));
    if (m.vertical_datum.empty())
      cfg.fail("map.vertical_datum", "empty value: expected a datum name such as EGM96 or NAP");
    if (!city && m.crs.empty())
      cfg.fail("map.vertical_datum", "needs [map] crs (a map without a CRS has no altitudes)");
    if (!m.crs.empty()) {
      const std::string own = GeoFrame(m.crs).verticalDatum();
      if (!own.empty() && lowerStr(own) != lowerStr(m.vertical_datum))
        cfg.fail("map.vertical_datum", "the CRS " + m.crs + " has its own vertical datum '" + own +
                                           "', not '" + m.vertical_datum + "' (remove the key)");
    }
  }
  if (cfg.has("map.ground_z")) {
    m.ground_z = cfg.getDouble("map.ground_z");
    m.ground_z_given = true;
    if (!(std::abs(m.ground_z) <= 1e5))
      cfg.fail("map.ground_z", "absurd ground height " + formatNumber(m.ground_z) +
                                   " m (more than 100 km)");
  }
  if (cfg.has("map.ground_altitude")) {
    m.ground_altitude = cfg.getDouble("map.ground_altitude");
    m.ground_altitude_given = true;
    if (!(std::abs(m.ground_altitude) <= 1e4))
      cfg.fail("map.ground_altitude", "absurd altitude " + formatNumber(m.ground_altitude) +
                                          " m (more than 10 km from sea level)");
  }
}

}  // namespace

MapConfig parseMapConfig(const ConfigFile& cfg) {
  MapConfig m;
  m.source = cfg.getStringOr("map.source", m.source);
  if (m.source.empty()) cfg.fail("map.source", "empty value: expected 'generate' or a map file");
  const std::optional<MapSourceKind> kind = mapSourceKind(m.source);
  if (!kind) {
    cfg.fail("map.source", "unknown source '" + m.source +
                               "': expected 'generate' or a file ending in .bt, .ot, .3dmap, "
                               ".map, .json, .city.json or .geojson");
  }
  if (*kind == MapSourceKind::Generate) {
    m.source = "generate";
  } else {
    m.source_path = (m.source.front() == '/') ? m.source : folderOf(cfg.name()) + m.source;
  }
  if (cfg.has("map.size")) {
    const auto v = cfg.getDoubles("map.size", 3);
    for (double d : v) {
      if (d != std::floor(d)) cfg.fail("map.size", "cell counts must be whole numbers, got " + formatNumber(d));
      if (d < 1) cfg.fail("map.size", "cell counts must be >= 1, got " + formatNumber(d));
      if (d > 1e7) cfg.fail("map.size", "cell count " + formatNumber(d) + " is absurd (more than 10^7)");
    }
    m.nx = int(v[0]);
    m.ny = int(v[1]);
    m.nz = int(v[2]);
  }
  m.resolution = cfg.getDoubleOr("map.resolution", m.resolution);
  m.resolution_given = cfg.has("map.resolution");
  if (m.resolution_given && (*kind == MapSourceKind::MovingAi3D || *kind == MapSourceKind::MovingAi2D)) {
    long long p = 0, q = 0;  // Moving AI maps are resampled exactly (MovingAiIO.h)
    if (m.resolution > 0.0 && !resolutionFraction(m.resolution, p, q))
      cfg.fail("map.resolution", "a Moving AI map is resampled exactly, so the resolution must be a "
                                 "fraction p/q with q <= 1000 (e.g. 0.25, 1.5 or 2), got " +
                                 formatNumber(m.resolution));
  }
  if (!(m.resolution > 0.0)) cfg.fail("map.resolution", "must be > 0 metres, got " + formatNumber(m.resolution));
  if (m.resolution > 1e4) cfg.fail("map.resolution", "absurd value " + formatNumber(m.resolution) + " m (more than 10 km)");
  m.density = cfg.getDoubleOr("map.density", m.density);
  if (!(m.density >= 0.0 && m.density <= 0.9))
    cfg.fail("map.density", "must be between 0 and 0.9 (a fraction, not a percentage), got " + formatNumber(m.density));
  if (cfg.has("map.seed")) {
    const long long s = cfg.getInt("map.seed");
    if (s < 0) cfg.fail("map.seed", "must be an unsigned integer, got " + std::to_string(s));
    m.seed = static_cast<std::uint64_t>(s);
  }
  std::tie(m.footprint_min, m.footprint_max) =
      readRange(cfg, "map.footprint", {m.footprint_min, m.footprint_max});
  std::tie(m.height_min, m.height_max) = readRange(cfg, "map.height", {m.height_min, m.height_max});
  m.spacing = cfg.getDoubleOr("map.spacing", m.spacing);
  if (!(m.spacing >= 0.0)) cfg.fail("map.spacing", "must be >= 0 metres, got " + formatNumber(m.spacing));
  if (m.spacing > 1e6) cfg.fail("map.spacing", "absurd value " + formatNumber(m.spacing));
  m.buffer = cfg.getDoubleOr("map.buffer", m.buffer);
  if (!(m.buffer >= 0.0)) cfg.fail("map.buffer", "must be >= 0 metres (0: no buffer), got " + formatNumber(m.buffer));
  if (m.buffer / m.resolution > 4096.0)
    cfg.fail("map.buffer", "absurd width " + formatNumber(m.buffer) + " m (more than 4096 cells)");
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
  if (!(m.mem_limit_mb > 0.0)) cfg.fail("map.mem_limit", "must be > 0 MB, got " + formatNumber(m.mem_limit_mb));
  if (m.source == "generate") {
    const double voxels = double(m.nx) * double(m.ny) * double(m.nz);
    if (voxels > double(VoxelGrid::kMaxVoxels))
      cfg.fail("map.size", "the grid would have " + formatNumber(voxels) + " voxels (limit 2^34)");
    const double mb = voxels * 2.0 / 1e6;  // grid plus the buffer transform's byte per voxel
    if (mb > m.mem_limit_mb) {
      cfg.fail("map.size", "the grid would need about " + formatNumber(std::round(mb)) +
                               " MB, more than map.mem_limit = " + formatNumber(m.mem_limit_mb) + " MB");
    }
  }
  parseCityMapKeys(cfg, m);  // storey_height, headroom, ground, lod, margin, extent (city area)
  parseGeoreferenceKeys(cfg, *kind, m);
  parseGeofenceConfig(cfg, m);  // [geofence.NAME], [airspace] (skyplan/source/Geofence.h)
  return m;
}

std::vector<ConfigNote> configWarnings(const ConfigFile& cfg) {
  std::vector<ConfigNote> out = unknownConfigKeys(cfg);
  // Which source the file chose (parseMapConfig's rules; "generate" when absent).
  const std::string source = lowerStr(cfg.has("map.source") ? cfg.find("map.source")->value
                                                            : std::string("generate"));
  // A source of no known kind (parseMapConfig refuses it) is warned about as a city model.
  const MapSourceKind chosen = mapSourceKind(source).value_or(MapSourceKind::CityJson);
  const bool generated = chosen == MapSourceKind::Generate;
  const bool octomap = chosen == MapSourceKind::OctoMap;
  const bool movingAi = chosen == MapSourceKind::MovingAi3D || chosen == MapSourceKind::MovingAi2D;
  const bool geojson = chosen == MapSourceKind::GeoJson;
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
      {{"ground_z"}, !(generated || octomap || movingAi),
       "voxel and generated maps only (a city model's ground is the one its loader finds)"},
      {{"ground_altitude"}, !geojson,
       "GeoJSON sources only (the others' heights are in their CRS's vertical datum)"},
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

}  // namespace skyplan
