// City-model inputs that must not pass silently: CityJSON versions and transforms, degenerate
// geometry, absurd heights, coordinates too large for the resolution, GeoJSON height
// properties, footprints without a height, invalid rings, and the [map] keys that govern them.

#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelChecks.h"
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/city/GeoJson.h"
#include "skyplan/config/ConfigFile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace skyplan {
namespace {

// ---- helpers ----

template <typename F>
std::string mapErrorOf(F f) {
  try {
    f();
  } catch (const MapError& e) {
    return e.what();
  }
  return "(no error)";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool anyWarning(const std::vector<std::string>& warnings, const std::string& part) {
  for (const auto& w : warnings)
    if (has(w, part)) return true;
  return false;
}

const CityBuilding& byId(const CityModel& m, const std::string& id) {
  for (const auto& b : m.buildings)
    if (b.id == id) return b;
  throw std::runtime_error("no building " + id);
}

// A CityJSON document: `header` holds "type"/"version" (and "transform"), `objects` the
// CityObjects members, `vertices` the vertex array's content.
std::string cityJson(const std::string& header, const std::string& objects,
                     const std::string& vertices) {
  return "{" + header + R"(, "CityObjects": {)" + objects + R"(}, "vertices": [)" + vertices +
         "]}";
}

// A Solid box on the 8 vertices from `first` on: the bottom 4 then the top 4.
std::string boxObject(const std::string& id, int first) {
  auto v = [first](int k) { return std::to_string(first + k); };
  return "\"" + id + R"(": {"type": "Building", "geometry": [{"type": "Solid", "lod": 1,
    "boundaries": [[[[)" + v(0) + "," + v(3) + "," + v(2) + "," + v(1) + "]], [[" + v(4) + "," +
         v(5) + "," + v(6) + "," + v(7) + "]], [[" + v(0) + "," + v(1) + "," + v(5) + "," + v(4) +
         "]], [[" + v(1) + "," + v(2) + "," + v(6) + "," + v(5) + "]], [[" + v(2) + "," + v(3) +
         "," + v(7) + "," + v(6) + "]], [[" + v(3) + "," + v(0) + "," + v(4) + "," + v(7) +
         "]]]]}]}";
}

std::string boxVertices(double x0, double y0, double x1, double y1, double z0, double z1) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << x0 << "," << y0 << "," << z0 << "],[" << x1 << "," << y0 << "," << z0 << "],["
    << x1 << "," << y1 << "," << z0 << "],[" << x0 << "," << y1 << "," << z0 << "],[" << x0
    << "," << y0 << "," << z1 << "],[" << x1 << "," << y0 << "," << z1 << "],[" << x1 << ","
    << y1 << "," << z1 << "],[" << x0 << "," << y1 << "," << z1 << "]";
  return s.str();
}

const char* kV2 = R"("type": "CityJSON", "version": "2.0")";

MapConfig mapConfig(double resolution = 1.0) {
  MapConfig c;
  c.resolution = resolution;
  c.buffer = 0.0;
  return c;
}

// ---- CityJSON versions ----

TEST(CityJsonVersions, TypeCityModelOfOldVersionsIsRead) {
  // 0.6 style: "type": "CityModel", plain float vertices, no transform.
  const std::string v06 = cityJson(R"("type": "CityModel", "version": "0.6")", boxObject("b", 0),
                                   boxVertices(10.5, 20.25, 14.5, 23.25, 1.0, 7.5));
  const CityModel m = parseCityJson(v06, "old06.json");
  EXPECT_EQ(m.format, "CityJSON 0.6");
  ASSERT_EQ(m.buildings.size(), 1u);
  EXPECT_DOUBLE_EQ(m.buildings[0].min.x(), 10.5);
  EXPECT_DOUBLE_EQ(m.buildings[0].max.z(), 7.5);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
  // 0.9 with a transform: integer vertices times scale plus translate.
  const std::string v09 = cityJson(
      R"("type": "CityModel", "version": "0.9",
         "transform": {"scale": [0.01, 0.01, 0.01], "translate": [1000, 2000, 5]})",
      boxObject("b", 0), boxVertices(0, 0, 400, 300, 0, 650));
  const CityModel n = parseCityJson(v09, "old09.json");
  EXPECT_EQ(n.format, "CityJSON 0.9");
  EXPECT_NEAR(n.buildings[0].min.x(), 1000.0, 1e-9);
  EXPECT_NEAR(n.buildings[0].max.y(), 2003.0, 1e-9);
  EXPECT_NEAR(n.buildings[0].max.z(), 11.5, 1e-9);
  // No version at all: accepted under either name, with a warning; a numeric version is read.
  const CityModel nover = parseCityJson(
      cityJson(R"("type": "CityModel")", boxObject("b", 0), boxVertices(0, 0, 1, 1, 0, 1)),
      "nover.json");
  EXPECT_TRUE(anyWarning(nover.warnings, "nover.json: no \"version\"; read as CityJSON 2.0"));
  const CityModel numeric = parseCityJson(
      cityJson(R"("type": "CityModel", "version": 0.6)", boxObject("b", 0),
               boxVertices(0, 0, 1, 1, 0, 1)),
      "num.json");
  EXPECT_EQ(numeric.format, "CityJSON 0.6");
  EXPECT_TRUE(numeric.warnings.empty()) << numeric.warnings[0];
  // From 1.0 on the type is "CityJSON": a 1.1 file calling itself CityModel is refused.
  const std::string e = mapErrorOf([] {
    parseCityJson(cityJson(R"("type": "CityModel", "version": "1.1")", boxObject("b", 0),
                           boxVertices(0, 0, 1, 1, 0, 1)),
                  "new.json");
  });
  EXPECT_TRUE(has(e, "new.json: ") && has(e, "CityModel") && has(e, "'1.1'")) << e;
  // An unknown version is read with a warning.
  const CityModel w = parseCityJson(cityJson(R"("type": "CityJSON", "version": "3.0")",
                                             boxObject("b", 0), boxVertices(0, 0, 1, 1, 0, 1)),
                                    "future.json");
  EXPECT_TRUE(anyWarning(w.warnings, "future.json: \"version\" '3.0' is not one this reader"));
  // Patch versions of known ones are known.
  const CityModel p = parseCityJson(cityJson(R"("type": "CityJSON", "version": "1.0.3")",
                                             boxObject("b", 0), boxVertices(0, 0, 1, 1, 0, 1)),
                                    "patch.json");
  EXPECT_TRUE(p.warnings.empty());
}

// Every CityJSON version docs/formats.md names, with every geometry type and both LODs the reader takes.
TEST(CityJsonVersions, EveryVersionGeometryTypeAndLod) {
  const std::string surfaces =
      "[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]";
  const std::pair<const char*, std::string> geometries[] = {
      {"MultiSurface", "[" + surfaces + "]"},
      {"CompositeSurface", "[" + surfaces + "]"},
      {"Solid", "[[" + surfaces + "]]"},
      {"MultiSolid", "[[[" + surfaces + "]]]"},
      {"CompositeSolid", "[[[" + surfaces + "]]]"}};
  const char* versions[] = {"0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9",
                            "1.0", "1.1", "2.0"};
  for (const char* version : versions) {
    const bool old = version[0] == '0';
    for (const auto& [gtype, boundaries] : geometries)
      for (const char* lod : {"1", "2.2"}) {
        SCOPED_TRACE(std::string(version) + " " + gtype + " lod " + lod);
        // 0.x: "CityModel" and numeric LODs, plain float vertices; 1.0+: "CityJSON", string
        // LODs, a transform.
        const std::string header =
            old ? std::string(R"("type": "CityModel", "version": ")") + version + "\""
                : std::string(R"("type": "CityJSON", "version": ")") + version +
                      R"(", "transform": {"scale": [0.5, 0.5, 0.5], "translate": [100, 200, 3]})";
        const std::string lod_value = old ? std::string(lod) : "\"" + std::string(lod) + "\"";
        const std::string objects = R"("b": {"type": "Building", "geometry": [{"type": ")" +
                                    std::string(gtype) + R"(", "lod": )" + lod_value +
                                    R"(, "boundaries": )" + boundaries + "}]}";
        const std::string vertices =
            old ? boxVertices(100, 200, 105, 204, 3, 12) : boxVertices(0, 0, 10, 8, 0, 18);
        const CityModel m = parseCityJson(cityJson(header, objects, vertices), "v.json");
        EXPECT_EQ(m.format, std::string("CityJSON ") + version);
        ASSERT_EQ(m.buildings.size(), 1u);
        const CityBuilding& b = m.buildings[0];
        EXPECT_DOUBLE_EQ(b.lod, std::stod(lod));
        EXPECT_EQ(b.polygons.size(), 6u);
        EXPECT_NEAR(b.min.x(), 100.0, 1e-12);
        EXPECT_NEAR(b.max.x(), 105.0, 1e-12);
        EXPECT_NEAR(b.max.y(), 204.0, 1e-12);
        EXPECT_NEAR(b.min.z(), 3.0, 1e-12);
        EXPECT_NEAR(b.max.z(), 12.0, 1e-12);
        EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
      }
  }
}

// ---- CityJSON transform ----

TEST(CityJsonTransform, BadScaleOrTranslateIsAnErrorNamingIt) {
  auto withTransform = [](const std::string& transform) {
    return cityJson(std::string(kV2) + ", \"transform\": " + transform, boxObject("b", 0),
                    boxVertices(0, 0, 1000, 1000, 0, 3000));
  };
  struct Case {
    const char* transform;
    const char* fragment;
  };
  const Case cases[] = {
      {R"({"scale": [0, 0.001, 0.001], "translate": [0, 0, 0]})", "transform.scale x = 0 is not"},
      {R"({"scale": [0.001, -0.001, 0.001], "translate": [0, 0, 0]})",
       "transform.scale y = -0.001 is not"},
      {R"({"scale": [0.001, 0.001, 0], "translate": [0, 0, 0]})", "transform.scale z = 0"},
      {R"({"scale": [0.001, 0.001], "translate": [0, 0, 0]})",
       "transform.scale is not an array of 3 numbers"},
      {R"({"scale": [0.001, 0.001, "x"], "translate": [0, 0, 0]})",
       "transform.scale is not an array of 3 numbers"},
      {R"({"translate": [0, 0, 0]})", "transform.scale is missing"},
      {R"({"scale": [1, 1, 1]})", "transform.translate is missing"},
      {R"({"scale": [1, 1, 1], "translate": [0, null, 0]})",
       "transform.translate is not an array of 3 numbers"},
      {R"([1, 2])", "\"transform\" is not a JSON object"},
      // JSON has no NaN or infinity: a number beyond a double is refused while parsing.
      {R"({"scale": [1e999, 1, 1], "translate": [0, 0, 0]})", "invalid JSON"},
      {R"({"scale": [1, 1, 1], "translate": [-1e999, 0, 0]})", "invalid JSON"},
      // Finite parts whose product is not: the vertex is named.
      {R"({"scale": [1e306, 1, 1], "translate": [0, 0, 0]})",
       "vertex 1 is not finite after the transform"},
  };
  for (const Case& c : cases) {
    const std::string e =
        mapErrorOf([&] { parseCityJson(withTransform(c.transform), "tr.city.json"); });
    EXPECT_EQ(e.rfind("tr.city.json: ", 0), 0u) << c.transform << ": " << e;
    EXPECT_TRUE(has(e, c.fragment)) << c.transform << ": " << e;
  }
}

// ---- degenerate geometry ----

TEST(CityJsonDegenerate, OneBuildingWithoutVolumeIsKeptAsItsBoxWithAWarning) {
  // "ok" is a box; "wall" is one vertical surface (no footprint area); "line" is a ring of two
  // distinct points (no polygon at all); "flat" is a horizontal square at z = 4.
  const std::string objects =
      boxObject("ok", 0) + R"(,
    "wall": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 2,
      "boundaries": [[[8, 9, 10, 11]]]}]},
    "line": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 2,
      "boundaries": [[[8, 9, 8]]]}]},
    "flat": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 2,
      "boundaries": [[[12, 13, 14, 15]]]}]})";
  const std::string vertices = boxVertices(0, 0, 10, 10, 0, 12) +
                               ",[20,0,0],[30,0,0],[30,0,9],[20,0,9]"
                               ",[40,0,4],[44,0,4],[44,4,4],[40,4,4]";
  const CityModel m = parseCityJson(cityJson(kV2, objects, vertices), "deg.json");
  ASSERT_EQ(m.buildings.size(), 4u);  // none vanished
  EXPECT_TRUE(anyWarning(m.warnings, "deg.json: building 'wall': its surfaces enclose no "
                                     "footprint area"));
  EXPECT_TRUE(anyWarning(m.warnings, "building 'line': its surfaces enclose no footprint area"));
  EXPECT_TRUE(anyWarning(m.warnings, "building 'flat': every vertex lies at z = 4"));
  EXPECT_FALSE(anyWarning(m.warnings, "'ok'"));
  // The wall keeps its own surface and gains its box's six faces; its box is the wall's.
  const CityBuilding& wall = byId(m, "wall");
  EXPECT_EQ(wall.polygons.size(), 7u);
  EXPECT_DOUBLE_EQ(wall.min.x(), 20.0);
  EXPECT_DOUBLE_EQ(wall.max.x(), 30.0);
  EXPECT_DOUBLE_EQ(wall.max.z(), 9.0);
  // The line had no polygon of its own (a ring of 2 points): its box is all it has.
  const CityBuilding& line = byId(m, "line");
  EXPECT_EQ(line.polygons.size(), 6u);
  EXPECT_DOUBLE_EQ(line.min.x(), 20.0);
  EXPECT_DOUBLE_EQ(line.max.x(), 30.0);
  EXPECT_DOUBLE_EQ(line.max.z(), 0.0);
  EXPECT_TRUE(hasNoFootprint(wall));
  EXPECT_FALSE(hasNoFootprint(byId(m, "ok")));
  EXPECT_FALSE(hasNoFootprint(byId(m, "flat")));
  EXPECT_FALSE(anyWarning(m.warnings, "left out of its surfaces"));  // 'line' has no surface
  // The map is built (the file as a whole has volume), and the wall stands in it: columns along
  // its trace reach its top (9 m), none of the buildings maps to nothing above the ground.
  CityMapReport rep;
  const UrbanMap map = buildCityMap(m, mapConfig(), &rep);
  for (std::size_t i = 0; i < m.buildings.size(); ++i)
    if (m.buildings[i].id != "line") {  // a segment at z = 0, the ground itself
      EXPECT_GT(rep.surface.footprint_cells[i], 0u) << m.buildings[i].id;
    }
  const ColumnGrid& g = rep.surface.grid;
  const std::size_t c = g.index(static_cast<int>((25.0 - g.x0) / g.resolution),
                                static_cast<int>((0.0 - g.y0) / g.resolution));
  ASSERT_TRUE(rep.surface.hasBuilding(c));
  EXPECT_GE(rep.surface.top[c], 9.0f);
  EXPECT_EQ(map.grid.atPoint(Eigen::Vector3d(25.0, 0.0, 8.5)), Voxel::Obstacle);
}

