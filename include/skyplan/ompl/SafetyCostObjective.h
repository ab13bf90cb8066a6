#pragma once
/// \file SafetyCostObjective.h
/// The paper's flight cost (docs/method.md §2) as an ompl::base::OptimizationObjective, so that
/// every OMPL optimizing planner (RRT*, PRM*, BIT*, Informed RRT*, FMT*, LazyPRM*) optimizes
/// exactly what skyplan's grid planners are judged by:
///
///   motion cost(p, q) = |pq| + gamma x 0.5 x (length of pq inside buffer cells)
///
/// computed by segmentCost (SegmentCost.h), the same exact segment walk and composition the
/// search core uses. Feasibility is the motion validator's business, as everywhere in OMPL: a motion that touches an obstacle
/// cell (which only lazy planners such as LazyPRM* ever ask about) costs the same formula along
/// its whole geometry (clipped to the grid), a finite value, because an
/// infinite edge cost breaks LazyPRM*'s roadmap search. State costs are zero; path cost is the
/// sum of motion costs. The cost-to-go heuristic is the Euclidean distance to the
/// goal and the motion-cost heuristic the Euclidean length: both admissible, since the flight
/// cost is never below the length. For the same reason the path-length informed sampler (the
/// prolate hyperspheroid) is a valid informed set, so Informed RRT* and BIT* sample directly.

#include "skyplan/map/UrbanMap.h"

#include <ompl/base/OptimizationObjective.h>

#include <memory>

namespace skyplan {

class SafetyCostObjective : public ompl::base::OptimizationObjective {
 public:
  /// Throws ompl::Exception for a null map, a negative or non-finite gamma, or a state space
  /// that is not a 3D RealVectorStateSpace. The cost threshold is OMPL's default (0: never
  /// satisfied), so anytime planners (RRT*, BIT*, ...) use their whole time budget; set one with
  /// setCostThreshold to stop them at the first good-enough path.
  SafetyCostObjective(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const UrbanMap> map,
                      double gamma = 1.0);

  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1,
                                       const ompl::base::State* s2) const override;
  ompl::base::InformedSamplerPtr allocInformedStateSampler(
      const ompl::base::ProblemDefinitionPtr& probDefn, unsigned int maxNumberCalls) const override;

  /// The safety cost alone, 0.5 x metres of p -> q inside buffer cells (its whole geometry,
  /// clipped to the grid).
  double safetyCost(const ompl::base::State* s1, const ompl::base::State* s2) const;

  double gamma() const { return gamma_; }
  const std::shared_ptr<const UrbanMap>& map() const { return map_; }

 private:
  std::shared_ptr<const UrbanMap> map_;
  double gamma_;
};

}  // namespace skyplan
