// A program on skyplan::ompl: data/city05.cfg (through the map sources of skyplan::io), solved
// by skyplan::ImprovedAStar in OMPL's SimpleSetup with skyplan's validity checker and motions.
#include <skyplan/config/ConfigFile.h>
#include <skyplan/ompl/ImprovedAStar.h>
#include <skyplan/ompl/UrbanSpace.h>
#include <skyplan/source/MapSource.h>

#include <ompl/geometric/SimpleSetup.h>

#include <exception>
#include <iostream>
#include <memory>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer_ompl DATA_DIR\n";
    return 2;
  }
  try {
    const auto cfg = skyplan::ConfigFile::load(std::string(argv[1]) + "/city05.cfg");
    const skyplan::ProblemConfig problem = skyplan::parseProblemConfig(cfg);
    auto map = std::make_shared<const skyplan::UrbanMap>(
        skyplan::buildConfigMap(skyplan::parseMapConfig(cfg), problem));
    const Eigen::Vector3d start = skyplan::resolveProblemPoint(problem, *map, problem.start);
    const Eigen::Vector3d goal = skyplan::resolveProblemPoint(problem, *map, problem.goal);
    auto ss = skyplan::createSimpleSetup(map);
    skyplan::setStartAndGoal(*ss, start, goal);
    ss->setPlanner(std::make_shared<skyplan::ImprovedAStar>(ss->getSpaceInformation()));
    const ompl::base::PlannerStatus status = ss->solve(10.0);
    if (status != ompl::base::PlannerStatus::EXACT_SOLUTION) {
      std::cerr << "no path: " << status.asString() << "\n";
      return 1;
    }
    const auto waypoints = skyplan::toWaypoints(ss->getSolutionPath());
    std::cout << "ompl: ImprovedAStar " << waypoints.size() << " waypoints, flight cost "
              << ss->getProblemDefinition()->getSolutions().front().cost_.value() << "\n";
    return waypoints.size() >= 2 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
