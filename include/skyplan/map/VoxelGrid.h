#pragma once
/// \file VoxelGrid.h
/// The dense voxel grid that every skyplan map is: per cell its class (free, buffer, obstacle) in
/// one byte. Geometry follows docs/method.md §1: cell (i, j, k) spans
/// [x0 + i r, x0 + (i+1) r) x [...] x [...], its node is its centre, and everything outside the
/// grid is blocked (but makes no buffer).

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace skyplan {

/// Class of one voxel of the safety map (paper Fig. 2: free 0, buffer 0.5, obstacle 1).
enum class Voxel : std::uint8_t { Free = 0, Buffer = 1, Obstacle = 2 };

/// The paper's safety value m of eq. (4): 0 free, 0.5 buffer, infinite inside an obstacle.
inline double safetyValue(Voxel v) {
  switch (v) {
    case Voxel::Free: return 0.0;
    case Voxel::Buffer: return 0.5;
    default: return std::numeric_limits<double>::infinity();
  }
}

/// Integer cell coordinates. Not necessarily inside the grid.
struct CellIndex {
  int i = 0, j = 0, k = 0;
  friend bool operator==(const CellIndex& a, const CellIndex& b) {
    return a.i == b.i && a.j == b.j && a.k == b.k;
  }
  friend bool operator!=(const CellIndex& a, const CellIndex& b) { return !(a == b); }
};

/// Thrown for a grid that cannot exist (non-positive or absurd size, bad resolution, ...).
class GridError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class VoxelGrid {
 public:
  /// Upper bound on the number of voxels any grid may have (a guard against absurd sizes; the
  /// memory limit of a tool is usually far lower).
  static constexpr std::size_t kMaxVoxels = std::size_t(1) << 34;

  VoxelGrid() = default;
  /// Throws GridError when a size is < 1, the product exceeds kMaxVoxels, the resolution is not a
  /// positive finite number, or the origin is not finite.
  VoxelGrid(int nx, int ny, int nz, double resolution,
            const Eigen::Vector3d& origin = Eigen::Vector3d::Zero(), Voxel fill = Voxel::Free);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  std::size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  double resolution() const { return resolution_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  /// The corner opposite the origin: origin + (nx, ny, nz) * resolution.
  Eigen::Vector3d maxCorner() const;

  bool inBounds(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < nx_ && j < ny_ && k < nz_;
  }
  bool inBounds(const CellIndex& c) const { return inBounds(c.i, c.j, c.k); }
  /// Linear index, x fastest, then y, then z. Precondition: in bounds.
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(ny_) +
            static_cast<std::size_t>(j)) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(i);
  }
  std::size_t index(const CellIndex& c) const { return index(c.i, c.j, c.k); }
  CellIndex cellOf(std::size_t index) const;

  /// The cell whose half-open span contains p (floor); may lie outside the grid.
  CellIndex worldToCell(const Eigen::Vector3d& p) const;
  /// True and the cell when p lies inside the grid's extent [origin, maxCorner).
  bool worldToCell(const Eigen::Vector3d& p, CellIndex& out) const;
  /// True when p lies inside [origin, maxCorner).
  bool contains(const Eigen::Vector3d& p) const;
  /// Centre of cell (i, j, k), the cell's search node.
  Eigen::Vector3d cellCenter(int i, int j, int k) const {  // inline: on the search's hot path
    return origin_ + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * resolution_;
  }
  Eigen::Vector3d cellCenter(const CellIndex& c) const { return cellCenter(c.i, c.j, c.k); }

  /// Class of an in-bounds cell (precondition: inBounds).
  Voxel at(int i, int j, int k) const { return static_cast<Voxel>(cells_[index(i, j, k)]); }
  Voxel at(const CellIndex& c) const { return at(c.i, c.j, c.k); }
  Voxel at(std::size_t idx) const { return static_cast<Voxel>(cells_[idx]); }
  /// Class of any cell: outside the grid is Obstacle (not traversable).
  Voxel atOrBlocked(int i, int j, int k) const {
    return inBounds(i, j, k) ? at(i, j, k) : Voxel::Obstacle;
  }
  /// Class of the cell containing p; outside the grid is Obstacle.
  Voxel atPoint(const Eigen::Vector3d& p) const;
  bool isObstacle(int i, int j, int k) const { return atOrBlocked(i, j, k) == Voxel::Obstacle; }

  void set(int i, int j, int k, Voxel v) { cells_[index(i, j, k)] = static_cast<std::uint8_t>(v); }
  void set(std::size_t idx, Voxel v) { cells_[idx] = static_cast<std::uint8_t>(v); }
  /// Sets every cell of the inclusive cell box [lo, hi] (clipped to the grid) to v.
  void fillBox(const CellIndex& lo, const CellIndex& hi, Voxel v);

  /// Raw storage, one byte per voxel (values of Voxel), in index() order.
  const std::uint8_t* data() const { return cells_.data(); }
  std::uint8_t* data() { return cells_.data(); }

  struct Counts {
    std::size_t free = 0, buffer = 0, obstacle = 0;
  };
  Counts counts() const;
  /// Turns every buffer cell back into free space.
  void clearBuffer();

  friend bool operator==(const VoxelGrid& a, const VoxelGrid& b);
  friend bool operator!=(const VoxelGrid& a, const VoxelGrid& b) { return !(a == b); }

 private:
  int nx_ = 0, ny_ = 0, nz_ = 0;
  double resolution_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::vector<std::uint8_t> cells_;
};

}  // namespace skyplan
