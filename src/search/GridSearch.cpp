#include "skyplan/search/GridSearch.h"

#include "search/SegmentWalk.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/search/PathRefinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace skyplan {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Parent sentinels: the query's exact start point is a virtual node (Theta* may jump from it).
constexpr std::uint64_t kNoParent = ~std::uint64_t(0);
constexpr std::uint64_t kStartPoint = ~std::uint64_t(0) - 1;
/// The query's exact goal point as a heap entry of the stride-2 lattice search (SearchParams::stride).
constexpr std::uint64_t kGoalPoint = ~std::uint64_t(0) - 2;

/// Polling period of the termination check, in expansions.
constexpr std::size_t kPollEvery = 256;

enum : std::uint8_t {
  kUnseen = 0,
  kOpen = 1,
  kClosed = 2,
  kStateMask = 3,
  kUnchecked = 4,  ///< Lazy Theta*: the parent's line of sight is assumed, not yet checked
};

/// Per-query costs of one cell for the improved A* (24 bytes): Theta*'s parent may be any node;
/// the state lives in NodeStore's tag array.
struct Node {
  double g;              ///< G(n): path length from the start point
  double s;              ///< S(n): accumulated safety cost
  std::uint64_t parent;  ///< node key, kStartPoint or kNoParent
  static Node unseen() { return Node{kInf, 0.0, kNoParent}; }
};

/// Per-query costs of one cell for the traditional A* (16 bytes): its parent is always a grid
/// neighbour or the start point, kept as a move index in the node's tag word (see NodeStore).
struct GridNode {
  double g;  ///< G(n)
  double s;  ///< S(n)
  static GridNode unseen() { return GridNode{kInf, 0.0}; }
};

/// Paged node storage: pages of 8 x 8 x 8 cells (so a node's 26 neighbours are mostly in its own
/// page), allocated on first touch and kept across queries. Each page holds a 4-byte tag per
/// node (2 KB a page, the part the closed-set tests touch) and the nodes' costs (12 KB of Node,
/// 8 KB of GridNode). A tag is the query generation, then the parent move (5 bits, GridNode
/// only), then the state (3 bits). The generation makes every node of an earlier query read as
/// unseen, so a new query clears nothing. A 10^8-cell map costs only the pages its searches
/// touch. Nodes are addressed by a blocked key (see Impl::key), not by the grid's linear index.
template <class Costs>
class NodeStore {
 public:
  static constexpr unsigned kPageBits = 9;
  static constexpr std::uint64_t kPageSize = std::uint64_t(1) << kPageBits;
  static constexpr unsigned kStateBits = 3;
  static constexpr unsigned kLowBits = kStateBits + 5;  ///< state and parent move

  void resize(std::size_t cells) {
    pages_.clear();
    pages_.resize((cells + kPageSize - 1) >> kPageBits);
    gen_ = 0;
  }
  void newQuery() {
    if (++gen_ >= (std::uint32_t(1) << (32 - kLowBits))) {  // wrapped: reset every page once
      for (auto& p : pages_)
        if (p) std::memset(p->tag, 0, sizeof p->tag);
      gen_ = 1;
    }
    gen_tag_ = gen_ << kLowBits;
  }
  /// State of a node in this query (kUnseen when never touched); allocates nothing.
  int state(std::uint64_t key) const {
    const Page* page = pages_[key >> kPageBits].get();
    if (!page) return kUnseen;
    const std::uint32_t t = page->tag[key & (kPageSize - 1)];
    return (t & ~kLowMask) == gen_tag_ ? int(t & kStateMaskTag) : int(kUnseen);
  }
  /// Sets the state of a node touched in this query (its parent move stays).
  void setState(std::uint64_t key, int st) {
    std::uint32_t& t = pages_[key >> kPageBits]->tag[key & (kPageSize - 1)];
    t = (t & ~kStateMaskTag) | std::uint32_t(st);
  }
  /// The node's costs, initialised (unseen, G = infinity) when first touched in this query.
  Costs& get(std::uint64_t key) {
    Page& page = pageOf(key);
    const std::size_t i = key & (kPageSize - 1);
    if ((page.tag[i] & ~kLowMask) != gen_tag_) {
      page.tag[i] = gen_tag_ | kUnseen;
      page.node[i] = Costs::unseen();
    }
    return page.node[i];
  }
  /// The node when touched in this query, else nullptr (allocates nothing).
  const Costs* peek(std::uint64_t key) const {
    const Page* page = pages_[key >> kPageBits].get();
    if (!page) return nullptr;
    const std::size_t i = key & (kPageSize - 1);
    return (page->tag[i] & ~kLowMask) == gen_tag_ ? &page->node[i] : nullptr;
  }

  // ---- GridNode only ----
  /// Opens a node with its costs and parent move (kStartMove for the start point's cell).
  void open(std::uint64_t key, double g, double s, unsigned move) {
    Page& page = pageOf(key);
    const std::size_t i = key & (kPageSize - 1);
    page.node[i] = Costs{g, s};
    page.tag[i] = gen_tag_ | std::uint32_t(move) << kStateBits | kOpen;
  }
  /// The traditional A*'s relaxation: offers the path (g, s) that ends with `move`; when the
  /// node is not closed and the path is cheaper by G + gamma S than its own (an unseen node's
  /// is infinite), opens the node with it and returns true. An unseen node is written once, not
  /// initialised first.
  bool offer(std::uint64_t key, double g, double s, double gamma, unsigned move) {
    Page& page = pageOf(key);
    const std::size_t i = key & (kPageSize - 1);
    const std::uint32_t t = page.tag[i];
    if ((t & ~kLowMask) == gen_tag_) {
      if ((t & kStateMask) == kClosed) return false;
      const Costs& m = page.node[i];
      if (!(g + gamma * s < m.g + gamma * m.s)) return false;
    }
    page.node[i] = Costs{g, s};
    page.tag[i] = gen_tag_ | std::uint32_t(move) << kStateBits | kOpen;
    return true;
  }
  /// Parent move of a node touched in this query.
  unsigned parentMove(std::uint64_t key) const {
    return (pages_[key >> kPageBits]->tag[key & (kPageSize - 1)] & kLowMask) >> kStateBits;
  }

 private:
  static constexpr std::uint32_t kStateMaskTag = (1u << kStateBits) - 1;
  static constexpr std::uint32_t kLowMask = (1u << kLowBits) - 1;
  struct Page {
    std::uint32_t tag[kPageSize] = {};
    Costs node[kPageSize];
  };
  Page& pageOf(std::uint64_t key) {
    auto& page = pages_[key >> kPageBits];
    if (!page) page.reset(new Page());
    return *page;
  }
  std::vector<std::unique_ptr<Page>> pages_;
  std::uint32_t gen_ = 0, gen_tag_ = 0;
};

/// Parent move of the start point's cell in a NodeStore<GridNode> (moves are 0 .. 25).
constexpr unsigned kStartMove = 26;

