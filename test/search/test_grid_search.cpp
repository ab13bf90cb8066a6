// The search core: traditional A* against a brute-force Dijkstra, the improved A*'s validity and
// switches, statuses and termination.
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/search/GridSearch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace skyplan;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

VoxelGrid randomGrid(std::mt19937& rng, int nx, int ny, int nz, double p_obstacle, bool buffer,
                     double resolution = 1.0) {
  VoxelGrid g(nx, ny, nz, resolution, Eigen::Vector3d(-2.0, 1.0, 0.0));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (u(rng) < p_obstacle) g.set(i, Voxel::Obstacle);
  if (buffer) {
    // Sprinkle extra buffer cells too, so buffer is not only the obstacles' ring.
    applySafetyBuffer(g, resolution, 1);
    for (std::size_t i = 0; i < g.size(); ++i)
      if (g.at(i) == Voxel::Free && u(rng) < 0.1) g.set(i, Voxel::Buffer);
  }
  return g;
}

/// Brute-force Dijkstra over every non-obstacle cell, 26-connected, the box rule written out,
/// edge cost = length + gamma x safety cost of the centre-to-centre segment (traverseSegment).
/// Returns the flight cost from point s to point t (via their cells' centres), or +inf.
/// Flight cost of the segment a -> b by the exact walk (+inf when it touches an obstacle).
double segmentFlightCost(const VoxelGrid& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         double gamma) {
  const SegmentInfo si = traverseSegment(g, a, b);
  return si.free ? si.length + gamma * 0.5 * si.buffer_length : kInf;
}

double dijkstra(const VoxelGrid& g, const Eigen::Vector3d& s, const Eigen::Vector3d& t,
                double gamma) {
  CellIndex sc, tc;
  if (!g.worldToCell(s, sc) || !g.worldToCell(t, tc)) return kInf;
  auto segCost = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return segmentFlightCost(g, a, b, gamma);
  };
  if (s == t) return 0.0;
  std::vector<double> dist(g.size(), kInf);
  using QE = std::pair<double, std::size_t>;
  std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
  const std::size_t si = g.index(sc), ti = g.index(tc);
  dist[si] = segCost(s, g.cellCenter(sc));
  pq.push({dist[si], si});
  while (!pq.empty()) {
    auto [d, u] = pq.top();
    pq.pop();
    if (d > dist[u]) continue;
    const CellIndex c = g.cellOf(u);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (!di && !dj && !dk) continue;
          const CellIndex n{c.i + di, c.j + dj, c.k + dk};
          if (!g.inBounds(n)) continue;
          bool ok = true;
          for (int k = std::min(c.k, n.k); ok && k <= std::max(c.k, n.k); ++k)
            for (int j = std::min(c.j, n.j); ok && j <= std::max(c.j, n.j); ++j)
              for (int i = std::min(c.i, n.i); ok && i <= std::max(c.i, n.i); ++i)
                ok = g.at(i, j, k) != Voxel::Obstacle;
          if (!ok) continue;
          const double nd = d + segCost(g.cellCenter(c), g.cellCenter(n));
          const std::size_t v = g.index(n);
          if (nd < dist[v]) {
            dist[v] = nd;
            pq.push({nd, v});
          }
        }
  }
  if (!std::isfinite(dist[ti])) return kInf;
  return dist[ti] + segCost(g.cellCenter(tc), t);
}

Eigen::Vector3d randomFreePoint(std::mt19937& rng, const VoxelGrid& g) {
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::uniform_int_distribution<std::size_t> pick(0, g.size() - 1);
  for (;;) {
    const std::size_t i = pick(rng);
    if (g.at(i) == Voxel::Obstacle) continue;
    const CellIndex c = g.cellOf(i);
    return g.origin() + Eigen::Vector3d(c.i + u(rng), c.j + u(rng), c.k + u(rng)) * g.resolution();
  }
}

bool adjacentCentres(const VoxelGrid& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const CellIndex ca = g.worldToCell(a), cb = g.worldToCell(b);
  if (a != g.cellCenter(ca) || b != g.cellCenter(cb)) return false;
  const int di = std::abs(ca.i - cb.i), dj = std::abs(ca.j - cb.j), dk = std::abs(ca.k - cb.k);
  return std::max(di, std::max(dj, dk)) == 1;
}

/// Every segment of the path is obstacle free by the exact touch set.
void expectPathClear(const VoxelGrid& g, const std::vector<Eigen::Vector3d>& wp) {
  for (std::size_t i = 1; i < wp.size(); ++i)
    for (const CellIndex& c : touchedCells(g, wp[i - 1], wp[i]))
      ASSERT_NE(g.at(c), Voxel::Obstacle) << "segment " << i << " touches an obstacle";
}

/// A grid search on the stride-2 lattice: the improved A* with its weights, line of sight and
/// shortcut off (the traditional A* itself is stride 1 only).
SearchParams latticeGridSearch() {
  SearchParams p = SearchParams::improved();
  p.adaptive_weights = false;
  p.line_of_sight = LineOfSightMode::Off;
  p.shortcut = false;
  p.stride = 2;
  return p;
}

}  // namespace

