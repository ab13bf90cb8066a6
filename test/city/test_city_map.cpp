// Surface model and voxel map of city models: polygon rasterisation, footprint areas against
// polygon areas, roof heights, the grid's frame, terrain, and config keys.

#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/city/SurfaceModel.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string>

namespace skyplan {
namespace {

const std::string kData = SKYPLAN_DATA_DIR;
const std::string kCityData = SKYPLAN_CITY_TEST_DATA_DIR;

CityPolygon square(double x0, double y0, double x1, double y1, double z) {
  return CityPolygon{{{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}}}};
}

std::size_t countCells(const CityPolygon& p, const ColumnGrid& g) {
  std::size_t n = 0;
  rasterisePolygon(p, g, [&](std::size_t, double, double) { ++n; });
  return n;
}

// Closed polygon against closed squares: an aligned outline also covers the columns that only
// touch it, and a hole frees only the columns that lie strictly inside it.
TEST(SurfaceModel, AlignedSquareWithHoleCoversEveryColumnItTouches) {
  ColumnGrid g;
  g.nx = g.ny = 40;
  g.resolution = 0.5;
  CityPolygon p = square(1.0, 2.0, 11.0, 8.0, 3.0);  // touches columns 1..22 x 3..16
  p.rings.push_back(square(4.0, 4.0, 7.0, 6.0, 3.0).rings[0]);  // strictly inside: 4 x 2 columns
  EXPECT_EQ(countCells(p, g), 22u * 14u - 8u);
  // A wall (vertical polygon) on the face y = 1 covers the columns on both sides of it.
  const CityPolygon wall{{{{1, 1, 0}, {5, 1, 0}, {5, 1, 4}, {1, 1, 4}}}};
  EXPECT_EQ(countCells(wall, g), 10u * 2u);
  // Clipping: a polygon partly outside the grid counts only the inside cells.
  EXPECT_EQ(countCells(square(-5.0, -5.0, 1.0, 1.0, 0.0), g), 9u);
  // Far-away and huge polygons (a terrain reaching beyond the grid) neither overflow nor miss.
  EXPECT_EQ(countCells(square(1e30, 1e30, 2e30, 2e30, 0.0), g), 0u);
  EXPECT_EQ(countCells(square(-1e30, -1e30, 1e30, 1e30, 0.0), g), 40u * 40u);
}

TEST(SurfaceModel, SlopedPlaneIsBoundedOverEachSquare) {
  ColumnGrid g;
  g.nx = g.ny = 8;
  g.resolution = 1.0;
  // z = 2 + 0.5 x over [0, 8] x [0, 8]: over column i it spans [2 + 0.5 i, 2 + 0.5 (i + 1)].
  const CityPolygon roof{{{{0, 0, 2}, {8, 0, 6}, {8, 8, 6}, {0, 8, 2}}}};
  std::size_t n = 0;
  rasterisePolygon(roof, g, [&](std::size_t c, double lo, double hi) {
    const double x0 = static_cast<double>(c % 8);
    EXPECT_NEAR(lo, 2.0 + 0.5 * x0, 1e-12);
    EXPECT_NEAR(hi, 2.5 + 0.5 * x0, 1e-12);
    ++n;
  });
  EXPECT_EQ(n, 64u);
}

/// Area (shoelace, xy projection) and boundary length of the union of a building's upward
/// faces, from the raw triangles/polygons: edges used by one upward face only are the outline.
struct Outline {
  double area = 0.0, perimeter = 0.0;
};

Outline upwardOutline(const CityBuilding& b) {
  Outline o;
  std::map<std::pair<std::tuple<double, double>, std::tuple<double, double>>, int> edges;
  for (const auto& poly : b.polygons) {
    const auto& ring = poly.rings[0];
    double a = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const auto& u = ring[i];
      const auto& v = ring[(i + 1) % ring.size()];
      a += u.x() * v.y() - v.x() * u.y();
    }
    a *= 0.5;
    if (std::abs(a) < 1e-9) continue;  // vertical
    // Upward faces: the roof. A closed LOD1 solid has a roof and a floor of the same area.
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const auto& u = ring[i];
      const auto& v = ring[(i + 1) % ring.size()];
      n.z() += (u.x() - v.x()) * (u.y() + v.y());
    }
    const bool top = ring[0].z() > 0.5 * (b.min.z() + b.max.z());
    if (!top) continue;
    o.area += std::abs(a);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      auto p = std::make_tuple(ring[i].x(), ring[i].y());
      auto q = std::make_tuple(ring[(i + 1) % ring.size()].x(), ring[(i + 1) % ring.size()].y());
      if (q < p) std::swap(p, q);
      ++edges[{p, q}];
    }
  }
  for (const auto& [e, count] : edges)
    if (count == 1)
      o.perimeter += std::hypot(std::get<0>(e.second) - std::get<0>(e.first),
                                std::get<1>(e.second) - std::get<1>(e.first));
  return o;
}

