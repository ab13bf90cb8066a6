#include "skyplan/search/GridSearch.h"

#include "skyplan/search/SegmentCost.h"
#include "skyplan/map/DistanceField.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace skyplan {

PathMetrics computePathMetrics(const VoxelGrid& grid, const std::vector<Eigen::Vector3d>& waypoints,
                               double gamma, const DistanceField* clearance) {
  PathMetrics m;
  m.path_nodes = waypoints.size();
  Eigen::Vector3d prev_dir = Eigen::Vector3d::Zero();
  bool have_prev = false;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const SegmentCost c = segmentCost(grid, waypoints[i - 1], waypoints[i]);
    m.length += c.length;
    m.safety_cost += c.safety();
    if (c.length <= 0.0) continue;
    const Eigen::Vector3d dir = (waypoints[i] - waypoints[i - 1]) / c.length;
    if (have_prev) {
      const double cosang = std::clamp(prev_dir.dot(dir), -1.0, 1.0);
      const double deg = std::acos(cosang) * (180.0 / 3.14159265358979323846);
      if (deg > 1.0) ++m.turns;
      m.total_turn_deg += deg;
      m.max_turn_deg = std::max(m.max_turn_deg, deg);
    }
    prev_dir = dir;
    have_prev = true;
  }
  m.flight_cost = flightCostOf(m.length, m.safety_cost, gamma);
  if (clearance && clearance->hasObstacles() && !waypoints.empty()) {
    // The distance is 1-Lipschitz: samples every r/4 find the minimum within r/8.
    const double step = 0.25 * clearance->resolution();
    m.min_clearance = clearance->distance(waypoints.front());
    for (std::size_t i = 1; i < waypoints.size(); ++i) {
      const Eigen::Vector3d d = waypoints[i] - waypoints[i - 1];
      const std::size_t n = std::max<std::size_t>(1, std::size_t(std::ceil(d.norm() / step)));
      for (std::size_t s = 1; s <= n; ++s)
        m.min_clearance = std::min(m.min_clearance,
                                   clearance->distance(waypoints[i - 1] + d * (double(s) / double(n))));
    }
  }
  return m;
}

}  // namespace skyplan
