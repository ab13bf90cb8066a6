#include "skyplan/ompl/UrbanSpace.h"

#include "OmplConversions.h"

#include "skyplan/ompl/FclMotionValidator.h"
#include "skyplan/ompl/OctoMapValidityChecker.h"
#include "skyplan/ompl/SafetyCostObjective.h"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Exception.h>

#include <cmath>

namespace skyplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

ob::StateSpacePtr makeSpace(const UrbanMap& map) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  const Eigen::Vector3d lo = map.grid.origin(), hi = map.grid.maxCorner();
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, lo[i]);
    bounds.setHigh(i, hi[i]);
  }
  space->setBounds(bounds);
  return space;
}

void configure(const ob::SpaceInformationPtr& si, const std::shared_ptr<const UrbanMap>& map,
               const UrbanSpaceOptions& options) {
  auto checker = std::make_shared<OctoMapValidityChecker>(si, map);
  si->setStateValidityChecker(checker);
  if (options.fcl_motion_validator) {
    std::shared_ptr<const FclSegmentChecker> fcl;
    try {
      fcl = std::make_shared<const FclSegmentChecker>(map, checker->localOcTree(), options.uav_radius);
    } catch (const std::invalid_argument& e) {
      throw ompl::Exception("createSpaceInformation", e.what());
    }
    si->setMotionValidator(std::make_shared<FclMotionValidator>(si, fcl));
  } else if (options.validity_resolution > 0.0) {
    si->setStateValidityCheckingResolution(options.validity_resolution);
  }
  si->setup();
}

}  // namespace

ob::SpaceInformationPtr createSpaceInformation(std::shared_ptr<const UrbanMap> map,
                                               const UrbanSpaceOptions& options) {
  if (!map || map->grid.empty())
    throw ompl::Exception("createSpaceInformation", "the map is null or its grid is empty");
  auto si = std::make_shared<ob::SpaceInformation>(makeSpace(*map));
  configure(si, map, options);
  return si;
}

ob::OptimizationObjectivePtr createObjective(const ob::SpaceInformationPtr& si,
                                             std::shared_ptr<const UrbanMap> map,
                                             const UrbanSpaceOptions& options) {
  if (options.objective == "flight_cost")
    return std::make_shared<SafetyCostObjective>(si, std::move(map), options.gamma);
  if (options.objective == "length")
    return std::make_shared<ob::PathLengthOptimizationObjective>(si);
  throw ompl::Exception("createObjective", "unknown objective '" + options.objective +
                                               "' (flight_cost or length)");
}

std::shared_ptr<og::SimpleSetup> createSimpleSetup(std::shared_ptr<const UrbanMap> map,
                                                   const UrbanSpaceOptions& options) {
  if (!map || map->grid.empty())
    throw ompl::Exception("createSimpleSetup", "the map is null or its grid is empty");
  auto ss = std::make_shared<og::SimpleSetup>(makeSpace(*map));
  configure(ss->getSpaceInformation(), map, options);
  ss->setOptimizationObjective(createObjective(ss->getSpaceInformation(), map, options));
  return ss;
}

ob::ScopedState<> makeState(const ob::SpaceInformationPtr& si, const Eigen::Vector3d& p) {
  detail::requireRealVector3(si.get(), "makeState");
  ob::ScopedState<> s(si->getStateSpace());
  for (int i = 0; i < 3; ++i) s[i] = p[i];
  return s;
}

void setStartAndGoal(og::SimpleSetup& setup, const Eigen::Vector3d& start,
                     const Eigen::Vector3d& goal) {
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.setStartAndGoalStates(makeState(si, start), makeState(si, goal));
}

std::vector<Eigen::Vector3d> toWaypoints(const og::PathGeometric& path) {
  std::vector<Eigen::Vector3d> out;
  const auto* space = detail::requireRealVector(path.getSpaceInformation().get(), "toWaypoints");
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const ob::State* s = path.getState(i);
    out.push_back(detail::toEigen(s, space->getDimension()));
  }
  return out;
}

}  // namespace skyplan
