// OctoMap import at a chosen resolution (OctoMapIO.h): differential tests against a brute-force
// reference that expands the file's fine voxels (read by OctoMap itself) and applies the
// conservative rule cell by cell, a point property, own-resolution identity with the OcTree
// path, the memory bound, upsampling, and the description.
#include "common/TestUtil.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/source/MapSource.h"

#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

using skyplan::MapError;
using skyplan::UnknownPolicy;
using skyplan::Voxel;
using skyplan::VoxelGrid;

using skyplan::testutil::writeFile;

namespace {

std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }
std::string tmp(const std::string& f) { return std::string(SKYPLAN_BINARY_DIR) + "/test_resample_" + f; }


void expectError(const std::function<void()>& f, std::initializer_list<std::string> fragments) {
  skyplan::testutil::expectThrowWith<MapError>(f, fragments, "expected a MapError");
}

/// A random OcTree .bt stream: a single path of inner nodes from the root down to depth
/// `top` - 1 (siblings unknown), there two random subtrees side by side, one dense and one sparse
/// (mostly unknown, so that the known bounding box cuts through its nodes), of leaves (free,
/// occupied), unknown children and inner nodes at every depth down to 16, including "has
/// children" nodes with none (OctoMap reads those as free leaves).
class RandomTree {
 public:
  /// `freeHeavy`: few occupied and unknown leaves in the dense subtree, so that many cells are
  /// free and a wrongly marked one shows.
  RandomTree(std::uint32_t seed, int top, bool freeHeavy = false) : rng_(seed), top_(top), freeHeavy_(freeHeavy) {}
  std::string bt(double res) {
    std::string data;
    node(0, data, false);
    std::ostringstream h;
    h << "# Octomap OcTree binary file\nid OcTree\nsize " << nodes_ << "\nres " << res << "\ndata\n";
    return h.str() + data;
  }

 private:
  void node(int depth, std::string& out, bool sparse) {
    unsigned code[8] = {};
    int sparseChild = -1;
    if (depth < top_ - 1) {
      code[std::uniform_int_distribution<int>(0, 7)(rng_)] = 3;
    } else if (depth == top_ - 1) {
      const int a = std::uniform_int_distribution<int>(0, 7)(rng_);
      const int b = (a + std::uniform_int_distribution<int>(1, 7)(rng_)) % 8;
      code[a] = code[b] = 3;
      sparseChild = b;
    } else {
      const double unknown = sparse ? 0.8 : freeHeavy_ ? 0.04 : 0.3;
      const double occupied = freeHeavy_ ? 0.04 : 0.5;  // of the known leaves
      for (auto& c : code) {
        const double u = std::uniform_real_distribution<double>(0, 1)(rng_);
        const double inner = depth + 1 >= 16 ? 0.0 : (depth == top_ ? 0.9 : sparse ? 0.5 : 0.42);
        const double rest = 1 - inner;
        c = u < inner ? 3u
            : u < inner + rest * unknown ? 0u
            : u < inner + rest * (unknown + (1 - unknown) * (1 - occupied)) ? 1u : 2u;
      }
    }
    unsigned bits = 0;
    for (int c = 0; c < 8; ++c) {
      bits |= code[c] << (2 * c);
      if (code[c] != 0) ++nodes_;
    }
    out.push_back(char(bits & 0xFF));
    out.push_back(char(bits >> 8));
    for (int c = 0; c < 8; ++c) {
      if (code[c] != 3) continue;
      if (depth >= top_ && std::uniform_real_distribution<double>(0, 1)(rng_) < 0.03) {
        out.push_back(0);  // "has children" but none
        out.push_back(0);
      } else {
        node(depth + 1, out, sparse || c == sparseChild);
      }
    }
  }
  std::mt19937 rng_;
  int top_;
  bool freeHeavy_;
  std::size_t nodes_ = 1;
};

/// The file's voxels in three states, from OctoMap's own reader and the OcTree path
/// (gridFromOcTree) under both policies: 0 free, 1 occupied, 2 unknown.
struct Fine {
  VoxelGrid occ;  // unknown = Free: Obstacle exactly at occupied voxels
  std::vector<std::uint8_t> state;
};

