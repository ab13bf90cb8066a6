#pragma once
/// \file GridAStar.h
/// The paper's baseline, traditional A*, as an OMPL planner: F = G + gamma S + H on the
/// 26-connected voxel grid without corner cutting, no line of sight, no post-processing. It
/// returns the cheapest grid path (resolution-optimal for the flight cost). It runs
/// SearchAlgorithm::TraditionalAStar by name (SearchParams::traditional()). Same declared
/// parameters and modes as ImprovedAStar (GridPlanner.h), with defaults adaptive_weights = false,
/// line_of_sight = off, stride = 1, shortcut = false; alpha, beta, alpha_max and beta_min are
/// declared but not read (alpha = beta = 1), and adaptive_weights = 1, line_of_sight lazy or
/// eager, or stride 2 make solve() throw ompl::Exception (they would be another algorithm:
/// ImprovedAStar has them).

#include "skyplan/ompl/GridPlanner.h"

namespace skyplan {

class GridAStar : public GridPlanner {
 public:
  explicit GridAStar(const ompl::base::SpaceInformationPtr& si);
};

}  // namespace skyplan
