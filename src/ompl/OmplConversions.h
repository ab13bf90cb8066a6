#pragma once
// Private helpers of the OMPL adapters: RealVectorStateSpace states <-> Eigen, type checks.

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Exception.h>

#include <Eigen/Core>

#include <string>

namespace skyplan {
namespace detail {

/// The state space of `si` as a RealVectorStateSpace of dimension 2 or 3 (or exactly `dim` when
/// given); throws ompl::Exception naming `who` otherwise.
inline const ompl::base::RealVectorStateSpace* requireRealVector(const ompl::base::SpaceInformation* si,
                                                                 const std::string& who,
                                                                 unsigned int dim = 0) {
  if (si == nullptr || !si->getStateSpace())
    throw ompl::Exception(who, "no state space");
  const auto* space =
      dynamic_cast<const ompl::base::RealVectorStateSpace*>(si->getStateSpace().get());
  if (space == nullptr)
    throw ompl::Exception(who, "needs a RealVectorStateSpace, got state space '" +
                                   si->getStateSpace()->getName() + "'");
  const unsigned int d = space->getDimension();
  if (dim != 0 ? d != dim : (d != 2 && d != 3))
    throw ompl::Exception(who, "needs a RealVectorStateSpace of dimension " +
                                   (dim != 0 ? std::to_string(dim) : std::string("2 or 3")) +
                                   ", got dimension " + std::to_string(d));
  return space;
}

inline const ompl::base::RealVectorStateSpace* requireRealVector3(const ompl::base::SpaceInformation* si,
                                                                  const std::string& who) {
  return requireRealVector(si, who, 3);
}

/// A 2D or 3D RealVectorStateSpace state as a point (z = 0 for 2D).
inline Eigen::Vector3d toEigen(const ompl::base::State* s, unsigned int dim = 3) {
  const double* v = s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  return Eigen::Vector3d(v[0], v[1], dim >= 3 ? v[2] : 0.0);
}

inline void fromEigen(const Eigen::Vector3d& p, ompl::base::State* s, unsigned int dim = 3) {
  double* v = s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  v[0] = p.x();
  v[1] = p.y();
  if (dim >= 3) v[2] = p.z();
}

}  // namespace detail
}  // namespace skyplan