Fine fineOf(const std::string& path) {
  octomap::OcTree tree(0.1);
  EXPECT_TRUE(tree.readBinary(path));
  Fine f;
  f.occ = skyplan::gridFromOcTree(tree, UnknownPolicy::Free);
  const VoxelGrid u = skyplan::gridFromOcTree(tree, UnknownPolicy::Obstacle);
  f.state.resize(f.occ.size());
  for (std::size_t i = 0; i < f.occ.size(); ++i)
    f.state[i] = f.occ.at(i) == Voxel::Obstacle ? 1 : u.at(i) == Voxel::Obstacle ? 2 : 0;
  return f;
}

/// Cells of side p/m file voxels: cell c overlaps voxel i (open boxes) when
/// i m < (c + 1) p and (i + 1) m > c p; a cell reaching past n voxels is partly outside.
VoxelGrid reference(const Fine& f, double R, long long p, long long m, UnknownPolicy unknown) {
  const int nf[3] = {f.occ.nx(), f.occ.ny(), f.occ.nz()};
  int N[3];
  std::vector<std::vector<int>> over[3];
  std::vector<bool> outside[3];
  for (int a = 0; a < 3; ++a) {
    N[a] = 0;
    while (static_cast<long long>(N[a]) * p < nf[a] * m) ++N[a];
    over[a].resize(std::size_t(N[a]));
    outside[a].resize(std::size_t(N[a]));
    for (int c = 0; c < N[a]; ++c) {
      for (int i = 0; i < nf[a]; ++i)
        if (i * m < (c + 1) * p && (i + 1) * m > c * p) over[a][std::size_t(c)].push_back(i);
      outside[a][std::size_t(c)] = (c + 1) * p > nf[a] * m;
    }
  }
  VoxelGrid g(N[0], N[1], N[2], R, f.occ.origin());
  const bool uo = unknown == UnknownPolicy::Obstacle;
  for (int k = 0; k < N[2]; ++k)
    for (int j = 0; j < N[1]; ++j)
      for (int i = 0; i < N[0]; ++i) {
        bool obstacle = uo && (outside[0][std::size_t(i)] || outside[1][std::size_t(j)] || outside[2][std::size_t(k)]);
        for (int z : over[2][std::size_t(k)])
          for (int y : over[1][std::size_t(j)])
            for (int x : over[0][std::size_t(i)]) {
              const std::uint8_t s = f.state[f.occ.index(x, y, z)];
              if (s == 1 || (uo && s == 2)) obstacle = true;
            }
        if (obstacle) g.set(i, j, k, Voxel::Obstacle);
      }
  return g;
}

skyplan::OctoMapScan load(const std::string& path, double R, UnknownPolicy unknown) {
  skyplan::OctoMapLoadOptions o;
  o.unknown = unknown;
  o.resolution = R;
  return skyplan::loadOctoMap(path, o);
}

struct Ratio {
  double r, R;
  long long p, m;  // R = (p / m) r
};
const Ratio kRatios[] = {{0.08, 0.2, 5, 2}, {0.05, 0.3, 6, 1}, {0.05, 0.2, 4, 1}, {0.1, 0.2, 2, 1},
                         {0.1, 0.8, 8, 1},  {0.05, 0.15, 3, 1}, {0.08, 0.12, 3, 2}, {0.1, 0.1, 1, 1},
                         {0.2, 0.1, 1, 2},  {0.2, 0.15, 3, 4},  {0.03, 0.07, 7, 3}};

}  // namespace

