#pragma once
// The grid search's per-query node state (private to the search area): node keys of 8x8x8
// blocks, the two node records and the paged store that keeps them across queries.

#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/SegmentCost.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

namespace skyplan {
namespace gridsearch {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Parent sentinels: the query's exact start point is a virtual node (Theta* may jump from it).
constexpr std::uint64_t kNoParent = ~std::uint64_t(0);
constexpr std::uint64_t kStartPoint = ~std::uint64_t(0) - 1;
/// The query's exact goal point as a heap entry of the stride-2 lattice search (SearchParams::stride).
constexpr std::uint64_t kGoalPoint = ~std::uint64_t(0) - 2;

/// A node's state in its tag (NodeStore).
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

/// Parent move of the start point's cell in a NodeStore<GridNode> (moves are 0 .. 25).
constexpr unsigned kStartMove = 26;

/// Node keys: a cell's 8x8x8 block, then its place in the block (9 bits), so that a node's 26
/// neighbours mostly share its NodeStore page.
class NodeKeys {
 public:
  explicit NodeKeys(const VoxelGrid& g)
      : nbx((std::uint64_t(g.nx()) + 7) / 8),
        nby((std::uint64_t(g.ny()) + 7) / 8),
        nbz((std::uint64_t(g.nz()) + 7) / 8) {}

  /// Keys in use: every block's 512 places.
  std::uint64_t count() const { return nbx * nby * nbz * 512; }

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

  /// Key steps of one cell along each axis from cell c (index 0: -1, 1: none, 2: +1; modular
  /// arithmetic): within the block, or into the neighbouring block at its opposite face. Adding
  /// step[0][di + 1] + step[1][dj + 1] + step[2][dk + 1] to key(c) gives key(c + d) without
  /// products.
  void steps(const CellIndex& c, std::uint64_t step[3][3]) const {
    const std::uint64_t block_step[3] = {std::uint64_t(1) << 9, nbx << 9, (nbx * nby) << 9};
    const int local[3] = {c.i & 7, c.j & 7, c.k & 7};
    for (int a = 0; a < 3; ++a) {
      const std::uint64_t in = std::uint64_t(1) << (3 * a);  // one cell within the block
      step[a][0] = local[a] > 0 ? std::uint64_t(0) - in : 7 * in - block_step[a];
      step[a][1] = 0;
      step[a][2] = local[a] < 7 ? in : block_step[a] - 7 * in;
    }
  }

 private:
  std::uint64_t nbx, nby, nbz;  ///< 8x8x8 blocks per axis
};

/// Paged node storage: pages of 8 x 8 x 8 cells (one block of NodeKeys), allocated on first
/// touch and kept across queries. Each page holds a 4-byte tag per node (2 KB a page, the part
/// the closed-set tests touch) and the nodes' costs (12 KB of Node, 8 KB of GridNode). A tag is
/// the query generation, then the parent move (5 bits, GridNode only), then the state (3 bits).
/// The generation makes every node of an earlier query read as unseen, so a new query clears
/// nothing. A 10^8-cell map costs only the pages its searches touch.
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
  bool closed(std::uint64_t key) const { return (state(key) & kStateMask) == kClosed; }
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
      if (!(flightCostOf(g, s, gamma) < flightCostOf(m.g, m.s, gamma))) return false;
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

}  // namespace gridsearch
}  // namespace skyplan
