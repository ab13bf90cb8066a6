#pragma once
/// \file FclMotionValidator.h
/// An ompl::base::MotionValidator for skyplan maps: the UAV is a sphere of radius `uav_radius`
/// (0 = a point) swept along the straight motion, an fcl::Capsule, tested against the map's
/// obstacle voxels as an fcl::OcTree (see FclSegmentChecker). Motions whose swept sphere leaves
/// the map's box are invalid (FCL does not know the map's bounds; outside the grid is blocked).
/// Buffer cells are not obstacles here; they only cost (SafetyCostObjective).
///
/// Both checkMotion overloads are implemented; the lastValid one bisects to the first contact.
/// Thread-safe: the octree is shared and const, each call builds its own capsule, and the
/// valid/invalid counters (read by ompl::tools::Benchmark as "valid segment fraction") are
/// updated under a lock.

#include "skyplan/ompl/FclSegmentChecker.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>

#include <memory>
#include <mutex>
#include <utility>

namespace skyplan {

class FclMotionValidator : public ompl::base::MotionValidator {
 public:
  /// Builds its own octree of the map. `si` must be a RealVectorStateSpace of dimension 3 (throws
  /// ompl::Exception otherwise).
  FclMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const UrbanMap> map,
                     double uav_radius = 0.0);
  FclMotionValidator(ompl::base::SpaceInformation* si, std::shared_ptr<const UrbanMap> map,
                     double uav_radius = 0.0);
  /// Shares an existing checker (and its octree).
  FclMotionValidator(const ompl::base::SpaceInformationPtr& si,
                     std::shared_ptr<const FclSegmentChecker> checker);
  FclMotionValidator(ompl::base::SpaceInformation* si,
                     std::shared_ptr<const FclSegmentChecker> checker);

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// When the motion is invalid, lastValid.second is the fraction of it that is free (to within
  /// `tolerance()` metres) and lastValid.first (if not null) is set to that state.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  double uavRadius() const { return checker_->uavRadius(); }
  const std::shared_ptr<const FclSegmentChecker>& checker() const { return checker_; }
  /// Precision of lastValid, metres along the motion (default: 1e-3 x the grid's resolution).
  double tolerance() const { return tolerance_; }
  void setTolerance(double metres);

 private:
  void init();
  void count(bool valid) const;
  std::shared_ptr<const FclSegmentChecker> checker_;
  double tolerance_ = 1e-3;
  mutable std::mutex counter_mutex_;
};

}  // namespace skyplan
