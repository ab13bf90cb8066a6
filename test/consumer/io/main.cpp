// A program on skyplan::io: reads data/Simple.3dmap (Moving AI) and data/mbzirc_challenge3.bt
// (OctoMap), builds data/city05.cfg's map through the map sources, and plans a query of the
// Moving AI scenario file on its map.
#include <skyplan/config/ConfigFile.h>
#include <skyplan/io/MovingAiIO.h>
#include <skyplan/io/OctoMapIO.h>
#include <skyplan/search/GridSearch.h>
#include <skyplan/source/MapSource.h>

#include <exception>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer_io DATA_DIR\n";
    return 2;
  }
  const std::string data = argv[1];
  try {
    const skyplan::VoxelGrid ai = skyplan::readMovingAiMap(data + "/Simple.3dmap");
    const skyplan::VoxelGrid bt =
        skyplan::readOctoMap(data + "/mbzirc_challenge3.bt", skyplan::UnknownPolicy::Obstacle);
    const auto cfg = skyplan::ConfigFile::load(data + "/city05.cfg");
    const skyplan::UrbanMap city =
        skyplan::buildConfigMap(skyplan::parseMapConfig(cfg), skyplan::parseProblemConfig(cfg));
    skyplan::GridSearch search(ai);
    // A query of data/Simple.3dmap.3dscen (start 56 76 52, goal 48 85 45).
    const skyplan::SearchResult r = search.plan(ai.cellCenter(56, 76, 52), ai.cellCenter(48, 85, 45));
    std::cout << "io: Simple.3dmap " << ai.counts().obstacle << " obstacle cells, mbzirc "
              << bt.counts().obstacle << ", city05 " << city.grid.counts().obstacle
              << ", search " << skyplan::toString(r.status) << "\n";
    return r.solved() && ai.counts().obstacle > 0 && bt.counts().obstacle > 0 &&
                   city.grid.counts().obstacle > 0
               ? 0
               : 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
