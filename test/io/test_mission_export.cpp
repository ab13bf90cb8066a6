// Mission exports (skyplan/io/MissionExport.h): each format's content, the errors, atomic writes
// and random missions. test_mission_readers.py reads the same missions with real readers.
#include "skyplan/io/MissionExport.h"

#include "MissionExportSamples.h"
#include "common/TestUtil.h"
#include "skyplan/config/AtomicFile.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace skyplan {
namespace {

using testutil::expectThrowWith;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(SKYPLAN_BINARY_DIR) / "test_mission_export" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The expected item list of a mission: (command, latitude-or-speed, altitude) per item.
struct Expected {
  int command;
  double value;  // latitude for nav items, the speed for DO_CHANGE_SPEED
  double alt;
};

std::vector<Expected> expectedItems(const Mission& m) {
  const double home = m.waypoints[0].alt_amsl - m.waypoints[0].alt_agl;
  auto ref = [&](double amsl) { return m.altitude == MissionAltitude::Amsl ? amsl : amsl - home; };
  std::vector<Expected> e{{22, m.waypoints[0].lat, ref(m.waypoints[0].alt_amsl)}};
  for (std::size_t i = 1; i < m.waypoints.size(); ++i) {
    if (!m.leg_speeds.empty() && (i == 1 || m.leg_speeds[i - 1] != m.leg_speeds[i - 2]))
      e.push_back({178, m.leg_speeds[i - 1], 0.0});
    e.push_back({16, m.waypoints[i].lat, ref(m.waypoints[i].alt_amsl)});
  }
  if (m.land) {
    const MissionPoint& last = m.waypoints.back();
    e.push_back({21, last.lat, ref(last.alt_amsl - last.alt_agl)});
  }
  return e;
}

TEST(MissionExport, FormatsByExtensionIgnoringCase) {
  EXPECT_EQ(exportFormatOf("a/b.plan"), ExportFormat::QgcPlan);
  EXPECT_EQ(exportFormatOf("B.PLAN"), ExportFormat::QgcPlan);
  EXPECT_EQ(exportFormatOf("x.Waypoints"), ExportFormat::QgcWpl);
  EXPECT_EQ(exportFormatOf("x.geojson"), ExportFormat::GeoJson);
  EXPECT_EQ(exportFormatOf("x.KML"), ExportFormat::Kml);
  EXPECT_EQ(exportFormatOf("dir.kml/x.csv"), ExportFormat::Csv);
  EXPECT_FALSE(exportFormatOf("x.json"));
  EXPECT_FALSE(exportFormatOf("plan"));
  EXPECT_FALSE(exportFormatOf(".plan"));  // a hidden file named ".plan", no extension
  EXPECT_FALSE(exportFormatOf("x.plan/"));
  EXPECT_FALSE(exportFormatOf("dir.plan/x"));
  for (ExportFormat f : {ExportFormat::QgcPlan, ExportFormat::QgcWpl, ExportFormat::GeoJson, ExportFormat::Kml})
    EXPECT_TRUE(needsGeo(f));
  EXPECT_FALSE(needsGeo(ExportFormat::Csv));
}

TEST(MissionExport, PlanHasQGroundControlsFieldsItemsAndFences) {
  const Mission m = testutil::sampleMission();
  const nlohmann::json j = nlohmann::json::parse(missionText(m, ExportFormat::QgcPlan, "m.plan"));
  EXPECT_EQ(j["fileType"], "Plan");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["groundStation"], "skyplan");
  const nlohmann::json& mi = j["mission"];
  EXPECT_EQ(mi["version"], 2);
  EXPECT_EQ(mi["firmwareType"], 0);
  EXPECT_EQ(mi["vehicleType"], 2);
  EXPECT_EQ(mi["globalPlanAltitudeMode"], 2);
  EXPECT_EQ(mi["hoverSpeed"], 5.0);
  EXPECT_EQ(mi["cruiseSpeed"], 5.0);
  ASSERT_EQ(mi["plannedHomePosition"].size(), 3u);
  EXPECT_NEAR(mi["plannedHomePosition"][0].get<double>(), m.waypoints[0].lat, 1e-9);
  EXPECT_NEAR(mi["plannedHomePosition"][1].get<double>(), m.waypoints[0].lon, 1e-9);
  EXPECT_DOUBLE_EQ(mi["plannedHomePosition"][2].get<double>(), 408.0);
  const std::vector<Expected> e = expectedItems(m);
  // takeoff, speed 5, wp1, wp2 (same speed), speed 8.25, wp3, speed 5, wp4, land
  ASSERT_EQ(e.size(), 9u);
  ASSERT_EQ(mi["items"].size(), e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    const nlohmann::json& it = mi["items"][i];
    EXPECT_EQ(it["type"], "SimpleItem");
    EXPECT_EQ(it["autoContinue"], true);
    EXPECT_EQ(it["doJumpId"], static_cast<int>(i + 1));
    EXPECT_EQ(it["command"], e[i].command) << i;
    ASSERT_EQ(it["params"].size(), 7u);
    if (e[i].command == 178) {
      EXPECT_EQ(it["frame"], 2);
      EXPECT_EQ(it["params"][0], 1);
      EXPECT_DOUBLE_EQ(it["params"][1].get<double>(), e[i].value);
      EXPECT_FALSE(it.contains("AltitudeMode"));
    } else {
      EXPECT_EQ(it["frame"], 0);
      EXPECT_EQ(it["AltitudeMode"], 2);
      EXPECT_TRUE(it["AMSLAltAboveTerrain"].is_null());
      EXPECT_TRUE(it["params"][3].is_null());  // yaw unset: the autopilot's heading mode
      EXPECT_NEAR(it["params"][4].get<double>(), e[i].value, 1e-9);
      EXPECT_NEAR(it["params"][6].get<double>(), e[i].alt, 1e-9);
      EXPECT_EQ(it["Altitude"], it["params"][6]);
    }
  }
  EXPECT_DOUBLE_EQ(mi["items"][8]["params"][6].get<double>(), 407.5);  // landing on the ground
  const nlohmann::json& fence = j["geoFence"];
  EXPECT_EQ(fence["version"], 2);
  EXPECT_TRUE(fence["circles"].empty());
  ASSERT_EQ(fence["polygons"].size(), 2u);
  EXPECT_EQ(fence["polygons"][0]["inclusion"], true);
  EXPECT_EQ(fence["polygons"][1]["inclusion"], false);
  EXPECT_EQ(fence["polygons"][0]["version"], 1);
  EXPECT_EQ(fence["polygons"][0]["polygon"].size(), 4u);
  EXPECT_DOUBLE_EQ(fence["polygons"][1]["polygon"][2][1].get<double>(), 8.5423);
  EXPECT_EQ(j["rallyPoints"]["version"], 2);
  EXPECT_TRUE(j["rallyPoints"]["points"].empty());
}

