#include "skyplan/config/ConfigFile.h"

#include <gtest/gtest.h>

#include <algorithm>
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

namespace {

std::string configError(const std::string& text, int* line = nullptr) {
  try {
    ConfigFile::parse(text, "e.cfg");
  } catch (const ConfigError& e) {
    if (line) *line = e.line();
    return e.what();
  }
  return "";
}

std::vector<std::string> notes(const ConfigFile& cfg) {
  std::vector<std::string> out;
  for (const auto& n : skyplan::unknownConfigKeys(cfg)) out.push_back(n.text());
  return out;
}

}  // namespace

TEST(ConfigFile, SectionNamesAreCaseInsensitiveAndTrimmed) {
  for (const char* header : {"[map]", "[MAP]", "[ map ]", "[\tMap  ]", "  [ mAp ]  # comment"}) {
    SCOPED_TRACE(header);
    const auto cfg = ConfigFile::parse(std::string(header) + "\nseed = 4\n", "s.cfg");
    ASSERT_TRUE(cfg.has("map.seed"));
    EXPECT_EQ(cfg.getInt("map.seed"), 4);
    ASSERT_EQ(cfg.headers().size(), 1u);
    EXPECT_EQ(cfg.headers()[0].name, "map");
    EXPECT_EQ(cfg.headers()[0].line, 1);
    EXPECT_TRUE(notes(cfg).empty());
  }
  int line = 0;
  EXPECT_NE(configError("[map]\nx=1\n[ ]\n", &line).find("empty section name"), std::string::npos);
  EXPECT_EQ(line, 3);
  EXPECT_NE(configError("[map\n").find("e.cfg:1: invalid section header '[map'"), std::string::npos);
  EXPECT_NE(configError("[map]\n = 3\n").find("e.cfg:2: invalid line '= 3': no key before '='"),
            std::string::npos)
      << configError("[map]\n = 3\n");
}

TEST(ConfigFile, Utf8ByteOrderMarkIsAccepted) {
  const auto cfg = ConfigFile::parse("\xEF\xBB\xBF[map]\r\nseed = 9\r\n", "bom.cfg");
  EXPECT_EQ(cfg.getInt("map.seed"), 9);
  EXPECT_EQ(cfg.find("map.seed")->line, 2);
  // A BOM alone on an otherwise empty first line, then a key outside any section.
  const auto bare = ConfigFile::parse("\xEF\xBB\xBF\nseed = 1\n", "bom.cfg");
  EXPECT_TRUE(bare.has("seed"));
  // UTF-16 (either byte order) is named, not read as NUL-ridden text.
  for (const std::string& bom : {std::string("\xFF\xFE[\0m\0", 6), std::string("\xFE\xFF\0[\0m", 6)})
    EXPECT_NE(configError(bom).find("UTF-16"), std::string::npos) << configError(bom);
  // A BOM later in the file is not skipped: the line is invalid.
  int line = 0;
  EXPECT_NE(configError("[map]\n\xEF\xBB\xBFseed\n", &line).find("invalid line"), std::string::npos);
  EXPECT_EQ(line, 2);
}

TEST(ConfigFile, KeyGivenTwiceIsAnErrorNamingBothLines) {
  int line = 0;
  const std::string msg =
      configError("[map]\nsource = generate\n\n\nseed = 1\nsize = 5 5 5\n[problem]\nname = x\n"
                  "[benchmark]\nrun_count = 2\n\n[MAP.]\n",
                  &line);
  EXPECT_NE(msg.find("section [map] given twice (first at line 1)"), std::string::npos) << msg;
  EXPECT_EQ(line, 12);
  const std::string key = configError("[map]\nsource = generate\n\n\nseed = 1\n\n\n\n\n\n\nseed=2\n", &line);
  EXPECT_NE(key.find("e.cfg:12: map.seed given twice (first at line 5)"), std::string::npos) << key;
  EXPECT_EQ(line, 12);
  // Two spellings of one section are one section.
  EXPECT_NE(configError("[problem]\nname=a\n[PROBLEM]\nname=b\n").find("given twice (first at line 1)"),
            std::string::npos);
  // Outside any section, too.
  EXPECT_NE(configError("x = 1\nx = 2\n").find("e.cfg:2: x given twice (first at line 1)"),
            std::string::npos);
}

