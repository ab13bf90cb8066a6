#include "skyplan/ompl/FclSegmentChecker.h"

#include "OcTreeShare.h"

#include "skyplan/io/OctoMapIO.h"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <octomap/OcTree.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace skyplan {

namespace {

void checkArgs(const std::shared_ptr<const UrbanMap>& map, double radius) {
  if (!map) throw std::invalid_argument("FclSegmentChecker: the map is null");
  if (map->grid.empty()) throw std::invalid_argument("FclSegmentChecker: the map's grid is empty");
  if (!std::isfinite(radius) || radius < 0.0)
    throw std::invalid_argument("FclSegmentChecker: uav_radius must be a finite number >= 0, got " +
                                std::to_string(radius));
}

}  // namespace

struct FclSegmentChecker::Fcl {
  std::shared_ptr<fcl::OcTree<double>> tree;
};

FclSegmentChecker::FclSegmentChecker(std::shared_ptr<const UrbanMap> map, double uav_radius)
    : FclSegmentChecker(map, map && !map->grid.empty() ? detail::shareTree(toOcTree(map->grid, true)) : nullptr,
                        uav_radius) {}

FclSegmentChecker::FclSegmentChecker(std::shared_ptr<const UrbanMap> map,
                                     std::shared_ptr<const octomap::OcTree> local_tree,
                                     double uav_radius)
    : map_(std::move(map)), tree_(std::move(local_tree)), fcl_(new Fcl), radius_(uav_radius) {
  checkArgs(map_, radius_);
  if (!tree_) throw std::invalid_argument("FclSegmentChecker: the octree is null");
  const double res = map_->grid.resolution();
  if (std::abs(tree_->getResolution() - res) > 1e-9 * res)
    throw std::invalid_argument("FclSegmentChecker: the octree's resolution " +
                                std::to_string(tree_->getResolution()) +
                                " differs from the grid's " + std::to_string(res));
  fcl_->tree = std::make_shared<fcl::OcTree<double>>(tree_);
  const Eigen::Vector3d extent = map_->grid.maxCorner() - map_->grid.origin();
  lo_ = Eigen::Vector3d::Constant(radius_);
  hi_ = extent - Eigen::Vector3d::Constant(radius_);
}

FclSegmentChecker::~FclSegmentChecker() = default;

bool FclSegmentChecker::collides(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const {
  const Eigen::Vector3d d = q - p;
  const double len = d.norm();
  fcl::Capsule<double> capsule(radius_, len);
  capsule.computeLocalAABB();
  fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
  if (len > 0.0) tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d)
                                   .toRotationMatrix();
  tf.translation() = 0.5 * (p + q);
  fcl::CollisionRequest<double> request;  // one contact is enough: a yes/no answer
  fcl::CollisionResult<double> result;
  fcl::collide(fcl_->tree.get(), fcl::Transform3<double>::Identity(), &capsule, tf, request, result);
  return result.isCollision();
}

bool FclSegmentChecker::visible(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const {
  const Eigen::Vector3d& o = map_->grid.origin();
  const Eigen::Vector3d a = p - o, b = q - o;
  // Both ends in the (convex) box: the whole motion is.
  for (int i = 0; i < 3; ++i) {
    if (!(a[i] >= lo_[i] && a[i] <= hi_[i] && b[i] >= lo_[i] && b[i] <= hi_[i])) return false;
  }
  return !collides(a, b);
}

double FclSegmentChecker::freeFraction(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                       double tolerance) const {
  const Eigen::Vector3d& o = map_->grid.origin();
  const Eigen::Vector3d a = p - o, d = q - p;
  // 1) Clip the motion to the box (slab method); the start must lie in it.
  double t_hi = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (!(a[i] >= lo_[i] && a[i] <= hi_[i])) return -1.0;
    if (d[i] > 0.0) t_hi = std::min(t_hi, (hi_[i] - a[i]) / d[i]);
    else if (d[i] < 0.0) t_hi = std::min(t_hi, (lo_[i] - a[i]) / d[i]);
  }
  t_hi = std::max(0.0, t_hi);
  // 2) The clipped motion at once; most motions end here.
  if (!collides(a, a + t_hi * d)) return t_hi;
  if (collides(a, a)) return -1.0;
  // 3) Bisection: [0, lo] is free, [0, hi] is not.
  const double len = d.norm();
  double lo = 0.0, hi = t_hi;
  while ((hi - lo) * len > tolerance) {
    const double mid = 0.5 * (lo + hi);
    if (collides(a, a + mid * d)) hi = mid;
    else lo = mid;
  }
  return lo;
}

}  // namespace skyplan