TEST(OctoMapResample, RandomTreesMatchTheBruteForceRule) {
  int trees = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    for (const Ratio& q : kRatios) {
      RandomTree t(seed * 977u + std::uint32_t(q.p * 31 + q.m), 10 + int(seed % 2), seed % 3 == 0);
      const std::string path = tmp("rand.bt");
      writeFile(path, t.bt(q.r));
      const Fine f = fineOf(path);
      for (UnknownPolicy u : {UnknownPolicy::Obstacle, UnknownPolicy::Free}) {
        const auto scan = load(path, q.R, u);
        const VoxelGrid want = reference(f, q.R, q.p, q.m, u);
        ASSERT_EQ(scan.grid.nx(), want.nx()) << seed << " " << q.R;
        ASSERT_EQ(scan.grid.ny(), want.ny());
        ASSERT_EQ(scan.grid.nz(), want.nz());
        EXPECT_EQ(scan.grid.origin(), f.occ.origin());
        EXPECT_DOUBLE_EQ(scan.grid.resolution(), q.p == q.m ? q.r : q.R);
        EXPECT_DOUBLE_EQ(scan.file_resolution, q.r);
        std::size_t diff = 0;
        for (std::size_t i = 0; i < want.size(); ++i) diff += scan.grid.at(i) != want.at(i) ? 1 : 0;
        ASSERT_EQ(diff, 0u) << "seed " << seed << ", " << q.r << " -> " << q.R << ", unknown "
                            << (u == UnknownPolicy::Obstacle ? "obstacle" : "free");
        // The same tree through the .ot encoding (OctoMap writes it) gives the same grid.
        if (seed % 4 == 0) {
          octomap::OcTree tree(0.1);
          ASSERT_TRUE(tree.readBinary(path));
          ASSERT_TRUE(tree.write(tmp("rand.ot")));
          EXPECT_TRUE(load(tmp("rand.ot"), q.R, u).grid == scan.grid);
        }
      }
      ++trees;
    }
  }
  EXPECT_EQ(trees, 12 * int(sizeof kRatios / sizeof kRatios[0]));
}

TEST(OctoMapResample, RandomGridsWrittenAsTreesMatchTheBruteForceRule) {
  // Grids with every cell known (writeBt: obstacles occupied, the rest free, outside unknown) at
  // random offsets on the key lattice, so that octree nodes straddle the grid's faces: the part
  // of such a node outside the grid is unknown and must not mark the cell inside.
  std::mt19937 rng(11);
  for (int round = 0; round < 8; ++round) {
    for (const Ratio& q : kRatios) {
      std::uniform_int_distribution<int> size(3, 30), off(-40, 40);
      VoxelGrid g(size(rng), size(rng), size(rng), q.r,
                  Eigen::Vector3d(off(rng) * q.r, off(rng) * q.r, off(rng) * q.r));
      std::bernoulli_distribution obstacle(round % 2 == 0 ? 0.01 : 0.1);
      for (std::size_t i = 0; i < g.size(); ++i)
        if (obstacle(rng)) g.set(i, Voxel::Obstacle);
      const std::string path = tmp("grid.bt");
      skyplan::writeBt(g, path, false);
      const Fine f = fineOf(path);
      ASSERT_EQ(f.occ.nx(), g.nx());
      for (UnknownPolicy u : {UnknownPolicy::Obstacle, UnknownPolicy::Free}) {
        const auto scan = load(path, q.R, u);
        EXPECT_TRUE(scan.grid == reference(f, q.R, q.p, q.m, u))
            << "round " << round << ", " << q.r << " -> " << q.R << ", unknown "
            << (u == UnknownPolicy::Obstacle ? "obstacle" : "free");
      }
    }
  }
}

TEST(OctoMapResample, TheRuleCanFail) {
  // The reference is not vacuous: with the open-box rule a single occupied voxel on a cell
  // boundary marks one cell (a closed-box rule would mark two), and a free tree stays free.
  // One occupied voxel at key (2^15 + 4, 2^15, 2^15) among free siblings, r = 0.05, R = 0.2.
  octomap::OcTree tree(0.05);
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 4; ++z) tree.updateNode(octomap::OcTreeKey(32768 + x, 32768 + y, 32768 + z), x == 4 && y == 0 && z == 0);
  ASSERT_TRUE(tree.writeBinary(tmp("one.bt")));
  const auto scan = load(tmp("one.bt"), 0.2, UnknownPolicy::Obstacle);
  ASSERT_EQ(scan.grid.nx(), 2);
  ASSERT_EQ(scan.grid.ny(), 1);
  EXPECT_EQ(scan.grid.at(0, 0, 0), Voxel::Free);
  EXPECT_EQ(scan.grid.at(1, 0, 0), Voxel::Obstacle);
  // At 0.15 (3 voxels) the voxel x = 4 lies in cell 1 = [3, 6); cell 2 = [6, 9) reaches past the
  // known box [0, 8): obstacle only with unknown = obstacle.
  const auto s3 = load(tmp("one.bt"), 0.15, UnknownPolicy::Free);
  ASSERT_EQ(s3.grid.nx(), 3);
  EXPECT_EQ(s3.grid.at(0, 0, 0), Voxel::Free);
  EXPECT_EQ(s3.grid.at(1, 0, 0), Voxel::Obstacle);
  EXPECT_EQ(s3.grid.at(2, 0, 0), Voxel::Free);
  EXPECT_EQ(load(tmp("one.bt"), 0.15, UnknownPolicy::Obstacle).grid.at(2, 0, 0), Voxel::Obstacle);
}

