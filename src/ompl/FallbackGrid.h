#pragma once
// Private to the OMPL adapters: GridPlanner's fallback mode (GridPlanner.h), a skyplan voxel grid
// made from a 2D or 3D RealVectorStateSpace problem that skyplan did not build.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SegmentTraversal.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include <memory>
#include <string>

namespace skyplan {

/// The discretisation of a foreign problem: its bounds cut into cells, each cell an obstacle
/// unless its centre is inside the bounds and si->isValid; line of sight through si->checkMotion.
/// There is no safety buffer: the space information's checkers are the only truth.
class FallbackGrid {
 public:
  /// `si` must outlive this object; its state space a RealVectorStateSpace of dimension `dim`
  /// (2 or 3).
  FallbackGrid(const ompl::base::SpaceInformation* si, unsigned int dim);
  ~FallbackGrid();
  FallbackGrid(const FallbackGrid&) = delete;
  FallbackGrid& operator=(const FallbackGrid&) = delete;

  /// The grid of the space's bounds at `resolution` metres (<= 0: automatic, the longest side /
  /// 100, coarsened by 1.25x steps to at most 250 000 cells). 2D: one layer whose centres lie at
  /// z = 0. One si->isValid call per cell; `ptc` is polled before every row of cells, and when it
  /// fires the result is nullptr. Throws ompl::Exception naming `who` when the bounds need more
  /// than 2e8 cells (before any validity call).
  std::unique_ptr<VoxelGrid> discretise(double resolution,
                                        const ompl::base::PlannerTerminationCondition& ptc,
                                        const std::string& who) const;

  /// Line of sight p -> q of the fallback: si->isValid(q) and si->checkMotion(p, q).
  const SegmentChecker* segmentChecker() const;

 private:
  class MotionChecker;
  const ompl::base::SpaceInformation* si_;
  unsigned int dim_;
  std::unique_ptr<MotionChecker> checker_;
};

}  // namespace skyplan
