#pragma once
/// \file MovingAiIO.h
/// Moving AI 3D voxel benchmark files (Brewer & Sturtevant, SoCS 2018): `.3dmap` maps and
/// `.3dscen` problem lists. Format (../shared/data/README.md): `.3dmap` line 1 `voxel X Y Z`, then
/// one blocked voxel `x y z` a line (0-based). `.3dscen` line 1 `version 1`, line 2 the map file
/// name, then `sx sy sz gx gy gz optimal_cost ratio` a line.
///
/// Map voxel (x, y, z) is VoxelGrid cell (i, j, k) = (x, y, z), resolution 1 m, origin 0; no
/// buffer is applied here (the benchmark's costs assume none).
///
/// Also the Moving AI 2D grid benchmarks (Sturtevant, TCIAIG 2012; street and game maps): `.map`
/// with header `type octile`, `height H`, `width W`, `map`, then H rows of W characters, and
/// `.map.scen` problem lists (`version 1`, then `bucket map width height sx sy gx gy optimum` a
/// line). A 2D map is a one-layer grid: map cell (x, y) (x the column, y the row counted from
/// the top) is VoxelGrid cell (x, y, 0); nx = W, ny = H, nz = 1, resolution 1 m, origin 0. The
/// search core's 26-connected box rule on one layer is the benchmark's octile rule: 8 moves of
/// cost 1 / sqrt 2, a diagonal only when both orthogonal neighbours are passable.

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

/// Reads a Moving AI 2D `.map` as a one-layer grid (see the file comment). Passable: `.` `G`
/// (ground) and `S` (swamp); blocked: `@` `O` (out of bounds), `T` (trees) and `W` (water, which
/// the format defines as not passable from ground; the octile optima move on ground). Throws MapError naming the file (and line) for a
/// missing, empty or unreadable file, a bad or incomplete header, a size over `max_voxels`, a
/// row of the wrong length, a character outside that set, missing or extra rows.
VoxelGrid readMovingAi2DMap(const std::string& path,
                            std::size_t max_voxels = std::size_t(1) << 32);

struct MovingAiProblem {
  CellIndex start, goal;  ///< map voxels (= grid cells); k = 0 for 2D problems
  double optimal_cost = 0.0;  ///< 3D: 26-connected, costs 1 / sqrt 2 / sqrt 3, no corner cutting;
                              ///< 2D: octile, 1 / sqrt 2, no corner cutting
  double ratio = 0.0;         ///< 3D: optimal cost / 3D octile distance; 2D: 0 (not in the file)
  int bucket = -1;            ///< 2D: the file's bucket column; 3D: -1
  int map_width = 0, map_height = 0;  ///< 2D: the map size the line names; 3D: 0
  int line = 0;               ///< line in the scenario file
};

struct MovingAiScenario {
  std::string map_name;  ///< 3D: line 2 of the file; 2D: the map column (every line names it)
  std::string map_path;  ///< map_name resolved against the scenario file's folder
  std::vector<MovingAiProblem> problems;
};

/// Reads a .3dscen. Throws MapError naming the file and line for any malformed line.
MovingAiScenario readMovingAiScenario(const std::string& path);

/// Reads a 2D `.map.scen` (`version 1` or `version 1.0`, then 9 tab-separated columns a line;
/// columns separated by blanks are accepted too). Throws MapError naming the file and line for a
/// malformed line, or a line naming another map than the first one.
MovingAiScenario readMovingAi2DScenario(const std::string& path);

/// Checks a 2D scenario against its map: each line's width and height equal the map's, and
/// start and goal lie inside it. Throws MapError `scen:LINE: ...` otherwise.
void checkMovingAi2DScenario(const MovingAiScenario& scenario, const VoxelGrid& map,
                             const std::string& scenario_path);

/// True when the file's first non-blank line starts with `type` (a 2D map), false when with
/// `voxel` (a .3dmap); otherwise (also for an unreadable file, which the reader then reports)
/// decides by the name (`.map` but not `.3dmap`: 2D).
bool isMovingAi2DMap(const std::string& path);

/// Resamples a resolution-1 Moving AI grid (origin 0) to `resolution` metres per cell,
/// conservatively: a cell is Obstacle when any Obstacle voxel overlaps it with positive volume,
/// or when it reaches beyond the map's extent (outside the map is blocked). Exact: `resolution`
/// is taken as the fraction p / q nearest to it with q <= 1000 (within 1e-9 relative; MapError
/// otherwise), and the overlaps are computed in integers. Coarser (> 1) and finer (< 1) both
/// work. `keep_layers`: resample x and y only, keeping nz (for one-layer 2D maps, whose layer
/// then is `resolution` thick). `partial` is set when some cells reach beyond the extent.
/// Throws MapError (naming `what`) when the result would exceed max_voxels.
/// `resolution` as the fraction p / q (q <= 1000, the smallest q within 1e-9 relative); false
/// when there is none.
bool resolutionFraction(double resolution, long long& p, long long& q);

VoxelGrid resampleMovingAiGrid(const VoxelGrid& grid, double resolution, bool keep_layers,
                               std::size_t max_voxels, const std::string& what,
                               bool* partial = nullptr);

}  // namespace skyplan
