// A project that links the installed skyplan package: it must compile against the installed
// headers only and link through skyplan::skyplan (which brings OMPL, FCL and OctoMap along).
#include <skyplan/config/ConfigFile.h>
#include <skyplan/map/VoxelGrid.h>

#include <iostream>

int main() {
  skyplan::VoxelGrid grid(10, 10, 5, 1.0);
  grid.fillBox({2, 2, 0}, {4, 4, 3}, skyplan::Voxel::Obstacle);
  const auto cfg = skyplan::ConfigFile::parse("[map]\nresolution = 1.0\n", "inline.cfg");
  const auto counts = grid.counts();
  std::cout << "obstacles " << counts.obstacle << " resolution " << cfg.getDouble("map.resolution")
            << "\n";
  return counts.obstacle == 36 ? 0 : 1;
}