TEST(CityJsonDegenerate, WallsOnlyBuildingIsFilledByItsBox) {
  // Four walls around a 10 x 10 m yard, no roof nor floor: the walls' traces alone would leave
  // the inside free; the box makes it obstacle.
  const std::string objects = boxObject("ok", 0) + R"(,
    "walls": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 2,
      "boundaries": [[[8, 9, 13, 12]], [[9, 10, 14, 13]], [[10, 11, 15, 14]], [[11, 8, 12, 15]]]}]})";
  const std::string vertices = boxVertices(-20, 0, -10, 10, 0, 5) + "," +
                               boxVertices(0, 0, 10, 10, 0, 9);
  const CityModel m = parseCityJson(cityJson(kV2, objects, vertices), "yard.json");
  EXPECT_TRUE(anyWarning(m.warnings, "building 'walls': its surfaces enclose no footprint area"));
  const UrbanMap map = buildCityMap(m, mapConfig(1.0));
  EXPECT_EQ(map.grid.atPoint(Eigen::Vector3d(5.0, 5.0, 8.5)), Voxel::Obstacle);
  // The cell whose floor touches the 9 m top counts as touched (CityModelLoader.h).
  EXPECT_EQ(map.grid.atPoint(Eigen::Vector3d(5.0, 5.0, 10.5)), Voxel::Free);
}

