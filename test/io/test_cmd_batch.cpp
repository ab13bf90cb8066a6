// skyplan batch, run as a program: results in input order and identical for any thread count,
// equal to skyplan plan's answer, bad lines in place, the summary, exit codes.
#include "common/TestUtil.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace skyplan;
using testutil::CliRun;

namespace {

const std::string kData = SKYPLAN_DATA_DIR;
const std::string kBin = SKYPLAN_BINARY_DIR;

CliRun tool(const std::string& args, const std::string& redirect = " 2>/dev/null") {
  return testutil::runCommand(kBin + "/apps/skyplan/skyplan " + args + redirect);
}

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

/// Random free cell centres of city25 as a query CSV (with three bad lines mixed in).
std::string city25Queries(std::size_t n, std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& pts) {
  const ConfigFile cfg = ConfigFile::load(kData + "/city25.cfg");
  const UrbanMap map = buildConfigMap(parseMapConfig(cfg), parseProblemConfig(cfg));
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, map.grid.size() - 1);
  auto freePoint = [&] {
    for (;;) {
      const std::size_t i = pick(rng);
      if (map.grid.at(i) == Voxel::Free) return map.grid.cellCenter(map.grid.cellOf(i));
    }
  };
  std::ostringstream csv;
  csv.precision(17);
  csv << "id,start_x,start_y,start_z,goal_x,goal_y,goal_z\n";
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d s = freePoint(), g = freePoint();
    pts.push_back({s, g});
    csv << "q" << k << "," << s.x() << "," << s.y() << "," << s.z() << "," << g.x() << "," << g.y()
        << "," << g.z() << "\n";
    if (k == 3) csv << "short,1,2\n";
    if (k == 7) csv << "word,1,2,3,4,x,6\n";
  }
  csv << "outside,1,1,1,500,500,1\n";
  return csv.str();
}

}  // namespace

TEST(SkyplanBatch, InputOrderAnyThreadCountAndBadLinesInPlace) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pts;
  const std::string q = testutil::writeFile(kBin + "/test_cmd_batch_q.csv", city25Queries(30, pts));
  const std::string out1 = kBin + "/test_cmd_batch_r1.jsonl", out2 = kBin + "/test_cmd_batch_r2.jsonl";
  const std::string cfg = kData + "/city25.cfg";
  const CliRun a = tool("batch --config " + cfg + " --queries " + q + " --threads 1 --out " + out1);
  const CliRun b = tool("batch --config " + cfg + " --queries " + q + " --threads 2 --out " + out2);
  EXPECT_EQ(a.rc, 1);  // some queries fail (the bad lines, the goal outside the map)
  EXPECT_EQ(b.rc, 1);
  const auto ra = jsonLines(testutil::readFile(out1)), rb = jsonLines(testutil::readFile(out2));
  ASSERT_EQ(ra.size(), 33u);
  ASSERT_EQ(rb.size(), 33u);
  std::size_t solved = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    nlohmann::json x = ra[i], y = rb[i];
    x.erase("planning_seconds");
    y.erase("planning_seconds");
    EXPECT_EQ(x, y) << "line " << i;
    for (const char* key : {"id", "status", "waypoints"}) EXPECT_TRUE(ra[i].contains(key)) << key;
    if (ra[i]["status"] == "solved") {
      ++solved;
      for (const char* key : {"planning_seconds", "length", "flight_cost"})
        EXPECT_TRUE(ra[i].contains(key)) << key;
    }
  }
  EXPECT_GE(solved, 25u);
  // Input order, the bad lines where they were, each with its file:line.
  EXPECT_EQ(ra[0]["id"], "q0");
  EXPECT_EQ(ra[4]["id"], "short");
  EXPECT_EQ(ra[4]["status"], "invalid_query");
  EXPECT_EQ(ra[4]["message"], q + ":6: 3 fields, the header has 7");
  EXPECT_EQ(ra[9]["id"], "word");
  EXPECT_EQ(ra[9]["message"], q + ":11: goal_y is not a finite number: 'x'");
  EXPECT_EQ(ra[32]["id"], "outside");
  EXPECT_EQ(ra[32]["status"], "invalid_goal");
  EXPECT_EQ(ra[31]["id"], "q29");

  // A solved line is what skyplan plan answers for the same start and goal.
  for (int k : {0, 5, 17}) {
    const auto& [s, g] = pts[k];
    std::ostringstream args;
    args.precision(17);
    args << "plan --config " << cfg << " --json --start " << s.x() << " " << s.y() << " " << s.z()
         << " --goal " << g.x() << " " << g.y() << " " << g.z();
    const CliRun p = tool(args.str());
    const auto j = nlohmann::json::parse(p.out);
    std::size_t line = static_cast<std::size_t>(k) + (k > 3 ? 1 : 0) + (k > 7 ? 1 : 0);
    ASSERT_EQ(ra[line]["id"], "q" + std::to_string(k));
    EXPECT_EQ(ra[line]["waypoints"], j["waypoints"]) << "query " << k;
    EXPECT_EQ(ra[line]["flight_cost"], j["flight_cost"]) << "query " << k;
  }
}

