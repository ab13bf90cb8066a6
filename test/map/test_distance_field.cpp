#include "skyplan/map/DistanceField.h"
#include "skyplan/map/CityGenerator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

using skyplan::DistanceField;
using skyplan::Voxel;
using skyplan::VoxelGrid;

namespace {

double bruteForce(const VoxelGrid& g, const Eigen::Vector3d& p) {
  double best = INFINITY;
  for (std::size_t idx = 0; idx < g.size(); ++idx) {
    if (g.at(idx) != Voxel::Obstacle) continue;
    const auto c = g.cellOf(idx);
    const Eigen::Vector3d lo = g.origin() + Eigen::Vector3d(c.i, c.j, c.k) * g.resolution();
    const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(g.resolution());
    const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    best = std::min(best, d.norm());
  }
  return best;
}

double uniform(skyplan::CityRng& r, double lo, double hi) {
  return lo + (hi - lo) * double(r.next() >> 11) / 9007199254740992.0;
}

}  // namespace

TEST(DistanceField, EqualsBruteForce) {
  skyplan::CityRng rng(3);
  for (int trial = 0; trial < 6; ++trial) {
    VoxelGrid g(5 + trial * 3, 9, 4 + trial, 0.5 + 0.25 * trial, Eigen::Vector3d(-2.0, 1.0, 0.5));
    const int pm = trial < 3 ? 10 : 120;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (rng.uniformInt(0, 999) < pm) g.set(i, Voxel::Obstacle);
    if (g.counts().obstacle == 0) g.set(std::size_t(0), Voxel::Obstacle);
    const DistanceField df(g);
    const Eigen::Vector3d lo = g.origin() - Eigen::Vector3d::Constant(3.0);
    const Eigen::Vector3d hi = g.maxCorner() + Eigen::Vector3d::Constant(3.0);
    for (int n = 0; n < 400; ++n) {
      const Eigen::Vector3d p(uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y()),
                              uniform(rng, lo.z(), hi.z()));
      // Both sides compute the same box distances in double; 1e-12 covers rounding only.
      ASSERT_NEAR(df.distance(p), bruteForce(g, p), 1e-12) << trial << " " << p.transpose();
    }
    // Cell centres too.
    for (std::size_t idx = 0; idx < g.size(); idx += 7) {
      const auto c = g.cellCenter(g.cellOf(idx));
      ASSERT_NEAR(df.distance(c), bruteForce(g, c), 1e-12);
    }
  }
}

TEST(DistanceField, InsideIsZeroEmptyIsInfinite) {
  VoxelGrid g(10, 10, 10, 1.0);
  const DistanceField none(g);
  EXPECT_TRUE(std::isinf(none.distance(Eigen::Vector3d(1, 1, 1))));
  g.set(3, 4, 5, Voxel::Obstacle);
  g.set(4, 4, 5, Voxel::Buffer);  // buffer is not an obstacle
  const DistanceField df(g);
  EXPECT_EQ(df.distance(Eigen::Vector3d(3.5, 4.5, 5.5)), 0.0);
  EXPECT_EQ(df.distance(Eigen::Vector3d(4.0, 4.5, 5.5)), 0.0);  // on the face
  EXPECT_DOUBLE_EQ(df.distance(Eigen::Vector3d(5.0, 4.5, 5.5)), 1.0);
  skyplan::CellIndex c;
  EXPECT_DOUBLE_EQ(df.distance(Eigen::Vector3d(-3.0, 4.5, 5.5), c), 6.0);  // outside the grid
  EXPECT_EQ(c, (skyplan::CellIndex{3, 4, 5}));
  EXPECT_TRUE(std::isinf(df.distance(Eigen::Vector3d(NAN, 0, 0))));
}

TEST(DistanceField, ConcurrentQueriesAgree) {
  skyplan::MapConfig mc;
  mc.nx = mc.ny = 60;
  mc.nz = 12;
  mc.density = 0.2;
  const auto city = skyplan::generateCity(mc);
  const DistanceField df(city.grid);
  std::vector<double> a(2000), b(2000);
  auto work = [&](std::vector<double>& out) {
    for (std::size_t n = 0; n < out.size(); ++n)
      out[n] = df.distance(Eigen::Vector3d(0.03 * n, 0.029 * n, 0.005 * n));
  };
  std::thread t1(work, std::ref(a)), t2(work, std::ref(b));
  t1.join();
  t2.join();
  EXPECT_EQ(a, b);
  for (std::size_t n = 0; n < a.size(); n += 97)
    EXPECT_NEAR(a[n], bruteForce(city.grid, Eigen::Vector3d(0.03 * n, 0.029 * n, 0.005 * n)), 1e-12);
}
