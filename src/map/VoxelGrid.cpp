#include "skyplan/map/VoxelGrid.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace skyplan {

VoxelGrid::VoxelGrid(int nx, int ny, int nz, double resolution, const Eigen::Vector3d& origin,
                     Voxel fill) {
  if (nx < 1 || ny < 1 || nz < 1) {
    throw GridError("grid size must be at least 1 x 1 x 1 cells, got " + std::to_string(nx) +
                    " x " + std::to_string(ny) + " x " + std::to_string(nz));
  }
  const double count = double(nx) * double(ny) * double(nz);
  if (count > double(kMaxVoxels)) {
    throw GridError("grid of " + std::to_string(nx) + " x " + std::to_string(ny) + " x " +
                    std::to_string(nz) + " cells is too large (more than 2^34 voxels)");
  }
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw GridError("grid resolution must be a positive finite number of metres, got " +
                    std::to_string(resolution));
  }
  if (!origin.allFinite()) throw GridError("grid origin must be finite");
  nx_ = nx;
  ny_ = ny;
  nz_ = nz;
  resolution_ = resolution;
  origin_ = origin;
  cells_.assign(static_cast<std::size_t>(count), static_cast<std::uint8_t>(fill));
}

Eigen::Vector3d VoxelGrid::maxCorner() const {
  return origin_ + Eigen::Vector3d(nx_, ny_, nz_) * resolution_;
}

CellIndex VoxelGrid::cellOf(std::size_t idx) const {
  CellIndex c;
  c.i = static_cast<int>(idx % static_cast<std::size_t>(nx_));
  idx /= static_cast<std::size_t>(nx_);
  c.j = static_cast<int>(idx % static_cast<std::size_t>(ny_));
  c.k = static_cast<int>(idx / static_cast<std::size_t>(ny_));
  return c;
}

CellIndex VoxelGrid::worldToCell(const Eigen::Vector3d& p) const {
  auto axis = [&](double v, double o) {
    const double f = std::floor((v - o) / resolution_);
    // Clamp far-away (or non-finite) points to a value that is outside every grid but fits int.
    if (!(f > -1e9)) return -1000000000;
    if (!(f < 1e9)) return 1000000000;
    return static_cast<int>(f);
  };
  return {axis(p.x(), origin_.x()), axis(p.y(), origin_.y()), axis(p.z(), origin_.z())};
}

bool VoxelGrid::worldToCell(const Eigen::Vector3d& p, CellIndex& out) const {
  if (!contains(p)) return false;
  out = worldToCell(p);
  // Guard against rounding at the upper faces.
  out.i = std::min(out.i, nx_ - 1);
  out.j = std::min(out.j, ny_ - 1);
  out.k = std::min(out.k, nz_ - 1);
  return true;
}

bool VoxelGrid::contains(const Eigen::Vector3d& p) const {
  if (!p.allFinite() || cells_.empty()) return false;
  const Eigen::Vector3d hi = maxCorner();
  return p.x() >= origin_.x() && p.y() >= origin_.y() && p.z() >= origin_.z() && p.x() < hi.x() &&
         p.y() < hi.y() && p.z() < hi.z();
}

Voxel VoxelGrid::atPoint(const Eigen::Vector3d& p) const {
  CellIndex c;
  if (!worldToCell(p, c)) return Voxel::Obstacle;
  return at(c);
}

void VoxelGrid::fillBox(const CellIndex& lo, const CellIndex& hi, Voxel v) {
  const int i0 = std::max(lo.i, 0), i1 = std::min(hi.i, nx_ - 1);
  const int j0 = std::max(lo.j, 0), j1 = std::min(hi.j, ny_ - 1);
  const int k0 = std::max(lo.k, 0), k1 = std::min(hi.k, nz_ - 1);
  if (i0 > i1 || j0 > j1 || k0 > k1) return;
  const auto byte = static_cast<std::uint8_t>(v);
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j) {
      std::uint8_t* row = cells_.data() + index(i0, j, k);
      std::fill(row, row + (i1 - i0 + 1), byte);
    }
}

VoxelGrid::Counts VoxelGrid::counts() const {
  std::size_t n[3] = {0, 0, 0};
  for (std::uint8_t c : cells_) ++n[c < 3 ? c : 2];
  return {n[0], n[1], n[2]};
}

void VoxelGrid::clearBuffer() {
  for (auto& c : cells_)
    if (c == static_cast<std::uint8_t>(Voxel::Buffer)) c = static_cast<std::uint8_t>(Voxel::Free);
}

bool operator==(const VoxelGrid& a, const VoxelGrid& b) {
  return a.nx_ == b.nx_ && a.ny_ == b.ny_ && a.nz_ == b.nz_ && a.resolution_ == b.resolution_ &&
         a.origin_ == b.origin_ && a.cells_ == b.cells_;
}

}  // namespace skyplan
