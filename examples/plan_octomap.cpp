// Plan a UAV path on an OctoMap (.bt) with skyplan's improved A* inside OMPL's SimpleSetup.
// Usage: plan_octomap map.bt [sx sy sz gx gy gz]   (metres, the map's own frame)
// The default query crosses data/mbzirc_challenge3.bt at 2.1 m.
#include <skyplan/map/UrbanMap.h>
#include <skyplan/ompl/ImprovedAStar.h>
#include <skyplan/ompl/UrbanSpace.h>
#include <skyplan/source/MapSource.h>

#include <ompl/geometric/SimpleSetup.h>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>

int main(int argc, char** argv) {
  if (argc != 2 && argc != 8) {
    std::cerr << "usage: " << argv[0] << " map.bt [sx sy sz gx gy gz]\n";
    return 2;
  }
  double q[6] = {-30.5, -20.3, 2.1, 27.1, 23.9, 2.1};
  for (int i = 0; argc == 8 && i < 6; ++i) {
    char* end = nullptr;
    q[i] = std::strtod(argv[2 + i], &end);
    if (end == argv[2 + i] || *end != '\0') {
      std::cerr << "not a number: '" << argv[2 + i] << "'\n";
      return 2;
    }
  }
  try {
    skyplan::MapConfig config;  // unknown space is an obstacle; 1 m safety buffer
    config.source = config.source_path = argv[1];
    auto map = std::make_shared<const skyplan::UrbanMap>(skyplan::buildMap(config));
    auto ss = skyplan::createSimpleSetup(map);  // validity, FCL motions, flight-cost objective
    skyplan::setStartAndGoal(*ss, {q[0], q[1], q[2]}, {q[3], q[4], q[5]});
    ss->setPlanner(std::make_shared<skyplan::ImprovedAStar>(ss->getSpaceInformation()));
    const ompl::base::PlannerStatus status = ss->solve(30.0);
    if (status != ompl::base::PlannerStatus::EXACT_SOLUTION) {
      std::cerr << "no path: " << status.asString() << "\n";
      return 1;
    }
    for (const Eigen::Vector3d& p : skyplan::toWaypoints(ss->getSolutionPath()))
      std::cout << p.x() << " " << p.y() << " " << p.z() << "\n";
    std::cout << "flight cost " << ss->getProblemDefinition()->getSolutions().front().cost_.value()
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