struct HeapEntry {
  double f;
  double g;  ///< tie-break: deeper nodes first
  std::uint64_t idx;
};

/// 4-ary min-heap with lazy deletion (stale entries are skipped when popped): half the depth of a
/// binary heap, and the four children of a node share a cache line pair.
class OpenList {
 public:
  void clear() { h_.clear(); }
  bool empty() const { return h_.empty(); }
  std::size_t size() const { return h_.size(); }
  void push(const HeapEntry& e) {
    h_.push_back(e);
    std::size_t i = h_.size() - 1;
    while (i > 0) {
      const std::size_t p = (i - 1) >> 2;
      if (!before(e, h_[p])) break;
      h_[i] = h_[p];
      i = p;
    }
    h_[i] = e;
  }
  HeapEntry pop() {
    const HeapEntry top = h_.front();
    const HeapEntry last = h_.back();
    h_.pop_back();
    const std::size_t n = h_.size();
    if (n > 0) {
      std::size_t i = 0;
      for (;;) {
        const std::size_t c0 = 4 * i + 1;
        if (c0 >= n) break;
        std::size_t best = c0;
        const std::size_t c_end = std::min(c0 + 4, n);
        for (std::size_t c = c0 + 1; c < c_end; ++c)
          if (before(h_[c], h_[best])) best = c;
        if (!before(h_[best], last)) break;
        h_[i] = h_[best];
        i = best;
      }
      h_[i] = last;
    }
    return top;
  }

 private:
  static bool before(const HeapEntry& a, const HeapEntry& b) {
    return a.f < b.f || (a.f == b.f && a.g > b.g);
  }
  std::vector<HeapEntry> h_;
};

/// Open list for a priority that pops in (almost) non-decreasing order, as the traditional A*'s
/// G + gamma S + H does with a consistent heuristic. Entries go into buckets of a fixed width of
/// the priority: a window of kWindow buckets from the current one, later buckets wait in an
/// overflow list until the window is used up. Only the current bucket is a heap (OpenList), so a
/// push into a later bucket is an append and the heap holds a few hundred entries instead of the
/// whole frontier. The bucket index is a non-decreasing function of F, so the pops come in
/// exactly OpenList's order (lower F, then deeper G) whatever the priorities: an entry at or
/// below the current bucket (a rounding dip, or a heuristic that is not consistent) goes
/// straight into the heap. Only entries equal in both F and G may leave in another order.
class BucketQueue {
 public:
  static constexpr std::size_t kWindow = 4096;

  /// Empties the queue; buckets of `width` start at priority `base`.
  void reset(double base, double width) {
    heap_.clear();
    for (std::size_t b = cur_; b < used_; ++b) window_[b].clear();
    overflow_.clear();
    if (window_.size() < kWindow) window_.resize(kWindow);
    base_ = base;
    inv_width_ = 1.0 / width;
    first_ = cur_ = used_ = 0;
    size_ = 0;
  }
  bool empty() const { return size_ == 0; }
  void push(const HeapEntry& e) {
    ++size_;
    const std::size_t b = bucketOf(e.f);
    if (b <= first_ + cur_) {
      heap_.push(e);
    } else if (b < first_ + kWindow) {
      window_[b - first_].push_back(e);
      used_ = std::max(used_, b - first_ + 1);
    } else {
      overflow_.push_back(e);
    }
  }
  /// Precondition: !empty().
  HeapEntry pop() {
    if (heap_.empty()) advance();
    --size_;
    return heap_.pop();
  }

 private:
  /// Bucket of a priority: floor((f - base) / width), clamped to [0, kMaxBucket] (monotone).
  std::size_t bucketOf(double f) const {
    const double x = (f - base_) * inv_width_;
    if (!(x > 0.0)) return 0;
    return x < kMaxBucket ? std::size_t(x) : std::size_t(kMaxBucket);
  }
  /// Moves the next non-empty bucket into the heap (the heap is empty, the queue is not).
  void advance() {
    while (++cur_ < used_) {
      std::vector<HeapEntry>& bucket = window_[cur_];
      if (bucket.empty()) continue;
      for (const HeapEntry& e : bucket) heap_.push(e);
      bucket.clear();
      return;
    }
    // Window used up: restart it at the lowest overflow bucket (which goes into the heap) and
    // spread the overflow over it.
    std::size_t lowest = std::size_t(kMaxBucket);
    for (const HeapEntry& e : overflow_) lowest = std::min(lowest, bucketOf(e.f));
    first_ = lowest;
    cur_ = used_ = 0;
    std::vector<HeapEntry> rest;
    for (const HeapEntry& e : overflow_) {
      const std::size_t b = bucketOf(e.f) - first_;
      if (b == 0) {
        heap_.push(e);
      } else if (b < kWindow) {
        window_[b].push_back(e);
        used_ = std::max(used_, b + 1);
      } else {
        rest.push_back(e);
      }
    }
    overflow_.swap(rest);
  }

  static constexpr double kMaxBucket = 1e18;
  OpenList heap_;                                  ///< bucket first_ + cur_ (and any below)
  std::vector<std::vector<HeapEntry>> window_;     ///< buckets first_ .. first_ + kWindow - 1
  std::vector<HeapEntry> overflow_;                ///< buckets from first_ + kWindow on
  double base_ = 0.0, inv_width_ = 1.0;
  std::size_t first_ = 0, cur_ = 0, used_ = 0;     ///< used_: window buckets in use (upper bound)
  std::size_t size_ = 0;
};

/// One of the 26 moves, with the 3x3x3-neighbourhood bits of the box it spans (Moving AI rule).
struct Move {
  int di, dj, dk;
  int bit;               ///< neighbourhood bit of the destination
  std::int64_t offset;   ///< linear index offset
  double length;         ///< metres
  std::uint32_t box;     ///< neighbourhood bits that must all be non-obstacle
};

inline int nbBit(int di, int dj, int dk) { return (di + 1) + 3 * (dj + 1) + 9 * (dk + 1); }
constexpr int kCentreBit = 13;

/// 125 bits, one per cell of a 5x5x5 neighbourhood (SearchParams::stride = 2).
struct Bits125 {
  std::uint64_t lo = 0, hi = 0;
  void set(int b) {
    if (b < 64) lo |= std::uint64_t(1) << b;
    else hi |= std::uint64_t(1) << (b - 64);
  }
  bool test(int b) const { return b < 64 ? (lo >> b) & 1u : (hi >> (b - 64)) & 1u; }
  bool any(const Bits125& m) const { return ((lo & m.lo) | (hi & m.hi)) != 0; }
};
inline int nbBit5(int di, int dj, int dk) { return (di + 2) + 5 * (dj + 2) + 25 * (dk + 2); }
constexpr int kCentreBit5 = 62;

