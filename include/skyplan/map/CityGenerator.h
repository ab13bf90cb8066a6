#pragma once
/// \file CityGenerator.h
/// Seeded, deterministic synthetic cities of column buildings (the paper's section 4 setup).
/// Output is bit-identical on every platform and standard library: the generator uses its own
/// PRNG (splitmix64-seeded xoshiro256**) and integer-only uniform draws; geometry is in integer
/// cells.

#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace skyplan {

/// xoshiro256** seeded through splitmix64; identical sequences everywhere.
class CityRng {
 public:
  explicit CityRng(std::uint64_t seed);
  std::uint64_t next();
  /// Uniform integer in [lo, hi] (inclusive), unbiased (rejection), lo <= hi.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi);

 private:
  std::uint64_t s_[4];
};

struct GeneratedCity {
  VoxelGrid grid;                   ///< obstacle / free only (no buffer yet)
  std::vector<Building> buildings;  ///< world-metre blocks, exactly the obstacle voxels
  double density = 0.0;             ///< covered footprint cells / (nx ny)
};

/// Generates a city from the generator keys of `config` (size, resolution, density, seed,
/// footprint, height, spacing). Buildings are axis-aligned columns on the cell lattice with sides
/// in [footprint_min, footprint_max] and heights in [height_min, height_max] (rounded to whole
/// cells, clipped at the grid top), at least `spacing` apart, and placed until the footprint
/// density is within 0.5 percentage points of config.density (never above it by more).
/// No building comes within `keep_free_margin` metres (horizontally) of any `keep_free` point.
/// The keep-free points change the city, so the tools pass the config file's own start and goal
/// only (buildConfigMap in UrbanMap.h), never points given on a command line, and the map's
/// description says that they were kept free.
/// Throws MapError when the density cannot be reached (too dense for the spacing, or the
/// keep-free zones leave too little room).
GeneratedCity generateCity(const MapConfig& config,
                           const std::vector<Eigen::Vector3d>& keep_free = {},
                           double keep_free_margin = 0.0);

}  // namespace skyplan