TEST(OctoMapResample, PointsInOccupiedOrUnknownSpaceAreNeverFree) {
  std::mt19937 rng(7);
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    for (const Ratio& q : kRatios) {
      RandomTree t(seed * 131u + std::uint32_t(q.p), 10);
      const std::string path = tmp("prop.bt");
      writeFile(path, t.bt(q.r));
      octomap::OcTree tree(0.1);
      ASSERT_TRUE(tree.readBinary(path));
      const double r = tree.getResolution();
      const auto u = load(path, q.R, UnknownPolicy::Obstacle).grid;
      const auto f = load(path, q.R, UnknownPolicy::Free).grid;
      // Key-space coordinates, continuous: world = (key - 2^15) r.
      auto world = [&](double kx, double ky, double kz) {
        return Eigen::Vector3d((kx - 32768) * r, (ky - 32768) * r, (kz - 32768) * r);
      };
      // Away from every lattice face (fine and coarse) so that rounding cannot move a point.
      const Eigen::Vector3d o = (u.origin() / r).array() + 32768.0;  // the bounding box's lowest key
      auto away = [](double x) { return x - std::floor(x) > 1e-4 && x - std::floor(x) < 1 - 1e-4; };
      auto clear = [&](double k, int a) { return away(k) && away((k - o[a]) * double(q.m) / double(q.p)); };
      auto clear3 = [&](double x, double y, double z) { return clear(x, 0) && clear(y, 1) && clear(z, 2); };
      std::uniform_real_distribution<double> U(0, 1);
      std::size_t checked = 0;
      for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
        if (!tree.isNodeOccupied(*it)) continue;
        const auto key = it.getIndexKey();
        const double s = double(1 << (16 - it.getDepth()));
        for (int n = 0; n < 3; ++n) {
          const double kx = key[0] + U(rng) * s, ky = key[1] + U(rng) * s, kz = key[2] + U(rng) * s;
          if (!clear3(kx, ky, kz)) continue;
          const Eigen::Vector3d p = world(kx, ky, kz);
          ASSERT_TRUE(u.contains(p));
          ASSERT_NE(u.atPoint(p), Voxel::Free) << "seed " << seed << " R " << q.R;
          ASSERT_NE(f.atPoint(p), Voxel::Free) << "seed " << seed << " R " << q.R;
          ++checked;
        }
      }
      // Unknown space inside the known bounding box.
      const Eigen::Vector3d lo = o;
      const Eigen::Vector3d hi = lo + Eigen::Vector3d(u.nx(), u.ny(), u.nz()) * (q.R / r);
      for (int n = 0; n < 3000; ++n) {
        const double kx = lo.x() + U(rng) * (hi.x() - lo.x()), ky = lo.y() + U(rng) * (hi.y() - lo.y()),
                     kz = lo.z() + U(rng) * (hi.z() - lo.z());
        if (!clear3(kx, ky, kz)) continue;
        const Eigen::Vector3d p = world(kx, ky, kz);
        if (!u.contains(p)) continue;
        const auto* node = tree.search(octomap::OcTreeKey(octomap::key_type(kx), octomap::key_type(ky), octomap::key_type(kz)));
        if (node == nullptr) {
          ASSERT_NE(u.atPoint(p), Voxel::Free) << "unknown point, seed " << seed << " R " << q.R;
          ++checked;
        }
      }
      EXPECT_GT(checked, 50u);
    }
  }
}