/// One of the 26 moves of the stride-2 lattice: c -> c + 2d, i.e. the two collinear cell moves
/// c -> c + d -> c + 2d (the segment between the two centres passes through the centre of c + d),
/// so its touch set is the union of theirs and its buffer measure their sum.
struct LatticeMove {
  int di, dj, dk;       ///< cells (-2, 0 or 2)
  int mid_bit, end_bit; ///< 5x5x5 bits of c + d and c + 2d
  double length;        ///< metres
  Bits125 box;          ///< 5x5x5 bits that must all be non-obstacle (both boxes, Moving AI rule)
};

/// The neighbourhood a search loop tests its moves against: 3x3x3 cells (stride 1) or 5x5x5
/// cells (stride 2); outside the grid counts as obstacle.
struct CellHood {
  std::uint32_t obs = 0, buf = 0;
};
struct LatticeHood {
  Bits125 obs, buf;
};

/// A point in fixed notation, at most 6 decimals, trailing zeros dropped: city coordinates
/// (1e5-1e7 m) print in full, never as 4.4763e+06.
std::string fmtPoint(const Eigen::Vector3d& p) {
  return "(" + formatTrimmed(p.x(), 6) + ", " + formatTrimmed(p.y(), 6) + ", " +
         formatTrimmed(p.z(), 6) + ")";
}
std::string fmtCell(const CellIndex& c) {
  return "(" + std::to_string(c.i) + ", " + std::to_string(c.j) + ", " + std::to_string(c.k) + ")";
}

}  // namespace

struct GridSearch::Impl {
  const VoxelGrid& grid;
  const DistanceField* clearance;
  const SegmentChecker* checker = nullptr;
  NodeStore<Node> nodes;            ///< the improved A*'s nodes
  NodeStore<GridNode> grid_nodes;   ///< the traditional A*'s nodes (pages of their own)
  OpenList open;         ///< the open table of the improved A* (any priority)
  BucketQueue buckets;   ///< the open table of the traditional A*
  Move moves[26];
  std::int64_t nb_offset[27];
  LatticeMove lmoves[26];      ///< the stride-2 lattice's moves, in the order of moves
  std::int64_t nb5_offset[125];

  // Per-query state.
  SearchParams P;
  Eigen::Vector3d start, goal;
  CellIndex goal_cell;
  std::uint64_t goal_idx = 0;
  double D = 0.0, log_alpha0 = 0.0, log_beta0 = 0.0;
  std::size_t expansions = 0, los_checks = 0;
  SearchLimits limits;
  Clock::time_point t0;
  SearchStatus stop_status = SearchStatus::Solved;

