#pragma once
/// \file SafetyBuffer.h
/// The safety buffer of docs/method.md §1 (paper Fig. 2): a non-obstacle cell becomes Buffer when
/// its centre lies within Euclidean distance `width_m` (inclusive) of the solid volume of an
/// obstacle cell. Only obstacle cells make a buffer (not the ground, not the grid's edges). With
/// width = one cell this is exactly the 26-neighbour ring, corners included, roofs capped.
///
/// Method: an exact separable distance transform of the squared centre-to-cube distance in
/// quarter-cell² units (per axis max(|Δ| − ½, 0)², i.e. (2|Δ| − 1)² quarter cells), saturated just
/// above the threshold in uint8 (widths up to ~7.9 cells: 1 extra byte per voxel) or uint16 (up to
/// ~127 cells: 2 bytes; wider: uint32); exact below the cap. Pass 1 (x) is a two-sweep
/// nearest-obstacle scan; passes 2-3 (y, z) are a row-vectorised window scan up to 16.5 cells
/// (2R+1 saturating row minima) and a lower-envelope (Felzenszwalb-Huttenlocher) transform on the
/// half-cell lattice beyond; both linear in the voxel count for a given width. Parallel over
/// slices with std::thread; 1 extra byte per voxel (timings: docs/results.md, "Map model").

#include "skyplan/map/VoxelGrid.h"

namespace skyplan {

/// Recomputes the buffer: clears existing Buffer cells, then marks every non-obstacle cell within
/// `width_m` metres of an obstacle cube. width 0: no buffer. Throws GridError for a negative or
/// non-finite width, or one wider than 4096 cells.
/// `threads` = 0 uses std::thread::hardware_concurrency() (at most 8).
void applySafetyBuffer(VoxelGrid& grid, double width_m, unsigned threads = 0);

/// The threshold used by applySafetyBuffer: the largest squared distance, in quarter-cell² units,
/// that still counts as buffer (floor((2 width / r)²) with a 1e-9 relative tolerance).
long long safetyBufferThreshold(double width_m, double resolution);

}  // namespace skyplan