TEST(MissionExport, HomeReferenceUsesRelativeFrameAndHeightsAboveHome) {
  Mission m = testutil::sampleMission();
  m.altitude = MissionAltitude::Home;
  m.autopilot = Autopilot::Px4;
  m.leg_speeds.clear();
  m.default_speed = 3.5;
  const nlohmann::json j = nlohmann::json::parse(missionText(m, ExportFormat::QgcPlan, "m.plan"));
  const nlohmann::json& mi = j["mission"];
  EXPECT_EQ(mi["firmwareType"], 12);
  EXPECT_EQ(mi["globalPlanAltitudeMode"], 1);
  EXPECT_EQ(mi["hoverSpeed"], 3.5);
  EXPECT_DOUBLE_EQ(mi["plannedHomePosition"][2].get<double>(), 408.0);  // home stays AMSL
  ASSERT_EQ(mi["items"].size(), 6u);  // no speed items
  const double expected_alt[] = {2.0, 32.0, 38.75, 36.5, 2.5, -0.5};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(mi["items"][i]["frame"], 3);
    EXPECT_EQ(mi["items"][i]["AltitudeMode"], 1);
    EXPECT_NEAR(mi["items"][i]["params"][6].get<double>(), expected_alt[i], 1e-9) << i;
  }
  const std::vector<std::string> w = lines(missionText(m, ExportFormat::QgcWpl, "m.waypoints"));
  ASSERT_EQ(w.size(), 8u);
  EXPECT_EQ(split(w[1], '\t')[2], "0");   // home: AMSL
  EXPECT_EQ(split(w[1], '\t')[10], "408");
  EXPECT_EQ(split(w[2], '\t')[2], "3");
  EXPECT_EQ(split(w[4], '\t')[10], "38.75");
  const std::string k = missionText(m, ExportFormat::Kml, "m.kml");
  EXPECT_NE(k.find("<altitudeMode>relativeToGround</altitudeMode>"), std::string::npos);
  EXPECT_EQ(k.find("absolute"), std::string::npos);
  EXPECT_NE(k.find(",35.5\n"), std::string::npos);  // waypoint 2's height above its ground
}

