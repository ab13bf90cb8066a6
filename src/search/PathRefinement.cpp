#include "skyplan/search/PathRefinement.h"

#include "search/SegmentWalk.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Flight cost of one checked segment, +infinity when it collides.
struct CheckedFlightCost {
  const VoxelGrid& grid;
  const RefineOptions& opt;
  std::size_t checks = 0;
  double operator()(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    ++checks;
    detail::WalkResult w;
    if (!detail::walkMotion(grid, opt.checker, p, q, w)) return kInf;
    return w.cost().flight(opt.gamma);
  }
};

void validate(const RefineOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("RefineOptions: " + what); };
  if (!std::isfinite(o.initial_step) || o.initial_step <= 0.0)
    bad("initial_step must be a positive number of cells, got " + std::to_string(o.initial_step));
  if (!std::isfinite(o.final_step) || o.final_step <= 0.0)
    bad("final_step must be a positive number of cells, got " + std::to_string(o.final_step));
  if (o.final_step > o.initial_step)
    bad("final_step (" + std::to_string(o.final_step) + ") must not exceed initial_step (" +
        std::to_string(o.initial_step) + ")");
  if (!std::isfinite(o.gamma) || o.gamma < 0.0)
    bad("gamma must be >= 0, got " + std::to_string(o.gamma));
  if (o.max_sweeps < 0) bad("max_sweeps must be >= 0, got " + std::to_string(o.max_sweeps));
}

}  // namespace

RefineStats refinePath(const VoxelGrid& grid, std::vector<Eigen::Vector3d>& wp,
                       const RefineOptions& opt) {
  validate(opt);
  RefineStats st;
  CheckedFlightCost cost{grid, opt};
  const std::size_t n = wp.size();
  // seg[i]: cost of wp[i] -> wp[i+1].
  std::vector<double> seg(n > 0 ? n - 1 : 0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    seg[i] = cost(wp[i], wp[i + 1]);
    st.cost_before += seg[i];
  }
  st.cost_after = st.cost_before;
  if (n < 3 || !std::isfinite(st.cost_before)) {
    st.segment_checks = cost.checks;
    return st;
  }
  static const Eigen::Vector3d kAxes[6] = {
      Eigen::Vector3d(1, 0, 0),  Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
      Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1),  Eigen::Vector3d(0, 0, -1)};
  const double r = grid.resolution();
  // dirty[i]: waypoint i or a neighbour moved since i was last tried at this step, so trying it
  // again can give another answer (a clean waypoint would fail exactly as before: skipped).
  std::vector<char> dirty(n);
  for (double h = opt.initial_step * r; h >= opt.final_step * r * (1.0 - 1e-12); h *= 0.5) {
    std::fill(dirty.begin(), dirty.end(), 1);
    for (int sweep = 0; sweep < opt.max_sweeps; ++sweep) {
      if (opt.stop && opt.stop()) {
        st.stopped = true;
        break;
      }
      bool moved = false;
      for (std::size_t i = 1; i + 1 < n; ++i) {
        if (!dirty[i]) continue;
        dirty[i] = 0;
        const Eigen::Vector3d& a = wp[i - 1];
        const Eigen::Vector3d& b = wp[i + 1];
        const double here = seg[i - 1] + seg[i];
        // Candidates: towards the chord's midpoint (at most h), then the six axes.
        Eigen::Vector3d cand[7];
        int nc = 0;
        const Eigen::Vector3d to_mid = 0.5 * (a + b) - wp[i];
        const double dm = to_mid.norm();
        if (dm > 1e-12) cand[nc++] = wp[i] + to_mid * (std::min(h, dm) / dm);
        for (const Eigen::Vector3d& ax : kAxes) cand[nc++] = wp[i] + h * ax;
        for (int c = 0; c < nc; ++c) {
          const Eigen::Vector3d& p = cand[c];
          // Both segments cost at least their length: skip moves that cannot win.
          const double la = (p - a).norm(), lb = (b - p).norm();
          if (la + lb >= here - 1e-12) continue;
          const double ca = cost(a, p);
          if (ca + lb >= here - 1e-12) continue;
          const double cb = cost(p, b);
          if (ca + cb < here - 1e-12) {
            wp[i] = p;
            seg[i - 1] = ca;
            seg[i] = cb;
            ++st.moves;
            moved = true;
            dirty[i - 1] = dirty[i] = dirty[i + 1] = 1;
            break;  // first improvement: the next waypoint sees the moved one
          }
        }
      }
      if (!moved) break;
    }
    if (st.stopped) break;
  }
  st.cost_after = 0.0;
  for (double c : seg) st.cost_after += c;
  st.segment_checks = cost.checks;
  return st;
}

}  // namespace skyplan
