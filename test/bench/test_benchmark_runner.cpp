// A short benchmark run end to end: the log converts with Debian's ompl_benchmark_statistics
// into a Planner Arena database whose runs carry planbench's extra columns with plausible values,
// and whose experiment carries the map's parameters and the OMPL version.
#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/geo/GeoFrame.h"
#include "skyplan/ompl/FclSegmentChecker.h"
#include "skyplan/source/MapSource.h"

#include <ompl/config.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <iterator>
#include <stdexcept>
#include <limits>
#include <string>
#include <vector>

using namespace skyplan;
namespace fs = std::filesystem;

namespace {

// A small generated city (30 x 30 x 8 cells, 15 %), corner to corner near the ground.
const char* kConfig =
    "[problem]\n"
    "name = runner_test\n"
    "start.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\n"
    "goal.x = 28.5\ngoal.y = 28.5\ngoal.z = 1.5\n"
    "[map]\n"
    "size = 30 30 8\n"
    "density = 0.15\n"
    "seed = 7\n"
    "height = 3 7\n"
    "[benchmark]\n"
    "time_limit = 0.5\n"
    "run_count = 2\n"
    "simplify = 1\n"
    "save_paths = all\n"
    "seed = 42\n"
    "update_interval = 0.02\n"
    "[planner]\n"
    "improved_astar=\n"
    "astar=\n"
    "rrtconnect=\n"
    "rrtstar=\n"
    "prm=\n";

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return "popen failed";
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = ::pclose(p);
  if (rc != 0) out = "EXIT " + std::to_string(rc) + ": " + out;
  return out;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string l;
  while (std::getline(ss, l))
    if (!l.empty()) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string c;
  while (std::getline(ss, c, sep)) out.push_back(c);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(SKYPLAN_BINARY_DIR) / "test-bench-tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A config text read as planbench reads its file, writing its outputs into `output`.
BenchmarkConfig configFrom(const std::string& text, const std::string& name,
                           const std::string& output,
                           const PlannerRegistry& registry = skyplanPlannerRegistry()) {
  ConfigFile cfg = ConfigFile::parse(text, name);
  BenchmarkOverrides o;
  o.output = output;
  applyOverrides(cfg, o);
  return parseBenchmarkConfig(cfg, registry, o);
}

}  // namespace