TEST(OctoMapResample, OwnResolutionIsTheOcTreePathBitForBit) {
  for (const char* file : {"geb079.bt", "mbzirc_challenge3.bt"}) {
    octomap::OcTree tree(0.1);
    ASSERT_TRUE(tree.readBinary(data(file)));
    for (UnknownPolicy u : {UnknownPolicy::Obstacle, UnknownPolicy::Free}) {
      const VoxelGrid old = skyplan::gridFromOcTree(tree, u);
      EXPECT_TRUE(skyplan::readOctoMap(data(file), u) == old) << file;
      // Asking for the file's own resolution is the same as not asking.
      const auto scan = load(data(file), tree.getResolution(), u);
      EXPECT_TRUE(scan.grid == old) << file;
      EXPECT_EQ(scan.resolution, scan.file_resolution);
    }
  }
}

TEST(OctoMapResample, RealScansMatchTheBruteForceRule) {
  // geb079 (8 cm) at 20 cm: a ratio of 5/2; mbzirc (20 cm) at 40 cm and 30 cm.
  const struct {
    const char* file;
    double R;
    long long p, m;
  } cases[] = {{"geb079.bt", 0.2, 5, 2}, {"mbzirc_challenge3.bt", 0.4, 2, 1}, {"mbzirc_challenge3.bt", 0.3, 3, 2}};
  for (const auto& c : cases) {
    const Fine f = fineOf(data(c.file));
    for (UnknownPolicy u : {UnknownPolicy::Obstacle, UnknownPolicy::Free}) {
      const auto scan = load(data(c.file), c.R, u);
      EXPECT_TRUE(scan.grid == reference(f, c.R, c.p, c.m, u)) << c.file << " at " << c.R;
      EXPECT_LT(scan.grid.size(), f.occ.size());
      EXPECT_GT(scan.grid.counts().obstacle, 0u);
      EXPECT_GT(scan.grid.counts().free, 0u);
    }
  }
}

TEST(OctoMapResample, FinerThanTheFileUpsamples) {
  const VoxelGrid g = skyplan::readOctoMap(data("mbzirc_challenge3.bt"), UnknownPolicy::Obstacle);
  const auto fine = load(data("mbzirc_challenge3.bt"), 0.1, UnknownPolicy::Obstacle);
  ASSERT_EQ(fine.grid.nx(), 2 * g.nx());
  ASSERT_EQ(fine.grid.nz(), 2 * g.nz());
  EXPECT_EQ(fine.grid.origin(), g.origin());
  for (int k = 0; k < fine.grid.nz(); ++k)
    for (int j = 0; j < fine.grid.ny(); ++j)
      for (int i = 0; i < fine.grid.nx(); ++i) ASSERT_EQ(fine.grid.at(i, j, k), g.at(i / 2, j / 2, k / 2));
}

TEST(OctoMapResample, MemoryBoundRefusesBeforeAllocationWithTheSizeNeeded) {
  skyplan::OctoMapLoadOptions o;
  o.mem_limit_mb = 5;  // mbzirc at 0.2 m: 341 x 241 x 101 = 8.3 M voxels
  expectError([&] { skyplan::loadOctoMap(data("mbzirc_challenge3.bt"), o); },
              {"mbzirc_challenge3.bt", "needs about", "MB", "map.mem_limit = 5 MB", "voxels"});
  // At 0.4 m it fits; the estimate is the file plus a byte per voxel.
  o.resolution = 0.4;
  const auto scan = skyplan::loadOctoMap(data("mbzirc_challenge3.bt"), o);
  EXPECT_LE(scan.needed_bytes, 5e6);
  EXPECT_GE(scan.needed_bytes, double(scan.grid.size()));
  // The safety buffer's transform counts: 1 m at 0.4 m is 2.5 cells, one more byte per voxel.
  o.buffer_m = 1.0;
  EXPECT_NEAR(skyplan::loadOctoMap(data("mbzirc_challenge3.bt"), o).needed_bytes,
              scan.needed_bytes + double(scan.grid.size()), 1.0);
  // A file larger than the whole limit is refused before it is read.
  o.mem_limit_mb = 0.1;
  expectError([&] { skyplan::loadOctoMap(data("mbzirc_challenge3.bt"), o); },
              {"mbzirc_challenge3.bt", "reading it needs at least 0.16 MB", "map.mem_limit = 0.1 MB"});
}

