#pragma once
/// \file BoxDecomposition.h
/// Obstacle voxels as a few axis-aligned boxes (for scene files and plots, docs/formats.md):
/// world-metre boxes {x0, y0, z0, x1, y1, z1} whose union is exactly the obstacle voxels and
/// which do not overlap.

#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/VoxelGrid.h"

#include <array>
#include <vector>

namespace skyplan {

using ObstacleBox = std::array<double, 6>;  ///< x0, y0, z0, x1, y1, z1 (metres)

/// The map's buildings as blocks (clipped to the grid) when their union is exactly the obstacle
/// voxels and they do not overlap (generated maps); otherwise obstacleBoxes(map.grid).
std::vector<ObstacleBox> obstacleBoxes(const UrbanMap& map);

/// Greedy merge of obstacle voxels: maximal runs along x, grown along y, then along z. Each
/// obstacle voxel is in exactly one box.
std::vector<ObstacleBox> obstacleBoxes(const VoxelGrid& grid);

}  // namespace skyplan