TEST(SkyplanBatch, JsonLinesStdoutSummaryAndExitZero) {
  const std::string q = testutil::writeFile(
      kBin + "/test_cmd_batch_q.jsonl",
      "{\"id\": 1, \"start\": [5.5, 5.5, 1.5], \"goal\": [89.5, 89.5, 1.5]}\n"
      "{\"id\": \"b\", \"start\": [89.5, 89.5, 1.5], \"goal\": [5.5, 5.5, 1.5]}\n");
  const std::string err = kBin + "/test_cmd_batch_err.txt";
  const CliRun r = tool("batch --config " + kData + "/city25.cfg --queries " + q + " --json",
                        " 2>" + err);
  EXPECT_EQ(r.rc, 0) << testutil::readFile(err);
  const auto lines = jsonLines(r.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["id"], "1");
  EXPECT_EQ(lines[1]["id"], "b");
  EXPECT_EQ(lines[0]["waypoints"].front(), nlohmann::json::array({5.5, 5.5, 1.5}));
  const auto summary = nlohmann::json::parse(testutil::readFile(err));
  EXPECT_EQ(summary["queries"], 2);
  EXPECT_EQ(summary["solved"], 2);
  EXPECT_EQ(summary["failed"], 0);
  EXPECT_GT(summary["queries_per_second"].get<double>(), 0.0);
  // Text summary without --json.
  const CliRun t = tool("batch --config " + kData + "/city25.cfg --queries " + q, " 2>&1 >/dev/null");
  EXPECT_NE(t.out.find("skyplan batch: 2 queries, 2 solved, 0 failed"), std::string::npos) << t.out;
}

TEST(SkyplanBatch, WgsQueriesNeedACrs) {
  const std::string q = testutil::writeFile(
      kBin + "/test_cmd_batch_geo.csv",
      "id,start_lat,start_lon,start_alt,goal_x,goal_y,goal_z\ng,52,4.3,10,5.5,5.5,1.5\n");
  const CliRun r = tool("batch --config " + kData + "/city25.cfg --queries " + q);
  EXPECT_EQ(r.rc, 1);
  const auto lines = jsonLines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["status"], "invalid_query");
  EXPECT_NE(lines[0]["message"].get<std::string>().find(q + ":2: a WGS84 point needs a map with a CRS"),
            std::string::npos);
}

TEST(SkyplanBatch, BadFilesAndUsage) {
  const std::string cfg = kData + "/city25.cfg";
  CliRun r = tool("batch --config " + cfg + " --queries " + kBin + "/no_such_queries.csv", " 2>&1");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("no_such_queries.csv: cannot open query file"), std::string::npos) << r.out;
  const std::string bad = testutil::writeFile(kBin + "/test_cmd_batch_bad.csv", "id,x,y\n1,2,3\n");
  r = tool("batch --config " + cfg + " --queries " + bad, " 2>&1");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find(bad + ":1: the header must give start_x"), std::string::npos) << r.out;
  r = tool("batch --config " + cfg, " 2>&1");
  EXPECT_EQ(r.rc, 2);
  r = tool("batch --config " + cfg + " --queries " + bad + " --preset fats", " 2>&1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("did you mean 'fast'"), std::string::npos) << r.out;
  r = tool("batch --config " + cfg + " --queries " + bad + " --time-limit 0", " 2>&1");
  EXPECT_EQ(r.rc, 2);
  // A sphere UAV is skyplan plan's (FCL); the batch refuses it instead of planning for a point.
  const std::string sphere = testutil::writeFile(
      kBin + "/test_cmd_batch_sphere.cfg",
      "[map]\nsource = generate\nsize = 20 20 5\n[vehicle]\nuav_radius = 0.5\n");
  const std::string q = testutil::writeFile(kBin + "/test_cmd_batch_one.csv",
                                            "id,start_x,start_y,start_z,goal_x,goal_y,goal_z\n1,0.5,0.5,0.5,2.5,2.5,0.5\n");
  r = tool("batch --config " + sphere + " --queries " + q, " 2>&1");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("uav_radius 0.5 m: the batch plans for a point UAV"), std::string::npos) << r.out;
}

TEST(SkyplanBatch, WgsQueriesOnAGeoreferencedMapPlanAsTheirMapPoints) {
  // Delft (EPSG:7415): the config's start and goal in WGS84 (AGL, as skyplan plan reports them)
  // plan the route skyplan plan finds for the map-frame points, and the lines carry WGS84.
  const std::string cfg = kData + "/delft.cfg";
  const CliRun p = tool("plan --config " + cfg + " --json");
  ASSERT_EQ(p.rc, 0);
  const auto j = nlohmann::json::parse(p.out);
  const auto& s = j["waypoints_geo"].front();
  const auto& g = j["waypoints_geo"].back();
  std::ostringstream csv;
  csv.precision(17);
  csv << "id,start_lat,start_lon,start_alt,goal_lat,goal_lon,goal_alt\n"
      << "geo," << s["lat"].get<double>() << "," << s["lon"].get<double>() << "," << s["alt_agl"].get<double>()
      << "," << g["lat"].get<double>() << "," << g["lon"].get<double>() << "," << g["alt_agl"].get<double>() << "\n";
  const std::string q = testutil::writeFile(kBin + "/test_cmd_batch_delft.csv", csv.str());
  const CliRun b = tool("batch --config " + cfg + " --queries " + q);
  EXPECT_EQ(b.rc, 0) << b.out;
  const auto lines = jsonLines(b.out);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(lines[0]["status"], "solved");
  const auto& got = lines[0]["waypoints"];
  ASSERT_EQ(got.size(), j["waypoints"].size());
  for (std::size_t i = 0; i < got.size(); ++i)
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(got[i][a].get<double>(), j["waypoints"][i][a].get<double>(), 1e-3) << i;
  ASSERT_EQ(lines[0]["waypoints_wgs84"].size(), got.size());
  EXPECT_NEAR(lines[0]["waypoints_wgs84"][0]["lat"].get<double>(), s["lat"].get<double>(), 1e-8);
}
