// The flyable trajectory (skyplan/trajectory/Trajectory.h): analytic straight legs, the limits on
// random routes planned on random maps (from the samples and by finite differences of
// positions), rest to rest, waypoints passed within the blend deviation, collision freedom at the
// UAV's radius, blends shrunk beside obstacles, and bad inputs refused.
#include "common/TestUtil.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/trajectory/Trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

using namespace skyplan;
using V = Eigen::Vector3d;

VoxelGrid emptyGrid(int nx, int ny, int nz) { return VoxelGrid(nx, ny, nz, 1.0); }

/// A random city: boxes of obstacle cells on the ground, then the 1 m safety buffer.
VoxelGrid randomCity(std::mt19937& rng, int nx, int ny, int nz, int boxes) {
  VoxelGrid g(nx, ny, nz, 1.0);
  std::uniform_int_distribution<int> x(0, nx - 1), y(0, ny - 1), side(1, 5), h(1, nz - 2);
  for (int b = 0; b < boxes; ++b) {
    const int i = x(rng), j = y(rng);
    g.fillBox({i, j, 0}, {i + side(rng), j + side(rng), h(rng)}, Voxel::Obstacle);
  }
  applySafetyBuffer(g, 1.0, 1);
  return g;
}

V randomFreeCentre(std::mt19937& rng, const VoxelGrid& g) {
  std::uniform_int_distribution<int> x(0, g.nx() - 1), y(0, g.ny() - 1), z(0, g.nz() - 1);
  for (;;) {
    const int i = x(rng), j = y(rng), k = z(rng);
    if (g.at(i, j, k) == Voxel::Free) return g.cellCenter(i, j, k);
  }
}

VehicleLimits randomLimits(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  VehicleLimits l;
  l.max_speed = 2.0 + 13.0 * u(rng);
  l.max_accel = 0.5 + 4.5 * u(rng);
  l.max_climb = 0.5 + 4.5 * u(rng);
  l.max_descent = 0.5 + 4.5 * u(rng);
  return l;
}

/// Smallest clearance along a polyline, sampled every 1/16 cell (1-Lipschitz: within 1/32).
double polylineClearance(const DistanceField& df, const std::vector<V>& w) {
  double c = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < w.size(); ++i) {
    const int n = std::max(1, int(std::ceil((w[i] - w[i - 1]).norm() * 16.0)));
    for (int k = 0; k <= n; ++k) c = std::min(c, df.distance(w[i - 1] + (w[i] - w[i - 1]) * k / n));
  }
  return c;
}