// Traditional A* is optimal for the flight cost: equal to Dijkstra on the same graph, with and
// without buffer and safety cost, for both heuristics. One GridSearch serves all queries of a map
// (so the reuse of its memory is exercised too).
TEST(GridSearch, TraditionalEqualsDijkstra) {
  std::mt19937 rng(2024);
  int solved = 0, unreachable = 0;
  for (int map = 0; map < 8; ++map) {
    const bool buffer = map % 2 == 1;
    const VoxelGrid g = randomGrid(rng, 14, 12, 7, 0.22 + 0.02 * map, buffer, map < 4 ? 1.0 : 0.5);
    GridSearch search(g);
    for (int q = 0; q < 12; ++q) {
      const Eigen::Vector3d s = randomFreePoint(rng, g), t = randomFreePoint(rng, g);
      for (const double gamma : {0.0, 1.0, 3.0}) {
        for (const HeuristicType h : {HeuristicType::Euclidean, HeuristicType::Octile}) {
          SearchParams p = SearchParams::traditional();
          p.gamma = gamma;
          p.heuristic = h;
          const SearchResult r = search.plan(s, t, p);
          const double ref = dijkstra(g, s, t, gamma);
          if (!std::isfinite(ref)) {
            EXPECT_EQ(r.status, SearchStatus::NoPath);
            ++unreachable;
            continue;
          }
          ASSERT_EQ(r.status, SearchStatus::Solved) << r.message;
          // Tolerance: sums of a few hundred edge costs computed in a different order.
          EXPECT_NEAR(r.metrics.flight_cost, ref, 1e-9 * (1.0 + ref));
          EXPECT_EQ(r.waypoints.front(), s);
          EXPECT_EQ(r.waypoints.back(), t);
          for (std::size_t i = 2; i + 1 < r.waypoints.size(); ++i)
            EXPECT_TRUE(adjacentCentres(g, r.waypoints[i - 1], r.waypoints[i]));
          expectPathClear(g, r.waypoints);
          ++solved;
        }
      }
    }
  }
  EXPECT_GT(solved, 300);
  EXPECT_GT(unreachable, 0);
}

// The improved A* in all its forms never touches an obstacle, starts and ends at the query's
// points, and its flight cost is never below the continuous lower bound (straight line).
TEST(GridSearch, ImprovedPathsAreClearAndExact) {
  std::mt19937 rng(99);
  int solved = 0, unreachable = 0;
  for (int map = 0; map < 6; ++map) {
    const VoxelGrid g = randomGrid(rng, 20, 18, 8, 0.2, map % 2 == 0);
    GridSearch search(g);
    for (int q = 0; q < 10; ++q) {
      const Eigen::Vector3d s = randomFreePoint(rng, g), t = randomFreePoint(rng, g);
      const double ref = dijkstra(g, s, t, 1.0);
      for (const LineOfSightMode los :
           {LineOfSightMode::Off, LineOfSightMode::Lazy, LineOfSightMode::Eager}) {
        for (const int variant : {0, 1, 2}) {
          // 0, 1: the paper's search without / with the shortcut; 2: on the stride-2 lattice.
          const bool shortcut = variant >= 1;
          SearchParams p = SearchParams::improved();
          p.line_of_sight = los;
          p.shortcut = shortcut;
          if (variant == 2) p.stride = 2;
          const SearchResult r = search.plan(s, t, p);
          if (!std::isfinite(ref)) {
            EXPECT_EQ(r.status, SearchStatus::NoPath);
            ++unreachable;
            continue;
          }
          ASSERT_TRUE(r.solved()) << r.message;
          ++solved;
          ASSERT_GE(r.waypoints.size(), 2u);
          EXPECT_EQ(r.waypoints.front(), s);
          EXPECT_EQ(r.waypoints.back(), t);
          expectPathClear(g, r.waypoints);
          EXPECT_GE(r.metrics.length, (t - s).norm() - 1e-9);
          EXPECT_EQ(r.metrics.path_nodes, r.waypoints.size());
          if (los == LineOfSightMode::Off && variant == 0) {
            // Grid path: not below the optimal grid cost (Dijkstra).
            EXPECT_GE(r.metrics.flight_cost, ref - 1e-9 * (1.0 + ref));
          }
        }
      }
    }
    // The random queries above are all reachable: also a goal walled in by obstacle cells (its
    // 26 neighbours), which every form must report as NoPath, as Dijkstra does.
    VoxelGrid sealed = g;
    const Eigen::Vector3d t = randomFreePoint(rng, g);
    const CellIndex tc = sealed.worldToCell(t);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const CellIndex n{tc.i + di, tc.j + dj, tc.k + dk};
          if ((di || dj || dk) && sealed.inBounds(n)) sealed.set(n.i, n.j, n.k, Voxel::Obstacle);
        }
    Eigen::Vector3d s = randomFreePoint(rng, sealed);
    while (sealed.worldToCell(s) == tc) s = randomFreePoint(rng, sealed);
    ASSERT_FALSE(std::isfinite(dijkstra(sealed, s, t, 1.0)));
    GridSearch walled(sealed);
    for (const LineOfSightMode los :
         {LineOfSightMode::Off, LineOfSightMode::Lazy, LineOfSightMode::Eager})
      for (const int variant : {0, 1, 2}) {
        SearchParams p = SearchParams::improved();
        p.line_of_sight = los;
        p.shortcut = variant >= 1;
        if (variant == 2) p.stride = 2;
        EXPECT_EQ(walled.plan(s, t, p).status, SearchStatus::NoPath) << "map " << map;
        ++unreachable;
      }
  }
  // The checks above ran on real paths, and the NoPath branch was taken too.
  EXPECT_GT(solved, 300);
  EXPECT_GT(unreachable, 0);
}