TEST(CityJsonDegenerate, ShortRingsNextToRealSurfacesAreNamed) {
  // A box plus a two-vertex "antenna" ring reaching z = 30: the ring has no area and is left
  // out of the surfaces with a warning, but the building's box still reaches it.
  const std::string objects = R"("mast": {"type": "Building", "geometry": [{"type": "MultiSurface",
    "lod": 2, "boundaries": [[[0, 3, 2, 1]], [[4, 5, 6, 7]], [[4, 8]]]}]})";
  const CityModel m = parseCityJson(
      cityJson(kV2, objects, boxVertices(0, 0, 10, 10, 0, 12) + ",[5,5,30]"), "mast.json");
  ASSERT_EQ(m.buildings.size(), 1u);
  EXPECT_EQ(m.buildings[0].polygons.size(), 2u + 6u);  // its surfaces and its box
  EXPECT_DOUBLE_EQ(m.buildings[0].max.z(), 30.0);
  EXPECT_TRUE(anyWarning(m.warnings, "mast.json: building 'mast': 1 ring(s) of fewer than 3 "
                                     "distinct vertices (no area) left out of its surfaces; they "
                                     "reach beyond the surfaces, so its bounding box is mapped"));
  // The map's columns reach the mast's top (30 m over 1 m cells: 30 obstacle cells).
  CityMapReport rep;
  const UrbanMap map = buildCityMap(m, mapConfig(1.0), &rep);
  float top = 0.0f;
  for (float t : rep.surface.top)
    if (!std::isnan(t)) top = std::max(top, t);
  EXPECT_FLOAT_EQ(top, 30.0f);
  (void)map;
  // A short ring inside the surfaces' box only warns.
  const std::string inside = R"("in": {"type": "Building", "geometry": [{"type": "MultiSurface",
    "lod": 2, "boundaries": [[[0, 3, 2, 1]], [[4, 5, 6, 7]], [[4, 6]]]}]})";
  const CityModel n = parseCityJson(cityJson(kV2, inside, boxVertices(0, 0, 10, 10, 0, 12)),
                                    "in.json");
  EXPECT_EQ(n.buildings[0].polygons.size(), 2u);
  EXPECT_TRUE(anyWarning(n.warnings, "building 'in': 1 ring(s) of fewer than 3"));
  EXPECT_FALSE(anyWarning(n.warnings, "bounding box is mapped"));
}