/// Every property a trajectory must have, checked from its samples and by dense evaluation.
void checkTrajectory(const Trajectory& tr, const std::vector<V>& w, const VehicleLimits& l,
                     const TrajectoryOptions& o, const VoxelGrid& g, const DistanceField& df,
                     const std::string& what) {
  SCOPED_TRACE(what);
  const double tol = 1.01;
  ASSERT_GE(tr.samples.size(), 2u);
  // Rest to rest, from the first waypoint to the last, samples every sample_dt.
  EXPECT_LT((tr.samples.front().position - w.front()).norm(), 1e-9);
  EXPECT_LT((tr.samples.back().position - w.back()).norm(), 1e-6);
  EXPECT_LT(tr.samples.front().velocity.norm(), 1e-9);
  EXPECT_LT(tr.samples.back().velocity.norm(), 1e-6);
  EXPECT_NEAR(tr.samples.back().t, tr.duration, 1e-9);
  for (std::size_t k = 1; k + 1 < tr.samples.size(); ++k)
    ASSERT_NEAR(tr.samples[k].t - tr.samples[k - 1].t, o.sample_dt, 1e-9);
  // The reported peaks are within the limits; the samples within the reported peaks.
  EXPECT_LE(tr.max_speed, l.max_speed * (1 + 1e-9));
  EXPECT_LE(tr.max_accel, l.max_accel * (1 + 1e-9));
  EXPECT_LE(tr.max_climb, l.max_climb * (1 + 1e-9));
  EXPECT_LE(tr.max_descent, l.max_descent * (1 + 1e-9));
  for (const TrajectorySample& s : tr.samples) {
    ASSERT_LE(s.velocity.norm(), tr.max_speed * (1 + 1e-9) + 1e-12) << s.t;
    ASSERT_LE(s.acceleration.norm(), tr.max_accel * (1 + 1e-9) + 1e-12) << s.t;
    ASSERT_LE(s.velocity.z(), tr.max_climb * (1 + 1e-9) + 1e-12) << s.t;
    ASSERT_LE(-s.velocity.z(), tr.max_descent * (1 + 1e-9) + 1e-12) << s.t;
  }
  // Finite differences of positions alone (h = 5 ms): speed, acceleration, climb, descent, and
  // the evaluated velocity agrees with the positions.
  const double h = 0.005;
  for (double t = h; t + h <= tr.duration; t += 0.037) {
    const V pm = tr.evaluate(t - h).position, p0 = tr.evaluate(t).position,
            pp = tr.evaluate(t + h).position;
    const V v = (pp - pm) / (2 * h), acc = (pp - 2 * p0 + pm) / (h * h);
    ASSERT_LE(v.norm(), l.max_speed * tol) << t;
    ASSERT_LE(v.z(), l.max_climb * tol) << t;
    ASSERT_LE(-v.z(), l.max_descent * tol) << t;
    ASSERT_LE(acc.norm(), l.max_accel * tol + 1e-6) << t;
    ASSERT_LE((v - tr.evaluate(t).velocity).norm(), l.max_accel * h * 1.01 + 1e-7) << t;
  }
  // Each waypoint is passed within its blend's deviation, no more than max_deviation.
  ASSERT_EQ(tr.waypoint_times.size(), w.size());
  ASSERT_EQ(tr.leg_speeds.size(), w.size() - 1);
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_LE(tr.waypoint_deviations[i], o.max_deviation + 1e-9);
    EXPECT_LE((tr.evaluate(tr.waypoint_times[i]).position - w[i]).norm(),
              tr.waypoint_deviations[i] + 1e-6)
        << "waypoint " << i;
    if (i > 0) {
      EXPECT_LE(tr.waypoint_times[i - 1], tr.waypoint_times[i]);
    }
  }
  for (double v : tr.leg_speeds) EXPECT_LE(v, tr.max_speed * (1 + 1e-12));
  // Never slower than stopping at every waypoint with the same limits.
  EXPECT_LE(tr.duration, stopAtEveryWaypointDuration(w, l) * (1 + 1e-9) + 1e-9);
  // Collision free: densely evaluated, inside the grid and farther than the radius from
  // every obstacle cell.
  if (tr.collision_free) {
    for (double t = 0; t <= tr.duration; t += 0.01) {
      const V p = tr.evaluate(t).position;
      ASSERT_TRUE((p.array() >= g.origin().array()).all() &&
                  (p.array() <= g.maxCorner().array()).all())
          << t;
      ASSERT_GT(df.distance(p), l.uav_radius - 1e-9) << "t " << t << " at " << p.transpose();
    }
  }
}

TEST(Trajectory, StraightLegIsATrapezoid) {
  const VoxelGrid g = emptyGrid(100, 10, 10);
  VehicleLimits l;  // 10 m/s, 2.5 m/s^2: 40 m to reach full speed and stop
  const std::vector<V> w{{1, 5, 5}, {91, 5, 5}};
  const Trajectory tr = planTrajectory(w, l, g);
  EXPECT_NEAR(tr.duration, 90.0 / 10.0 + 10.0 / 2.5, 1e-9);
  EXPECT_NEAR(tr.max_speed, 10.0, 1e-12);
  EXPECT_NEAR(tr.max_accel, 2.5, 1e-12);
  EXPECT_NEAR(tr.max_climb, 0.0, 1e-12);
  EXPECT_NEAR(tr.length, 90.0, 1e-9);
  EXPECT_TRUE(tr.collision_free);
  EXPECT_EQ(tr.buffer_cost, 0.0);
  EXPECT_NEAR(tr.evaluate(tr.duration / 2).position.x(), 46.0, 1e-9);
  EXPECT_NEAR(tr.evaluate(2.0).velocity.x(), 5.0, 1e-12);  // accelerating at 2.5 m/s^2
  EXPECT_NEAR(tr.duration, stopAtEveryWaypointDuration(w, l), 1e-9);
  checkTrajectory(tr, w, l, {}, g, DistanceField(g), "trapezoid");
}

