#pragma once
/// \file OctoMapValidityChecker.h
/// An ompl::base::StateValidityChecker for a 3D RealVectorStateSpace bounded by a skyplan map:
/// a state is valid when it lies inside the space's bounds and not in an obstacle voxel (buffer
/// cells are valid: they only cost; unknown space was already resolved by the map). clearance()
/// is the exact Euclidean distance to the nearest obstacle voxel (DistanceField), so
/// specs_.clearanceComputationType is EXACT and Benchmark's "solution clearance" is exact.
///
/// The checker owns the map's obstacle OctoMap (built in the map-local frame, world - grid
/// origin, see OctoMapIO.h toOcTree), which FclMotionValidator shares. Its presence in a
/// SpaceInformation is what lets ImprovedAStar / GridAStar search the map directly.

#include "skyplan/map/UrbanMap.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include <Eigen/Core>

#include <memory>

namespace octomap {
class OcTree;
}

namespace skyplan {

class DistanceField;

class OctoMapValidityChecker : public ompl::base::StateValidityChecker {
 public:
  /// Builds the map's distance field and obstacle octree. Throws ompl::Exception for a null map
  /// or a state space that is not a 3D RealVectorStateSpace.
  OctoMapValidityChecker(const ompl::base::SpaceInformationPtr& si,
                         std::shared_ptr<const UrbanMap> map);
  OctoMapValidityChecker(ompl::base::SpaceInformation* si, std::shared_ptr<const UrbanMap> map);
  ~OctoMapValidityChecker() override;

  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const ompl::base::State* state, double& dist) const override;
  using ompl::base::StateValidityChecker::clearance;  // keep OMPL's other overloads visible
  /// Metres from the state to the nearest obstacle voxel (0 inside one).
  double clearance(const ompl::base::State* state) const override;

  /// The same tests on a point (world frame): in the grid and not in an obstacle voxel.
  bool isValidPoint(const Eigen::Vector3d& p) const;
  double clearance(const Eigen::Vector3d& p) const;

  const std::shared_ptr<const UrbanMap>& map() const { return map_; }
  const VoxelGrid& grid() const { return map_->grid; }
  const DistanceField& distanceField() const { return *distance_; }
  /// Obstacle voxels as an OctoMap in the map-local frame (world - grid origin).
  const std::shared_ptr<const octomap::OcTree>& localOcTree() const { return tree_; }

 private:
  void init();
  std::shared_ptr<const UrbanMap> map_;
  std::unique_ptr<const DistanceField> distance_;
  std::shared_ptr<const octomap::OcTree> tree_;
};

}  // namespace skyplan
