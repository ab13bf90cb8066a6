// A program on skyplan::bench: planbench's OMPL planner registry, one planner made on the probe
// space information and its parameters set by name.
#include <skyplan/bench/PlannerRegistry.h>

#include <ompl/base/Planner.h>
#include <ompl/util/Console.h>

#include <iostream>
#include <string>

int main() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // no "parameter is now" debug line
  const skyplan::PlannerRegistry registry = skyplan::PlannerRegistry::ompl();
  if (!registry.has("rrtstar")) {
    std::cerr << "no rrtstar in the registry\n";
    return 1;
  }
  const auto planner = registry.create("rrtstar", skyplan::makeProbeSpaceInformation());
  skyplan::setPlannerParam(*planner, "range", "2.5", "rrtstar");
  std::string range;
  planner->params().getParam("range", range);
  std::cout << "bench: " << registry.names().size() << " planners, made " << planner->getName()
            << " with range " << range << "\n";
  return std::stod(range) == 2.5 ? 0 : 1;
}