TEST(CityJsonDegenerate, ABuildingThatIsOnePointIsAnError) {
  const std::string objects = boxObject("ok", 0) + R"(,
    "dot": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 2,
      "boundaries": [[[8, 8, 8, 8]]]}]})";
  const std::string e = mapErrorOf([&] {
    parseCityJson(cityJson(kV2, objects, boxVertices(0, 0, 1, 1, 0, 1) + ",[5,6,7]"), "dot.json");
  });
  EXPECT_TRUE(has(e, "dot.json: building 'dot': every vertex of its geometry is the same point "
                     "(5, 6, 7)"))
      << e;
}

TEST(CityJsonDegenerate, AFileWithoutVolumeIsAnError) {
  // Every vertex identical.
  const std::string same = cityJson(kV2, boxObject("b", 0), boxVertices(3, 3, 3, 3, 3, 3));
  EXPECT_TRUE(has(mapErrorOf([&] { parseCityJson(same, "same.json"); }),
                  "same.json: building 'b': every vertex of its geometry is the same point"));
  // A model made in code: every building one point.
  CityModel dots;
  dots.source = "dots";
  CityBuilding d;
  d.id = "d";
  d.polygons.push_back(CityPolygon{{{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}}});
  updateBounds(d);
  dots.buildings.push_back(d);
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(dots, mapConfig()); }),
                  "dots: every building vertex is the same point (1, 2, 3): no volume"));
  // Every building flat at one height (footprints without heights).
  const std::string flat = cityJson(kV2, boxObject("a", 0) + "," + boxObject("b", 8),
                                    boxVertices(0, 0, 5, 5, 2, 2) + "," +
                                        boxVertices(10, 0, 15, 5, 2, 2));
  const CityModel fm = parseCityJson(flat, "flat.json");
  EXPECT_TRUE(anyWarning(fm.warnings, "building 'a': every vertex lies at z = 2"));
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(fm, mapConfig()); }),
                  "flat.json: every building vertex lies at height z = 2: no volume"));
  // Only walls, in several buildings at several heights.
  const std::string walls = cityJson(kV2, R"(
    "w1": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 2,
      "boundaries": [[[0, 1, 2, 3]]]}]},
    "w2": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 2,
      "boundaries": [[[4, 5, 6, 7]]]}]})",
                                     "[0,0,0],[10,0,0],[10,0,9],[0,0,9],"
                                     "[0,5,1],[0,15,1],[0,15,8],[0,5,8]");
  CityModel wm = parseCityJson(walls, "walls.json");
  // Their boxes are added; the file as a whole still has no footprint.
  EXPECT_EQ(wm.buildings.size(), 2u);
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(wm, mapConfig()); }),
                  "walls.json: no building has a footprint area"));
}

// ---- heights and precision ----

CityModel boxModel(const std::string& source, const std::vector<std::pair<std::string, Eigen::Vector3d>>& corners,
                   double side = 10.0, double base = 0.0) {
  CityModel m;
  m.source = source;
  for (const auto& [id, c] : corners) {
    CityBuilding b;
    b.id = id;
    const double x = c.x(), y = c.y(), z = c.z();
    b.polygons.push_back(CityPolygon{{{{x, y, z}, {x + side, y, z}, {x + side, y + side, z},
                                       {x, y + side, z}}}});
    b.polygons.push_back(CityPolygon{{{{x, y, base}, {x + side, y, base},
                                       {x + side, y + side, base}, {x, y + side, base}}}});
    updateBounds(b);
    m.buildings.push_back(b);
  }
  m.building_count = m.buildings.size();
  m.extent_min = m.min();
  m.extent_max = m.max();
  return m;
}

TEST(CityModelChecks, AbsurdHeightIsAnErrorNamingTheBuilding) {
  // A roof at 1e38 m: refused with its id and height, never clipped.
  const CityModel m = boxModel("tall.json", {{"ok", {0, 0, 20}}, {"spire", {20, 0, 1e38}}});
  const std::string e = mapErrorOf([&] { buildCityMap(m, mapConfig()); });
  EXPECT_TRUE(has(e, "tall.json: building 'spire': roof at z = 1e+38 is 1e+38 m above the ground "
                     "(the lowest building base"))
      << e;
  EXPECT_TRUE(has(e, "max_height = 500 m")) << e;
  // 1e308 likewise.
  const CityModel huge = boxModel("huge.json", {{"a", {0, 0, 1e308}}});
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(huge, mapConfig()); }), "building 'a': roof at z = 1e+308"));
  // 600 m: over the default; accepted with max_height = 1000.
  const CityModel t600 = boxModel("t600.json", {{"a", {0, 0, 600}}, {"b", {20, 0, 700}}, {"c", {40, 0, 10}}});
  const std::string e600 = mapErrorOf([&] { buildCityMap(t600, mapConfig(4.0)); });
  EXPECT_TRUE(has(e600, "building 'b': roof at z = 700 is 700 m above") &&
              has(e600, "2 buildings exceed it (also 'a')"))
      << e600;
  MapConfig tall = mapConfig(4.0);
  tall.max_height = 1000.0;
  EXPECT_NO_THROW(buildCityMap(t600, tall));
  // The ground is the lowest base: a building on a 450 m base with a 60 m roof is 510 m over it.
  const CityModel hill = boxModel("hill.json", {{"low", {0, 0, 5}}}, 10.0, 0.0);
  CityModel h2 = hill;
  CityModel high = boxModel("x", {{"up", {20, 0, 510}}}, 10.0, 450.0);
  h2.buildings.push_back(high.buildings[0]);
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(h2, mapConfig(2.0)); }),
                  "building 'up': roof at z = 510 is 510 m above the ground (the lowest building "
                  "base, of building 'low', z = 0)"));
  // Non-finite z in a model made in code.
  CityModel nan = boxModel("nan.json", {{"a", {0, 0, 10}}});
  nan.buildings[0].max.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(nan, mapConfig()); }),
                  "nan.json: building 'a': a coordinate is not finite"));
  // Through the CityJSON reader and readCityModelFile with a real file.
  const std::string path = std::string(SKYPLAN_BINARY_DIR) + "/city_checks_tall.city.json";
  {
    std::ofstream(path) << cityJson(kV2, boxObject("ok", 0) + "," + boxObject("tower", 8),
                                    boxVertices(0, 0, 10, 10, 0, 12) + "," +
                                        boxVertices(20, 0, 30, 10, 0, 5000));
  }
  MapConfig cfg = mapConfig(2.0);
  cfg.source = cfg.source_path = path;
  const std::string ef = mapErrorOf([&] { loadCityModel(cfg); });
  EXPECT_TRUE(has(ef, path + ": building 'tower': roof at z = 5000")) << ef;
  std::remove(path.c_str());
}

