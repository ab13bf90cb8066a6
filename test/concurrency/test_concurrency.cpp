// Concurrent queries on one shared map: several threads share one UrbanMap (each with its own
// GridSearch), one SpaceInformation with its OctoMapValidityChecker and FclMotionValidator, and
// run OMPL ImprovedAStar / GridAStar planners (one instance per thread) at the same time. Every
// answer must equal the single-threaded one exactly (the planners are deterministic). Run under
// ThreadSanitizer by scripts/tsan.sh; a plain ctest case otherwise.
#include "../ompl/OmplTestUtil.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/BatchPlanner.h"
#include "skyplan/search/GridSearch.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace skyplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr int kThreads = 4;

using test::city25;  // the OMPL tests' fixture (built once, shared read-only by the threads)

struct Query {
  Eigen::Vector3d start, goal;
};

// Fixed-seed queries between free cell centres of city25 (low altitude, where buildings matter).
std::vector<Query> queries(std::size_t n) {
  const VoxelGrid& g = city25()->grid;
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<int> di(0, g.nx() - 1), dj(0, g.ny() - 1), dk(0, 4);
  auto freePoint = [&] {
    for (;;) {
      const int i = di(rng), j = dj(rng), k = dk(rng);
      if (g.at(i, j, k) == Voxel::Free) return g.cellCenter(i, j, k);
    }
  };
  std::vector<Query> out;
  while (out.size() < n) out.push_back({freePoint(), freePoint()});
  return out;
}

// Runs body(thread) on kThreads threads released together.
template <class F>
void runThreads(F body) {
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      ++ready;
      while (ready.load() < kThreads) std::this_thread::yield();
      body(t);
    });
  for (auto& th : threads) th.join();
}

TEST(Concurrency, GridSearchPerThreadOnSharedMap) {
  const VoxelGrid& g = city25()->grid;
  const std::vector<Query> qs = queries(6);
  const SearchParams modes[2] = {SearchParams::traditional(), SearchParams::improved()};
  std::vector<SearchResult> expected;
  {
    GridSearch search(g);
    for (const Query& q : qs)
      for (const SearchParams& p : modes) expected.push_back(search.plan(q.start, q.goal, p));
  }
  std::vector<std::vector<SearchResult>> got(kThreads);
  runThreads([&](int t) {
    GridSearch search(g);  // one per thread; the grid is shared
    // Each thread walks the queries from a different offset, so different queries overlap.
    for (std::size_t n = 0; n < qs.size(); ++n) {
      const std::size_t q = (n + 3 * static_cast<std::size_t>(t)) % qs.size();
      for (int m = 0; m < 2; ++m) got[t].push_back(search.plan(qs[q].start, qs[q].goal, modes[m]));
    }
  });
  for (int t = 0; t < kThreads; ++t)
    for (std::size_t n = 0; n < qs.size(); ++n) {
      const std::size_t q = (n + 3 * static_cast<std::size_t>(t)) % qs.size();
      for (int m = 0; m < 2; ++m) {
        const SearchResult& a = expected[2 * q + m];
        const SearchResult& b = got[t][2 * n + m];
        EXPECT_EQ(a.status, b.status) << "thread " << t << " query " << q << " mode " << m;
        EXPECT_EQ(a.waypoints, b.waypoints) << "thread " << t << " query " << q << " mode " << m;
        EXPECT_EQ(a.expansions, b.expansions) << "thread " << t << " query " << q;
      }
    }
  int solved = 0;
  for (const SearchResult& r : expected) solved += r.solved();
  EXPECT_GT(solved, 6);  // the test must exercise real paths, not only failures
}

TEST(Concurrency, PlanManyWorkersOnSharedMap) {
  // planMany's workers share the grid, the query list, the result vector (disjoint slots), the
  // index counter and the progress callback: under TSan any unsynchronised access shows.
  const VoxelGrid& g = city25()->grid;
  std::vector<PlanQuery> batch;
  for (const Query& q : queries(24)) batch.push_back({q.start, q.goal});
  BatchOptions options;
  options.threads = kThreads;
  std::size_t calls = 0;
  options.progress = [&](std::size_t, std::size_t) { ++calls; };
  const std::vector<SearchResult> got = planMany(g, batch, options);
  EXPECT_EQ(calls, batch.size());
  GridSearch search(g);
  int solved = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const SearchResult want = search.plan(batch[i].start, batch[i].goal, options.params);
    EXPECT_EQ(got[i].waypoints, want.waypoints) << "query " << i;
    solved += got[i].solved();
  }
  EXPECT_GT(solved, 12);
}

