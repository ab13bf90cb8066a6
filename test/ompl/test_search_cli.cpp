// The `skyplan plan` and `skyplan scen` subcommands: outputs, exit codes and messages for bad input.
#include "common/TestUtil.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/FclSegmentChecker.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

namespace {

using skyplan::testutil::CliRun;

/// `skyplan ARGS`: stdout and stderr merged, or stdout only.
CliRun run(const std::string& args, bool merge_stderr = true) {
  return skyplan::testutil::runCommand(std::string(SKYPLAN_BINARY_DIR) + "/apps/skyplan/skyplan " +
                                       args + (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

const std::string kData = SKYPLAN_DATA_DIR;

}  // namespace

TEST(SkyplanPlan, JsonOutputAndSavedScene) {
  const std::string scene = std::string(SKYPLAN_BINARY_DIR) + "/test_search_cli_scene.json";
  const CliRun r = run("plan --config " + kData + "/city25.cfg --json --save " + scene, false);
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  for (const char* key : {"waypoints", "path_nodes", "length", "flight_cost", "safety_cost",
                          "planning_seconds", "expansions", "los_checks", "turns"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["waypoints"].front(), nlohmann::json::array({5.5, 5.5, 1.5}));
  EXPECT_EQ(j["waypoints"].back(), nlohmann::json::array({89.5, 89.5, 1.5}));
  EXPECT_EQ(j["path_nodes"].get<std::size_t>(), j["waypoints"].size());
  std::ifstream in(scene);
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["format"], "skyplan-scene/1");
  EXPECT_GT(s["map"]["obstacle_boxes"].size(), 10u);
  EXPECT_EQ(s["paths"][0]["waypoints"], j["waypoints"]);
  std::remove(scene.c_str());
}

TEST(SkyplanPlan, TraditionalPlannerIsAGridPathAndNoCheaper) {
  const CliRun a = run("plan --config " + kData + "/city25.cfg --planner astar --json", false);
  const CliRun b = run("plan --config " + kData + "/city25.cfg --json", false);
  ASSERT_EQ(a.rc, 0);
  ASSERT_EQ(b.rc, 0);
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["los_checks"], 2);  // only the exact start and goal segments
  EXPECT_GT(ja["path_nodes"].get<int>(), jb["path_nodes"].get<int>());
}

TEST(SkyplanPlan, PresetGivenForTheTraditionalPlannerWarns) {
  // --preset names improved A* weights; astar has none, so asking for one is said, not dropped.
  const CliRun a = run("plan --config " + kData + "/city25.cfg --planner astar --preset paper");
  EXPECT_EQ(a.rc, 0);
  EXPECT_NE(a.out.find("warning: --preset applies to improved_astar only"), std::string::npos) << a.out;
  const CliRun b = run("plan --config " + kData + "/city25.cfg --planner astar");
  EXPECT_EQ(b.rc, 0);
  EXPECT_EQ(b.out.find("warning"), std::string::npos) << b.out;
}

TEST(SkyplanPlan, ImprovedOnlyOptionsForTheTraditionalPlanner) {
  // The weights are not read by astar (alpha = beta = 1): said, not dropped; line of sight and
  // the lattice would make it another algorithm: refused (usage, exit 2); --los off and
  // --stride 1 are astar's own values.
  const std::string cfg = "plan --config " + kData + "/city25.cfg --planner astar";
  CliRun r = run(cfg + " --alpha0 2 --beta-min 1.1");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("warning: --alpha0 applies to improved_astar only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: --beta-min applies to improved_astar only"), std::string::npos) << r.out;
  for (const char* opt : {" --los lazy", " --los eager", " --stride 2"}) {
    r = run(cfg + opt);
    EXPECT_EQ(r.rc, 2) << opt << ": " << r.out;
    EXPECT_NE(r.out.find("applies to improved_astar only"), std::string::npos) << opt << ": " << r.out;
  }
  r = run(cfg + " --los off --stride 1 --json", false);
  EXPECT_EQ(r.rc, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["los_checks"], 2);
}

TEST(SkyplanPlan, BadInputs) {
  CliRun r = run("plan --config " + kData + "/city25.cfg --start 500 1 1");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("start"), std::string::npos);
  EXPECT_NE(r.out.find("outside the map"), std::string::npos);
  r = run("plan --config " + kData + "/city25.cfg --goal 50 50 25");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("goal"), std::string::npos);
  r = run("plan --config " + kData + "/city25.cfg --planner rrt");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("improved"), std::string::npos);
  EXPECT_NE(r.out.find("astar"), std::string::npos);
  r = run("plan --config /nonexistent/x.cfg");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("/nonexistent/x.cfg"), std::string::npos);
  r = run("plan --config " + kData + "/city25.cfg --start 1 2");
  EXPECT_EQ(r.rc, 2);
  r = run("plan --config " + kData + "/city25.cfg --gamma -1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("gamma"), std::string::npos);
  r = run("plan");
  EXPECT_EQ(r.rc, 2);
  r = run("plan --config " + kData + "/city25.cfg --preset quick");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("--preset must be paper, fast or precise, got 'quick'"), std::string::npos) << r.out;
}