TEST(CityModelChecks, TheGridMustHoldTheHeight) {
  const CityModel m = boxModel("deep.json", {{"a", {0, 0, 5e4}}});
  MapConfig cfg = mapConfig(1.0 / 1024.0);  // exact in binary: (5e4 + 20) * 1024 layers
  cfg.max_height = 1e5;
  const std::string e = mapErrorOf([&] { buildCityMap(m, cfg); });
  EXPECT_TRUE(has(e, "deep.json: the map would need 51220480 layers of 0.0009765625 m")) << e;
}

TEST(CityModelChecks, CoordinatesTooLargeForTheResolution) {
  // Near 1e17 a double's step is 16 m: refused, naming the coordinate and the object.
  const CityModel far = boxModel("far.json", {{"b17", {1e17, 5, 10}}});
  const std::string e = mapErrorOf([&] { buildCityMap(far, mapConfig()); });
  EXPECT_TRUE(has(e, "far.json: coordinate 1e+17 (in building 'b17') is too large for resolution "
                     "1 m"))
      << e;
  EXPECT_TRUE(has(e, "translate")) << e;
  // The bound is max |c| 2^-52 <= resolution / 100: 1e13 m has steps of 2.2e-3 m; fine at 1 m
  // (1e-2), refused at 0.1 m (1e-3).
  const CityModel edge = boxModel("edge.json", {{"b13", {1e13, 0, 10}}});
  MapConfig coarse = mapConfig(1.0);
  coarse.mem_limit_mb = 64;
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(edge, coarse); }), "(no error)"));
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(edge, mapConfig(0.1)); }),
                  "coordinate 1e+13 (in building 'b13')"));
  // The file's extent counts too (it places the grid's origin) unless extent = buildings.
  CityModel ext = boxModel("ext.json", {{"a", {0, 0, 10}}});
  ext.extent_min = Eigen::Vector3d(-1e17, 0, 0);
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(ext, mapConfig()); }), "in the file's extent"));
  MapConfig own = mapConfig();
  own.extent = "buildings";
  EXPECT_NO_THROW(buildCityMap(ext, own));
  // Heights are kept as floats by the surface model: |z| 2^-23 <= resolution / 100, i.e. a
  // building on a base at z = 1e5 is refused at 1 m (step 0.012 m) and mapped at 2 m.
  const CityModel lifted = boxModel("z.json", {{"up", {0, 0, 1e5 + 10}}}, 10.0, 1e5);
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(lifted, mapConfig(1.0)); }),
                  "z.json: height z = 100010 (in building 'up') is too large for resolution 1 m"));
  EXPECT_NO_THROW(buildCityMap(lifted, mapConfig(2.0)));
  // Through CityJSON: 0.x plain float vertices near 1e17.
  const std::string text = cityJson(R"("type": "CityModel", "version": "0.9")", boxObject("b", 0),
                                    boxVertices(1e17, 0, 1e17 + 64, 64, 0, 10));
  const CityModel cm = parseCityJson(text, "v17.json");
  EXPECT_TRUE(has(mapErrorOf([&] { buildCityMap(cm, mapConfig()); }), "v17.json: coordinate 1"));
}

// ---- [map] keys ----

TEST(CityModelChecks, MapKeys) {
  const ConfigFile cfg = ConfigFile::parse(
      "[map]\nmax_height = 800\nlevel_height = 2.5\nheight_key = est_height\n"
      "missing_height = 7.5\n",
      "k.cfg");
  MapConfig m;
  parseCityMapKeys(cfg, m);
  EXPECT_DOUBLE_EQ(m.max_height, 800.0);
  EXPECT_DOUBLE_EQ(m.storey_height, 2.5);
  EXPECT_EQ(m.height_key, "est_height");
  EXPECT_EQ(m.missing_height, "metres");
  EXPECT_DOUBLE_EQ(m.missing_height_metres, 7.5);
  const CityReadOptions o = cityReadOptions(m);
  EXPECT_EQ(o.missing_height, MissingHeight::Metres);
  EXPECT_DOUBLE_EQ(o.missing_height_metres, 7.5);
  EXPECT_DOUBLE_EQ(o.storey_height, 2.5);
  EXPECT_EQ(o.height_key, "est_height");
  // Defaults.
  MapConfig d;
  parseCityMapKeys(ConfigFile::parse("[map]\n", "d.cfg"), d);
  EXPECT_DOUBLE_EQ(d.max_height, 500.0);
  EXPECT_EQ(d.missing_height, "error");
  EXPECT_EQ(cityReadOptions(d).missing_height, MissingHeight::Error);
  // storey_height is the older name of level_height.
  MapConfig s;
  parseCityMapKeys(ConfigFile::parse("[map]\nstorey_height = 3.5\n", "s.cfg"), s);
  EXPECT_DOUBLE_EQ(s.storey_height, 3.5);
  MapConfig same;
  parseCityMapKeys(ConfigFile::parse("[map]\nlevel_height = 3.5\nstorey_height = 3.5\n", "s.cfg"),
                   same);
  EXPECT_DOUBLE_EQ(same.storey_height, 3.5);
  MapConfig skip;
  parseCityMapKeys(ConfigFile::parse("[map]\nmissing_height = Skip\n", "s.cfg"), skip);
  EXPECT_EQ(cityReadOptions(skip).missing_height, MissingHeight::Skip);
  struct Bad {
    const char* text;
    int line;
  };
  const Bad bad[] = {{"max_height = 0", 2},         {"max_height = -5", 2},
                     {"max_height = 1e6", 2},       {"level_height = 0", 2},
                     {"missing_height = abc", 2},   {"missing_height = -1", 2},
                     {"missing_height = 0", 2},     {"missing_height = 600", 2},
                     {"height_key = two words", 2}, {"level_height = 3\nstorey_height = 4", 3}};
  for (const Bad& b : bad) {
    MapConfig mb;
    try {
      parseCityMapKeys(ConfigFile::parse(std::string("[map]\n") + b.text + "\n", "b.cfg"), mb);
      ADD_FAILURE() << "accepted " << b.text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), b.line) << b.text << ": " << e.what();
      EXPECT_EQ(e.file(), "b.cfg");
    }
  }
}