TEST(CityMap, DelftFootprintAreaOfKnownBuildingsMatchesTheirPolygons) {
  const CityModel m = readCityJson(kData + "/delft.json");
  for (double r : {1.0, 0.5, 0.25}) {
    ColumnGrid g;  // the surface model alone: footprints need no voxels
    g.resolution = r;
    g.x0 = std::floor(m.min().x());
    g.y0 = std::floor(m.min().y());
    g.nx = static_cast<int>(std::ceil((m.max().x() - g.x0) / r));
    g.ny = static_cast<int>(std::ceil((m.max().y() - g.y0) / r));
    const SurfaceModel sm = rasteriseCityModel(m, g);
    int checked = 0;
    for (std::size_t b = 0; b < m.buildings.size(); ++b) {
      // The Delft LOD1 solids have flat roofs: the faces above mid-height are the roof.
      const Outline o = upwardOutline(m.buildings[b]);
      if (o.area < 50.0) continue;
      const double cells = static_cast<double>(sm.footprint_cells[b]) * r * r;
      // Every column the footprint meets is covered, so the covered area is at least the
      // footprint's; the extra columns are those the outline touches, within sqrt(2) r of it:
      // at most perimeter * sqrt(2) r plus the corner caps, 2 pi r^2.
      const double tol = std::sqrt(2.0) * o.perimeter * r + 2.0 * M_PI * r * r;
      EXPECT_GE(cells, o.area - 1e-6) << m.buildings[b].id << " at r = " << r;
      EXPECT_LE(cells, o.area + tol) << m.buildings[b].id << " at r = " << r;
      ++checked;
    }
    EXPECT_GT(checked, 50);
  }
}

