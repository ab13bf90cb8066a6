#include "skyplan/city/CityModelLoader.h"

#include "city/CityIo.h"
#include "map/MapFileUtil.h"
#include "config/Text.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelChecks.h"
#include "skyplan/city/GeoJson.h"
#include "skyplan/geo/GeoFrame.h"
#include "skyplan/map/SafetyBuffer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace skyplan {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using text::lower;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Number of cells k (from 0) whose closed box [k r, (k + 1) r] meets a solid reaching up to
/// `height` above z0: k r <= height, so a roof exactly on a cell face also blocks the cell above
/// it (the invariant of docs/method.md: closed solid against closed cell).
int cellsTouchedBelow(double height, double r, int nz) {
  if (!(height >= 0.0)) return 0;
  const double n = std::floor(height / r + 1e-9) + 1.0;
  return static_cast<int>(std::min<double>(n, nz));
}

/// Number of cells k (from 0) with k r < height: the cells a terrain surface at that height
/// lies over. The ground is a surface under the grid, not a solid in it: the cell resting on it
/// stays free (docs/method.md §1, the ground plane).
int cellsBelowGround(double height, double r, int nz) {
  if (!(height > 0.0)) return 0;
  const double n = std::ceil(height / r - 1e-9);
  return static_cast<int>(std::min<double>(n, nz));
}

/// The georeference of a city map (docs/formats.md, "Coordinates"). CityJSON: the world frame
/// is the file's CRS coordinates (after its "transform"), so the offset is zero; the CRS is
/// metadata.referenceSystem, or [map] crs when the file names none (both: they must agree).
/// GeoJSON: the local transverse Mercator frame the reader chose, heights above the ground (z 0)
/// at [map] ground_altitude. `ground_z`: the ground the loader used (the grid's floor); GeoJSON
/// heights are above the ground, so its ground is z = 0.
MapGeoreference cityGeoreference(const CityModel& model, const MapConfig& config, double ground_z,
                                 std::vector<std::string>& warnings) {
  MapGeoreference g;
  const std::string& name = model.source;
  if (!model.local_crs.empty()) {  // GeoJSON
    g.crs = model.local_crs;
    g.offset = Eigen::Vector3d(0.0, 0.0, config.ground_altitude);
    g.ground_z = 0.0;
    g.vertical_datum = config.vertical_datum.empty() ? "EGM96" : config.vertical_datum;
    g.origin = name + ": the local projection of the GeoJSON footprints";
    return g;
  }
  const std::string file_crs = canonicalCrsName(model.crs);
  if (!file_crs.empty() && !config.crs.empty() && file_crs != config.crs)
    city_detail::fail(name, "metadata.referenceSystem is '" + model.crs + "' (" + file_crs +
                                "), but " + config.crs_where + " = " + config.crs +
                                ": remove [map] crs or correct it");
  if (file_crs.empty() && config.crs.empty()) return g;
  g.crs = file_crs.empty() ? config.crs : file_crs;
  g.origin = file_crs.empty() ? config.crs_where : name + ": CityJSON metadata.referenceSystem";
  g.ground_z = ground_z;
  try {
    const GeoFrame frame(g.crs);
    const std::string own = frame.verticalDatum();
    if (!own.empty() && !config.vertical_datum.empty() &&
        lower(own) != lower(config.vertical_datum))
      city_detail::fail(name, "the CRS " + g.crs + " has its own vertical datum '" + own +
                                  "', not [map] vertical_datum = '" + config.vertical_datum + "'");
    g.vertical_datum = !own.empty() ? own
                       : !config.vertical_datum.empty() ? config.vertical_datum
                                                        : "EGM96";
  } catch (const GeoError& e) {
    // A file's CRS that PROJ does not know leaves the map in its own frame only: it still plans,
    // and every WGS84 input or output says it has no CRS.
    warnings.push_back(g.origin + ": " + e.what() + "; the map has no WGS84 positions");
    return MapGeoreference{};
  }
  return g;
}

}  // namespace

bool isCityModelSource(const std::string& path) {
  const std::string low = lower(path);
  return endsWith(low, ".json") || endsWith(low, ".geojson");
}

