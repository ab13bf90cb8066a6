#include "skyplan/ompl/GridAStar.h"

namespace skyplan {

// SearchParams::traditional() names SearchAlgorithm::TraditionalAStar: the planner's algorithm.
GridAStar::GridAStar(const ompl::base::SpaceInformationPtr& si)
    : GridPlanner(si, "GridAStar", SearchParams::traditional()) {}

}  // namespace skyplan