TEST(CityMap, DelftMapFrameCountsAndHeights) {
  MapConfig cfg;
  cfg.source = cfg.source_path = kData + "/delft.json";
  cfg.resolution = 1.0;
  cfg.buffer = 1.0;
  cfg.headroom = 20.0;
  CityMapReport rep;
  const UrbanMap map = loadCityModel(cfg, &rep);
  const CityModel m = readCityJson(kData + "/delft.json");
  EXPECT_EQ(rep.buildings, 160u);
  EXPECT_EQ(map.buildings.size(), 160u);
  // Origin: the file's minimum corner (metadata.geographicalExtent: 84616.468, 447422.999)
  // snapped down to the 1 m lattice, z = the lowest building base.
  EXPECT_DOUBLE_EQ(map.grid.origin().x(), 84616.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().y(), 447422.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().z(), m.min().z());
  EXPECT_EQ(rep.ground, "lowest building base");
  EXPECT_GE(map.grid.maxCorner().x(), 85140.839);  // the extent's maximum corner
  EXPECT_LT(map.grid.maxCorner().x(), 85140.839 + 1.0);
  EXPECT_GE(map.grid.maxCorner().y(), 447750.636);
  EXPECT_LT(map.grid.maxCorner().y(), 447750.636 + 1.0);
  // extent = buildings: the buildings' box only (a smaller grid that still holds them all).
  MapConfig tight = cfg;
  tight.extent = "buildings";
  const UrbanMap small = loadCityModel(tight);
  EXPECT_DOUBLE_EQ(small.grid.origin().x(), std::floor(m.min().x()));
  EXPECT_DOUBLE_EQ(small.grid.origin().y(), std::floor(m.min().y()));
  EXPECT_GE(small.grid.maxCorner().x(), m.max().x());
  EXPECT_GE(small.grid.maxCorner().y(), m.max().y());
  EXPECT_LT(small.grid.size(), map.grid.size());
  EXPECT_EQ(small.grid.counts().obstacle, map.grid.counts().obstacle);
  EXPECT_GE(map.grid.maxCorner().z(), m.max().z() + 20.0 - 1e-9);
  EXPECT_LT(map.grid.maxCorner().z(), m.max().z() + 20.0 + 1.0);
  EXPECT_DOUBLE_EQ(rep.z_min, m.min().z());
  EXPECT_DOUBLE_EQ(rep.z_max, m.max().z());
  EXPECT_GT(rep.height_min, 0.0);
  EXPECT_LE(rep.height_max, m.max().z() - m.min().z());
  EXPECT_NE(map.description.find("160 buildings"), std::string::npos) << map.description;
  // Every obstacle column reaches exactly its roof: the highest obstacle cell of the grid holds
  // the highest roof, the layer above it is free or buffer.
  int top_k = -1;
  for (int k = 0; k < map.grid.nz(); ++k)
    for (int j = 0; j < map.grid.ny() && top_k < k; ++j)
      for (int i = 0; i < map.grid.nx(); ++i)
        if (map.grid.at(i, j, k) == Voxel::Obstacle) {
          top_k = k;
          break;
        }
  // The highest obstacle layer is the one whose closed box meets the highest roof.
  EXPECT_EQ(top_k, static_cast<int>(std::floor((m.max().z() - m.min().z()) / 1.0)));
  const auto counts = map.grid.counts();
  EXPECT_GT(counts.buffer, 0u);
  EXPECT_GT(map.density, 0.05);
  EXPECT_LT(map.density, 0.9);
}

TEST(CityMap, SmallFileRoofsAndColumns) {
  MapConfig cfg;
  cfg.source = cfg.source_path = kCityData + "/small.city.json";
  cfg.resolution = 0.5;
  cfg.buffer = 0.0;
  cfg.headroom = 5.0;
  CityMapReport rep;
  const UrbanMap map = loadCityModel(cfg, &rep);
  // Origin (1000, 2000, 5): the house's corner and the ground of all three blocks.
  EXPECT_DOUBLE_EQ(map.grid.origin().x(), 1000.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().y(), 2000.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().z(), 5.0);
  EXPECT_EQ(map.grid.nx(), 64);  // 32 m / 0.5
  EXPECT_EQ(map.grid.ny(), 20);  // 10 m
  EXPECT_EQ(map.grid.nz(), 34);  // (12 + 5) m / 0.5
  EXPECT_EQ(rep.buildings, 2u);
  EXPECT_EQ(rep.parts, 1u);
  EXPECT_EQ(map.buildings.size(), 3u);
  EXPECT_DOUBLE_EQ(rep.height_min, 9.0);   // the house
  EXPECT_DOUBLE_EQ(rep.height_max, 12.0);  // the block with its 4 m annex
  const SurfaceModel& sm = rep.surface;
  // House: gable roof, eaves 6 m at x = 0 and 8, ridge 9 m at x = 4: over column i (x from
  // 0.5 i to 0.5 i + 0.5) the roof peaks at the point nearest the ridge. Column 16 only touches
  // the eaves wall at x = 8.
  for (int i = 0; i <= 16; ++i) {
    const double d = i <= 7 ? 4.0 - (0.5 * i + 0.5) : 0.5 * i - 4.0;
    const double roof = 6.0 + 3.0 * (1.0 - d / 4.0);
    EXPECT_NEAR(sm.top[sm.grid.index(i, 10)], 5.0 + roof, 1e-5) << i;  // float storage
    // Column: cells k with k r <= roof are obstacle (the closed cell meets the roof), the next
    // one is free.
    const int k1 = static_cast<int>(std::floor(roof / 0.5 + 1e-9)) + 1;
    EXPECT_EQ(map.grid.at(i, 10, k1 - 1), Voxel::Obstacle) << i;
    EXPECT_EQ(map.grid.at(i, 10, k1), Voxel::Free) << i;
  }
  // Footprints, every column whose closed square meets them: house 8 x 10 m (columns 0..16 x
  // 0..19 of the 20 rows), block 10 x 6 m at x 20..30 (columns 39..60 x 0..12), annex 2 x 3 m
  // at x 30..32 (columns 59..63 x 0..6, sharing 2 x 7 columns with the block).
  std::multiset<std::size_t> cells(sm.footprint_cells.begin(), sm.footprint_cells.end());
  EXPECT_EQ(cells, (std::multiset<std::size_t>{17u * 20u, 22u * 13u, 5u * 7u}));
  EXPECT_EQ(sm.covered_columns, 17u * 20u + 22u * 13u + 5u * 7u - 2u * 7u);
  // Between the house (x < 8) and the block (x >= 20): free down to the ground.
  EXPECT_EQ(map.grid.at(28, 5, 0), Voxel::Free);
  // The annex: 4 m = 8 cells, and the ninth touches its roof.
  EXPECT_EQ(map.grid.at(61, 2, 8), Voxel::Obstacle);
  EXPECT_EQ(map.grid.at(61, 2, 9), Voxel::Free);
  EXPECT_EQ(map.grid.at(61, 8, 0), Voxel::Free);  // beside the annex (y > 3 m)
}

