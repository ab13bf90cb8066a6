// `skyplan plan` and coordinates: WGS84 in the text and --json outputs of a georeferenced map
// (none for a map without CRS), --start-geo / --goal-geo and [problem] start.lat planning the
// same route as the map-frame points, and the bad forms (exit 2 for usage, 1 naming file:line).
#include "common/TestUtil.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

using skyplan::testutil::CliRun;

CliRun run(const std::string& args, bool merge_stderr = true) {
  return skyplan::testutil::runCommand(std::string(SKYPLAN_BINARY_DIR) + "/apps/skyplan/skyplan " +
                                       args + (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

const std::string kData = SKYPLAN_DATA_DIR;

std::string geoArg(const nlohmann::json& g, const char* alt) {
  char b[128];
  std::snprintf(b, sizeof b, "%.10f %.10f %.6f", g["lat"].get<double>(), g["lon"].get<double>(),
                g[alt].get<double>());
  return b;
}

void expectSameRoute(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_EQ(a["status"], "solved");
  ASSERT_EQ(b["status"], "solved");
  ASSERT_EQ(a["waypoints"].size(), b["waypoints"].size());
  for (std::size_t i = 0; i < a["waypoints"].size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(a["waypoints"][i][k].get<double>(), b["waypoints"][i][k].get<double>(), 1e-3);
}

}  // namespace

TEST(CoordsCli, GeoreferencedMapOutputsCarryWgs84) {
  const CliRun r = run("plan --config " + kData + "/delft.cfg --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["crs"]["crs"], "EPSG:7415");
  EXPECT_EQ(j["crs"]["vertical_datum"], "NAP");
  EXPECT_NE(j["crs"]["name"].get<std::string>().find("RD New"), std::string::npos);
  EXPECT_EQ(j["crs"]["offset"], nlohmann::json::array({0.0, 0.0, 0.0}));
  ASSERT_EQ(j["waypoints_geo"].size(), j["waypoints"].size());
  for (std::size_t i = 0; i < j["waypoints"].size(); ++i) {
    const auto& g = j["waypoints_geo"][i];
    EXPECT_NEAR(g["lat"].get<double>(), 52.01, 0.01);
    EXPECT_NEAR(g["lon"].get<double>(), 4.365, 0.01);
    const double z = j["waypoints"][i][2].get<double>();
    EXPECT_DOUBLE_EQ(g["alt_amsl"].get<double>(), z);  // NAP = the map's z
    EXPECT_NEAR(g["alt_agl"].get<double>(), z - j["crs"]["ground_z"].get<double>(), 1e-9);
  }
  EXPECT_TRUE(j.contains("start_geo") && j.contains("goal_geo"));
  const CliRun t = run("plan --config " + kData + "/delft.cfg", false);
  ASSERT_EQ(t.rc, 0);
  EXPECT_NE(t.out.find("CRS EPSG:7415"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("altitudes AMSL in NAP"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("(84845.5, 447630.5, 3.16)  lat 52.01"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("m AGL"), std::string::npos) << t.out;
}

TEST(CoordsCli, MapWithoutCrsOutputsUnchanged) {
  const CliRun r = run("plan --config " + kData + "/city25.cfg --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"crs", "waypoints_geo", "start_geo", "goal_geo"})
    EXPECT_FALSE(j.contains(key)) << key;
  const CliRun t = run("plan --config " + kData + "/city25.cfg", false);
  EXPECT_EQ(t.out.find("AMSL"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("lat "), std::string::npos) << t.out;
}

TEST(CoordsCli, Wgs84StartAndGoalPlanTheSameRoute) {
  const auto base = nlohmann::json::parse(run("plan --config " + kData + "/delft.cfg --json", false).out);
  // AMSL (NAP) and the default AGL give the same points.
  const CliRun amsl = run("plan --config " + kData + "/delft.cfg --json --altitude amsl --start-geo " +
                              geoArg(base["start_geo"], "alt_amsl") + " --goal-geo " +
                              geoArg(base["goal_geo"], "alt_amsl"),
                          false);
  ASSERT_EQ(amsl.rc, 0) << amsl.out;
  expectSameRoute(base, nlohmann::json::parse(amsl.out));
  const CliRun agl = run("plan --config " + kData + "/delft.cfg --json --start-geo " +
                             geoArg(base["start_geo"], "alt_agl") + " --goal-geo " +
                             geoArg(base["goal_geo"], "alt_agl"),
                         false);
  ASSERT_EQ(agl.rc, 0) << agl.out;
  expectSameRoute(base, nlohmann::json::parse(agl.out));
  // The same in a config file's [problem].
  const std::string cfg = std::string(SKYPLAN_BINARY_DIR) + "/test_coords_cli_delft.cfg";
  char lines[512];
  std::snprintf(lines, sizeof lines,
                "[problem]\naltitude = agl\nstart.lat = %.10f\nstart.lon = %.10f\nstart.alt = %.6f\n"
                "goal.lat = %.10f\ngoal.lon = %.10f\ngoal.alt = %.6f\n",
                base["start_geo"]["lat"].get<double>(), base["start_geo"]["lon"].get<double>(),
                base["start_geo"]["alt_agl"].get<double>(), base["goal_geo"]["lat"].get<double>(),
                base["goal_geo"]["lon"].get<double>(), base["goal_geo"]["alt_agl"].get<double>());
  skyplan::testutil::writeFile(cfg, std::string(lines) + "[map]\nsource = " + kData +
                                        "/delft.json\nheadroom = 20\n");
  const CliRun file = run("plan --config " + cfg + " --json", false);
  ASSERT_EQ(file.rc, 0) << file.out;
  expectSameRoute(base, nlohmann::json::parse(file.out));
  std::remove(cfg.c_str());
}

TEST(CoordsCli, BadForms) {
  CliRun r = run("plan --config " + kData + "/delft.cfg --start 84845.5 447630.5 3.16 --start-geo 52 4.3 3");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("two forms of one point"), std::string::npos) << r.out;
  r = run("plan --config " + kData + "/delft.cfg --goal-geo 52 4.3");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--goal-geo takes three numbers LAT LON ALT"), std::string::npos) << r.out;
  r = run("plan --config " + kData + "/delft.cfg --start-geo 95 4.3 3");
  EXPECT_EQ(r.rc, 2) << r.out;
  r = run("plan --config " + kData + "/delft.cfg --altitude msl");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--altitude must be agl or amsl"), std::string::npos) << r.out;
  r = run("plan --config " + kData + "/city25.cfg --start-geo 52 4.3 3");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("--start-geo: start in WGS84"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no coordinate reference system"), std::string::npos) << r.out;
  const std::string cfg = std::string(SKYPLAN_BINARY_DIR) + "/test_coords_cli_bad.cfg";
  skyplan::testutil::writeFile(cfg, "[problem]\nstart.x = 1\nstart.y = 1\nstart.z = 1\nstart.lat = 52\n"
                                    "goal.x = 2\ngoal.y = 2\ngoal.z = 2\n[map]\nsize = 10 10 4\n");
  r = run("plan --config " + cfg);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("test_coords_cli_bad.cfg:5:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mixed forms"), std::string::npos) << r.out;
  std::remove(cfg.c_str());
}