TEST(BenchmarkRunner, ShortRunConvertsToPlannerArenaDatabase) {
  const fs::path dir = tempDir("runner");
  const BenchmarkConfig config = configFrom(kConfig, "runner_test.cfg", dir.string());
  ASSERT_TRUE(config.warnings.empty()) << config.warnings.front().text();

  const BenchmarkReport report = runBenchmark(config);
  ASSERT_EQ(report.planners.size(), 5u);
  ASSERT_TRUE(fs::exists(report.log_path));
  EXPECT_EQ(fs::path(report.log_path).filename(), "runner_test.log");
  for (const auto& p : report.planners) EXPECT_EQ(p.runs.size(), 2u) << p.label;

  // The grid planners are deterministic and always solve this map; so does RRT-Connect in 0.5 s.
  for (const auto& s : report.summaries) {
    if (s.type == "improved_astar" || s.type == "astar" || s.type == "rrtconnect") {
      EXPECT_EQ(s.solved, 2u) << s.label;
    }
  }
  ASSERT_TRUE(report.reference.available);
  EXPECT_GT(report.reference.reference_cost, 0.0);
  // The reference figures against the runs themselves: the median of improved A*'s solved
  // costs, the lowest solved cost of any run (and a planner that has it), and their gap.
  {
    std::vector<double> ref_costs;
    double lowest = std::numeric_limits<double>::infinity();
    std::string lowest_labels;
    for (const auto& p : report.planners)
      for (const auto& r : p.runs) {
        if (!r.solved) continue;
        if (p.type == "improved_astar") ref_costs.push_back(r.objective_cost);
        lowest = std::min(lowest, r.objective_cost);
      }
    for (const auto& p : report.planners)
      for (const auto& r : p.runs)
        if (r.solved && r.objective_cost == lowest) lowest_labels += "|" + p.label + "|";
    ASSERT_EQ(ref_costs.size(), 2u);
    EXPECT_DOUBLE_EQ(report.reference.reference_cost, 0.5 * (ref_costs[0] + ref_costs[1]));
    EXPECT_EQ(report.reference.best_cost, lowest);
    EXPECT_NE(lowest_labels.find("|" + report.reference.best_label + "|"), std::string::npos)
        << report.reference.best_label << " vs " << lowest_labels;
    EXPECT_NEAR(report.reference.gap_percent,
                100.0 * (report.reference.reference_cost - lowest) / lowest, 1e-9);
  }

  // The log converts (Debian's ompl-demos).
  const fs::path db = dir / "runner_test.db";
  const std::string conv =
      run("/usr/bin/ompl_benchmark_statistics '" + report.log_path + "' -d '" + db.string() + "'");
  ASSERT_EQ(conv.rfind("EXIT", 0), std::string::npos) << conv;
  ASSERT_TRUE(fs::exists(db)) << conv;

  auto sql = [&](const std::string& q) {
    return run("sqlite3 -separator '|' '" + db.string() + "' \"" + q + "\"");
  };
  // Planner names as OMPL logs them.
  const auto names = lines(sql("SELECT name FROM plannerConfigs ORDER BY id"));
  ASSERT_EQ(names.size(), 5u) << sql("SELECT name FROM plannerConfigs");
  EXPECT_EQ(names[0], "geometric_ImprovedAStar");
  EXPECT_EQ(names[2], "geometric_RRTConnect");

  // The extra columns exist.
  const std::string cols = sql("SELECT name FROM pragma_table_info('runs')");
  for (const char* c : {"flight_cost", "safety_cost", "solution_cost", "path_nodes",
                        "direction_changes", "total_turn_angle", "largest_turn_angle",
                        "smallest_clearance", "expansions", "line_of_sight_checks",
                        "length_simplified_flight_cost", "length_simplified_solution_length",
                        "length_simplified_path_nodes", "length_simplification_time"}) {
    EXPECT_NE(cols.find(std::string(c) + "\n"), std::string::npos) << c << " in\n" << cols;
  }
  // ... with plausible values for every solved run.
  const double straight = std::sqrt(2.0) * 27.0;  // start-goal distance, metres
  const auto rows = lines(sql(
      "SELECT p.name, r.flight_cost, r.safety_cost, r.solution_length, r.path_nodes, "
      "r.direction_changes, r.total_turn_angle, r.largest_turn_angle, r.smallest_clearance, "
      "r.expansions, r.line_of_sight_checks, r.solution_cost FROM runs r JOIN plannerConfigs p "
      "ON r.plannerid = p.id WHERE r.solved = 1"));
  ASSERT_GE(rows.size(), 6u);  // at least the A* pair and RRT-Connect, twice each
  for (const auto& row : rows) {
    const auto v = split(row, '|');
    ASSERT_EQ(v.size(), 12u) << row;
    const double flight = std::stod(v[1]), safety = std::stod(v[2]), length = std::stod(v[3]);
    const long nodes = std::stol(v[4]), turns = std::stol(v[5]);
    const double total = std::stod(v[6]), largest = std::stod(v[7]);
    const long expansions = std::stol(v[9]), los = std::stol(v[10]);
    // OMPL logs its "solution length" with 6 significant digits: relative tolerance 1e-5.
    EXPECT_GE(length, straight * (1.0 - 1e-5)) << row;
    EXPECT_NEAR(flight, length + safety, 1e-5 * flight) << row;  // gamma = 1
    EXPECT_GE(safety, 0.0) << row;
    EXPECT_GE(nodes, 2) << row;
    EXPECT_LE(turns, nodes - 2) << row;
    EXPECT_GE(total, largest - 1e-9) << row;
    EXPECT_LE(largest, 180.0 + 1e-9) << row;
    if (!v[8].empty()) {
      EXPECT_GE(std::stod(v[8]), 0.0) << row;  // clearance, metres
    }
    EXPECT_GT(expansions, 0) << row;
    EXPECT_GE(los, 0) << row;
    // The objective is the flight cost: the planner's cost and planbench's figure agree
    // (relative 1e-6: both sum the same exact segment costs).
    EXPECT_NEAR(std::stod(v[11]), flight, 1e-6 * flight) << row;
  }
  // The improved A* has fewer path nodes than the traditional one.
  const auto nodes = lines(sql(
      "SELECT p.name, MIN(r.path_nodes) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id "
      "WHERE p.name LIKE '%AStar' GROUP BY p.name ORDER BY p.name"));
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_LT(std::stol(split(nodes[1], '|')[1]), std::stol(split(nodes[0], '|')[1]));

  // Experiment parameters: the map and the OMPL version.
  const auto exp = lines(sql("SELECT map_source, map_size, map_resolution, map_seed, map_buffer, "
                             "ompl_version, map_density, runcount, timelimit FROM experiments"));
  ASSERT_EQ(exp.size(), 1u);
  const auto e = split(exp[0], '|');
  ASSERT_EQ(e.size(), 9u) << exp[0];
  EXPECT_EQ(e[0], "generate");
  EXPECT_EQ(e[1], "30x30x8");
  EXPECT_DOUBLE_EQ(std::stod(e[2]), 1.0);
  EXPECT_EQ(e[3], "7");
  EXPECT_DOUBLE_EQ(std::stod(e[4]), 1.0);
  EXPECT_EQ(std::stol(e[5]), long(OMPL_VERSION_VALUE));
  EXPECT_GT(std::stod(e[6]), 0.05);  // measured footprint density of a 15 % city
  EXPECT_LT(std::stod(e[6]), 0.30);
  EXPECT_EQ(e[7], "2");
  EXPECT_DOUBLE_EQ(std::stod(e[8]), 0.5);
  EXPECT_NE(sql("SELECT version FROM experiments").find("OMPL 1."), std::string::npos);

  // Progress samples of RRT*'s best cost are in the database (the "time to reach" figure).
  const auto prog = lines(sql(
      "SELECT COUNT(*) FROM progress g JOIN runs r ON g.runid = r.id JOIN plannerConfigs p ON "
      "r.plannerid = p.id WHERE p.name = 'geometric_RRTstar'"));
  ASSERT_EQ(prog.size(), 1u);
  EXPECT_GT(std::stol(prog[0]), 5);  // 0.5 s at one sample per 0.02 s, two runs

  // save_paths = all: every solved run's path in the scene file, from start to goal.
  ASSERT_FALSE(report.scene_path.empty());
  std::ifstream sf(report.scene_path);
  ASSERT_TRUE(sf.good()) << report.scene_path;
  const nlohmann::json scene = nlohmann::json::parse(sf);
  EXPECT_EQ(scene.at("format"), "skyplan-scene/1");
  std::size_t solvedRuns = 0;
  for (const auto& p : report.planners)
    for (const auto& r : p.runs) solvedRuns += r.solved ? 1 : 0;
  ASSERT_EQ(scene.at("paths").size(), solvedRuns);
  EXPECT_FALSE(scene.at("map").at("obstacle_boxes").empty());
  for (const auto& path : scene.at("paths")) {
    const auto& w = path.at("waypoints");
    ASSERT_GE(w.size(), 2u);
    EXPECT_NEAR(w.front()[0].get<double>(), 1.5, 1e-9);  // exact start and goal
    EXPECT_NEAR(w.back()[1].get<double>(), 28.5, 1e-9);
  }

  // The summary names every planner and the figures.
  const std::string summary = formatSummary(report);
  for (const auto& p : report.planners) EXPECT_NE(summary.find(p.label), std::string::npos);
  EXPECT_NE(summary.find("ImprovedAStar is"), std::string::npos) << summary;
  ASSERT_EQ(report.references.size(), 1u);
}

