// The `skyplan map` command: figures, JSON, .bt output and bad input (exit 1 with file:line).
#include "common/TestUtil.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }
std::string tmp(const std::string& f) { return std::string(SKYPLAN_BINARY_DIR) + "/test_cmd_map_" + f; }

using skyplan::testutil::readFile;

struct ToolRun {
  int code = -1;
  std::string out, err;
};

ToolRun run(const std::string& args) {
  // Per-test names: ctest runs the tests of this file as separate, possibly parallel, processes.
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string o = tmp(test + "_stdout"), e = tmp(test + "_stderr");
  const std::string cmd = std::string(SKYPLAN_TOOL) + " map " + args + " >" + o + " 2>" + e;
  const int st = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = readFile(o);
  r.err = readFile(e);
  return r;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = tmp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

}  // namespace

TEST(CmdMap, JsonFigures) {
  const ToolRun r = run("--config " + data("city25.cfg") + " --json --out " + tmp("c25.bt"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["size"], nlohmann::json::array({100, 100, 20}));
  EXPECT_EQ(j["resolution"], 1.0);
  const std::size_t total = j["voxels"]["obstacle"].get<std::size_t>() + j["voxels"]["buffer"].get<std::size_t>() +
                            j["voxels"]["free"].get<std::size_t>();
  EXPECT_EQ(total, 200000u);
  EXPECT_NEAR(j["density"].get<double>(), 0.25, 0.005);
  EXPECT_GT(j["buildings"].get<int>(), 10);
  EXPECT_GE(j["build_seconds"].get<double>(), 0.0);
  EXPECT_GT(j["peak_rss_bytes"].get<long long>(), 0);
  EXPECT_EQ(j["start_cell"], "free");
  EXPECT_EQ(j["out_frame"], "world");
  // The written tree reads back through the map command as a source.
  const std::string cfg = write("fromtree.cfg", "[map]\nsource = " + tmp("c25.bt") + "\nbuffer = 1\n");
  const ToolRun back = run("--config " + cfg + " --json");
  ASSERT_EQ(back.code, 0) << back.err;
  const auto k = nlohmann::json::parse(back.out);
  EXPECT_EQ(k["voxels"], j["voxels"]);
}

TEST(CmdMap, TextAndHelpAndUsage) {
  const ToolRun r = run("--config " + data("city05.cfg"));
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("100 x 100 x 20"), std::string::npos);
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("--bogus").code, 2);
  EXPECT_EQ(run("--config").code, 2);
}

TEST(CmdMap, WarnsAboutUnknownKeysOnly) {
  const std::string cfg = write("warn.cfg",
                                "[problem]\nname = w\n[map]\nsize = 20 20 5\ndensty = 0.3\n"
                                "[benchmark]\nrun_count = 3\n[planner]\nrrtstar =\n");
  const ToolRun r = run("--config " + cfg);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, "skyplan map: warning: " + cfg +
                       ":5: unknown key 'map.densty' (ignored); did you mean 'map.density'?\n");
}

TEST(CmdMap, SectionsAndKeysAsEveryToolReadsThem) {
  // [ MAP ] and [Map] are [map] (the size applies: 20x20x5, not the default 100x100x20); a BOM
  // and CRLF line ends are accepted; no warning.
  for (const std::string& header : {std::string("[ MAP ]"), std::string("\xEF\xBB\xBF[Map]")}) {
    const std::string cfg = write("case.cfg", header + "\r\nsize = 20 20 5\r\nseed = 3\r\n");
    const ToolRun r = run("--config " + cfg + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["size"], nlohmann::json::array({20, 20, 5})) << r.out;
  }
  // [maps]: the map falls back to the defaults, and says why.
  std::string cfg = write("maps.cfg", "[problem]\nname = m\n[maps]\nsize = 20 20 5\n");
  ToolRun r = run("--config " + cfg);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "skyplan map: warning: " + cfg +
                       ":3: unknown section [maps] (ignored, with its keys); did you mean [map]?\n");
  // A key given twice and a section given twice: errors naming both lines.
  cfg = write("twice.cfg", "[map]\nseed = 1\nsize = 20 20 5\nseed = 2\n");
  r = run("--config " + cfg);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "skyplan map: error: " + cfg + ":4: map.seed given twice (first at line 2); keep one\n");
  cfg = write("twice_section.cfg", "[map]\nseed = 1\n[problem]\nname = t\n[MAP]\nsize = 20 20 5\n");
  r = run("--config " + cfg);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(cfg + ":5: section [map] given twice (first at line 1)"), std::string::npos) << r.err;
  // A key the source ignores: generator keys with an OctoMap file, city keys, and so on.
  cfg = write("ignored.cfg", "[map]\nsource = " + data("geb079.bt") + "\nseed = 4\nlod = 2\nbuffer = 0\n");
  r = run("--config " + cfg);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(cfg + ":3: key 'map.seed' is ignored with an OctoMap source: it applies to "
                             "generated maps only"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(cfg + ":4: key 'map.lod' is ignored with an OctoMap source"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Reading binary"), std::string::npos) << r.err;
}

TEST(CmdMap, BadInputExitsOneWithFileAndLine) {
  struct Case {
    std::string name, text, fragment;
  };
  const std::vector<Case> cases = {
      {"res.cfg", "[map]\nsize = 10 10 10\nresolution = -1\n", ":3: key 'map.resolution'"},
      {"nan.cfg", "[map]\ndensity = nan\n", ":2: key 'map.density'"},
      {"size.cfg", "[map]\nsize = 1e7 1e7 1e7\n", ":2: key 'map.size'"},
      {"src.cfg", "[map]\nsource = city.xyz\n", ":2: key 'map.source'"},
      {"empty.cfg", "", "empty"},
      {"missing.cfg", "[map]\nsource = nothere.bt\n", "missing.cfg:2: map.source: " + std::string(SKYPLAN_BINARY_DIR) + "/nothere.bt"},
      {"corrupt.cfg", "[map]\nsource = " + write("corrupt.bt", "# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.1\ndata\n\x03") + "\n", "corrupt.bt"},
      {"badmap.cfg", "[map]\nsource = " + write("bad.3dmap", "voxel 2 2 2\n5 0 0\n") + "\n", "bad.3dmap:2:"},
      {"syntax.cfg", "[map]\nthis is not ini\n", ":2:"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string p = write(c.name, c.text);
    const ToolRun r = run("--config " + p);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("skyplan map: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
  }
  const ToolRun none = run("--config " + tmp("does_not_exist.cfg"));
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("does_not_exist.cfg"), std::string::npos);
  const ToolRun dir = run(std::string("--config ") + SKYPLAN_DATA_DIR);
  EXPECT_EQ(dir.code, 1);
  EXPECT_NE(dir.err.find("directory"), std::string::npos);
  // An unwritable output path.
  const ToolRun out = run("--config " + data("city05.cfg") + " --out /nonexistent/dir/x.bt");
  EXPECT_EQ(out.code, 1);
  EXPECT_NE(out.err.find("/nonexistent/dir/x.bt"), std::string::npos) << out.err;
}
