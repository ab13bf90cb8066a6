#include "skyplan/ompl/OctoMapValidityChecker.h"

#include "OmplConversions.h"
#include "OcTreeShare.h"

#include "skyplan/map/DistanceField.h"
#include "skyplan/io/OctoMapIO.h"

#include <octomap/OcTree.h>

namespace skyplan {

namespace ob = ompl::base;

OctoMapValidityChecker::OctoMapValidityChecker(const ob::SpaceInformationPtr& si,
                                               std::shared_ptr<const UrbanMap> map)
    : OctoMapValidityChecker(si.get(), std::move(map)) {}

OctoMapValidityChecker::OctoMapValidityChecker(ob::SpaceInformation* si,
                                               std::shared_ptr<const UrbanMap> map)
    : ob::StateValidityChecker(si), map_(std::move(map)) {
  init();
}

OctoMapValidityChecker::~OctoMapValidityChecker() = default;

void OctoMapValidityChecker::init() {
  if (!map_) throw ompl::Exception("OctoMapValidityChecker", "the map is null");
  if (map_->grid.empty()) throw ompl::Exception("OctoMapValidityChecker", "the map's grid is empty");
  detail::requireRealVector3(si_, "OctoMapValidityChecker");
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  specs_.hasValidDirectionComputation = false;
  distance_ = std::make_unique<const DistanceField>(map_->grid);
  tree_ = detail::shareTree(toOcTree(map_->grid, /*local_frame=*/true));
}

bool OctoMapValidityChecker::isValidPoint(const Eigen::Vector3d& p) const {
  return map_->grid.atPoint(p) != Voxel::Obstacle;
}

bool OctoMapValidityChecker::isValid(const ob::State* state) const {
  return si_->satisfiesBounds(state) && isValidPoint(detail::toEigen(state));
}

bool OctoMapValidityChecker::isValid(const ob::State* state, double& dist) const {
  dist = clearance(state);
  return isValid(state);
}

double OctoMapValidityChecker::clearance(const Eigen::Vector3d& p) const {
  return distance_->distance(p);
}

double OctoMapValidityChecker::clearance(const ob::State* state) const {
  return clearance(detail::toEigen(state));
}

}  // namespace skyplan
