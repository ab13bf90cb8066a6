// `skyplan plan --export FILE` (docs/formats.md, Exports): the built binary on data/city25.cfg,
// a map without a CRS: .csv holds the route's waypoints; the geographic formats are refused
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

TEST(CmdPlanExport, CsvHoldsTheRouteWaypointsInMapCoordinates) {
  const fs::path out = dir() / "route.csv";
  const CliRun r = run("--json --export " + out.string(), false);
  ASSERT_EQ(r.rc, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exported"], out.string());
  std::istringstream csv(readFile(out));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,x,y,z,lat,lon,alt,vx,vy,vz");
  std::size_t i = 0;
  for (; std::getline(csv, line); ++i) {
    ASSERT_LT(i, j["waypoints"].size());
    double x, y, z;
    ASSERT_EQ(std::sscanf(line.c_str(), ",%lf,%lf,%lf,,,,,,", &x, &y, &z), 3) << line;
    EXPECT_NEAR(x, j["waypoints"][i][0].get<double>(), 5e-4);
    EXPECT_NEAR(y, j["waypoints"][i][1].get<double>(), 5e-4);
    EXPECT_NEAR(z, j["waypoints"][i][2].get<double>(), 5e-4);
    EXPECT_EQ(line.substr(line.size() - 6), ",,,,,,") << "no lat/lon/alt or velocity without a CRS";
  }
  EXPECT_EQ(i, j["waypoints"].size());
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