  Impl(const VoxelGrid& g, const DistanceField* c) : grid(g), clearance(c) {
    const std::int64_t nx = g.nx(), nxy = std::int64_t(g.nx()) * g.ny();
    int m = 0;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          nb_offset[nbBit(di, dj, dk)] = di + dj * nx + dk * nxy;
          if (di == 0 && dj == 0 && dk == 0) continue;
          Move& mv = moves[m++];
          mv.di = di;
          mv.dj = dj;
          mv.dk = dk;
          mv.bit = nbBit(di, dj, dk);
          mv.offset = di + dj * nx + dk * nxy;
          mv.length = g.resolution() * std::sqrt(double(di * di + dj * dj + dk * dk));
          mv.box = 0;
          for (int a = std::min(0, dk); a <= std::max(0, dk); ++a)
            for (int b = std::min(0, dj); b <= std::max(0, dj); ++b)
              for (int c2 = std::min(0, di); c2 <= std::max(0, di); ++c2)
                mv.box |= std::uint32_t(1) << nbBit(c2, b, a);
        }
    for (int m2 = 0; m2 < 26; ++m2) {
      const Move& mv = moves[m2];
      LatticeMove& lm = lmoves[m2];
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
            for (int c2 = std::min(0, mv.di); c2 <= std::max(0, mv.di); ++c2)
              lm.box.set(nbBit5(oi + c2, oj + b, ok + a));
      }
    }
    for (int dk = -2; dk <= 2; ++dk)
      for (int dj = -2; dj <= 2; ++dj)
        for (int di = -2; di <= 2; ++di) nb5_offset[nbBit5(di, dj, dk)] = di + dj * nx + dk * nxy;
    nbx = (std::uint64_t(g.nx()) + 7) / 8;
    nby = (std::uint64_t(g.ny()) + 7) / 8;
    nbz = (std::uint64_t(g.nz()) + 7) / 8;
    nodes.resize(nbx * nby * nbz * 512);
    grid_nodes.resize(nbx * nby * nbz * 512);
  }
  std::uint64_t nbx = 1, nby = 1, nbz = 1;  ///< 8x8x8 blocks per axis

  /// Node key of a cell: its 8x8x8 block, then its place in the block.
  std::uint64_t key(int i, int j, int k) const {
    const std::uint64_t block =
        (std::uint64_t(k >> 3) * nby + std::uint64_t(j >> 3)) * nbx + std::uint64_t(i >> 3);
    return (block << 9) | std::uint64_t((k & 7) << 6 | (j & 7) << 3 | (i & 7));
  }
  std::uint64_t key(const CellIndex& c) const { return key(c.i, c.j, c.k); }
  /// Cell of a node key.
  CellIndex cellOf(std::uint64_t key) const {
    const std::uint64_t block = key >> 9;
    const int in = int(key & 511);
    std::uint64_t bi, bj, bk;
    if (block <= 0xffffffffu) {  // 32-bit divisions, several times faster than 64-bit ones
      const std::uint32_t b32 = std::uint32_t(block), row = b32 / std::uint32_t(nbx);
      bi = b32 - row * std::uint32_t(nbx);
      bj = row % std::uint32_t(nby);
      bk = row / std::uint32_t(nby);
    } else {
      const std::uint64_t row = block / nbx;
      bi = block - row * nbx;
      bj = row % nby;
      bk = row / nby;
    }
    return {int(bi) * 8 + (in & 7), int(bj) * 8 + ((in >> 3) & 7), int(bk) * 8 + (in >> 6)};
  }

  Eigen::Vector3d position(std::uint64_t idx) const {
    if (idx == kStartPoint) return start;
    return grid.cellCenter(cellOf(idx));
  }

  /// Obstacle and buffer bits of the 3x3x3 neighbourhood of cell c (outside = obstacle).
  void neighbourhood(const CellIndex& c, std::uint64_t idx, std::uint32_t& obs,
                     std::uint32_t& buf) const {
    obs = buf = 0;
    const std::uint8_t* data = grid.data();
    if (c.i > 0 && c.j > 0 && c.k > 0 && c.i + 1 < grid.nx() && c.j + 1 < grid.ny() &&
        c.k + 1 < grid.nz()) {
      const std::uint8_t* base = data + idx;
      for (int b = 0; b < 27; ++b) {
        const std::uint8_t v = base[nb_offset[b]];
        obs |= std::uint32_t(v == std::uint8_t(Voxel::Obstacle)) << b;
        buf |= std::uint32_t(v == std::uint8_t(Voxel::Buffer)) << b;
      }
      return;
    }
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int b = nbBit(di, dj, dk);
          const int i = c.i + di, j = c.j + dj, k = c.k + dk;
          if (!grid.inBounds(i, j, k)) {
            obs |= std::uint32_t(1) << b;
            continue;
          }
          const Voxel v = grid.at(i, j, k);
          obs |= std::uint32_t(v == Voxel::Obstacle) << b;
          buf |= std::uint32_t(v == Voxel::Buffer) << b;
        }
  }

  /// Obstacle and buffer bits of the 5x5x5 neighbourhood of cell c (outside = obstacle).
  void neighbourhood5(const CellIndex& c, Bits125& obs, Bits125& buf) const {
    obs = buf = Bits125{};
    if (c.i > 1 && c.j > 1 && c.k > 1 && c.i + 2 < grid.nx() && c.j + 2 < grid.ny() &&
        c.k + 2 < grid.nz()) {
      // Branch-free (the branches on the cell classes were a tenth of the lattice search).
      const std::uint8_t* base = grid.data() + grid.index(c);
      const std::uint8_t ob = std::uint8_t(Voxel::Obstacle), bu = std::uint8_t(Voxel::Buffer);
      for (int b = 0; b < 64; ++b) {
        const std::uint8_t v = base[nb5_offset[b]];
        obs.lo |= std::uint64_t(v == ob) << b;
        buf.lo |= std::uint64_t(v == bu) << b;
      }
      for (int b = 64; b < 125; ++b) {
        const std::uint8_t v = base[nb5_offset[b]];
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
          if (!grid.inBounds(i, j, k)) {
            obs.set(b);
            continue;
          }
          const Voxel v = grid.at(i, j, k);
          if (v == Voxel::Obstacle) obs.set(b);
          else if (v == Voxel::Buffer) buf.set(b);
        }
  }
  // The two search graphs behind searchImproved(): the cells (stride 1) and the lattice of cells
  // with even indices (stride 2), each with its moves, their corner-cutting test and safety cost.
  void fill(const CellIndex& c, CellHood& h) const { neighbourhood(c, grid.index(c), h.obs, h.buf); }
  void fill(const CellIndex& c, LatticeHood& h) const { neighbourhood5(c, h.obs, h.buf); }
  const Move* movesOf(const CellHood&) const { return moves; }
  const LatticeMove* movesOf(const LatticeHood&) const { return lmoves; }
  static bool blocked(const Move& mv, const CellHood& h) { return (h.obs & mv.box) != 0; }
  static bool blocked(const LatticeMove& mv, const LatticeHood& h) { return h.obs.any(mv.box); }
  /// Safety cost of the move out of the centre cell, and of the move from that neighbour into it.
  double safetyOut(const Move& mv, const CellHood& h) const { return moveSafety(mv, h.buf); }
  double safetyIn(const Move& mv, const CellHood& h) const { return moveSafetyInto(mv, h.buf); }
  /// A lattice move: a quarter of each of its two cell moves lies in each of their end cells
  /// (PerMetre only; SearchParams::validate refuses stride 2 with PerNode). The same both ways.
  double safetyOut(const LatticeMove& mv, const LatticeHood& h) const {
    const int n_buf = int(h.buf.test(kCentreBit5)) + 2 * int(h.buf.test(mv.mid_bit)) +
                      int(h.buf.test(mv.end_bit));
    return 0.125 * mv.length * double(n_buf);
  }
  double safetyIn(const LatticeMove& mv, const LatticeHood& h) const { return safetyOut(mv, h); }

  /// H(n), computed for every push.
  double heuristic(const CellIndex& c) const {
    if (P.heuristic == HeuristicType::Octile) {
      // The three distances sorted by min / max (no data-dependent jumps); exact, as they are
      // small integers.
      const double a = std::abs(double(c.i - goal_cell.i)), b = std::abs(double(c.j - goal_cell.j)),
                   d = std::abs(double(c.k - goal_cell.k));
      const double lo = std::min(std::min(a, b), d), hi = std::max(std::max(a, b), d);
      const double mid = std::max(std::min(a, b), std::min(std::max(a, b), d));
      static const double s2 = std::sqrt(2.0), s3 = std::sqrt(3.0);
      return grid.resolution() * (s3 * lo + s2 * (mid - lo) + (hi - mid));
    }
    // |cellCenter(c) - goal| from the per-axis tables, summed in Eigen's norm() order: the same
    // value bit for bit.
    return std::sqrt((h_sq[0][c.i] + h_sq[1][c.j]) + h_sq[2][c.k]);
  }
  /// Squared per-axis distances (cell centre - goal) of the Euclidean heuristic, per query.
  std::vector<double> h_sq[3];
  void heuristicTables() {
    const int n[3] = {grid.nx(), grid.ny(), grid.nz()};
    for (int a = 0; a < 3; ++a) {
      h_sq[a].resize(std::size_t(n[a]));
      for (int i = 0; i < n[a]; ++i) {
        // VoxelGrid::cellCenter's expression, one axis at a time.
        const double d = (grid.origin()[a] + (double(i) + 0.5) * grid.resolution()) - goal[a];
        h_sq[a][std::size_t(i)] = d * d;
      }
    }
  }

  /// F(n) = alpha(n) G + beta(n) H + gamma S (eqs. 2, 3, 5); alpha = beta = 1 without adaptive
  /// weights (the traditional A*'s G + gamma S + H).
  double priority(double g, double s, double h) const {
    if (!P.adaptive_weights) return g + P.gamma * s + h;
    const double ratio = D > 0.0 ? std::clamp(h / D, 0.0, 1.0) : 0.0;
    // alpha0^x lies in [1, alpha0] and beta0^x in [1, beta0] for x in [0, 1]: a cap at or below 1
    // (a floor at or above beta0) fixes the weight without the exp.
    const double alpha =
        P.alpha_max <= 1.0 ? P.alpha_max : std::min(std::exp(log_alpha0 * (1.0 - ratio)), P.alpha_max);
    const double beta =
        P.beta_min >= P.beta0 ? P.beta_min : std::max(std::exp(log_beta0 * ratio), P.beta_min);
    return alpha * g + beta * h + P.gamma * s;
  }

  /// Safety cost of a walked segment under the chosen reading of eq. (4).
  double safetyOf(const detail::WalkResult& w) const {
    if (P.safety_mode == SafetyCostMode::PerNode) return 0.5 * D * double(w.buffer_entries);
    return 0.5 * w.buffer_length;
  }

  /// One line-of-sight check: true with the segment's length and safety cost when p sees q.
  bool segment(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double& dg, double& ds) {
    ++los_checks;
    detail::WalkResult w;
    if (!detail::walkMotion(grid, checker, p, q, w)) return false;
    dg = w.length;
    ds = safetyOf(w);
    return true;
  }

  /// Safety cost increment of a neighbour move between cell centres: half of the segment lies in
  /// each cell (the crossed face, edge or corner has measure zero).
  double moveSafety(const Move& mv, std::uint32_t buf) const {
    const int bu = int((buf >> kCentreBit) & 1u), bv = int((buf >> mv.bit) & 1u);
    if (P.safety_mode == SafetyCostMode::PerNode) return bv ? 0.5 * D : 0.0;
    return 0.25 * mv.length * double(bu + bv);
  }

  bool shouldStop() {
    if (limits.cancel && limits.cancel()) {
      stop_status = SearchStatus::Cancelled;
      return true;
    }
    if (std::isfinite(limits.time_limit_seconds) &&
        std::chrono::duration<double>(Clock::now() - t0).count() >= limits.time_limit_seconds) {
      stop_status = SearchStatus::Timeout;
      return true;
    }
    return false;
  }

  /// Lazy Theta*'s SetVertex: checks the assumed line of sight parent(n) -> n; when it fails, or
  /// the real safety cost exceeds the estimate, takes the best expanded neighbour if cheaper.
  template <class Hood>
  void setVertex(Node& n, const CellIndex& c, const Hood& h) {
    const Eigen::Vector3d here = grid.cellCenter(c);
    const std::uint64_t pp = n.parent;
    double pg = 0.0, ps = 0.0;
    if (pp != kStartPoint) {
      const Node* pn = nodes.peek(pp);
      pg = pn->g;
      ps = pn->s;
    }
    double dg = 0.0, ds = 0.0;
    const bool visible = segment(position(pp), here, dg, ds);
    double best_c = kInf;
    if (visible) {
      const double estimate_s = n.s;
      n.g = pg + dg;
      n.s = ps + ds;
      if (n.s <= estimate_s + 1e-12) return;  // the estimate held: nothing can be cheaper
      best_c = n.g + P.gamma * n.s;
    }
    // Fall back to (or compare with) the best expanded neighbour.
    const auto* table = movesOf(h);
    for (int mi = 0; mi < 26; ++mi) {
      const auto& mv = table[mi];
      if (blocked(mv, h)) continue;
      const std::uint64_t nb = key(c.i + mv.di, c.j + mv.dj, c.k + mv.dk);
      if ((nodes.state(nb) & kStateMask) != kClosed) continue;
      const Node* m = nodes.peek(nb);
      const double g2 = m->g + mv.length;
      // Safety of the move nb -> idx: the same two half-segments as idx -> nb.
      const double s2 = m->s + safetyIn(mv, h);
      const double c2 = g2 + P.gamma * s2;
      if (c2 < best_c) {
        best_c = c2;
        n.g = g2;
        n.s = s2;
        n.parent = nb;
      }
    }
  }

  /// Safety increment of the move from neighbour `mv` (relative to the centre cell) into the
  /// centre cell.
  double moveSafetyInto(const Move& mv, std::uint32_t buf) const {
    const int bu = int((buf >> mv.bit) & 1u), bv = int((buf >> kCentreBit) & 1u);
    if (P.safety_mode == SafetyCostMode::PerNode) return bv ? 0.5 * D : 0.0;
    return 0.25 * mv.length * double(bu + bv);
  }

  void push(std::uint64_t idx, const Node& n, const CellIndex& c) {
    open.push(HeapEntry{priority(n.g, n.s, heuristic(c)), n.g, idx});
  }

  SearchResult run(const Eigen::Vector3d& s, const Eigen::Vector3d& g);
  /// Step 5's goal option (SearchParams::goal_line_of_sight): true when the expanded cell c sees
  /// the goal point through free space only (no buffer when gamma > 0); the last leg (gl, sl)
  /// becomes that segment and exit_from the cell's key.
  bool closesOnGoal(const CellIndex& c, std::uint64_t idx, std::uint64_t& exit_from, double& gl,
                    double& sl) {
    if (!P.goal_line_of_sight) return false;
    double dg = 0.0, ds = 0.0;
    if (!segment(grid.cellCenter(c), goal, dg, ds) || P.gamma * ds != 0.0) return false;
    exit_from = idx;
    gl = dg;
    sl = ds;
    return true;
  }

  template <class Hood>
  bool searchImproved(std::uint64_t start_idx, const CellIndex& sc, double g0, double s0,
                      std::uint64_t& exit_from, double& gl, double& sl);
  /// The stride-2 lattice's goal: the query's goal point as a node of its own (kGoalPoint), open
  /// once an expanded lattice cell next to the goal's cell (or its parent) sees it.
  Node goal_node;
  double goal_leg_g = 0.0, goal_leg_s = 0.0;  ///< the last segment: goal_node.parent -> goal
  void offerGoal(double g, double s, std::uint64_t parent, double leg_g, double leg_s) {
    if (!(g + P.gamma * s < goal_node.g + P.gamma * goal_node.s)) return;
    goal_node = Node{g, s, parent};
    goal_leg_g = leg_g;
    goal_leg_s = leg_s;
    open.push(HeapEntry{priority(g, s, 0.0), g, kGoalPoint});
  }
  /// Lattice cells (even indices) within one cell of c, along one axis: c itself when even, else
  /// its two neighbours (inside the grid).
  int latticeAround(int c, int n, int out[2]) const {
    if ((c & 1) == 0) {
      out[0] = c;
      return 1;
    }
    int m = 0;
    if (c - 1 >= 0) out[m++] = c - 1;
    if (c + 1 < n) out[m++] = c + 1;
    return m;
  }
  bool searchGrid(std::uint64_t start_idx, const CellIndex& sc, double g0, double s0,
                  std::uint64_t& exit_from, double& gl, double& sl);
  void shortcut(std::vector<Eigen::Vector3d>& wp);
};

