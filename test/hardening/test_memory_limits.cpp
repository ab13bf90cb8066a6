// Memory limits: a map whose voxel count would exceed map.mem_limit is refused before anything
// is allocated, with the size it would need. Each case claims far more memory than this machine
// has (terabytes), so an allocation attempt would throw std::bad_alloc or exhaust memory; the
// test also checks the peak RSS hardly moved.
#include "HardeningUtil.h"

#include "skyplan/io/MovingAiIO.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <string>

namespace skyplan {
namespace {

using namespace hardening;

long peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;  // kilobytes on Linux
}

MapConfig fromText(const std::string& text, const std::string& name) {
  return parseMapConfig(ConfigFile::parse(text, tmp(name)));
}

TEST(MemoryLimits, DefaultLimitIsWellInsideThisMachine) {
  // 8 GB default (docs/formats.md); the build machine has 23 GB and the tests run in parallel.
  EXPECT_LE(MapConfig{}.mem_limit_mb, 8192.0);
}

TEST(MemoryLimits, GeneratedMapOverTheLimitIsRefusedByTheConfigWithItsSize) {
  const long before = peakRssMb();
  // 10000 x 10000 x 100 = 1e10 voxels (under the 2^34 guard of VoxelGrid): tens of GB, over the
  // default 8 GB limit.
  expectThrowWith<ConfigError>([&] { fromText("[map]\nsize = 10000 10000 100\n", "gen.cfg"); },
                               {"gen.cfg:2", "MB", "mem_limit"});
  // 2e11 voxels: over the absolute guard, refused with the voxel count.
  expectThrowWith<ConfigError>([&] { fromText("[map]\nsize = 20000 20000 500\n", "gen0.cfg"); },
                               {"gen0.cfg:2", "2e+11 voxels", "2^34"});
  // Within the default but over a lowered limit.
  expectThrowWith<ConfigError>(
      [&] { fromText("[map]\nsize = 1000 1000 100\nmem_limit = 10\n", "gen2.cfg"); },
      {"gen2.cfg:2", "MB", "mem_limit = 10"});
  EXPECT_LT(peakRssMb() - before, 100);
}

TEST(MemoryLimits, BuildMapChecksTheLimitItself) {
  // A MapConfig filled in by code (no config file): buildMap refuses it before allocating.
  MapConfig mc;
  mc.nx = 20000, mc.ny = 20000, mc.nz = 500;
  const long before = peakRssMb();
  expectThrowWith<std::exception>([&] { buildMap(mc); }, {"mem_limit"}, "generated");
  EXPECT_LT(peakRssMb() - before, 100);
}

TEST(MemoryLimits, MovingAiHeaderOverTheLimitIsRefused) {
  const std::string p = write("huge_limit.3dmap", "voxel 100000 100000 1000\n1 1 1\n");
  const long before = peakRssMb();
  MapConfig mc = fromText("[map]\nsource = hardening_huge_limit.3dmap\n", "mai.cfg");
  expectThrowWith<MapError>([&] { buildMap(mc); }, {p}, "3dmap default limit");
  // Small enough for the reader's own cap, over a lowered mem_limit.
  write("mid_limit.3dmap", "voxel 1000 1000 100\n1 1 1\n");
  mc = fromText("[map]\nsource = hardening_mid_limit.3dmap\nmem_limit = 20\n", "mai2.cfg");
  expectThrowWith<MapError>([&] { buildMap(mc); }, {"hardening_mid_limit.3dmap"}, "3dmap mem_limit");
  EXPECT_LT(peakRssMb() - before, 100);
}

TEST(MemoryLimits, OctreeOverTheLimitIsRefusedWithItsSize) {
  // geb079.bt is a real scan; at a 1 MB limit its bounding grid does not fit.
  MapConfig mc = fromText("[map]\nsource = " + data("geb079.bt") + "\nmem_limit = 1\n", "bt.cfg");
  expectThrowWith<MapError>([&] { buildMap(mc); }, {"geb079.bt", "voxels", "mem_limit"}, "bt");
  // The reader's own cap.
  expectThrowWith<MapError>([&] { readOctoMap(data("geb079.bt"), UnknownPolicy::Obstacle, 1000); },
                            {"geb079.bt", "voxels"}, "readOctoMap cap");
}

TEST(MemoryLimits, AbsurdGridIsAGridErrorNotAnAllocation) {
  EXPECT_THROW(VoxelGrid(1 << 20, 1 << 20, 1 << 10, 1.0), GridError);  // 2^50 voxels
}

}  // namespace
}  // namespace skyplan