TEST(CityMap, TerrainIsGroundAndMakesNoBuffer) {
  // A terrain sloping from z = 0 at x = 0 to z = 4 at x = 40 (two triangles), and one 4 x 4 m
  // box standing on it at x 18..22 from z = 1.8 to z = 10.
  const std::string text = R"({"type": "CityJSON", "version": "2.0",
    "transform": {"scale": [0.01, 0.01, 0.01], "translate": [0, 0, 0]},
    "CityObjects": {
      "ground": {"type": "TINRelief", "geometry": [{"type": "CompositeSurface", "lod": "1",
                 "boundaries": [[[0, 1, 2]], [[0, 2, 3]]]}]},
      "box": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries":
        [[[[4,7,6,5]],[[8,9,10,11]],[[4,5,9,8]],[[5,6,10,9]],[[6,7,11,10]],[[7,4,8,11]]]]}]}},
    "vertices": [[0,0,0],[4000,0,400],[4000,2000,400],[0,2000,0],
                 [1800,800,180],[2200,800,180],[2200,1200,180],[1800,1200,180],
                 [1800,800,1000],[2200,800,1000],[2200,1200,1000],[1800,1200,1000]]})";
  const CityModel model = parseCityJson(text, "terrain.json");
  ASSERT_EQ(model.terrain.size(), 2u);
  MapConfig cfg;
  cfg.resolution = 1.0;
  cfg.buffer = 1.0;
  cfg.extent = "buildings";
  cfg.margin = 10.0;  // the grid reaches x 8..32, y -2..22 (the terrain covers y 0..20)
  cfg.headroom = 2.0;
  CityMapReport rep;
  const UrbanMap map = buildCityMap(model, cfg, &rep);
  EXPECT_EQ(rep.ground, "terrain");
  // The grid starts at x = 8; the terrain over each column is bounded by its highest point
  // there, and the lowest such bound is over column x 8..9: 0.9 m.
  EXPECT_NEAR(map.grid.origin().z(), 0.9, 1e-6);
  EXPECT_EQ(map.grid.nz(), 12);  // ceil((10 + 2 - 0.9) / 1)
  auto at = [&](double x, double y, int k) {
    const CellIndex c = map.grid.worldToCell(Eigen::Vector3d(x, y, map.grid.origin().z()));
    return map.grid.at(c.i, c.j, k);
  };
  // x = 30.5, y = 10.5: terrain up to 3.1 m over the column, 2.2 m above z0, so cells 0..2 are
  // ground and cell 3 is free (the ground makes no buffer).
  EXPECT_EQ(at(30.5, 10.5, 2), Voxel::Obstacle);
  EXPECT_EQ(at(30.5, 10.5, 3), Voxel::Free);
  // The box: roof 10 m = 9.1 m above z0, cells 0..9; cell 10 caps it with buffer.
  EXPECT_EQ(at(19.5, 10.5, 9), Voxel::Obstacle);
  EXPECT_EQ(at(19.5, 10.5, 10), Voxel::Buffer);
  // Column x 22..23 touches the box's face x = 22: obstacle up to the roof.
  EXPECT_EQ(at(22.5, 10.5, 5), Voxel::Obstacle);
  // Beside it (1 m away): ground below 2.3 m (cells 0, 1), buffer above it.
  EXPECT_EQ(at(23.5, 10.5, 1), Voxel::Obstacle);
  EXPECT_EQ(at(23.5, 10.5, 5), Voxel::Buffer);
  EXPECT_EQ(at(25.5, 10.5, 5), Voxel::Free);
  // Off the terrain (y < 0): no ground above z0.
  EXPECT_EQ(at(30.5, -1.5, 0), Voxel::Free);
  // ground = lowest ignores the terrain.
  cfg.ground = "lowest";
  CityMapReport low;
  const UrbanMap flat = buildCityMap(model, cfg, &low);
  EXPECT_EQ(low.ground, "lowest building base");
  EXPECT_NEAR(flat.grid.origin().z(), 1.8, 1e-9);
  // ground = terrain without a terrain is an error.
  CityModel no_terrain = model;
  no_terrain.terrain.clear();
  cfg.ground = "terrain";
  EXPECT_THROW(buildCityMap(no_terrain, cfg), MapError);
}

