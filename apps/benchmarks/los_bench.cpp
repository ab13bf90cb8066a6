// Line of sight in the search: the exact voxel walk against FCL's swept sphere (point UAV).
// Prints time per check on random segments, time per query of the improved A* with each backend,
// and whether both give the same paths. Usage: skyplan_los_bench [config.cfg] [segments] [runs]
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/FclSegmentChecker.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/search/SegmentTraversal.h"
#include "skyplan/source/MapSource.h"

#include <ompl/util/Console.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace skyplan;
using Clock = std::chrono::steady_clock;

static double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int main(int argc, char** argv) {
  const std::string cfg_path = argc > 1 ? argv[1] : std::string(SKYPLAN_DATA_DIR) + "/city25.cfg";
  const long n_segments = argc > 2 ? std::atol(argv[2]) : 20000;
  const int runs = argc > 3 ? std::atoi(argv[3]) : 5;
  if (n_segments < 1 || runs < 1) {
    std::fprintf(stderr, "usage: %s [config.cfg] [segments >= 1] [runs >= 1]\n", argv[0]);
    return 2;
  }
  try {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const ConfigFile cfg = ConfigFile::load(cfg_path);
    const ProblemConfig problem = parseProblemConfig(cfg);
    if (!problem.has_start || !problem.has_goal) {
      std::fprintf(stderr, "%s: [problem] needs start and goal\n", cfg_path.c_str());
      return 2;
    }
    auto map = std::make_shared<const UrbanMap>(
        buildConfigMap(parseMapConfig(cfg), problem));
    const Eigen::Vector3d start = resolveProblemPoint(problem, *map, problem.start);
    const Eigen::Vector3d goal = resolveProblemPoint(problem, *map, problem.goal);
    const VoxelGrid& g = map->grid;
    std::printf("map %s: %d x %d x %d cells of %.3g m\n", map->description.c_str(), g.nx(), g.ny(),
                g.nz(), g.resolution());

    // 1) Time per check on random segments: half short hops (<= 6 cells), half long jumps.
    const FclSegmentChecker fcl(map, 0.0);
    const VoxelWalkChecker walk(g);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Eigen::Vector3d lo = g.origin(), ext = g.maxCorner() - g.origin();
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segs;
    for (long i = 0; i < n_segments; ++i) {
      const Eigen::Vector3d p = lo + ext.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      Eigen::Vector3d q = lo + ext.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      if (i % 2 == 0) {
        q = p + 6.0 * g.resolution() * Eigen::Vector3d(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
        q = q.cwiseMax(lo).cwiseMin(g.maxCorner());
      }
      segs.emplace_back(p, q);
    }
    std::vector<char> a(segs.size()), b(segs.size());
    auto t0 = Clock::now();
    for (std::size_t i = 0; i < segs.size(); ++i) a[i] = walk.visible(segs[i].first, segs[i].second);
    const double t_walk = secondsSince(t0);
    t0 = Clock::now();
    for (std::size_t i = 0; i < segs.size(); ++i) b[i] = fcl.visible(segs[i].first, segs[i].second);
    const double t_fcl = secondsSince(t0);
    std::size_t agree = 0, free = 0;
    for (std::size_t i = 0; i < segs.size(); ++i) {
      agree += a[i] == b[i];
      free += a[i];
    }
    std::printf("per check (%zu segments, %zu free): voxel walk %.3f us, fcl %.3f us, fcl/walk %.1fx, "
                "agree %zu/%zu\n",
                segs.size(), free, 1e6 * t_walk / segs.size(), 1e6 * t_fcl / segs.size(),
                t_fcl / t_walk, agree, segs.size());

    // 2) Time per query of the improved A* (search core) with each backend; same paths?
    GridSearch search(g);
    std::vector<Eigen::Vector3d> paths[2];
    double best[2] = {1e300, 1e300};
    std::size_t checks[2] = {0, 0}, expansions[2] = {0, 0};
    for (int backend = 0; backend < 2; ++backend) {
      search.setSegmentChecker(backend == 0 ? nullptr : &fcl);
      for (int r = 0; r < runs; ++r) {
        t0 = Clock::now();
        const SearchResult res = search.plan(start, goal);
        const double t = secondsSince(t0);
        if (!res.solved()) {
          std::fprintf(stderr, "search failed: %s\n", res.message.c_str());
          return 1;
        }
        best[backend] = std::min(best[backend], t);
        paths[backend] = res.waypoints;
        checks[backend] = res.los_checks;
        expansions[backend] = res.expansions;
      }
    }
    bool same = paths[0].size() == paths[1].size();
    for (std::size_t i = 0; same && i < paths[0].size(); ++i) same = (paths[0][i] - paths[1][i]).norm() < 1e-12;
    std::printf("per query (GridSearch improved A*, best of %d): voxel %.4f s (%zu checks, %zu expansions), "
                "fcl %.4f s (%zu checks), fcl/voxel %.1fx, same path: %s (%zu waypoints)\n",
                runs, best[0], checks[0], expansions[0], best[1], checks[1], best[1] / best[0],
                same ? "yes" : "NO", paths[0].size());

    // 3) The same through OMPL: ImprovedAStar in SimpleSetup, los_backend = voxel | fcl.
    for (const char* backend : {"voxel", "fcl"}) {
      auto ss = createSimpleSetup(map, {});
      setStartAndGoal(*ss, start, goal);
      auto planner = std::make_shared<ImprovedAStar>(ss->getSpaceInformation());
      planner->setPreset("paper");  // the same search as the GridSearch figures above
      planner->params().setParam("los_backend", backend);
      ss->setPlanner(planner);
      ss->setup();
      double t_best = 1e300;
      for (int r = 0; r < runs; ++r) {
        ss->clear();
        t0 = Clock::now();
        const auto st = ss->solve(60.0);
        const double t = secondsSince(t0);
        if (st != ompl::base::PlannerStatus::EXACT_SOLUTION) {
          std::fprintf(stderr, "ImprovedAStar (%s) failed: %s\n", backend, st.asString().c_str());
          return 1;
        }
        t_best = std::min(t_best, t);
      }
      std::printf("per query (ImprovedAStar in SimpleSetup, los_backend=%s, best of %d): %.4f s, cost %.4f\n",
                  backend, runs, t_best,
                  ss->getProblemDefinition()->getSolutions().front().cost_.value());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
