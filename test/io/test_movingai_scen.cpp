// The traditional A* in benchmark mode (gamma 0, no buffer, octile heuristic) reproduces the
// optimal costs of the Moving AI 3D benchmark (Simple.3dmap): a fixed sample of its problems
// here; the full 10,000 in `skyplan scen` / skyplan_search_bench.
#include "skyplan/io/MovingAiIO.h"
#include "skyplan/search/GridSearch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace skyplan;

TEST(MovingAiScen, SimpleSampleMatchesOptimum) {
  const std::string dir = SKYPLAN_DATA_DIR;
  const VoxelGrid g = readMovingAiMap(dir + "/Simple.3dmap");
  const MovingAiScenario sc = readMovingAiScenario(dir + "/Simple.3dmap.3dscen");
  ASSERT_EQ(sc.problems.size(), 10000u);
  SearchParams p = SearchParams::traditional();
  p.gamma = 0.0;
  p.heuristic = HeuristicType::Octile;
  GridSearch search(g);
  // Every 10th problem: 1,000 problems spread over the file, which is sorted by length bucket,
  // so short and long problems are both sampled.
  int checked = 0;
  for (std::size_t i = 0; i < sc.problems.size(); i += 10) {
    const MovingAiProblem& pr = sc.problems[i];
    const SearchResult r = search.plan(g.cellCenter(pr.start), g.cellCenter(pr.goal), p);
    ASSERT_TRUE(r.solved()) << "line " << pr.line << ": " << r.message;
    // The file prints 8 decimals; the benchmark's own matching tolerance is 1e-4.
    EXPECT_NEAR(r.metrics.length, pr.optimal_cost, 1e-4) << "line " << pr.line;
    ++checked;
  }
  EXPECT_EQ(checked, 1000);
}

// Corner cutting would make many problems cheaper than the optimum: the Euclidean heuristic gives
// the same costs (heuristic choice does not change optimality).
TEST(MovingAiScen, EuclideanHeuristicGivesTheSameCosts) {
  const std::string dir = SKYPLAN_DATA_DIR;
  const VoxelGrid g = readMovingAiMap(dir + "/Simple.3dmap");
  const MovingAiScenario sc = readMovingAiScenario(dir + "/Simple.3dmap.3dscen");
  SearchParams p = SearchParams::traditional();
  p.gamma = 0.0;
  GridSearch search(g);
  for (std::size_t i = 5; i < sc.problems.size(); i += 250) {
    const MovingAiProblem& pr = sc.problems[i];
    const SearchResult r = search.plan(g.cellCenter(pr.start), g.cellCenter(pr.goal), p);
    ASSERT_TRUE(r.solved());
    EXPECT_NEAR(r.metrics.length, pr.optimal_cost, 1e-4) << "line " << pr.line;
  }
}
