#pragma once
// The grid search's stride-2 lattice (SearchParams::stride = 2; private to the search area): the
// cells whose three indices are even, 26 moves c -> c + 2d, the 5x5x5 neighbourhood they are
// tested against, their corner-cutting rule and safety cost.

#include "search/CellGraph.h"
#include "search/CostModel.h"
#include "skyplan/map/VoxelGrid.h"

#include <algorithm>
#include <cstdint>

namespace skyplan {
namespace gridsearch {

/// 125 bits, one per cell of a 5x5x5 neighbourhood.
struct Bits125 {
  std::uint64_t lo = 0, hi = 0;
  void set(int b) {
    if (b < 64) lo |= std::uint64_t(1) << b;
    else hi |= std::uint64_t(1) << (b - 64);
  }
  bool test(int b) const { return b < 64 ? (lo >> b) & 1u : (hi >> (b - 64)) & 1u; }
  bool any(const Bits125& m) const { return ((lo & m.lo) | (hi & m.hi)) != 0; }
};
/// Bit of the cell c + d in a 5x5x5 neighbourhood of c.
inline int nbBit5(int di, int dj, int dk) { return (di + 2) + 5 * (dj + 2) + 25 * (dk + 2); }
constexpr int kCentreBit5 = 62;

/// One of the 26 moves of the lattice: c -> c + 2d, i.e. the two collinear cell moves
/// c -> c + d -> c + 2d (the segment between the two centres passes through the centre of c + d),
/// so its touch set is the union of theirs and its buffer measure their sum.
struct LatticeMove {
  int di, dj, dk;       ///< cells (-2, 0 or 2)
  int mid_bit, end_bit; ///< 5x5x5 bits of c + d and c + 2d
  double length;        ///< metres
  Bits125 box;          ///< 5x5x5 bits that must all be non-obstacle (both boxes, Moving AI rule)
};

/// Obstacle and buffer bits of a cell's 5x5x5 neighbourhood; outside the grid counts as obstacle.
struct LatticeNeighbourhood {
  Bits125 obs, buf;
};

/// Lattice cells (even indices), 26-connected by pairs of collinear cell moves.
class LatticeGraph {
 public:
  using Neighbourhood = LatticeNeighbourhood;
  using MoveType = LatticeMove;
  static constexpr bool kLattice = true;

  /// The moves are those of `cells` doubled, in its order.
  LatticeGraph(const VoxelGrid& g, const CellGraph& cells) : grid_(g) {
    const std::int64_t nx = g.nx(), nxy = std::int64_t(g.nx()) * g.ny();
    for (int m = 0; m < 26; ++m) {
      const Move& mv = cells.moves()[m];
      LatticeMove& lm = moves_[m];
      lm.di = 2 * mv.di;
      lm.dj = 2 * mv.dj;
      lm.dk = 2 * mv.dk;
      lm.mid_bit = nbBit5(mv.di, mv.dj, mv.dk);
      lm.end_bit = nbBit5(lm.di, lm.dj, lm.dk);
      lm.length = 2.0 * mv.length;
      for (int half = 0; half < 2; ++half) {  // the boxes of c -> c + d and c + d -> c + 2d
        const int oi = half * mv.di, oj = half * mv.dj, ok = half * mv.dk;
        for (int a = std::min(0, mv.dk); a <= std::max(0, mv.dk); ++a)
          for (int b = std::min(0, mv.dj); b <= std::max(0, mv.dj); ++b)
            for (int c = std::min(0, mv.di); c <= std::max(0, mv.di); ++c)
              lm.box.set(nbBit5(oi + c, oj + b, ok + a));
      }
    }
    for (int dk = -2; dk <= 2; ++dk)
      for (int dj = -2; dj <= 2; ++dj)
        for (int di = -2; di <= 2; ++di) nb_offset_[nbBit5(di, dj, dk)] = di + dj * nx + dk * nxy;
  }

  const LatticeMove* moves() const { return moves_; }

  /// Obstacle and buffer bits of the 5x5x5 neighbourhood of cell c (outside = obstacle).
  void fill(const CellIndex& c, LatticeNeighbourhood& h) const {
    Bits125& obs = h.obs;
    Bits125& buf = h.buf;
    obs = buf = Bits125{};
    if (c.i > 1 && c.j > 1 && c.k > 1 && c.i + 2 < grid_.nx() && c.j + 2 < grid_.ny() &&
        c.k + 2 < grid_.nz()) {
      // Branch-free (the branches on the cell classes were a tenth of the lattice search).
      const std::uint8_t* base = grid_.data() + grid_.index(c);
      const std::uint8_t ob = std::uint8_t(Voxel::Obstacle), bu = std::uint8_t(Voxel::Buffer);
      for (int b = 0; b < 64; ++b) {
        const std::uint8_t v = base[nb_offset_[b]];
        obs.lo |= std::uint64_t(v == ob) << b;
        buf.lo |= std::uint64_t(v == bu) << b;
      }
      for (int b = 64; b < 125; ++b) {
        const std::uint8_t v = base[nb_offset_[b]];
        obs.hi |= std::uint64_t(v == ob) << (b - 64);
        buf.hi |= std::uint64_t(v == bu) << (b - 64);
      }
      return;
    }
    for (int dk = -2; dk <= 2; ++dk)
      for (int dj = -2; dj <= 2; ++dj)
        for (int di = -2; di <= 2; ++di) {
          const int b = nbBit5(di, dj, dk);
          const int i = c.i + di, j = c.j + dj, k = c.k + dk;
          if (!grid_.inBounds(i, j, k)) {
            obs.set(b);
            continue;
          }
          const Voxel v = grid_.at(i, j, k);
          if (v == Voxel::Obstacle) obs.set(b);
          else if (v == Voxel::Buffer) buf.set(b);
        }
  }

  static bool blocked(const LatticeMove& mv, const LatticeNeighbourhood& h) {
    return h.obs.any(mv.box);
  }

  /// A quarter of each of the move's two cell moves lies in each of their end cells (PerMetre
  /// only; SearchParams::validate refuses stride 2 with PerNode). The same both ways.
  static double safetyOut(const LatticeMove& mv, const LatticeNeighbourhood& h, const CostModel&) {
    const int n_buf = int(h.buf.test(kCentreBit5)) + 2 * int(h.buf.test(mv.mid_bit)) +
                      int(h.buf.test(mv.end_bit));
    return 0.125 * mv.length * double(n_buf);
  }
  static double safetyIn(const LatticeMove& mv, const LatticeNeighbourhood& h,
                         const CostModel& cost) {
    return safetyOut(mv, h, cost);
  }

  /// Lattice cells within one cell of c along one axis of n cells: c itself when even, else its
  /// two neighbours (inside the grid). Returns how many (1 or 2).
  static int around(int c, int n, int out[2]) {
    if ((c & 1) == 0) {
      out[0] = c;
      return 1;
    }
    int m = 0;
    if (c - 1 >= 0) out[m++] = c - 1;
    if (c + 1 < n) out[m++] = c + 1;
    return m;
  }

 private:
  const VoxelGrid& grid_;
  LatticeMove moves_[26];
  std::int64_t nb_offset_[125];
};

}  // namespace gridsearch
}  // namespace skyplan
