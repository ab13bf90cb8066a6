// `skyplan probe` and `skyplan plan --snap R`: the built binary on data/city25.cfg and an
// OctoMap scan, bad input, and the nearest free point against a brute force on random maps
// (PointQuery.h directly, and through the binary).
#include "common/TestUtil.h"
#include "PointQuery.h"

#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>

using skyplan::CellIndex;
using skyplan::Voxel;
using skyplan::VoxelGrid;

namespace {

using skyplan::testutil::CliRun;
using skyplan::testutil::writeFile;

/// Runs the tool; stdout only (JSON) or stdout and stderr merged.
CliRun run(const std::string& args, bool merge_stderr = true) {
  return skyplan::testutil::runCommand(std::string(SKYPLAN_TOOL) + " " + args +
                                       (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

const std::string kData = SKYPLAN_DATA_DIR;

std::string tmp(const std::string& name) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return std::string(SKYPLAN_BINARY_DIR) + "/test_cmd_probe_" + test + "_" + name;
}

std::string arg(const Eigen::Vector3d& p) {
  char b[96];
  std::snprintf(b, sizeof b, "%.17g %.17g %.17g", p.x(), p.y(), p.z());
  return b;
}

Eigen::Vector3d vec(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

skyplan::UrbanMap configMap(const std::string& file) {
  const skyplan::ConfigFile cfg = skyplan::ConfigFile::load(file);
  return skyplan::buildConfigMap(skyplan::parseMapConfig(cfg), skyplan::parseProblemConfig(cfg));
}

/// The nearest Free cell centre within max_distance of p over every cell (index order, strictly
/// closer wins: the lowest index among equally near ones).
skyplan_app::NearestFree bruteNearestFree(const VoxelGrid& g, const Eigen::Vector3d& p,
                                          double max_distance = std::numeric_limits<double>::infinity()) {
  skyplan_app::NearestFree best;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        if (g.at(i, j, k) != Voxel::Free) continue;
        const double d = (g.cellCenter(i, j, k) - p).norm();
        if (d <= max_distance && d < best.distance) {
          best.found = true;
          best.cell = {i, j, k};
          best.point = g.cellCenter(i, j, k);
          best.distance = d;
        }
      }
  return best;
}

/// The centre of the first cell of class v at height index k (or any height when k < 0).
bool firstCell(const VoxelGrid& g, Voxel v, int k, Eigen::Vector3d& out) {
  for (int kk = 0; kk < g.nz(); ++kk) {
    if (k >= 0 && kk != k) continue;
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        if (g.at(i, j, kk) == v) {
          out = g.cellCenter(i, j, kk);
          return true;
        }
  }
  return false;
}

/// probe --json on p, checked against the map built here: cell, class, clearance, nearest free.
nlohmann::json probeAndCheck(const std::string& cfg, const skyplan::UrbanMap& map,
                             const Eigen::Vector3d& p, const char* expected_class,
                             const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  SCOPED_TRACE(std::string(expected_class) + " at " + arg(p));
  const CliRun r = run("probe --config " + cfg + " --point " + arg(p) + " --json", false);
  EXPECT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const VoxelGrid& g = map.grid;
  const Eigen::Vector3d w = p + shift;
  EXPECT_EQ(j["class"], expected_class);
  EXPECT_EQ(vec(j["world"]), w);
  const CellIndex c = g.worldToCell(w);
  EXPECT_EQ(j["cell"], nlohmann::json::array({c.i, c.j, c.k}));
  if (std::string(expected_class) == "outside") {
    EXPECT_TRUE(j["clearance"].is_null());
  } else {
    EXPECT_EQ(j["clearance"].get<double>(), skyplan::DistanceField(g).distance(w));
  }
  const auto brute = bruteNearestFree(g, w);
  if (!brute.found) {
    EXPECT_TRUE(j["nearest_free"].is_null());
  } else {
    EXPECT_EQ(vec(j["nearest_free"]["world"]), brute.point);
    EXPECT_EQ(vec(j["nearest_free"]["point"]), brute.point - shift);
    EXPECT_EQ(j["nearest_free"]["distance"].get<double>(), brute.distance);
    EXPECT_EQ(g.atPoint(brute.point), Voxel::Free);
  }
  return j;
}

}  // namespace

TEST(SkyplanProbe, City25FreeBufferObstacleOutside) {
  const std::string cfg = kData + "/city25.cfg";
  const auto map = configMap(cfg);
  const VoxelGrid& g = map.grid;
  const auto& b = map.buildings.at(0);
  const Eigen::Vector3d obstacle(std::floor((b.x0 + b.x1) / 2) + 0.5, std::floor((b.y0 + b.y1) / 2) + 0.5, 1.5);
  ASSERT_EQ(g.atPoint(obstacle), Voxel::Obstacle);
  Eigen::Vector3d buffer;
  ASSERT_TRUE(firstCell(g, Voxel::Buffer, 1, buffer));
  auto j = probeAndCheck(cfg, map, {5.5, 5.5, 1.5}, "free");
  EXPECT_EQ(j["nearest_free"]["distance"], 0.0);  // its own cell's centre
  EXPECT_GT(j["clearance"].get<double>(), 1.0);
  j = probeAndCheck(cfg, map, obstacle, "obstacle");
  EXPECT_EQ(j["clearance"], 0.0);
  EXPECT_GT(j["nearest_free"]["distance"].get<double>(), 1.0);
  j = probeAndCheck(cfg, map, buffer + Eigen::Vector3d(0.2, -0.3, 0.1), "buffer");
  EXPECT_GT(j["clearance"].get<double>(), 0.0);
  EXPECT_LE(j["clearance"].get<double>(), map.config.buffer + 1e-9);
  // Negative numbers are values, not options; outside is an answer (exit 0).
  j = probeAndCheck(cfg, map, {-7.5, -8, 3}, "outside");
  EXPECT_EQ(j["nearest_free"]["cell"], nlohmann::json::array({0, 0, 2}));
  probeAndCheck(cfg, map, {50, 50, 25}, "outside");

  // The text form.
  const CliRun t = run("probe --config " + cfg + " --point " + arg(obstacle));
  EXPECT_EQ(t.rc, 0);
  EXPECT_NE(t.out.find("class:      obstacle"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("clearance:  0 m"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("nearest free point: ("), std::string::npos) << t.out;
  const CliRun o = run("probe --config " + cfg + " --point -7.5 -8 3");
  EXPECT_EQ(o.rc, 0);
  EXPECT_NE(o.out.find("outside the map (0, 0, 0) - (100, 100, 20)"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("class:      outside"), std::string::npos) << o.out;
}

TEST(SkyplanProbe, OctoMapScanInBothFrames) {
  const std::string bt = kData + "/geb079.bt";
  const std::string cfg = writeFile(tmp("scan.cfg"),
                                    "[map]\nsource = " + bt + "\nunknown = free\nbuffer = 0.16\n");
  const auto map = configMap(cfg);
  const VoxelGrid& g = map.grid;
  ASSERT_LT(g.origin().x(), 0.0);  // the scan's frame has negative coordinates
  Eigen::Vector3d free_p, buffer_p, obstacle_p;
  ASSERT_TRUE(firstCell(g, Voxel::Free, 10, free_p));
  ASSERT_TRUE(firstCell(g, Voxel::Buffer, 10, buffer_p));
  ASSERT_TRUE(firstCell(g, Voxel::Obstacle, 10, obstacle_p));
  probeAndCheck(cfg, map, free_p, "free");
  probeAndCheck(cfg, map, buffer_p, "buffer");
  const auto j = probeAndCheck(cfg, map, obstacle_p, "obstacle");
  EXPECT_EQ(j["frame"], "source");
  probeAndCheck(cfg, map, {-7.5, -8, 3}, "outside");
  probeAndCheck(cfg, map, g.maxCorner(), "outside");

  // problem.frame = map: the point and the nearest free point are offsets from the origin.
  const std::string local = writeFile(
      tmp("local.cfg"), "[problem]\nframe = map\n[map]\nsource = " + bt + "\nunknown = free\nbuffer = 0.16\n");
  const auto jl = probeAndCheck(local, map, obstacle_p - g.origin(), "obstacle", g.origin());
  EXPECT_EQ(jl["frame"], "map");

  // Unknown space as obstacle and a 1 m buffer leave no free cell: said, exit 0.
  const std::string closed = writeFile(tmp("closed.cfg"), "[map]\nsource = " + bt + "\n");
  const CliRun r = run("probe --config " + closed + " --point " + arg(free_p));
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("nearest free point: none"), std::string::npos) << r.out;
  const CliRun rj = run("probe --config " + closed + " --point " + arg(free_p) + " --json", false);
  EXPECT_TRUE(nlohmann::json::parse(rj.out)["nearest_free"].is_null()) << rj.out;
}

TEST(SkyplanProbe, BadInputIsAUsageError) {
  const std::string c = "probe --config " + kData + "/city25.cfg";
  for (const std::string& bad : {c, c + " --point", c + " --point 1 2", c + " --point 1 2 3 4",
                                 c + " --point 1 2 nan", c + " --point 1 inf 2", c + " --point a b c",
                                 c + " --point 1 2 3 stray", c + " --point 1 2 3 --frobnicate",
                                 std::string("probe --point 1 2 3")}) {
    const CliRun r = run(bad);
    EXPECT_EQ(r.rc, 2) << bad << "\n" << r.out;
    EXPECT_NE(r.out.find("skyplan probe"), std::string::npos) << r.out;
  }
  CliRun r = run(c + " --point 1 2");
  EXPECT_NE(r.out.find("--point takes three numbers X Y Z, got 2"), std::string::npos) << r.out;
  r = run(c + " --point 1 2 nan");
  EXPECT_NE(r.out.find("finite"), std::string::npos) << r.out;
  r = run("probe --config /nonexistent/p.cfg --point 1 2 3");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("/nonexistent/p.cfg"), std::string::npos) << r.out;
  r = run("probe --help");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("outside"), std::string::npos);
  r = run("probe -h");
  EXPECT_EQ(r.rc, 0);
}

TEST(SkyplanSnap, MovesABlockedStartOrGoalAndReportsIt) {
  const std::string cfg = kData + "/city25.cfg";
  const auto map = configMap(cfg);
  const VoxelGrid& g = map.grid;
  const auto& b = map.buildings.at(0);
  const Eigen::Vector3d inside(std::floor((b.x0 + b.x1) / 2) + 0.5, std::floor((b.y0 + b.y1) / 2) + 0.5, 1.5);
  ASSERT_EQ(g.atPoint(inside), Voxel::Obstacle);
  const auto brute = bruteNearestFree(g, inside, 10.0);
  ASSERT_TRUE(brute.found);
  const std::string plan = "plan --config " + cfg + " --preset fast";
  for (const char* what : {"start", "goal"}) {
    SCOPED_TRACE(what);
    const CliRun r = run(plan + " --" + what + " " + arg(inside) + " --snap 10 --json", false);
    ASSERT_EQ(r.rc, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_EQ(j["snap_radius"], 10.0);
    ASSERT_TRUE(j["snapped"].contains(what)) << j["snapped"];
    EXPECT_EQ(j["snapped"].size(), 1u);
    const auto& s = j["snapped"][what];
    EXPECT_EQ(vec(s["from"]), inside);
    EXPECT_EQ(vec(s["to"]), brute.point);
    EXPECT_EQ(s["distance"].get<double>(), brute.distance);
    EXPECT_EQ(g.atPoint(vec(s["to"])), Voxel::Free);
    EXPECT_EQ(j[what], s["to"]);
    EXPECT_EQ(std::string(what) == "start" ? j["waypoints"].front() : j["waypoints"].back(), s["to"]);
  }
  const CliRun t = run(plan + " --start " + arg(inside) + " --snap 10");
  EXPECT_EQ(t.rc, 0) << t.out;
  char line[200];
  std::snprintf(line, sizeof line, "start snapped from (%.6g, %.6g, %.6g) to (%.6g, %.6g, %.6g), %.6g m",
                inside.x(), inside.y(), inside.z(), brute.point.x(), brute.point.y(), brute.point.z(),
                brute.distance);
  EXPECT_NE(t.out.find(line), std::string::npos) << line << "\n" << t.out;
  EXPECT_NE(t.out.find("status: solved"), std::string::npos) << t.out;

  // Free points stay; a point in the buffer moves to a free cell.
  auto j = nlohmann::json::parse(run(plan + " --snap 3 --json", false).out);
  EXPECT_TRUE(j["snapped"].empty());
  EXPECT_EQ(j["start"], nlohmann::json::array({5.5, 5.5, 1.5}));
  Eigen::Vector3d buffer;
  ASSERT_TRUE(firstCell(g, Voxel::Buffer, 1, buffer));
  j = nlohmann::json::parse(run(plan + " --start " + arg(buffer) + " --snap 3 --json", false).out);
  ASSERT_TRUE(j["snapped"].contains("start")) << j.dump();
  EXPECT_EQ(g.atPoint(vec(j["snapped"]["start"]["to"])), Voxel::Free);
  // Without --snap nothing changes: no snapped key, the buffer start plans with a warning.
  const CliRun plain = run(plan + " --start " + arg(buffer) + " --json", false);
  j = nlohmann::json::parse(plain.out);
  EXPECT_FALSE(j.contains("snapped"));
  EXPECT_EQ(vec(j["start"]), buffer);

  // Negative numbers are values: an outside start is refused as outside, then snapped in.
  CliRun r = run(plan + " --start -7.5 -8 3");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("outside the map"), std::string::npos) << r.out;
  r = run(plan + " --start -7.5 -8 3 --snap 20 --json", false);
  ASSERT_EQ(r.rc, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["snapped"]["start"]["from"], nlohmann::json::array({-7.5, -8.0, 3.0}));
  EXPECT_EQ(vec(j["snapped"]["start"]["to"]), bruteNearestFree(g, {-7.5, -8, 3}).point);
}

TEST(SkyplanSnap, TooSmallARadiusFailsClearly) {
  const std::string cfg = kData + "/city25.cfg";
  const auto map = configMap(cfg);
  const auto& b = map.buildings.at(0);
  const Eigen::Vector3d inside(std::floor((b.x0 + b.x1) / 2) + 0.5, std::floor((b.y0 + b.y1) / 2) + 0.5, 1.5);
  const auto brute = bruteNearestFree(map.grid, inside);
  ASSERT_TRUE(brute.found);
  const double small = std::floor(brute.distance * 100.0) / 100.0 - 0.01;  // just short of it
  char rs[32];
  std::snprintf(rs, sizeof rs, "%g", small);
  const std::string plan = "plan --config " + cfg + " --start " + arg(inside) + " --snap " + rs;
  CliRun r = run(plan);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("lies inside an obstacle"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::string("no free cell centre lies within --snap ") + rs + " m"),
            std::string::npos)
      << r.out;
  r = run(plan + " --json", false);
  EXPECT_EQ(r.rc, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "invalid_start");
  EXPECT_TRUE(j["snapped"].empty());
  r = run("plan --config " + cfg + " --goal " + arg(inside) + " --snap 0");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("goal"), std::string::npos);
  EXPECT_NE(r.out.find("--snap 0 m"), std::string::npos) << r.out;
  // Bad radii are usage errors.
  for (const char* bad : {"-1", "nan", "inf", "abc", "-0.5", ""}) {
    r = run("plan --config " + cfg + " --snap " + bad);
    EXPECT_EQ(r.rc, 2) << bad << "\n" << r.out;
  }
  r = run("plan --config " + cfg + " --snap -1");
  EXPECT_NE(r.out.find("--snap R must be a finite number of metres >= 0"), std::string::npos) << r.out;
}