// Each switch does what it says.
TEST(GridSearch, SwitchesDoWhatTheySay) {
  std::mt19937 rng(5);
  const VoxelGrid g = randomGrid(rng, 30, 30, 6, 0.15, true);
  GridSearch search(g);
  int compared = 0;
  for (int q = 0; q < 15; ++q) {
    const Eigen::Vector3d s = randomFreePoint(rng, g), t = randomFreePoint(rng, g);
    SearchParams grid_only = SearchParams::improved();
    grid_only.line_of_sight = LineOfSightMode::Off;
    grid_only.shortcut = false;
    const SearchResult a = search.plan(s, t, grid_only);
    if (!a.solved()) continue;
    ++compared;
    // Line of sight off, shortcut off: a grid path, every node kept (each step a 26-move).
    EXPECT_EQ(a.los_checks, 2u);  // only the exact start and goal segments
    for (std::size_t i = 2; i + 1 < a.waypoints.size(); ++i)
      ASSERT_TRUE(adjacentCentres(g, a.waypoints[i - 1], a.waypoints[i]));
    // Shortcut on over the same search: never more nodes, never a higher flight cost.
    SearchParams sc = grid_only;
    sc.shortcut = true;
    const SearchResult b = search.plan(s, t, sc);
    ASSERT_TRUE(b.solved());
    EXPECT_EQ(b.expansions, a.expansions);
    EXPECT_LE(b.waypoints.size(), a.waypoints.size());
    EXPECT_LE(b.metrics.flight_cost, a.metrics.flight_cost * (1.0 + 1e-9));
    // The shortcut keeps a subsequence of the waypoints.
    std::size_t k = 0;
    for (const auto& w : b.waypoints) {
      while (k < a.waypoints.size() && a.waypoints[k] != w) ++k;
      ASSERT_LT(k, a.waypoints.size()) << "shortcut invented a waypoint";
    }
    // Adaptive weights off with every other ingredient off: exactly the traditional A*.
    SearchParams plain = grid_only;
    plain.adaptive_weights = false;
    const SearchResult c = search.plan(s, t, plain);
    const SearchResult d = search.plan(s, t, SearchParams::traditional());
    EXPECT_EQ(c.waypoints, d.waypoints);
    EXPECT_EQ(c.expansions, d.expansions);
    // Line of sight on: fewer nodes than the grid path on these open maps, and checks happen.
    SearchParams lazy = SearchParams::improved();
    lazy.shortcut = false;
    const SearchResult e = search.plan(s, t, lazy);
    ASSERT_TRUE(e.solved());
    EXPECT_GT(e.los_checks, 2u);
    EXPECT_LE(e.waypoints.size(), a.waypoints.size());
    // Eager checks at every relaxation: more checks than lazy.
    SearchParams eager = lazy;
    eager.line_of_sight = LineOfSightMode::Eager;
    const SearchResult f = search.plan(s, t, eager);
    ASSERT_TRUE(f.solved());
    if (e.expansions > 20) {
      EXPECT_GT(f.los_checks, e.los_checks);
    }
    // gamma = 0 ignores the buffer: its flight cost equals its length.
    SearchParams nosafety = SearchParams::improved();
    nosafety.gamma = 0.0;
    const SearchResult h = search.plan(s, t, nosafety);
    ASSERT_TRUE(h.solved());
    EXPECT_DOUBLE_EQ(h.metrics.flight_cost, h.metrics.length);
  }
  EXPECT_GT(compared, 10);
}

// The safety cost steers the path: with a high gamma the traditional A* avoids a buffer corridor
// it takes with gamma = 0.
TEST(GridSearch, SafetyCostAvoidsBuffer) {
  VoxelGrid g(21, 9, 1, 1.0);
  // A straight buffer lane along y = 4 and a free detour around it.
  for (int i = 1; i < 20; ++i) g.set(i, 4, 0, Voxel::Buffer);
  for (int i = 1; i < 20; ++i)
    for (int j = 1; j < 4; ++j) g.set(i, j, 0, Voxel::Buffer);
  for (int i = 1; i < 20; ++i)
    for (int j = 5; j < 8; ++j) g.set(i, j, 0, Voxel::Buffer);
  const Eigen::Vector3d s(0.5, 4.5, 0.5), t(20.5, 4.5, 0.5);
  GridSearch search(g);
  SearchParams p = SearchParams::traditional();
  p.gamma = 0.0;
  const SearchResult a = search.plan(s, t, p);
  p.gamma = 10.0;
  const SearchResult b = search.plan(s, t, p);
  ASSERT_TRUE(a.solved() && b.solved());
  EXPECT_NEAR(a.metrics.length, 20.0, 1e-9);
  EXPECT_NEAR(a.metrics.safety_cost, 0.5 * 19.0, 1e-9);
  EXPECT_NEAR(b.metrics.safety_cost, 0.0, 1e-9);  // rows j = 0 and j = 8 are free
  EXPECT_GT(b.metrics.length, a.metrics.length);
  EXPECT_LT(b.metrics.flight_cost, a.metrics.length + 10.0 * a.metrics.safety_cost);
}

