#pragma once
// Point queries of `skyplan probe` and `skyplan plan --snap`: the class of the cell holding a
// point and the nearest Free cell centre (exact Euclidean distance), on a built safety grid.
#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace skyplan_app {

enum class PointClass { Free, Buffer, Obstacle, Outside };

inline const char* toString(PointClass c) {
  switch (c) {
    case PointClass::Free: return "free";
    case PointClass::Buffer: return "buffer";
    case PointClass::Obstacle: return "obstacle";
    default: return "outside";
  }
}

/// Class of the cell whose half-open span holds p; Outside beyond the grid (or for a non-finite p).
inline PointClass classify(const skyplan::VoxelGrid& g, const Eigen::Vector3d& p) {
  skyplan::CellIndex c;
  if (!p.allFinite() || !g.worldToCell(p, c)) return PointClass::Outside;
  switch (g.at(c)) {
    case skyplan::Voxel::Free: return PointClass::Free;
    case skyplan::Voxel::Buffer: return PointClass::Buffer;
    default: return PointClass::Obstacle;
  }
}

/// True when p lies on the closed box of an obstacle cell although its own cell is not one: on a
/// face, edge or corner shared with an obstacle cell (the search refuses such a start or goal).
inline bool touchesObstacle(const skyplan::VoxelGrid& g, const Eigen::Vector3d& p) {
  skyplan::CellIndex c;
  if (!p.allFinite() || !g.worldToCell(p, c) || g.at(c) == skyplan::Voxel::Obstacle) return false;
  const Eigen::Vector3d f = (p - g.origin()) / g.resolution();
  // Per axis: the own cell, and the lower neighbour when p lies exactly on their shared face.
  const int lo[3] = {f.x() == double(c.i) ? c.i - 1 : c.i, f.y() == double(c.j) ? c.j - 1 : c.j,
                     f.z() == double(c.k) ? c.k - 1 : c.k};
  for (int k = lo[2]; k <= c.k; ++k)
    for (int j = lo[1]; j <= c.j; ++j)
      for (int i = lo[0]; i <= c.i; ++i)
        if (g.inBounds(i, j, k) && g.at(i, j, k) == skyplan::Voxel::Obstacle) return true;
  return false;
}

/// A point from which a plan can start as it is: in a Free cell and not on an obstacle's face.
inline bool isFreePoint(const skyplan::VoxelGrid& g, const Eigen::Vector3d& p) {
  return classify(g, p) == PointClass::Free && !touchesObstacle(g, p);
}

struct NearestFree {
  bool found = false;
  skyplan::CellIndex cell;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< the cell's centre
  double distance = std::numeric_limits<double>::infinity();
};

/// The centre of the Free cell nearest to p by Euclidean distance, among the centres within
/// max_distance metres of p (every centre when max_distance is infinite); ties go to the lowest
/// cell index. Exact: every cell whose centre can lie within the current radius is examined,
/// the radius doubling from one cell until a Free centre is found, max_distance is reached or
/// the radius covers the whole grid. p may lie outside the grid.
inline NearestFree nearestFree(const skyplan::VoxelGrid& g, const Eigen::Vector3d& p,
                               double max_distance = std::numeric_limits<double>::infinity()) {
  NearestFree best;
  if (g.empty() || !p.allFinite() || !(max_distance >= 0.0)) return best;
  const double r = g.resolution();
  const Eigen::Vector3d f = (p - g.origin()) / r;  // p in cells, cell i spans [i, i + 1)
  const int n[3] = {g.nx(), g.ny(), g.nz()};
  // Beyond this radius every centre is inside the search box.
  double far2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max(std::abs(f[a] - 0.5), std::abs(f[a] - (n[a] - 0.5))) * r;
    far2 += d * d;
  }
  const double far = std::sqrt(far2) * (1.0 + 1e-12) + r;
  for (double rho = r;; rho *= 2.0) {
    const double radius = std::min({rho, max_distance, far});
    // Centre of cell i is at i + 0.5 cells: those within `radius` of p have i in [lo, hi].
    int lo[3], hi[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      const double l = std::floor(f[a] - radius / r - 0.5), h = std::ceil(f[a] + radius / r - 0.5);
      if (!(l <= double(n[a] - 1) && h >= 0.0)) {  // the box misses the grid on this axis
        empty = true;
        break;
      }
      lo[a] = int(std::max(0.0, l));
      hi[a] = int(std::min(double(n[a] - 1), h));
    }
    if (!empty) {
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) {
            if (g.at(i, j, k) != skyplan::Voxel::Free) continue;
            const Eigen::Vector3d c = g.cellCenter(i, j, k);
            const double d = (c - p).norm();
            // Strictly closer only: the first of equally near centres (lowest index) stays.
            if (d <= radius && d < best.distance) {
              best.found = true;
              best.cell = {i, j, k};
              best.point = c;
              best.distance = d;
            }
          }
      if (best.found) return best;
    }
    if (radius >= max_distance || radius >= far) return NearestFree{};
  }
}

}  // namespace skyplan_app
