#include "skyplan/ompl/FclMotionValidator.h"

#include "OmplConversions.h"

#include <ompl/util/Exception.h>

#include <cmath>
#include <string>

namespace skyplan {

FclMotionValidator::FclMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                       std::shared_ptr<const UrbanMap> map, double uav_radius)
    : FclMotionValidator(si.get(), std::move(map), uav_radius) {}

FclMotionValidator::FclMotionValidator(ompl::base::SpaceInformation* si,
                                       std::shared_ptr<const UrbanMap> map, double uav_radius)
    : ompl::base::MotionValidator(si),
      checker_(std::make_shared<const FclSegmentChecker>(std::move(map), uav_radius)) {
  init();
}

FclMotionValidator::FclMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                       std::shared_ptr<const FclSegmentChecker> checker)
    : FclMotionValidator(si.get(), std::move(checker)) {}

FclMotionValidator::FclMotionValidator(ompl::base::SpaceInformation* si,
                                       std::shared_ptr<const FclSegmentChecker> checker)
    : ompl::base::MotionValidator(si), checker_(std::move(checker)) {
  init();
}

void FclMotionValidator::init() {
  if (!checker_) throw ompl::Exception("FclMotionValidator", "the segment checker is null");
  detail::requireRealVector3(si_, "FclMotionValidator");
  tolerance_ = 1e-3 * checker_->map()->grid.resolution();
}

void FclMotionValidator::setTolerance(double metres) {
  if (!(metres > 0.0) || !std::isfinite(metres))
    throw ompl::Exception("FclMotionValidator",
                          "tolerance must be a positive number of metres, got " +
                              std::to_string(metres));
  tolerance_ = metres;
}

void FclMotionValidator::count(bool valid) const {
  // OMPL's valid_ / invalid_ are plain members; planners may check motions from several threads.
  std::lock_guard<std::mutex> lock(counter_mutex_);
  if (valid) ++valid_;
  else ++invalid_;
}

bool FclMotionValidator::checkMotion(const ompl::base::State* s1,
                                     const ompl::base::State* s2) const {
  const bool ok = checker_->visible(detail::toEigen(s1), detail::toEigen(s2));
  count(ok);
  return ok;
}

bool FclMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                     std::pair<ompl::base::State*, double>& lastValid) const {
  const double t =
      checker_->freeFraction(detail::toEigen(s1), detail::toEigen(s2), tolerance_);
  const bool ok = t >= 1.0;
  if (!ok) {
    lastValid.second = std::max(0.0, t);
    if (lastValid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, lastValid.second, lastValid.first);
  }
  count(ok);
  return ok;
}

}  // namespace skyplan
