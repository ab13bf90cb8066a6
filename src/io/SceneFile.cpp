#include "skyplan/io/SceneFile.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/map/BoxDecomposition.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace skyplan {

namespace {
nlohmann::json vec(const Eigen::Vector3d& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

ScenePath scenePathFrom(const std::string& planner, const SearchResult& result) {
  ScenePath p;
  p.planner = planner;
  p.status = toString(result.status);
  p.waypoints = result.waypoints;
  p.metrics = result.metrics;
  p.planning_seconds = result.planning_seconds;
  p.expansions = result.expansions;
  p.los_checks = result.los_checks;
  return p;
}

std::string sceneJson(const UrbanMap& map, const std::string& config_path,
                      const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                      const std::vector<ScenePath>& paths) {
  nlohmann::json j;
  j["format"] = "skyplan-scene/1";
  nlohmann::json m;
  m["description"] = map.description;
  m["config"] = config_path;
  m["size"] = {map.grid.nx(), map.grid.ny(), map.grid.nz()};
  m["resolution"] = map.grid.resolution();
  m["origin"] = vec(map.grid.origin());
  m["buffer"] = map.config.buffer;
  nlohmann::json boxes = nlohmann::json::array();
  for (const ObstacleBox& b : obstacleBoxes(map)) boxes.push_back({b[0], b[1], b[2], b[3], b[4], b[5]});
  m["obstacle_boxes"] = std::move(boxes);
  j["map"] = std::move(m);
  j["start"] = vec(start);
  j["goal"] = vec(goal);
  nlohmann::json ps = nlohmann::json::array();
  for (const ScenePath& p : paths) {
    nlohmann::json o;
    o["planner"] = p.planner;
    o["status"] = p.status;
    nlohmann::json wp = nlohmann::json::array();
    for (const auto& w : p.waypoints) wp.push_back(vec(w));
    o["waypoints"] = std::move(wp);
    nlohmann::json f;
    f["length"] = num(p.metrics.length);
    f["flight_cost"] = num(p.metrics.flight_cost);
    f["safety_cost"] = num(p.metrics.safety_cost);
    f["path_nodes"] = p.metrics.path_nodes;
    f["planning_seconds"] = num(p.planning_seconds);
    f["turns"] = p.metrics.turns;
    f["total_turn_deg"] = num(p.metrics.total_turn_deg);
    f["max_turn_deg"] = num(p.metrics.max_turn_deg);
    f["min_clearance"] = num(p.metrics.min_clearance);
    f["expansions"] = p.expansions;
    f["los_checks"] = p.los_checks;
    o["figures"] = std::move(f);
    ps.push_back(std::move(o));
  }
  j["paths"] = std::move(ps);
  return j.dump(1) + "\n";
}

void writeScene(const std::string& path, const UrbanMap& map, const std::string& config_path,
                const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                const std::vector<ScenePath>& paths) {
  writeFileAtomically(path, sceneJson(map, config_path, start, goal, paths));
}

}  // namespace skyplan
