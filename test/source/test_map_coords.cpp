// Coordinates (docs/formats.md, "Coordinates"): every map kind fills its georeference, the round
// trip map -> WGS84 -> map is exact to 1 mm on random points of each kind, a CityJSON building of
// Delft lies in Delft, [problem] start / goal in WGS84 resolve to the map points they name and
// plan the same route, and every bad form is refused naming its file and line.
#include "common/TestUtil.h"
#include "skyplan/geo/GeoFrame.h"
#include "skyplan/io/SceneFile.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <random>
#include <string>

using namespace skyplan;
using testutil::expectThrowWith;

namespace {

const std::string kData = SKYPLAN_DATA_DIR;
const std::string kGeoJson = std::string(SKYPLAN_DATA_DIR) + "/../test/city/data/footprints.geojson";

UrbanMap mapOf(const std::string& text, const std::string& name = kData + "/coords.cfg") {
  const ConfigFile cfg = ConfigFile::parse(text, name);
  return buildConfigMap(parseMapConfig(cfg), parseProblemConfig(cfg));
}

/// Random points in the map's box: world -> WGS84 (AMSL) -> world, and the AGL form too.
void expectRoundTrip(const UrbanMap& map, int n, const std::string& what) {
  const auto frame = mapGeoFrame(map);
  ASSERT_TRUE(frame.has_value()) << what;
  std::mt19937_64 rng(7);
  const Eigen::Vector3d lo = map.grid.origin(), hi = map.grid.maxCorner();
  double worst = 0.0, worst_agl = 0.0;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(lo[a], hi[a])(rng);
    const GeoWaypoint w = toGeoWaypoint(*frame, map.georef, p);
    worst = std::max(worst, (worldOfGeo(*frame, map.georef, w.lat, w.lon, w.alt_amsl, "amsl") - p).norm());
    worst_agl = std::max(worst_agl, (worldOfGeo(*frame, map.georef, w.lat, w.lon, w.alt_agl, "agl") - p).norm());
  }
  EXPECT_LT(worst, 1e-3) << what;
  EXPECT_LT(worst_agl, 1e-3) << what;
}

}  // namespace

TEST(Coords, CanonicalCrsNames) {
  EXPECT_EQ(canonicalCrsName("https://www.opengis.net/def/crs/EPSG/0/7415"), "EPSG:7415");
  EXPECT_EQ(canonicalCrsName("http://www.opengis.net/def/crs/EPSG/0/28992"), "EPSG:28992");
  EXPECT_EQ(canonicalCrsName("urn:ogc:def:crs:EPSG::7415"), "EPSG:7415");
  EXPECT_EQ(canonicalCrsName("urn:ogc:def:crs:EPSG:0:7415"), "EPSG:7415");
  EXPECT_EQ(canonicalCrsName("epsg:32631"), "EPSG:32631");
  EXPECT_EQ(canonicalCrsName("+proj=utm +zone=31"), "+proj=utm +zone=31");
  EXPECT_EQ(canonicalCrsName("urn:ogc:def:crs:EPSG::"), "urn:ogc:def:crs:EPSG::");
  EXPECT_EQ(GeoFrame("EPSG:7415").verticalDatum(), "NAP");
  EXPECT_EQ(GeoFrame("EPSG:28992").verticalDatum(), "");
}

TEST(Coords, CityJsonDelftIsInDelftAndRoundTrips) {
  const UrbanMap map = buildConfigMap(parseMapConfig(ConfigFile::load(kData + "/delft.cfg")),
                                      parseProblemConfig(ConfigFile::load(kData + "/delft.cfg")));
  EXPECT_EQ(map.georef.crs, "EPSG:7415");
  EXPECT_EQ(map.georef.vertical_datum, "NAP");
  EXPECT_EQ(map.georef.offset, Eigen::Vector3d::Zero());  // world = RD New / NAP coordinates
  EXPECT_DOUBLE_EQ(map.georef.ground_z, map.grid.origin().z());
  EXPECT_NE(map.georef.origin.find("metadata.referenceSystem"), std::string::npos);
  const auto frame = mapGeoFrame(map);
  ASSERT_TRUE(frame.has_value());
  // Every building's footprint centre lies in Delft (the district east of the old town).
  ASSERT_FALSE(map.buildings.empty());
  for (const Building& b : map.buildings) {
    const GeoWaypoint w =
        toGeoWaypoint(*frame, map.georef, {0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1), b.top});
    EXPECT_NEAR(w.lat, 52.01, 0.01);
    EXPECT_NEAR(w.lon, 4.365, 0.01);
    EXPECT_DOUBLE_EQ(w.alt_amsl, b.top);  // NAP heights as they are
  }
  expectRoundTrip(map, 2000, "delft");
}

