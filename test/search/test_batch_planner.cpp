// planMany: results in input order, equal to a fresh GridSearch per query for any thread count,
// failed queries in place, progress, refusals.
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/search/BatchPlanner.h"
#include "skyplan/search/GridSearch.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

using namespace skyplan;

namespace {

VoxelGrid randomGrid(std::mt19937& rng, int nx, int ny, int nz, double p_obstacle) {
  VoxelGrid g(nx, ny, nz, 1.0, Eigen::Vector3d(3.0, -1.0, 0.5));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (u(rng) < p_obstacle) g.set(i, Voxel::Obstacle);
  applySafetyBuffer(g, 1.0, 1);
  return g;
}

/// Any point of the grid's box, free or not: the batch must answer blocked queries in place.
Eigen::Vector3d randomPoint(std::mt19937& rng, const VoxelGrid& g) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d span = g.maxCorner() - g.origin();
  return g.origin() + Eigen::Vector3d(u(rng) * span.x(), u(rng) * span.y(), u(rng) * span.z());
}

void expectSame(const SearchResult& a, const SearchResult& b, std::size_t i) {
  EXPECT_EQ(a.status, b.status) << "query " << i;
  EXPECT_EQ(a.message, b.message) << "query " << i;
  EXPECT_EQ(a.waypoints, b.waypoints) << "query " << i;
  EXPECT_EQ(a.expansions, b.expansions) << "query " << i;
  EXPECT_EQ(a.los_checks, b.los_checks) << "query " << i;
  EXPECT_EQ(a.metrics.flight_cost, b.metrics.flight_cost) << "query " << i;
  EXPECT_EQ(a.metrics.length, b.metrics.length) << "query " << i;
}

}  // namespace

TEST(BatchPlanner, EqualsAFreshSearchPerQueryForAnyThreadCount) {
  std::mt19937 rng(31);
  for (int map = 0; map < 4; ++map) {
    const VoxelGrid g = randomGrid(rng, 18, 16, 6, 0.12 + 0.03 * map);
    std::vector<PlanQuery> queries(40);
    for (PlanQuery& q : queries) q = {randomPoint(rng, g), randomPoint(rng, g)};
    for (const SearchParams& params :
         {SearchParams::fast(), SearchParams::paper(), SearchParams::traditional()}) {
      std::vector<SearchResult> fresh;
      for (const PlanQuery& q : queries) fresh.push_back(GridSearch(g).plan(q.start, q.goal, params));
      std::size_t failed = 0;
      for (const SearchResult& r : fresh) failed += r.solved() ? 0 : 1;
      EXPECT_GT(failed, 0u) << "the random queries should include blocked ones";
      EXPECT_LT(failed, queries.size()) << "and solved ones";
      for (unsigned threads : {1u, 2u, 5u}) {
        BatchOptions options;
        options.threads = threads;
        options.params = params;
        const std::vector<SearchResult> batch = planMany(g, queries, options);
        ASSERT_EQ(batch.size(), queries.size());
        for (std::size_t i = 0; i < queries.size(); ++i) expectSame(batch[i], fresh[i], i);
      }
    }
  }
}

TEST(BatchPlanner, ProgressCountsEveryQueryOnce) {
  std::mt19937 rng(4);
  const VoxelGrid g = randomGrid(rng, 16, 16, 6, 0.1);
  std::vector<PlanQuery> queries(41);
  for (PlanQuery& q : queries) q = {randomPoint(rng, g), randomPoint(rng, g)};
  std::vector<std::size_t> seen;
  BatchOptions options;
  options.threads = 3;
  options.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, queries.size());
    seen.push_back(done);
  };
  planMany(g, queries, options);
  ASSERT_EQ(seen.size(), queries.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i + 1);
}

TEST(BatchPlanner, EmptyBatchAndThreadCount) {
  const VoxelGrid g(4, 4, 4, 1.0);
  EXPECT_TRUE(planMany(g, {}).empty());
  EXPECT_EQ(batchThreads(8, 3), 3u);
  EXPECT_EQ(batchThreads(2, 100), 2u);
  EXPECT_GE(batchThreads(0, 100), 1u);
  EXPECT_EQ(batchThreads(0, 0), 1u);
}

TEST(BatchPlanner, InvalidParamsAreRefusedBeforeAnyQuery) {
  const VoxelGrid g(4, 4, 4, 1.0);
  BatchOptions options;
  options.params.gamma = -1.0;
  bool called = false;
  options.progress = [&](std::size_t, std::size_t) { called = true; };
  EXPECT_THROW(planMany(g, {PlanQuery{{0.5, 0.5, 0.5}, {3.5, 3.5, 3.5}}}, options),
               std::invalid_argument);
  EXPECT_FALSE(called);
}

TEST(BatchPlanner, AFailedQueryKeepsItsPlace) {
  VoxelGrid g(10, 10, 3, 1.0);
  g.set(g.index(CellIndex{5, 5, 1}), Voxel::Obstacle);
  const std::vector<PlanQuery> queries = {
      {{0.5, 0.5, 0.5}, {9.5, 9.5, 2.5}},
      {{5.5, 5.5, 1.5}, {9.5, 9.5, 2.5}},   // start inside the obstacle
      {{0.5, 0.5, 0.5}, {50.0, 9.5, 2.5}},  // goal outside the map
      {{9.5, 0.5, 0.5}, {0.5, 9.5, 0.5}},
  };
  BatchOptions options;
  options.threads = 2;
  const std::vector<SearchResult> r = planMany(g, queries, options);
  EXPECT_EQ(r[0].status, SearchStatus::Solved);
  EXPECT_EQ(r[1].status, SearchStatus::InvalidStart);
  EXPECT_EQ(r[2].status, SearchStatus::InvalidGoal);
  EXPECT_EQ(r[3].status, SearchStatus::Solved);
  EXPECT_EQ(r[3].waypoints.front(), queries[3].start);
}
