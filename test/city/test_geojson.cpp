// GeoJSON footprints: heights, building:levels, holes, skipped features, the projection's
// distances against the WGS84 ellipsoid, and bad input.

#include "skyplan/city/CityModelLoader.h"
#include "skyplan/city/GeoJson.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace skyplan {
namespace {

const std::string kCityData = SKYPLAN_CITY_TEST_DATA_DIR;

// footprints.geojson (made for this test, near Delft, lon 4.3571 lat 52.0116) holds, in metres
// east/north of that corner (converted with the WGS84 radii of curvature there):
//   rect       20 x 10 m rectangle, height 15
//   ell        L-shape (40,0)-(60,0)-(60,8)-(48,8)-(48,20)-(40,20), building:levels "4"
//   courtyard  MultiPolygon: 30 x 30 m square with a 10 x 10 m hole, height "9 m", and a
//              6 x 6 m square
//   lamp       a Point (skipped), shed: no height (skipped).

double ringArea(const std::vector<Eigen::Vector3d>& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& u = ring[i];
    const auto& v = ring[(i + 1) % ring.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return std::abs(a) / 2.0;
}

const CityBuilding& byId(const CityModel& m, const std::string& id) {
  for (const auto& b : m.buildings)
    if (b.id == id) return b;
  throw std::runtime_error("no building " + id);
}

TEST(GeoJson, FootprintsHeightsAndSkippedFeatures) {
  CityReadOptions opt;
  opt.storey_height = 3.0;
  opt.missing_height = MissingHeight::Skip;  // 'shed' has no height
  const CityModel m = readGeoJson(kCityData + "/footprints.geojson", opt);
  EXPECT_EQ(m.format, "GeoJSON");
  ASSERT_EQ(m.buildings.size(), 4u);  // rect, ell, courtyard#0, courtyard#1
  EXPECT_EQ(m.skipped_geometries, 2u);
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_NE(m.warnings[0].find("'lamp': geometry type 'Point'"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[1].find("1 of 4 footprint feature(s) have no height"), std::string::npos)
      << m.warnings[1];
  EXPECT_NE(m.warnings[1].find("'shed'"), std::string::npos) << m.warnings[1];
  EXPECT_DOUBLE_EQ(byId(m, "rect").max.z(), 15.0);
  EXPECT_DOUBLE_EQ(byId(m, "rect").min.z(), 0.0);
  EXPECT_DOUBLE_EQ(byId(m, "ell").max.z(), 12.0);  // 4 levels x 3 m
  EXPECT_DOUBLE_EQ(byId(m, "courtyard#0").max.z(), 9.0);
  ASSERT_EQ(byId(m, "courtyard#0").polygons[0].rings.size(), 2u);  // outer ring + hole

  // Distances in the projected frame against the ellipsoid: the file was made with the local
  // radii of curvature, exact to about 1e-5 relative over 70 m (the change of cos(lat) across
  // it), and the projection's scale error over 70 m is ~1e-10: 1 cm covers both with margin.
  const auto& rect = byId(m, "rect").polygons[0].rings[0];
  ASSERT_EQ(rect.size(), 4u);
  EXPECT_NEAR((rect[1] - rect[0]).norm(), 20.0, 0.01);
  EXPECT_NEAR((rect[2] - rect[1]).norm(), 10.0, 0.01);
  EXPECT_NEAR(ringArea(rect), 200.0, 0.2);
  EXPECT_NEAR(ringArea(byId(m, "ell").polygons[0].rings[0]), 256.0, 0.3);
  // East is +x, north is +y.
  EXPECT_NEAR(rect[1].x() - rect[0].x(), 20.0, 0.01);
  EXPECT_NEAR(rect[2].y() - rect[1].y(), 10.0, 0.01);
  // The stated accuracy: tmerc's scale error ~ d^2 / (2 R^2) at d ~ 40 m from the central
  // meridian is ~2e-11; anything above 1e-8 would mean a wrong projection.
  EXPECT_LT(m.projection_scale_error, 1e-8);
  EXPECT_NE(m.projection.find("transverse Mercator"), std::string::npos) << m.projection;
}

TEST(GeoJson, FootprintAreaOnTheGrid) {
  MapConfig cfg;
  cfg.source = cfg.source_path = kCityData + "/footprints.geojson";
  cfg.resolution = 0.25;
  cfg.buffer = 0.5;
  cfg.missing_height = "skip";  // 'shed' has no height
  CityMapReport rep;
  const UrbanMap map = loadCityModel(cfg, &rep);
  EXPECT_EQ(rep.buildings, 4u);
  EXPECT_DOUBLE_EQ(map.grid.origin().z(), 0.0);
  EXPECT_DOUBLE_EQ(rep.height_max, 15.0);
  EXPECT_DOUBLE_EQ(rep.height_min, 9.0);
  EXPECT_NE(map.description.find("transverse Mercator"), std::string::npos);
  const double r = cfg.resolution;
  // Expected areas and outline lengths (metres): rect 200 / 60, ell 256 / 96,
  // courtyard 800 / 160 (outer 120 + hole 40), small square 36 / 24.
  const double area[] = {200.0, 256.0, 800.0, 36.0}, perimeter[] = {60.0, 96.0, 160.0, 24.0};
  for (std::size_t b = 0; b < 4; ++b) {
    const double cells = static_cast<double>(rep.surface.footprint_cells[b]) * r * r;
    // Misclassified area lies in cells the outline cuts: within r / sqrt(2) of it.
    EXPECT_NEAR(cells, area[b], std::sqrt(2.0) * perimeter[b] * r + M_PI * r * r / 2.0)
        << map.buildings.size() << " building " << b;
  }
  // The rect's column top is 15 m: 60 cells of 0.25 m.
  const auto& rect = rep.surface;
  std::size_t tall = 0;
  for (float t : rect.top) tall += (t == 15.0f) ? 1 : 0;
  EXPECT_EQ(tall, rep.surface.footprint_cells[0]);
}

std::string errorOf(const std::string& text) {
  try {
    parseGeoJson(text, "bad.geojson");
  } catch (const MapError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GeoJsonErrors, BadInput) {
  EXPECT_NE(errorOf("{\"type\": ").find("bad.geojson: invalid JSON"), std::string::npos);
  EXPECT_NE(errorOf(R"({"type": "Topology"})").find("not a GeoJSON FeatureCollection"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"type": "FeatureCollection", "features": []})").find("no buildings"),
            std::string::npos);
  // Projected (RD) coordinates instead of lon/lat.
  const std::string rd = R"({"type": "Feature", "properties": {"height": 5},
    "geometry": {"type": "Polygon", "coordinates": [[[85000, 447000], [85010, 447000],
    [85010, 447010], [85000, 447000]]]}})";
  EXPECT_NE(errorOf(rd).find("is not WGS84 longitude/latitude"), std::string::npos) << errorOf(rd);
  const std::string crs = R"({"type": "FeatureCollection",
    "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::28992"}},
    "features": []})";
  EXPECT_NE(errorOf(crs).find("unsupported \"crs\""), std::string::npos);
  const std::string no_coords = R"({"type": "Feature", "properties": {"height": 5},
    "geometry": {"type": "Polygon"}})";
  EXPECT_NE(errorOf(no_coords).find("without \"coordinates\""), std::string::npos);
  // A lone Point feature: skipped, so no buildings.
  const std::string point = R"({"type": "Feature", "properties": {"height": 5},
    "geometry": {"type": "Point", "coordinates": [4.3, 52.0]}})";
  EXPECT_NE(errorOf(point).find("1 feature(s) skipped"), std::string::npos) << errorOf(point);
}

TEST(GeoJsonErrors, JsonFileDispatchByType) {
  CityReadOptions skip;
  skip.missing_height = MissingHeight::Skip;
  EXPECT_EQ(readCityModelFile(kCityData + "/footprints.geojson", skip).format, "GeoJSON");
  // A .json file with GeoJSON content (a "crs" member, with its own "type", first) is read as
  // GeoJSON, by its top-level "type".
  const std::string path = std::string(SKYPLAN_BINARY_DIR) + "/city_dispatch_test.json";
  {
    std::ofstream out(path);
    out << R"({"crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}},
      "type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"height": 4},
      "geometry": {"type": "Polygon", "coordinates": [[[4.35, 52.0], [4.3501, 52.0],
      [4.3501, 52.0001], [4.35, 52.0001], [4.35, 52.0]]]}}]})";
  }
  const CityModel m = readCityModelFile(path);
  EXPECT_EQ(m.format, "GeoJSON");
  EXPECT_EQ(m.buildings.size(), 1u);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace skyplan