TEST(BenchmarkRunner, InvalidStartIsBadInput) {
  std::string text = kConfig;
  text.replace(text.find("start.z = 1.5"), 13, "start.z = -3.0");
  const BenchmarkConfig config = configFrom(text, "bad_start.cfg", tempDir("bad_start").string());
  try {
    runBenchmark(config);
    FAIL() << "no error";
  } catch (const BenchmarkError& e) {
    EXPECT_NE(std::string(e.what()).find("start"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the map"), std::string::npos) << e.what();
  }
}

// [vehicle] uav_radius reaches every planner: each saved path keeps the swept sphere off the
// obstacle cells (the grid planners repair against the FCL motion validator), and the log says it.
TEST(BenchmarkRunner, UavRadiusFromTheVehicleSection) {
  std::string text = kConfig;
  text.replace(text.find("[planner]"), 9, "[vehicle]\nuav_radius = 0.6\n[planner]");
  ConfigFile cfg = ConfigFile::parse(text, "radius.cfg");
  BenchmarkOverrides o;
  o.output = tempDir("radius").string();
  o.planners = std::vector<std::string>{"improved_astar", "astar", "rrtconnect"};
  applyOverrides(cfg, o);
  const BenchmarkConfig config = parseBenchmarkConfig(cfg, skyplanPlannerRegistry(), o);
  EXPECT_TRUE(config.warnings.empty()) << config.warnings.front().text();
  EXPECT_EQ(config.vehicle.uav_radius, 0.6);
  const BenchmarkReport report = runBenchmark(config);
  const auto map = std::make_shared<const UrbanMap>(buildConfigMap(config.map, config.problem));
  const FclSegmentChecker sphere(map, 0.6);
  std::ifstream sf(report.scene_path);
  const nlohmann::json scene = nlohmann::json::parse(sf);
  std::size_t grid_paths = 0;
  for (const auto& path : scene.at("paths")) {
    const auto& w = path.at("waypoints");
    for (std::size_t i = 1; i < w.size(); ++i) {
      const Eigen::Vector3d a(w[i - 1][0], w[i - 1][1], w[i - 1][2]), b(w[i][0], w[i][1], w[i][2]);
      EXPECT_TRUE(sphere.visible(a, b)) << path.dump().substr(0, 200) << " segment " << i;
    }
    const std::string planner = path.at("planner");
    if (planner.find("AStar") != std::string::npos) ++grid_paths;
  }
  EXPECT_GE(grid_paths, 2u);
  std::ifstream log(report.log_path);
  const std::string l((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(l.find("uav_radius"), std::string::npos);
  // A bad radius stops with its line.
  text.replace(text.find("uav_radius = 0.6"), 16, "uav_radius = -1");
  ConfigFile bad = ConfigFile::parse(text, "radius.cfg");
  EXPECT_THROW(parseBenchmarkConfig(bad, skyplanPlannerRegistry(), {}), ConfigError);
}

TEST(BenchmarkRunner, ReferenceFiguresFromProgress) {
  // Hand-made results: improved A* costs 100 in 0.001 s; RRT* gets there at 2.5 s (progress),
  // PRM never does; the best cost overall is 99.
  PlannerResult ia;
  ia.type = "improved_astar";
  ia.label = "ImprovedAStar";
  ia.grid_planner = true;
  RunFigures r;
  r.solved = true;
  r.time = 0.001;
  r.objective_cost = 100.0;
  r.metrics.flight_cost = 100.0;
  ia.runs = {r, r};
  PlannerResult rrt;
  rrt.type = "rrtstar";
  rrt.label = "RRTstar";
  RunFigures q;
  q.solved = true;
  q.time = 10.0;
  q.objective_cost = 99.0;
  q.metrics.flight_cost = 99.0;
  q.progress = {{0.5, 150.0}, {2.5, 100.0}, {5.0, 99.0}};
  rrt.runs = {q};
  PlannerResult prm;
  prm.type = "prm";
  prm.label = "PRM";
  RunFigures w = q;
  w.objective_cost = 120.0;
  w.progress = {{0.5, 130.0}};
  prm.runs = {w};
  const ReferenceFigures f = referenceFigures({ia, rrt, prm}, 10.0);
  ASSERT_TRUE(f.available);
  EXPECT_DOUBLE_EQ(f.reference_cost, 100.0);
  EXPECT_DOUBLE_EQ(f.best_cost, 99.0);
  EXPECT_EQ(f.best_label, "RRTstar");
  EXPECT_NEAR(f.gap_percent, 100.0 / 99.0, 1e-12);
  ASSERT_TRUE(f.reached);
  EXPECT_EQ(f.reach_label, "RRTstar");
  EXPECT_DOUBLE_EQ(f.reach_time, 2.5);
  EXPECT_NEAR(f.time_ratio, 2500.0, 1e-9);

  const ReferenceFigures none = referenceFigures({ia, prm}, 10.0);
  EXPECT_FALSE(none.reached);
  EXPECT_DOUBLE_EQ(none.best_cost, 100.0);
  const auto s = summarize({ia, prm});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].solved, 2u);
  EXPECT_DOUBLE_EQ(s[0].median_time, 0.001);
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0, 10.0}), 2.5);
}