namespace {

/// The centre of a ground cell inside the first building of data/city25.cfg's map.
Eigen::Vector3d insideABuilding(const skyplan::UrbanMap& map) {
  const auto& b = map.buildings.at(0);
  return {std::floor((b.x0 + b.x1) / 2) + 0.5, std::floor((b.y0 + b.y1) / 2) + 0.5, 1.5};
}

std::string arg(const Eigen::Vector3d& p) {
  char b[96];
  std::snprintf(b, sizeof b, "%.17g %.17g %.17g", p.x(), p.y(), p.z());
  return b;
}

}  // namespace

// The map depends on the config file only: --start / --goal never change it.
TEST(SkyplanPlan, MapDependsOnTheConfigOnly) {
  const skyplan::ConfigFile cfg = skyplan::ConfigFile::load(kData + "/city25.cfg");
  const auto mc = skyplan::parseMapConfig(cfg);
  const auto pc = skyplan::parseProblemConfig(cfg);
  const auto map = skyplan::buildConfigMap(mc, pc);
  const Eigen::Vector3d inside = insideABuilding(map);
  // Sensitivity: keeping the override free (the old tool) would have changed the map.
  ASSERT_FALSE(skyplan::buildMap(mc, {inside, pc.goal}).grid == map.grid);
  const std::string a = std::string(SKYPLAN_BINARY_DIR) + "/test_search_cli_map_a.json";
  const std::string b = std::string(SKYPLAN_BINARY_DIR) + "/test_search_cli_map_b.json";
  const std::string plan = "plan --config " + kData + "/city25.cfg --preset fast --json --save ";
  const CliRun ra = run(plan + a, false);
  const CliRun rb = run(plan + b + " --start " + arg(inside) + " --goal 70.5 20.5 1.5", false);
  ASSERT_EQ(ra.rc, 0) << ra.out;
  EXPECT_EQ(rb.rc, 1) << rb.out;  // the start is refused; the scene is written all the same
  std::ifstream ia(a), ib(b);
  const auto sa = nlohmann::json::parse(ia), sb = nlohmann::json::parse(ib);
  // The scene's map is the grid's obstacle boxes, size, origin, resolution and description.
  EXPECT_EQ(sa["map"], sb["map"]);
  EXPECT_GT(sa["map"]["obstacle_boxes"].size(), 10u);
  EXPECT_NE(sa["map"]["description"].get<std::string>().find(
                "the generator keeps the file's start and goal free"),
            std::string::npos);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

// A --start inside a generated building is refused, never planned through a map that dropped
// the building to keep the start free.
TEST(SkyplanPlan, StartInsideAGeneratedBuildingIsRefused) {
  const skyplan::ConfigFile cfg = skyplan::ConfigFile::load(kData + "/city25.cfg");
  const auto mc = skyplan::parseMapConfig(cfg);
  const auto pc = skyplan::parseProblemConfig(cfg);
  const auto map = skyplan::buildConfigMap(mc, pc);
  const Eigen::Vector3d inside = insideABuilding(map);
  ASSERT_EQ(map.grid.atPoint(inside), skyplan::Voxel::Obstacle);
  // What the old tool did: keeping the command line's start free drops the building.
  ASSERT_NE(skyplan::buildMap(mc, {inside, pc.goal}).grid.atPoint(inside), skyplan::Voxel::Obstacle);
  const std::string p = arg(inside);
  CliRun r = run("plan --config " + kData + "/city25.cfg --start " + p);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("start"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lies inside an obstacle"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("invalid_start"), std::string::npos) << r.out;
  r = run("plan --config " + kData + "/city25.cfg --goal " + p + " --json", false);
  EXPECT_EQ(r.rc, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "invalid_goal");
  EXPECT_NE(j["message"].get<std::string>().find("inside an obstacle"), std::string::npos);
}

TEST(SkyplanPlan, FastPresetAndRefinement) {
  const std::string cfg = "plan --config " + kData + "/city25.cfg --json";
  const CliRun paper = run(cfg + " --preset paper", false),
               refined = run(cfg + " --preset paper --refine", false),
               fast = run(cfg + " --preset fast", false),
               fast_plain = run(cfg + " --preset fast --no-refine", false);
  for (const CliRun* r : {&paper, &refined, &fast, &fast_plain}) ASSERT_EQ(r->rc, 0) << r->out;
  const auto jp = nlohmann::json::parse(paper.out), jr = nlohmann::json::parse(refined.out),
             jf = nlohmann::json::parse(fast.out), jn = nlohmann::json::parse(fast_plain.out);
  // The refinement never raises the cost nor adds a node; the preset floods far less.
  EXPECT_LT(jr["flight_cost"].get<double>(), jp["flight_cost"].get<double>());
  EXPECT_LE(jr["path_nodes"].get<int>(), jp["path_nodes"].get<int>());
  EXPECT_LT(jf["flight_cost"].get<double>(), jn["flight_cost"].get<double>());
  EXPECT_LE(jf["path_nodes"].get<int>(), jn["path_nodes"].get<int>());
  EXPECT_LT(jf["expansions"].get<int>() * 10, jp["expansions"].get<int>());
  EXPECT_EQ(jf["waypoints"].front(), nlohmann::json::array({5.5, 5.5, 1.5}));
  EXPECT_EQ(jf["waypoints"].back(), nlohmann::json::array({89.5, 89.5, 1.5}));
  // The fast preset searches the stride-2 lattice: --stride 1 is the same weights on every cell,
  // which expands more; precise (beta 1.1) costs less than fast.
  const CliRun cells = run(cfg + " --preset fast --stride 1", false),
               precise = run(cfg + " --preset precise", false);
  ASSERT_EQ(cells.rc, 0) << cells.out;
  ASSERT_EQ(precise.rc, 0) << precise.out;
  const auto jc = nlohmann::json::parse(cells.out), jq = nlohmann::json::parse(precise.out);
  EXPECT_GT(jc["expansions"].get<int>(), jf["expansions"].get<int>());
  EXPECT_LT(jq["flight_cost"].get<double>(), jf["flight_cost"].get<double>());
  const CliRun bad = run(cfg + " --preset fast --stride 3", true);
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.out.find("stride must be 1"), std::string::npos) << bad.out;
}

// The tool's default is the fast preset (not the paper's flooding weights): the same path and
// expansions as --preset fast, an order of magnitude fewer expansions than --preset paper on
// city25, and a few hundred on the Delft extract (the paper's weights expand 1.2 million there).
TEST(SkyplanPlan, DefaultIsTheFastPreset) {
  const std::string cfg = "plan --config " + kData + "/city25.cfg --json";
  const CliRun def = run(cfg, false), fast = run(cfg + " --preset fast", false),
               paper = run(cfg + " --preset paper", false);
  for (const CliRun* r : {&def, &fast, &paper}) ASSERT_EQ(r->rc, 0) << r->out;
  const auto jd = nlohmann::json::parse(def.out), jf = nlohmann::json::parse(fast.out),
             jp = nlohmann::json::parse(paper.out);
  EXPECT_EQ(jd["preset"], "fast");
  EXPECT_EQ(jd["planner"], "improved_astar");
  EXPECT_EQ(jd["waypoints"], jf["waypoints"]);
  EXPECT_EQ(jd["expansions"], jf["expansions"]);
  EXPECT_LT(jd["expansions"].get<int>() * 10, jp["expansions"].get<int>());
  const CliRun delft = run("plan --config " + kData + "/delft.cfg --json", false);
  ASSERT_EQ(delft.rc, 0) << delft.out;
  const auto jl = nlohmann::json::parse(delft.out);
  EXPECT_LT(jl["expansions"].get<int>(), 10000) << delft.out;
}

// One vocabulary of planner names: planbench's improved_astar and astar; a near miss (or the old
// name `improved`) gets a did-you-mean, an OMPL planner is pointed to planbench.
TEST(SkyplanPlan, PlannerNamesArePlanbenchsWithDidYouMean) {
  const std::string cfg = "plan --config " + kData + "/city25.cfg";
  CliRun r = run(cfg + " --planner improved_astar --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["planner"], "improved_astar");
  r = run(cfg + " --planner astar --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["planner"], "astar");
  for (const char* typo : {"improved_astr", "improved", "Improved_AStar"}) {
    r = run(cfg + " --planner " + typo);
    EXPECT_EQ(r.rc, 2) << typo;
    EXPECT_NE(r.out.find("unknown planner '" + std::string(typo) +
                         "' (did you mean 'improved_astar'?); known planners: improved_astar, astar"),
              std::string::npos)
        << r.out;
  }
  r = run(cfg + " --planner rrtstar");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("rrtstar runs in planbench"), std::string::npos) << r.out;
  r = run(cfg + " --preset fats");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("(did you mean 'fast'?)"), std::string::npos) << r.out;
}

namespace {
/// A .3dmap wall across a 200 x 200 x 8 map (x = 100, full height): a query across it has no
/// path, and the traditional A* floods half the map (160,000 cells) before it says so.
std::string wallConfig() {
  const std::string dir = std::string(SKYPLAN_BINARY_DIR) + "/";
  std::ofstream m(dir + "test_search_cli_wall.3dmap");
  m << "voxel 200 200 8\n";
  for (int j = 0; j < 200; ++j)
    for (int k = 0; k < 8; ++k) m << "100 " << j << " " << k << "\n";
  std::ofstream c(dir + "test_search_cli_wall.cfg");
  c << "[problem]\nstart.x = 10.5\nstart.y = 100.5\nstart.z = 1.5\n"
       "goal.x = 190.5\ngoal.y = 100.5\ngoal.z = 1.5\n"
       "[map]\nsource = test_search_cli_wall.3dmap\nbuffer = 1\n";
  return dir + "test_search_cli_wall.cfg";
}
}  // namespace

// skyplan plan has a time limit by default (10 s, in the JSON output), and a query that reaches
// its limit says after how many expansions (exit 1).
TEST(SkyplanPlan, TimeLimitByDefaultAndItsMessage) {
  CliRun r = run("plan --config " + kData + "/city25.cfg --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["time_limit"].get<double>(), 10.0);
  const std::string wall = wallConfig();
  r = run("plan --config " + wall + " --planner astar --time-limit 0.005");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("status: timeout (time limit of 0.005 s reached after "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" expansions)"), std::string::npos) << r.out;
  // A limit the query never reaches: it runs to its end (no path), 1e10 s included.
  r = run("plan --config " + wall + " --planner astar --time-limit 1e10 --json", false);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "no_path") << r.out;
  // The one rule of every tool (planbench's too, PlanbenchCli.TimeLimitRulesAreSkyplanPlans).
  for (const char* bad : {"0", "-1", "nan", "inf", "-inf", "abc", "1e999", "''"}) {
    r = run("plan --config " + kData + "/city25.cfg --time-limit " + bad);
    EXPECT_EQ(r.rc, 2) << bad;
    EXPECT_NE(r.out.find("--time-limit must be a finite number of seconds > 0, got '"),
              std::string::npos)
        << r.out;
  }
}