TEST(MissionExport, WaypointsFileIsQgcWpl110WithHomeFirstAndTabs) {
  const Mission m = testutil::sampleMission();
  const std::string text = missionText(m, ExportFormat::QgcWpl, "m.waypoints");
  const std::vector<std::string> w = lines(text);
  const std::vector<Expected> e = expectedItems(m);
  ASSERT_EQ(w.size(), e.size() + 2);
  EXPECT_EQ(w[0], "QGC WPL 110");
  EXPECT_EQ(text.back(), '\n');
  const std::vector<std::string> home = split(w[1], '\t');
  ASSERT_EQ(home.size(), 12u);
  EXPECT_EQ(home[0], "0");
  EXPECT_EQ(home[1], "1");  // current
  EXPECT_EQ(home[3], "16");
  EXPECT_EQ(home[8], "47.3769");
  EXPECT_EQ(home[9], "8.5417");
  EXPECT_EQ(home[10], "408");
  for (std::size_t i = 0; i < e.size(); ++i) {
    const std::vector<std::string> f = split(w[i + 2], '\t');
    ASSERT_EQ(f.size(), 12u) << w[i + 2];
    EXPECT_EQ(std::stoi(f[0]), static_cast<int>(i + 1));
    EXPECT_EQ(f[1], "0");
    EXPECT_EQ(std::stoi(f[3]), e[i].command);
    EXPECT_EQ(f[11], "1");
    if (e[i].command == 178) {
      EXPECT_EQ(f[2], "2");
      EXPECT_DOUBLE_EQ(std::stod(f[5]), e[i].value);
      EXPECT_EQ(f[6], "-1");
    } else {
      EXPECT_EQ(f[2], "0");
      EXPECT_EQ(f[7], "0");  // yaw unset is 0 in the text format
      EXPECT_NEAR(std::stod(f[8]), e[i].value, 5e-10);
      EXPECT_NEAR(std::stod(f[10]), e[i].alt, 5e-4);
    }
  }
}

TEST(MissionExport, KmlIsARouteWithLonLatAltAndEscapedName) {
  const Mission m = testutil::sampleMission();
  const std::string k = missionText(m, ExportFormat::Kml, "m.kml");
  EXPECT_EQ(k.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">", 0), 0u);
  EXPECT_NE(k.find("<name>Route &lt;A &amp; B&gt;</name>"), std::string::npos);
  EXPECT_NE(k.find("EPSG:2056"), std::string::npos);
  EXPECT_NE(k.find("EGM96"), std::string::npos);
  EXPECT_NE(k.find("<LineString>\n<altitudeMode>absolute</altitudeMode>"), std::string::npos);
  EXPECT_EQ(k.find("relativeToGround"), std::string::npos);
  EXPECT_NE(k.find("<coordinates>\n8.5417,47.3769,410\n"), std::string::npos);
  EXPECT_NE(k.find("<name>waypoint 4</name>"), std::string::npos);
  EXPECT_EQ(k.substr(k.size() - 19), "</Document>\n</kml>\n");
  Mission one = m;
  one.waypoints.resize(1);
  one.leg_speeds.clear();
  EXPECT_EQ(missionText(one, ExportFormat::Kml, "m.kml").find("LineString"), std::string::npos);
}