SearchResult GridSearch::Impl::run(const Eigen::Vector3d& s_pt, const Eigen::Vector3d& g_pt) {
  SearchResult res;
  start = s_pt;
  goal = g_pt;
  expansions = los_checks = 0;
  stop_status = SearchStatus::Solved;

  // ---- Step 1: initialise: start and goal, weights, open and closed tables, start node. ----
  auto checkPoint = [&](const Eigen::Vector3d& p, const char* what, SearchStatus bad,
                        CellIndex& cell) -> bool {
    if (!p.allFinite()) {
      res.status = bad;
      res.message = std::string(what) + " " + fmtPoint(p) + " is not a finite point";
      return false;
    }
    if (!grid.worldToCell(p, cell)) {
      res.status = bad;
      res.message = std::string(what) + " " + fmtPoint(p) + " is outside the map " +
                    fmtPoint(grid.origin()) + " - " + fmtPoint(grid.maxCorner());
      return false;
    }
    if (grid.at(cell) == Voxel::Obstacle) {
      res.status = bad;
      res.message = std::string(what) + " " + fmtPoint(p) + " lies inside an obstacle (cell " +
                    fmtCell(cell) + ")";
      return false;
    }
    return true;
  };
  CellIndex sc, gc;
  if (!checkPoint(start, "start", SearchStatus::InvalidStart, sc)) return res;
  if (!checkPoint(goal, "goal", SearchStatus::InvalidGoal, gc)) return res;
  D = (goal - start).norm();
  log_alpha0 = std::log(P.alpha0);
  log_beta0 = std::log(P.beta0);
  goal_cell = gc;
  goal_idx = key(gc);
  if (P.heuristic == HeuristicType::Euclidean) heuristicTables();
  const std::uint64_t start_idx = key(sc);

  auto finish = [&](std::vector<Eigen::Vector3d> wp) {
    res.status = SearchStatus::Solved;
    res.waypoints = std::move(wp);
  };
  // The exact first and last segments (point <-> its cell's centre) stay inside their cells;
  // they can only touch an obstacle when the point lies on a face of an obstacle cell.
  double g0 = 0.0, s0 = 0.0, gl = 0.0, sl = 0.0;
  if (!segment(start, grid.cellCenter(sc), g0, s0)) {
    res.status = SearchStatus::InvalidStart;
    res.message = "start " + fmtPoint(start) + " touches an obstacle cell next to cell " +
                  fmtCell(sc) + " (it lies on the obstacle's face)";
    return res;
  }
  if (!segment(grid.cellCenter(gc), goal, gl, sl)) {
    res.status = SearchStatus::InvalidGoal;
    res.message = "goal " + fmtPoint(goal) + " touches an obstacle cell next to cell " +
                  fmtCell(gc) + " (it lies on the obstacle's face)";
    return res;
  }
  // Start equal to goal: the trivial two-point path (after the face checks above, so that a
  // point on an obstacle's face is refused whatever the goal).
  if (D == 0.0) {
    finish({start, goal});
    return res;
  }
  if (P.safety_mode == SafetyCostMode::PerNode)
    s0 = grid.at(sc) == Voxel::Buffer ? 0.5 * D : 0.0;

  const bool lazy = P.line_of_sight == LineOfSightMode::Lazy;
  const bool eager = P.line_of_sight == LineOfSightMode::Eager;
  // Steps 2 - 6: the traditional A* (no adaptive weights, no line of sight) has a loop of its own
  // on compact nodes.
  // The stride-2 lattice runs the improved A*'s loop on every other cell; when it does not
  // connect the start and goal points, the same search runs on the cells (complete).
  const bool traditional = !P.adaptive_weights && !lazy && !eager && P.stride == 1;
  std::uint64_t exit_from = kNoParent;  // node connected straight to the goal point (step 5)
  bool found = false;
  if (traditional) {
    found = searchGrid(start_idx, sc, g0, s0, exit_from, gl, sl);
  } else {
    if (P.stride == 2)
      found = searchImproved<LatticeHood>(start_idx, sc, g0, s0, exit_from, gl, sl);
    if (!found && stop_status == SearchStatus::Solved)
      found = searchImproved<CellHood>(start_idx, sc, g0, s0, exit_from, gl, sl);
  }
  res.expansions = expansions;
  if (!found) {
    res.los_checks = los_checks;
    if (stop_status != SearchStatus::Solved) {
      res.status = stop_status;
      res.message = stop_status == SearchStatus::Timeout ? "time limit reached"
                                                         : "cancelled by the caller";
    } else {
      res.status = SearchStatus::NoPath;
      res.message = "no path: every cell reachable from the start was searched (" +
                    std::to_string(expansions) + " expansions)";
    }
    return res;
  }

  // ---- Step 7: merge the path (goal point, parents back to the start point) and output. ----
  std::uint64_t last = exit_from != kNoParent ? exit_from : goal_idx;
  std::vector<Eigen::Vector3d> wp;
  wp.push_back(goal);
  if (traditional) {
    // Parents are moves: step back along them to the start point's cell.
    for (std::uint64_t i = last;;) {
      const CellIndex c = cellOf(i);
      wp.push_back(grid.cellCenter(c));
      const unsigned m = grid_nodes.parentMove(i);
      if (m == kStartMove) break;
      i = key(c.i - moves[m].di, c.j - moves[m].dj, c.k - moves[m].dk);
    }
  } else if (last != kStartPoint) {  // (on the lattice the start point may see the goal's)
    const Node& gn = *nodes.peek(last);
    if ((lazy || eager) && gn.parent != kNoParent) {
      // The goal point may take the last node's parent directly (cheaper by flight cost).
      double dg = 0.0, ds = 0.0;
      double pg = 0.0, ps = 0.0;
      if (gn.parent != kStartPoint) {
        const Node* pn = nodes.peek(gn.parent);
        pg = pn->g;
        ps = pn->s;
      }
      if (segment(position(gn.parent), goal, dg, ds) &&
          pg + dg + P.gamma * (ps + ds) < gn.g + gl + P.gamma * (gn.s + sl))
        last = gn.parent;
    }
    for (std::uint64_t i = last; i != kStartPoint && i != kNoParent;) {
      wp.push_back(grid.cellCenter(cellOf(i)));
      i = nodes.peek(i)->parent;
    }
  }
  wp.push_back(start);
  std::reverse(wp.begin(), wp.end());
  // Drop centres that coincide with the exact start or goal point (zero-length segments).
  if (wp.size() > 2 && wp[1] == wp[0]) wp.erase(wp.begin() + 1);
  if (wp.size() > 2 && wp[wp.size() - 2] == wp.back()) wp.erase(wp.end() - 2);
  if (P.shortcut) shortcut(wp);
  // skyplan's own stage (PathRefinement.h): waypoints off the cell centres, then the shortcut
  // again, since a straighter path may see past more waypoints. It optimises the per-metre
  // flight cost, so it does not run under the per-node reading of eq. (4).
  if (P.refine && P.safety_mode == SafetyCostMode::PerMetre && wp.size() > 2 && !shouldStop()) {
    RefineOptions ro;
    ro.gamma = P.gamma;
    ro.checker = checker;
    ro.stop = [this] { return shouldStop(); };
    const RefineStats rs = refinePath(grid, wp, ro);
    los_checks += rs.segment_checks;
    if (P.shortcut && rs.moves > 0) shortcut(wp);
  }
  finish(std::move(wp));
  res.los_checks = los_checks;
  return res;
}

