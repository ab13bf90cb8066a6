#pragma once
// The planner and preset words of the skyplan commands (plan, batch): one reading for both.
#include "skyplan/bench/PlannerRegistry.h"  // didYouMean, the OMPL planners
#include "skyplan/search/SearchTypes.h"

#include <optional>
#include <string>
#include <vector>

namespace skyplan_app {

/// The planners the skyplan commands run, by planbench's names.
inline const std::vector<std::string>& toolPlanners() {
  static const std::vector<std::string> names = {"improved_astar", "astar"};
  return names;
}

/// The search parameters of a planner name and an improved_astar preset (paper | fast | precise);
/// std::nullopt and `error` set ("unknown planner 'x'; did you mean ...") otherwise.
inline std::optional<skyplan::SearchParams> plannerParams(const std::string& planner,
                                                          const std::string& preset,
                                                          std::string& error) {
  using skyplan::SearchParams;
  if (planner == "astar") return SearchParams::traditional();
  if (planner != "improved_astar") {
    error = "unknown planner '" + planner + "'" + skyplan::didYouMean(planner, toolPlanners()) +
            "; known planners: improved_astar, astar";
    if (skyplan::PlannerRegistry::ompl().has(planner)) error += " (" + planner + " runs in planbench)";
    return std::nullopt;
  }
  if (preset == "paper") return SearchParams::paper();
  if (preset == "fast") return SearchParams::fast();
  if (preset == "precise") return SearchParams::precise();
  error = "--preset must be paper, fast or precise, got '" + preset + "'" +
          skyplan::didYouMean(preset, {"paper", "fast", "precise"});
  return std::nullopt;
}

}  // namespace skyplan_app
