#include "skyplan/ompl/FiniteSafetyCostObjective.h"

#include <cmath>

namespace skyplan {

ompl::base::Cost FiniteSafetyCostObjective::motionCost(const ompl::base::State* s1,
                                                       const ompl::base::State* s2) const {
  const ompl::base::Cost c = SafetyCostObjective::motionCost(s1, s2);
  if (std::isfinite(c.value())) return c;
  return ompl::base::Cost(kBlockedMotionCost + si_->distance(s1, s2));
}

}  // namespace skyplan