TEST(Coords, GeoJsonFrameIsItsLocalProjection) {
  const UrbanMap map = mapOf("[map]\nsource = " + kGeoJson + "\nmissing_height = skip\nground_altitude = 12.5\n");
  EXPECT_EQ(map.georef.crs.rfind("+proj=tmerc", 0), 0u) << map.georef.crs;
  EXPECT_EQ(map.georef.vertical_datum, "EGM96");
  EXPECT_EQ(map.georef.offset, Eigen::Vector3d(0, 0, 12.5));
  EXPECT_DOUBLE_EQ(map.georef.ground_z, 0.0);
  const auto frame = mapGeoFrame(map);
  ASSERT_TRUE(frame.has_value());
  // The file's first corner (lon 4.3571, lat 52.0116) is the south-west corner of the block
  // 'rect' (to 1 cm: the projection's grid north turns a little off its central meridian).
  const Eigen::Vector3d corner = frame->fromWgs84({52.0116, 4.3571, 12.5});
  bool found = false;
  for (const Building& b : map.buildings)
    found = found || (std::abs(b.x0 - corner.x()) < 1e-2 && std::abs(b.y0 - corner.y()) < 1e-2);
  EXPECT_TRUE(found);
  EXPECT_NEAR(corner.z(), 0.0, 1e-12);  // the ground: 12.5 m AMSL
  const GeoWaypoint w = toGeoWaypoint(*frame, map.georef, {corner.x(), corner.y(), 15.0});
  EXPECT_DOUBLE_EQ(w.alt_amsl, 27.5);
  EXPECT_DOUBLE_EQ(w.alt_agl, 15.0);
  expectRoundTrip(map, 2000, "geojson");
  // Without ground_altitude the ground is at 0 m and the description says so.
  const UrbanMap zero = mapOf("[map]\nsource = " + kGeoJson + "\nmissing_height = skip\n");
  EXPECT_EQ(zero.georef.offset.z(), 0.0);
  EXPECT_NE(zero.description.find("ground altitude 0 m assumed"), std::string::npos);
}

