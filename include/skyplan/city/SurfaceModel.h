#pragma once
/// \file SurfaceModel.h
/// A 2.5D surface model of a city model on a regular grid of columns: per column (cell of the
/// xy grid, sampled at its centre) the highest building surface, the lowest building surface
/// and the terrain height. A column is "covered" by a polygon when the polygon's xy projection
/// contains the column's centre (even-odd rule, holes included); the height there is the
/// polygon's plane evaluated at the centre (clamped to the polygon's own z range), so LOD2 roofs
/// give their sloped height and LOD1 solids their flat top. Vertical surfaces (walls) cover no
/// centre. Cell-centre sampling makes the covered area an unbiased estimate of the footprint:
/// its error is bounded by the cells the footprint's outline cuts.

#include "skyplan/city/CityModel.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace skyplan {

/// Geometry of the column grid: column (i, j) spans [x0 + i r, x0 + (i+1) r) x [y0 + j r, ...).
struct ColumnGrid {
  double x0 = 0.0, y0 = 0.0;
  int nx = 0, ny = 0;
  double resolution = 1.0;
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(i);
  }
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

struct SurfaceModel {
  ColumnGrid grid;
  /// Highest building surface over each column (index(i, j)); NaN where no building is.
  std::vector<float> top;
  /// Lowest building surface over each column (the base); NaN where no building is.
  std::vector<float> base;
  /// Terrain height over each column; NaN where the terrain has no surface (or there is none).
  std::vector<float> ground;
  /// Per CityModel::buildings entry: the number of columns it covers (its footprint / r^2).
  std::vector<std::size_t> footprint_cells;
  /// Number of columns covered by at least one building.
  std::size_t covered_columns = 0;

  bool hasBuilding(std::size_t column) const { return !std::isnan(top[column]); }
};

/// Calls visit(column index, z) for every column whose centre the polygon covers, with the
/// polygon's plane height at that centre. Vertical and degenerate polygons visit nothing.
void rasterisePolygon(const CityPolygon& polygon, const ColumnGrid& grid,
                      const std::function<void(std::size_t column, double z)>& visit);

/// Rasterises every building and the terrain of `model` onto `grid`.
SurfaceModel rasteriseCityModel(const CityModel& model, const ColumnGrid& grid);

}  // namespace skyplan