TEST(BenchmarkRunner, DataConfigsAreValid) {
  // data/city05.cfg ... city25.cfg: no warnings, known planners, and parameters that apply.
  for (const char* name : {"city05", "city10", "city15", "city20", "city25"}) {
    const std::string file = std::string(SKYPLAN_DATA_DIR) + "/" + name + ".cfg";
    const BenchmarkConfig c = loadBenchmarkConfig(file, skyplanPlannerRegistry());
    EXPECT_TRUE(c.warnings.empty()) << c.warnings.front().text();
    EXPECT_EQ(c.problem.name, name);
    EXPECT_EQ(c.planners.size(), 13u) << file;
    EXPECT_EQ(c.planners.front().type, "improved_astar");
    // Every improved_astar instance names its preset (the default is the fast preset; the
    // paper's configuration is asked for explicitly), the first one the paper's.
    for (const auto& spec : c.planners) {
      if (spec.type != "improved_astar") continue;
      const auto it = std::find_if(spec.params.begin(), spec.params.end(),
                                   [](const PlannerParamSetting& p) { return p.param == "preset"; });
      EXPECT_NE(it, spec.params.end()) << file << ":" << spec.line;
    }
    ASSERT_FALSE(c.planners.front().params.empty());
    EXPECT_EQ(c.planners.front().params.front().param, "preset");
    EXPECT_EQ(c.planners.front().params.front().value, "paper");
    // Six anytime planners use the whole limit: at most 3 minutes for the default run
    // (the rest finish in well under a second each).
    EXPECT_LE(6.0 * c.benchmark.time_limit * c.benchmark.run_count, 150.0) << file;
    EXPECT_NO_THROW(instantiatePlanners(c, skyplanPlannerRegistry(), makeProbeSpaceInformation()));
  }
}

// BIT* and ABIT* come without the progress properties that list their containers while they
// change (a segfault in OMPL's progress thread, BITstar::ImplicitGraph::numVertices), and keep
// their best cost, which the reference figures read.
TEST(BenchmarkRunner, TreePlannersHaveOnlyThreadSafeProgressProperties) {
  const PlannerRegistry registry = skyplanPlannerRegistry();
  for (const char* name : {"bitstar", "abitstar"}) {
    const ompl::base::PlannerPtr p = registry.create(name, makeProbeSpaceInformation());
    const auto& props = p->getPlannerProgressProperties();
    EXPECT_EQ(props.count("current graph vertices INTEGER"), 0u) << name;
    EXPECT_EQ(props.count("current free states INTEGER"), 0u) << name;
    EXPECT_EQ(props.count("best cost DOUBLE"), 1u) << name;
  }
}

namespace {

/// A planner that reports progress and then throws: OMPL 1.5.2's Benchmark alone would abort the
/// process here (its progress thread is destroyed while joinable).
class ThrowingPlanner : public ompl::base::Planner {
 public:
  explicit ThrowingPlanner(const ompl::base::SpaceInformationPtr& si)
      : ompl::base::Planner(si, "Thrower") {
    addPlannerProgressProperty("best cost REAL", [] { return std::string("inf"); });
  }
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition&) override {
    throw std::runtime_error("deliberate failure");
  }
};

}  // namespace

TEST(BenchmarkRunner, PlannerThatThrowsIsLoggedAsCrash) {
  const fs::path dir = tempDir("crash");
  PlannerRegistry registry = skyplanPlannerRegistry();
  registry.add("thrower", "throws in solve", [](const ompl::base::SpaceInformationPtr& si) {
    return std::make_shared<ThrowingPlanner>(si);
  });
  std::string text = kConfig;
  text = text.substr(0, text.find("[planner]")) + "[planner]\nthrower=\nastar=\n";
  const BenchmarkConfig config = configFrom(text, "crash.cfg", dir.string(), registry);
  RunOptions options;
  options.registry = &registry;
  const BenchmarkReport report = runBenchmark(config, options);
  ASSERT_EQ(report.planners.size(), 2u);
  EXPECT_EQ(report.summaries[0].label, "Thrower");
  EXPECT_EQ(report.summaries[0].solved, 0u);
  EXPECT_EQ(report.summaries[0].runs, 2u);
  EXPECT_EQ(report.summaries[1].solved, 2u);  // the next planner still runs
  std::ifstream log(report.log_path);
  const std::string text2((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text2.find("geometric_Thrower"), std::string::npos);
}

// What the map source skipped (here an unsupported CityJSON geometry) reaches the report and the
// progress stream before the benchmark runs.
TEST(BenchmarkRunner, MapSourceWarningsAreReported) {
  const fs::path dir = tempDir("map_warnings");
  const std::string city = R"({"type": "CityJSON", "version": "2.0", "CityObjects": {
    "t": {"type": "Building", "geometry": [{"type": "GeometryInstance", "template": 0,
          "boundaries": [0], "transformationMatrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]},
    "ok": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1",
          "boundaries": [[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]]}]}},
    "vertices": [[4000,4000,0],[6000,4000,0],[6000,6000,0],[4000,6000,0],
                 [4000,4000,3000],[6000,4000,3000],[6000,6000,3000],[4000,6000,3000]],
    "transform": {"scale": [0.001, 0.001, 0.001], "translate": [0, 0, 0]}})";
  { std::ofstream(dir / "warn.city.json") << city; }
  const std::string text =
      "[problem]\nname = warn\nframe = map\n"
      "start.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\ngoal.x = 8.5\ngoal.y = 8.5\ngoal.z = 1.5\n"
      "[map]\nsource = " + (dir / "warn.city.json").string() + "\nresolution = 1.0\nmargin = 4\n"
      "headroom = 5\nbuffer = 0\n"
      "[benchmark]\ntime_limit = 0.5\nrun_count = 1\n[planner]\nastar=\n";
  const BenchmarkConfig config = configFrom(text, (dir / "warn.cfg").string(), dir.string());
  std::ostringstream progress;
  RunOptions options;
  options.progress = &progress;
  const BenchmarkReport report = runBenchmark(config, options);
  ASSERT_FALSE(report.map_warnings.empty());
  EXPECT_NE(report.map_warnings.front().find("'GeometryInstance' is not supported"),
            std::string::npos)
      << report.map_warnings.front();
  EXPECT_NE(progress.str().find("planbench: warning: "), std::string::npos) << progress.str();
  ASSERT_EQ(report.planners.size(), 1u);
}