TEST(CityMap, ConfigKeys) {
  const ConfigFile cfg = ConfigFile::parse(
      "[map]\nsource = x.city.json\nstorey_height = 2.5\nheadroom = 30\nground = Terrain\n"
      "lod = 2.2\nmargin = 5\nextent = Buildings\n",
      "t.cfg");
  MapConfig m;
  parseCityMapKeys(cfg, m);
  EXPECT_DOUBLE_EQ(m.storey_height, 2.5);
  EXPECT_DOUBLE_EQ(m.headroom, 30.0);
  EXPECT_EQ(m.ground, "terrain");
  EXPECT_DOUBLE_EQ(m.lod, 2.2);
  EXPECT_DOUBLE_EQ(m.margin, 5.0);
  EXPECT_EQ(m.extent, "buildings");
  const char* bad[] = {"ground = sky", "headroom = -1", "storey_height = 0", "lod = 7",
                       "margin = x", "extent = world"};
  for (const char* line : bad) {
    const ConfigFile b = ConfigFile::parse(std::string("[map]\n") + line + "\n", "b.cfg");
    MapConfig mb;
    try {
      parseCityMapKeys(b, mb);
      ADD_FAILURE() << "accepted " << line;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), 2) << line;
      EXPECT_EQ(e.file(), "b.cfg");
    }
  }
  EXPECT_TRUE(isCityModelSource("a/b.city.json"));
  EXPECT_TRUE(isCityModelSource("B.GEOJSON"));
  EXPECT_FALSE(isCityModelSource("map.bt"));
}

TEST(CityMap, GridOverTheMemoryLimitIsRefusedBeforeAllocation) {
  MapConfig cfg;
  cfg.source = cfg.source_path = kData + "/delft.json";
  cfg.resolution = 0.05;  // about 10^4 x 6 x 10^3 x 600 cells
  cfg.mem_limit_mb = 100;
  try {
    loadCityModel(cfg);
    ADD_FAILURE() << "no error";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("map.mem_limit"), std::string::npos) << e.what();
  }
}