/// Steps 2 - 6 of the improved A* (and of any other combination but the traditional A*'s) on
/// Node and the 4-ary heap, over the cells (Hood = CellHood) or the stride-2 lattice (LatticeHood).
/// True when the goal (or, with goal_line_of_sight, a node that sees it: exit_from, gl, sl) was
/// reached. On the lattice the start point opens every lattice cell within one cell of its own
/// that it sees, and the goal point is a node of its own (offerGoal); false there also when the
/// lattice does not connect them (the caller then searches the cells).
template <class Hood>
bool GridSearch::Impl::searchImproved(std::uint64_t start_idx, const CellIndex& sc, double g0,
                                      double s0, std::uint64_t& exit_from, double& gl,
                                      double& sl) {
  constexpr bool lattice = std::is_same<Hood, LatticeHood>::value;
  const bool lazy = P.line_of_sight == LineOfSightMode::Lazy;
  const bool eager = P.line_of_sight == LineOfSightMode::Eager;
  nodes.newQuery();
  open.clear();
  goal_node = Node::unseen();
  if (!lattice) {
    Node& n = nodes.get(start_idx);
    n.g = g0;
    n.s = s0;
    n.parent = kStartPoint;
    nodes.setState(start_idx, kOpen);
    push(start_idx, n, sc);
  } else {
    int ci[2], cj[2], ck[2];
    const int ni = latticeAround(sc.i, grid.nx(), ci), nj = latticeAround(sc.j, grid.ny(), cj),
              nk = latticeAround(sc.k, grid.nz(), ck);
    for (int a = 0; a < nk; ++a)
      for (int b = 0; b < nj; ++b)
        for (int c2 = 0; c2 < ni; ++c2) {
          const CellIndex c{ci[c2], cj[b], ck[a]};
          if (grid.at(c) == Voxel::Obstacle) continue;
          double dg = 0.0, ds = 0.0;
          if (!segment(start, grid.cellCenter(c), dg, ds)) continue;
          const std::uint64_t idx = key(c);
          Node& n = nodes.get(idx);
          n.g = dg;
          n.s = ds;
          n.parent = kStartPoint;
          nodes.setState(idx, kOpen);
          push(idx, n, c);
        }
  }
  const CellIndex gc = goal_cell;
  std::size_t since_poll = 0;
  for (;;) {
    // ---- Step 2: an empty open table means the search failed. ----
    if (open.empty()) return false;
    if (++since_poll >= kPollEvery) {
      since_poll = 0;
      if (shouldStop()) return false;
    }
    // ---- Step 3: move the open node of lowest F to the closed table. ----
    const HeapEntry e = open.pop();
    if (lattice && e.idx == kGoalPoint) {
      // ---- Step 4 (lattice): the goal point ends the search (go to step 7). ----
      if (e.g != goal_node.g) continue;  // stale entry
      exit_from = goal_node.parent;
      gl = goal_leg_g;
      sl = goal_leg_s;
      return true;
    }
    const int st = nodes.state(e.idx);
    if ((st & kStateMask) == kClosed) continue;  // stale entry (lazy deletion)
    Node& n = nodes.get(e.idx);
    const CellIndex c = cellOf(e.idx);
    Hood h;
    fill(c, h);
    // ---- Step 4 (line-of-sight inspection, lazy form): confirm the assumed parent. ----
    if (lazy && (st & kUnchecked)) setVertex(n, c, h);
    nodes.setState(e.idx, kClosed);
    ++expansions;
    // ---- Step 4: the goal node ends the search (go to step 7). ----
    if (!lattice && e.idx == goal_idx) return true;
    // ---- Step 5 (first part): a node that sees the goal point closes the search directly. ----
    if (closesOnGoal(c, e.idx, exit_from, gl, sl)) return true;
    const std::uint64_t pp = n.parent;
    const bool jump = (lazy || eager) && pp != kNoParent;
    Eigen::Vector3d pp_pos;
    double pp_g = 0.0, pp_s = 0.0;
    if (jump) {
      pp_pos = position(pp);
      if (pp != kStartPoint) {
        const Node* pn = nodes.peek(pp);
        pp_g = pn->g;
        pp_s = pn->s;
      }
    }
    const double n_g = n.g, n_s = n.s;
    if (lattice && std::abs(c.i - gc.i) <= 1 && std::abs(c.j - gc.j) <= 1 &&
        std::abs(c.k - gc.k) <= 1) {
      // A lattice cell next to the goal's cell: the goal point from it, or (line of sight) from
      // its parent, checked now.
      double dg = 0.0, ds = 0.0;
      if (segment(grid.cellCenter(c), goal, dg, ds)) offerGoal(n_g + dg, n_s + ds, e.idx, dg, ds);
      if (jump && segment(pp_pos, goal, dg, ds)) offerGoal(pp_g + dg, pp_s + ds, pp, dg, ds);
    }
    // ---- Step 5: line of sight from parent(n) to each neighbour, else the neighbour move;
    //      closed neighbours are ignored. ----
    const auto* table = movesOf(h);
    for (int mi = 0; mi < 26; ++mi) {
      const auto& mv = table[mi];
      if (blocked(mv, h)) continue;  // no corner cutting: the spanned box must be obstacle free
      const CellIndex vc{c.i + mv.di, c.j + mv.dj, c.k + mv.dk};
      const std::uint64_t v = key(vc);
      if ((nodes.state(v) & kStateMask) == kClosed) continue;
      Node& m = nodes.get(v);
      // Path 1: the neighbour move n -> v.
      const double ds1 = safetyOut(mv, h);
      double g_new = n_g + mv.length, s_new = n_s + ds1;
      std::uint64_t parent_new = e.idx;
      bool unchecked = false;
      if (jump) {
        if (lazy) {
          // Path 2, assumed: parent(n) -> v at its length, with the safety cost of the grid path
          // it replaces (checked and corrected in setVertex when v is expanded).
          const Eigen::Vector3d vp = grid.cellCenter(vc);
          g_new = pp_g + (vp - pp_pos).norm();
          s_new = n_s + ds1;
          parent_new = pp;
          unchecked = true;
        } else {
          // Path 2, checked now (Theta*): the cheaper of the two by flight cost.
          double dg = 0.0, ds = 0.0;
          if (segment(pp_pos, grid.cellCenter(vc), dg, ds)) {
            const double g2 = pp_g + dg, s2 = pp_s + ds;
            if (g2 + P.gamma * s2 < g_new + P.gamma * s_new) {
              g_new = g2;
              s_new = s2;
              parent_new = pp;
            }
          }
        }
      }
      // ---- Step 6: update the open table with the cheaper cost and its priority F. ----
      if (g_new + P.gamma * s_new < m.g + P.gamma * m.s) {
        m.g = g_new;
        m.s = s_new;
        m.parent = parent_new;
        nodes.setState(v, kOpen | (unchecked ? kUnchecked : 0));
        push(v, m, vc);
      }
    }
  }
}

