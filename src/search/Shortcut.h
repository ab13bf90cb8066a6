#pragma once
// The improved A*'s post-processing (paper Fig. 3 e-f; private to the search area).

#include "search/CostModel.h"
#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace skyplan {
namespace gridsearch {

/// From each kept waypoint, jumps to the furthest later waypoint in sight when the direct
/// segment does not raise the flight cost of the part it replaces. Once `stop` returns true the
/// remaining waypoints are kept as they are.
void shortcutPath(const VoxelGrid& grid, const CostModel& cost, Sight& sight,
                  const std::function<bool()>& stop, std::vector<Eigen::Vector3d>& wp);

}  // namespace gridsearch
}  // namespace skyplan