TEST(Trajectory, ShortLegIsATriangle) {
  const VoxelGrid g = emptyGrid(100, 10, 10);
  VehicleLimits l;
  const std::vector<V> w{{1, 5, 5}, {21, 5, 5}};  // 20 m < 40 m: never reaches 10 m/s
  const Trajectory tr = planTrajectory(w, l, g);
  EXPECT_NEAR(tr.duration, 2.0 * std::sqrt(20.0 / 2.5), 1e-9);
  EXPECT_NEAR(tr.max_speed, std::sqrt(2.5 * 20.0), 1e-9);
  EXPECT_NEAR(tr.leg_speeds[0], tr.max_speed, 1e-12);
  checkTrajectory(tr, w, l, {}, g, DistanceField(g), "triangle");
}

TEST(Trajectory, VerticalLegsAreLimitedByClimbAndDescent) {
  const VoxelGrid g = emptyGrid(10, 10, 40);
  VehicleLimits l;  // climb 3 m/s, descent 2 m/s
  const std::vector<V> up{{5, 5, 1}, {5, 5, 31}}, down{{5, 5, 31}, {5, 5, 1}};
  const Trajectory a = planTrajectory(up, l, g), b = planTrajectory(down, l, g);
  EXPECT_NEAR(a.duration, 30.0 / 3.0 + 3.0 / 2.5, 1e-9);
  EXPECT_NEAR(a.max_climb, 3.0, 1e-12);
  EXPECT_NEAR(a.max_speed, 3.0, 1e-12);
  EXPECT_NEAR(b.duration, 30.0 / 2.0 + 2.0 / 2.5, 1e-9);
  EXPECT_NEAR(b.max_descent, 2.0, 1e-12);
  EXPECT_NEAR(b.max_climb, 0.0, 1e-12);
  // A slanted climb with d_z = 0.6: 3 / 0.6 = 5 m/s along the leg.
  const VoxelGrid g2 = emptyGrid(60, 10, 40);
  const std::vector<V> slant{{1, 5, 1}, {41, 5, 31}};  // 50 m, rising 30
  const Trajectory c = planTrajectory(slant, l, g2);
  EXPECT_NEAR(c.max_speed, 5.0, 1e-12);
  EXPECT_NEAR(c.max_climb, 3.0, 1e-12);
  EXPECT_NEAR(c.duration, 50.0 / 5.0 + 5.0 / 2.5, 1e-9);
  checkTrajectory(c, slant, l, {}, g2, DistanceField(g2), "slant");
}

