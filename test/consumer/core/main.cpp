// A program on skyplan::core alone (config, map, search; Eigen only): a voxel grid with a wall,
// its safety buffer, and the improved A* around the wall.
#include <skyplan/config/ConfigFile.h>
#include <skyplan/map/SafetyBuffer.h>
#include <skyplan/map/VoxelGrid.h>
#include <skyplan/search/GridSearch.h>

#include <iostream>

int main() {
  const auto cfg = skyplan::ConfigFile::parse("[map]\nresolution = 1.0\n", "inline.cfg");
  skyplan::VoxelGrid grid(20, 20, 4, cfg.getDouble("map.resolution"));
  grid.fillBox({10, 0, 0}, {10, 16, 3}, skyplan::Voxel::Obstacle);  // a wall; a gap at y >= 17
  skyplan::applySafetyBuffer(grid, 1.0);
  skyplan::GridSearch search(grid);
  const Eigen::Vector3d start(2.5, 2.5, 1.5), goal(17.5, 2.5, 1.5);
  const skyplan::SearchResult r = search.plan(start, goal);
  if (!r.solved()) {
    std::cerr << "no path: " << r.message << "\n";
    return 1;
  }
  for (const Eigen::Vector3d& p : r.waypoints) {
    if (grid.atPoint(p) == skyplan::Voxel::Obstacle) {
      std::cerr << "waypoint in an obstacle\n";
      return 1;
    }
  }
  // The straight line is 15 m; around the wall's end it is more than twice that.
  std::cout << "core: " << r.waypoints.size() << " waypoints, length " << r.metrics.length
            << " m\n";
  return r.metrics.length > 30.0 ? 0 : 1;
}