CityModel readCityModelFile(const std::string& path, const CityReadOptions& options) {
  return detail::guardAllocation(path, "city model", [&] {
    const nlohmann::json doc = [&] {
      const std::string text = city_detail::readWholeFile(path, options.mem_limit_mb);
      return city_detail::parseJson(text, path, options.mem_limit_mb);
    }();  // the text is freed before the buildings are read
    if (endsWith(lower(path), ".geojson")) return city_detail::readGeoJsonDocument(doc, path, options);
    // .json: CityJSON unless the top-level "type" says GeoJSON.
    if (doc.is_object()) {
      const auto t = doc.find("type");
      if (t != doc.end() && t->is_string() &&
          (t->get<std::string>() == "FeatureCollection" || t->get<std::string>() == "Feature"))
        return city_detail::readGeoJsonDocument(doc, path, options);
    }
    return city_detail::readCityJsonDocument(doc, path, options);
  });
}

void parseCityMapKeys(const ConfigFile& cfg, MapConfig& m) {
  // level_height; storey_height is its older name, accepted as equal (both: they must agree).
  const std::string level_key = cfg.has("map.level_height") ? "map.level_height" : "map.storey_height";
  m.storey_height = cfg.getDoubleOr(level_key, m.storey_height);
  if (!(m.storey_height > 0.0 && m.storey_height <= 100.0))
    cfg.fail(level_key, "must be in (0, 100] metres, got " + formatFixed(m.storey_height, 2));
  if (cfg.has("map.level_height") && cfg.has("map.storey_height") &&
      cfg.getDouble("map.storey_height") != m.storey_height)
    cfg.fail("map.storey_height", "is the older name of level_height, which is also given with "
                                  "another value; keep one");
  m.max_height = cfg.getDoubleOr("map.max_height", m.max_height);
  if (!(m.max_height > 0.0 && m.max_height <= 1e5))
    cfg.fail("map.max_height", "must be in (0, 100000] metres, got " + formatFixed(m.max_height, 2));
  if (cfg.has("map.height_key")) {
    m.height_key = cfg.getString("map.height_key");
    if (m.height_key.empty() || m.height_key.find_first_of(" \t") != std::string::npos)
      cfg.fail("map.height_key", "expected the name of a GeoJSON property, got '" +
                                     m.height_key + "'");
  }
  if (cfg.has("map.missing_height")) {
    const std::string v = lower(cfg.getString("map.missing_height"));
    double metres = 0.0;
    if (v == "error" || v == "skip") {
      m.missing_height = v;
    } else if (parseFiniteDouble(v, metres)) {
      if (!(metres > 0.0 && metres <= m.max_height))
        cfg.fail("map.missing_height", "a height must be in (0, max_height = " +
                                           formatFixed(m.max_height, 2) + "] metres, got " + v);
      m.missing_height = "metres";
      m.missing_height_metres = metres;
    } else {
      cfg.fail("map.missing_height", "expected 'error', 'skip' or a height in metres, got '" +
                                         v + "'");
    }
  }
  m.headroom = cfg.getDoubleOr("map.headroom", m.headroom);
  if (!(m.headroom >= 0.0 && m.headroom <= 1e4))
    cfg.fail("map.headroom", "must be in [0, 10000] metres, got " + formatFixed(m.headroom, 2));
  m.margin = cfg.getDoubleOr("map.margin", m.margin);
  if (!(m.margin >= 0.0 && m.margin <= 1e5))
    cfg.fail("map.margin", "must be in [0, 100000] metres, got " + formatFixed(m.margin, 2));
  m.lod = cfg.getDoubleOr("map.lod", m.lod);
  if (!(m.lod >= 0.0 && m.lod <= 4.0))
    cfg.fail("map.lod", "must be 0 (highest LOD1/LOD2) or a LOD such as 1, 1.2, 2.2; got " +
                            formatFixed(m.lod, 1));
  if (cfg.has("map.extent")) {
    m.extent = lower(cfg.getString("map.extent"));
    if (m.extent != "file" && m.extent != "buildings")
      cfg.fail("map.extent", "expected 'file' or 'buildings', got '" + m.extent + "'");
  }
  if (cfg.has("map.ground")) {
    m.ground = lower(cfg.getString("map.ground"));
    if (m.ground != "auto" && m.ground != "terrain" && m.ground != "lowest")
      cfg.fail("map.ground", "expected 'auto', 'terrain' or 'lowest', got '" + m.ground + "'");
  }
}

