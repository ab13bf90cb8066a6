#include "skyplan/search/SearchTypes.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace skyplan {

namespace {
void requireFinite(double v, const char* name) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string("SearchParams::") + name +
                                " must be a finite number, got " + std::to_string(v));
  }
}
}  // namespace

void SearchParams::validate() const {
  requireFinite(alpha0, "alpha0");
  requireFinite(beta0, "beta0");
  requireFinite(alpha_max, "alpha_max");
  requireFinite(beta_min, "beta_min");
  requireFinite(gamma, "gamma");
  if (alpha0 < 1.0)
    throw std::invalid_argument("SearchParams::alpha0 must be >= 1 (paper: 1.5), got " +
                                std::to_string(alpha0));
  if (beta0 < 1.0)
    throw std::invalid_argument("SearchParams::beta0 must be >= 1 (paper: 1.5), got " +
                                std::to_string(beta0));
  if (alpha_max < 1.0)
    throw std::invalid_argument("SearchParams::alpha_max must be >= 1 (default: alpha0), got " +
                                std::to_string(alpha_max));
  if (beta_min <= 0.0)
    throw std::invalid_argument("SearchParams::beta_min must be > 0 (default: 1), got " +
                                std::to_string(beta_min));
  if (gamma < 0.0)
    throw std::invalid_argument("SearchParams::gamma must be >= 0 (paper: 1), got " +
                                std::to_string(gamma));
  if (stride != 1 && stride != 2)
    throw std::invalid_argument("SearchParams::stride must be 1 (every cell) or 2 (every other "
                                "cell), got " + std::to_string(stride));
  if (stride == 2 && safety_mode != SafetyCostMode::PerMetre)
    throw std::invalid_argument(
        "SearchParams::stride = 2 needs safety_mode = PerMetre (the per-node reading of eq. 4 "
        "charges every cell, which the lattice skips)");
  switch (algorithm) {
    case SearchAlgorithm::ImprovedAStar: break;
    case SearchAlgorithm::TraditionalAStar: {
      // The traditional A* is F = G + gamma S + H on every cell: an improved-only switch that is
      // on contradicts the name (it would silently run another algorithm).
      const char* what = nullptr;
      if (adaptive_weights)
        what = "adaptive_weights must be false (alpha = beta = 1: F = G + gamma S + H)";
      else if (line_of_sight != LineOfSightMode::Off)
        what = "line_of_sight must be Off (it expands the 26 grid neighbours only)";
      else if (stride != 1)
        what = "stride must be 1 (it searches every cell)";
      else if (goal_line_of_sight)
        what = "goal_line_of_sight must be false (it ends at the goal's cell)";
      if (what != nullptr)
        throw std::invalid_argument(
            std::string("SearchParams: the traditional A* (algorithm = TraditionalAStar, "
                        "SearchParams::traditional()) has no improved-only switch on: ") +
            what + "; for that combination use algorithm = ImprovedAStar");
      break;
    }
    default: throw std::invalid_argument("SearchParams::algorithm has an unknown value");
  }
  switch (line_of_sight) {
    case LineOfSightMode::Off:
    case LineOfSightMode::Lazy:
    case LineOfSightMode::Eager: break;
    default: throw std::invalid_argument("SearchParams::line_of_sight has an unknown value");
  }
  switch (heuristic) {
    case HeuristicType::Euclidean:
    case HeuristicType::Octile: break;
    default: throw std::invalid_argument("SearchParams::heuristic has an unknown value");
  }
  switch (safety_mode) {
    case SafetyCostMode::PerMetre:
    case SafetyCostMode::PerNode: break;
    default: throw std::invalid_argument("SearchParams::safety_mode has an unknown value");
  }
}

bool isValidTimeLimit(double seconds) { return std::isfinite(seconds) && seconds > 0.0; }

double parseTimeLimit(const std::string& text) {
  const auto b = text.find_first_not_of(" \t");
  const auto e = text.find_last_not_of(" \t");
  const std::string t = b == std::string::npos ? std::string() : text.substr(b, e - b + 1);
  double v = 0.0;
  bool ok = !t.empty();
  if (ok) {
    errno = 0;
    char* end = nullptr;
    v = std::strtod(t.c_str(), &end);
    ok = end == t.c_str() + t.size() && errno != ERANGE && isValidTimeLimit(v);
  }
  if (!ok)
    throw std::invalid_argument("must be a finite number of seconds > 0, got '" + text + "'");
  return v;
}

const char* toString(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::ImprovedAStar: return "improved_astar";
    case SearchAlgorithm::TraditionalAStar: return "astar";
  }
  return "unknown";
}

SearchAlgorithm parseSearchAlgorithm(const std::string& name) {
  for (const SearchAlgorithm a : {SearchAlgorithm::ImprovedAStar, SearchAlgorithm::TraditionalAStar})
    if (name == toString(a)) return a;
  throw std::invalid_argument("unknown search algorithm '" + name +
                              "': improved_astar (the improved A*) or astar (the traditional A*)");
}

const char* toString(SearchStatus s) {
  switch (s) {
    case SearchStatus::Solved: return "solved";
    case SearchStatus::InvalidStart: return "invalid_start";
    case SearchStatus::InvalidGoal: return "invalid_goal";
    case SearchStatus::NoPath: return "no_path";
    case SearchStatus::Timeout: return "timeout";
    case SearchStatus::Cancelled: return "cancelled";
  }
  return "unknown";
}

}  // namespace skyplan
