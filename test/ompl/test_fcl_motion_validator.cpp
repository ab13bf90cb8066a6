// FclMotionValidator / FclSegmentChecker: differential tests against the exact voxel walk (point
// UAV) and against dense sampling of the exact clearance (radius > 0).
#include "OmplTestUtil.h"

#include "skyplan/ompl/FclMotionValidator.h"
#include "skyplan/ompl/FclSegmentChecker.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/SegmentTraversal.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>
#include <vector>

namespace skyplan {
namespace {

struct Segment {
  Eigen::Vector3d p, q;
};

// Random segments with both ends inside [lo + margin, hi - margin], fixed seed. Lengths mix short
// hops and long jumps so both free and blocked motions are common.
std::vector<Segment> randomSegments(const VoxelGrid& g, std::size_t n, double margin,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Vector3d lo = g.origin() + Eigen::Vector3d::Constant(margin);
  const Eigen::Vector3d hi = g.maxCorner() - Eigen::Vector3d::Constant(margin);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto point = [&] {
    return Eigen::Vector3d(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                           lo.z() + u(rng) * (hi.z() - lo.z()));
  };
  std::vector<Segment> out;
  for (std::size_t i = 0; i < n; ++i) {
    Segment s{point(), point()};
    if (i % 2 == 0) {  // a short hop: within 6 cells
      const Eigen::Vector3d d = Eigen::Vector3d::Random() * 6.0 * g.resolution();
      s.q = (s.p + d).cwiseMax(lo).cwiseMin(hi);
    }
    out.push_back(s);
  }
  return out;
}

TEST(FclSegmentChecker, PointUavAgreesWithTheVoxelWalk) {
  const auto map = test::city25();
  const FclSegmentChecker fcl(map, 0.0);
  const auto segs = randomSegments(map->grid, 3000, 1e-3, 7);
  std::size_t free = 0, disagree = 0;
  for (const auto& s : segs) {
    const bool walk = lineOfSight(map->grid, s.p, s.q);
    // Random real endpoints graze a voxel edge with probability 0, so the two must agree exactly.
    if (fcl.visible(s.p, s.q) != walk) ++disagree;
    free += walk;
  }
  EXPECT_EQ(disagree, 0u);
  EXPECT_GT(free, 300u);   // the sample mixes free and blocked motions
  EXPECT_LT(free, 2700u);
}

TEST(FclSegmentChecker, SweptSphereAgreesWithDenseSampling) {
  const auto map = test::city25();
  for (const double radius : {0.3, 0.8}) {
    const FclSegmentChecker fcl(map, radius);
    const auto segs = randomSegments(map->grid, 300, radius + 1e-3, 11);
    const double h = 0.02;  // sampling step, metres
    std::size_t free = 0;
    for (const auto& s : segs) {
      const double len = (s.q - s.p).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / h)));
      double dmin = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= n; ++i) {
        const Eigen::Vector3d x = s.p + (s.q - s.p) * (double(i) / n);
        dmin = std::min(dmin, test::localClearance(map->grid, x, radius + 1.0));
      }
      const bool visible = fcl.visible(s.p, s.q);
      free += visible;
      // Free: no sample comes closer than the radius (1e-6: FCL's GJK tolerance).
      // Blocked: the true closest approach is < radius, and it lies within h/2 of a sample, so
      // some sample is closer than radius + h/2.
      if (visible) EXPECT_GE(dmin, radius - 1e-6) << "r " << radius;
      else EXPECT_LT(dmin, radius + 0.5 * h + 1e-6) << "r " << radius;
    }
    EXPECT_GT(free, 30u) << radius;
  }
}