TEST(Coords, VoxelAndGeneratedMapsTakeTheConfigCrs) {
  const UrbanMap gen = mapOf(
      "[map]\nsource = generate\nsize = 40 30 10\ncrs = epsg:32631\norigin = 500000 5800000 7.5\n");
  EXPECT_EQ(gen.georef.crs, "EPSG:32631");
  EXPECT_EQ(gen.georef.offset, Eigen::Vector3d(500000, 5800000, 7.5));
  EXPECT_EQ(gen.georef.vertical_datum, "EGM96");  // a 2D CRS: the default
  EXPECT_DOUBLE_EQ(gen.georef.ground_z, 0.0);
  EXPECT_NE(gen.georef.origin.find("coords.cfg:4: [map] crs"), std::string::npos) << gen.georef.origin;
  expectRoundTrip(gen, 2000, "generated UTM 31N");
  const auto frame = mapGeoFrame(gen);
  // UTM 31N easting 500000 is the central meridian 3 E.
  EXPECT_NEAR(frame->toWgs84(Eigen::Vector3d::Zero()).lon, 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(toGeoWaypoint(*frame, gen.georef, {1, 1, 2}).alt_amsl, 9.5);

  const UrbanMap bt = mapOf("[map]\nsource = Simple.3dmap\ncrs = EPSG:7415\n"
                            "origin = 85000 447000 -2\nground_z = 1\n");
  EXPECT_EQ(bt.georef.vertical_datum, "NAP");  // the compound CRS's own
  EXPECT_DOUBLE_EQ(bt.georef.ground_z, 1.0);
  expectRoundTrip(bt, 2000, "3dmap RD New");
  const UrbanMap named = mapOf("[map]\nsource = Simple.3dmap\ncrs = EPSG:28992\nvertical_datum = NAP\n");
  EXPECT_EQ(named.georef.vertical_datum, "NAP");
  EXPECT_DOUBLE_EQ(named.georef.ground_z, named.grid.origin().z());

  // No [map] crs: no georeference, and the outputs say nothing of WGS84.
  const UrbanMap plain = mapOf("[map]\nsource = generate\nsize = 20 20 5\n");
  EXPECT_FALSE(plain.georef.georeferenced());
  EXPECT_FALSE(mapGeoFrame(plain).has_value());
  const std::string scene = sceneJson(plain, "c.cfg", {1, 1, 1}, {2, 2, 2}, {});
  EXPECT_EQ(scene.find("_geo"), std::string::npos);
  EXPECT_EQ(scene.find("crs"), std::string::npos);
}

TEST(Coords, SceneCarriesWgs84WhenGeoreferenced) {
  const UrbanMap gen = mapOf("[map]\nsource = generate\nsize = 20 20 5\ncrs = EPSG:32631\n"
                             "origin = 500000 5800000 0\n");
  ScenePath p;
  p.planner = "x";
  p.waypoints = {{1, 1, 1}, {5, 6, 2}};
  const auto j = nlohmann::json::parse(sceneJson(gen, "c.cfg", {1, 1, 1}, {5, 6, 2}, {p}));
  EXPECT_EQ(j["map"]["crs"]["crs"], "EPSG:32631");
  EXPECT_EQ(j["map"]["crs"]["vertical_datum"], "EGM96");
  ASSERT_EQ(j["paths"][0]["waypoints_geo"].size(), 2u);
  const auto& w = j["paths"][0]["waypoints_geo"][1];
  const Eigen::Vector3d back = worldOfGeo(gen, w["lat"], w["lon"], w["alt_amsl"], "amsl");
  EXPECT_LT((back - Eigen::Vector3d(5, 6, 2)).norm(), 1e-3);
  EXPECT_DOUBLE_EQ(w["alt_agl"].get<double>(), 2.0);
  EXPECT_TRUE(j.contains("start_geo"));
  EXPECT_EQ(j["paths"][0]["waypoints"][1], nlohmann::json::array({5, 6, 2}));  // unchanged
}

TEST(Coords, Wgs84StartAndGoalPlanTheSameRoute) {
  // Differential: random free points of Delft, given once in RD New and once in WGS84 (AGL and
  // AMSL), plan to the same route.
  const ConfigFile cfg = ConfigFile::load(kData + "/delft.cfg");
  const UrbanMap map = buildConfigMap(parseMapConfig(cfg), parseProblemConfig(cfg));
  const auto frame = mapGeoFrame(map);
  ASSERT_TRUE(frame.has_value());
  const DistanceField clearance(map.grid);
  GridSearch search(map.grid, &clearance);
  std::mt19937_64 rng(11);
  std::vector<Eigen::Vector3d> free;
  while (free.size() < 24) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(map.grid.origin()[a],
                                                    map.grid.origin()[a] + 0.6 * (map.grid.maxCorner()[a] - map.grid.origin()[a]))(rng);
    if (map.grid.atPoint(p) == Voxel::Free) free.push_back(p);
  }
  int solved = 0;
  for (std::size_t i = 0; i + 1 < free.size(); i += 2) {
    const Eigen::Vector3d s = free[i], g = free[i + 1];
    const GeoWaypoint gs = toGeoWaypoint(*frame, map.georef, s), gg = toGeoWaypoint(*frame, map.georef, g);
    ProblemConfig pc;
    pc.has_start = pc.has_goal = true;
    const bool agl = i % 4 == 0;
    pc.altitude = agl ? "agl" : "amsl";
    pc.start_geo = {true, gs.lat, gs.lon, agl ? gs.alt_agl : gs.alt_amsl, "t.cfg", 3};
    pc.goal_geo = {true, gg.lat, gg.lon, agl ? gg.alt_agl : gg.alt_amsl, "t.cfg", 6};
    const Eigen::Vector3d s2 = resolveProblemStart(pc, map), g2 = resolveProblemGoal(pc, map);
    EXPECT_LT((s2 - s).norm(), 1e-3);
    EXPECT_LT((g2 - g).norm(), 1e-3);
    const SearchResult a = search.plan(s, g, SearchParams::fast());
    const SearchResult b = search.plan(s2, g2, SearchParams::fast());
    ASSERT_EQ(a.status, b.status) << i;
    ASSERT_EQ(a.waypoints.size(), b.waypoints.size()) << i;
    for (std::size_t k = 0; k < a.waypoints.size(); ++k)
      EXPECT_LT((a.waypoints[k] - b.waypoints[k]).norm(), 1e-3) << i << " " << k;
    solved += a.solved() ? 1 : 0;
  }
  EXPECT_GT(solved, 6);
}

