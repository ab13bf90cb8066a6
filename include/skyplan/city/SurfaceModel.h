#pragma once
/// \file SurfaceModel.h
/// A 2.5D surface model of a city model on a regular grid of columns: per column (cell of the
/// xy grid) an upper bound of the highest building surface over it, a lower bound of the lowest
/// building surface over it, and an upper bound of the terrain height over it.
///
/// Conservative by construction: a column is "covered" by a polygon when the polygon (its
/// closed region, holes excluded, boundary included) meets the column's closed square, however
/// thin, small or oddly drawn the polygon is. Walls (vertical polygons) cover the columns their
/// trace crosses. Self-intersecting rings cover every region that either the even-odd or the
/// non-zero winding reading encloses. The height bounds over a covered column come from the
/// polygon's plane at the square's corners (clamped to the polygon's z range and widened by how
/// far its vertices stray from the plane); walls and degenerate polygons give their whole z
/// range. Heights are stored as floats rounded outwards (tops up, bases down). docs/method.md
/// states the invariant and the tests that prove it.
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
  /// Upper bound of the building surfaces over each column (index(i, j)); NaN where no building is.
  std::vector<float> top;
  /// Lower bound of the building surfaces over each column (the base); NaN where no building is.
  std::vector<float> base;
  /// Upper bound of the terrain over each column; NaN where the terrain has no surface there.
  std::vector<float> ground;
  /// Per CityModel::buildings entry: the number of columns it covers (its footprint / r^2,
  /// rounded outwards: every column its outline touches counts).
  std::vector<std::size_t> footprint_cells;
  /// Number of columns covered by at least one building.
  std::size_t covered_columns = 0;

  bool hasBuilding(std::size_t column) const { return !std::isnan(top[column]); }
};

/// Calls visit(column index, zlo, zhi) once for every column whose closed square meets the
/// closed polygon, with bounds of the polygon's height over that square (zlo <= every z of the
/// polygon above the square <= zhi). Polygons with a non-finite vertex visit nothing (the readers
/// refuse them).
void rasterisePolygon(const CityPolygon& polygon, const ColumnGrid& grid,
                      const std::function<void(std::size_t column, double zlo, double zhi)>& visit);

/// Rasterises every building and the terrain of `model` onto `grid`.
SurfaceModel rasteriseCityModel(const CityModel& model, const ColumnGrid& grid);

}  // namespace skyplan