TEST(ConfigFile, PlannerInstancesRepeatButNotTheirParameters) {
  const auto cfg = ConfigFile::parse(
      "[planner]\nrrtstar=\nrrtstar.range=10\nrrtstar=\nrrtstar.range=20\nprm=\nrrtstar.goal_bias=0.1\n",
      "p.cfg");
  ASSERT_EQ(cfg.section("planner").size(), 6u);
  EXPECT_EQ(cfg.section("planner")[3].value, "20");
  EXPECT_TRUE(notes(cfg).empty());  // [planner] is planbench's to check
  int line = 0;
  const std::string msg = configError("[planner]\nrrtstar=\nrrtstar.range=10\nprm=\nrrtstar.range=20\n", &line);
  EXPECT_NE(msg.find("planner.rrtstar.range given twice for one planner instance (first at line 3)"),
            std::string::npos)
      << msg;
  EXPECT_EQ(line, 5);
}

TEST(ConfigFile, UnknownSectionsAndKeysWarnWithSuggestions) {
  auto cfg = ConfigFile::parse(
      "lonely = 1\n"                       // 1
      "[maps]\nseed = 2\n"                 // 2-3
      "[map]\nresoluton = 1\nSeed = 3\n"   // 4-6
      "time_limit = 5\nsize = 4 4 4\n"     // 7-8
      "[problem]\nstrat.x = 1\n"           // 9-10
      "[benchmark]\nrun_cout = 2\nzzz = 1\n"  // 11-13
      "[frobnicate]\n"                     // 14
      "[planner]\nrrtstar=\n",             // 15-16
      "w.cfg");
  cfg.set("benchmark.typo_from_cli", "1");  // command-line overrides are not the file's keys
  const auto w = notes(cfg);
  ASSERT_EQ(w.size(), 9u) << ::testing::PrintToString(w);
  EXPECT_EQ(w[0], "w.cfg:1: key 'lonely' is outside any section (ignored); put it under one of "
                  "[problem], [map], [vehicle], [benchmark], [planner], [geofence.NAME], [airspace]");
  EXPECT_EQ(w[1], "w.cfg:2: unknown section [maps] (ignored, with its keys); did you mean [map]?");
  EXPECT_EQ(w[2], "w.cfg:5: unknown key 'map.resoluton' (ignored); did you mean 'map.resolution'?");
  EXPECT_EQ(w[3], "w.cfg:6: unknown key 'map.Seed' (ignored); did you mean 'map.seed'?");
  EXPECT_EQ(w[4], "w.cfg:7: unknown key 'map.time_limit' (ignored); did you mean 'benchmark.time_limit'?");
  EXPECT_EQ(w[5], "w.cfg:10: unknown key 'problem.strat.x' (ignored); did you mean 'problem.start.x'?");
  EXPECT_EQ(w[6], "w.cfg:12: unknown key 'benchmark.run_cout' (ignored); did you mean 'benchmark.run_count'?");
  EXPECT_EQ(w[7], "w.cfg:13: unknown key 'benchmark.zzz' (ignored)");
  EXPECT_EQ(w[8], "w.cfg:14: unknown section [frobnicate] (ignored, with its keys); the sections are "
                  "[problem], [map], [vehicle], [benchmark], [planner], [geofence.NAME], [airspace]");
}

TEST(ConfigFile, EditDistanceAndNearestName) {
  EXPECT_EQ(skyplan::editDistance("", ""), 0u);
  EXPECT_EQ(skyplan::editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(skyplan::editDistance("resoluton", "resolution"), 1u);
  EXPECT_EQ(skyplan::editDistance("abc", ""), 3u);
  const std::vector<std::string> c{"map", "problem", "benchmark"};
  EXPECT_EQ(skyplan::nearestName("maps", c), "map");
  EXPECT_EQ(skyplan::nearestName("MAP", c), "map");
  EXPECT_EQ(skyplan::nearestName("prob", c), "");  // 3 edits: too far
  EXPECT_EQ(skyplan::nearestName("prob", c, 3), "problem");
}

TEST(ConfigFile, KnownKeysAreTheParsersKeys) {
  // Every known key is one section's, with no duplicates.
  auto keys = skyplan::knownConfigKeys();
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(std::adjacent_find(keys.begin(), keys.end()), keys.end());
  for (const auto& k : keys) {
    const std::string s = k.substr(0, k.find('.'));
    EXPECT_NE(std::find(skyplan::knownConfigSections().begin(), skyplan::knownConfigSections().end(), s),
              skyplan::knownConfigSections().end())
        << k;
  }
  // (The parsers read exactly these keys: test/bench/test_bench_config.cpp, KnownKeysAreRead.)
}
