#include "skyplan/map/BoxDecomposition.h"

#include <algorithm>
#include <cmath>

namespace skyplan {

namespace {

constexpr auto kObstacle = static_cast<std::uint8_t>(Voxel::Obstacle);

ObstacleBox cellBox(const VoxelGrid& g, int i0, int j0, int k0, int i1, int j1, int k1) {
  const Eigen::Vector3d lo = g.origin() + Eigen::Vector3d(i0, j0, k0) * g.resolution();
  const Eigen::Vector3d hi = g.origin() + Eigen::Vector3d(i1, j1, k1) * g.resolution();
  return {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()};
}

}  // namespace

std::vector<ObstacleBox> obstacleBoxes(const VoxelGrid& g) {
  std::vector<ObstacleBox> out;
  if (g.empty()) return out;
  std::vector<std::uint8_t> done(g.size(), 0);
  const std::uint8_t* c = g.data();
  auto free = [&](int i, int j, int k) {
    const std::size_t idx = g.index(i, j, k);
    return c[idx] == kObstacle && !done[idx];
  };
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        if (!free(i, j, k)) continue;
        int i1 = i + 1;
        while (i1 < g.nx() && free(i1, j, k)) ++i1;
        int j1 = j + 1;
        for (; j1 < g.ny(); ++j1) {
          bool ok = true;
          for (int x = i; x < i1 && ok; ++x) ok = free(x, j1, k);
          if (!ok) break;
        }
        int k1 = k + 1;
        for (; k1 < g.nz(); ++k1) {
          bool ok = true;
          for (int y = j; y < j1 && ok; ++y)
            for (int x = i; x < i1 && ok; ++x) ok = free(x, y, k1);
          if (!ok) break;
        }
        for (int z = k; z < k1; ++z)
          for (int y = j; y < j1; ++y)
            std::fill_n(done.data() + g.index(i, y, z), i1 - i, 1);
        out.push_back(cellBox(g, i, j, k, i1, j1, k1));
      }
  return out;
}

std::vector<ObstacleBox> obstacleBoxes(const UrbanMap& map) {
  const VoxelGrid& g = map.grid;
  if (map.buildings.empty() || g.empty()) return obstacleBoxes(g);
  const double r = g.resolution();
  std::vector<std::uint8_t> paint(g.size(), 0);
  std::vector<ObstacleBox> out;
  auto cell = [&](double v, int a) {
    return static_cast<int>(std::lround((v - g.origin()[a]) / r));
  };
  for (const auto& b : map.buildings) {
    const int i0 = std::max(0, cell(b.x0, 0)), i1 = std::min(g.nx(), cell(b.x1, 0));
    const int j0 = std::max(0, cell(b.y0, 1)), j1 = std::min(g.ny(), cell(b.y1, 1));
    const int k0 = std::max(0, cell(b.base, 2)), k1 = std::min(g.nz(), cell(b.top, 2));
    if (i0 >= i1 || j0 >= j1 || k0 >= k1) continue;
    for (int k = k0; k < k1; ++k)
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i) {
          const std::size_t idx = g.index(i, j, k);
          if (paint[idx] || g.data()[idx] != kObstacle) return obstacleBoxes(g);  // overlap or not obstacle
          paint[idx] = 1;
        }
    out.push_back(cellBox(g, i0, j0, k0, i1, j1, k1));
  }
  for (std::size_t idx = 0; idx < g.size(); ++idx)
    if (g.data()[idx] == kObstacle && !paint[idx]) return obstacleBoxes(g);  // obstacles beyond buildings
  return out;
}

}  // namespace skyplan
