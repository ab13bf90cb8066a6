#pragma once
/// \file FclSegmentChecker.h
/// The FCL line-of-sight backend: the UAV as a sphere of radius `uav_radius` swept along a
/// straight motion (an fcl::Capsule) tested against the map's obstacle voxels as an fcl::OcTree.
///
/// Real-city coordinates (x ~ 85000 m) do not fit OctoMap keys, so the octree is built in the
/// map's local frame (world - grid origin) and every query is shifted the same way. FCL does not
/// know the map's extent: a motion whose swept sphere leaves the grid's box is rejected here
/// (outside the grid is blocked, docs/method.md §1). Thread-safe: the octree is shared and const,
/// every query makes its own capsule.

#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/SegmentTraversal.h"

#include <Eigen/Core>

#include <memory>

namespace octomap {
class OcTree;
}

namespace skyplan {

class FclSegmentChecker : public SegmentChecker {
 public:
  /// Builds the octree of the map's obstacle voxels (map-local frame). Throws
  /// std::invalid_argument for a null map, an empty grid or a negative / non-finite radius.
  explicit FclSegmentChecker(std::shared_ptr<const UrbanMap> map, double uav_radius = 0.0);
  /// Uses an existing octree of the obstacle voxels, built in the map-local frame (world - grid
  /// origin) at the grid's resolution, e.g. toOcTree(map->grid, true). Shares it.
  FclSegmentChecker(std::shared_ptr<const UrbanMap> map,
                    std::shared_ptr<const octomap::OcTree> local_tree, double uav_radius);
  ~FclSegmentChecker() override;

  /// True when the sphere swept from p to q touches no obstacle voxel and stays in the grid box.
  bool visible(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const override;
  /// Largest t in [0, 1] such that the motion p -> p + t (q - p) is free (found by clipping to
  /// the box, then bisection to `tolerance` metres of motion); -1 when the sphere at p itself
  /// collides or p lies outside the box. Returns 1 when the whole motion is free.
  double freeFraction(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                      double tolerance = 1e-4) const;
  /// True when the sphere centred at p is free and inside the box.
  bool pointFree(const Eigen::Vector3d& p) const { return visible(p, p); }

  double uavRadius() const { return radius_; }
  const std::shared_ptr<const UrbanMap>& map() const { return map_; }
  /// The obstacle octree in the map-local frame.
  const std::shared_ptr<const octomap::OcTree>& localOcTree() const { return tree_; }

 private:
  struct Fcl;
  bool collides(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const;  // local frame
  std::shared_ptr<const UrbanMap> map_;
  std::shared_ptr<const octomap::OcTree> tree_;
  std::unique_ptr<Fcl> fcl_;
  double radius_ = 0.0;
  Eigen::Vector3d lo_, hi_;  ///< the box the sphere centre must stay in, local frame
};

}  // namespace skyplan
