// data/city25_fenced.cfg (geofences and an airspace band, skyplan/source/Geofence.h) in
// og::SimpleSetup: skyplan's grid planners and OMPL's sampling planners, and the simplified paths
// of the latter, never enter a fence prism (checked on the fences' polygons, not the grid) and
// never leave the band.
#include "common/GeofenceCheck.h"

#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/source/MapSource.h"

#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

namespace skyplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

std::shared_ptr<const UrbanMap> fencedCity() {
  static std::shared_ptr<const UrbanMap> map = [] {
    const ConfigFile cfg = ConfigFile::load(std::string(SKYPLAN_DATA_DIR) + "/city25_fenced.cfg");
    return std::make_shared<const UrbanMap>(buildConfigMap(parseMapConfig(cfg), parseProblemConfig(cfg)));
  }();
  return map;
}

void expectInsideTheRules(const std::vector<Eigen::Vector3d>& w, const UrbanMap& map, const std::string& what) {
  ASSERT_GE(w.size(), 2u) << what;
  for (const auto& p : w) {
    EXPECT_LE(p.z(), map.airspace.z_ceiling + 1e-9) << what;
    EXPECT_GE(p.z(), map.airspace.z_floor - 1e-9) << what;
  }
  for (std::size_t s = 0; s + 1 < w.size(); ++s)
    for (const Geofence& f : map.geofences)
      EXPECT_FALSE(testutil::segmentEntersPrism(w[s], w[s + 1], f)) << what << ": segment " << s << " enters " << f.name;
}

TEST(GeofenceOmpl, PlannersKeepOutOfFencesAndInTheBand) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(5);
  const auto map = fencedCity();
  ASSERT_EQ(map->geofences.size(), 2u);
  ASSERT_TRUE(map->airspace.given());
  const std::vector<std::pair<std::string, std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>>> planners{
      {"ImprovedAStar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<ImprovedAStar>(si); }},
      {"GridAStar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<GridAStar>(si); }},
      {"RRTConnect", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); }},
      {"PRM", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }},
  };
  for (const auto& [name, make] : planners) {
    auto ss = createSimpleSetup(map, {});
    setStartAndGoal(*ss, {5.5, 5.5, 1.5}, {89.5, 89.5, 1.5});
    ss->setPlanner(make(ss->getSpaceInformation()));
    const bool grid = name == "ImprovedAStar" || name == "GridAStar";
    const ob::PlannerStatus st = ss->solve(grid ? 60.0 : 0.5);
    ASSERT_EQ(st, ob::PlannerStatus::EXACT_SOLUTION) << name << ": " << st.asString();
    expectInsideTheRules(toWaypoints(ss->getSolutionPath()), *map, name);
    if (!grid) {
      ss->simplifySolution(0.2);
      expectInsideTheRules(toWaypoints(ss->getSolutionPath()), *map, name + " simplified");
    }
  }
}

}  // namespace
}  // namespace skyplan