TEST(GridSearch, Statuses) {
  VoxelGrid g(10, 10, 5, 1.0);
  g.fillBox({4, 4, 0}, {5, 5, 3}, Voxel::Obstacle);  // a building
  // An enclosed cell: a hollow box around (8, 8, 2).
  g.fillBox({7, 7, 1}, {9, 9, 3}, Voxel::Obstacle);
  g.set(8, 8, 2, Voxel::Free);
  GridSearch search(g);
  const Eigen::Vector3d free_pt(1.5, 1.5, 1.5);

  SearchResult r = search.plan({4.5, 4.5, 1.5}, free_pt);
  EXPECT_EQ(r.status, SearchStatus::InvalidStart);
  EXPECT_NE(r.message.find("start"), std::string::npos);
  EXPECT_NE(r.message.find("obstacle"), std::string::npos);

  r = search.plan(free_pt, {12.0, 1.0, 1.0});
  EXPECT_EQ(r.status, SearchStatus::InvalidGoal);
  EXPECT_NE(r.message.find("outside"), std::string::npos);
  r = search.plan(free_pt, {1.0, 1.0, -0.5});  // below the ground
  EXPECT_EQ(r.status, SearchStatus::InvalidGoal);
  r = search.plan({NAN, 1.0, 1.0}, free_pt);
  EXPECT_EQ(r.status, SearchStatus::InvalidStart);

  for (const SearchParams& p :
       {SearchParams::improved(), SearchParams::traditional(), SearchParams::fast()}) {
    r = search.plan(free_pt, {8.5, 8.5, 2.5}, p);
    EXPECT_EQ(r.status, SearchStatus::NoPath);
    EXPECT_TRUE(r.waypoints.empty());
    EXPECT_GT(r.expansions, 100u);

    r = search.plan(free_pt, free_pt, p);
    EXPECT_EQ(r.status, SearchStatus::Solved);
    ASSERT_EQ(r.waypoints.size(), 2u);
    EXPECT_EQ(r.metrics.length, 0.0);

    // Start and goal in the same cell.
    r = search.plan({1.2, 1.2, 1.2}, {1.8, 1.7, 1.3}, p);
    ASSERT_TRUE(r.solved());
    EXPECT_EQ(r.waypoints.front(), Eigen::Vector3d(1.2, 1.2, 1.2));
    EXPECT_EQ(r.waypoints.back(), Eigen::Vector3d(1.8, 1.7, 1.3));
  }
  // A start on the face of an obstacle cell touches it.
  r = search.plan({4.0, 1.5, 1.5}, free_pt);
  EXPECT_EQ(r.status, SearchStatus::Solved);  // (4,1,1) is free: the face x=4 borders cell 3 and 4
  r = search.plan({6.0, 4.5, 1.5}, free_pt);  // face of building cell (5, 4, 1)
  EXPECT_EQ(r.status, SearchStatus::InvalidStart);
  EXPECT_NE(r.message.find("face"), std::string::npos);
  // ... also when the goal is the same point (found by fuzz_planner: the trivial path used to be
  // returned before the face check).
  r = search.plan({6.0, 4.5, 1.5}, {6.0, 4.5, 1.5});
  EXPECT_EQ(r.status, SearchStatus::InvalidStart);
  EXPECT_TRUE(r.waypoints.empty());
}

TEST(GridSearch, InvalidParamsThrow) {
  VoxelGrid g(4, 4, 4, 1.0);
  GridSearch search(g);
  SearchParams p;
  p.gamma = -1.0;
  EXPECT_THROW(search.plan({0.5, 0.5, 0.5}, {3.5, 3.5, 3.5}, p), std::invalid_argument);
  p = SearchParams{};
  p.alpha0 = NAN;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = SearchParams{};
  p.beta_min = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = SearchParams{};
  p.alpha0 = 0.5;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = SearchParams{};
  for (const int stride : {0, 3, -2}) {
    p.stride = stride;
    EXPECT_THROW(p.validate(), std::invalid_argument) << stride;
  }
  p.stride = 2;
  EXPECT_NO_THROW(p.validate());
  p.safety_mode = SafetyCostMode::PerNode;  // the lattice skips cells the per-node reading charges
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_NO_THROW(SearchParams::traditional().validate());
  EXPECT_NO_THROW(SearchParams::fast().validate());
  EXPECT_NO_THROW(SearchParams::precise().validate());
}