// ---- GeoJSON heights ----

// A FeatureCollection of small squares side by side near Delft; each entry is (id, properties).
std::string footprints(const std::vector<std::pair<std::string, std::string>>& features) {
  std::string s = R"({"type": "FeatureCollection", "features": [)";
  for (std::size_t i = 0; i < features.size(); ++i) {
    const double x = 4.37 + 0.0003 * static_cast<double>(i);
    std::ostringstream f;
    f.precision(10);
    f << (i > 0 ? "," : "") << R"({"type": "Feature", "id": ")" << features[i].first
      << R"(", "properties": )" << features[i].second
      << R"(, "geometry": {"type": "Polygon", "coordinates": [[[)" << x << ",52.0],[" << x + 0.0001
      << ",52.0],[" << x + 0.0001 << ",52.0001],[" << x << ",52.0001],[" << x << ",52.0]]]}}";
    s += f.str();
  }
  return s + "]}";
}

TEST(GeoJsonHeights, EveryHeightPropertyAndItsPrecedence) {
  CityReadOptions o;
  o.storey_height = 2.5;
  o.height_key = "est_height";
  const CityModel m = parseGeoJson(
      footprints({{"h", R"({"height": 12})"},
                  {"hm", R"({"height": "12 m"})"},
                  {"hm2", R"({"height": " 7.5m "})"},
                  {"hs", R"({"height": "12.5"})"},
                  {"bh", R"({"building:height": 9})"},
                  {"bl", R"({"building:levels": "4"})"},
                  {"l", R"({"levels": 2})"},
                  {"first", R"({"est_height": 30, "height": 12, "building:levels": 9})"},
                  {"hb", R"({"height": 11, "building:height": 99, "building:levels": 9})"},
                  {"lb", R"({"building:levels": 3, "levels": 9})"},
                  {"zero", R"({"building:levels": 0, "height": null, "levels": 2})"},
                  {"base", R"({"height": 20, "min_height": 8})"},
                  {"bbase", R"({"height": 20, "building:min_height": "5 m"})"}}),
      "h.geojson", o);
  auto top = [&](const std::string& id) { return byId(m, id).max.z(); };
  EXPECT_DOUBLE_EQ(top("h"), 12.0);
  EXPECT_DOUBLE_EQ(top("hm"), 12.0);
  EXPECT_DOUBLE_EQ(top("hm2"), 7.5);
  EXPECT_DOUBLE_EQ(top("hs"), 12.5);
  EXPECT_DOUBLE_EQ(top("bh"), 9.0);
  EXPECT_DOUBLE_EQ(top("bl"), 10.0);  // 4 levels x 2.5 m
  EXPECT_DOUBLE_EQ(top("l"), 5.0);
  EXPECT_DOUBLE_EQ(top("first"), 30.0);  // height_key before height
  EXPECT_DOUBLE_EQ(top("hb"), 11.0);     // height before building:height before levels
  EXPECT_DOUBLE_EQ(top("lb"), 7.5);      // building:levels before levels
  EXPECT_DOUBLE_EQ(top("zero"), 5.0);    // 0 levels and null give no height: the next key
  EXPECT_DOUBLE_EQ(byId(m, "base").min.z(), 8.0);
  EXPECT_DOUBLE_EQ(top("base"), 20.0);
  EXPECT_DOUBLE_EQ(byId(m, "bbase").min.z(), 5.0);
  EXPECT_DOUBLE_EQ(byId(m, "h").min.z(), 0.0);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
}

TEST(GeoJsonHeights, BadValuesAreErrorsNamingTheFeatureAndProperty) {
  struct Case {
    const char* props;
    const char* fragment;
  };
  const Case cases[] = {
      {R"({"height": "abc"})", "feature 'f': property \"height\" = \"abc\" is not a height"},
      {R"({"height": -3})", "property \"height\" = -3 is not a height"},
      {R"({"height": "-3 m"})", "property \"height\" = \"-3 m\""},
      {R"({"height": "nan"})", "property \"height\" = \"nan\""},
      {R"({"height": "inf"})", "property \"height\" = \"inf\""},
      {R"({"height": "12 ft"})", "property \"height\" = \"12 ft\""},
      {R"({"height": true})", "property \"height\" = true"},
      {R"({"building:height": [12]})", "property \"building:height\" = [12]"},
      {R"({"building:levels": "4 m"})", "property \"building:levels\" = \"4 m\" is not a number of levels"},
      {R"({"levels": -1})", "property \"levels\" = -1"},
      {R"({"est": "x", "height": 4})", "property \"est\" = \"x\""},
      {R"({"height": 10, "min_height": 10})", "feature 'f': \"min_height\" = 10 m is not below its height 10 m (from \"height\")"},
      {R"({"height": 10, "building:min_height": 12})", "\"building:min_height\" = 12 m is not below"},
      {R"({"height": 10, "min_height": "low"})", "property \"min_height\" = \"low\""},
  };
  CityReadOptions o;
  o.height_key = "est";
  for (const Case& c : cases) {
    const std::string e =
        mapErrorOf([&] { parseGeoJson(footprints({{"ok", R"({"height": 5})"}, {"f", c.props}}), "v.geojson", o); });
    EXPECT_EQ(e.rfind("v.geojson: ", 0), 0u) << c.props << ": " << e;
    EXPECT_TRUE(has(e, c.fragment)) << c.props << ": " << e;
  }
}