// Which progress property each registry planner publishes its best cost as (OMPL 1.5.2:
// addPlannerProgressProperty in RRTstar.cpp, PRM.cpp, ... "best cost REAL"; BITstar.cpp and
// AITstar.cpp "best cost DOUBLE"), and that planbench reads every one of them: a planner whose
// name changes in another OMPL version fails here instead of dropping out of the figures.
TEST(BenchmarkRunner, EveryPlannersBestCostProgressIsRead) {
  const std::map<std::string, std::string> expected{
      {"improved_astar", "best cost REAL"}, {"astar", "best cost REAL"},
      {"rrtstar", "best cost REAL"},        {"informed_rrtstar", "best cost REAL"},
      {"sorrtstar", "best cost REAL"},      {"prm", "best cost REAL"},
      {"prmstar", "best cost REAL"},        {"lazyprm", "best cost REAL"},
      {"lazyprmstar", "best cost REAL"},    {"spars", "best cost REAL"},
      {"spars2", "best cost REAL"},         {"lbtrrt", "best cost REAL"},
      {"rrtxstatic", "best cost REAL"},     {"rrtsharp", "best cost REAL"},
      {"sst", "best cost REAL"},            {"bitstar", "best cost DOUBLE"},
      {"abitstar", "best cost DOUBLE"},     {"aitstar", "best cost DOUBLE"}};
  const PlannerRegistry registry = skyplanPlannerRegistry();
  const auto& read = bestCostProgressProperties();
  for (const auto& name : registry.names()) {
    const ompl::base::PlannerPtr p = registry.create(name, makeProbeSpaceInformation());
    std::vector<std::string> bestCost;
    for (const auto& [property, fn] : p->getPlannerProgressProperties())
      if (property.rfind("best cost", 0) == 0) bestCost.push_back(property);
    const auto it = expected.find(name);
    if (it == expected.end()) {
      EXPECT_TRUE(bestCost.empty()) << name << " publishes " << bestCost.front();
      continue;
    }
    ASSERT_EQ(bestCost.size(), 1u) << name;
    EXPECT_EQ(bestCost.front(), it->second) << name;
    EXPECT_NE(std::find(read.begin(), read.end(), bestCost.front()), read.end())
        << name << ": planbench does not read '" << bestCost.front() << "'";
  }
}

