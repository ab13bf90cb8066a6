#include "common/TestUtil.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/map/CityGenerator.h"
#include "skyplan/map/SafetyBuffer.h"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using skyplan::MapError;
using skyplan::UnknownPolicy;
using skyplan::Voxel;
using skyplan::VoxelGrid;

namespace {

std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }
std::string tmp(const std::string& f) { return std::string(SKYPLAN_BINARY_DIR) + "/test_octomap_" + f; }

using skyplan::testutil::readFile;
using skyplan::testutil::writeFile;


VoxelGrid city(double r = 1.0, Eigen::Vector3d origin = Eigen::Vector3d::Zero()) {
  skyplan::MapConfig mc;
  mc.nx = 37;
  mc.ny = 29;
  mc.nz = 11;
  mc.density = 0.25;
  mc.seed = 5;
  auto c = skyplan::generateCity(mc);
  // Same cells, other geometry.
  VoxelGrid g(c.grid.nx(), c.grid.ny(), c.grid.nz(), r, origin);
  std::copy(c.grid.data(), c.grid.data() + c.grid.size(), g.data());
  return g;
}

template <class F>
void expectError(F f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected MapError with " << fragment;
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(OctoMapIO, GridToBtToGridIsIdentical) {
  for (bool local : {false, true}) {
    const VoxelGrid g = city(0.5, Eigen::Vector3d(-3.0, 2.5, 0.0));
    const std::string path = tmp(local ? "local.bt" : "world.bt");
    skyplan::writeBt(g, path, local);
    const VoxelGrid back = skyplan::readOctoMap(path, UnknownPolicy::Obstacle);
    if (local) {
      EXPECT_EQ(back.origin(), Eigen::Vector3d::Zero());
      VoxelGrid shifted(g.nx(), g.ny(), g.nz(), g.resolution());
      std::copy(g.data(), g.data() + g.size(), shifted.data());
      EXPECT_TRUE(back == shifted);
    } else {
      EXPECT_TRUE(back == g);
    }
  }
}

TEST(OctoMapIO, OcTreeAgreesCellByCellAndBufferIsFree) {
  VoxelGrid g = city(1.0, Eigen::Vector3d(10, 20, 0));
  skyplan::applySafetyBuffer(g, 1.0);
  const auto tree = skyplan::toOcTree(g, false);
  // Compare through OctoMap's own search: occupied exactly at obstacle cells, free elsewhere.
  for (std::size_t idx = 0; idx < g.size(); ++idx) {
    const auto c = g.cellCenter(g.cellOf(idx));
    const octomap::OcTreeNode* n = tree->search(c.x(), c.y(), c.z());
    ASSERT_NE(n, nullptr);
    ASSERT_EQ(tree->isNodeOccupied(n), g.at(idx) == Voxel::Obstacle);
  }
  EXPECT_EQ(tree->search(9.5, 20.5, 0.5), nullptr);  // outside the grid: unknown
  // OctoMap writes the same tree back byte for byte (same canonical encoding).
  std::ostringstream os;
  tree->writeBinary(os);
  const std::string mine = skyplan::octreeBinary(g, false);
  const std::string theirs = os.str();
  EXPECT_EQ(mine.substr(mine.find("data\n")), theirs.substr(theirs.find("data\n")));
  // Buffer cells come back as free.
  const auto back = skyplan::gridFromOcTree(*tree, UnknownPolicy::Obstacle);
  EXPECT_EQ(back.counts().obstacle, g.counts().obstacle);
  EXPECT_EQ(back.counts().buffer, 0u);
}

TEST(OctoMapIO, WorldFrameLimits) {
  const VoxelGrid far(10, 10, 5, 1.0, Eigen::Vector3d(85000, 445000, 0));
  EXPECT_FALSE(skyplan::fitsOctreeWorldFrame(far));
  EXPECT_THROW(skyplan::octreeBinary(far, false), MapError);
  EXPECT_NO_THROW(skyplan::octreeBinary(far, true));
  const VoxelGrid offLattice(4, 4, 4, 1.0, Eigen::Vector3d(0.3, 0, 0));
  EXPECT_FALSE(skyplan::fitsOctreeWorldFrame(offLattice));
  const std::string p = tmp("auto.bt");
  EXPECT_TRUE(skyplan::writeBtAuto(far, p));
  EXPECT_FALSE(skyplan::writeBtAuto(city(), p));
}

TEST(OctoMapIO, RealFilesLoadWithPlausibleFigures) {
  // geb079: an indoor corridor scan at 8 cm; mbzirc: an outdoor arena at 20 cm.
  const VoxelGrid geb = skyplan::readOctoMap(data("geb079.bt"), UnknownPolicy::Free);
  EXPECT_DOUBLE_EQ(geb.resolution(), 0.08);
  const auto gc = geb.counts();
  EXPECT_GT(gc.obstacle, 10000u);
  const Eigen::Vector3d ext = geb.maxCorner() - geb.origin();
  EXPECT_GT(ext.x(), 5.0);
  EXPECT_LT(ext.maxCoeff(), 200.0);
  // Unknown as obstacle only adds obstacles.
  const VoxelGrid gebU = skyplan::readOctoMap(data("geb079.bt"), UnknownPolicy::Obstacle);
  EXPECT_TRUE(gebU.nx() == geb.nx() && gebU.origin() == geb.origin());
  EXPECT_GT(gebU.counts().obstacle, gc.obstacle);
  EXPECT_GT(gebU.counts().free, gebU.counts().obstacle / 4);  // much of the corridor is seen free
  for (std::size_t i = 0; i < geb.size(); ++i) {
    if (geb.at(i) == Voxel::Obstacle) {
      ASSERT_EQ(gebU.at(i), Voxel::Obstacle);
    }
    if (gebU.at(i) == Voxel::Free) {
      ASSERT_EQ(geb.at(i), Voxel::Free);
    }
  }

  const VoxelGrid mb = skyplan::readOctoMap(data("mbzirc_challenge3.bt"), UnknownPolicy::Obstacle);
  EXPECT_DOUBLE_EQ(mb.resolution(), 0.2);
  EXPECT_GT(mb.counts().obstacle, 1000u);
  EXPECT_GT(mb.counts().free, 0u);
  // Agreement with OctoMap's own reader for every cell that is known.
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(data("mbzirc_challenge3.bt")));
  for (std::size_t idx = 0; idx < mb.size(); idx += 101) {
    const auto c = mb.cellCenter(mb.cellOf(idx));
    const auto* n = tree.search(c.x(), c.y(), c.z());
    const Voxel want = n == nullptr ? Voxel::Obstacle : tree.isNodeOccupied(n) ? Voxel::Obstacle : Voxel::Free;
    ASSERT_EQ(mb.at(idx), want);
  }
}

