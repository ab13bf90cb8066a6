#pragma once
/// \file FiniteSafetyCostObjective.h
/// The flight cost of SafetyCostObjective, except that a motion whose cost is not finite (a
/// blocked motion) costs a large finite amount, kBlockedMotionCost + its length, instead. Lazy
/// planners (LazyPRM*) weigh roadmap edges before checking them; with infinite weights their
/// graph search cannot route through an unchecked edge and OMPL 1.5.2's LazyPRM throws "Could
/// not find solution path". No valid path contains a blocked motion, so solution costs are the
/// same as SafetyCostObjective's. planbench's `flight_cost` objective.

#include "skyplan/ompl/SafetyCostObjective.h"

namespace skyplan {

class FiniteSafetyCostObjective : public SafetyCostObjective {
 public:
  static constexpr double kBlockedMotionCost = 1e9;
  using SafetyCostObjective::SafetyCostObjective;
  ompl::base::Cost motionCost(const ompl::base::State* s1,
                              const ompl::base::State* s2) const override;
};

}  // namespace skyplan
