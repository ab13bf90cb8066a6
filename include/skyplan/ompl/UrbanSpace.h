#pragma once
/// \file UrbanSpace.h
/// One setup for every OMPL user of a skyplan map (the benchmark tool, the example, MoveIt-like
/// stacks): a 3D RealVectorStateSpace bounded by the map's grid, with skyplan's validity checker
/// (OctoMapValidityChecker), the FCL motion validator (swept sphere of `uav_radius`) and the
/// objective (the paper's flight cost, or plain path length).

#include "skyplan/map/UrbanMap.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace skyplan {

struct UrbanSpaceOptions {
  double uav_radius = 0.0;  ///< metres; the FCL motion validator's swept sphere (0 = a point)
  std::string objective = "flight_cost";  ///< "flight_cost" (SafetyCostObjective) or "length"
  double gamma = 1.0;                    ///< safety weight of the flight cost
  bool fcl_motion_validator = true;      ///< false: OMPL's DiscreteMotionValidator instead
  /// Fraction of the space's extent between the states DiscreteMotionValidator checks (only used
  /// when fcl_motion_validator is false); 0 keeps OMPL's default (1 %).
  double validity_resolution = 0.0;
};

/// The space information for a map: bounds = the grid's box [origin, maxCorner], validity =
/// OctoMapValidityChecker, motions = FclMotionValidator (unless disabled). Already setup().
/// Throws ompl::Exception for a null or empty map, a bad radius or an unknown objective.
ompl::base::SpaceInformationPtr createSpaceInformation(std::shared_ptr<const UrbanMap> map,
                                                       const UrbanSpaceOptions& options = {});

/// The objective named by options.objective for a space information made by
/// createSpaceInformation ("flight_cost": SafetyCostObjective(gamma); "length":
/// PathLengthOptimizationObjective). Throws ompl::Exception for another name.
ompl::base::OptimizationObjectivePtr createObjective(const ompl::base::SpaceInformationPtr& si,
                                                     std::shared_ptr<const UrbanMap> map,
                                                     const UrbanSpaceOptions& options = {});

/// A SimpleSetup on createSpaceInformation with createObjective installed. No planner is set
/// (SimpleSetup then picks one; set skyplan::ImprovedAStar with setPlanner).
std::shared_ptr<ompl::geometric::SimpleSetup> createSimpleSetup(std::shared_ptr<const UrbanMap> map,
                                                                const UrbanSpaceOptions& options = {});

/// A state of a 3D RealVectorStateSpace at p (world frame).
ompl::base::ScopedState<> makeState(const ompl::base::SpaceInformationPtr& si,
                                    const Eigen::Vector3d& p);
/// Sets start and goal (world frame) of a SimpleSetup on a 3D RealVectorStateSpace.
void setStartAndGoal(ompl::geometric::SimpleSetup& setup, const Eigen::Vector3d& start,
                     const Eigen::Vector3d& goal);
/// The states of a path on a 2D or 3D RealVectorStateSpace as points (z = 0 for 2D).
std::vector<Eigen::Vector3d> toWaypoints(const ompl::geometric::PathGeometric& path);

}  // namespace skyplan
