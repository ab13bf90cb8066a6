// CityJSON reader: real files (Delft, Rotterdam), a small hand-made file, older versions, and
// every kind of bad input.

#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelLoader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

namespace skyplan {
namespace {

const std::string kData = SKYPLAN_DATA_DIR;
const std::string kCityData = SKYPLAN_CITY_TEST_DATA_DIR;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The z range of the vertices used by the file's Building / BuildingPart geometry, computed
/// straight from the JSON (independently of the reader).
std::pair<double, double> buildingZRange(const nlohmann::json& doc) {
  const double sz = doc.contains("transform") ? doc["transform"]["scale"][2].get<double>() : 1.0;
  const double tz =
      doc.contains("transform") ? doc["transform"]["translate"][2].get<double>() : 0.0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& j) {
    if (j.is_number_integer()) {
      const double z = doc["vertices"][j.get<std::size_t>()][2].get<double>() * sz + tz;
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    } else if (j.is_array()) {
      for (const auto& x : j) walk(x);
    }
  };
  for (const auto& [id, obj] : doc["CityObjects"].items()) {
    const std::string t = obj["type"];
    if (t != "Building" && t != "BuildingPart") continue;
    for (const auto& g : obj["geometry"]) walk(g["boundaries"]);
  }
  return {lo, hi};
}

TEST(CityJson, DelftHas160BuildingsOfLod1) {
  const CityModel m = readCityJson(kData + "/delft.json");
  EXPECT_EQ(m.building_count, 160u);
  EXPECT_EQ(m.buildings.size(), 160u);
  EXPECT_EQ(m.part_count, 0u);
  EXPECT_EQ(m.format, "CityJSON 2.0");
  EXPECT_NE(m.crs.find("7415"), std::string::npos);
  EXPECT_EQ(m.skipped_geometries, 0u);
  for (const auto& b : m.buildings) EXPECT_DOUBLE_EQ(b.lod, 1.0) << b.id;
  EXPECT_TRUE(m.terrain.empty());  // roads and land use are not terrain
}

TEST(CityJson, DelftHeightRangeMatchesTheGeometry) {
  const auto doc = nlohmann::json::parse(readText(kData + "/delft.json"));
  const auto [zlo, zhi] = buildingZRange(doc);
  const CityModel m = readCityJson(kData + "/delft.json");
  // The reader applies the same transform: equal to rounding of v * scale + translate.
  EXPECT_NEAR(m.min().z(), zlo, 1e-9);
  EXPECT_NEAR(m.max().z(), zhi, 1e-9);
  // And the file's geographicalExtent (which includes bridges etc.) contains it.
  const auto ext = doc["metadata"]["geographicalExtent"];
  EXPECT_GE(m.min().z(), ext[2].get<double>() - 1e-9);
  EXPECT_LE(m.max().z(), ext[5].get<double>() + 1e-9);
  EXPECT_GE(m.min().x(), ext[0].get<double>() - 1e-9);
  EXPECT_LE(m.max().x(), ext[3].get<double>() + 1e-9);
}

TEST(CityJson, RotterdamLod2MultiSurface) {
  const CityModel m = readCityJson(kData + "/rotterdam_subset.json");
  EXPECT_EQ(m.building_count, 16u);
  const auto doc = nlohmann::json::parse(readText(kData + "/rotterdam_subset.json"));
  const auto [zlo, zhi] = buildingZRange(doc);
  EXPECT_NEAR(m.min().z(), zlo, 1e-9);
  EXPECT_NEAR(m.max().z(), zhi, 1e-9);
  for (const auto& b : m.buildings) EXPECT_DOUBLE_EQ(b.lod, 2.0) << b.id;
}

TEST(CityJson, SmallFileLodChoicePartsAndTransform) {
  const CityModel m = readCityJson(kCityData + "/small.city.json");
  EXPECT_EQ(m.format, "CityJSON 1.1");
  EXPECT_EQ(m.building_count, 2u);  // "house" and "block" (whose part is "annex")
  EXPECT_EQ(m.part_count, 1u);
  ASSERT_EQ(m.buildings.size(), 3u);
  EXPECT_EQ(m.skipped_geometries, 0u);  // an LOD0 next to an LOD1.2 is simply not used
  for (const auto& b : m.buildings) {
    if (b.id == "house") {
      EXPECT_DOUBLE_EQ(b.lod, 2.2);
      EXPECT_EQ(b.polygons.size(), 7u);
      EXPECT_NEAR(b.min.x(), 1000.0, 1e-9);
      EXPECT_NEAR(b.max.z(), 14.0, 1e-9);  // 5 m translate + 9 m ridge
    } else if (b.id == "block") {
      EXPECT_DOUBLE_EQ(b.lod, 1.2);
      EXPECT_EQ(b.polygons.size(), 6u);
      EXPECT_NEAR(b.max.z(), 17.0, 1e-9);
    } else {
      EXPECT_EQ(b.id, "annex");
      EXPECT_EQ(b.type, "BuildingPart");
      EXPECT_EQ(b.parent, "block");
    }
  }
  CityReadOptions lod0;
  lod0.lod = 0;  // explicit LOD 0 means "highest", same as the default
  EXPECT_EQ(parseCityJson(readText(kCityData + "/small.city.json"), "small", lod0).buildings.size(),
            3u);
  CityReadOptions lod22;
  lod22.lod = 2.2;  // only "house" has LOD 2.2; the others are skipped with a warning each
  const CityModel only = parseCityJson(readText(kCityData + "/small.city.json"), "small", lod22);
  ASSERT_EQ(only.buildings.size(), 1u);
  EXPECT_EQ(only.buildings[0].id, "house");
  EXPECT_EQ(only.skipped_geometries, 2u);
}

// CityJSON 0.9 style: no transform, plain float vertices, numeric lod, CompositeSolid.
TEST(CityJson, OldVersionWithoutTransform) {
  const std::string text = R"({"type": "CityJSON", "version": "0.9",
    "metadata": {"crs": {"epsg": 28992}},
    "CityObjects": {"b": {"type": "Building", "geometry": [{"type": "CompositeSolid", "lod": 1,
      "boundaries": [[[[[0, 3, 2, 1]], [[4, 5, 6, 7]], [[0, 1, 5, 4]], [[1, 2, 6, 5]],
                       [[2, 3, 7, 6]], [[3, 0, 4, 7]]]]]}]}},
    "vertices": [[10.5, 20.25, 1.0], [14.5, 20.25, 1.0], [14.5, 23.25, 1.0], [10.5, 23.25, 1.0],
                 [10.5, 20.25, 7.5], [14.5, 20.25, 7.5], [14.5, 23.25, 7.5], [10.5, 23.25, 7.5]]})";
  const CityModel m = parseCityJson(text, "old.json");
  EXPECT_EQ(m.format, "CityJSON 0.9");
  EXPECT_EQ(m.crs, "EPSG:28992");
  ASSERT_EQ(m.buildings.size(), 1u);
  EXPECT_DOUBLE_EQ(m.buildings[0].min.x(), 10.5);
  EXPECT_DOUBLE_EQ(m.buildings[0].max.y(), 23.25);
  EXPECT_DOUBLE_EQ(m.buildings[0].max.z(), 7.5);
}

