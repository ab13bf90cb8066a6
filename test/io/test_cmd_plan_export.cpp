// `skyplan plan --export FILE` (docs/formats.md, Exports): the built binary on data/city25.cfg,
// a map without a CRS: .csv holds the route's sampled trajectory; the geographic formats are refused
// before the search, an unknown extension is a usage error, and no failure touches an old file.
#include "common/TestUtil.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using skyplan::testutil::CliRun;

const std::string kCity = std::string(SKYPLAN_DATA_DIR) + "/city25.cfg";

CliRun run(const std::string& args, bool merge_stderr = true) {
  return skyplan::testutil::runCommand(std::string(SKYPLAN_TOOL) + " plan --config " + kCity + " " +
                                       args + (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

fs::path dir() {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path d = fs::path(SKYPLAN_BINARY_DIR) / "test_cmd_plan_export" / test;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CmdPlanExport, CsvHoldsTheSampledTrajectoryInMapCoordinates) {
  // The .csv is the route's trajectory (the same as --trajectory --json's samples), every 0.1 s
  // from the start at rest to the goal at rest; without a CRS its lat/lon/alt columns are empty.
  const fs::path out = dir() / "route.csv";
  const CliRun r = run("--json --trajectory --export " + out.string(), false);
  ASSERT_EQ(r.rc, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exported"], out.string());
  const auto& samples = j["trajectory"]["samples"];
  std::istringstream csv(readFile(out));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,x,y,z,lat,lon,alt,vx,vy,vz");
  std::size_t i = 0;
  for (; std::getline(csv, line); ++i) {
    ASSERT_LT(i, samples.size());
    double t, x, y, z, vx, vy, vz;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,,,,%lf,%lf,%lf", &t, &x, &y, &z, &vx, &vy, &vz), 7)
        << line;
    EXPECT_NEAR(t, samples[i]["t"].get<double>(), 5e-4);
    EXPECT_NEAR(x, samples[i]["x"].get<double>(), 5e-4);
    EXPECT_NEAR(y, samples[i]["y"].get<double>(), 5e-4);
    EXPECT_NEAR(z, samples[i]["z"].get<double>(), 5e-4);
    EXPECT_NEAR(vx, samples[i]["vx"].get<double>(), 5e-4);
    EXPECT_NEAR(vz, samples[i]["vz"].get<double>(), 5e-4);
  }
  EXPECT_EQ(i, samples.size());
  EXPECT_NEAR(samples.front()["x"].get<double>(), j["waypoints"].front()[0].get<double>(), 1e-9);
  EXPECT_NEAR(samples.back()["y"].get<double>(), j["waypoints"].back()[1].get<double>(), 1e-9);
  const CliRun text = run("--export " + out.string());
  EXPECT_EQ(text.rc, 0);
  EXPECT_NE(text.out.find("route exported to " + out.string()), std::string::npos) << text.out;
}

TEST(CmdPlanExport, GeographicFormatsWithoutACrsAreRefusedBeforeTheSearch) {
  const fs::path d = dir();
  for (const std::string name : {"r.plan", "r.waypoints", "r.geojson", "r.KML"}) {
    const fs::path out = d / name;
    const CliRun r = run("--export " + out.string());
    EXPECT_EQ(r.rc, 1) << r.out;
    EXPECT_NE(r.out.find("skyplan plan: error: " + out.string() + ": the map has no CRS"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("needs latitude/longitude; the metric formats need none: .csv"), std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("status:"), std::string::npos) << "searched before refusing: " << r.out;
    EXPECT_FALSE(fs::exists(out));
  }
  // An existing file of that name stays as it was.
  const fs::path old = d / "old.plan";
  std::ofstream(old) << "keep\n";
  EXPECT_EQ(run("--export " + old.string()).rc, 1);
  EXPECT_EQ(readFile(old), "keep\n");
}

TEST(CmdPlanExport, UnknownExtensionIsAUsageErrorAndNoRouteExportsNothing) {
  const fs::path d = dir();
  const CliRun bad = run("--export " + (d / "r.txt").string());
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("the known extensions are .plan (QGroundControl), .waypoints (QGC WPL 110), .geojson, .kml, .csv"),
            std::string::npos)
      << bad.out;
  EXPECT_EQ(run("--export " + (d / "noext").string()).rc, 2);
  const fs::path out = d / "r.csv";
  std::ofstream(out) << "old\n";
  const CliRun none = run("--goal 500 500 1.5 --export " + out.string());
  EXPECT_EQ(none.rc, 1);
  EXPECT_NE(none.out.find("no route: nothing exported to " + out.string()), std::string::npos) << none.out;
  EXPECT_EQ(readFile(out), "old\n");
  const CliRun unwritable = run("--export " + (d / "missing" / "r.csv").string());
  EXPECT_EQ(unwritable.rc, 1);
  EXPECT_NE(unwritable.out.find("missing/r.csv"), std::string::npos) << unwritable.out;
}

}  // namespace

namespace {

const std::string kDelftFenced = std::string(SKYPLAN_DATA_DIR) + "/delft_fenced.cfg";

CliRun runDelft(const std::string& args) {
  return skyplan::testutil::runCommand(std::string(SKYPLAN_TOOL) + " plan --config " + kDelftFenced +
                                       " " + args + " 2>/dev/null");
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

}  // namespace

// A georeferenced map (Delft, EPSG:7415) with a WGS84 no-fly zone: every format carries the
// route's WGS84 waypoints as `--json` prints them, the .plan its altitudes in the frame asked
// for, the trajectory's speeds and the zone as a geofence.
TEST(CmdPlanExport, GeoreferencedRouteInEveryFormat) {
  const fs::path d = dir();
  const CliRun plan = runDelft("--json");
  ASSERT_EQ(plan.rc, 0) << plan.out;
  const auto j = nlohmann::json::parse(plan.out);
  const auto& geo = j["waypoints_geo"];
  ASSERT_GE(geo.size(), 2u);

  for (const std::string alt : {"home", "amsl"}) {
    const fs::path p = d / ("route_" + alt + ".plan");
    ASSERT_EQ(runDelft("--export " + p.string() + " --export-altitude " + alt).rc, 0);
    const auto q = nlohmann::json::parse(readFile(p));
    EXPECT_EQ(q["fileType"], "Plan");
    const auto& items = q["mission"]["items"];
    std::vector<nlohmann::json> nav;  // takeoff, waypoints, land: the items with a position
    for (const auto& it : items)
      if (it["command"] != 178) nav.push_back(it);
    ASSERT_EQ(nav.size(), geo.size() + 1);  // takeoff at waypoint 0, then each waypoint, land
    EXPECT_EQ(nav.front()["command"], 22);
    EXPECT_EQ(nav.back()["command"], 21);
    const double home_agl = geo[0]["alt_agl"].get<double>() ;
    for (std::size_t i = 0; i < geo.size(); ++i) {
      const auto& it = nav[i];
      EXPECT_EQ(it["frame"], alt == "home" ? 3 : 0) << i;
      EXPECT_NEAR(it["params"][4].get<double>(), geo[i]["lat"].get<double>(), 1e-8) << i;
      EXPECT_NEAR(it["params"][5].get<double>(), geo[i]["lon"].get<double>(), 1e-8) << i;
      // Home is the ground below the start: a relative altitude is the height above the ground.
      const double want = alt == "home" ? geo[i]["alt_agl"].get<double>()
                                        : geo[i]["alt_amsl"].get<double>();
      EXPECT_NEAR(it["params"][6].get<double>(), want, 1e-3) << i;
    }
    EXPECT_GT(home_agl, 0.0);
    // Speed changes from the trajectory, never above [vehicle] max_speed (default 10 m/s).
    int speed_items = 0;
    for (const auto& it : items)
      if (it["command"] == 178) {
        ++speed_items;
        EXPECT_GT(it["params"][1].get<double>(), 0.0);
        EXPECT_LE(it["params"][1].get<double>(), 10.0 + 1e-9);
      }
    EXPECT_GE(speed_items, 1);
    // The crane zone as written in the config, an exclusion polygon.
    const auto& polys = q["geoFence"]["polygons"];
    ASSERT_EQ(polys.size(), 1u);
    EXPECT_EQ(polys[0]["inclusion"], false);
    EXPECT_EQ(polys[0]["polygon"], nlohmann::json::parse(
                                       "[[52.01215, 4.3664], [52.01215, 4.3674], [52.0116, 4.3674], [52.0116, 4.3664]]"));
  }

  const fs::path wpl = d / "route.waypoints", gj = d / "route.geojson", kml = d / "route.kml",
                 csv = d / "route.csv";
  for (const fs::path& p : {wpl, gj, kml, csv}) ASSERT_EQ(runDelft("--export " + p.string()).rc, 0) << p;
  const auto w = lines(readFile(wpl));
  ASSERT_GE(w.size(), geo.size() + 3);
  EXPECT_EQ(w[0], "QGC WPL 110");
  const auto g = nlohmann::json::parse(readFile(gj));
  const nlohmann::json* line = nullptr;
  for (const auto& f : g["features"])
    if (f["geometry"]["type"] == "LineString") line = &f["geometry"]["coordinates"];
  ASSERT_NE(line, nullptr);
  ASSERT_EQ(line->size(), geo.size());
  for (std::size_t i = 0; i < geo.size(); ++i) {
    EXPECT_NEAR((*line)[i][0].get<double>(), geo[i]["lon"].get<double>(), 1e-8);
    EXPECT_NEAR((*line)[i][1].get<double>(), geo[i]["lat"].get<double>(), 1e-8);
  }
  EXPECT_NE(readFile(kml).find("<LineString>"), std::string::npos);
  const auto c = lines(readFile(csv));
  ASSERT_GT(c.size(), 10u);  // the sampled trajectory, every 0.1 s
  EXPECT_EQ(c[0], "t,x,y,z,lat,lon,alt,vx,vy,vz");
  EXPECT_EQ(c[1].rfind("0,84845.5,447630.5,3.16,52.01259", 0), 0u) << c[1];
}

TEST(CmdPlanExport, BadExportAltitudeIsAUsageError) {
  const CliRun r = runDelft("--export x.plan --export-altitude agl");
  EXPECT_EQ(r.rc, 2);
}