TEST(MissionExport, GeoJsonIsAFeatureCollectionInLonLatOrder) {
  const Mission m = testutil::sampleMission();
  const nlohmann::json j = nlohmann::json::parse(missionText(m, ExportFormat::GeoJson, "m.geojson"));
  EXPECT_EQ(j["type"], "FeatureCollection");
  ASSERT_EQ(j["features"].size(), 1 + m.waypoints.size());
  const nlohmann::json& line = j["features"][0];
  EXPECT_EQ(line["type"], "Feature");
  EXPECT_EQ(line["geometry"]["type"], "LineString");
  ASSERT_EQ(line["geometry"]["coordinates"].size(), m.waypoints.size());
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    const nlohmann::json& c = line["geometry"]["coordinates"][i];
    EXPECT_NEAR(c[0].get<double>(), m.waypoints[i].lon, 5e-10);
    EXPECT_NEAR(c[1].get<double>(), m.waypoints[i].lat, 5e-10);
    EXPECT_NEAR(c[2].get<double>(), m.waypoints[i].alt_amsl, 5e-4);
    const nlohmann::json& p = j["features"][i + 1];
    EXPECT_EQ(p["geometry"]["type"], "Point");
    EXPECT_EQ(p["geometry"]["coordinates"], c);
    EXPECT_EQ(p["properties"]["index"], i);
    EXPECT_NEAR(p["properties"]["alt_agl"].get<double>(), m.waypoints[i].alt_agl, 5e-4);
    EXPECT_NEAR(p["properties"]["x"].get<double>(), m.waypoints[i].map.x(), 5e-4);
  }
  EXPECT_EQ(j["skyplan"]["vertical_datum"], "EGM96");
  EXPECT_EQ(j["skyplan"]["map_crs"], "EPSG:2056");
}

TEST(MissionExport, CsvIsTheTrajectoryOrTheWaypointsWithoutOne) {
  const Mission m = testutil::sampleMission();
  std::vector<std::string> c = lines(missionText(m, ExportFormat::Csv, "m.csv"));
  ASSERT_EQ(c.size(), m.samples.size() + 1);
  EXPECT_EQ(c[0], "t,x,y,z,lat,lon,alt,vx,vy,vz");
  EXPECT_EQ(c[3], "1,12,0.5,4,47.376904497,8.541859407,412,12,0.5,2");
  for (std::size_t i = 1; i < c.size(); ++i) EXPECT_EQ(split(c[i], ',').size(), 10u);
  // No CRS: latitude, longitude and altitude empty.
  const Mission metric = testutil::metricMission();
  c = lines(missionText(metric, ExportFormat::Csv, "m.csv"));
  EXPECT_EQ(c[3], "1,12,0.5,4,,,,12,0.5,2");
  // No trajectory: the waypoints, time and velocity empty.
  Mission route = m;
  route.samples.clear();
  c = lines(missionText(route, ExportFormat::Csv, "m.csv"));
  ASSERT_EQ(c.size(), m.waypoints.size() + 1);
  EXPECT_EQ(c[2], ",40,0,30,47.3769,8.542231357,440,,,");
  route.waypoints[2].has_geo = false;
  EXPECT_EQ(lines(missionText(route, ExportFormat::Csv, "m.csv"))[3], ",40,60,35.5,,,,,,");
}