// [vehicle] uav_radius (and --uav-radius): every segment of the path keeps the swept sphere off
// the obstacle cells (FCL), which the point UAV's path on the same query does not; a bad radius
// is refused with its file and line.
TEST(SkyplanPlan, UavRadiusFromTheConfigAndTheCommandLine) {
  std::string text;
  {
    std::ifstream in(kData + "/city25.cfg");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string cfg = std::string(SKYPLAN_BINARY_DIR) + "/test_search_cli_radius.cfg";
  std::ofstream(cfg) << text << "\n[vehicle]\nuav_radius = 0.8\n";
  const skyplan::ConfigFile file = skyplan::ConfigFile::load(cfg);
  const auto map = std::make_shared<const skyplan::UrbanMap>(skyplan::buildConfigMap(
      skyplan::parseMapConfig(file), skyplan::parseProblemConfig(file)));
  const skyplan::FclSegmentChecker sphere(map, 0.8);
  auto waypoints = [](const nlohmann::json& j) {
    std::vector<Eigen::Vector3d> w;
    for (const auto& p : j["waypoints"]) w.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    return w;
  };
  auto clear = [&](const std::vector<Eigen::Vector3d>& w) {
    for (std::size_t i = 1; i < w.size(); ++i)
      if (!sphere.visible(w[i - 1], w[i])) return false;
    return true;
  };
  CliRun r = run("plan --config " + cfg + " --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto jr = nlohmann::json::parse(r.out);
  EXPECT_EQ(jr["uav_radius"].get<double>(), 0.8);
  EXPECT_TRUE(clear(waypoints(jr)));
  const CliRun point = run("plan --config " + kData + "/city25.cfg --json", false);
  ASSERT_EQ(point.rc, 0) << point.out;
  const auto jp = nlohmann::json::parse(point.out);
  EXPECT_EQ(jp["uav_radius"].get<double>(), 0.0);
  EXPECT_FALSE(clear(waypoints(jp)));  // sensitivity: the point UAV's path grazes the buildings
  const CliRun flag = run("plan --config " + kData + "/city25.cfg --uav-radius 0.8 --json", false);
  ASSERT_EQ(flag.rc, 0) << flag.out;
  EXPECT_EQ(nlohmann::json::parse(flag.out)["waypoints"], jr["waypoints"]);
  // Bad radii: the config's with file:line (exit 1), the flag's as usage (exit 2).
  std::ofstream(cfg) << text << "\n[vehicle]\nuav_radius = -0.5\n";
  r = run("plan --config " + cfg);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("test_search_cli_radius.cfg:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("uav_radius"), std::string::npos) << r.out;
  for (const char* bad : {"-1", "nan", "x"}) {
    r = run("plan --config " + kData + "/city25.cfg --uav-radius " + bad);
    EXPECT_EQ(r.rc, 2) << bad;
    EXPECT_NE(r.out.find("--uav-radius must be a finite number of metres >= 0"), std::string::npos)
        << r.out;
  }
  std::remove(cfg.c_str());
}

TEST(SkyplanScen, FirstProblemsMatch) {
  const CliRun r = run("scen --map " + kData + "/Simple.3dmap --scen " + kData +
                        "/Simple.3dmap.3dscen --first 200 --json",
                    false);
  ASSERT_EQ(r.rc, 0) << r.out.substr(0, 500);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["problems"], 200);
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_LT(j["max_abs_error"].get<double>(), 1e-4);
  EXPECT_TRUE(j.contains("total_seconds"));
  EXPECT_GT(j["expansions_per_second"].get<double>(), 0.0);
}

TEST(SkyplanScen, BadInputs) {
  CliRun r = run("scen --map /nonexistent.3dmap --scen " + kData + "/Simple.3dmap.3dscen");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("/nonexistent.3dmap"), std::string::npos);
  r = run("scen --map " + kData + "/Simple.3dmap");
  EXPECT_EQ(r.rc, 2);
  r = run("scen --map " + kData + "/Simple.3dmap --scen " + kData + "/Simple.3dmap.3dscen --first -3");
  EXPECT_EQ(r.rc, 2);
}

namespace {

/// stdout and stderr of one run, apart.
std::pair<std::string, std::string> runApart(const std::string& args, int* rc) {
  const std::string err = std::string(SKYPLAN_BINARY_DIR) + "/test_search_cli_stderr_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string cmd =
      std::string(SKYPLAN_BINARY_DIR) + "/apps/skyplan/skyplan " + args + " 2>" + err;
  const CliRun r = skyplan::testutil::runCommand(cmd);
  *rc = r.rc;
  std::ifstream in(err);
  std::string e((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(err.c_str());
  return {r.out, e};
}

}  // namespace

TEST(SkyplanPlan, CleanTextOutputWithWaypoints) {
  // Nothing on stderr for a good config (no OctoMap library chatter, no warning).
  int rc = -1;
  // The paper's preset keeps every waypoint on a cell centre, which %g below prints exactly.
  const auto [out, err] = runApart("plan --config " + kData + "/city25.cfg --preset paper", &rc);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_EQ(err, "");
  // The waypoints, one a line, as the JSON output gives them.
  const auto j = nlohmann::json::parse(
      run("plan --config " + kData + "/city25.cfg --preset paper --json", false).out);
  std::string list = "  waypoints (" + std::to_string(j["waypoints"].size()) + "):\n";
  for (const auto& w : j["waypoints"]) {
    char b[200];
    std::snprintf(b, sizeof b, "    (%g, %g, %g)\n", w[0].get<double>(), w[1].get<double>(),
                  w[2].get<double>());  // cell centres: %g prints them exactly
    list += b;
  }
  EXPECT_NE(out.find(list), std::string::npos) << list << "\n" << out;
  EXPECT_NE(out.find("  start (5.5, 5.5, 1.5)  goal (89.5, 89.5, 1.5)\n"), std::string::npos) << out;
  // City coordinates in fixed notation, to the millimetre (not 7.825e+04).
  const auto [far, farErr] =
      runApart("plan --config " + kData + "/city25.cfg --start 78250.5 4476300.25 3.0004", &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(far.find("  start (78250.5, 4476300.25, 3)  goal (89.5, 89.5, 1.5)\n"), std::string::npos)
      << far;
  EXPECT_EQ(far.find("e+"), std::string::npos) << far;
  EXPECT_NE(farErr.find("(78250.5, 4476300.25, 3.0004) is outside the map"), std::string::npos) << farErr;
}

// skyplan plan --trajectory: the trajectory of the planned path under [vehicle]'s limits (and the
// command line's), as text and as a JSON object with its samples; bad limits refused.
TEST(SkyplanPlan, TrajectoryOfThePath) {
  CliRun r = run("plan --config " + kData + "/city25.cfg --trajectory --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("trajectory"));
  const auto& t = j["trajectory"];
  for (const char* key : {"duration", "max_speed", "max_accel", "max_climb", "max_descent",
                          "buffer_cost", "collision_free", "samples", "waypoint_times", "leg_speeds"})
    EXPECT_TRUE(t.contains(key)) << key;
  EXPECT_TRUE(t["collision_free"].get<bool>());
  EXPECT_LE(t["max_speed"].get<double>(), 10.0 * (1 + 1e-9));
  EXPECT_LE(t["max_accel"].get<double>(), 2.5 * (1 + 1e-9));
  EXPECT_LE(t["max_climb"].get<double>(), 3.0 * (1 + 1e-9));
  EXPECT_LE(t["max_descent"].get<double>(), 2.0 * (1 + 1e-9));
  EXPECT_GE(t["duration"].get<double>(), j["length"].get<double>() / 10.0);
  EXPECT_EQ(t["waypoint_times"].size(), j["waypoints"].size());
  const auto& s = t["samples"];
  ASSERT_GT(s.size(), 10u);
  EXPECT_EQ(s.front()["t"], 0.0);
  EXPECT_NEAR(s.back()["t"].get<double>(), t["duration"].get<double>(), 1e-9);
  EXPECT_NEAR(s.front()["x"].get<double>(), 5.5, 1e-9);
  EXPECT_NEAR(s.back()["y"].get<double>(), 89.5, 1e-6);
  for (const char* key : {"t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"})
    EXPECT_TRUE(s[3].contains(key)) << key;
  // Without --trajectory, no trajectory.
  r = run("plan --config " + kData + "/city25.cfg --json", false);
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("trajectory"));
  // The command line's limits override [vehicle]'s; the text names the figures.
  r = run("plan --config " + kData + "/city25.cfg --trajectory --json --max-speed 4 --max-climb 0.5",
          false);
  ASSERT_EQ(r.rc, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["trajectory"]["max_speed"].get<double>(), 4.0 * (1 + 1e-9));
  EXPECT_LE(j["trajectory"]["max_climb"].get<double>(), 0.5 * (1 + 1e-9));
  EXPECT_EQ(j["trajectory"]["limits"]["max_speed"], 4.0);
  r = run("plan --config " + kData + "/city25.cfg --trajectory");
  EXPECT_EQ(r.rc, 0);
  for (const char* text : {"trajectory: ", "peak speed", "buffer cost", "collision free"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  // [vehicle] limits from the config; bad ones name the file and line.
  std::string text;
  {
    std::ifstream in(kData + "/city25.cfg");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string cfg = std::string(SKYPLAN_BINARY_DIR) + "/test_search_cli_vehicle.cfg";
  std::ofstream(cfg) << text << "\n[vehicle]\nmax_speed = 3\nmax_accel = 1\n";
  r = run("plan --config " + cfg + " --trajectory --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["trajectory"]["max_speed"].get<double>(), 3.0 * (1 + 1e-9));
  EXPECT_EQ(j["trajectory"]["limits"]["max_accel"], 1.0);
  std::ofstream(cfg) << text << "\n[vehicle]\nmax_accel = -1\n";
  r = run("plan --config " + cfg + " --trajectory");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("vehicle.max_accel"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("must be a finite number > 0"), std::string::npos) << r.out;
  std::remove(cfg.c_str());
  for (const char* bad : {"--max-speed 0", "--max-accel -1", "--max-climb nan", "--max-descent x"}) {
    r = run("plan --config " + kData + "/city25.cfg --trajectory " + bad);
    EXPECT_EQ(r.rc, 2) << bad;
    EXPECT_NE(r.out.find("must be a finite number > 0"), std::string::npos) << bad << ": " << r.out;
  }
}
