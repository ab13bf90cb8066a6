// The flyable trajectory (skyplan/trajectory/Trajectory.h) on 20-waypoint routes of real plans:
// time per trajectory (blends checked against the map, profile, samples every 0.1 s) against
// the target of 1 ms, and against the baseline run in the same process: the same call with no
// blends (max_deviation 0: a stop at every waypoint, each leg its own trapezoid). Also the flown
// durations of both. The map's distance field is built once per map (printed apart), as a tool
// planning many trajectories on one map does.
// Usage: skyplan_trajectory_bench [config.cfg] [routes] [runs] [uav_radius]
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapSource.h"
#include "skyplan/trajectory/Trajectory.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <string>
#include <vector>

using namespace skyplan;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// CPU time of this thread: a call's own work, without the time the machine ran others.
double threadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Eigen::Vector3d randomFree(std::mt19937& rng, const VoxelGrid& g) {
  std::uniform_int_distribution<int> x(0, g.nx() - 1), y(0, g.ny() - 1), z(0, g.nz() - 1);
  for (;;) {
    const int i = x(rng), j = y(rng), k = z(rng);
    if (g.at(i, j, k) == Voxel::Free) return g.cellCenter(i, j, k);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cfg_path = argc > 1 ? argv[1] : std::string(SKYPLAN_DATA_DIR) + "/city25.cfg";
  const int n_routes = argc > 2 ? std::atoi(argv[2]) : 50;
  const int runs = argc > 3 ? std::atoi(argv[3]) : 20;
  const double radius = argc > 4 ? std::atof(argv[4]) : 0.0;
  if (n_routes < 1 || runs < 1 || !(radius >= 0.0)) {
    std::fprintf(stderr, "usage: %s [config.cfg] [routes >= 1] [runs >= 1] [uav_radius >= 0]\n",
                 argv[0]);
    return 2;
  }
  try {
    const ConfigFile cfg = ConfigFile::load(cfg_path);
    const UrbanMap map = buildConfigMap(parseMapConfig(cfg), parseProblemConfig(cfg));
    const VoxelGrid& g = map.grid;
    std::printf("map %s: %d x %d x %d cells of %.3g m\n", map.description.c_str(), g.nx(), g.ny(),
                g.nz(), g.resolution());
    auto t0 = Clock::now();
    const DistanceField df(g);
    std::printf("distance field (once per map): %.3f ms\n", 1e3 * secondsSince(t0));

    // 20-waypoint routes: chains of real plans (the fast preset) between random free cells,
    // cut at 20 waypoints, so every route is a planner's free polyline.
    std::mt19937 rng(2026);
    GridSearch search(g);
    std::vector<std::vector<Eigen::Vector3d>> routes;
    int attempts = 0;
    while (int(routes.size()) < n_routes && attempts < 100 * n_routes) {
      std::vector<Eigen::Vector3d> route{randomFree(rng, g)};
      while (route.size() < 20 && attempts++ < 100 * n_routes) {
        const SearchResult r = search.plan(route.back(), randomFree(rng, g), SearchParams::fast());
        if (!r.solved()) continue;
        route.insert(route.end(), r.waypoints.begin() + 1, r.waypoints.end());
      }
      if (route.size() >= 20) {
        route.resize(20);
        routes.push_back(std::move(route));
      }
    }
    if (routes.empty()) {
      std::fprintf(stderr, "%s: no route found\n", cfg_path.c_str());
      return 1;
    }
    double mean_len = 0.0;
    for (const auto& r : routes)
      for (std::size_t i = 1; i < r.size(); ++i) mean_len += (r[i] - r[i - 1]).norm();
    mean_len /= double(routes.size());
    std::printf("%zu routes of 20 waypoints (chained fast-preset plans), mean length %.1f m; "
                "%d runs each; uav_radius %g m; default limits (10 m/s, 2.5 m/s^2, climb 3, "
                "descent 2), samples every 0.1 s\n",
                routes.size(), mean_len, runs, radius);

    VehicleLimits limits;
    limits.uav_radius = radius;
    TrajectoryOptions blended, stop;
    stop.max_deviation = 0.0;
    // Per route: the median over its runs of each variant, interleaved so both see the same
    // machine state; then the median and the maximum over the routes.
    std::vector<double> t_blend, t_stop, worst_blend, worst_stop, dur_blend, dur_stop;
    std::size_t free_count = 0, samples = 0, over = 0, calls = 0;
    double cpu_max = 0.0;
    double sink = 0.0;
    for (const auto& route : routes) {
      std::vector<double> a, b;
      for (int k = 0; k < runs; ++k) {
        t0 = Clock::now();
        const double c0 = threadSeconds();
        const Trajectory tb = planTrajectory(route, limits, g, df, blended);
        a.push_back(secondsSince(t0));
        cpu_max = std::max(cpu_max, threadSeconds() - c0);
        over += a.back() > 1e-3;
        ++calls;
        t0 = Clock::now();
        const Trajectory ts = planTrajectory(route, limits, g, df, stop);
        b.push_back(secondsSince(t0));
        sink += tb.duration + ts.duration;
        if (k == 0) {
          dur_blend.push_back(tb.duration);
          dur_stop.push_back(ts.duration);
          free_count += tb.collision_free;
          samples += tb.samples.size();
        }
      }
      t_blend.push_back(median(a));
      t_stop.push_back(median(b));
      worst_blend.push_back(*std::max_element(a.begin(), a.end()));
      worst_stop.push_back(*std::max_element(b.begin(), b.end()));
    }
    const double mb = median(t_blend), ms = median(t_stop);
    const double xb = *std::max_element(worst_blend.begin(), worst_blend.end());
    const double xs = *std::max_element(worst_stop.begin(), worst_stop.end());
    std::printf("blended trajectory:      median %.3f ms, max %.3f ms wall per trajectory "
                "(target <= 1 ms: %s)\n",
                1e3 * mb, 1e3 * xb,
                xb <= 1e-3       ? "met by every call"
                : cpu_max <= 1e-3 ? "met by every call's CPU time and the median wall time"
                : mb <= 1e-3      ? "median met"
                                  : "missed");
    std::printf("  slowest route's median %.3f ms; largest thread CPU time of one call %.3f ms; "
                "%zu of %zu calls over 1 ms wall (the wall max includes the machine's "
                "preemptions)\n",
                1e3 * *std::max_element(t_blend.begin(), t_blend.end()), 1e3 * cpu_max, over,
                calls);
    std::printf("baseline (stop at every waypoint): median %.3f ms, max %.3f ms\n", 1e3 * ms,
                1e3 * xs);
    std::printf("time ratio blended / baseline: %.2f (median)\n", mb / ms);
    std::printf("flown duration: blended median %.2f s, stop at every waypoint median %.2f s "
                "(ratio %.3f); %zu of %zu blended trajectories collision free; %.0f samples "
                "each on average\n",
                median(dur_blend), median(dur_stop), median(dur_blend) / median(dur_stop),
                free_count, routes.size(), double(samples) / double(routes.size()));
    if (sink < 0) std::printf("%g\n", sink);  // keeps the calls
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