UrbanMap buildCityMap(const CityModel& model, const MapConfig& config, CityMapReport* report) {
  const auto t0 = Clock::now();
  checkCityModel(model, config);  // refusals naming the object (CityModelChecks.h)
  const std::string& name = model.source;
  if (model.buildings.empty()) city_detail::fail(name, "no buildings");
  const double r = config.resolution;
  if (!(r > 0.0) || !std::isfinite(r))
    throw GridError("resolution must be a positive number of metres");

  // 1. Extent: the file's (or the buildings') xy box plus the margin, snapped down to the
  // resolution's lattice.
  const Eigen::Vector3d lo = model.min(), hi = model.max();
  Eigen::Vector3d elo = lo, ehi = hi;
  if (config.extent == "file" && model.extent_min.allFinite() && model.extent_max.allFinite()) {
    elo = elo.cwiseMin(model.extent_min);
    ehi = ehi.cwiseMax(model.extent_max);
  }
  ColumnGrid cols;
  cols.resolution = r;
  cols.x0 = std::floor((elo.x() - config.margin) / r) * r;
  cols.y0 = std::floor((elo.y() - config.margin) / r) * r;
  const double nxd = std::ceil((ehi.x() + config.margin - cols.x0) / r);
  const double nyd = std::ceil((ehi.y() + config.margin - cols.y0) / r);
  if (nxd > 1e7 || nyd > 1e7)
    city_detail::fail(name, "extent " + formatFixed(ehi.x() - elo.x(), 0) + " x " + formatFixed(ehi.y() - elo.y(), 0) +
                                " m is too large for resolution " + formatFixed(r, 3) + " m");
  cols.nx = std::max(1, static_cast<int>(nxd));
  cols.ny = std::max(1, static_cast<int>(nyd));

  // 2. Ground mode, and the memory guard before anything large is allocated: the grid, the
  // buffer transform's byte per voxel, and the surface model's 16 bytes per column. The grid's
  // height is bounded by the lowest point the ground can have (the lowest building base, or the
  // lowest terrain vertex).
  std::string ground_mode = config.ground;
  if (ground_mode == "terrain" && model.terrain.empty())
    city_detail::fail(name, "[map] ground = terrain, but the file has no terrain (TINRelief)");
  if (ground_mode == "auto") ground_mode = model.terrain.empty() ? "lowest" : "terrain";
  const double top = hi.z();
  double z_lowest = lo.z();
  if (ground_mode == "terrain")
    for (const auto& poly : model.terrain)
      for (const auto& ring : poly.rings)
        for (const auto& v : ring) z_lowest = std::min(z_lowest, v.z());
  auto layers = [&](double z0) {
    const double n = std::ceil((top + config.headroom - z0) / r - 1e-9);
    return std::max(1, static_cast<int>(std::min(n, 1e7)));
  };
  {
    const int nz_max = layers(z_lowest);
    const double voxels = double(cols.nx) * double(cols.ny) * double(nz_max);
    const double mb = (voxels * 2.0 + double(cols.nx) * double(cols.ny) * 16.0) / 1e6;
    if (voxels > double(VoxelGrid::kMaxVoxels) || mb > config.mem_limit_mb) {
      std::ostringstream s;
      s << "a " << cols.nx << "x" << cols.ny << "x" << nz_max << " grid at " << r
        << " m would need about " << std::llround(mb) << " MB, more than map.mem_limit = "
        << config.mem_limit_mb << " MB (use a coarser resolution)";
      city_detail::fail(name, s.str());
    }
  }

  // 3. Surface model.
  const auto t_raster = Clock::now();
  SurfaceModel sm = rasteriseCityModel(model, cols);
  const double raster_seconds = secondsSince(t_raster);

  // 4. Ground: the terrain's lowest point over the grid, or the lowest building base.
  std::vector<std::string> warnings = model.warnings;
  double z0 = lo.z();
  bool use_terrain = false;
  if (ground_mode == "terrain") {
    double gmin = std::numeric_limits<double>::infinity();
    for (float g : sm.ground)
      if (!std::isnan(g)) gmin = std::min(gmin, static_cast<double>(g));
    if (std::isfinite(gmin)) {
      z0 = gmin;
      use_terrain = true;
    } else {
      warnings.push_back(name + ": the terrain does not cover the buildings' extent; ground = "
                                "lowest building base");
    }
  }
  const int nz = layers(z0);

  // 5. Voxels: building columns from the ground to the roof. They are written into the box of
  // cells that holds every obstacle plus the buffer's reach (and one cell), the buffer is made
  // in that box, and the box is copied into the grid: every buffer cell lies within the box, so
  // the result equals buffering the whole grid, at a fraction of the cost when the file's
  // extent is much larger than its buildings.
  const auto t_voxel = Clock::now();
  VoxelGrid grid(cols.nx, cols.ny, nz, r, Eigen::Vector3d(cols.x0, cols.y0, z0), Voxel::Free);
  const std::size_t slice = cols.size();
  std::vector<int> column_top(slice, 0);  // obstacle cells per column
  int bi0 = cols.nx, bj0 = cols.ny, bi1 = -1, bj1 = -1, bk1 = 0;
  for (int j = 0; j < cols.ny; ++j)
    for (int i = 0; i < cols.nx; ++i) {
      const std::size_t c = cols.index(i, j);
      if (!sm.hasBuilding(c)) continue;
      const int k1 = cellsTouchedBelow(static_cast<double>(sm.top[c]) - z0, r, nz);
      column_top[c] = k1;
      if (k1 == 0) continue;
      bi0 = std::min(bi0, i);
      bi1 = std::max(bi1, i);
      bj0 = std::min(bj0, j);
      bj1 = std::max(bj1, j);
      bk1 = std::max(bk1, k1);
    }
  const auto obstacle = static_cast<std::uint8_t>(Voxel::Obstacle);
  double voxel_seconds = 0.0;
  double buffer_seconds = 0.0;
  if (bi1 >= 0) {
    const int pad = static_cast<int>(std::ceil(config.buffer / r)) + 1;
    const int i0 = std::max(0, bi0 - pad), i1 = std::min(cols.nx - 1, bi1 + pad);
    const int j0 = std::max(0, bj0 - pad), j1 = std::min(cols.ny - 1, bj1 + pad);
    const int k1 = std::min(nz, bk1 + pad);
    const int bx = i1 - i0 + 1, by = j1 - j0 + 1;
    VoxelGrid box(bx, by, k1, r, grid.origin() + Eigen::Vector3d(i0 * r, j0 * r, 0.0),
                  Voxel::Free);
    std::uint8_t* bcells = box.data();
    const std::size_t bslice = static_cast<std::size_t>(bx) * static_cast<std::size_t>(by);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const int top_k = column_top[cols.index(i, j)];
        const std::size_t bc = box.index(i - i0, j - j0, 0);
        for (int k = 0; k < top_k; ++k) bcells[static_cast<std::size_t>(k) * bslice + bc] = obstacle;
      }
    voxel_seconds = secondsSince(t_voxel);
    const auto t_buffer = Clock::now();
    applySafetyBuffer(box, config.buffer);
    for (int k = 0; k < k1; ++k)
      for (int j = j0; j <= j1; ++j)
        std::copy_n(bcells + box.index(0, j - j0, k), bx, grid.data() + grid.index(i0, j, k));
    buffer_seconds = secondsSince(t_buffer);
  } else {
    voxel_seconds = secondsSince(t_voxel);
  }
  std::uint8_t* cells = grid.data();

  // 6. The terrain below its surface is obstacle, after the buffer (the ground makes none).
  const auto t_terrain = Clock::now();
  if (use_terrain) {
    for (std::size_t c = 0; c < slice; ++c) {
      if (std::isnan(sm.ground[c])) continue;
      const int k1 = cellsBelowGround(static_cast<double>(sm.ground[c]) - z0, r, nz);
      for (int k = 0; k < k1; ++k) cells[static_cast<std::size_t>(k) * slice + c] = obstacle;
    }
  }
  buffer_seconds += secondsSince(t_terrain);

  // 7. Blocks, counts and the height range (per Building, its parts together).
  UrbanMap map;
  map.config = config;
  map.buildings.reserve(model.buildings.size());
  std::map<std::string, std::pair<double, double>> ranges;  // building id -> (base, roof)
  for (const auto& b : model.buildings) {
    Building blk;
    blk.x0 = b.min.x();
    blk.y0 = b.min.y();
    blk.x1 = b.max.x();
    blk.y1 = b.max.y();
    blk.base = b.min.z();
    blk.top = b.max.z();
    map.buildings.push_back(blk);
    const std::string key = b.type == "BuildingPart" && !b.parent.empty() ? b.parent : b.id;
    auto it = ranges.find(key);
    if (it == ranges.end()) {
      ranges.emplace(key, std::make_pair(b.min.z(), b.max.z()));
    } else {
      it->second.first = std::min(it->second.first, b.min.z());
      it->second.second = std::max(it->second.second, b.max.z());
    }
  }
  double hmin = std::numeric_limits<double>::infinity(), hmax = 0.0;
  for (const auto& [id, zr] : ranges) {
    hmin = std::min(hmin, zr.second - zr.first);
    hmax = std::max(hmax, zr.second - zr.first);
  }
  map.density = double(sm.covered_columns) / double(slice);
  map.grid = std::move(grid);
  map.warnings = warnings;

  std::ostringstream d;
  d << model.format << " " << city_detail::baseName(name);
  if (!model.crs.empty()) d << " (" << model.crs << ")";
  d << ": " << model.building_count << " buildings";
  if (model.part_count > 0) d << " (" << model.part_count << " parts)";
  d << ", z " << formatFixed(lo.z(), 2) << ".." << formatFixed(top, 2) << " m, heights " << formatFixed(hmin, 2) << ".."
    << formatFixed(hmax, 2) << " m; ground = "
    << (use_terrain ? "terrain" : "lowest building base") << "; origin (" << formatFixed(cols.x0, 3)
    << ", " << formatFixed(cols.y0, 3) << ", " << formatFixed(z0, 3) << "); " << cols.nx << "x" << cols.ny << "x"
    << nz << " cells at " << r << " m";
  if (model.skipped_geometries > 0)
    d << "; " << model.skipped_geometries << " geometries skipped";
  map.description = d.str();
  map.georef = cityGeoreference(model, config, z0, map.warnings);
  if (model.format == "GeoJSON" && !config.ground_altitude_given)
    map.description += "; ground altitude 0 m assumed (altitudes AMSL = AGL; [map] ground_altitude "
                       "gives it)";
  map.build_seconds = secondsSince(t0);

  if (report != nullptr) {
    report->file = name;
    report->format = model.format;
    report->crs = model.crs;
    report->buildings = model.building_count;
    report->parts = model.part_count;
    report->blocks = model.buildings.size();
    report->skipped_geometries = model.skipped_geometries;
    report->z_min = lo.z();
    report->z_max = top;
    report->height_min = hmin;
    report->height_max = hmax;
    report->origin = map.grid.origin();
    report->ground = use_terrain ? "terrain" : "lowest building base";
    report->projection = model.projection;
    report->projection_scale_error = model.projection_scale_error;
    report->surface = std::move(sm);
    report->raster_seconds = raster_seconds;
    report->voxel_seconds = voxel_seconds;
    report->buffer_seconds = buffer_seconds;
    report->warnings = warnings;
  }
  return map;
}

UrbanMap loadCityModel(const MapConfig& config, CityMapReport* report) {
  const auto t0 = Clock::now();
  const std::string path = config.source_path.empty() ? config.source : config.source_path;
  const CityReadOptions options = cityReadOptions(config);
  const CityModel model = readCityModelFile(path, options);
  const double read_seconds = secondsSince(t0);
  UrbanMap map = buildCityMap(model, config, report);
  if (!model.projection.empty()) map.description += "; " + model.projection;
  map.build_seconds = secondsSince(t0);
  if (report != nullptr) report->read_seconds = read_seconds;
  return map;
}

}  // namespace skyplan