// ---- bad input: each is a MapError whose message names the file and the problem ----

std::string mapErrorOf(const std::string& text, const std::string& name = "bad.json") {
  try {
    parseCityJson(text, name);
  } catch (const MapError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kOneBox = R"("vertices": [[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],
  [0,0,3000],[1000,0,3000],[1000,1000,3000],[0,1000,3000]],
  "transform": {"scale": [0.001, 0.001, 0.001], "translate": [0, 0, 0]})";

std::string boxBuilding(const std::string& id, const std::string& boundaries) {
  return "\"" + id + R"(": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1",
    "boundaries": )" + boundaries + "}]}";
}

const char* kBoxSolid = R"([[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]])";

TEST(CityJsonErrors, InvalidJsonNamesLineAndColumn) {
  const std::string e = mapErrorOf("{\"type\": \"CityJSON\",\n  \"CityObjects\": {,}}");
  EXPECT_NE(e.find("bad.json: invalid JSON"), std::string::npos) << e;
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
}

TEST(CityJsonErrors, VertexIndexOutOfRange) {
  const std::string text = std::string(R"({"type": "CityJSON", "version": "2.0", "CityObjects": {)") +
                           boxBuilding("b1", R"([[[[0,3,2,9999]]]])") + "}, " + kOneBox + "}";
  const std::string e = mapErrorOf(text);
  EXPECT_NE(e.find("bad.json: vertex index 9999 out of range (file has 8 vertices) in building "
                   "'b1'"),
            std::string::npos)
      << e;
  const std::string neg = std::string(R"({"type": "CityJSON", "version": "2.0", "CityObjects": {)") +
                          boxBuilding("b2", R"([[[[0,3,2,-1]]]])") + "}, " + kOneBox + "}";
  EXPECT_NE(mapErrorOf(neg).find("vertex index -1 out of range"), std::string::npos);
}