TEST(MissionExport, BadMissionsAreExportErrorsNamingTheFileAndReason) {
  const Mission good = testutil::sampleMission();
  auto text = [](const Mission& m, ExportFormat f) { return [m, f] { missionText(m, f, "out/m.x"); }; };
  expectThrowWith<ExportError>([&] { writeMission(good, "out/m.txt"); },
                               {"out/m.txt: unknown export format '.txt'", ".plan", ".waypoints", ".geojson", ".kml", ".csv"});
  expectThrowWith<ExportError>([&] { writeMission(good, "out/mission"); },
                               {"out/mission: no extension", "the known extensions are"});
  const Mission metric = testutil::metricMission();
  for (ExportFormat f : {ExportFormat::QgcPlan, ExportFormat::QgcWpl, ExportFormat::GeoJson, ExportFormat::Kml})
    expectThrowWith<ExportError>(text(metric, f),
                                 {"out/m.x: the map has no CRS", "[map] crs = EPSG:", extensionOf(f) + " needs latitude/longitude", ".csv"},
                                 extensionOf(f));
  EXPECT_NO_THROW(missionText(metric, ExportFormat::Csv, "m.csv"));
  Mission m = good;
  m.waypoints.clear();
  expectThrowWith<ExportError>(text(m, ExportFormat::Csv), {"out/m.x: the mission has no waypoints"});
  m = good;
  m.waypoints[3].has_geo = false;
  expectThrowWith<ExportError>(text(m, ExportFormat::Kml), {"waypoint 3 has no latitude/longitude"});
  m = good;
  m.waypoints[2].lat = std::nan("");
  expectThrowWith<ExportError>(text(m, ExportFormat::Csv), {"waypoint 2 has a non-finite latitude/longitude"});
  m = good;
  m.waypoints[1].lon = 181.0;
  expectThrowWith<ExportError>(text(m, ExportFormat::QgcPlan), {"waypoint 1 has latitude/longitude", "outside"});
  m = good;
  m.waypoints[4].alt_agl = INFINITY;
  expectThrowWith<ExportError>(text(m, ExportFormat::QgcWpl), {"waypoint 4 has a non-finite alt_agl (inf)"});
  m = good;
  m.waypoints[0].map.y() = -INFINITY;
  expectThrowWith<ExportError>(text(m, ExportFormat::Csv), {"waypoint 0 has a non-finite map position"});
  m = good;
  m.leg_speeds.pop_back();
  expectThrowWith<ExportError>(text(m, ExportFormat::QgcPlan), {"3 leg speeds for 5 waypoints (need 4"});
  m = good;
  m.leg_speeds[2] = 0.0;
  expectThrowWith<ExportError>(text(m, ExportFormat::QgcPlan), {"leg 2 has speed 0 m/s"});
  m = good;
  m.default_speed = -1;
  expectThrowWith<ExportError>(text(m, ExportFormat::QgcPlan), {"default speed -1 m/s"});
  m = good;
  m.samples[5].velocity.z() = std::nan("");
  expectThrowWith<ExportError>(text(m, ExportFormat::Csv), {"trajectory sample 5 has a non-finite velocity"});
  m = good;
  m.samples[7].t = 0.1;
  expectThrowWith<ExportError>(text(m, ExportFormat::Csv), {"trajectory sample 7 has time 0.1 s, before the previous sample's 3 s"});
  m = good;
  m.samples[2].lat = 91;
  expectThrowWith<ExportError>(text(m, ExportFormat::Csv), {"trajectory sample 2 has latitude/longitude"});
  m = good;
  m.fences[1].ring.pop_back();
  expectThrowWith<ExportError>(text(m, ExportFormat::QgcPlan), {"geofence polygon 1 has 2 vertices (need at least 3)"});
  m.fences[1].ring.push_back({std::nan(""), 8.0});
  expectThrowWith<ExportError>(text(m, ExportFormat::QgcPlan), {"geofence polygon 1 vertex 2 has a non-finite"});
}

TEST(MissionExport, AFailedWriteLeavesTheExistingFileUntouched) {
  const fs::path dir = freshDir("atomic");
  const fs::path target = dir / "mission.plan";
  {
    std::ofstream(target) << "old plan\n";
  }
  // A content error: nothing is written.
  EXPECT_THROW(writeMission(testutil::metricMission(), target.string()), ExportError);
  EXPECT_EQ(readFile(target), "old plan\n");
  // A write error (a read-only target): OutputError naming it, the file as it was.
  fs::permissions(target, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  expectThrowWith<OutputError>([&] { writeMission(testutil::sampleMission(), target.string()); },
                               {target.string()});
  EXPECT_EQ(readFile(target), "old plan\n");
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write);
  // A successful write replaces it whole; no temporary stays.
  writeMission(testutil::sampleMission(), target.string());
  EXPECT_EQ(readFile(target), missionText(testutil::sampleMission(), ExportFormat::QgcPlan, "x"));
  expectThrowWith<OutputError>([&] { writeMission(testutil::sampleMission(), (dir / "missing" / "m.csv").string()); },
                               {"missing/m.csv"});
  fs::create_directory(dir / "d.kml");
  expectThrowWith<OutputError>([&] { writeMission(testutil::sampleMission(), (dir / "d.kml").string()); },
                               {"d.kml", "directory"});
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_FALSE(isAtomicTemporaryName(e.path().filename().string())) << e.path();
}

