// Query files of skyplan batch: both formats, both point forms, every bad line in place with its
// file:line, whole-file refusals.
#include "skyplan/io/QueryFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

using namespace skyplan;

namespace {

std::string errorOf(const std::string& text, const std::string& name) {
  try {
    parseQueryText(text, name);
  } catch (const QueryFileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(QueryFile, CsvMetricAndGeoColumnsInAnyOrder) {
  const auto q = parseQueryText(
      "# a comment\n"
      "goal_z,id,start_x,start_y,start_z,goal_x,goal_y,note\n"
      "3,a,1,2,-0.5,4,5,x\n"
      "\n"
      "6.25,b,-1e3,0,0,7,8,\n",
      "q.csv");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].id, "a");
  EXPECT_EQ(q[0].line, 3u);
  EXPECT_TRUE(q[0].valid()) << q[0].error;
  EXPECT_EQ(q[0].start.xyz, Eigen::Vector3d(1, 2, -0.5));
  EXPECT_EQ(q[0].goal.xyz, Eigen::Vector3d(4, 5, 3));
  EXPECT_FALSE(q[0].start.geo);
  EXPECT_EQ(q[1].line, 5u);
  EXPECT_EQ(q[1].start.xyz.x(), -1000.0);
  EXPECT_EQ(q[1].goal.xyz.z(), 6.25);

  const auto g = parseQueryText(
      "id,start_lat,start_lon,start_alt,goal_x,goal_y,goal_z\nf1,52.01,4.36,30,1,2,3\n", "Q.CSV");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_TRUE(g[0].start.geo);
  EXPECT_EQ(g[0].start.lat, 52.01);
  EXPECT_EQ(g[0].start.lon, 4.36);
  EXPECT_EQ(g[0].start.alt, 30.0);
  EXPECT_FALSE(g[0].goal.geo);
}

TEST(QueryFile, CsvBadLinesStayInPlace) {
  const auto q = parseQueryText(
      "id,start_x,start_y,start_z,goal_x,goal_y,goal_z\n"
      "ok,1,2,3,4,5,6\n"
      "short,1,2,3\n"
      "nan,1,2,nan,4,5,6\n"
      "word,1,2,3,4,five,6\n"
      "ok2,1,2,3,4,5,6\n",
      "q.csv");
  ASSERT_EQ(q.size(), 5u);
  EXPECT_TRUE(q[0].valid());
  EXPECT_EQ(q[1].error, "q.csv:3: 4 fields, the header has 7");
  EXPECT_EQ(q[1].id, "short");
  EXPECT_EQ(q[2].error, "q.csv:4: start_z is not a finite number: 'nan'");
  EXPECT_EQ(q[3].error, "q.csv:5: goal_y is not a finite number: 'five'");
  EXPECT_TRUE(q[4].valid());
}

TEST(QueryFile, CsvHeaderProblemsRefuseTheFile) {
  EXPECT_NE(errorOf("start_x,start_y,start_z,goal_x,goal_y,goal_z\n", "q.csv").find("q.csv:1: the header has no 'id'"),
            std::string::npos);
  EXPECT_NE(errorOf("id,start_x,start_y,goal_x,goal_y,goal_z\n", "q.csv").find("start_x,start_y,start_z or start_lat"),
            std::string::npos);
  EXPECT_NE(errorOf("id,start_x,start_y,start_z,start_lat,start_lon,start_alt,goal_x,goal_y,goal_z\n", "q.csv")
                .find("exactly one of the two forms"),
            std::string::npos);
  EXPECT_NE(errorOf("id,id,start_x\n", "q.csv").find("names column 'id' twice"), std::string::npos);
  EXPECT_NE(errorOf("", "q.txt").find("q.txt: unknown query file type"), std::string::npos);
  EXPECT_TRUE(parseQueryText("", "q.csv").empty());
  EXPECT_TRUE(parseQueryText("# only a comment\n", "q.jsonl").empty());
}

TEST(QueryFile, JsonLines) {
  const auto q = parseQueryText(
      "{\"id\": \"a\", \"start\": [1, 2, 3], \"goal\": [4, 5, 6]}\n"
      "{\"id\": 17, \"start\": {\"lat\": 52.0, \"lon\": 4.3, \"alt\": 40}, \"goal\": [0, 0, 1.5]}\n"
      "not json\n"
      "{\"id\": \"b\", \"start\": [1, 2], \"goal\": [4, 5, 6]}\n"
      "{\"start\": [1, 2, 3], \"goal\": [4, 5, 6]}\n"
      "{\"id\": \"c\", \"start\": {\"lat\": 52.0, \"lon\": 4.3}, \"goal\": [4, 5, 6]}\n"
      "{\"id\": \"d\", \"start\": [1, \"2\", 3], \"goal\": [4, 5, 6]}\n"
      "[1, 2]\n",
      "q.jsonl");
  ASSERT_EQ(q.size(), 8u);
  EXPECT_TRUE(q[0].valid());
  EXPECT_EQ(q[0].goal.xyz, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(q[1].id, "17");
  EXPECT_TRUE(q[1].start.geo);
  EXPECT_EQ(q[1].start.alt, 40.0);
  EXPECT_NE(q[2].error.find("q.jsonl:3: not valid JSON"), std::string::npos);
  EXPECT_EQ(q[3].error, "q.jsonl:4: 'start' must be [x, y, z], got 2 values");
  EXPECT_EQ(q[4].error, "q.jsonl:5: no 'id'");
  EXPECT_EQ(q[5].error, "q.jsonl:6: 'start' has no 'alt' (give lat, lon and alt)");
  EXPECT_EQ(q[6].error, "q.jsonl:7: start[1] must be a finite number");
  EXPECT_EQ(q[7].error, "q.jsonl:8: not a JSON object");
}

TEST(QueryFile, RandomQueriesRoundTripThroughBothFormats) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  std::ostringstream csv, jsonl;
  csv.precision(17);
  jsonl.precision(17);
  csv << "id,start_x,start_y,start_z,goal_x,goal_y,goal_z\n";
  std::vector<Eigen::Vector3d> pts;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d s(u(rng), u(rng), u(rng)), g(u(rng), u(rng), u(rng));
    pts.push_back(s);
    pts.push_back(g);
    csv << "q" << n << "," << s.x() << "," << s.y() << "," << s.z() << "," << g.x() << "," << g.y()
        << "," << g.z() << "\n";
    jsonl << "{\"id\": \"q" << n << "\", \"start\": [" << s.x() << ", " << s.y() << ", " << s.z()
          << "], \"goal\": [" << g.x() << ", " << g.y() << ", " << g.z() << "]}\n";
  }
  for (const auto& [text, name] : {std::pair{csv.str(), "r.csv"}, std::pair{jsonl.str(), "r.jsonl"}}) {
    const auto q = parseQueryText(text, name);
    ASSERT_EQ(q.size(), 200u) << name;
    for (int n = 0; n < 200; ++n) {
      EXPECT_TRUE(q[n].valid()) << q[n].error;
      EXPECT_EQ(q[n].id, "q" + std::to_string(n));
      EXPECT_EQ(q[n].start.xyz, pts[2 * n]) << name;
      EXPECT_EQ(q[n].goal.xyz, pts[2 * n + 1]) << name;
    }
  }
}

TEST(QueryFile, FilesAreReadAndMissingOnesNamed) {
  const std::string path = std::string(SKYPLAN_BINARY_DIR) + "/test_query_file.csv";
  {
    std::ofstream f(path);
    f << "id,start_x,start_y,start_z,goal_x,goal_y,goal_z\n1,0,0,0,1,1,1\n";
  }
  EXPECT_EQ(readQueryFile(path).size(), 1u);
  std::remove(path.c_str());
  try {
    readQueryFile(path);
    FAIL();
  } catch (const QueryFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot open query file"), std::string::npos) << e.what();
  }
}