// PointQuery.h against the brute force: random grids (generated cities and random fills, with
// origins off zero), points in and around them, radii from 0 to unbounded.
TEST(NearestFree, MatchesBruteForceOnRandomMaps) {
  std::mt19937_64 rng(20261215);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  int found = 0, none = 0, maps = 0;
  for (int m = 0; m < 60; ++m) {
    VoxelGrid g;
    if (m % 2 == 0) {
      skyplan::MapConfig c;
      c.nx = pick(6, 30);
      c.ny = pick(6, 30);
      c.nz = pick(2, 10);
      c.resolution = std::array<double, 3>{0.5, 1.0, 2.0}[std::size_t(pick(0, 2))];
      c.density = uni(0.0, 0.4);
      c.seed = rng();
      c.footprint_min = c.resolution;
      c.footprint_max = 4 * c.resolution;
      c.height_min = c.resolution;
      c.height_max = c.nz * c.resolution;
      c.spacing = 0.0;
      c.buffer = uni(0.0, 2.0);
      try {
        g = skyplan::buildMap(c).grid;
      } catch (const std::exception&) {
        continue;  // a density this generator cannot reach
      }
    } else {
      g = VoxelGrid(pick(1, 20), pick(1, 20), pick(1, 8), uni(0.1, 3.0),
                    Eigen::Vector3d(uni(-50, 50), uni(-50, 50), uni(-5, 5)));
      const double p_free = m % 10 == 1 ? 0.0 : uni(0.0, 0.3);  // some grids have no free cell
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double u = uni(0, 1);
        g.set(i, u < p_free ? Voxel::Free : u < p_free + 0.2 ? Voxel::Buffer : Voxel::Obstacle);
      }
    }
    ++maps;
    const Eigen::Vector3d lo = g.origin(), hi = g.maxCorner(), ext = hi - lo;
    for (int q = 0; q < 40; ++q) {
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) p[a] = uni(lo[a] - 0.3 * ext[a], hi[a] + 0.3 * ext[a]);
      if (q % 5 == 0) p = g.cellCenter(g.worldToCell(p));  // on a centre: distance 0 is possible
      const double R = std::array<double, 4>{0.0, uni(0, 2) * g.resolution(), uni(0, 10) * g.resolution(),
                                             std::numeric_limits<double>::infinity()}[std::size_t(q % 4)];
      const auto got = skyplan_app::nearestFree(g, p, R);
      const auto want = bruteNearestFree(g, p, R);
      ASSERT_EQ(got.found, want.found) << "map " << m << " point " << arg(p) << " R " << R;
      if (!want.found) {
        ++none;
        continue;
      }
      ++found;
      ASSERT_EQ(got.cell, want.cell) << "map " << m << " point " << arg(p) << " R " << R;
      EXPECT_EQ(got.distance, want.distance);
      EXPECT_EQ(got.point, want.point);
      EXPECT_EQ(g.atPoint(got.point), Voxel::Free);
      EXPECT_LE(got.distance, R);
    }
  }
  EXPECT_GT(maps, 40);
  EXPECT_GT(found, 500);
  EXPECT_GT(none, 100);
}

