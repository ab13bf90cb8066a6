#pragma once
/// \file OctoMapIO.h
/// OctoMap (octomap::OcTree) export and import.
///
/// Export writes the grid as a pruned occupancy octree with free space marked explicitly
/// (obstacle cells occupied; free and buffer cells free; outside the grid unknown), so that
/// reading it back gives the same obstacle/free grid. The .bt stream is built directly from an
/// obstacle pyramid of the grid (only the pruned nodes are ever created), in OctoMap's own
/// binary format, and octovis shows it.
///
/// Frames: octree keys cover only about ±(2^15 × resolution) metres around 0 (and OctoMap works
/// in float), so real-city coordinates (x = 85000 m) do not fit. With `local_frame` the tree is
/// built in map-local coordinates (world − grid origin: cell (i, j, k) is key 2^15 + (i, j, k));
/// otherwise in world coordinates, which requires the origin to be a multiple of the resolution
/// and the grid to lie within the key range.
///
/// Import: the grid bounds are the bounding box of the tree's known leaves (on its own key
/// lattice, so snapped to its resolution); a cell is Obstacle when its leaf is occupied by the
/// tree's own threshold (isNodeOccupied), Free when free, and unknown cells follow
/// UnknownPolicy. Files are validated before OctoMap parses them (OctoMap itself does not survive
/// corrupt or truncated input): a bad file is a MapError naming it.

#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/VoxelGrid.h"

#include <memory>
#include <string>

namespace octomap {
class OcTree;
}

namespace skyplan {

/// True when the grid can be exported in world coordinates (origin on the resolution lattice,
/// every cell within the octree's key range).
bool fitsOctreeWorldFrame(const VoxelGrid& grid);

/// OctoMap .bt bytes for the grid. Throws MapError when the grid does not fit the octree key
/// range in the requested frame (local: more than 32768 cells along an axis).
std::string octreeBinary(const VoxelGrid& grid, bool local_frame);

/// The grid as an OcTree (built from octreeBinary). Throws MapError as octreeBinary.
std::shared_ptr<octomap::OcTree> toOcTree(const VoxelGrid& grid, bool local_frame);

/// Writes a .bt atomically (skyplan/config/AtomicFile.h). Throws MapError / OutputError.
void writeBt(const VoxelGrid& grid, const std::string& path, bool local_frame);

/// Writes a .bt in world coordinates when they fit, else in the local frame; returns true when
/// the local frame was used (tools should say so).
bool writeBtAuto(const VoxelGrid& grid, const std::string& path);

/// Converts a tree to a grid (bounds = known leaves; see above). Throws MapError for an empty
/// tree or a grid of more than `max_voxels`.
VoxelGrid gridFromOcTree(const octomap::OcTree& tree, UnknownPolicy unknown,
                         std::size_t max_voxels = VoxelGrid::kMaxVoxels);

/// Reads a .bt (OcTree binary) or .ot (OcTree, ColorOcTree or OcTreeStamped) into a grid.
/// Throws MapError naming the file for a missing, empty or unreadable file, a directory, a bad
/// header, corrupt or truncated data, or a grid of more than `max_voxels`.
VoxelGrid readOctoMap(const std::string& path, UnknownPolicy unknown,
                      std::size_t max_voxels = VoxelGrid::kMaxVoxels);

}  // namespace skyplan
