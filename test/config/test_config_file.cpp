#include "skyplan/config/ConfigFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using skyplan::ConfigError;
using skyplan::ConfigFile;

TEST(ConfigFile, ReadsSectionsKeysAndLines) {
  const auto cfg = ConfigFile::parse(
      "# a comment\n[problem]\nname = city\nstart.x=1.5  # trailing comment\n\n[planner]\n"
      "rrtstar=\nrrtstar.range = 20\n",
      "t.cfg");
  ASSERT_TRUE(cfg.has("problem.name"));
  EXPECT_EQ(cfg.getString("problem.name"), "city");
  EXPECT_DOUBLE_EQ(cfg.getDouble("problem.start.x"), 1.5);
  EXPECT_EQ(cfg.find("problem.start.x")->line, 4);
  EXPECT_EQ(cfg.find("planner.rrtstar")->value, "");
  EXPECT_EQ(cfg.find("planner.rrtstar.range")->line, 8);
  ASSERT_EQ(cfg.section("planner").size(), 2u);
  EXPECT_EQ(cfg.where("planner.rrtstar.range"), "t.cfg:8");
}

TEST(ConfigFile, TypedGettersReportFileAndLine) {
  const auto cfg = ConfigFile::parse("[map]\nresolution = nan\nsize = 1 2\nseed = 3x\nflag = maybe\n",
                                     "bad.cfg");
  try {
    cfg.getDouble("map.resolution");
    FAIL() << "NaN accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("bad.cfg:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cfg.getDoubles("map.size", 3), ConfigError);
  EXPECT_THROW(cfg.getInt("map.seed"), ConfigError);
  EXPECT_THROW(cfg.getBool("map.flag"), ConfigError);
  EXPECT_THROW(cfg.getString("map.missing"), ConfigError);
  EXPECT_DOUBLE_EQ(cfg.getDoubleOr("map.missing", 7.0), 7.0);
}

TEST(ConfigFile, InfinityAndTrailingGarbageAreRejected) {
  const auto cfg = ConfigFile::parse("[a]\nx = inf\ny = 1.5m\nz = -2e3\n", "c.cfg");
  EXPECT_THROW(cfg.getDouble("a.x"), ConfigError);
  EXPECT_THROW(cfg.getDouble("a.y"), ConfigError);
  EXPECT_DOUBLE_EQ(cfg.getDouble("a.z"), -2000.0);
}

TEST(ConfigFile, SyntaxErrorNamesTheLine) {
  try {
    ConfigFile::parse("[map]\nsource = generate\nthis line has no equals sign\n", "s.cfg");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
  }
  EXPECT_THROW(ConfigFile::parse("[map\nx=1\n", "s.cfg"), ConfigError);
}

TEST(ConfigFile, UnusedKeysAreListed) {
  const auto cfg = ConfigFile::parse("[map]\nsource = generate\nsorce = typo\n", "u.cfg");
  cfg.getString("map.source");
  const auto unused = cfg.unused();
  ASSERT_EQ(unused.size(), 1u);
  EXPECT_EQ(unused[0].key, "map.sorce");
  EXPECT_EQ(unused[0].line, 3);
}

TEST(ConfigFile, CommandLineOverrideWins) {
  auto cfg = ConfigFile::parse("[benchmark]\nrun_count = 3\n", "o.cfg");
  cfg.set("benchmark.run_count", "7");
  EXPECT_EQ(cfg.getInt("benchmark.run_count"), 7);
}

TEST(ConfigFile, BadFilesGiveClearErrors) {
  EXPECT_THROW(ConfigFile::load("/nonexistent/dir/x.cfg"), ConfigError);
  EXPECT_THROW(ConfigFile::load("/tmp"), ConfigError);
  const std::string empty = testing::TempDir() + "/skyplan_empty.cfg";
  { std::ofstream(empty) << "  \n"; }
  try {
    ConfigFile::load(empty);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
    EXPECT_EQ(e.file(), empty);
  }
  std::remove(empty.c_str());
}