// The algorithm is a named field: traditional() names the traditional A*, every other preset
// (and the field defaults) the improved A*; the tools' names round-trip.
TEST(GridSearch, AlgorithmIsNamed) {
  EXPECT_EQ(SearchParams::traditional().algorithm, SearchAlgorithm::TraditionalAStar);
  for (const SearchParams& p : {SearchParams{}, SearchParams::paper(), SearchParams::improved(),
                                SearchParams::fast(), SearchParams::precise()})
    EXPECT_EQ(p.algorithm, SearchAlgorithm::ImprovedAStar);
  EXPECT_STREQ(toString(SearchAlgorithm::ImprovedAStar), "improved_astar");
  EXPECT_STREQ(toString(SearchAlgorithm::TraditionalAStar), "astar");
  for (const SearchAlgorithm a : {SearchAlgorithm::ImprovedAStar, SearchAlgorithm::TraditionalAStar})
    EXPECT_EQ(parseSearchAlgorithm(toString(a)), a);
  try {
    parseSearchAlgorithm("theta");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'theta'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("improved_astar"), std::string::npos) << e.what();
  }
}

// The traditional A* with an improved-only switch on is a contradiction: refused with a message
// naming the switch, by validate() and by plan(). alpha0, beta0 and their bounds are not read
// (alpha = beta = 1): any valid value gives the same search.
TEST(GridSearch, TraditionalRefusesImprovedOnlySwitches) {
  VoxelGrid g(8, 8, 4, 1.0);
  g.fillBox({3, 0, 0}, {3, 5, 3}, Voxel::Obstacle);
  GridSearch search(g);
  const Eigen::Vector3d s(0.5, 0.5, 0.5), t(7.5, 1.5, 2.5);
  const std::vector<std::pair<std::function<void(SearchParams&)>, const char*>> bad = {
      {[](SearchParams& p) { p.adaptive_weights = true; }, "adaptive_weights must be false"},
      {[](SearchParams& p) { p.line_of_sight = LineOfSightMode::Lazy; }, "line_of_sight must be Off"},
      {[](SearchParams& p) { p.line_of_sight = LineOfSightMode::Eager; }, "line_of_sight must be Off"},
      {[](SearchParams& p) { p.stride = 2; }, "stride must be 1"},
      {[](SearchParams& p) { p.goal_line_of_sight = true; }, "goal_line_of_sight must be false"},
  };
  for (const auto& [set, message] : bad) {
    SearchParams p = SearchParams::traditional();
    set(p);
    try {
      p.validate();
      ADD_FAILURE() << "no throw for " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("traditional A*"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    EXPECT_THROW(search.plan(s, t, p), std::invalid_argument) << message;
    // The same switches under the improved A*'s name are a valid configuration.
    p.algorithm = SearchAlgorithm::ImprovedAStar;
    EXPECT_NO_THROW(p.validate()) << message;
    EXPECT_TRUE(search.plan(s, t, p).solved()) << message;
  }
  // The field defaults with the traditional name: adaptive_weights is on there.
  SearchParams named;
  named.algorithm = SearchAlgorithm::TraditionalAStar;
  EXPECT_THROW(named.validate(), std::invalid_argument);
  SearchParams unknown = SearchParams::traditional();
  unknown.algorithm = static_cast<SearchAlgorithm>(7);
  EXPECT_THROW(unknown.validate(), std::invalid_argument);
  // What the traditional A* reads: gamma, heuristic, safety reading, shortcut, refine.
  SearchParams post = SearchParams::traditional();
  post.shortcut = true;
  post.refine = true;
  post.heuristic = HeuristicType::Octile;
  post.safety_mode = SafetyCostMode::PerNode;
  post.gamma = 3.0;
  EXPECT_NO_THROW(post.validate());
  // What it does not read: the weights.
  const SearchResult ref = search.plan(s, t, SearchParams::traditional());
  ASSERT_TRUE(ref.solved());
  SearchParams weights = SearchParams::traditional();
  weights.alpha0 = weights.alpha_max = 3.0;
  weights.beta0 = 2.0;
  weights.beta_min = 0.5;
  const SearchResult w = search.plan(s, t, weights);
  EXPECT_EQ(w.waypoints, ref.waypoints);
  EXPECT_EQ(w.expansions, ref.expansions);
}

// The traditional A* has a loop of its own (compact nodes, the bucket queue). On random maps it
// pops what the improved A*'s loop pops for the same priority: the improved A* with unit
// weights (alpha0 = beta0 = alpha_max = beta_min = 1 keep adaptive_weights on, so the improved
// loop runs) gives the same expansions and path. Both open tables pop lower F, then deeper G;
// entries equal in both may leave in another order (OpenList.h), which the octile heuristic's
// exact ties meet: there the two give paths of the same (optimal) flight cost. The improved A*
// without adaptive weights, line of sight or the lattice is answered by the traditional loop
// itself: the same expansions and path as the traditional A*, whatever the heuristic.
TEST(GridSearch, TraditionalLoopEqualsTheImprovedLoop) {
  std::mt19937 rng(4242);
  int same_pops = 0, same_cost = 0, unreachable = 0;
  for (int map = 0; map < 8; ++map) {
    const VoxelGrid g = randomGrid(rng, 16, 13, 7, 0.1 + 0.07 * map, map % 2 == 0,
                                   map < 4 ? 1.0 : 0.5);
    GridSearch search(g);
    for (int q = 0; q < 8; ++q) {
      const Eigen::Vector3d s = randomFreePoint(rng, g), t = randomFreePoint(rng, g);
      for (const double gamma : {0.0, 1.0, 3.0})
        for (const HeuristicType h : {HeuristicType::Euclidean, HeuristicType::Octile})
          for (const SafetyCostMode m : {SafetyCostMode::PerMetre, SafetyCostMode::PerNode})
            for (const bool shortcut : {false, true}) {
              SCOPED_TRACE(testing::Message() << "map " << map << " query " << q << " gamma "
                                              << gamma << " octile " << (h == HeuristicType::Octile)
                                              << " per_node " << (m == SafetyCostMode::PerNode)
                                              << " shortcut " << shortcut);
              SearchParams trad = SearchParams::traditional();
              trad.gamma = gamma;
              trad.heuristic = h;
              trad.safety_mode = m;
              trad.shortcut = shortcut;
              SearchParams unit = trad;  // the improved loop
              unit.algorithm = SearchAlgorithm::ImprovedAStar;
              unit.adaptive_weights = true;
              unit.alpha0 = unit.beta0 = unit.alpha_max = unit.beta_min = 1.0;
              SearchParams plain = trad;  // the improved A*'s name, the traditional loop
              plain.algorithm = SearchAlgorithm::ImprovedAStar;
              const SearchResult a = search.plan(s, t, trad);
              const SearchResult b = search.plan(s, t, unit);
              const SearchResult c = search.plan(s, t, plain);
              ASSERT_EQ(a.status, b.status);
              ASSERT_EQ(a.status, c.status);
              EXPECT_EQ(a.expansions, c.expansions);
              EXPECT_EQ(a.waypoints, c.waypoints);
              if (!a.solved()) {
                ++unreachable;
                continue;
              }
              if (h == HeuristicType::Euclidean) {
                EXPECT_EQ(a.expansions, b.expansions);
                EXPECT_EQ(a.waypoints, b.waypoints);
                ++same_pops;
              } else if (!shortcut) {
                EXPECT_NEAR(a.metrics.flight_cost, b.metrics.flight_cost,
                            1e-12 * (1.0 + a.metrics.flight_cost));
                ++same_cost;
              }
            }
    }
  }
  EXPECT_GT(same_pops, 600);
  EXPECT_GT(same_cost, 300);
  EXPECT_GT(unreachable, 0);
}

// A stopped search returns promptly with its status.
TEST(GridSearch, TimeoutAndCancel) {
  VoxelGrid g(200, 200, 50, 1.0);
  // A wall with no gap makes the goal unreachable, so the search would run through 2M cells.
  g.fillBox({100, 0, 0}, {100, 199, 49}, Voxel::Obstacle);
  GridSearch search(g);
  const Eigen::Vector3d s(1.5, 1.5, 1.5), t(198.5, 198.5, 1.5);
  SearchLimits lim;
  lim.time_limit_seconds = 0.005;
  auto t0 = std::chrono::steady_clock::now();
  SearchResult r = search.plan(s, t, SearchParams::traditional(), lim);
  double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, SearchStatus::Timeout);
  EXPECT_LT(el, 0.5);  // generous: a loaded CI machine; the poll period is 256 expansions

  std::atomic<int> calls{0};
  SearchLimits cancel;
  cancel.cancel = [&] { return ++calls > 3; };
  r = search.plan(s, t, SearchParams::improved(), cancel);
  EXPECT_EQ(r.status, SearchStatus::Cancelled);
  EXPECT_LE(r.expansions, 5u * 256u);

  // After stopped queries the same object still answers correctly.
  const SearchResult ok = search.plan(s, {98.5, 198.5, 1.5}, SearchParams::traditional());
  ASSERT_TRUE(ok.solved());
  GridSearch fresh(g);
  const SearchResult ref = fresh.plan(s, {98.5, 198.5, 1.5}, SearchParams::traditional());
  EXPECT_EQ(ok.waypoints, ref.waypoints);
  EXPECT_EQ(ok.expansions, ref.expansions);
}

TEST(GridSearch, PerNodeSafetyReadingAndCustomChecker) {
  std::mt19937 rng(17);
  const VoxelGrid g = randomGrid(rng, 16, 16, 5, 0.15, true);
  GridSearch search(g);
  const Eigen::Vector3d s = randomFreePoint(rng, g), t = randomFreePoint(rng, g);
  SearchParams p = SearchParams::improved();
  p.safety_mode = SafetyCostMode::PerNode;
  const SearchResult r = search.plan(s, t, p);
  if (r.solved()) expectPathClear(g, r.waypoints);

  // A checker that refuses every jump longer than 1.8 cells: line of sight degenerates to
  // near-grid moves, and the path still ends exactly.
  struct ShortOnly : SegmentChecker {
    const VoxelGrid& g;
    explicit ShortOnly(const VoxelGrid& grid) : g(grid) {}
    bool visible(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
      return (a - b).norm() <= 1.8 && lineOfSight(g, a, b);
    }
  } checker(g);
  search.setSegmentChecker(&checker);
  const SearchResult c = search.plan(s, t);
  search.setSegmentChecker(nullptr);
  if (c.solved()) {
    for (std::size_t i = 1; i < c.waypoints.size(); ++i)
      EXPECT_LE((c.waypoints[i] - c.waypoints[i - 1]).norm(), 1.8 + 1e-9);
    EXPECT_EQ(c.waypoints.back(), t);
  }
}

namespace {

/// Brute-force Dijkstra on the stride-2 lattice (SearchParams::stride): nodes are the non-obstacle
/// cells with even indices, edges the 26 moves c -> c + 2d costed by traverseSegment (an
/// independent check of the search's corner-cutting boxes and buffer measure); the start point
/// connects to the lattice cells within one cell of its own, the goal point likewise, by free
/// segments. Returns the flight cost, or +inf when the lattice does not connect them.
double latticeDijkstra(const VoxelGrid& g, const Eigen::Vector3d& s, const Eigen::Vector3d& t,
                       double gamma) {
  CellIndex sc, tc;
  if (!g.worldToCell(s, sc) || !g.worldToCell(t, tc)) return kInf;
  auto segCost = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return segmentFlightCost(g, a, b, gamma);
  };
  auto around = [](int c, int n) {
    std::vector<int> out;
    if (c % 2 == 0) out.push_back(c);
    else {
      if (c - 1 >= 0) out.push_back(c - 1);
      if (c + 1 < n) out.push_back(c + 1);
    }
    return out;
  };
  auto near = [&](const CellIndex& c) {
    std::vector<CellIndex> out;
    for (int k : around(c.k, g.nz()))
      for (int j : around(c.j, g.ny()))
        for (int i : around(c.i, g.nx()))
          if (g.at(i, j, k) != Voxel::Obstacle) out.push_back({i, j, k});
    return out;
  };
  std::vector<double> dist(g.size(), kInf);
  using QE = std::pair<double, std::size_t>;
  std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
  for (const CellIndex& c : near(sc)) {
    const double d = segCost(s, g.cellCenter(c));
    if (d < dist[g.index(c)]) {
      dist[g.index(c)] = d;
      pq.push({d, g.index(c)});
    }
  }
  while (!pq.empty()) {
    auto [d, u] = pq.top();
    pq.pop();
    if (d > dist[u]) continue;
    const CellIndex c = g.cellOf(u);
    for (int dk = -2; dk <= 2; dk += 2)
      for (int dj = -2; dj <= 2; dj += 2)
        for (int di = -2; di <= 2; di += 2) {
          if (!di && !dj && !dk) continue;
          const CellIndex n{c.i + di, c.j + dj, c.k + dk};
          if (!g.inBounds(n) || g.at(n) == Voxel::Obstacle) continue;
          const double nd = d + segCost(g.cellCenter(c), g.cellCenter(n));
          if (nd < dist[g.index(n)]) {
            dist[g.index(n)] = nd;
            pq.push({nd, g.index(n)});
          }
        }
  }
  double best = kInf;
  for (const CellIndex& c : near(tc)) best = std::min(best, dist[g.index(c)] + segCost(g.cellCenter(c), t));
  return best;
}

}  // namespace