TEST(CityJsonErrors, FileWithoutBuildings) {
  const std::string text = std::string(R"({"type": "CityJSON", "version": "2.0", "CityObjects": {
    "r": {"type": "Road", "geometry": [{"type": "MultiSurface", "lod": "1",
          "boundaries": [[[0,1,2,3]]]}]}}, )") + kOneBox + "}";
  const std::string e = mapErrorOf(text);
  EXPECT_NE(e.find("bad.json: no buildings"), std::string::npos) << e;
  EXPECT_NE(e.find("1 Road"), std::string::npos) << e;
  const std::string none = std::string(R"({"type": "CityJSON", "version": "2.0", "CityObjects": {}, )") +
                           kOneBox + "}";
  EXPECT_NE(mapErrorOf(none).find("no buildings"), std::string::npos);
}

TEST(CityJsonErrors, UnsupportedGeometryIsSkippedWithAWarningAndCounted) {
  const std::string text = std::string(R"({"type": "CityJSON", "version": "2.0", "CityObjects": {
    "t": {"type": "Building", "geometry": [{"type": "GeometryInstance", "template": 0,
          "boundaries": [0], "transformationMatrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]},
    "p": {"type": "Building", "geometry": [{"type": "MultiPoint", "lod": "1", "boundaries": [0, 1]}]},
    )") + boxBuilding("ok", kBoxSolid) + "}, " + kOneBox + "}";
  const CityModel m = parseCityJson(text, "mixed.json");
  ASSERT_EQ(m.buildings.size(), 1u);
  EXPECT_EQ(m.buildings[0].id, "ok");
  EXPECT_EQ(m.skipped_geometries, 2u);
  ASSERT_GE(m.warnings.size(), 2u);
  bool instance = false, multipoint = false;
  for (const auto& w : m.warnings) {
    instance |= w.find("'GeometryInstance' is not supported") != std::string::npos;
    multipoint |= w.find("'MultiPoint' is not supported") != std::string::npos;
    EXPECT_EQ(w.rfind("mixed.json: ", 0), 0u) << w;
  }
  EXPECT_TRUE(instance);
  EXPECT_TRUE(multipoint);
  EXPECT_EQ(m.building_count, 1u);
  // All geometry unsupported: no buildings at all is an error.
  const std::string only = std::string(R"({"type": "CityJSON", "version": "2.0", "CityObjects": {
    "t": {"type": "Building", "geometry": [{"type": "GeometryInstance", "boundaries": [0]}]}}, )") +
                           kOneBox + "}";
  EXPECT_NE(mapErrorOf(only).find("no buildings"), std::string::npos);
}

TEST(CityJsonErrors, EmptyFile) {
  const std::string path = std::string(SKYPLAN_BINARY_DIR) + "/city_empty_test.json";
  { std::ofstream(path) << "  \n"; }
  try {
    readCityJson(path);
    ADD_FAILURE() << "no error for an empty file";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("city_empty_test.json: empty file"), std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
  EXPECT_NE(mapErrorOf("").find("invalid JSON"), std::string::npos);  // empty text, no file
}

TEST(CityJsonErrors, MissingFileAndDirectory) {
  EXPECT_THROW(readCityJson(kCityData + "/does_not_exist.city.json"), MapError);
  EXPECT_THROW(readCityJson(kCityData), MapError);
}

TEST(CityJsonErrors, NotCityJsonAndMalformedStructure) {
  EXPECT_NE(mapErrorOf("[1, 2, 3]").find("not a CityJSON file"), std::string::npos);
  EXPECT_NE(mapErrorOf(R"({"type": "FeatureCollection"})").find("not a CityJSON file"),
            std::string::npos);
  EXPECT_NE(mapErrorOf(R"({"type": "CityJSON", "CityObjects": {}})").find("no \"vertices\""),
            std::string::npos);
  const std::string bad_vertex = R"({"type": "CityJSON", "CityObjects": {},
    "vertices": [[0, 0], [1, 2, 3]]})";
  EXPECT_NE(mapErrorOf(bad_vertex).find("vertex 0 is not an array of 3 numbers"),
            std::string::npos);
  const std::string bad_nesting = std::string(R"({"type": "CityJSON", "CityObjects": {)") +
                                  boxBuilding("b1", R"([[[0,3,2,1]]])") + "}, " + kOneBox + "}";
  EXPECT_NE(mapErrorOf(bad_nesting).find("malformed boundaries"), std::string::npos)
      << mapErrorOf(bad_nesting);
  const std::string bad_type = std::string(R"({"type": "CityJSON", "CityObjects": {)") +
                               boxBuilding("b1", R"([[[[0,3,2,"x"]]]])") + "}, " + kOneBox + "}";
  EXPECT_NE(mapErrorOf(bad_type).find("vertex index not an integer"), std::string::npos);
}

}  // namespace
}  // namespace skyplan
