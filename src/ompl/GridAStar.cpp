#include "skyplan/ompl/GridAStar.h"

namespace skyplan {

GridAStar::GridAStar(const ompl::base::SpaceInformationPtr& si)
    : GridPlanner(si, "GridAStar", SearchParams::traditional()) {}

}  // namespace skyplan
