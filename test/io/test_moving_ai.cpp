#include "skyplan/io/MovingAiIO.h"

#include <gtest/gtest.h>

#include "common/TestUtil.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

using skyplan::MapError;
using skyplan::Voxel;

namespace {

std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }

std::string tmpFile(const std::string& name, const std::string& content) {
  const std::string p = std::string(SKYPLAN_BINARY_DIR) + "/test_moving_ai_" + name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

}  // namespace

TEST(MovingAi, SimpleMapHas512BlockedVoxels) {
  const auto g = skyplan::readMovingAiMap(data("Simple.3dmap"));
  EXPECT_EQ(g.nx(), 105);
  EXPECT_EQ(g.ny(), 132);
  EXPECT_EQ(g.nz(), 105);
  EXPECT_EQ(g.resolution(), 1.0);
  EXPECT_EQ(g.counts().obstacle, 512u);
  EXPECT_EQ(g.counts().buffer, 0u);
  EXPECT_EQ(g.at(50, 50, 50), Voxel::Obstacle);  // the file's first voxel line
}

TEST(MovingAi, SimpleScenario) {
  const auto sc = skyplan::readMovingAiScenario(data("Simple.3dmap.3dscen"));
  EXPECT_EQ(sc.map_name, "Simple.3dmap");
  EXPECT_EQ(sc.map_path, data("Simple.3dmap"));
  ASSERT_EQ(sc.problems.size(), 10000u);
  const auto& p = sc.problems.front();
  EXPECT_EQ(p.start, (skyplan::CellIndex{56, 76, 52}));
  EXPECT_EQ(p.goal, (skyplan::CellIndex{48, 85, 45}));
  EXPECT_DOUBLE_EQ(p.optimal_cost, 15.31710829);
  EXPECT_EQ(p.line, 3);
}

TEST(MovingAi, BadInput) {
  skyplan::testutil::expectThrowWith<skyplan::MapError>([] { skyplan::readMovingAiMap("/nonexistent/x.3dmap"); }, {"/nonexistent/x.3dmap"});
  skyplan::testutil::expectThrowWith<skyplan::MapError>([] { skyplan::readMovingAiMap(SKYPLAN_DATA_DIR); }, {"directory"});
  const auto empty = tmpFile("empty.3dmap", "");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(empty); }, {empty, "empty"});
  const auto blank = tmpFile("blank.3dmap", "\n\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(blank); }, {blank, "header"});
  const auto hdr = tmpFile("hdr.3dmap", "voxels 3 3 3\n1 1 1\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(hdr); }, {hdr + ":1:", "header"});
  const auto neg = tmpFile("neg.3dmap", "voxel 3 -3 3\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(neg); }, {neg + ":1:", "size"});
  const auto huge = tmpFile("huge.3dmap", "voxel 1000000 1000000 1000000\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(huge); }, {huge + ":1:", "limit"});
  const auto out = tmpFile("out.3dmap", "voxel 3 3 3\n1 1 1\n\n1 3 1\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(out); }, {out + ":4:", "outside"});
  const auto junk = tmpFile("junk.3dmap", "voxel 3 3 3\n1 1 x\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(junk); }, {junk + ":2:", "bad voxel line"});
  const auto scen = tmpFile("bad.3dscen", "version 1\nm.3dmap\n1 2 3 4 5 6 7.5\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiScenario(scen); }, {scen + ":3:"});
  const auto scen2 = tmpFile("bad2.3dscen", "hello\n");
  skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiScenario(scen2); }, {scen2 + ":1:", "version"});
  if (::geteuid() != 0) {  // root reads any file regardless of its mode
    const auto locked = tmpFile("locked.3dmap", "voxel 1 1 1\n");
    ::chmod(locked.c_str(), 0);
    skyplan::testutil::expectThrowWith<skyplan::MapError>([&] { skyplan::readMovingAiMap(locked); }, {locked});
  }
}
