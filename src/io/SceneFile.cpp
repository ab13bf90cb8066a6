#include "skyplan/io/SceneFile.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/geo/GeoFrame.h"
#include "skyplan/map/BoxDecomposition.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>

namespace skyplan {

namespace {
nlohmann::json vec(const Eigen::Vector3d& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

/// The WGS84 view of a world point, as `skyplan plan --json` writes it (skyplan/source/MapGeo.h:
/// altitude AMSL in the map's vertical datum, AGL over its ground).
nlohmann::json geoPoint(const GeoFrame& frame, const MapGeoreference& g, const Eigen::Vector3d& p) {
  const GeoPoint w = frame.toWgs84(p);
  return nlohmann::json{{"lat", w.lat}, {"lon", w.lon}, {"alt_amsl", w.alt}, {"alt_agl", p.z() - g.ground_z}};
}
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
  // A georeferenced map adds its CRS and the WGS84 view of every point (fields readers of the
  // map frame ignore); a map without CRS writes exactly what it wrote before.
  std::unique_ptr<GeoFrame> geo;
  if (map.georef.georeferenced()) geo = std::make_unique<GeoFrame>(map.georef.crs, map.georef.offset);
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
  if (geo) {
    const Eigen::Vector3d& o = map.georef.offset;
    m["crs"] = {{"crs", geo->crs()},
                {"name", geo->name()},
                {"vertical_datum", map.georef.vertical_datum},
                {"offset", {o.x(), o.y(), o.z()}},
                {"ground_z", map.georef.ground_z}};
  }
  j["map"] = std::move(m);
  j["start"] = vec(start);
  j["goal"] = vec(goal);
  if (geo) {
    j["start_geo"] = geoPoint(*geo, map.georef, start);
    j["goal_geo"] = geoPoint(*geo, map.georef, goal);
  }
  nlohmann::json ps = nlohmann::json::array();
  for (const ScenePath& p : paths) {
    nlohmann::json o;
    o["planner"] = p.planner;
    o["status"] = p.status;
    nlohmann::json wp = nlohmann::json::array();
    for (const auto& w : p.waypoints) wp.push_back(vec(w));
    o["waypoints"] = std::move(wp);
    if (geo) {
      nlohmann::json gw = nlohmann::json::array();
      for (const auto& w : p.waypoints) gw.push_back(geoPoint(*geo, map.georef, w));
      o["waypoints_geo"] = std::move(gw);
    }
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