// A point on the face, edge or corner of an obstacle cell touches it (the search refuses it).
TEST(NearestFree, TouchingAnObstacleMatchesTheClosedCells) {
  std::mt19937_64 rng(7);
  VoxelGrid g(6, 5, 4, 0.5, Eigen::Vector3d(-1.25, 2.0, -0.5));
  for (std::size_t i = 0; i < g.size(); ++i) g.set(i, rng() % 3 == 0 ? Voxel::Obstacle : Voxel::Free);
  for (int q = 0; q < 2000; ++q) {
    // Points on the lattice of half cells: centres, faces, edges and corners.
    const Eigen::Vector3d h(double(rng() % 13), double(rng() % 11), double(rng() % 9));
    const Eigen::Vector3d p = g.origin() + h * (g.resolution() / 2);
    bool want = false;
    const CellIndex own = g.worldToCell(p);
    if (g.inBounds(own) && g.at(own) != Voxel::Obstacle)
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i) {
            if (g.at(i, j, k) != Voxel::Obstacle) continue;
            const Eigen::Vector3d a = g.origin() + Eigen::Vector3d(i, j, k) * g.resolution();
            const Eigen::Vector3d b = a + Eigen::Vector3d::Constant(g.resolution());
            if ((p.array() >= a.array()).all() && (p.array() <= b.array()).all()) want = true;
          }
    EXPECT_EQ(skyplan_app::touchesObstacle(g, p), want) << arg(p);
  }
}