/// Steps 2 - 6 for the traditional A* (no adaptive weights, no line of sight): the loop of run()
/// without the line-of-sight paths, on GridNode (16 bytes and a parent move instead of 24 bytes
/// and a parent key) and the bucket queue. The same arithmetic, so the same pops and path. True
/// when the goal (or, with goal_line_of_sight, a node that sees it: exit_from, gl, sl) was
/// reached.
bool GridSearch::Impl::searchGrid(std::uint64_t start_idx, const CellIndex& sc, double g0,
                                  double s0, std::uint64_t& exit_from, double& gl, double& sl) {
  grid_nodes.newQuery();
  // Its priority G + gamma S + H never decreases along a path (both heuristics are consistent
  // on the 26-grid), so its pops are nearly monotone: the bucket queue. Bucket width r / 128,
  // measured on city25 and Simple.3dmap: the heap holds ~40 entries at a pop (~55 with r / 32,
  // whole frontiers with r and wider); r / 256 buys nothing more.
  const double h0 = heuristic(sc);
  buckets.reset(h0, grid.resolution() / 128.0);
  grid_nodes.open(start_idx, g0, s0, kStartMove);
  buckets.push(HeapEntry{priority(g0, s0, h0), g0, start_idx});
  std::size_t since_poll = 0;
  while (!buckets.empty()) {
    if (++since_poll >= kPollEvery) {
      since_poll = 0;
      if (shouldStop()) return false;
    }
    const HeapEntry e = buckets.pop();
    if ((grid_nodes.state(e.idx) & kStateMask) == kClosed) continue;  // stale entry
    const GridNode n = *grid_nodes.peek(e.idx);
    const CellIndex c = cellOf(e.idx);
    std::uint32_t obs, buf;
    neighbourhood(c, grid.index(c), obs, buf);
    grid_nodes.setState(e.idx, kClosed);
    ++expansions;
    if (e.idx == goal_idx) return true;
    if (closesOnGoal(c, e.idx, exit_from, gl, sl)) return true;
    // Key steps of one cell along each axis (index 0: -1, 2: +1; modular arithmetic): within
    // the block, or into the neighbouring block at its opposite face. key(vc) without products.
    const std::uint64_t block_step[3] = {std::uint64_t(1) << 9, nbx << 9, (nbx * nby) << 9};
    const int local[3] = {c.i & 7, c.j & 7, c.k & 7};
    std::uint64_t step[3][3];
    for (int a = 0; a < 3; ++a) {
      const std::uint64_t in = std::uint64_t(1) << (3 * a);  // one cell within the block
      step[a][0] = local[a] > 0 ? std::uint64_t(0) - in : 7 * in - block_step[a];
      step[a][1] = 0;
      step[a][2] = local[a] < 7 ? in : block_step[a] - 7 * in;
    }
    for (unsigned mi = 0; mi < 26; ++mi) {
      const Move& mv = moves[mi];
      if (obs & mv.box) continue;
      const CellIndex vc{c.i + mv.di, c.j + mv.dj, c.k + mv.dk};
      const std::uint64_t v =
          e.idx + step[0][mv.di + 1] + step[1][mv.dj + 1] + step[2][mv.dk + 1];
      const double g_new = n.g + mv.length, s_new = n.s + moveSafety(mv, buf);
      if (grid_nodes.offer(v, g_new, s_new, P.gamma, mi))
        buckets.push(HeapEntry{priority(g_new, s_new, heuristic(vc)), g_new, v});
    }
  }
  return false;
}