TEST(OctoMapIO, OtFilesLoad) {
  const VoxelGrid g = city();
  const auto tree = skyplan::toOcTree(g, true);
  const std::string p = tmp("city.ot");
  ASSERT_TRUE(tree->write(p));
  const VoxelGrid back = skyplan::readOctoMap(p, UnknownPolicy::Obstacle);
  EXPECT_TRUE(back == g);
}

TEST(OctoMapIO, ColorOcTreeOtLoads) {
  octomap::ColorOcTree tree(0.25);
  // A 2 x 2 x 2 m block, its lower half occupied, the rest observed free.
  for (double x = 0.125; x < 2.0; x += 0.25)
    for (double y = 0.125; y < 2.0; y += 0.25)
      for (double z = 0.125; z < 2.0; z += 0.25) {
        tree.updateNode(octomap::point3d(float(x), float(y), float(z)), z < 1.0);
        tree.setNodeColor(float(x), float(y), float(z), 200, 10, 10);
      }
  const std::string p = tmp("color.ot");
  ASSERT_TRUE(tree.write(p));
  const VoxelGrid g = skyplan::readOctoMap(p, UnknownPolicy::Obstacle);
  EXPECT_EQ(g.nx(), 8);
  EXPECT_EQ(g.nz(), 8);
  EXPECT_EQ(g.counts().obstacle, 8u * 8u * 4u);
  EXPECT_EQ(g.counts().free, 8u * 8u * 4u);
  EXPECT_EQ(g.at(0, 0, 0), Voxel::Obstacle);
  EXPECT_EQ(g.at(7, 7, 7), Voxel::Free);
  // Truncated .ot data is refused, not parsed.
  std::string bytes = readFile(p);
  writeFile(tmp("color_cut.ot"), bytes.substr(0, bytes.size() - 5));
  expectError([] { skyplan::readOctoMap(tmp("color_cut.ot"), UnknownPolicy::Obstacle); }, "truncated");
}

TEST(OctoMapIO, BadInput) {
  expectError([] { skyplan::readOctoMap("/nonexistent/a.bt", UnknownPolicy::Obstacle); }, "/nonexistent/a.bt");
  expectError([] { skyplan::readOctoMap(SKYPLAN_DATA_DIR, UnknownPolicy::Obstacle); }, "directory");
  writeFile(tmp("empty.bt"), "");
  expectError([] { skyplan::readOctoMap(tmp("empty.bt"), UnknownPolicy::Obstacle); }, "empty");
  writeFile(tmp("text.bt"), "hello world\n");
  expectError([] { skyplan::readOctoMap(tmp("text.bt"), UnknownPolicy::Obstacle); }, "not an OctoMap file");
  const std::string good = readFile(data("mbzirc_challenge3.bt"));
  // Truncated in the header, just after it, and in the middle of the data.
  for (std::size_t cut : {std::size_t(40), good.find("data\n") + 5, good.size() / 2, good.size() - 1}) {
    writeFile(tmp("cut.bt"), good.substr(0, cut));
    try {
      skyplan::readOctoMap(tmp("cut.bt"), UnknownPolicy::Obstacle);
      ADD_FAILURE() << "truncated at " << cut << " was accepted";
    } catch (const MapError& e) {
      EXPECT_NE(std::string(e.what()).find(tmp("cut.bt")), std::string::npos);
    }
  }
  // Corrupt: every node byte set to "has children" (would recurse past depth 16).
  std::string bad = good;
  std::fill(bad.begin() + std::ptrdiff_t(bad.find("data\n") + 5), bad.end(), char(0xFF));
  writeFile(tmp("deep.bt"), bad);
  expectError([] { skyplan::readOctoMap(tmp("deep.bt"), UnknownPolicy::Obstacle); }, "corrupt");
  // A flipped byte changes the node count.
  std::string flip = good;
  flip[flip.find("data\n") + 100] ^= 0x55;
  writeFile(tmp("flip.bt"), flip);
  EXPECT_THROW(skyplan::readOctoMap(tmp("flip.bt"), UnknownPolicy::Obstacle), MapError);
  // Bad resolution in the header.
  std::string res = good;
  res.replace(res.find("res 0.2"), 7, "res nan");
  writeFile(tmp("res.bt"), res);
  expectError([] { skyplan::readOctoMap(tmp("res.bt"), UnknownPolicy::Obstacle); }, "resolution");
  // Too large for the voxel budget.
  expectError([] { skyplan::readOctoMap(data("geb079.bt"), UnknownPolicy::Obstacle, 1000); }, "limit");
}