TEST(Concurrency, SharedValidityCheckerAndMotionValidator) {
  const ob::SpaceInformationPtr si = createSpaceInformation(city25(), {});
  const VoxelGrid& g = city25()->grid;
  // Points over the whole box (inside buildings, in the buffer, free) and motions between them.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0, g.nx() * g.resolution()),
      uy(0, g.ny() * g.resolution()), uz(0, g.nz() * g.resolution());
  std::vector<Eigen::Vector3d> pts;
  for (int n = 0; n < 400; ++n) pts.push_back(g.origin() + Eigen::Vector3d(ux(rng), uy(rng), uz(rng)));
  auto evaluate = [&](std::vector<int>& valid, std::vector<int>& motion, std::vector<double>& clear) {
    ob::ScopedState<> a(si), b(si);
    for (std::size_t n = 0; n < pts.size(); ++n) {
      for (int d = 0; d < 3; ++d) a[d] = pts[n][d];
      for (int d = 0; d < 3; ++d) b[d] = pts[(n + 1) % pts.size()][d];
      valid.push_back(si->isValid(a.get()));
      motion.push_back(si->checkMotion(a.get(), b.get()));
      clear.push_back(si->getStateValidityChecker()->clearance(a.get()));
    }
  };
  std::vector<int> v0, m0;
  std::vector<double> c0;
  evaluate(v0, m0, c0);
  std::vector<std::vector<int>> v(kThreads), m(kThreads);
  std::vector<std::vector<double>> c(kThreads);
  runThreads([&](int t) { evaluate(v[t], m[t], c[t]); });
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(v0, v[t]) << "thread " << t;
    EXPECT_EQ(m0, m[t]) << "thread " << t;
    EXPECT_EQ(c0, c[t]) << "thread " << t;
  }
  int n_valid = 0, n_motion = 0;
  for (std::size_t n = 0; n < v0.size(); ++n) n_valid += v0[n], n_motion += m0[n];
  EXPECT_GT(n_valid, 0);
  EXPECT_LT(n_valid, static_cast<int>(v0.size()));  // both answers occur
  EXPECT_GT(n_motion, 0);
}

// One OMPL planner per thread on the shared space information (its checker, motion validator
// and map), each with its own problem definition.
std::vector<std::vector<Eigen::Vector3d>> solveAll(const ob::SpaceInformationPtr& si,
                                                   const ob::OptimizationObjectivePtr& objective,
                                                   const std::vector<Query>& qs, bool improved,
                                                   std::size_t offset) {
  std::vector<std::vector<Eigen::Vector3d>> out(qs.size());
  ob::PlannerPtr planner;
  if (improved)
    planner = std::make_shared<ImprovedAStar>(si);
  else
    planner = std::make_shared<GridAStar>(si);
  for (std::size_t n = 0; n < qs.size(); ++n) {
    const std::size_t q = (n + offset) % qs.size();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(makeState(si, qs[q].start), makeState(si, qs[q].goal));
    pdef->setOptimizationObjective(objective);
    planner->clear();
    planner->setProblemDefinition(pdef);
    // Generous: on this loaded machine under TSan a city25 query takes well under a second; a
    // timeout would show as a missing path and fail the comparison.
    const ob::PlannerStatus st = planner->solve(ob::timedPlannerTerminationCondition(60.0));
    if (st == ob::PlannerStatus::EXACT_SOLUTION)
      out[q] = toWaypoints(*pdef->getSolutionPath()->as<og::PathGeometric>());
  }
  return out;
}

TEST(Concurrency, OmplPlannersSolveConcurrently) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const ob::SpaceInformationPtr si = createSpaceInformation(city25(), {});
  const ob::OptimizationObjectivePtr objective = createObjective(si, city25(), {});
  const std::vector<Query> qs = queries(4);
  const auto ref_improved = solveAll(si, objective, qs, true, 0);
  const auto ref_grid = solveAll(si, objective, qs, false, 0);
  std::vector<std::vector<std::vector<Eigen::Vector3d>>> got(kThreads);
  runThreads([&](int t) {
    // Even threads run ImprovedAStar, odd ones GridAStar: both kinds share the map at once.
    got[t] = solveAll(si, objective, qs, t % 2 == 0, static_cast<std::size_t>(t));
  });
  for (int t = 0; t < kThreads; ++t)
    for (std::size_t q = 0; q < qs.size(); ++q)
      EXPECT_EQ(t % 2 == 0 ? ref_improved[q] : ref_grid[q], got[t][q]) << "thread " << t << " query " << q;
  int solved = 0;
  for (const auto& p : ref_improved) solved += !p.empty();
  EXPECT_GT(solved, 2);
}

}  // namespace
}  // namespace skyplan
