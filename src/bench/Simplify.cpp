#include "skyplan/bench/BenchmarkRunner.h"

#include <ompl/geometric/PathSimplifier.h>

namespace skyplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

std::string simplifiedLabel(Simplify mode) {
  switch (mode) {
    case Simplify::Length: return "length-simplified";
    case Simplify::Cost: return "cost-simplified";
    default: return "";
  }
}

void simplifyPath(og::PathGeometric& path, Simplify mode, const ob::GoalPtr& goal,
                  const ob::OptimizationObjectivePtr& objective,
                  const ob::PlannerTerminationCondition& ptc) {
  if (mode == Simplify::Off) return;
  og::PathSimplifier simplifier(path.getSpaceInformation(), goal, objective);
  if (mode == Simplify::Length) {
    simplifier.simplify(path, ptc);
    return;
  }
  // shortcutPath (OMPL 1.5.2) compares the objective's cost of the stretch between two points of
  // the path with that of the straight motion and skips the shortcut when the stretch is cheaper;
  // the objective's motion costs are additive along a segment, so no kept shortcut raises the
  // path's cost. It makes (state count) attempts per call: call it again while that pays.
  double cost = path.cost(objective).value();
  for (unsigned idle = 0; idle < 5 && !ptc;) {
    simplifier.shortcutPath(path);
    const double now = path.cost(objective).value();
    if (now < cost) {
      cost = now;
      idle = 0;
    } else {
      ++idle;
    }
  }
}

}  // namespace skyplan