TEST(Coords, UnknownCityJsonCrsWarnsAndLeavesTheMapInItsFrame) {
  std::string text = testutil::readFile(kData + "/../test/city/data/small.city.json");
  const std::string url = "https://www.opengis.net/def/crs/EPSG/0/7415";
  ASSERT_NE(text.find(url), std::string::npos);
  text.replace(text.find(url), url.size(), "https://www.opengis.net/def/crs/EPSG/0/999999");
  const std::string file = testutil::writeFile(std::string(SKYPLAN_BINARY_DIR) + "/coords_badcrs.city.json", text);
  const UrbanMap map = mapOf("[map]\nsource = " + file + "\n");
  EXPECT_FALSE(map.georef.georeferenced());
  bool warned = false;
  for (const std::string& w : map.warnings)
    warned = warned || (w.find("coords_badcrs.city.json: CityJSON metadata.referenceSystem") != std::string::npos &&
                        w.find("EPSG:999999") != std::string::npos && w.find("no WGS84 positions") != std::string::npos);
  EXPECT_TRUE(warned) << (map.warnings.empty() ? "" : map.warnings.back());
  std::remove(file.c_str());
}

TEST(Coords, BadProblemFormsNameTheirLine) {
  auto problem = [](const std::string& text) { parseProblemConfig(ConfigFile::parse(text, "p.cfg")); };
  expectThrowWith<ConfigError>(
      [&] { problem("[problem]\nstart.x = 1\nstart.y = 2\nstart.z = 3\nstart.lat = 52\n"); },
      {"p.cfg:5:", "mixed forms"});
  expectThrowWith<ConfigError>([&] { problem("[problem]\nstart.lat = 52\nstart.alt = 3\n"); },
                               {"p.cfg:2:", "start.lon is missing"});
  expectThrowWith<ConfigError>([&] { problem("[problem]\ngoal.lon = 4\n"); },
                               {"p.cfg:2:", "goal.lat is missing"});
  expectThrowWith<ConfigError>(
      [&] { problem("[problem]\ngoal.lat = 95\ngoal.lon = 4\ngoal.alt = 1\n"); },
      {"p.cfg:2:", "latitude must be in [-90, 90]"});
  expectThrowWith<ConfigError>(
      [&] { problem("[problem]\ngoal.lat = 52\ngoal.lon = 190\ngoal.alt = 1\n"); },
      {"p.cfg:3:", "longitude"});
  expectThrowWith<ConfigError>([&] { problem("[problem]\naltitude = msl\n"); },
                               {"p.cfg:2:", "expected 'agl'"});
  // WGS84 on a map without a CRS: the line of the point.
  const ConfigFile cfg = ConfigFile::parse(
      "[problem]\nstart.lat = 52\nstart.lon = 4\nstart.alt = 3\ngoal.x = 1\ngoal.y = 1\ngoal.z = 1\n"
      "[map]\nsize = 10 10 5\ndensity = 0\n",
      "nocrs.cfg");
  const ProblemConfig pc = parseProblemConfig(cfg);
  EXPECT_TRUE(pc.has_start && pc.start_geo.given);
  expectThrowWith<ConfigError>([&] { buildConfigMap(parseMapConfig(cfg), pc); },
                               {"nocrs.cfg:2:", "start in WGS84", "no coordinate reference system"});
  UrbanMap map = mapOf("[map]\nsize = 10 10 5\ndensity = 0\n");
  expectThrowWith<ConfigError>([&] { resolveProblemStart(pc, map); }, {"nocrs.cfg:2:"});
  EXPECT_EQ(resolveProblemGoal(pc, map), Eigen::Vector3d(1, 1, 1));
}