// The loader buffers only the box around the buildings (plus the buffer's reach); that must be
// the same as buffering the whole grid.
TEST(CityMap, CroppedBufferEqualsTheWholeGridBuffer) {
  for (double width : {0.5, 1.0, 2.5}) {
    MapConfig cfg;
    cfg.source = cfg.source_path = kData + "/delft.json";
    cfg.resolution = 1.0;
    cfg.buffer = width;
    const UrbanMap map = loadCityModel(cfg);
    VoxelGrid whole = map.grid;
    whole.clearBuffer();
    applySafetyBuffer(whole, width);
    EXPECT_TRUE(whole == map.grid) << "buffer " << width;
    EXPECT_GT(map.grid.counts().buffer, 0u);
  }
}

// The whole path a tool takes: data/delft.cfg -> parseMapConfig -> buildMap (which dispatches
// .json to the city loader) -> start/goal in the file's frame.
TEST(CityMap, DelftConfigThroughBuildMap) {
  ConfigFile cfg = ConfigFile::load(kData + "/delft.cfg");
  const MapConfig mc = parseMapConfig(cfg);
  const ProblemConfig pc = parseProblemConfig(cfg);
  EXPECT_TRUE(unknownMapProblemKeys(cfg).empty());
  EXPECT_EQ(mc.extent, "file");
  const UrbanMap map = buildMap(mc);
  EXPECT_EQ(map.buildings.size(), 160u);
  EXPECT_DOUBLE_EQ(map.grid.resolution(), 1.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().x(), 84616.0);
  EXPECT_DOUBLE_EQ(map.grid.origin().y(), 447422.0);
  EXPECT_NE(map.description.find("160 buildings"), std::string::npos);
  EXPECT_GT(map.grid.counts().buffer, 0u);
  EXPECT_GT(map.build_seconds, 0.0);
  // frame = source: the RD coordinates as given; the start and goal are in free air.
  const Eigen::Vector3d start = resolveProblemPoint(pc, map, pc.start);
  const Eigen::Vector3d goal = resolveProblemPoint(pc, map, pc.goal);
  EXPECT_EQ(start, pc.start);
  EXPECT_TRUE(map.grid.contains(start));
  EXPECT_TRUE(map.grid.contains(goal));
  EXPECT_NE(map.grid.atPoint(start), Voxel::Obstacle);
  EXPECT_NE(map.grid.atPoint(goal), Voxel::Obstacle);
  // frame = map: the same start as an offset from the origin.
  ProblemConfig offsets = pc;
  offsets.frame = "map";
  EXPECT_TRUE(resolveProblemPoint(offsets, map, start - map.grid.origin()).isApprox(start));
  // A bad city key in the config is an error at its line.
  cfg.set("map.ground", "water");
  EXPECT_THROW(parseMapConfig(cfg), ConfigError);
}

// LOD2 roofs (Rotterdam, MultiSurface with sloped roofs): every column top lies within the
// geometry's z range, and the highest column is close to the highest ridge: sampling a roof
// plane at cell centres misses a ridge by at most r / sqrt(2) x tan(slope), under 0.35 m for
// roofs up to 60 degrees at r = 0.25 m.
TEST(CityMap, RotterdamLod2RoofTops) {
  const CityModel m = readCityJson(kData + "/rotterdam_subset.json");
  ColumnGrid g;  // the surface model alone (the buildings span ~550 x 430 m)
  g.resolution = 0.25;
  g.x0 = std::floor(m.min().x());
  g.y0 = std::floor(m.min().y());
  g.nx = static_cast<int>(std::ceil((m.max().x() - g.x0) / g.resolution));
  g.ny = static_cast<int>(std::ceil((m.max().y() - g.y0) / g.resolution));
  const SurfaceModel sm = rasteriseCityModel(m, g);
  float highest = -1e9f;
  for (float t : sm.top) {
    if (std::isnan(t)) continue;
    EXPECT_GE(t, m.min().z() - 1e-4);  // float storage of ~20 m heights: 1e-4 m is ample
    EXPECT_LE(t, m.max().z() + 1e-4);
    highest = std::max(highest, t);
  }
  EXPECT_GT(highest, m.max().z() - 0.35);
  for (std::size_t b = 0; b < m.buildings.size(); ++b)
    EXPECT_GT(sm.footprint_cells[b], 100u) << m.buildings[b].id;  // all > 6 m^2
}

}  // namespace
}  // namespace skyplan