/// Post-processing (Fig. 3 e-f): from each kept waypoint, jump to the furthest later waypoint in
/// sight when the direct segment does not raise the flight cost of the part it replaces.
void GridSearch::Impl::shortcut(std::vector<Eigen::Vector3d>& wp) {
  const std::size_t n = wp.size();
  if (n < 3) return;
  // prefix[i]: flight cost of wp[0..i] along the path.
  std::vector<double> prefix(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const detail::WalkResult w = detail::walkSegment(grid, wp[i - 1], wp[i], false, detail::NoTouch{});
    prefix[i] = prefix[i - 1] + w.length + P.gamma * safetyOf(w);
  }
  std::vector<Eigen::Vector3d> out;
  out.push_back(wp[0]);
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t next = i + 1;
    if (!shouldStop()) {
      for (std::size_t j = n - 1; j > i + 1; --j) {
        double dg = 0.0, ds = 0.0;
        // Tolerance: a direct segment whose cost equals the replaced run's up to rounding
        // (1e-9 relative) still removes waypoints.
        if (segment(wp[i], wp[j], dg, ds) &&
            dg + P.gamma * ds <= (prefix[j] - prefix[i]) * (1.0 + 1e-9)) {
          next = j;
          break;
        }
      }
    }
    out.push_back(wp[next]);
    i = next;
  }
  wp.swap(out);
}

GridSearch::GridSearch(const VoxelGrid& grid, const DistanceField* clearance)
    : impl_(std::make_unique<Impl>(grid, clearance)) {}
GridSearch::~GridSearch() = default;

void GridSearch::setSegmentChecker(const SegmentChecker* checker) { impl_->checker = checker; }

const VoxelGrid& GridSearch::grid() const { return impl_->grid; }

SearchResult GridSearch::plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                              const SearchParams& params, const SearchLimits& limits) {
  params.validate();
  Impl& im = *impl_;
  im.P = params;
  im.limits = limits;
  im.t0 = Clock::now();
  SearchResult res = im.run(start, goal);
  // Planning time: the search and its post-processing; the figures are reporting, not planning.
  res.planning_seconds = std::chrono::duration<double>(Clock::now() - im.t0).count();
  if (res.solved()) res.metrics = computePathMetrics(im.grid, res.waypoints, params.gamma, im.clearance);
  return res;
}

PathMetrics computePathMetrics(const VoxelGrid& grid, const std::vector<Eigen::Vector3d>& waypoints,
                               double gamma, const DistanceField* clearance) {
  PathMetrics m;
  m.path_nodes = waypoints.size();
  Eigen::Vector3d prev_dir = Eigen::Vector3d::Zero();
  bool have_prev = false;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const detail::WalkResult w =
        detail::walkSegment(grid, waypoints[i - 1], waypoints[i], false, detail::NoTouch{});
    m.length += w.length;
    m.safety_cost += 0.5 * w.buffer_length;
    if (w.length <= 0.0) continue;
    const Eigen::Vector3d dir = (waypoints[i] - waypoints[i - 1]) / w.length;
    if (have_prev) {
      const double cosang = std::clamp(prev_dir.dot(dir), -1.0, 1.0);
      const double deg = std::acos(cosang) * (180.0 / 3.14159265358979323846);
      if (deg > 1.0) ++m.turns;
      m.total_turn_deg += deg;
      m.max_turn_deg = std::max(m.max_turn_deg, deg);
    }
    prev_dir = dir;
    have_prev = true;
  }
  m.flight_cost = m.length + gamma * m.safety_cost;
  if (clearance && clearance->hasObstacles() && !waypoints.empty()) {
    // The distance is 1-Lipschitz: samples every r/4 find the minimum within r/8.
    const double step = 0.25 * clearance->resolution();
    m.min_clearance = clearance->distance(waypoints.front());
    for (std::size_t i = 1; i < waypoints.size(); ++i) {
      const Eigen::Vector3d d = waypoints[i] - waypoints[i - 1];
      const std::size_t n = std::max<std::size_t>(1, std::size_t(std::ceil(d.norm() / step)));
      for (std::size_t s = 1; s <= n; ++s)
        m.min_clearance = std::min(m.min_clearance,
                                   clearance->distance(waypoints[i - 1] + d * (double(s) / double(n))));
    }
  }
  return m;
}

}  // namespace skyplan
