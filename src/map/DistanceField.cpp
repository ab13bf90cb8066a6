#include "skyplan/map/DistanceField.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace skyplan {

DistanceField::DistanceField(const VoxelGrid& grid) {
  resolution_ = grid.resolution();
  origin_ = grid.origin();
  if (grid.empty()) return;
  n_.push_back({grid.nx(), grid.ny(), grid.nz()});
  occ_.emplace_back(grid.size());
  const std::uint8_t* c = grid.data();
  auto& l0 = occ_.back();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    l0[i] = c[i] == static_cast<std::uint8_t>(Voxel::Obstacle) ? 1 : 0;
    has_obstacles_ = has_obstacles_ || l0[i];
  }
  while (n_.back()[0] > 1 || n_.back()[1] > 1 || n_.back()[2] > 1) {
    const auto lo = n_.back();
    const std::array<int, 3> hi = {(lo[0] + 1) / 2, (lo[1] + 1) / 2, (lo[2] + 1) / 2};
    const int L = int(n_.size()) - 1;
    n_.push_back(hi);
    std::vector<std::uint8_t> up(std::size_t(hi[0]) * std::size_t(hi[1]) * std::size_t(hi[2]), 0);
    const auto& down = occ_.back();
    for (int k = 0; k < lo[2]; ++k)
      for (int j = 0; j < lo[1]; ++j) {
        const std::uint8_t* row = down.data() + index(L, 0, j, k);
        std::uint8_t* out = up.data() + index(L + 1, 0, j / 2, k / 2);
        for (int i = 0; i < lo[0]; ++i) out[i / 2] |= row[i];
      }
    occ_.push_back(std::move(up));
  }
}

double DistanceField::distance(const Eigen::Vector3d& p) const {
  CellIndex c;
  return distance(p, c);
}

double DistanceField::distance(const Eigen::Vector3d& p, CellIndex& nearest) const {
  if (!has_obstacles_ || !p.allFinite()) return std::numeric_limits<double>::infinity();
  // Query point in cell units relative to the origin.
  const Eigen::Vector3d q = (p - origin_) / resolution_;
  const int N[3] = {n_[0][0], n_[0][1], n_[0][2]};
  struct Entry {
    double d2;
    int level, i, j, k;
    bool operator>(const Entry& o) const { return d2 > o.d2; }
  };
  auto boxDist2 = [&](int level, int i, int j, int k) {
    const int s = 1 << level;
    const int b[3] = {i * s, j * s, k * s};
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = b[a], hi = std::min(b[a] + s, N[a]);
      const double d = q[a] < lo ? lo - q[a] : (q[a] > hi ? q[a] - hi : 0.0);
      d2 += d * d;
    }
    return d2;
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int top = int(n_.size()) - 1;
  open.push({boxDist2(top, 0, 0, 0), top, 0, 0, 0});
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    if (e.level == 0) {
      nearest = {e.i, e.j, e.k};
      return std::sqrt(e.d2) * resolution_;
    }
    const int L = e.level - 1;
    const auto& n = n_[std::size_t(L)];
    const auto& occ = occ_[std::size_t(L)];
    for (int dk = 0; dk < 2; ++dk) {
      const int k = 2 * e.k + dk;
      if (k >= n[2]) break;
      for (int dj = 0; dj < 2; ++dj) {
        const int j = 2 * e.j + dj;
        if (j >= n[1]) break;
        for (int di = 0; di < 2; ++di) {
          const int i = 2 * e.i + di;
          if (i >= n[0]) break;
          if (occ[index(L, i, j, k)]) open.push({boxDist2(L, i, j, k), L, i, j, k});
        }
      }
    }
  }
  return std::numeric_limits<double>::infinity();  // not reached: has_obstacles_ is true
}

}  // namespace skyplan