// A real BIT* run through planbench: its "best cost DOUBLE" progress reaches the figures (it was
// dropped when only "best cost REAL" was read), and the time-to-cost figure agrees with the
// samples. Also: simplify = cost labels its log columns and summary column so.
TEST(BenchmarkRunner, BitStarProgressReachesTheTimeToCostFigure) {
  const fs::path dir = tempDir("bitstar");
  std::string text = kConfig;
  text = text.substr(0, text.find("[planner]")) + "[planner]\nimproved_astar=\nastar=\nbitstar=\n";
  text.replace(text.find("simplify = 1"), 12, "simplify = cost");
  text.replace(text.find("run_count = 2"), 13, "run_count = 1");
  const BenchmarkConfig config = configFrom(text, "bitstar.cfg", dir.string());
  ASSERT_TRUE(config.warnings.empty()) << config.warnings.front().text();
  const BenchmarkReport report = runBenchmark(config);
  ASSERT_EQ(report.planners.size(), 3u);
  const PlannerResult& bit = report.planners[2];
  EXPECT_EQ(bit.type, "bitstar");
  ASSERT_EQ(bit.runs.size(), 1u);
  ASSERT_TRUE(bit.runs[0].solved) << "BIT* found no path in 0.5 s on a 30 x 30 x 8 map";
  const auto& samples = bit.runs[0].progress;
  ASSERT_GE(samples.size(), 5u) << "BIT*'s best cost DOUBLE progress was not read";
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_GE(samples[i].first, samples[i - 1].first);
    EXPECT_LE(samples[i].second, samples[i - 1].second * (1.0 + 1e-12));  // best so far
  }
  // The last sample is BIT*'s best cost, which is the cost of the path it returned.
  EXPECT_NEAR(samples.back().second, bit.runs[0].objective_cost,
              1e-6 * bit.runs[0].objective_cost);

  // The time-to-cost figure, recomputed from the samples: BIT* is the only OMPL planner.
  const ReferenceFigures& f = report.reference;
  ASSERT_TRUE(f.available);
  EXPECT_EQ(f.ompl_planners, 1u);
  EXPECT_EQ(f.ompl_runs, 1u);
  EXPECT_EQ(f.reference_runs, 1u);
  double first = std::numeric_limits<double>::infinity();
  for (const auto& [t, c] : samples)
    if (c <= f.reference_cost * (1.0 + 1e-9)) {
      first = t;
      break;
    }
  if (bit.runs[0].objective_cost <= f.reference_cost * (1.0 + 1e-9))
    first = std::min(first, bit.runs[0].time);
  EXPECT_EQ(f.reached, std::isfinite(first));
  if (f.reached) {
    EXPECT_EQ(f.reach_label, bit.label);
    EXPECT_DOUBLE_EQ(f.reach_time, first);
    EXPECT_NEAR(f.time_ratio, first / f.reference_time, 1e-9 * f.time_ratio);
  }
  EXPECT_NEAR(f.ceiling, 0.5 / f.reference_time, 1e-9 * f.ceiling);

  // simplify = cost: the columns say which simplifier ran.
  std::ifstream log(report.log_path);
  const std::string l((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(l.find("best cost DOUBLE"), std::string::npos);
  EXPECT_NE(l.find("cost simplified flight cost REAL"), std::string::npos);
  EXPECT_NE(l.find("cost simplification time REAL"), std::string::npos);
  EXPECT_EQ(l.find("length simplified"), std::string::npos);
  EXPECT_NE(l.find("simplify TEXT = cost"), std::string::npos) << l.substr(0, 2000);
  const std::string summary = formatSummary(report);
  EXPECT_NE(summary.find("| median cost-simplified flight cost |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("simplify cost (OMPL's objective-aware shortcutPath only)"),
            std::string::npos)
      << summary;
  for (const auto& p : report.planners)
    for (const auto& r : p.runs)
      if (r.solved) {
        EXPECT_TRUE(r.simplified) << p.label;
        // The cost simplifier never raises the flight cost (rounding aside).
        EXPECT_LE(r.simplified_flight_cost, r.metrics.flight_cost * (1.0 + 1e-9)) << p.label;
      }
}

namespace {

// Improved A* costs 100 in `refTime` s (two runs); RRT* gets there at `reach` s (progress), PRM
// never does.
std::vector<PlannerResult> timeToCostResults(double refTime, double reach) {
  PlannerResult ia;
  ia.type = "improved_astar";
  ia.label = "ImprovedAStar";
  ia.grid_planner = true;
  RunFigures r;
  r.solved = true;
  r.time = refTime;
  r.search_seconds = refTime / 2;
  r.objective_cost = 100.0;
  ia.runs = {r, r};
  PlannerResult rrt;
  rrt.type = "rrtstar";
  rrt.label = "RRTstar";
  RunFigures q;
  q.solved = true;
  q.time = 10.0;
  q.objective_cost = 101.0;
  q.progress = {{0.5, 150.0}, {reach, 100.0}};
  RunFigures q2 = q;
  q2.progress = {{0.5, 150.0}};
  rrt.runs = {q, q2, q2};
  PlannerResult prm;
  prm.type = "prm";
  prm.label = "PRM";
  RunFigures w = q;
  w.objective_cost = 120.0;
  w.progress = {{0.5, 130.0}};
  prm.runs = {w, w, w};
  return {ia, rrt, prm};
}

}  // namespace

// The x1000 ratio is printed with its ceiling (time limit / improved A*'s time) and the runs it
// is the earliest / median of; near the ceiling it says the limit bounds it; not reached says
// ">= ceiling".
TEST(BenchmarkRunner, TimeToCostRatioIsPrintedWithItsCeilingAndRunCount) {
  // Reached at 2.5 s of 10 s against 1 ms: 2500 x, ceiling 10000 x, far below it.
  ReferenceFigures f = referenceFigures(timeToCostResults(0.001, 2.5), 10.0);
  ASSERT_TRUE(f.reached);
  EXPECT_NEAR(f.time_ratio, 2500.0, 1e-9);
  EXPECT_NEAR(f.ceiling, 10000.0, 1e-9);
  EXPECT_NEAR(f.search_ceiling, 20000.0, 1e-9);
  EXPECT_FALSE(f.near_ceiling);
  EXPECT_EQ(f.ompl_runs, 6u);
  EXPECT_EQ(f.ompl_planners, 2u);
  EXPECT_EQ(f.reference_runs, 2u);
  std::string t = formatTimeToCost(f, "flight cost");
  EXPECT_NE(t.find("first OMPL planner to reach its flight cost: RRTstar after 2.500 s = 2500 x "
                   "its planning time (5000 x its search alone)\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("ceiling 10000 x = 10 s limit / 0.001 s (20000 x against its search alone)\n"),
            std::string::npos)
      << t;
  EXPECT_EQ(t.find("near the ceiling"), std::string::npos) << t;
  EXPECT_NE(t.find("the earliest of 6 runs of 2 OMPL planners (more runs can only lower it) "
                   "against the median of 2 solved ImprovedAStar runs"),
            std::string::npos)
      << t;

  // Reached at 9.5 s of 10 s: 95 % of the ceiling.
  f = referenceFigures(timeToCostResults(0.001, 9.5), 10.0);
  ASSERT_TRUE(f.reached);
  EXPECT_TRUE(f.near_ceiling);
  t = formatTimeToCost(f, "flight cost");
  EXPECT_NE(t.find("RRTstar after 9.500 s = 9500 x"), std::string::npos) << t;
  EXPECT_NE(t.find("; at 95 % of it: near the ceiling, the time limit bounds this figure"),
            std::string::npos)
      << t;

  // Reached only at the end of a run, from its final path (the samples never get there).
  std::vector<PlannerResult> end = timeToCostResults(0.001, 2.5);
  end[1].runs = {end[1].runs[1]};
  end[1].runs[0].objective_cost = 99.0;
  end[1].runs[0].time = 10.02;
  f = referenceFigures(end, 10.0);
  ASSERT_TRUE(f.reached);
  EXPECT_DOUBLE_EQ(f.reach_time, 10.02);
  EXPECT_TRUE(f.near_ceiling);
  EXPECT_NE(formatTimeToCost(f, "flight cost").find("near the ceiling"), std::string::npos);

  // Not reached: no ratio, only the bound.
  std::vector<PlannerResult> none = timeToCostResults(0.002, 2.5);
  none.erase(none.begin() + 1);  // without RRT*
  f = referenceFigures(none, 10.0);
  EXPECT_FALSE(f.reached);
  EXPECT_FALSE(f.near_ceiling);
  EXPECT_NEAR(f.ceiling, 5000.0, 1e-9);
  EXPECT_EQ(f.ompl_runs, 3u);
  EXPECT_EQ(f.ompl_planners, 1u);
  t = formatTimeToCost(f, "length");
  EXPECT_NE(t.find("first OMPL planner to reach its length: not reached in 10 s: ratio >= "
                   "ceiling\n    ceiling 5000 x = 10 s limit / 0.002 s"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("the earliest of 3 runs of 1 OMPL planner (more"), std::string::npos) << t;
  EXPECT_EQ(t.find(" x its planning time"), std::string::npos) << t;

  // The summary prints these lines for every improved A* instance.
  BenchmarkReport report;
  report.experiment = "x";
  report.objective = "flight_cost";
  report.settings.time_limit = 10.0;
  report.settings.simplify = Simplify::Length;
  report.planners = timeToCostResults(0.001, 2.5);
  report.summaries = summarize(report.planners);
  report.references = {referenceFigures(report.planners, 10.0)};
  const std::string summary = formatSummary(report);
  EXPECT_NE(summary.find(formatTimeToCost(report.references[0], "flight cost")), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("| median length-simplified flight cost |"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("simplify length (OMPL's length-driven PathSimplifier::simplify)"),
            std::string::npos)
      << summary;
  report.settings.simplify = Simplify::Off;
  EXPECT_EQ(formatSummary(report).find("simplified"), std::string::npos);
}

TEST(BenchmarkRunner, Wgs84StartAndGoalAndSavedPathsInWgs84) {
  // The runner's map (generated, with [map] crs), its start and goal given in WGS84 (AGL): the
  // same points as start.x/y/z would be, and the saved paths carry the WGS84 view.
  const GeoFrame utm("EPSG:32631", Eigen::Vector3d(500000.0, 5800000.0, 4.0));
  const GeoPoint s = utm.toWgs84({1.5, 1.5, 1.5}), g = utm.toWgs84({28.5, 28.5, 1.5});
  char problem[512];
  std::snprintf(problem, sizeof problem,
                "[problem]\nname = geo_test\naltitude = agl\nstart.lat = %.12f\nstart.lon = %.12f\n"
                "start.alt = 1.5\ngoal.lat = %.12f\ngoal.lon = %.12f\ngoal.alt = 1.5\n",
                s.lat, s.lon, g.lat, g.lon);
  const std::string text = std::string(problem) +
                           "[map]\nsize = 30 30 8\ndensity = 0.15\nseed = 7\nheight = 3 7\n"
                           "crs = EPSG:32631\norigin = 500000 5800000 4\n"
                           "[benchmark]\ntime_limit = 0.5\nrun_count = 1\nsave_paths = shortest\n"
                           "[planner]\nimproved_astar=\n";
  const fs::path dir = tempDir("runner_geo");
  const BenchmarkConfig config = configFrom(text, "geo_test.cfg", dir.string());
  ASSERT_TRUE(config.warnings.empty()) << config.warnings.front().text();
  const BenchmarkReport report = runBenchmark(config);
  std::ifstream sf(report.scene_path);
  ASSERT_TRUE(sf.good()) << report.scene_path;
  const nlohmann::json scene = nlohmann::json::parse(sf);
  EXPECT_EQ(scene.at("map").at("crs").at("crs"), "EPSG:32631");
  ASSERT_EQ(scene.at("paths").size(), 1u);
  const auto& path = scene.at("paths")[0];
  const auto& w = path.at("waypoints");
  EXPECT_NEAR(w.front()[0].get<double>(), 1.5, 1e-3);  // the WGS84 start, to the millimetre
  EXPECT_NEAR(w.front()[1].get<double>(), 1.5, 1e-3);
  EXPECT_NEAR(w.back()[0].get<double>(), 28.5, 1e-3);
  EXPECT_NEAR(w.back()[2].get<double>(), 1.5, 1e-3);
  ASSERT_EQ(path.at("waypoints_geo").size(), w.size());
  EXPECT_NEAR(path.at("waypoints_geo")[0].at("lat").get<double>(), s.lat, 1e-9);
  EXPECT_NEAR(path.at("waypoints_geo")[0].at("alt_amsl").get<double>(), 5.5, 1e-6);  // 1.5 + 4
  EXPECT_NEAR(path.at("waypoints_geo")[0].at("alt_agl").get<double>(), 1.5, 1e-6);
}

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A generated map without a CRS, improved A* once, with `export_line` as the config's line 11.
std::string exportConfig(const std::string& export_line) {
  return "[problem]\nname = export_test\nstart.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\n"
         "goal.x = 28.5\ngoal.y = 28.5\ngoal.z = 1.5\n"
         "[benchmark]\ntime_limit = 0.5\n" +
         export_line +
         "\nrun_count = 1\nsave_paths = all\n"
         "[map]\nsize = 30 30 8\ndensity = 0.15\nseed = 7\nheight = 3 7\n"
         "[planner]\nimproved_astar=\n";
}

}  // namespace

TEST(BenchmarkRunner, ExportPathsOnGeoreferencedMapMatchSavedPaths) {
  // data/delft_fenced.cfg (CityJSON in EPSG:7415): the kept path's .plan and .geojson missions
  // carry the saved path's WGS84 waypoints.
  const fs::path dir = tempDir("runner_export_geo");
  ConfigFile cfg = ConfigFile::load(std::string(SKYPLAN_DATA_DIR) + "/delft_fenced.cfg");
  cfg.set("benchmark.time_limit", "5");
  cfg.set("benchmark.run_count", "1");
  cfg.set("benchmark.save_paths", "shortest");
  BenchmarkOverrides o;
  o.output = dir.string();
  o.export_paths = "plan, geojson";
  o.planners = std::vector<std::string>{"improved_astar"};
  applyOverrides(cfg, o);
  const BenchmarkConfig config = parseBenchmarkConfig(cfg, skyplanPlannerRegistry(), o);
  ASSERT_EQ(config.benchmark.export_paths,
            (std::vector<ExportFormat>{ExportFormat::QgcPlan, ExportFormat::GeoJson}));
  const BenchmarkReport report = runBenchmark(config);
  ASSERT_EQ(report.planners.size(), 1u);
  ASSERT_TRUE(report.planners[0].runs.at(0).solved);
  const std::string stem = (dir / "paths" / (report.planners[0].label + "_1")).string();
  EXPECT_EQ(report.exported_paths, (std::vector<std::string>{stem + ".plan", stem + ".geojson"}));
  EXPECT_NE(formatSummary(report).find("missions: " + (dir / "paths").string() + " (2 files)"),
            std::string::npos);

  const nlohmann::json scene = nlohmann::json::parse(slurp(report.scene_path));
  ASSERT_EQ(scene.at("paths").size(), 1u);
  const auto& geo = scene.at("paths")[0].at("waypoints_geo");
  ASSERT_GE(geo.size(), 2u);
  ASSERT_TRUE(fs::exists(stem + ".plan"));
  const auto plan = nlohmann::json::parse(slurp(stem + ".plan"));
  EXPECT_EQ(plan.at("fileType"), "Plan");
  std::vector<nlohmann::json> nav;  // takeoff, waypoints, land: the items with a position
  for (const auto& it : plan.at("mission").at("items"))
    if (it.at("command") != 178) nav.push_back(it);
  ASSERT_EQ(nav.size(), geo.size() + 1);
  for (std::size_t i = 0; i < geo.size(); ++i) {
    EXPECT_NEAR(nav[i]["params"][4].get<double>(), geo[i]["lat"].get<double>(), 1e-8) << i;
    EXPECT_NEAR(nav[i]["params"][5].get<double>(), geo[i]["lon"].get<double>(), 1e-8) << i;
    // Altitudes above home, the ground below the start: the height above the map's ground.
    EXPECT_NEAR(nav[i]["params"][6].get<double>(), geo[i]["alt_agl"].get<double>(), 1e-3) << i;
  }
  EXPECT_EQ(nav.back()["command"], 21);  // land
  const auto gj = nlohmann::json::parse(slurp(stem + ".geojson"));
  const nlohmann::json* line = nullptr;
  for (const auto& f : gj.at("features"))
    if (f["geometry"]["type"] == "LineString") line = &f["geometry"]["coordinates"];
  ASSERT_NE(line, nullptr);
  ASSERT_EQ(line->size(), geo.size());
  for (std::size_t i = 0; i < geo.size(); ++i) {
    EXPECT_NEAR((*line)[i][0].get<double>(), geo[i]["lon"].get<double>(), 1e-8) << i;
    EXPECT_NEAR((*line)[i][1].get<double>(), geo[i]["lat"].get<double>(), 1e-8) << i;
  }
}

TEST(BenchmarkRunner, ExportPathsCsvWithoutCrsAndGeographicRefused) {
  // No CRS: the metric .csv (the trajectory's samples) is written for every saved path...
  const fs::path dir = tempDir("runner_export_csv");
  const BenchmarkConfig config =
      configFrom(exportConfig("export_paths = csv"), "export.cfg", dir.string());
  const BenchmarkReport report = runBenchmark(config);
  ASSERT_EQ(report.planners.at(0).runs.size(), 1u);
  ASSERT_TRUE(report.planners[0].runs[0].solved);
  const fs::path csv = dir / "paths" / (report.planners[0].label + "_1.csv");
  EXPECT_EQ(report.exported_paths, std::vector<std::string>{csv.string()});
  std::istringstream rows(slurp(csv));
  std::string header, first;
  ASSERT_TRUE(std::getline(rows, header) && std::getline(rows, first)) << csv;
  EXPECT_EQ(header, "t,x,y,z,lat,lon,alt,vx,vy,vz");  // map metres, no WGS84 columns filled
  EXPECT_EQ(first.rfind("0,1.5,1.5,1.5,,,,", 0), 0u) << first;  // the start at t = 0
  EXPECT_TRUE(report.export_warnings.empty()) << report.export_warnings.front();

  // ...a geographic format is a ConfigError at the key's line (11) before any run.
  for (const std::string fmt : {"plan", "csv waypoints", "geojson", "kml"}) {
    const fs::path d = tempDir("runner_export_refused");
    const BenchmarkConfig c = configFrom(exportConfig("export_paths = " + fmt), "export.cfg", d.string());
    try {
      runBenchmark(c);
      ADD_FAILURE() << fmt << " was exported without a CRS";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), 11) << e.what();
      const std::string msg = e.what();
      EXPECT_NE(msg.find("export.cfg:11: key 'benchmark.export_paths': the map has no CRS"),
                std::string::npos) << msg;
    }
    EXPECT_FALSE(fs::exists(d / "paths"));
    EXPECT_FALSE(fs::exists(d / "export_test.log"));
  }
  // From the command line: said so, at no line.
  {
    ConfigFile cfg = ConfigFile::parse(exportConfig(""), "export.cfg");
    BenchmarkOverrides o;
    o.output = tempDir("runner_export_cli").string();
    o.export_paths = "kml";
    applyOverrides(cfg, o);
    try {
      runBenchmark(parseBenchmarkConfig(cfg, skyplanPlannerRegistry(), o));
      ADD_FAILURE() << "kml exported without a CRS";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), 0);
      EXPECT_NE(std::string(e.what()).find("(from the command line): the map has no CRS"),
                std::string::npos) << e.what();
    }
  }
}

TEST(BenchmarkRunner, ExportPathsUnknownFormatIsConfigError) {
  for (const auto& [value, hint] : std::vector<std::pair<std::string, std::string>>{
           {"plna", "did you mean 'plan'"}, {"plan, geojsn", "did you mean 'geojson'"},
           {"shp", "expected a list of plan, waypoints, geojson, kml, csv"}}) {
    try {
      configFrom(exportConfig("export_paths = " + value), "export.cfg", tempDir("runner_export_bad").string());
      ADD_FAILURE() << value << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), 11) << e.what();
      EXPECT_NE(std::string(e.what()).find(hint), std::string::npos) << e.what();
    }
  }
  // none / an empty list: no export; each format once.
  const fs::path d = tempDir("runner_export_none");
  EXPECT_TRUE(configFrom(exportConfig("export_paths = none"), "e.cfg", d.string()).benchmark.export_paths.empty());
  EXPECT_EQ(configFrom(exportConfig("export_paths = CSV csv,kml"), "e.cfg", d.string()).benchmark.export_paths,
            (std::vector<ExportFormat>{ExportFormat::Csv, ExportFormat::Kml}));
}