TEST(Trajectory, CornerIsBlendedInFreeSpaceAndFasterThanStopping) {
  const VoxelGrid g = emptyGrid(60, 60, 10);
  VehicleLimits l;
  TrajectoryOptions o;
  const std::vector<V> w{{5, 5, 5}, {45, 5, 5}, {45, 45, 5}};
  const DistanceField df(g);
  const Trajectory tr = planTrajectory(w, l, g, df, o);
  // A right angle with deviation 2 m: R = 2 / (sqrt 2 - 1), flown at sqrt(a R).
  const double R = 2.0 / (std::sqrt(2.0) - 1.0);
  EXPECT_NEAR(tr.waypoint_deviations[1], 2.0, 1e-9);
  ASSERT_EQ(tr.pieces.size(), 3u);
  EXPECT_NEAR(tr.pieces[1].radius, R, 1e-9);
  EXPECT_NEAR(tr.pieces[1].v_peak, std::sqrt(2.5 * R), 1e-9);
  EXPECT_NEAR(tr.max_accel, 2.5, 1e-9);
  EXPECT_LT(tr.duration, stopAtEveryWaypointDuration(w, l) - 1.0);
  EXPECT_TRUE(tr.collision_free);
  checkTrajectory(tr, w, l, o, g, df, "corner");
  // With no deviation allowed the corner is a stop: exactly the stop-at-every-waypoint profile.
  o.max_deviation = 0.0;
  const Trajectory stop = planTrajectory(w, l, g, df, o);
  EXPECT_NEAR(stop.duration, stopAtEveryWaypointDuration(w, l), 1e-9);
  EXPECT_EQ(stop.waypoint_deviations[1], 0.0);
  EXPECT_LT(stop.evaluate(stop.waypoint_times[1]).velocity.norm(), 1e-9);
  checkTrajectory(stop, w, l, o, g, df, "stop");
}

TEST(Trajectory, BlendBesideABuildingShrinksUntilFree) {
  // The route runs along a building's side 0.5 m off and turns around its corner, 0.71 m away:
  // a 2 m cut would fly into it.
  VoxelGrid g = emptyGrid(20, 20, 10);
  g.fillBox({2, 2, 0}, {7, 7, 9}, Voxel::Obstacle);  // the cube [2, 8)^2, full height
  const DistanceField df(g);
  const std::vector<V> w{{1, 8.5, 5}, {8.5, 8.5, 5}, {8.5, 1, 5}};
  VehicleLimits l;
  const Trajectory tr = planTrajectory(w, l, g, df, {});
  EXPECT_TRUE(tr.collision_free);
  EXPECT_GT(tr.waypoint_deviations[1], 0.0);
  EXPECT_LT(tr.waypoint_deviations[1], std::sqrt(0.5));
  checkTrajectory(tr, w, l, {}, g, df, "beside a building");
  // A UAV of radius 0.4 leaves the blend 0.31 m.
  l.uav_radius = 0.4;
  const Trajectory fat = planTrajectory(w, l, g, df, {});
  EXPECT_TRUE(fat.collision_free);
  EXPECT_GT(fat.waypoint_deviations[1], 0.0);
  EXPECT_LT(fat.waypoint_deviations[1], std::sqrt(0.5) - 0.4);
  checkTrajectory(fat, w, l, {}, g, df, "radius 0.4");
  // Radius 0.6: the legs pass 0.5 m from the building's sides; said, not hidden. (Past the side,
  // near the corner, 0.71 m: a blend of less than 0.11 m is still free there.)
  l.uav_radius = 0.6;
  const Trajectory too_fat = planTrajectory(w, l, g, df, {});
  EXPECT_FALSE(too_fat.collision_free);
  EXPECT_LT(too_fat.waypoint_deviations[1], std::sqrt(0.5) - 0.6);
}

TEST(Trajectory, BufferCostOfTheFlownCurve) {
  VoxelGrid g = emptyGrid(40, 10, 10);
  g.fillBox({10, 0, 0}, {19, 9, 9}, Voxel::Buffer);  // x in [10, 20): 10 m of buffer
  const std::vector<V> w{{1, 5, 5}, {31, 5, 5}};
  const Trajectory tr = planTrajectory(w, VehicleLimits{}, g);
  EXPECT_NEAR(tr.buffer_cost, 0.5 * 10.0, 1e-9);
  EXPECT_TRUE(tr.collision_free);
}

TEST(Trajectory, DuplicateWaypointsAreOnePoint) {
  const VoxelGrid g = emptyGrid(60, 60, 10);
  const std::vector<V> w{{5, 5, 5}, {45, 5, 5}, {45, 5, 5}, {45, 45, 5}};
  const Trajectory tr = planTrajectory(w, VehicleLimits{}, g);
  EXPECT_EQ(tr.waypoint_times[1], tr.waypoint_times[2]);
  EXPECT_EQ(tr.leg_speeds[1], 0.0);
  EXPECT_GT(tr.waypoint_deviations[1], 0.0);  // still blended
  const Trajectory hover = planTrajectory({{5, 5, 5}, {5, 5, 5}}, VehicleLimits{}, g);
  EXPECT_EQ(hover.duration, 0.0);
  ASSERT_EQ(hover.samples.size(), 1u);
  EXPECT_TRUE(hover.collision_free);
}

