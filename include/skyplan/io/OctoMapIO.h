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
/// Import (loadOctoMap) reads the file's node stream directly, in two walks over the bytes and
/// without building an octomap::OcTree or any grid finer than the one asked for: walk 1 validates
/// the stream (OctoMap itself does not survive corrupt or truncated input: a bad file is a
/// MapError naming it) and finds the key bounding box of the known leaves; walk 2 rasterises.
/// .bt (OcTree binary) and .ot (OcTree, ColorOcTree, OcTreeStamped) go the same way. A leaf is
/// occupied by OctoMap's own rules (binary codes; .ot log-odds >= 0, the default threshold).
/// The .bt walks read one 16-bit record per inner node with bit masks; walk 1 only counts the
/// nodes of subtrees inside the box found so far, walk 2 settles a subtree that lies inside one
/// grid cell at once (skipped when that cell is already an obstacle, else scanned for an occupied
/// leaf or an unknown child).
///
/// Grid: origin = the known bounding box's minimum corner (on the file's key lattice); at the
/// file's resolution r (the default: `resolution` 0 here, no `map.resolution` in a config) the
/// grid is exactly the bounding box's voxels, a voxel Obstacle when its leaf is occupied, Free
/// when free, unknown following UnknownPolicy. At another resolution R the grid has
/// ceil(extent / R) cells per axis and is resampled conservatively: a cell is Obstacle when an
/// occupied leaf overlaps it with positive volume, or (unknown = Obstacle) when any part of it is
/// not covered by known leaves (an absent octree child, or beyond the bounding box); otherwise
/// Free, i.e. Free only when every file voxel it overlaps is known free (unknown = Free: Free
/// unless an occupied leaf overlaps it). Overlap means the open boxes intersect: two lattices
/// that only share a face do not overlap, so an obstacle is not dilated by a cell whenever its
/// boundary falls on a coarse cell boundary (closed boxes would mark both neighbours). Boxes are
/// mapped to cells exactly, in integers: R / r must be a fraction p / m (m <= 1000, within 1e-9
/// relative: 0.2 / 0.08 = 5/2, 0.3 / 0.05 = 6), else the load is refused; a key box [a, a + s)
/// covers cells floor((a - o) m / p) .. ceil((a + s - o) m / p) - 1. R finer than r uses the same
/// rule: each file voxel becomes (r / R)³ cells when r / R is a whole number (exact upsampling),
/// else every cell it touches. Free leaves are never rasterised: the grid starts Free and only
/// occupied leaves and (unknown = Obstacle) unknown boxes are written.
///
/// Memory: the load holds the file's bytes and the grid at once, and the safety buffer applied
/// next (buffer_m) allocates 0-4 more bytes per voxel (SafetyBuffer.h); with mem_limit_mb the
/// load refuses before allocating when file + voxels x (1 + buffer bytes) exceeds it (an upper
/// bound of the peak: the file is released before the buffer is made), and before reading a file
/// larger than the limit.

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

struct OctoMapLoadOptions {
  UnknownPolicy unknown = UnknownPolicy::Obstacle;
  double resolution = 0.0;    ///< metres per cell; 0: the file's own
  double mem_limit_mb = 0.0;  ///< bound on the load's peak memory (see above); 0: none
  double buffer_m = 0.0;      ///< the safety buffer the caller applies next (counts toward the bound)
  std::size_t max_voxels = VoxelGrid::kMaxVoxels;
};

struct OctoMapScan {
  VoxelGrid grid;
  std::string tree_type;         ///< OcTree, ColorOcTree or OcTreeStamped
  double file_resolution = 0.0;  ///< the file's own resolution (its header's `res`)
  double resolution = 0.0;       ///< the grid's: the file's own unless another was asked for
  std::size_t nodes = 0;        ///< the file's node count
  double needed_bytes = 0.0;     ///< the estimate checked against mem_limit_mb
};

/// Reads a .bt (OcTree binary) or .ot (OcTree, ColorOcTree or OcTreeStamped) into a grid at the
/// requested resolution. Throws MapError naming the file for a missing, empty or unreadable file,
/// a directory, a bad header, corrupt or truncated data, a resolution that is no simple fraction
/// of the file's, a grid of more than `max_voxels`, or a load over `mem_limit_mb` (with the MB it
/// would need).
OctoMapScan loadOctoMap(const std::string& path, const OctoMapLoadOptions& options);

/// loadOctoMap at the file's own resolution, without a memory bound.
VoxelGrid readOctoMap(const std::string& path, UnknownPolicy unknown,
                      std::size_t max_voxels = VoxelGrid::kMaxVoxels);

/// "PATH (OctoMap OcTree, file resolution 0.2 m; resampled conservatively to 0.4 m)" or
/// "...; loaded at its own resolution)".
std::string describeOctoMapScan(const std::string& path, const OctoMapScan& scan);

}  // namespace skyplan
