// planbench's command line, in-process: exit codes (0 ok, 1 bad input with file:line, 2 usage),
// the summary on stdout, the --paper table and the planner list.
#include "skyplan/bench/PlanbenchCli.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

using namespace skyplan;
namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out, err;
};

Result planbench(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = planbenchMain(args, out, err);
  return {code, out.str(), err.str()};
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(SKYPLAN_BINARY_DIR) / "test-bench-tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string writeConfig(const fs::path& dir, const std::string& name, const std::string& extra) {
  const fs::path p = dir / name;
  std::ofstream f(p);
  f << "[problem]\nname = cli\n"                                   // 1-2
       "start.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\n"             // 3-5
       "goal.x = 18.5\ngoal.y = 18.5\ngoal.z = 1.5\n"              // 6-8
       "[map]\nsize = 20 20 6\ndensity = 0.1\nseed = 5\nheight = 2 5\n"  // 9-13
       "[benchmark]\ntime_limit = 0.2\nrun_count = 1\nsimplify = 0\n"   // 14-17
    << extra;
  return p.string();
}

}  // namespace

TEST(PlanbenchCli, UsageErrorsExitTwo) {
  EXPECT_EQ(planbench({}).code, 2);
  const Result r = planbench({"--no-such-flag", "x.cfg"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("usage: planbench"), std::string::npos) << r.err;
  EXPECT_EQ(planbench({"a.cfg", "b.cfg"}).code, 2);
  EXPECT_EQ(planbench({"--paper"}).code, 2);
  EXPECT_EQ(planbench({"--paper", "a.cfg", "--planners", "rrtstar"}).code, 2);
  EXPECT_EQ(planbench({"--runs"}).code, 2);
  const Result help = planbench({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--time-limit"), std::string::npos);
}

TEST(PlanbenchCli, BadInputExitsOneWithFileAndLine) {
  const fs::path dir = tempDir("cli_bad");
  // Unknown planner at line 19 ([planner] is line 18).
  std::string cfg = writeConfig(dir, "bad_planner.cfg", "[planner]\nrrtstr=\n");
  Result r = planbench({cfg, "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("planbench: error: " + cfg + ":19: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("known planners:"), std::string::npos) << r.err;

  // A parameter out of its declared range, at line 20.
  cfg = writeConfig(dir, "bad_param.cfg", "[planner]\nrrtstar=\nrrtstar.goal_bias=7\n");
  r = planbench({cfg, "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(cfg + ":20: "), std::string::npos) << r.err;

  // A bad value from the command line.
  cfg = writeConfig(dir, "ok.cfg", "");
  r = planbench({cfg, "--runs", "zero", "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("from the command line"), std::string::npos) << r.err;
  r = planbench({cfg, "--time-limit", "nan", "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  r = planbench({cfg, "--planners", "rrtstar,bogus", "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown planner 'bogus'"), std::string::npos) << r.err;

  // A missing file and a directory.
  r = planbench({(dir / "missing.cfg").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.cfg"), std::string::npos) << r.err;
  EXPECT_EQ(planbench({dir.string()}).code, 1);
}

TEST(PlanbenchCli, RunsAndSummarizes) {
  const fs::path dir = tempDir("cli_run");
  const std::string cfg =
      writeConfig(dir, "run.cfg", "[planner]\nimproved_astar=\nastar=\nrrtconnect=\n[typo]\nx=1\n");
  const Result r = planbench({cfg, "--output", (dir / "out").string(), "--seed", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "cli.log"));
  EXPECT_NE(r.err.find(cfg + ":22: warning: unknown section [typo]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planbench: [100%]"), std::string::npos) << r.err;  // progress display
  for (const char* s : {"| ImprovedAStar |", "| GridAStar |", "| RRTConnect |", "success",
                        "median flight cost", "improved A* (ImprovedAStar)"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;

  // --planners picks from the file (and adds defaults); --quiet drops the progress display.
  const Result q = planbench({cfg, "--planners", "astar", "--runs", "1", "--quiet", "--output",
                              (dir / "out").string()});
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(q.out.find("ImprovedAStar |"), std::string::npos) << q.out;
  EXPECT_NE(q.out.find("| GridAStar |"), std::string::npos) << q.out;
  EXPECT_EQ(q.err.find("[100%]"), std::string::npos) << q.err;
}

TEST(PlanbenchCli, LengthObjective) {
  const fs::path dir = tempDir("cli_length");
  std::string cfg = writeConfig(dir, "len.cfg", "[planner]\nimproved_astar=\nrrtstar=\n");
  // objective = length: every planner optimizes and is compared by path length.
  std::ifstream in(cfg);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  text.replace(text.find("name = cli\n"), 11, "name = cli\nobjective = length\n");
  std::ofstream(cfg) << text;
  const Result r = planbench({cfg, "--output", dir.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("objective length"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("improved A* (ImprovedAStar): length"), std::string::npos) << r.out;
}

TEST(PlanbenchCli, PaperTableAndPlannerList) {
  const Result r =
      planbench({"--paper", std::string(SKYPLAN_DATA_DIR) + "/city10.cfg", "--runs", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("| density | A* nodes |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 10 % |"), std::string::npos) << r.out;

  const Result l = planbench({"--list-planners"});
  ASSERT_EQ(l.code, 0) << l.err;
  for (const char* name : {"improved_astar", "astar", "rrtstar", "informed_rrtstar", "rrtconnect",
                           "prm", "prmstar", "lazyprmstar", "fmt", "bitstar"})
    EXPECT_NE(l.out.find("\n" + std::string(name) + "  "), std::string::npos) << name;
  EXPECT_NE(l.out.find("goal_bias"), std::string::npos);
}

TEST(PlanbenchCli, ReadsConfigsAsEveryTool) {
  const fs::path dir = tempDir("cli_reader");
  auto bench = [&](const std::string& cfg) {
    // OctoMap's library prints straight to std::cerr: catch that too (the OMPL planners'
    // validity checker builds an OcTree, which must not say "Reading binary octree ...").
    std::ostringstream cerrText;
    std::streambuf* old = std::cerr.rdbuf(cerrText.rdbuf());
    Result r = planbench({cfg, "--output", (dir / "out").string(), "--quiet"});
    std::cerr.rdbuf(old);
    r.err += cerrText.str();
    return r;
  };
  // A typo'd section and key: warnings with a suggestion, the run goes on; a BOM is accepted;
  // [ MAP ] is [map].
  std::string text = "\xEF\xBB\xBF" + std::string("[problem]\nname = rd\n"
      "start.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\ngoal.x = 18.5\ngoal.y = 18.5\ngoal.z = 1.5\n"  // 1-8
      "[ MAP ]\nsize = 20 20 6\ndensity = 0.1\nseed = 5\nheight = 2 5\n"                           // 9-13
      "[benchmark]\ntime_limit = 0.2\nrun_count = 1\nsimplfy = 0\n"                                 // 14-17
      "[planner]\nrrtconnect=\n[maps]\nlod = 2\n");                                                  // 18-21
  std::string cfg = (dir / "reader.cfg").string();
  std::ofstream(cfg, std::ios::binary) << text;
  Result r = bench(cfg);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "planbench: " + cfg + ":17: warning: unknown key 'benchmark.simplfy' (ignored); "
                   "did you mean 'benchmark.simplify'?\n"
                   "planbench: " + cfg + ":20: warning: unknown section [maps] (ignored, with its keys); "
                   "did you mean [map]?\n");
  // Duplicates are errors naming both lines (exit 1).
  cfg = writeConfig(dir, "twice.cfg", "[planner]\nrrtconnect=\n[benchmark]\nrun_count = 2\n");
  r = bench(cfg);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "planbench: error: " + cfg + ":20: section [benchmark] given twice (first at line 14); "
                   "merge the two\n");
  cfg = writeConfig(dir, "twice_key.cfg", "time_limit = 1\n");
  r = bench(cfg);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "planbench: error: " + cfg + ":18: benchmark.time_limit given twice (first at line 15); "
                   "keep one\n");
  // A key the generated map ignores.
  cfg = (dir / "ignored.cfg").string();
  std::ofstream(cfg) << "[problem]\nname = ig\nstart.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\n"
                        "goal.x = 18.5\ngoal.y = 18.5\ngoal.z = 1.5\n"          // 1-8
                        "[map]\nsize = 20 20 6\nunknown = free\n"               // 9-11
                        "[benchmark]\ntime_limit = 0.2\nrun_count = 1\n[planner]\nrrtconnect=\n";
  r = bench(cfg);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "planbench: " + cfg + ":11: warning: key 'map.unknown' is ignored with a generated "
                   "map: it applies to OctoMap sources only (.bt, .ot: the only maps with unknown space)\n");
}
