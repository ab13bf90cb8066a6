#pragma once
/// \file MovingAiIO.h
/// Moving AI 3D voxel benchmark files (Brewer & Sturtevant, SoCS 2018): `.3dmap` maps and
/// `.3dscen` problem lists. Format (../shared/data/README.md): `.3dmap` line 1 `voxel X Y Z`, then
/// one blocked voxel `x y z` a line (0-based). `.3dscen` line 1 `version 1`, line 2 the map file
/// name, then `sx sy sz gx gy gz optimal_cost ratio` a line.
///
/// Map voxel (x, y, z) is VoxelGrid cell (i, j, k) = (x, y, z), resolution 1 m, origin 0; no
/// buffer is applied here (the benchmark's costs assume none).

#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/VoxelGrid.h"

#include <string>
#include <vector>

namespace skyplan {

/// Reads a .3dmap into an obstacle/free grid (resolution 1, origin 0). Throws MapError naming the
/// file (and line) for a missing, empty or unreadable file, a directory, a bad header, a size
/// over `max_voxels`, malformed lines or coordinates outside the declared size.
VoxelGrid readMovingAiMap(const std::string& path,
                          std::size_t max_voxels = std::size_t(1) << 32);

struct MovingAiProblem {
  CellIndex start, goal;  ///< map voxels (= grid cells)
  double optimal_cost = 0.0;  ///< 26-connected, costs 1 / sqrt 2 / sqrt 3, no corner cutting
  double ratio = 0.0;         ///< optimal cost / 3D octile distance
  int line = 0;               ///< line in the .3dscen file
};

struct MovingAiScenario {
  std::string map_name;  ///< line 2 of the file, as written (usually a bare file name)
  std::string map_path;  ///< map_name resolved against the scenario file's folder
  std::vector<MovingAiProblem> problems;
};

/// Reads a .3dscen. Throws MapError naming the file and line for any malformed line.
MovingAiScenario readMovingAiScenario(const std::string& path);

}  // namespace skyplan
