#pragma once
// The grid search's priority (paper eqs. 2, 3, 5; private to the search area): the heuristic
// H(n) and the weights alpha(n), beta(n), resolved once per query.

#include "search/CostModel.h"
#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SearchTypes.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace skyplan {
namespace gridsearch {

/// H(n): the Euclidean distance from a cell centre to the goal point, or the 3D octile distance
/// between the cell and the goal's cell.
class Heuristic {
 public:
  explicit Heuristic(const VoxelGrid& grid) : grid_(grid) {}

  /// For one query; the Euclidean form tabulates the squared per-axis distances.
  void reset(HeuristicType type, const Eigen::Vector3d& goal, const CellIndex& goal_cell) {
    type_ = type;
    goal_cell_ = goal_cell;
    if (type_ != HeuristicType::Euclidean) return;
    const int n[3] = {grid_.nx(), grid_.ny(), grid_.nz()};
    for (int a = 0; a < 3; ++a) {
      sq_[a].resize(std::size_t(n[a]));
      for (int i = 0; i < n[a]; ++i) {
        // VoxelGrid::cellCenter's expression, one axis at a time.
        const double d = (grid_.origin()[a] + (double(i) + 0.5) * grid_.resolution()) - goal[a];
        sq_[a][std::size_t(i)] = d * d;
      }
    }
  }

  double operator()(const CellIndex& c) const {
    if (type_ == HeuristicType::Octile) {
      // The three distances sorted by min / max (no data-dependent jumps); exact, as they are
      // small integers.
      const double a = std::abs(double(c.i - goal_cell_.i)), b = std::abs(double(c.j - goal_cell_.j)),
                   d = std::abs(double(c.k - goal_cell_.k));
      const double lo = std::min(std::min(a, b), d), hi = std::max(std::max(a, b), d);
      const double mid = std::max(std::min(a, b), std::min(std::max(a, b), d));
      static const double s2 = std::sqrt(2.0), s3 = std::sqrt(3.0);
      return grid_.resolution() * (s3 * lo + s2 * (mid - lo) + (hi - mid));
    }
    // |cellCenter(c) - goal| from the per-axis tables, summed in Eigen's norm() order: the same
    // value bit for bit.
    return std::sqrt((sq_[0][c.i] + sq_[1][c.j]) + sq_[2][c.k]);
  }

 private:
  const VoxelGrid& grid_;
  HeuristicType type_ = HeuristicType::Euclidean;
  CellIndex goal_cell_{};
  std::vector<double> sq_[3];  ///< squared per-axis distances (cell centre - goal), per query
};

/// F(n) = alpha(n) G + gamma S + beta(n) H, one formula for every configuration: alpha(n) =
/// min(alpha0^(1 - H/D), alpha_max) and beta(n) = max(beta0^(H/D), beta_min), H/D clamped to
/// [0, 1]. Constant weights are one notion, the weights' bounds: a cap alpha_max <= 1 fixes alpha
/// at it, a floor beta_min >= beta0 fixes beta at it (the fast and precise presets);
/// the traditional A* (SearchParams::algorithm) and adaptive_weights = false fix both at 1,
/// F = G + gamma S + H (the traditional A*'s priority; alpha0, beta0 and their bounds do not
/// count). The sum is taken in that order, so that with unit weights it is the flight cost
/// G + gamma S plus H, to the bit.
class Priority {
 public:
  /// For one query; D = the start-goal distance.
  void reset(const SearchParams& p, double start_goal) {
    alpha0_ = p.alpha0;
    beta0_ = p.beta0;
    // Without adaptive weights both are fixed at 1 by their bounds, like any constant weight.
    const bool adaptive = p.algorithm == SearchAlgorithm::ImprovedAStar && p.adaptive_weights;
    alpha_max_ = adaptive ? p.alpha_max : 1.0;
    beta_min_ = adaptive ? p.beta_min : 1.0;
    if (!adaptive) beta0_ = 1.0;
    // alpha0^x lies in [1, alpha0] and beta0^x in [1, beta0] for x in [0, 1]: a cap at or below 1
    // and a floor at or above beta0 fix both weights, and F needs no exp.
    constant_ = alpha_max_ <= 1.0 && beta_min_ >= beta0_;
    log_alpha0_ = std::log(p.alpha0);
    log_beta0_ = std::log(p.beta0);
    d_ = start_goal;
  }

  double operator()(double g, double s, double h, const CostModel& cost) const {
    if (constant_) return (alpha_max_ * g + cost.gamma * s) + beta_min_ * h;
    const double ratio = d_ > 0.0 ? std::clamp(h / d_, 0.0, 1.0) : 0.0;
    // One weight may still be fixed by its bound while the other adapts.
    const double alpha =
        alpha_max_ <= 1.0 ? alpha_max_ : std::min(std::exp(log_alpha0_ * (1.0 - ratio)), alpha_max_);
    const double beta =
        beta_min_ >= beta0_ ? beta_min_ : std::max(std::exp(log_beta0_ * ratio), beta_min_);
    return (alpha * g + cost.gamma * s) + beta * h;
  }

 private:
  bool constant_ = false;  ///< both weights fixed by their bounds (unit weights included)
  double alpha0_ = 1.5, beta0_ = 1.5, alpha_max_ = 1.5, beta_min_ = 1.0;
  double log_alpha0_ = 0.0, log_beta0_ = 0.0, d_ = 0.0;
};

}  // namespace gridsearch
}  // namespace skyplan
