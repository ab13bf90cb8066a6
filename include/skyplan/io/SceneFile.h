#pragma once
/// \file SceneFile.h
/// Scene files (docs/formats.md, "skyplan-scene/1"): a map reference with its obstacle boxes,
/// the query's start and goal, and one or more planned paths with their figures; written
/// atomically, read by planviz. Written by `skyplan plan --save` and planbench.

#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/SearchTypes.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace skyplan {

/// One planned path of a scene.
struct ScenePath {
  std::string planner;                     ///< e.g. "improved_astar"
  std::string status = "solved";           ///< toString(SearchStatus) or an OMPL status
  std::vector<Eigen::Vector3d> waypoints;  ///< may be empty (unsolved)
  PathMetrics metrics;
  double planning_seconds = 0.0;
  std::size_t expansions = 0;  ///< 0 when not applicable
  std::size_t los_checks = 0;
};

/// A ScenePath from a search result.
ScenePath scenePathFrom(const std::string& planner, const SearchResult& result);

/// The scene as JSON text (one object; infinite figures, e.g. the clearance of a map without
/// obstacles, are written as null).
std::string sceneJson(const UrbanMap& map, const std::string& config_path,
                      const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                      const std::vector<ScenePath>& paths);

/// Writes sceneJson(...) to `path` atomically. Throws OutputError naming the path on failure.
void writeScene(const std::string& path, const UrbanMap& map, const std::string& config_path,
                const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                const std::vector<ScenePath>& paths);

}  // namespace skyplan