TEST(FclSegmentChecker, RejectsMotionsLeavingTheMap) {
  const auto map = test::smallMap();  // box [100, 110] x [-50, -44] x [10, 14]
  const FclSegmentChecker point(map, 0.0), sphere(map, 0.4);
  const Eigen::Vector3d a(101, -49, 13.5), b(109, -49, 13.5);  // above the wall, free
  EXPECT_TRUE(point.visible(a, b));
  EXPECT_FALSE(point.visible(a, Eigen::Vector3d(101, -49, 14.5)));  // through the ceiling
  EXPECT_FALSE(point.visible(Eigen::Vector3d(99, -49, 13.5), a));    // starts outside
  // The sphere at z = 13.5 with r = 0.4 stays 0.1 m below the top: inside. Near the lowest layer
  // it pokes through the ground.
  EXPECT_TRUE(sphere.visible(a, b));
  EXPECT_FALSE(sphere.visible(Eigen::Vector3d(101, -49, 10.3), Eigen::Vector3d(102, -49, 10.3)));
  EXPECT_THROW(FclSegmentChecker(map, -1.0), std::invalid_argument);
  EXPECT_THROW(FclSegmentChecker(nullptr, 0.0), std::invalid_argument);
}

TEST(FclMotionValidator, LastValidFractionBracketsTheFirstContact) {
  const auto map = test::city25();
  const auto si = createSpaceInformation(map, {});
  const auto mv = std::dynamic_pointer_cast<FclMotionValidator>(si->getMotionValidator());
  ASSERT_TRUE(mv);
  const auto segs = randomSegments(map->grid, 400, 1e-3, 13);
  ompl::base::State* a = si->allocState();
  ompl::base::State* b = si->allocState();
  ompl::base::State* last = si->allocState();
  std::size_t invalid = 0;
  for (const auto& s : segs) {
    if (!si->isValid(makeState(si, s.p).get())) continue;
    for (int i = 0; i < 3; ++i) {
      a->as<ompl::base::RealVectorStateSpace::StateType>()->values[i] = s.p[i];
      b->as<ompl::base::RealVectorStateSpace::StateType>()->values[i] = s.q[i];
    }
    std::pair<ompl::base::State*, double> lv(last, -1.0);
    const bool ok = mv->checkMotion(a, b, lv);
    EXPECT_EQ(ok, mv->checkMotion(a, b));
    if (ok) continue;
    ++invalid;
    const double len = (s.q - s.p).norm();
    const double t = lv.second;
    ASSERT_GE(t, 0.0);
    ASSERT_LT(t, 1.0);
    const Eigen::Vector3d x = s.p + t * (s.q - s.p);
    const auto* v = last->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    EXPECT_NEAR((Eigen::Vector3d(v[0], v[1], v[2]) - x).norm(), 0.0, 1e-9);
    // [p, x] is free; a little further (twice the tolerance) is not.
    EXPECT_TRUE(lineOfSight(map->grid, s.p, x));
    const double t2 = std::min(1.0, t + 2.0 * mv->tolerance() / len);
    EXPECT_FALSE(mv->checker()->visible(s.p, s.p + t2 * (s.q - s.p)));
  }
  EXPECT_GT(invalid, 50u);
  si->freeState(a);
  si->freeState(b);
  si->freeState(last);
}

TEST(FclMotionValidator, CountersAreExactUnderThreads) {
  const auto map = test::city25();
  const auto si = createSpaceInformation(map, {});
  const auto mv = si->getMotionValidator();
  mv->resetMotionCounter();
  const auto segs = randomSegments(map->grid, 2000, 1e-3, 17);
  std::vector<char> expected;
  for (const auto& s : segs) expected.push_back(lineOfSight(map->grid, s.p, s.q));
  mv->resetMotionCounter();
  std::atomic<std::size_t> wrong{0}, valid{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      ompl::base::State* a = si->allocState();
      ompl::base::State* b = si->allocState();
      for (std::size_t i = t; i < segs.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
          a->as<ompl::base::RealVectorStateSpace::StateType>()->values[c] = segs[i].p[c];
          b->as<ompl::base::RealVectorStateSpace::StateType>()->values[c] = segs[i].q[c];
        }
        const bool ok = mv->checkMotion(a, b);
        valid += ok;
        if (ok != bool(expected[i])) ++wrong;
      }
      si->freeState(a);
      si->freeState(b);
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0u);
  EXPECT_EQ(mv->getValidMotionCount() + mv->getInvalidMotionCount(), segs.size());
  EXPECT_EQ(mv->getValidMotionCount(), valid.load());
}

}  // namespace
}  // namespace skyplan
