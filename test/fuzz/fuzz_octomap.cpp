// Fuzz target: the OctoMap .bt / .ot reader (validated before OctoMap parses it). The input is
// the file's bytes unchanged (seeds stay real files); the reader picks the binary (.bt) or the
// full (.ot) parser from the header line, so both get mutants. Bad input must end in MapError;
// a crash, hang or other exception is a finding.
#include "FuzzUtil.h"

#include "skyplan/io/OctoMapIO.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skyplan;
  const std::string path = fuzz::writeTemp(data, size, ".bt");
  // A small voxel cap: a tiny file may claim a huge tree; the reader must refuse it, not allocate.
  const std::size_t max_voxels = std::size_t(1) << 22;
  for (UnknownPolicy policy : {UnknownPolicy::Obstacle, UnknownPolicy::Free}) {
    try {
      const VoxelGrid g = readOctoMap(path, policy, max_voxels);
      if (g.empty() || g.size() > max_voxels) std::abort();
    } catch (const MapError&) {
    }
  }
  std::remove(path.c_str());
  return 0;
}
