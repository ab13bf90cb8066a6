#include "skyplan/ompl/ImprovedAStar.h"

#include <ompl/util/Exception.h>

#include <utility>

namespace skyplan {

namespace ob = ompl::base;

namespace {

const std::pair<const char*, SearchParams (*)()> kPresets[] = {
    {"paper", &SearchParams::paper}, {"fast", &SearchParams::fast},
    {"precise", &SearchParams::precise}};

/// Same search, gamma aside (the planner resolves it from its own parameter or the objective).
bool sameSearch(const SearchParams& a, const SearchParams& b) {
  return a.algorithm == b.algorithm && a.alpha0 == b.alpha0 && a.beta0 == b.beta0 && a.alpha_max == b.alpha_max &&
         a.beta_min == b.beta_min && a.adaptive_weights == b.adaptive_weights &&
         a.line_of_sight == b.line_of_sight && a.shortcut == b.shortcut && a.refine == b.refine &&
         a.goal_line_of_sight == b.goal_line_of_sight && a.heuristic == b.heuristic &&
         a.safety_mode == b.safety_mode && a.stride == b.stride;
}

}  // namespace

ImprovedAStar::ImprovedAStar(const ob::SpaceInformationPtr& si)
    : GridPlanner(si, "ImprovedAStar", SearchParams::fast()) {
  declareParam<std::string>("preset", this, &ImprovedAStar::setPreset, &ImprovedAStar::getPreset,
                            "paper,fast,precise");
}

void ImprovedAStar::setPreset(const std::string& name) {
  for (const auto& [n, make] : kPresets)
    if (name == n) {
      setSearchParams(make());
      return;
    }
  throw ompl::Exception(getName(),
                        "parameter 'preset' must be paper, fast or precise, got '" + name + "'");
}

std::string ImprovedAStar::getPreset() const {
  for (const auto& [n, make] : kPresets)
    if (sameSearch(searchParams(), make())) return n;
  return "custom";
}

}  // namespace skyplan