// The same through the binary: plan --snap R on random generated configs; the snapped point is
// Free and no Free cell centre is nearer than the reported distance.
TEST(SkyplanSnap, SnappedPointIsTheNearestFreeOnRandomGeneratedMaps) {
  std::mt19937_64 rng(4242);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  int runs = 0, snapped = 0;
  for (int attempt = 0; attempt < 40 && runs < 8; ++attempt) {
    const int nx = pick(12, 40), ny = pick(12, 40), nz = pick(4, 12);
    char text[1024];
    std::snprintf(text, sizeof text,
                  "[problem]\nstart.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\n"
                  "goal.x = %d.5\ngoal.y = %d.5\ngoal.z = 1.5\n"
                  "[map]\nsize = %d %d %d\ndensity = %.3f\nseed = %llu\nfootprint = 2 6\n"
                  "height = 2 %d\nspacing = 1\nbuffer = %.2f\n",
                  nx - 2, ny - 2, nx, ny, nz, uni(0.05, 0.35),
                  static_cast<unsigned long long>(rng() % 100000), nz, uni(0.0, 1.5));
    const std::string cfg = writeFile(tmp("random.cfg"), text);
    skyplan::UrbanMap map;
    try {
      map = configMap(cfg);
    } catch (const skyplan::MapError&) {
      continue;  // a density this size cannot reach
    }
    const VoxelGrid& g = map.grid;
    std::vector<std::size_t> blocked;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (g.at(i) != Voxel::Free) blocked.push_back(i);
    if (blocked.empty()) continue;
    const CellIndex c = g.cellOf(blocked[std::size_t(rng() % blocked.size())]);
    const Eigen::Vector3d start =
        g.cellCenter(c) + Eigen::Vector3d(uni(-0.45, 0.45), uni(-0.45, 0.45), uni(-0.45, 0.45));
    const double R = std::round(uni(0.5, 6.0) * 100.0) / 100.0;
    char rs[32];
    std::snprintf(rs, sizeof rs, "%.2f", R);
    const CliRun r = run("plan --config " + cfg + " --preset fast --json --start " + arg(start) +
                             " --snap " + rs,
                         false);
    ++runs;
    SCOPED_TRACE(std::string(text) + "start " + arg(start) + " R " + rs);
    const auto j = nlohmann::json::parse(r.out);
    const auto brute = bruteNearestFree(g, start, R);
    if (!brute.found) {
      EXPECT_EQ(r.rc, 1);
      EXPECT_EQ(j["status"], "invalid_start");
      EXPECT_NE(j["message"].get<std::string>().find("--snap"), std::string::npos);
      continue;
    }
    ++snapped;
    ASSERT_TRUE(j["snapped"].contains("start")) << r.out;
    const auto& s = j["snapped"]["start"];
    const Eigen::Vector3d to = vec(s["to"]);
    EXPECT_EQ(g.atPoint(to), Voxel::Free);
    EXPECT_EQ(to, brute.point);
    EXPECT_EQ(s["distance"].get<double>(), brute.distance);
    EXPECT_LE(s["distance"].get<double>(), R);
    EXPECT_NE(j["status"], "invalid_start") << r.out;
  }
  EXPECT_GE(runs, 6);
  EXPECT_GE(snapped, 3);
}