TEST(GeoJsonHeights, MissingHeightErrorSkipOrMetres) {
  std::vector<std::pair<std::string, std::string>> f = {{"a", R"({"height": 5})"}};
  for (int i = 0; i < 7; ++i) f.emplace_back("n" + std::to_string(i), R"({"name": "x"})");
  f.emplace_back("nullprops", "null");
  const std::string text = footprints(f);
  // Default: an error with the count, the first ids and how to choose.
  const std::string e = mapErrorOf([&] { parseGeoJson(text, "m.geojson"); });
  EXPECT_TRUE(has(e, "m.geojson: 8 of 9 footprint feature(s) have no height (none of \"height\", "
                     "\"building:height\", \"building:levels\", \"levels\"): 'n0', 'n1', 'n2', "
                     "'n3', 'n4', ...; set [map] missing_height = skip"))
      << e;
  EXPECT_TRUE(has(e, "missing_height = METRES")) << e;
  // skip: one summary warning.
  CityReadOptions skip;
  skip.missing_height = MissingHeight::Skip;
  const CityModel s = parseGeoJson(text, "m.geojson", skip);
  EXPECT_EQ(s.buildings.size(), 1u);
  EXPECT_EQ(s.skipped_geometries, 8u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(has(s.warnings[0], "m.geojson: 8 of 9 footprint feature(s) have no height") &&
              has(s.warnings[0], "left out ([map] missing_height = skip): 'n0', 'n1'"))
      << s.warnings[0];
  // METRES: the given height, and one summary warning.
  CityReadOptions metres;
  metres.missing_height = MissingHeight::Metres;
  metres.missing_height_metres = 6.5;
  const CityModel g = parseGeoJson(text, "m.geojson", metres);
  EXPECT_EQ(g.buildings.size(), 9u);
  EXPECT_DOUBLE_EQ(byId(g, "n3").max.z(), 6.5);
  EXPECT_DOUBLE_EQ(byId(g, "nullprops").max.z(), 6.5);
  EXPECT_DOUBLE_EQ(byId(g, "a").max.z(), 5.0);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_TRUE(has(g.warnings[0], "were given [map] missing_height = 6.5 m")) << g.warnings[0];
  // A min_height above the given height is still refused.
  const std::string hi = footprints({{"a", R"({"min_height": 8})"}});
  EXPECT_TRUE(has(mapErrorOf([&] { parseGeoJson(hi, "m.geojson", metres); }),
                  "\"min_height\" = 8 m is not below its height 6.5 m (from \"missing_height\")"));
  // An extract the size of the issue's OSM one: 330 of 635 footprints without a height give one
  // error by default, and one warning (not 330) with skip.
  std::vector<std::pair<std::string, std::string>> osm;
  for (int i = 0; i < 635; ++i)
    osm.emplace_back("way/" + std::to_string(i),
                     i < 330 ? R"({"building": "yes"})" : R"({"building:levels": "3"})");
  const std::string extract = footprints(osm);
  EXPECT_TRUE(has(mapErrorOf([&] { parseGeoJson(extract, "osm.geojson"); }),
                  "osm.geojson: 330 of 635 footprint feature(s) have no height"));
  const CityModel kept = parseGeoJson(extract, "osm.geojson", skip);
  EXPECT_EQ(kept.buildings.size(), 305u);
  EXPECT_EQ(kept.warnings.size(), 1u);
  // skip with nothing left: no buildings.
  EXPECT_TRUE(has(mapErrorOf([&] { parseGeoJson(footprints({{"n", "{}"}}), "m.geojson", skip); }),
                  "no buildings"));
}

TEST(GeoJsonHeights, HolesAndMultiPolygonPartsKeepTheirRings) {
  const std::string text = R"({"type": "Feature", "id": "mp", "properties": {"height": 6},
    "geometry": {"type": "MultiPolygon", "coordinates": [
      [[[4.37, 52.0], [4.3704, 52.0], [4.3704, 52.0003], [4.37, 52.0003], [4.37, 52.0]],
       [[4.3701, 52.0001], [4.3701, 52.0002], [4.3702, 52.0002], [4.3702, 52.0001],
        [4.3701, 52.0001]]],
      [[[4.371, 52.0], [4.3711, 52.0], [4.3711, 52.0001], [4.371, 52.0]]]]}})";
  const CityModel m = parseGeoJson(text, "mp.geojson");
  ASSERT_EQ(m.buildings.size(), 2u);
  const CityBuilding& a = byId(m, "mp#0");
  ASSERT_EQ(a.polygons.size(), 2u);           // roof and floor
  EXPECT_EQ(a.polygons[0].rings.size(), 2u);  // outer ring and hole
  EXPECT_EQ(a.polygons[1].rings.size(), 2u);
  EXPECT_EQ(a.polygons[0].rings[1].size(), 4u);
  EXPECT_EQ(byId(m, "mp#1").polygons[0].rings.size(), 1u);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
  // And they reach the map as columns: the hole is free, the ring around it obstacle.
  MapConfig cfg = mapConfig(1.0);
  CityMapReport rep;
  const UrbanMap map = buildCityMap(m, cfg, &rep);
  EXPECT_GT(rep.surface.footprint_cells[0], 0u);
  EXPECT_GT(rep.surface.footprint_cells[1], 0u);
  const Eigen::Vector3d hole_centre = 0.5 * (a.polygons[0].rings[1][0] + a.polygons[0].rings[1][2]);
  const Eigen::Vector3d ring_point = a.polygons[0].rings[0][0] + Eigen::Vector3d(1.5, 1.5, 0.0);
  const ColumnGrid& g = rep.surface.grid;
  auto column = [&](const Eigen::Vector3d& p) {
    return g.index(static_cast<int>((p.x() - g.x0) / g.resolution),
                   static_cast<int>((p.y() - g.y0) / g.resolution));
  };
  EXPECT_FALSE(rep.surface.hasBuilding(column(hole_centre)));
  EXPECT_TRUE(rep.surface.hasBuilding(column(ring_point)));
  (void)map;
}

