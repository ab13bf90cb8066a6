// Determinism: the same config gives identical maps (VoxelGrid::operator==), identical paths
// (GridSearch and the OMPL planners, fresh and reused instances) and identical planbench logs
// apart from the timing fields, on every run.
#include "HardeningUtil.h"

#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"

#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace skyplan {
namespace {

using namespace hardening;

UrbanMap build(const std::string& cfg_path) {
  const ConfigFile cfg = ConfigFile::load(cfg_path);
  const ProblemConfig problem = parseProblemConfig(cfg);
  std::vector<Eigen::Vector3d> keep;
  if (problem.has_start && problem.has_goal) keep = {problem.start, problem.goal};
  return buildMap(parseMapConfig(cfg), keep);
}

TEST(Determinism, SameConfigSameMap) {
  for (const std::string& c : {data("city25.cfg"), data("city05.cfg")}) {
    const UrbanMap a = build(c), b = build(c);
    EXPECT_TRUE(a.grid == b.grid) << c;
    EXPECT_EQ(a.buildings.size(), b.buildings.size()) << c;
    EXPECT_EQ(a.description, b.description) << c;
    EXPECT_GT(a.grid.counts().obstacle, 0u) << c;
  }
  // File sources: an octree and a city model.
  const std::string bt = write("det_bt.cfg", "[map]\nsource = " + data("geb079.bt") + "\nbuffer = 0.4\n");
  EXPECT_TRUE(build(bt).grid == build(bt).grid);
  const std::string cj = write("det_cj.cfg", "[map]\nsource = " + data("rotterdam_subset.json") +
                                                "\nresolution = 2\n");
  EXPECT_TRUE(build(cj).grid == build(cj).grid);
}

TEST(Determinism, SameQuerySamePath) {
  const std::string cfg = data("city25.cfg");
  const UrbanMap a = build(cfg), b = build(cfg);
  const ProblemConfig problem = parseProblemConfig(ConfigFile::load(cfg));
  for (const SearchParams& p : {SearchParams::traditional(), SearchParams::improved()}) {
    GridSearch s1(a.grid), s2(b.grid);
    const SearchResult r1 = s1.plan(problem.start, problem.goal, p);
    const SearchResult r2 = s2.plan(problem.start, problem.goal, p);
    (void)s1.plan(problem.goal, problem.start, p);  // another query in between
    const SearchResult r3 = s1.plan(problem.start, problem.goal, p);
    ASSERT_TRUE(r1.solved()) << r1.message;
    EXPECT_EQ(r1.waypoints, r2.waypoints);
    EXPECT_EQ(r1.waypoints, r3.waypoints);
    EXPECT_EQ(r1.expansions, r2.expansions);
    EXPECT_EQ(r1.metrics.flight_cost, r3.metrics.flight_cost);
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto plan = [&](const UrbanMap& m, bool improved) {
    auto ss = createSimpleSetup(std::make_shared<const UrbanMap>(m), {});
    setStartAndGoal(*ss, problem.start, problem.goal);
    if (improved)
      ss->setPlanner(std::make_shared<ImprovedAStar>(ss->getSpaceInformation()));
    else
      ss->setPlanner(std::make_shared<GridAStar>(ss->getSpaceInformation()));
    EXPECT_EQ(ss->solve(60.0), ompl::base::PlannerStatus::EXACT_SOLUTION);
    return toWaypoints(ss->getSolutionPath());
  };
  for (bool improved : {true, false}) EXPECT_EQ(plan(a, improved), plan(b, improved));
}

// The log with the fields that measure time or memory blanked: the run values of properties
// named "... time" / "memory", progress rows (sampled on a clock), host, start date, collection
// time, sampling speed; and object addresses OMPL prints.
std::string withoutTimings(const std::string& log) {
  auto endsWithRuns = [](const std::string& l) {
    return l.size() > 5 && l.compare(l.size() - 5, 5, " runs") == 0 && l.find(';') == std::string::npos;
  };
  std::istringstream in(log);
  std::ostringstream out;
  std::string line;
  std::vector<std::string> props;  // the current run property names
  int props_left = 0;
  enum class At { Other, RunRows, ProgressHeader, ProgressRows } at = At::Other;
  while (std::getline(in, line)) {
    if (line.rfind("Running on ", 0) == 0 || line.rfind("Starting at ", 0) == 0 ||
        line.find("seconds spent to collect the data") != std::string::npos ||
        line.find("samples drawn per second") != std::string::npos) {
      out << "<timing>\n";
      continue;
    }
    // OMPL prints object addresses (goal, objective) in the setup text: not results.
    for (std::size_t a = line.find("0x"); a != std::string::npos; a = line.find("0x", a + 1)) {
      std::size_t e = a + 2;
      while (e < line.size() && std::isxdigit(static_cast<unsigned char>(line[e]))) ++e;
      line.replace(a, e - a, "<addr>");
    }
    if (props_left > 0) {
      props.push_back(line.substr(0, line.rfind(' ')));
      --props_left;
    } else if (line == ".") {
      at = At::Other;
    } else if (at == At::ProgressRows) {
      continue;  // progress rows are sampled on a clock: their number and values are timings
    } else if (line.find(" progress properties for each run") != std::string::npos) {
      at = At::ProgressHeader;
    } else if (line.find(" properties for each run") != std::string::npos) {
      props.clear();
      props_left = std::stoi(line);
    } else if (endsWithRuns(line)) {
      at = at == At::ProgressHeader ? At::ProgressRows : At::RunRows;
      if (at == At::ProgressRows) {
        out << line << "\n<progress rows>\n";
        continue;
      }
    } else if (at == At::RunRows && line.find(';') != std::string::npos) {
      std::istringstream fields(line);
      std::string f;
      std::size_t col = 0;
      while (std::getline(fields, f, ';')) {
        const std::string name = col < props.size() ? props[col] : "";
        const bool timed = name.find("time") != std::string::npos || name.find("memory") != std::string::npos;
        out << (timed ? std::string("<t>") : f) << ";";
        ++col;
      }
      out << "\n";
      continue;
    }
    out << line << "\n";
  }
  return out.str();
}

#ifdef SKYPLAN_PLANBENCH
// Two separate planbench processes on one config (OMPL's random seed is per process: the config
// sets [benchmark] seed; without one OMPL.app-style tools draw a random seed, which moves the
// sampling planners and the path simplification, see docs/bad-input.md).
TEST(Determinism, SamePlanbenchLogApartFromTimings) {
  const std::string cfg = write("det_bench.cfg",
                                "[problem]\nname = det\nstart.x = 2.5\nstart.y = 2.5\nstart.z = 1.5\n"
                                "goal.x = 37.5\ngoal.y = 36.5\ngoal.z = 2.5\n"
                                "[map]\nsize = 40 40 12\ndensity = 0.2\nseed = 3\n"
                                "[benchmark]\nrun_count = 2\ntime_limit = 10\nseed = 5\n"
                                "[planner]\nimproved_astar =\nastar =\nrrtconnect =\n");
  std::vector<std::string> logs;
  for (int run = 0; run < 2; ++run) {
    const std::string dir = tmp("det_out" + std::to_string(run));
    std::filesystem::remove_all(dir);
    const ToolRun r = runTool(SKYPLAN_PLANBENCH, cfg + " --output " + dir + " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    std::string log;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".log") log = slurp(e.path().string());
    ASSERT_FALSE(log.empty()) << "no .log in " << dir;
    logs.push_back(log);
  }
  EXPECT_NE(logs[0], logs[1]);  // the raw logs differ (times) ...
  EXPECT_EQ(withoutTimings(logs[0]), withoutTimings(logs[1]));  // ... and only there
  EXPECT_NE(withoutTimings(logs[0]).find("<t>"), std::string::npos);  // the filter did work
}
#endif

}  // namespace
}  // namespace skyplan