TEST(Trajectory, RandomRoutesOnRandomMapsKeepEveryLimit) {
  std::mt19937 rng(20261215);
  int routes = 0, with_radius = 0, blended = 0;
  for (int m = 0; m < 40; ++m) {
    const VoxelGrid g = randomCity(rng, 40, 40, 12, 25);
    const DistanceField df(g);
    GridSearch search(g);
    for (int q = 0; q < 4; ++q) {
      const V s = randomFreeCentre(rng, g), e = randomFreeCentre(rng, g);
      const SearchResult r =
          search.plan(s, e, q % 2 ? SearchParams::fast() : SearchParams::traditional());
      if (!r.solved() || r.waypoints.size() < 2 || s == e) continue;
      VehicleLimits l = randomLimits(rng);
      TrajectoryOptions o;
      o.sample_dt = std::uniform_real_distribution<double>(0.02, 0.3)(rng);
      o.max_deviation = std::uniform_real_distribution<double>(0.0, 4.0)(rng);
      if (q == 3) {
        // A radius the polyline clears with room to spare: the flown curve must clear it too.
        const double c = polylineClearance(df, r.waypoints);
        if (c > 0.2) {
          l.uav_radius = 0.5 * c - 1.0 / 32;
          ++with_radius;
        }
      }
      const Trajectory tr = planTrajectory(r.waypoints, l, g, df, o);
      EXPECT_TRUE(tr.collision_free) << "map " << m << " query " << q;
      if (q == 0) {
        // With no blends the flown curve is the polyline: its buffer cost is the path's.
        TrajectoryOptions stop = o;
        stop.max_deviation = 0.0;
        EXPECT_NEAR(planTrajectory(r.waypoints, l, g, df, stop).buffer_cost,
                    computePathMetrics(g, r.waypoints, 1.0).safety_cost, 1e-9);
      }
      for (double d : tr.waypoint_deviations) blended += d > 0.0;
      checkTrajectory(tr, r.waypoints, l, o, g, df,
                      "map " + std::to_string(m) + " query " + std::to_string(q));
      ++routes;
    }
  }
  EXPECT_GT(routes, 100);
  EXPECT_GT(with_radius, 10);
  EXPECT_GT(blended, 100);
}

TEST(Trajectory, RandomPolylinesWithSteepLegsKeepEveryLimit) {
  // 20-waypoint polylines in open air with steep climbs and drops and sharp turns.
  std::mt19937 rng(7);
  const VoxelGrid g = emptyGrid(100, 100, 60);
  const DistanceField df(g);
  std::uniform_real_distribution<double> u(1.0, 59.0);
  for (int n = 0; n < 60; ++n) {
    std::vector<V> w;
    for (int i = 0; i < 20; ++i) w.push_back(V(u(rng) + 20, u(rng) + 20, u(rng)));
    if (n % 3 == 0) w[5] = V(w[4].x(), w[4].y(), w[4].z() > 30 ? 1.0 : 59.0);  // vertical leg
    if (n % 5 == 0) w[9] = w[7];  // a reversal
    const VehicleLimits l = randomLimits(rng);
    TrajectoryOptions o;
    o.max_deviation = 5.0;
    const Trajectory tr = planTrajectory(w, l, g, df, o);
    EXPECT_TRUE(tr.collision_free);
    checkTrajectory(tr, w, l, o, g, df, "polyline " + std::to_string(n));
  }
}

