// Fuzz target: the Moving AI .3dmap and .3dscen readers. Bad input must end in MapError.
#include "FuzzUtil.h"

#include "skyplan/io/MovingAiIO.h"

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skyplan;
  const std::size_t max_voxels = std::size_t(1) << 22;  // refuse, do not allocate, huge headers
  const std::string map = fuzz::writeTemp(data, size, ".3dmap");
  try {
    const VoxelGrid g = readMovingAiMap(map, max_voxels);
    if (g.empty() || g.size() > max_voxels) std::abort();
  } catch (const MapError&) {
  }
  std::remove(map.c_str());
  const std::string scen = fuzz::writeTemp(data, size, ".3dscen");
  try {
    (void)readMovingAiScenario(scen);
  } catch (const MapError&) {
  }
  std::remove(scen.c_str());
  return 0;
}