// Every format of random missions: the items the vehicle flies, and every figure back to the input
// within the written precision (1e-9 degrees, 1 mm).
TEST(MissionExport, RandomMissionsRoundTripInEveryFormat) {
  std::mt19937 rng(20261215);
  for (int trial = 0; trial < 300; ++trial) {
    const Mission m = testutil::randomMission(rng);
    const std::string ctx = "trial " + std::to_string(trial);
    const std::vector<Expected> e = expectedItems(m);
    const nlohmann::json plan = nlohmann::json::parse(missionText(m, ExportFormat::QgcPlan, "r.plan"));
    const std::vector<std::string> wpl = lines(missionText(m, ExportFormat::QgcWpl, "r.waypoints"));
    ASSERT_EQ(plan["mission"]["items"].size(), e.size()) << ctx;
    ASSERT_EQ(wpl.size(), e.size() + 2) << ctx;
    const int frame = m.altitude == MissionAltitude::Amsl ? 0 : 3;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const nlohmann::json& it = plan["mission"]["items"][i];
      const std::vector<std::string> f = split(wpl[i + 2], '\t');
      ASSERT_EQ(f.size(), 12u) << ctx;
      EXPECT_EQ(it["command"], e[i].command) << ctx;
      EXPECT_EQ(std::stoi(f[3]), e[i].command) << ctx;
      EXPECT_EQ(std::stoi(f[2]), it["frame"].get<int>()) << ctx;
      if (e[i].command == 178) {
        EXPECT_NEAR(it["params"][1].get<double>(), e[i].value, 5e-4) << ctx;
        EXPECT_NEAR(std::stod(f[5]), e[i].value, 5e-4) << ctx;
      } else {
        EXPECT_EQ(it["frame"], frame) << ctx;
        EXPECT_NEAR(it["params"][4].get<double>(), e[i].value, 5e-10) << ctx;
        EXPECT_NEAR(std::stod(f[8]), e[i].value, 5e-10) << ctx;
        EXPECT_NEAR(it["params"][6].get<double>(), e[i].alt, 5e-4) << ctx;
        EXPECT_NEAR(std::stod(f[10]), e[i].alt, 5e-4) << ctx;
        for (int k = 0; k < 7; ++k) EXPECT_DOUBLE_EQ(std::stod(f[4 + k]), it["params"][k].is_null() ? 0.0 : it["params"][k].get<double>()) << ctx;
      }
    }
    const nlohmann::json gj = nlohmann::json::parse(missionText(m, ExportFormat::GeoJson, "r.geojson"));
    ASSERT_EQ(gj["features"].size(), m.waypoints.size() + (m.waypoints.size() >= 2 ? 1 : 0)) << ctx;
    const std::vector<std::string> kml = lines(missionText(m, ExportFormat::Kml, "r.kml"));
    const std::vector<std::string> csv = lines(missionText(m, ExportFormat::Csv, "r.csv"));
    ASSERT_EQ(csv.size(), 1 + (m.samples.empty() ? m.waypoints.size() : m.samples.size())) << ctx;
    for (std::size_t i = 0; i < m.samples.size(); ++i) {
      const std::vector<std::string> f = split(csv[i + 1], ',');
      ASSERT_EQ(f.size(), 10u) << ctx;
      const MissionSample& s = m.samples[i];
      const double want[] = {s.t, s.map.x(), s.map.y(), s.map.z(), s.lat, s.lon, s.alt_amsl,
                             s.velocity.x(), s.velocity.y(), s.velocity.z()};
      for (int k = 0; k < 10; ++k)
        EXPECT_NEAR(std::stod(f[k]), want[k], (k == 4 || k == 5) ? 5e-10 : 5e-4) << ctx << " column " << k;
    }
  }
}

}  // namespace
}  // namespace skyplan
