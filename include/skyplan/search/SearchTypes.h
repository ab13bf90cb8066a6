#pragma once
/// \file SearchTypes.h
/// Parameters, limits and results of the grid search core (docs/method.md §2-§4). Nothing here
/// knows OMPL, FCL or OctoMap.

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace skyplan {

/// Line-of-sight expansion (paper 3.2.4): off, Lazy Theta* (assume sight, check on expansion) or
/// Theta* (check on every relaxation).
enum class LineOfSightMode { Off, Lazy, Eager };
/// Heuristic H(n): Euclidean distance, or the 3D octile distance (tighter on a 26-grid).
enum class HeuristicType { Euclidean, Octile };
/// Reading of eq. (4) S(n) = m D: per metre flown in the buffer (default), or the literal reading
/// (D = start-goal distance, charged once per buffer node).
enum class SafetyCostMode { PerMetre, PerNode };

/// The algorithm a search runs (method.md §3), by name: the paper's improved A* or its baseline,
/// the traditional A* (paper 3.1: F = G + gamma S + H, 26-connected, no line of sight). The
/// tools call them `improved_astar` and `astar` (toString).
enum class SearchAlgorithm { ImprovedAStar, TraditionalAStar };
/// "improved_astar" | "astar".
const char* toString(SearchAlgorithm a);
/// The inverse of toString; throws std::invalid_argument naming both names otherwise.
SearchAlgorithm parseSearchAlgorithm(const std::string& name);

/// Every tunable of the search in one place (method.md §3).
///
/// The field defaults, SearchParams{} = paper(), are the paper's improved A*, and stay so: a
/// field's default documents the paper's value, and code that builds on SearchParams{} (the
/// traditional() baseline, the Moving AI scenario check, planbench's Table 1, the tests of the
/// paper's behaviour) means the paper's configuration. The *tools* and skyplan::ImprovedAStar
/// default to fast() instead (`skyplan plan`, a planbench `improved_astar` instance without
/// `preset`): the paper's priority floods the map (seconds on the 160-building Delft extract,
/// where fast() answers in about a millisecond). The paper's configuration is one setting away
/// there: `--preset paper`, `improved_astar.preset=paper`, ImprovedAStar::setPreset("paper").
struct SearchParams {
  /// The algorithm, by name: ImprovedAStar (the field defaults, every preset but traditional())
  /// or TraditionalAStar (traditional()). The traditional A* has alpha = beta = 1, so it reads
  /// none of alpha0, beta0, alpha_max and beta_min; its improved-only switches must stay off
  /// (adaptive_weights = false, line_of_sight = Off, stride = 1, goal_line_of_sight = false),
  /// else validate() refuses the contradiction. It reads gamma, heuristic, safety_mode and the
  /// post-processing switches (shortcut, refine) like the improved A*.
  SearchAlgorithm algorithm = SearchAlgorithm::ImprovedAStar;
  double alpha0 = 1.5;     ///< alpha(n) = min(alpha0^(1 - H/D), alpha_max)
  double beta0 = 1.5;      ///< beta(n)  = max(beta0^(H/D), beta_min)
  double alpha_max = 1.5;  ///< cap of alpha(n); the paper's default is alpha0
  double beta_min = 1.0;   ///< floor of beta(n)
  double gamma = 1.0;      ///< weight of the safety cost S(n)
  bool adaptive_weights = true;  ///< false: alpha = beta = 1 (F = G + gamma S + H)
  LineOfSightMode line_of_sight = LineOfSightMode::Lazy;
  bool shortcut = true;          ///< cost-aware post-processing (Fig. 3 e-f)
  /// skyplan's own post-processing, not the paper's (PathRefinement.h): after the shortcut, moves
  /// the waypoints off the cell centres where that lowers the flight cost (never adds a node,
  /// never raises the cost). Off in the paper's configuration, on in fast().
  bool refine = false;
  /// Another reading of step 5 of 3.2.5 ("closes the table directly"), off by default: an expanded
  /// node that sees the goal point through free space only (no buffer cell when gamma > 0)
  /// connects to it directly and ends the search.
  bool goal_line_of_sight = false;
  HeuristicType heuristic = HeuristicType::Euclidean;
  SafetyCostMode safety_mode = SafetyCostMode::PerMetre;
  /// Node spacing of the search graph in cells, skyplan's own option (not the paper's): 1 (the
  /// paper) searches every cell centre; 2 searches the lattice of the cells whose three indices
  /// are even (8 x fewer nodes), 26-connected by pairs of collinear cell moves (c -> c + 2d, whose
  /// segment is the two cell moves c -> c + d -> c + 2d: the same corner-cutting rule and exact
  /// buffer measure). The start point connects to the lattice cells within one cell of its own
  /// that it sees, the goal point likewise (checked segments); when the lattice does not connect
  /// them the search runs again on every cell, so stride 2 finds a path whenever stride 1 does.
  /// Line of sight, the shortcut and the refinement work on the exact map as always, so the
  /// coarser graph costs little path quality (skyplan_suite_bench). Per-metre safety only; not
  /// for the traditional A* (validate() refuses it there: a grid search on the lattice is the
  /// improved A* with adaptive_weights = false and line_of_sight = Off).
  int stride = 1;

  /// The paper's improved A* (Chen et al.): alpha0 = beta0 = alpha_max = 1.5, beta_min = 1,
  /// Lazy Theta* line of sight, the shortcut, stride 1, no refinement; the field defaults.
  static SearchParams paper() { return SearchParams{}; }
  /// The same as paper() (the name the search core used first).
  static SearchParams improved() { return paper(); }
  /// Not the paper's weights: skyplan's fast preset of the same planner. alpha_max = 1 and
  /// beta0 = beta_min = 1.2 hold alpha = 1 and beta = 1.2 everywhere, i.e. F = G + 1.2 H +
  /// gamma S (weighted Lazy Theta* with the safety cost), on the stride-2 lattice (stride), then
  /// the shortcut and the waypoint refinement (refine, PathRefinement.h). With the paper's
  /// weights, F dips mid-way (alpha = beta ~ 1.22 there) below its value at the goal (alpha0 G),
  /// so the search floods the ellipse G + H < ~1.23 x cost. Weight, stride and refinement were
  /// chosen on the query suite of skyplan_suite_bench (48 corner-to-corner queries on 12
  /// generated cities), not on one query; see docs/results.md, "The presets on a suite of cities".
  static SearchParams fast() {
    SearchParams p;
    p.alpha_max = 1.0;
    p.beta0 = 1.2;
    p.beta_min = 1.2;
    p.refine = true;
    p.stride = 2;
    return p;
  }
  /// fast() with beta = 1.1: about twice its time for about a third of its excess cost over a
  /// near-optimal reference on the same suite (docs/results.md).
  static SearchParams precise() {
    SearchParams p = fast();
    p.beta0 = 1.1;
    p.beta_min = 1.1;
    return p;
  }
  /// The paper's baseline, the traditional A* (algorithm = TraditionalAStar): F = G + gamma S + H,
  /// 26-connected, no line of sight, no shortcut.
  static SearchParams traditional() {
    SearchParams p;
    p.algorithm = SearchAlgorithm::TraditionalAStar;
    p.stride = 1;
    p.adaptive_weights = false;
    p.line_of_sight = LineOfSightMode::Off;
    p.shortcut = false;
    p.goal_line_of_sight = false;
    return p;
  }
  /// Throws std::invalid_argument naming the bad field (non-finite, alpha0 < 1, beta_min <= 0,
  /// gamma < 0, ...) or the contradiction (the traditional A* with an improved-only switch on).
  void validate() const;
};

/// How a search ended.
enum class SearchStatus { Solved, InvalidStart, InvalidGoal, NoPath, Timeout, Cancelled };
const char* toString(SearchStatus s);

/// The one rule for a time limit in every tool and config (`skyplan plan --time-limit`,
/// `planbench --time-limit`, `[benchmark] time_limit`): a finite number of seconds > 0. Zero,
/// negative, NaN, infinite and non-numeric values are refused (none means "no limit"); a very
/// large value (1e10) is a limit the run never reaches.
bool isValidTimeLimit(double seconds);
/// Parses a time limit by that rule (the whole text a number); throws std::invalid_argument
/// "must be a finite number of seconds > 0, got '<text>'" otherwise.
double parseTimeLimit(const std::string& text);
/// `skyplan plan`'s time limit when none is given (seconds): a query that has not finished by
/// then stops with "time limit of 10 s reached after N expansions" (exit 1).
constexpr double kDefaultPlanTimeLimit = 10.0;

/// Stop conditions a caller sets. The search polls them every few hundred expansions and returns
/// within milliseconds once one fires.
struct SearchLimits {
  double time_limit_seconds = std::numeric_limits<double>::infinity();  ///< -> Timeout
  std::function<bool()> cancel;                                          ///< true -> Cancelled
};

/// The figures of method.md §4 for one path.
struct PathMetrics {
  std::size_t path_nodes = 0;  ///< waypoints, start and goal included
  double length = 0.0;         ///< metres
  double safety_cost = 0.0;    ///< 0.5 x metres inside buffer cells (PerMetre reading)
  double flight_cost = 0.0;    ///< length + gamma x safety cost
  std::size_t turns = 0;       ///< direction changes over 1 degree
  double total_turn_deg = 0.0;
  double max_turn_deg = 0.0;
  /// Metres to the nearest obstacle cube along the path (sampled every r/4, so within r/8 of the
  /// exact minimum); infinity when no DistanceField was given or the map has no obstacle.
  double min_clearance = std::numeric_limits<double>::infinity();
};

struct SearchResult {
  SearchStatus status = SearchStatus::NoPath;
  std::string message;                  ///< why, for anything but Solved
  std::vector<Eigen::Vector3d> waypoints;  ///< exactly from the query's start to its goal
  PathMetrics metrics;
  double planning_seconds = 0.0;  ///< search + post-processing (not the figures' computation)
  std::size_t expansions = 0;
  std::size_t los_checks = 0;
  bool solved() const { return status == SearchStatus::Solved; }
};

}  // namespace skyplan
