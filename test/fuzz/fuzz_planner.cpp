// Fuzz target: the planners on a fuzzed small map and query.
//
// Input layout: byte 0-2 grid size (1 + b % 12 per axis), byte 3 resolution and buffer,
// bytes 4-27 start and goal (six 32-bit values mapped onto [-1, n + 1] cells, so points outside
// the map, on faces and inside obstacles all occur), byte 28 planner switches, then one bit per
// cell (1 = obstacle). Checks, for traditional and improved A* (and, with switch bit 3, the
// OMPL ImprovedAStar on the same map):
//  - plan() never throws for a bad query; a solved path begins and ends exactly at the query
//    points and no segment crosses an obstacle voxel (finite flight cost, recomputed);
//  - traditional and improved A* agree on whether a path exists (both search the same
//    26-connected graph; line of sight only shortcuts it).
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace {

using namespace skyplan;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_planner: %s\n", what);
    std::abort();
  }
}

double coord(const std::uint8_t* p, int n, double r, double origin) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  // [-1, n + 1] cells; 1/64-cell steps hit faces and corners exactly.
  const double cells = -1.0 + static_cast<double>(v % static_cast<std::uint32_t>((n + 2) * 64 + 1)) / 64.0;
  return origin + cells * r;
}

void checkResult(const VoxelGrid& g, const Eigen::Vector3d& s, const Eigen::Vector3d& t,
                 const SearchResult& res) {
  if (!res.solved()) {
    check(!res.message.empty(), "unsolved result without a message");
    check(res.waypoints.empty(), "unsolved result with waypoints");
    return;
  }
  check(res.waypoints.size() >= 2 || (res.waypoints.size() == 1 && s == t), "too few waypoints");
  check(res.waypoints.front() == s && res.waypoints.back() == t, "path does not join the query");
  const PathMetrics m = computePathMetrics(g, res.waypoints, 1.0);
  check(std::isfinite(m.flight_cost), "path crosses an obstacle (infinite flight cost)");
  for (std::size_t i = 1; i < res.waypoints.size(); ++i) {
    if (!lineOfSight(g, res.waypoints[i - 1], res.waypoints[i]) && std::getenv("FUZZ_DEBUG")) {
      for (const auto& w : res.waypoints) std::fprintf(stderr, "  wp %.17g %.17g %.17g\n", w.x(), w.y(), w.z());
      std::fprintf(stderr, "  bad segment %zu, expansions %zu\n", i, res.expansions);
    }
    check(lineOfSight(g, res.waypoints[i - 1], res.waypoints[i]), "a path segment touches an obstacle");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 29) return 0;
  static const bool quiet = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    return true;
  }();
  (void)quiet;
  const int nx = 1 + data[0] % 12, ny = 1 + data[1] % 12, nz = 1 + data[2] % 12;
  const double r = (data[3] & 1) ? 0.5 : 1.0;
  const int buffer_cells = (data[3] >> 1) % 3;
  const Eigen::Vector3d origin(-3.0, 7.0, 0.0);
  auto map = std::make_shared<UrbanMap>();
  map->grid = VoxelGrid(nx, ny, nz, r, origin);
  const std::uint8_t* bits = data + 29;
  const std::size_t nbits = (size - 29) * 8;
  for (std::size_t c = 0; c < map->grid.size() && c < nbits; ++c)
    if (bits[c / 8] >> (c % 8) & 1) map->grid.set(c, Voxel::Obstacle);
  if (buffer_cells > 0) applySafetyBuffer(map->grid, buffer_cells * r, 1);
  const VoxelGrid& g = map->grid;
  const Eigen::Vector3d s(coord(data + 4, nx, r, origin.x()), coord(data + 8, ny, r, origin.y()),
                          coord(data + 12, nz, r, origin.z()));
  const Eigen::Vector3d t(coord(data + 16, nx, r, origin.x()), coord(data + 20, ny, r, origin.y()),
                          coord(data + 24, nz, r, origin.z()));
  const std::uint8_t sw = data[28];

  GridSearch search(g);
  SearchParams improved = SearchParams::improved();
  improved.line_of_sight = (sw & 1) ? LineOfSightMode::Eager : LineOfSightMode::Lazy;
  improved.goal_line_of_sight = (sw & 2) != 0;
  improved.heuristic = (sw & 4) ? HeuristicType::Octile : HeuristicType::Euclidean;
  if (sw & 16) improved = SearchParams::fast();  // weighted, stride-2 lattice, refinement
  if (sw & 32) improved.refine = true;
  if (sw & 64) improved.stride = 3 - improved.stride;  // the lattice with the paper's weights too
  SearchLimits limits;
  limits.time_limit_seconds = 5.0;  // a hang shows as a libFuzzer timeout, not as this limit
  const SearchResult a = search.plan(s, t, SearchParams::traditional(), limits);
  const SearchResult b = search.plan(s, t, improved, limits);
  checkResult(g, s, t, a);
  checkResult(g, s, t, b);
  check(a.status != SearchStatus::Timeout && b.status != SearchStatus::Timeout, "timeout on a tiny map");
  check(a.solved() == b.solved(), "traditional and improved A* disagree on reachability");
  check(a.status == b.status, "traditional and improved A* give different statuses");
  // Same query again on the reused search: identical result (no state leaks between queries).
  const SearchResult a2 = search.plan(s, t, SearchParams::traditional(), limits);
  check(a2.status == a.status && a2.waypoints == a.waypoints, "second query differs from the first");

  if (sw & 8) {
    auto ss = createSimpleSetup(map, {});
    setStartAndGoal(*ss, s, t);
    ss->setPlanner(std::make_shared<ImprovedAStar>(ss->getSpaceInformation()));
    const ompl::base::PlannerStatus st = ss->solve(5.0);
    const bool exact = st == ompl::base::PlannerStatus::EXACT_SOLUTION;
    check(exact == b.solved() || !b.solved(), "OMPL ImprovedAStar fails where GridSearch succeeds");
  }
  return 0;
}
