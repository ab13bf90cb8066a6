#pragma once
/// \file GridAStar.h
/// The paper's baseline, traditional A*, as an OMPL planner: F = G + gamma S + H on the
/// 26-connected voxel grid without corner cutting, no line of sight, no post-processing. It
/// returns the cheapest grid path (resolution-optimal for the flight cost). Same parameters and
/// modes as ImprovedAStar (GridPlanner.h); defaults adaptive_weights = false,
/// line_of_sight = off, shortcut = false.

#include "skyplan/ompl/GridPlanner.h"

namespace skyplan {

class GridAStar : public GridPlanner {
 public:
  explicit GridAStar(const ompl::base::SpaceInformationPtr& si);
};

}  // namespace skyplan