TEST(GeoJsonHeights, InvalidRingsWarnAndAreKeptAsDrawn) {
  // A bow-tie (self-intersecting) ring with unequal lobes, a symmetric one (no signed area),
  // and a zero-area (collinear) one.
  const std::string text = R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "id": "bowtie2", "properties": {"height": 6}, "geometry": {"type": "Polygon",
      "coordinates": [[[4.373, 52.0], [4.3734, 52.0002], [4.3734, 52.0], [4.373, 52.0001],
                       [4.373, 52.0]]]}},
    {"type": "Feature", "id": "bowtie", "properties": {"height": 6}, "geometry": {"type": "Polygon",
      "coordinates": [[[4.37, 52.0], [4.3702, 52.0002], [4.3702, 52.0], [4.37, 52.0002],
                       [4.37, 52.0]]]}},
    {"type": "Feature", "id": "line", "properties": {"height": 6}, "geometry": {"type": "Polygon",
      "coordinates": [[[4.371, 52.0], [4.3711, 52.0], [4.3712, 52.0], [4.371, 52.0]]]}},
    {"type": "Feature", "id": "ok", "properties": {"height": 6}, "geometry": {"type": "Polygon",
      "coordinates": [[[4.372, 52.0], [4.3721, 52.0], [4.3721, 52.0001], [4.372, 52.0]]]}}]})";
  const CityModel m = parseGeoJson(text, "inv.geojson");
  ASSERT_EQ(m.buildings.size(), 4u);
  EXPECT_TRUE(anyWarning(m.warnings, "inv.geojson: feature 'bowtie2': the polygon is not valid "
                                     "(Boost.Geometry: Geometry has invalid self-intersections"))
      << (m.warnings.empty() ? "" : m.warnings[0]);
  EXPECT_TRUE(anyWarning(m.warnings, "inv.geojson: feature 'bowtie': the polygon is not valid "
                                     "(Boost.Geometry: the rings cross themselves;"))
      << (m.warnings.empty() ? "" : m.warnings[0]);
  EXPECT_FALSE(anyWarning(m.warnings, "'ok'"));
  // The bow-tie keeps its four positions in their order.
  const CityBuilding& bow = byId(m, "bowtie");
  ASSERT_EQ(bow.polygons[0].rings[0].size(), 4u);
  EXPECT_LT(bow.polygons[0].rings[0][0].x(), bow.polygons[0].rings[0][1].x());
  EXPECT_GT(bow.polygons[0].rings[0][1].y(), bow.polygons[0].rings[0][2].y());
  // The collinear footprint is kept, as its bounding box, with a warning.
  EXPECT_TRUE(anyWarning(m.warnings, "feature 'line': the footprint encloses no area"));
  const CityBuilding& line = byId(m, "line");
  EXPECT_EQ(line.polygons.size(), 8u);  // roof, floor and the six box faces
  EXPECT_GT(line.max.x() - line.min.x(), 10.0);
  EXPECT_DOUBLE_EQ(line.max.z(), 6.0);
  // An outer ring of two positions (a segment) is mapped as its box; an empty one is skipped.
  const std::string seg = R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "id": "seg", "properties": {"height": 6}, "geometry": {"type": "Polygon",
      "coordinates": [[[4.371, 52.0], [4.3711, 52.0001], [4.371, 52.0]]]}},
    {"type": "Feature", "id": "empty", "properties": {"height": 6}, "geometry": {"type": "Polygon",
      "coordinates": [[]]}},
    {"type": "Feature", "id": "ok", "properties": {"height": 6}, "geometry": {"type": "Polygon",
      "coordinates": [[[4.372, 52.0], [4.3721, 52.0], [4.3721, 52.0001], [4.372, 52.0]]]}}]})";
  const CityModel sm = parseGeoJson(seg, "seg.geojson");
  ASSERT_EQ(sm.buildings.size(), 2u);
  const CityBuilding& sb = byId(sm, "seg");
  EXPECT_EQ(sb.polygons.size(), 6u);  // the box's faces only: no ring of fewer than 3 points
  for (const auto& poly : sb.polygons) EXPECT_EQ(poly.rings[0].size(), 4u);
  EXPECT_GT(sb.max.x() - sb.min.x(), 6.0);
  EXPECT_GT(sb.max.y() - sb.min.y(), 10.0);
  EXPECT_DOUBLE_EQ(sb.max.z(), 6.0);
  EXPECT_TRUE(anyWarning(sm.warnings, "feature 'seg': the footprint encloses no area"));
  EXPECT_TRUE(anyWarning(sm.warnings, "feature 'empty': polygon without positions"));
  EXPECT_EQ(sm.skipped_geometries, 1u);
}

// ---- through the tool ----

#ifdef SKYPLAN_TOOL
struct ToolRun {
  int code = -1;
  std::string err;
};

std::string tmpPath(const std::string& f) {
  return std::string(SKYPLAN_BINARY_DIR) + "/test_city_checks_" + f;
}

ToolRun runMap(const std::string& cfg) {
  const std::string e = tmpPath(cfg + ".stderr");
  const std::string cmd =
      std::string(SKYPLAN_TOOL) + " map --config " + tmpPath(cfg) + " >/dev/null 2>" + e;
  const int st = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(e);
  std::ostringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

TEST(CityChecksTool, MessagesReachTheUser) {
  const std::string gj = tmpPath("osm.geojson");
  std::ofstream(gj) << footprints({{"way/1", R"({"height": 9})"}, {"way/2", R"({"building": "yes"})"},
                                   {"way/3", R"({"building:levels": 2})"}});
  std::ofstream(tmpPath("err.cfg")) << "[map]\nsource = " << gj << "\n";
  const ToolRun e = runMap("err.cfg");
  EXPECT_EQ(e.code, 1) << e.err;
  EXPECT_TRUE(has(e.err, "skyplan map: error: ") &&
              has(e.err, gj + ": 1 of 3 footprint feature(s) have no height") &&
              has(e.err, "'way/2'") && has(e.err, "missing_height = skip"))
      << e.err;
  std::ofstream(tmpPath("skip.cfg")) << "[map]\nsource = " << gj << "\nmissing_height = skip\n";
  const ToolRun s = runMap("skip.cfg");
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_TRUE(has(s.err, "skyplan map: warning: " + gj + ": 1 of 3 footprint feature(s)")) << s.err;
  std::ofstream(tmpPath("metres.cfg")) << "[map]\nsource = " << gj << "\nmissing_height = 4\n";
  EXPECT_EQ(runMap("metres.cfg").code, 0);
  // An absurd height, through the tool.
  const std::string tall = tmpPath("tall.geojson");
  std::ofstream(tall) << footprints({{"way/9", R"({"height": 1e38})"}});
  std::ofstream(tmpPath("tall.cfg")) << "[map]\nsource = " << tall << "\n";
  const ToolRun t = runMap("tall.cfg");
  EXPECT_EQ(t.code, 1);
  EXPECT_TRUE(has(t.err, tall + ": building 'way/9': roof at z = 1e+38")) << t.err;
  std::ofstream(tmpPath("badkey.cfg")) << "[map]\nsource = " << gj << "\nmissing_height = maybe\n";
  const ToolRun k = runMap("badkey.cfg");
  EXPECT_EQ(k.code, 1);
  EXPECT_TRUE(has(k.err, "badkey.cfg:3:")) << k.err;
}
#endif

}  // namespace
}  // namespace skyplan