TEST(Coords, BadMapFormsNameTheirLine) {
  auto parse = [](const std::string& text) { parseMapConfig(ConfigFile::parse(text, kData + "/m.cfg")); };
  expectThrowWith<ConfigError>([&] { parse("[map]\nsize = 5 5 5\ncrs = EPSG:999999\n"); },
                               {"m.cfg:3:", "map.crs", "EPSG:999999", "not usable"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsize = 5 5 5\ncrs = EPSG:4326\n"); },
                               {"m.cfg:3:", "not a projected CRS"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsize = 5 5 5\ncrs = \n"); }, {"m.cfg:3:"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsize = 5 5 5\norigin = 1 2 3\n"); },
                               {"m.cfg:3:", "needs [map] crs"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsize = 5 5 5\ncrs = EPSG:28992\norigin = 1 2\n"); },
                               {"m.cfg:4:", "map.origin"});
  expectThrowWith<ConfigError>(
      [&] { parse("[map]\nsize = 5 5 5\ncrs = EPSG:32631\norigin = 1e12 0 0\n"); },
      {"m.cfg:4:", "map.origin", "cannot transform"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsize = 5 5 5\nvertical_datum = NAP\n"); },
                               {"m.cfg:3:", "needs [map] crs"});
  expectThrowWith<ConfigError>(
      [&] { parse("[map]\nsize = 5 5 5\ncrs = EPSG:7415\nvertical_datum = EGM96\n"); },
      {"m.cfg:4:", "own vertical datum 'NAP'"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsource = x.geojson\ncrs = EPSG:28992\n"); },
                               {"m.cfg:3:", "GeoJSON", "does not apply"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsource = delft.json\norigin = 0 0 0\n"); },
                               {"m.cfg:3:", "CityJSON", "does not apply"});
  expectThrowWith<ConfigError>([&] { parse("[map]\nsource = generate\nground_z = nan\n"); },
                               {"m.cfg:3:"});
  // A CityJSON file's own CRS and another [map] crs: refused, naming both.
  expectThrowWith<MapError>([&] { mapOf("[map]\nsource = delft.json\ncrs = EPSG:28992\n"); },
                            {"delft.json", "EPSG:7415", "coords.cfg:3: [map] crs", "EPSG:28992"});
  // A CityJSON file in a compound CRS names its vertical datum: another [map] vertical_datum is
  // refused when the file is read.
  expectThrowWith<MapError>([&] { mapOf("[map]\nsource = delft.json\nvertical_datum = EGM96\n"); },
                            {"delft.json", "own vertical datum 'NAP'", "EGM96"});
  // The same CRS in another spelling is fine.
  EXPECT_EQ(mapOf("[map]\nsource = delft.json\ncrs = urn:ogc:def:crs:EPSG::7415\n").georef.crs,
            "EPSG:7415");
  // Keys a source ignores are warned about at their lines.
  const auto notes = configWarnings(ConfigFile::parse(
      "[map]\nsource = delft.json\nground_z = 3\nground_altitude = 4\n", "w.cfg"));
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].text().find("w.cfg:3: key 'map.ground_z' is ignored"), std::string::npos);
  EXPECT_NE(notes[1].text().find("w.cfg:4: key 'map.ground_altitude' is ignored"), std::string::npos);
}
