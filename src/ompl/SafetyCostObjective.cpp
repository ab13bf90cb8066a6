#include "skyplan/ompl/SafetyCostObjective.h"

#include "OmplConversions.h"

#include "skyplan/search/SegmentCost.h"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/PathLengthDirectInfSampler.h>

#include <cmath>
#include <string>

namespace skyplan {

SafetyCostObjective::SafetyCostObjective(const ompl::base::SpaceInformationPtr& si,
                                         std::shared_ptr<const UrbanMap> map, double gamma)
    : ompl::base::OptimizationObjective(si), map_(std::move(map)), gamma_(gamma) {
  if (!map_) throw ompl::Exception("SafetyCostObjective", "the map is null");
  if (!std::isfinite(gamma_) || gamma_ < 0.0)
    throw ompl::Exception("SafetyCostObjective",
                          "gamma must be a finite number >= 0, got " + std::to_string(gamma_));
  detail::requireRealVector3(si.get(), "SafetyCostObjective");
  description_ = "Flight cost (length + gamma x safety cost)";
  setCostToGoHeuristic(&ompl::base::goalRegionCostToGo);
}

ompl::base::Cost SafetyCostObjective::stateCost(const ompl::base::State*) const {
  return identityCost();
}

double SafetyCostObjective::safetyCost(const ompl::base::State* s1,
                                       const ompl::base::State* s2) const {
  return segmentCost(map_->grid, detail::toEigen(s1), detail::toEigen(s2)).safety();
}

ompl::base::Cost SafetyCostObjective::motionCost(const ompl::base::State* s1,
                                                 const ompl::base::State* s2) const {
  // One walk of the whole geometry: for a free motion it measures what the obstacle-stopping
  // walk does, and a blocked motion (only lazy planners ask) costs the same formula, a finite
  // value, since an infinite cost would break LazyPRM*'s roadmap search. Validity is the motion
  // validator's business.
  const SegmentCost c = segmentCost(map_->grid, detail::toEigen(s1), detail::toEigen(s2));
  return ompl::base::Cost(c.flight(gamma_));
}

ompl::base::Cost SafetyCostObjective::motionCostHeuristic(const ompl::base::State* s1,
                                                          const ompl::base::State* s2) const {
  return ompl::base::Cost(si_->distance(s1, s2));
}

ompl::base::InformedSamplerPtr SafetyCostObjective::allocInformedStateSampler(
    const ompl::base::ProblemDefinitionPtr& probDefn, unsigned int maxNumberCalls) const {
  // flight cost >= length, so {x : |s x| + |x g| <= c} contains every path of flight cost <= c.
  return std::make_shared<ompl::base::PathLengthDirectInfSampler>(probDefn, maxNumberCalls);
}

}  // namespace skyplan
