#include "search/Shortcut.h"

#include "search/SegmentWalk.h"

#include <cstddef>

namespace skyplan {
namespace gridsearch {

void shortcutPath(const VoxelGrid& grid, const CostModel& cost, Sight& sight,
                  const std::function<bool()>& stop, std::vector<Eigen::Vector3d>& wp) {
  const std::size_t n = wp.size();
  if (n < 3) return;
  // prefix[i]: flight cost of wp[0..i] along the path.
  std::vector<double> prefix(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const detail::WalkResult w = detail::walkSegment(grid, wp[i - 1], wp[i], false, detail::NoTouch{});
    prefix[i] = prefix[i - 1] + cost.flightOfWalk(w);
  }
  std::vector<Eigen::Vector3d> out;
  out.push_back(wp[0]);
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t next = i + 1;
    if (!stop()) {
      for (std::size_t j = n - 1; j > i + 1; --j) {
        double dg = 0.0, ds = 0.0;
        // Tolerance: a direct segment whose cost equals the replaced run's up to rounding
        // (1e-9 relative) still removes waypoints.
        if (sight.segment(wp[i], wp[j], dg, ds) &&
            cost.flight(dg, ds) <= (prefix[j] - prefix[i]) * (1.0 + 1e-9)) {
          next = j;
          break;
        }
      }
    }
    out.push_back(wp[next]);
    i = next;
  }
  wp.swap(out);
}

}  // namespace gridsearch
}  // namespace skyplan
