#pragma once
// The grid search's graph of cell centres (private to the search area): 26 moves, the 3x3x3
// neighbourhood they are tested against, the corner-cutting rule and the moves' safety cost.

#include "search/CostModel.h"
#include "skyplan/map/VoxelGrid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace skyplan {
namespace gridsearch {

/// Bit of the cell c + d in a 3x3x3 neighbourhood of c.
inline int nbBit(int di, int dj, int dk) { return (di + 1) + 3 * (dj + 1) + 9 * (dk + 1); }
constexpr int kCentreBit = 13;

/// One of the 26 moves, with the 3x3x3-neighbourhood bits of the box it spans (Moving AI rule).
struct Move {
  int di, dj, dk;
  int bit;               ///< neighbourhood bit of the destination
  std::int64_t offset;   ///< linear index offset
  double length;         ///< metres
  std::uint32_t box;     ///< neighbourhood bits that must all be non-obstacle
};

/// Obstacle and buffer bits of a cell's 3x3x3 neighbourhood; outside the grid counts as obstacle.
struct CellNeighbourhood {
  std::uint32_t obs = 0, buf = 0;
};

/// Cell centres, 26-connected; a move is legal when the box it spans holds no obstacle cell.
class CellGraph {
 public:
  using Neighbourhood = CellNeighbourhood;
  using MoveType = Move;
  static constexpr bool kLattice = false;

  explicit CellGraph(const VoxelGrid& g) : grid_(g) {
    const std::int64_t nx = g.nx(), nxy = std::int64_t(g.nx()) * g.ny();
    int m = 0;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          nb_offset_[nbBit(di, dj, dk)] = di + dj * nx + dk * nxy;
          if (di == 0 && dj == 0 && dk == 0) continue;
          Move& mv = moves_[m++];
          mv.di = di;
          mv.dj = dj;
          mv.dk = dk;
          mv.bit = nbBit(di, dj, dk);
          mv.offset = di + dj * nx + dk * nxy;
          mv.length = g.resolution() * std::sqrt(double(di * di + dj * dj + dk * dk));
          mv.box = 0;
          for (int a = std::min(0, dk); a <= std::max(0, dk); ++a)
            for (int b = std::min(0, dj); b <= std::max(0, dj); ++b)
              for (int c = std::min(0, di); c <= std::max(0, di); ++c)
                mv.box |= std::uint32_t(1) << nbBit(c, b, a);
        }
  }

  /// The 26 moves, in the order dk, dj, di from -1 to 1 (the centre left out).
  const Move* moves() const { return moves_; }

  /// Obstacle and buffer bits of the 3x3x3 neighbourhood of cell c (outside = obstacle).
  void fill(const CellIndex& c, CellNeighbourhood& h) const {
    std::uint32_t obs = 0, buf = 0;
    if (c.i > 0 && c.j > 0 && c.k > 0 && c.i + 1 < grid_.nx() && c.j + 1 < grid_.ny() &&
        c.k + 1 < grid_.nz()) {
      const std::uint8_t* base = grid_.data() + grid_.index(c);
      for (int b = 0; b < 27; ++b) {
        const std::uint8_t v = base[nb_offset_[b]];
        obs |= std::uint32_t(v == std::uint8_t(Voxel::Obstacle)) << b;
        buf |= std::uint32_t(v == std::uint8_t(Voxel::Buffer)) << b;
      }
      h.obs = obs;
      h.buf = buf;
      return;
    }
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int b = nbBit(di, dj, dk);
          const int i = c.i + di, j = c.j + dj, k = c.k + dk;
          if (!grid_.inBounds(i, j, k)) {
            obs |= std::uint32_t(1) << b;
            continue;
          }
          const Voxel v = grid_.at(i, j, k);
          obs |= std::uint32_t(v == Voxel::Obstacle) << b;
          buf |= std::uint32_t(v == Voxel::Buffer) << b;
        }
    h.obs = obs;
    h.buf = buf;
  }

  /// No corner cutting: the box the move spans holds an obstacle cell.
  static bool blocked(const Move& mv, const CellNeighbourhood& h) { return (h.obs & mv.box) != 0; }

  /// Safety cost of the move out of the centre cell, and of the move from that neighbour into it.
  static double safetyOut(const Move& mv, const CellNeighbourhood& h, const CostModel& cost) {
    return cost.ofCellMove(mv.length, (h.buf >> kCentreBit) & 1u, (h.buf >> mv.bit) & 1u);
  }
  static double safetyIn(const Move& mv, const CellNeighbourhood& h, const CostModel& cost) {
    return cost.ofCellMove(mv.length, (h.buf >> mv.bit) & 1u, (h.buf >> kCentreBit) & 1u);
  }

 private:
  const VoxelGrid& grid_;
  Move moves_[26];
  std::int64_t nb_offset_[27];
};

}  // namespace gridsearch
}  // namespace skyplan