// The stride-2 lattice as a plain grid search (no weights, no line of sight, no post-processing)
// is optimal on the lattice graph: equal to a brute-force Dijkstra whose edges the exact voxel
// walk costs; where the lattice does not connect the points, the search falls back to every cell
// and equals the cell graph's Dijkstra.
TEST(GridSearch, StrideTwoLatticeEqualsItsDijkstra) {
  std::mt19937 rng(77);
  int on_lattice = 0, fell_back = 0, unreachable = 0;
  for (int map = 0; map < 8; ++map) {
    // Sparse obstacles and many scattered buffer cells (so that safety costs steer the paths),
    // then denser maps (so that the lattice is cut and some goals are unreachable).
    static const double density[8] = {0.03, 0.06, 0.1, 0.15, 0.25, 0.35, 0.5, 0.6};
    VoxelGrid g = randomGrid(rng, 17, 14, 9, density[map], map % 2 == 0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (map < 4)
      for (std::size_t i = 0; i < g.size(); ++i)
        if (g.at(i) == Voxel::Free && u(rng) < 0.35) g.set(i, Voxel::Buffer);
    GridSearch search(g);
    for (int q = 0; q < 10; ++q) {
      const Eigen::Vector3d s = randomFreePoint(rng, g), t = randomFreePoint(rng, g);
      for (const double gamma : {0.0, 1.0, 3.0}) {
        SearchParams p = latticeGridSearch();
        p.gamma = gamma;
        const SearchResult r = search.plan(s, t, p);
        const double lat = latticeDijkstra(g, s, t, gamma), cells = dijkstra(g, s, t, gamma);
        if (!std::isfinite(cells)) {
          EXPECT_EQ(r.status, SearchStatus::NoPath);
          ++unreachable;
          continue;
        }
        ASSERT_TRUE(r.solved()) << r.message;
        EXPECT_EQ(r.waypoints.front(), s);
        EXPECT_EQ(r.waypoints.back(), t);
        expectPathClear(g, r.waypoints);
        if (std::isfinite(lat)) {
          EXPECT_NEAR(r.metrics.flight_cost, lat, 1e-9 * (1.0 + lat)) << "map " << map << " q " << q;
          ++on_lattice;
        } else {
          EXPECT_NEAR(r.metrics.flight_cost, cells, 1e-9 * (1.0 + cells));
          ++fell_back;
        }
      }
    }
  }
  EXPECT_GT(on_lattice, 60);
  EXPECT_GT(fell_back, 0);
  EXPECT_GT(unreachable, 0);
}

// The fast and precise presets (stride 2) on hand-made maps: a straight line in the open; a wall
// whose only hole the lattice cannot pass (the search falls back to every cell and goes through
// it); a start in a pocket with no free lattice cell around it.
TEST(GridSearch, StrideTwoPresetsOnHandMadeMaps) {
  {
    VoxelGrid g(20, 20, 8, 1.0);
    GridSearch search(g);
    for (const SearchParams& p : {SearchParams::fast(), SearchParams::precise()}) {
      const SearchResult r = search.plan({1.3, 2.2, 1.7}, {18.6, 17.1, 5.2}, p);
      ASSERT_TRUE(r.solved()) << r.message;
      EXPECT_EQ(r.waypoints.size(), 2u);
      EXPECT_NEAR(r.metrics.length, (Eigen::Vector3d(18.6, 17.1, 5.2) - Eigen::Vector3d(1.3, 2.2, 1.7)).norm(), 1e-9);
    }
  }
  {
    // A wall x = 5 across the whole map with one hole, at the odd cell (5, 5, 3).
    VoxelGrid g(12, 12, 8, 1.0);
    g.fillBox({5, 0, 0}, {5, 11, 7}, Voxel::Obstacle);
    g.set(5, 5, 3, Voxel::Free);
    GridSearch search(g);
    const Eigen::Vector3d s(1.5, 1.5, 1.5), t(10.5, 10.5, 6.5);
    const SearchParams lattice_only = latticeGridSearch();
    EXPECT_FALSE(std::isfinite(latticeDijkstra(g, s, t, 1.0)));  // the map is what it says
    for (const SearchParams& p : {SearchParams::fast(), SearchParams::precise(), lattice_only}) {
      const SearchResult r = search.plan(s, t, p);
      ASSERT_TRUE(r.solved()) << r.message;
      expectPathClear(g, r.waypoints);
      bool through_hole = false;
      for (std::size_t i = 1; i < r.waypoints.size(); ++i)
        for (const CellIndex& c : touchedCells(g, r.waypoints[i - 1], r.waypoints[i]))
          through_hole |= c == CellIndex{5, 5, 3};
      EXPECT_TRUE(through_hole);
    }
  }
  {
    // The start's cell (3, 3, 3) is free, every lattice cell within one cell of it an obstacle.
    VoxelGrid g(12, 12, 8, 1.0);
    for (int k : {2, 4})
      for (int j : {2, 4})
        for (int i : {2, 4}) g.set(i, j, k, Voxel::Obstacle);
    GridSearch search(g);
    const SearchResult r = search.plan({3.5, 3.5, 3.5}, {10.5, 9.5, 6.5}, SearchParams::fast());
    ASSERT_TRUE(r.solved()) << r.message;
    expectPathClear(g, r.waypoints);
    EXPECT_EQ(r.waypoints.front(), Eigen::Vector3d(3.5, 3.5, 3.5));
  }
}

TEST(PathMetrics, FiguresOfAKnownPath) {
  VoxelGrid g(10, 10, 3, 1.0);
  g.set(2, 0, 0, Voxel::Buffer);
  const std::vector<Eigen::Vector3d> wp = {{0.5, 0.5, 0.5}, {4.5, 0.5, 0.5}, {4.5, 4.5, 0.5},
                                           {4.5, 4.5, 2.5}};
  const PathMetrics m = computePathMetrics(g, wp, 2.0);
  EXPECT_EQ(m.path_nodes, 4u);
  EXPECT_NEAR(m.length, 10.0, 1e-12);
  EXPECT_NEAR(m.safety_cost, 0.5, 1e-12);  // 1 m inside the buffer cell
  EXPECT_NEAR(m.flight_cost, 11.0, 1e-12);
  EXPECT_EQ(m.turns, 2u);
  EXPECT_NEAR(m.total_turn_deg, 180.0, 1e-9);
  EXPECT_NEAR(m.max_turn_deg, 90.0, 1e-9);
}