TEST(Trajectory, BadInputsAreRefused) {
  const VoxelGrid g = emptyGrid(10, 10, 10);
  const std::vector<V> ok{{1, 1, 1}, {5, 5, 5}};
  using testutil::expectThrowWith;
  expectThrowWith<std::invalid_argument>([&] { planTrajectory({{1, 1, 1}}, {}, g); },
                                         {"at least 2 waypoints", "got 1"});
  expectThrowWith<std::invalid_argument>([&] { planTrajectory({}, {}, g); }, {"got 0"});
  expectThrowWith<std::invalid_argument>(
      [&] { planTrajectory({{1, 1, 1}, {1, std::nan(""), 1}}, {}, g); },
      {"waypoint 1", "non-finite"});
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, inf, std::nan("")}) {
    for (int f = 0; f < 4; ++f) {
      VehicleLimits l;
      const char* names[] = {"max_speed", "max_accel", "max_climb", "max_descent"};
      double* fields[] = {&l.max_speed, &l.max_accel, &l.max_climb, &l.max_descent};
      *fields[f] = bad;
      expectThrowWith<std::invalid_argument>([&] { planTrajectory(ok, l, g); },
                                             {names[f], "finite number > 0"});
    }
  }
  VehicleLimits l;
  l.uav_radius = -0.1;
  expectThrowWith<std::invalid_argument>([&] { planTrajectory(ok, l, g); }, {"uav_radius", ">= 0"});
  expectThrowWith<std::invalid_argument>([&] { planTrajectory(ok, {}, g, 0.0); }, {"sample_dt"});
  expectThrowWith<std::invalid_argument>([&] { planTrajectory(ok, {}, g, 1e-9); },
                                         {"10 million samples"});
  TrajectoryOptions o;
  o.max_deviation = -1;
  expectThrowWith<std::invalid_argument>([&] { planTrajectory(ok, {}, g, DistanceField(g), o); },
                                         {"max_deviation"});
}

TEST(Trajectory, VehicleSectionGivesTheLimits) {
  // Defaults: [vehicle] and VehicleLimits agree.
  const VehicleLimits d = vehicleLimits(parseVehicleConfig(ConfigFile::parse("[vehicle]\n", "v.cfg")));
  const VehicleLimits l;
  EXPECT_EQ(d.max_speed, l.max_speed);
  EXPECT_EQ(d.max_accel, l.max_accel);
  EXPECT_EQ(d.max_climb, l.max_climb);
  EXPECT_EQ(d.max_descent, l.max_descent);
  EXPECT_EQ(d.uav_radius, l.uav_radius);
  const VehicleLimits v = vehicleLimits(parseVehicleConfig(ConfigFile::parse(
      "[vehicle]\nmax_speed = 6\nmax_accel = 1.5\nmax_climb = 2\nmax_descent = 1\nuav_radius = 0.3\n",
      "v.cfg")));
  EXPECT_EQ(v.max_speed, 6.0);
  EXPECT_EQ(v.max_accel, 1.5);
  EXPECT_EQ(v.max_climb, 2.0);
  EXPECT_EQ(v.max_descent, 1.0);
  EXPECT_EQ(v.uav_radius, 0.3);
  using testutil::expectThrowWith;
  for (const char* key : {"max_speed", "max_accel", "max_climb", "max_descent"})
    for (const char* bad : {"0", "-2", "nan", "inf", "fast"})
      expectThrowWith<ConfigError>(
          [&] {
            parseVehicleConfig(ConfigFile::parse(
                std::string("[vehicle]\n") + key + " = " + bad + "\n", "v.cfg"));
          },
          {"v.cfg:2", std::string("vehicle.") + key}, std::string(key) + " = " + bad);
}

TEST(Trajectory, PolylineOutsideTheMapIsNotCollisionFree) {
  const VoxelGrid g = emptyGrid(10, 10, 10);
  const Trajectory tr = planTrajectory({{1, 1, 1}, {15, 1, 1}}, VehicleLimits{}, g);
  EXPECT_FALSE(tr.collision_free);
  EXPECT_GT(tr.duration, 0.0);
}

}  // namespace