TEST(OctoMapResample, ResolutionThatIsNoSimpleFractionOrTooFineIsRefused) {
  expectError([] { load(data("mbzirc_challenge3.bt"), 0.2 * 1.0000001, UnknownPolicy::Obstacle); },
              {"mbzirc_challenge3.bt", "simple fraction", "0.2 m"});
  // So fine that no grid can hold it (over 2^34 voxels): refused with what to do.
  expectError([] { load(data("mbzirc_challenge3.bt"), 0.001, UnknownPolicy::Obstacle); },
              {"mbzirc_challenge3.bt", "68200 x 48200 x 20200", "2^34", "coarser map.resolution"});
}

TEST(OctoMapResample, BuildMapHonoursTheConfigAndSaysTheResolution) {
  const std::string cfg = tmp("r04.cfg");
  writeFile(cfg, "[map]\nsource = " + data("mbzirc_challenge3.bt") + "\nresolution = 0.4\nbuffer = 0\n");
  auto mc = skyplan::parseMapConfig(skyplan::ConfigFile::load(cfg));
  EXPECT_TRUE(mc.resolution_given);
  const auto map = skyplan::buildMap(mc);
  EXPECT_DOUBLE_EQ(map.grid.resolution(), 0.4);
  EXPECT_TRUE(map.grid == load(data("mbzirc_challenge3.bt"), 0.4, UnknownPolicy::Obstacle).grid);
  EXPECT_NE(map.description.find("file resolution 0.2 m"), std::string::npos) << map.description;
  EXPECT_NE(map.description.find("resampled conservatively to 0.4 m"), std::string::npos) << map.description;
  // Without the key: the file's own resolution, as before.
  writeFile(cfg, "[map]\nsource = " + data("mbzirc_challenge3.bt") + "\nbuffer = 0\n");
  mc = skyplan::parseMapConfig(skyplan::ConfigFile::load(cfg));
  EXPECT_FALSE(mc.resolution_given);
  const auto own = skyplan::buildMap(mc);
  EXPECT_TRUE(own.grid == skyplan::readOctoMap(data("mbzirc_challenge3.bt"), UnknownPolicy::Obstacle));
  EXPECT_NE(own.description.find("own resolution"), std::string::npos) << own.description;
  // mem_limit covers the load: refused with the file and the MB needed.
  writeFile(cfg, "[map]\nsource = " + data("mbzirc_challenge3.bt") + "\nmem_limit = 10\n");
  mc = skyplan::parseMapConfig(skyplan::ConfigFile::load(cfg));
  expectError([&] { skyplan::buildMap(mc); }, {"mbzirc_challenge3.bt", "needs about", "mem_limit = 10 MB"});
}

TEST(OctoMapResample, StampedOtLoads) {
  octomap::OcTreeStamped tree(0.25);
  for (double x = 0.125; x < 2.0; x += 0.25)
    for (double y = 0.125; y < 1.0; y += 0.25)
      for (double z = 0.125; z < 1.0; z += 0.25) tree.updateNode(octomap::point3d(float(x), float(y), float(z)), x < 1.0);
  ASSERT_TRUE(tree.write(tmp("stamped.ot")));
  const auto scan = load(tmp("stamped.ot"), 0.5, UnknownPolicy::Obstacle);
  EXPECT_EQ(scan.tree_type, "OcTreeStamped");
  ASSERT_EQ(scan.grid.nx(), 4);
  ASSERT_EQ(scan.grid.ny(), 2);
  EXPECT_EQ(scan.grid.counts().obstacle, 2u * 2u * 2u);
  EXPECT_EQ(scan.grid.counts().free, 2u * 2u * 2u);
  EXPECT_EQ(scan.grid.at(0, 0, 0), Voxel::Obstacle);
  EXPECT_EQ(scan.grid.at(3, 1, 1), Voxel::Free);
}
