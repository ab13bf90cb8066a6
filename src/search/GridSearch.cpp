#include "skyplan/search/GridSearch.h"

#include "search/CellGraph.h"
#include "search/CostModel.h"
#include "search/LatticeGraph.h"
#include "search/NodeStore.h"
#include "search/OpenList.h"
#include "search/Priority.h"
#include "search/Shortcut.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/search/PathRefinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace skyplan {

using namespace gridsearch;

namespace {

using Clock = std::chrono::steady_clock;

/// Polling period of the termination check, in expansions.
constexpr std::size_t kPollEvery = 256;

/// The search loop that answers a query.
enum class Loop {
  /// F = G + gamma S + H on the cells, no line of sight: its own loop on compact nodes
  /// (GridNode, parents as moves) and the bucket queue.
  Traditional,
  /// Any other combination: the improved A*'s loop (Node, any parent, the 4-ary heap), on the
  /// stride-2 lattice first when asked, then on the cells.
  Improved,
};

/// The traditional A* (SearchParams::algorithm) runs the traditional loop. So does the improved
/// A* configured without any ingredient that changes its pops (no adaptive weights, no line of
/// sight, stride 1; whatever its shortcut, heuristic, gamma, safety reading or goal option): its
/// priority is then F = G + gamma S + H to the bit, and the two loops give it the same pops and
/// path, up to the order of entries equal in both F and G (OpenList.h; test_grid_search,
/// TraditionalLoopEqualsTheImprovedLoop).
Loop loopOf(const SearchParams& p) {
  if (p.algorithm == SearchAlgorithm::TraditionalAStar) return Loop::Traditional;
  const bool plain =
      !p.adaptive_weights && p.line_of_sight == LineOfSightMode::Off && p.stride == 1;
  return plain ? Loop::Traditional : Loop::Improved;
}

/// A point in fixed notation, at most 6 decimals, trailing zeros dropped: city coordinates
/// (1e5-1e7 m) print in full, never as 4.4763e+06.
std::string fmtPoint(const Eigen::Vector3d& p) {
  return "(" + formatTrimmed(p.x(), 6) + ", " + formatTrimmed(p.y(), 6) + ", " +
         formatTrimmed(p.z(), 6) + ")";
}
std::string fmtCell(const CellIndex& c) {
  return "(" + std::to_string(c.i) + ", " + std::to_string(c.j) + ", " + std::to_string(c.k) + ")";
}

/// The caller's stop conditions (SearchLimits) for one query; the first that fires is kept.
class Stopper {
 public:
  void reset(const SearchLimits& limits, Clock::time_point t0) {
    limits_ = limits;
    t0_ = t0;
    status = SearchStatus::Solved;
  }
  bool operator()() {
    if (limits_.cancel && limits_.cancel()) {
      status = SearchStatus::Cancelled;
      return true;
    }
    if (std::isfinite(limits_.time_limit_seconds) &&
        std::chrono::duration<double>(Clock::now() - t0_).count() >= limits_.time_limit_seconds) {
      status = SearchStatus::Timeout;
      return true;
    }
    return false;
  }
  bool stopped() const { return status != SearchStatus::Solved; }

  SearchStatus status = SearchStatus::Solved;  ///< Solved while no condition has fired

 private:
  SearchLimits limits_;
  Clock::time_point t0_;
};

/// The last segment of the path: from a node (or the start point) to the goal point.
struct GoalLeg {
  std::uint64_t from = kNoParent;  ///< kNoParent: from the goal cell's centre
  double g = 0.0, s = 0.0;         ///< its length and safety cost
};

/// One query's state.
struct Query {
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), goal = Eigen::Vector3d::Zero();
  CellIndex start_cell, goal_cell;
  std::uint64_t start_key = 0, goal_key = 0;
  double start_g = 0.0, start_s = 0.0;  ///< start point -> its cell's centre
  GoalLeg leg;                          ///< the last segment, once the goal is reached
  /// The stride-2 lattice's goal: the goal point as a node of its own (kGoalPoint), open once an
  /// expanded lattice cell next to the goal's cell (or its parent) sees it; its leg is goal_leg.
  Node goal_node = Node::unseen();
  GoalLeg goal_leg;
  std::size_t expansions = 0;
};

/// The node being expanded, with what the moves out of it start from.
template <class Graph>
struct Expansion {
  std::uint64_t key;
  CellIndex cell;
  typename Graph::Neighbourhood hood;  ///< the cell's obstacle and buffer bits
  double g, s;
  /// Line of sight: parent(n), from which a neighbour may be reached directly.
  bool jump = false;
  std::uint64_t parent = kNoParent;
  Eigen::Vector3d parent_pos = Eigen::Vector3d::Zero();
  double parent_g = 0.0, parent_s = 0.0;
};

/// A path offered to a neighbour in step 5.
struct Candidate {
  double g, s;
  std::uint64_t parent;
  bool unchecked;  ///< Lazy Theta*: the line of sight parent -> neighbour is assumed
};

}  // namespace

struct GridSearch::Impl {
  const VoxelGrid& grid;
  const DistanceField* clearance;
  NodeKeys keys;
  CellGraph cells;
  LatticeGraph lattice;
  NodeStore<Node> nodes;           ///< the improved A*'s nodes
  NodeStore<GridNode> grid_nodes;  ///< the traditional A*'s nodes (pages of their own)
  OpenList open;                   ///< the improved A*'s open table (any priority)
  BucketQueue buckets;             ///< the traditional A*'s open table

  // Per query.
  SearchParams params;
  CostModel cost;
  Sight sight{grid, cost};
  Heuristic heuristic{grid};
  Priority priority;
  Stopper stop;
  Query q;

  Impl(const VoxelGrid& g, const DistanceField* c)
      : grid(g), clearance(c), keys(g), cells(g), lattice(g, cells) {
    nodes.resize(keys.count());
    grid_nodes.resize(keys.count());
  }

  SearchResult run(const Eigen::Vector3d& start, const Eigen::Vector3d& goal);
  bool begin(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, SearchResult& res);
  bool search();
  template <class Graph>
  bool searchImproved(const Graph& graph);
  bool searchTraditional();
  std::vector<Eigen::Vector3d> tracePath(Loop loop);
  void postProcess(std::vector<Eigen::Vector3d>& wp);

  // ---- the improved A*'s steps ----
  template <class Graph>
  void openStart(const Graph& graph);
  // Called for every relaxation and every lazy expansion: kept inline in the search loop.
  [[gnu::always_inline]] inline void openNode(Node& n, std::uint64_t key, const CellIndex& c,
                                              const Candidate& path);
  template <class Graph>
  Expansion<Graph> expand(const Graph& graph, const HeapEntry& e, int state);
  template <class Graph>
  [[gnu::always_inline]] inline void setVertex(const Graph& graph, Node& n, const CellIndex& c,
                                               const typename Graph::Neighbourhood& h);
  template <class Graph>
  void relaxNeighbours(const Graph& graph, const Expansion<Graph>& x);
  template <class Graph>
  void offerGoalFrom(const Expansion<Graph>& x);
  void offerGoal(double g, double s, std::uint64_t parent, double leg_g, double leg_s);

  bool pollStop(std::size_t& since_poll) {
    if (++since_poll < kPollEvery) return false;
    since_poll = 0;
    return stop();
  }
  Eigen::Vector3d position(std::uint64_t key) const {
    if (key == kStartPoint) return q.start;
    return grid.cellCenter(keys.cellOf(key));
  }
  /// G and S of a parent: the start point's are zero.
  void parentCosts(std::uint64_t parent, double& g, double& s) const {
    g = s = 0.0;
    if (parent == kStartPoint) return;
    const Node* pn = nodes.peek(parent);
    g = pn->g;
    s = pn->s;
  }
  bool lineOfSight() const { return params.line_of_sight != LineOfSightMode::Off; }

  /// Step 5's goal option (SearchParams::goal_line_of_sight): true when the expanded cell c sees
  /// the goal point through free space only (no buffer when gamma > 0); the path's last leg
  /// becomes that segment.
  bool closesOnGoal(const CellIndex& c, std::uint64_t key) {
    if (!params.goal_line_of_sight) return false;
    double dg = 0.0, ds = 0.0;
    if (!sight.segment(grid.cellCenter(c), q.goal, dg, ds) || cost.gamma * ds != 0.0) return false;
    q.leg = GoalLeg{key, dg, ds};
    return true;
  }
};

/// Step 1: checks the query's points and sets up its state. False (with `res` filled in) for an
/// invalid start or goal.
bool GridSearch::Impl::begin(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                             SearchResult& res) {
  q = Query{};
  q.start = start;
  q.goal = goal;
  sight.checks = 0;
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
  if (!checkPoint(start, "start", SearchStatus::InvalidStart, q.start_cell)) return false;
  if (!checkPoint(goal, "goal", SearchStatus::InvalidGoal, q.goal_cell)) return false;
  const double d = (goal - start).norm();
  cost.start_goal = d;
  priority.reset(params, d);
  q.goal_key = keys.key(q.goal_cell);
  q.start_key = keys.key(q.start_cell);
  heuristic.reset(params.heuristic, goal, q.goal_cell);
  // The exact first and last segments (point <-> its cell's centre) stay inside their cells;
  // they can only touch an obstacle when the point lies on a face of an obstacle cell.
  if (!sight.segment(start, grid.cellCenter(q.start_cell), q.start_g, q.start_s)) {
    res.status = SearchStatus::InvalidStart;
    res.message = "start " + fmtPoint(start) + " touches an obstacle cell next to cell " +
                  fmtCell(q.start_cell) + " (it lies on the obstacle's face)";
    return false;
  }
  if (!sight.segment(grid.cellCenter(q.goal_cell), goal, q.leg.g, q.leg.s)) {
    res.status = SearchStatus::InvalidGoal;
    res.message = "goal " + fmtPoint(goal) + " touches an obstacle cell next to cell " +
                  fmtCell(q.goal_cell) + " (it lies on the obstacle's face)";
    return false;
  }
  if (params.safety_mode == SafetyCostMode::PerNode)
    q.start_s = grid.at(q.start_cell) == Voxel::Buffer ? 0.5 * d : 0.0;
  return true;
}

SearchResult GridSearch::Impl::run(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  SearchResult res;
  // ---- Step 1: initialise: start and goal, weights, open and closed tables, start node. ----
  if (!begin(start, goal, res)) return res;
  // Start equal to goal: the trivial two-point path (after the face checks, so that a point on
  // an obstacle's face is refused whatever the goal).
  if (cost.start_goal == 0.0) {
    res.status = SearchStatus::Solved;
    res.waypoints = {start, goal};
    return res;
  }
  // ---- Steps 2 - 6: the search loop. ----
  const bool found = search();
  res.expansions = q.expansions;
  res.los_checks = sight.checks;
  if (!found) {
    res.status = stop.stopped() ? stop.status : SearchStatus::NoPath;
    if (stop.status == SearchStatus::Timeout) res.message = "time limit reached";
    else if (stop.status == SearchStatus::Cancelled) res.message = "cancelled by the caller";
    else
      res.message = "no path: every cell reachable from the start was searched (" +
                    std::to_string(q.expansions) + " expansions)";
    return res;
  }
  // ---- Step 7: merge the path (goal point, parents back to the start point) and output. ----
  std::vector<Eigen::Vector3d> wp = tracePath(loopOf(params));
  postProcess(wp);
  res.status = SearchStatus::Solved;
  res.waypoints = std::move(wp);
  res.los_checks = sight.checks;
  return res;
}

/// Steps 2 - 6 with the query's algorithm. The stride-2 lattice runs the improved A*'s loop on
/// every other cell; when it does not connect the start and goal points, the same search runs on
/// the cells (complete).
bool GridSearch::Impl::search() {
  if (loopOf(params) == Loop::Traditional) return searchTraditional();
  if (params.stride == 2 && searchImproved(lattice)) return true;
  return !stop.stopped() && searchImproved(cells);
}

/// Steps 2 - 6 of the improved A* (and of any other combination but the traditional A*'s) on
/// Node and the 4-ary heap, over the cells (CellGraph) or the stride-2 lattice (LatticeGraph).
/// True when the goal (or, with goal_line_of_sight, a node that sees it) was reached. On the
/// lattice the start point opens every lattice cell within one cell of its own that it sees, and
/// the goal point is a node of its own (offerGoal); false there also when the lattice does not
/// connect them (the caller then searches the cells).
template <class Graph>
bool GridSearch::Impl::searchImproved(const Graph& graph) {
  openStart(graph);
  std::size_t since_poll = 0;
  for (;;) {
    // ---- Step 2: an empty open table means the search failed. ----
    if (open.empty() || pollStop(since_poll)) return false;
    // ---- Step 3: move the open node of lowest F to the closed table. ----
    const HeapEntry e = open.pop();
    if (Graph::kLattice && e.idx == kGoalPoint) {
      // ---- Step 4 (lattice): the goal point ends the search (go to step 7). ----
      if (e.g != q.goal_node.g) continue;  // stale entry
      q.leg = q.goal_leg;
      return true;
    }
    const int st = nodes.state(e.idx);
    if ((st & kStateMask) == kClosed) continue;  // stale entry (lazy deletion)
    const Expansion<Graph> x = expand(graph, e, st);
    // ---- Step 4: the goal node ends the search (go to step 7). ----
    if (!Graph::kLattice && e.idx == q.goal_key) return true;
    // ---- Step 5 (first part): a node that sees the goal point closes the search directly. ----
    if (closesOnGoal(x.cell, e.idx)) return true;
    if (Graph::kLattice) offerGoalFrom(x);
    // ---- Steps 5 - 6: relax the neighbours, update the open table. ----
    relaxNeighbours(graph, x);
  }
}

/// Step 1's start node: the start point's cell, or on the lattice every lattice cell within one
/// cell of it that the start point sees.
template <class Graph>
void GridSearch::Impl::openStart(const Graph&) {
  nodes.newQuery();
  open.clear();
  q.goal_node = Node::unseen();
  if (!Graph::kLattice) {
    openNode(nodes.get(q.start_key), q.start_key, q.start_cell,
             Candidate{q.start_g, q.start_s, kStartPoint, false});
    return;
  }
  const CellIndex& sc = q.start_cell;
  int ci[2], cj[2], ck[2];
  const int ni = LatticeGraph::around(sc.i, grid.nx(), ci),
            nj = LatticeGraph::around(sc.j, grid.ny(), cj),
            nk = LatticeGraph::around(sc.k, grid.nz(), ck);
  for (int a = 0; a < nk; ++a)
    for (int b = 0; b < nj; ++b)
      for (int c = 0; c < ni; ++c) {
        const CellIndex cell{ci[c], cj[b], ck[a]};
        if (grid.at(cell) == Voxel::Obstacle) continue;
        double dg = 0.0, ds = 0.0;
        if (!sight.segment(q.start, grid.cellCenter(cell), dg, ds)) continue;
        const std::uint64_t key = keys.key(cell);
        openNode(nodes.get(key), key, cell, Candidate{dg, ds, kStartPoint, false});
      }
}

/// Step 6's update: node n (key, cell c) takes the path and enters the open table with its F.
inline void GridSearch::Impl::openNode(Node& n, std::uint64_t key, const CellIndex& c,
                                       const Candidate& path) {
  n.g = path.g;
  n.s = path.s;
  n.parent = path.parent;
  nodes.setState(key, kOpen | (path.unchecked ? kUnchecked : 0));
  open.push(HeapEntry{priority(n.g, n.s, heuristic(c), cost), n.g, key});
}

/// Step 3's closing of the popped node; with Lazy Theta* first step 4's line-of-sight inspection
/// of its assumed parent (setVertex).
template <class Graph>
Expansion<Graph> GridSearch::Impl::expand(const Graph& graph, const HeapEntry& e,
                                                         int state) {
  Expansion<Graph> x;
  x.key = e.idx;
  x.cell = keys.cellOf(e.idx);
  graph.fill(x.cell, x.hood);
  Node& n = nodes.get(e.idx);
  if (params.line_of_sight == LineOfSightMode::Lazy && (state & kUnchecked))
    setVertex(graph, n, x.cell, x.hood);
  nodes.setState(e.idx, kClosed);
  ++q.expansions;
  x.g = n.g;
  x.s = n.s;
  x.parent = n.parent;
  x.jump = lineOfSight() && x.parent != kNoParent;
  if (x.jump) {
    x.parent_pos = position(x.parent);
    parentCosts(x.parent, x.parent_g, x.parent_s);
  }
  return x;
}

/// Lazy Theta*'s SetVertex: checks the assumed line of sight parent(n) -> n; when it fails, or
/// the real safety cost exceeds the estimate, takes the best expanded neighbour if cheaper.
template <class Graph>
inline void GridSearch::Impl::setVertex(const Graph& graph, Node& n, const CellIndex& c,
                                        const typename Graph::Neighbourhood& h) {
  double pg, ps;
  parentCosts(n.parent, pg, ps);
  double dg = 0.0, ds = 0.0;
  const bool visible = sight.segment(position(n.parent), grid.cellCenter(c), dg, ds);
  double best_c = kInf;
  if (visible) {
    const double estimate_s = n.s;
    n.g = pg + dg;
    n.s = ps + ds;
    if (n.s <= estimate_s + 1e-12) return;  // the estimate held: nothing can be cheaper
    best_c = cost.flight(n.g, n.s);
  }
  // Fall back to (or compare with) the best expanded neighbour.
  const auto* moves = graph.moves();
  for (int mi = 0; mi < 26; ++mi) {
    const auto& mv = moves[mi];
    if (Graph::blocked(mv, h)) continue;
    const std::uint64_t nb = keys.key(c.i + mv.di, c.j + mv.dj, c.k + mv.dk);
    if (!nodes.closed(nb)) continue;
    const Node* m = nodes.peek(nb);
    // The move nb -> n: the same two half-segments as n -> nb.
    const double g2 = m->g + mv.length, s2 = m->s + Graph::safetyIn(mv, h, cost);
    const double c2 = cost.flight(g2, s2);
    if (c2 < best_c) {
      best_c = c2;
      n.g = g2;
      n.s = s2;
      n.parent = nb;
    }
  }
}

/// Step 5 for each neighbour that is not closed and not behind an obstacle (no corner cutting):
/// path 1 is the move from the expanded node; with line of sight, path 2 runs from its parent
/// (assumed with Lazy Theta*, checked now with Theta*, which keeps the cheaper). Step 6 opens the
/// neighbour with the path when it is cheaper by flight cost than the neighbour's own.
template <class Graph>
void GridSearch::Impl::relaxNeighbours(const Graph& graph, const Expansion<Graph>& x) {
  const bool lazy = params.line_of_sight == LineOfSightMode::Lazy;
  const auto* moves = graph.moves();
  for (int mi = 0; mi < 26; ++mi) {
    const auto& mv = moves[mi];
    if (Graph::blocked(mv, x.hood)) continue;
    const CellIndex vc{x.cell.i + mv.di, x.cell.j + mv.dj, x.cell.k + mv.dk};
    const std::uint64_t v = keys.key(vc);
    if (nodes.closed(v)) continue;
    Node& m = nodes.get(v);
    // Path 1: the neighbour move n -> v.
    const double ds1 = Graph::safetyOut(mv, x.hood, cost);
    Candidate p{x.g + mv.length, x.s + ds1, x.key, false};
    if (x.jump && lazy) {
      // Path 2, assumed: parent(n) -> v at its length, with the safety cost of the grid path it
      // replaces (checked and corrected in setVertex when v is expanded).
      p = Candidate{x.parent_g + (grid.cellCenter(vc) - x.parent_pos).norm(), x.s + ds1, x.parent,
                    true};
    } else if (x.jump) {
      // Path 2, checked now (Theta*): the cheaper of the two by flight cost.
      double dg = 0.0, ds = 0.0;
      if (sight.segment(x.parent_pos, grid.cellCenter(vc), dg, ds)) {
        const double g2 = x.parent_g + dg, s2 = x.parent_s + ds;
        if (cost.flight(g2, s2) < cost.flight(p.g, p.s)) p = Candidate{g2, s2, x.parent, false};
      }
    }
    // ---- Step 6: update the open table with the cheaper cost and its priority F. ----
    if (cost.flight(p.g, p.s) < cost.flight(m.g, m.s)) openNode(m, v, vc, p);
  }
}

/// The lattice's goal point, from an expanded lattice cell next to the goal's cell: from the
/// cell, or (line of sight) from its parent, checked now.
template <class Graph>
void GridSearch::Impl::offerGoalFrom(const Expansion<Graph>& x) {
  const CellIndex& c = x.cell;
  const CellIndex& gc = q.goal_cell;
  if (std::abs(c.i - gc.i) > 1 || std::abs(c.j - gc.j) > 1 || std::abs(c.k - gc.k) > 1) return;
  double dg = 0.0, ds = 0.0;
  if (sight.segment(grid.cellCenter(c), q.goal, dg, ds))
    offerGoal(x.g + dg, x.s + ds, x.key, dg, ds);
  if (x.jump && sight.segment(x.parent_pos, q.goal, dg, ds))
    offerGoal(x.parent_g + dg, x.parent_s + ds, x.parent, dg, ds);
}

void GridSearch::Impl::offerGoal(double g, double s, std::uint64_t parent, double leg_g,
                                 double leg_s) {
  if (!(cost.flight(g, s) < cost.flight(q.goal_node.g, q.goal_node.s))) return;
  q.goal_node = Node{g, s, parent};
  q.goal_leg = GoalLeg{parent, leg_g, leg_s};
  open.push(HeapEntry{priority(g, s, 0.0, cost), g, kGoalPoint});
}

/// Steps 2 - 6 for the traditional A*: the improved loop without the line-of-sight paths, on
/// GridNode (16 bytes and a parent move instead of 24 bytes and a parent key) and the bucket
/// queue. The same arithmetic, so the same pops and path. True when the goal (or, with
/// goal_line_of_sight, a node that sees it) was reached.
bool GridSearch::Impl::searchTraditional() {
  // ---- Step 1: the start node. ----
  grid_nodes.newQuery();
  // Its priority G + gamma S + H never decreases along a path (both heuristics are consistent
  // on the 26-grid), so its pops are nearly monotone: the bucket queue. Bucket width r / 128,
  // measured on city25 and Simple.3dmap: the heap holds ~40 entries at a pop (~55 with r / 32,
  // whole frontiers with r and wider); r / 256 buys nothing more.
  const double h0 = heuristic(q.start_cell);
  buckets.reset(h0, grid.resolution() / 128.0);
  grid_nodes.open(q.start_key, q.start_g, q.start_s, kStartMove);
  buckets.push(HeapEntry{priority(q.start_g, q.start_s, h0, cost), q.start_g, q.start_key});
  std::size_t since_poll = 0;
  // ---- Step 2: an empty open table means the search failed. ----
  while (!buckets.empty()) {
    if (pollStop(since_poll)) return false;
    // ---- Step 3: move the open node of lowest F to the closed table. ----
    const HeapEntry e = buckets.pop();
    if (grid_nodes.closed(e.idx)) continue;  // stale entry
    const GridNode n = *grid_nodes.peek(e.idx);
    const CellIndex c = keys.cellOf(e.idx);
    CellNeighbourhood h;
    cells.fill(c, h);
    grid_nodes.setState(e.idx, kClosed);
    ++q.expansions;
    // ---- Step 4: the goal node ends the search; step 5's goal option. ----
    if (e.idx == q.goal_key) return true;
    if (closesOnGoal(c, e.idx)) return true;
    // ---- Steps 5 - 6: each neighbour by its move, the open table updated. ----
    std::uint64_t step[3][3];
    keys.steps(c, step);
    const Move* moves = cells.moves();
    for (unsigned mi = 0; mi < 26; ++mi) {
      const Move& mv = moves[mi];
      if (CellGraph::blocked(mv, h)) continue;
      const CellIndex vc{c.i + mv.di, c.j + mv.dj, c.k + mv.dk};
      const std::uint64_t v = e.idx + step[0][mv.di + 1] + step[1][mv.dj + 1] + step[2][mv.dk + 1];
      const double g_new = n.g + mv.length, s_new = n.s + CellGraph::safetyOut(mv, h, cost);
      if (grid_nodes.offer(v, g_new, s_new, cost.gamma, mi))
        buckets.push(HeapEntry{priority(g_new, s_new, heuristic(vc), cost), g_new, v});
    }
  }
  return false;
}

/// Step 7's path: the goal point, then the parents back to the start point.
std::vector<Eigen::Vector3d> GridSearch::Impl::tracePath(Loop loop) {
  std::uint64_t last = q.leg.from != kNoParent ? q.leg.from : q.goal_key;
  std::vector<Eigen::Vector3d> wp;
  wp.push_back(q.goal);
  if (loop == Loop::Traditional) {
    // Parents are moves: step back along them to the start point's cell.
    for (std::uint64_t i = last;;) {
      const CellIndex c = keys.cellOf(i);
      wp.push_back(grid.cellCenter(c));
      const unsigned m = grid_nodes.parentMove(i);
      if (m == kStartMove) break;
      const Move& mv = cells.moves()[m];
      i = keys.key(c.i - mv.di, c.j - mv.dj, c.k - mv.dk);
    }
  } else if (last != kStartPoint) {  // (on the lattice the start point may see the goal's)
    const Node& gn = *nodes.peek(last);
    if (lineOfSight() && gn.parent != kNoParent) {
      // The goal point may take the last node's parent directly (cheaper by flight cost).
      double dg = 0.0, ds = 0.0, pg, ps;
      parentCosts(gn.parent, pg, ps);
      if (sight.segment(position(gn.parent), q.goal, dg, ds) &&
          cost.flight(pg + dg, ps + ds) < cost.flight(gn.g + q.leg.g, gn.s + q.leg.s))
        last = gn.parent;
    }
    for (std::uint64_t i = last; i != kStartPoint && i != kNoParent;) {
      wp.push_back(grid.cellCenter(keys.cellOf(i)));
      i = nodes.peek(i)->parent;
    }
  }
  wp.push_back(q.start);
  std::reverse(wp.begin(), wp.end());
  // Drop centres that coincide with the exact start or goal point (zero-length segments).
  if (wp.size() > 2 && wp[1] == wp[0]) wp.erase(wp.begin() + 1);
  if (wp.size() > 2 && wp[wp.size() - 2] == wp.back()) wp.erase(wp.end() - 2);
  return wp;
}

/// The post-processing: the paper's shortcut, then skyplan's refinement (PathRefinement.h:
/// waypoints off the cell centres) and the shortcut again, since a straighter path may see past
/// more waypoints. The refinement optimises the per-metre flight cost, so it does not run under
/// the per-node reading of eq. (4).
void GridSearch::Impl::postProcess(std::vector<Eigen::Vector3d>& wp) {
  const std::function<bool()> stopped = [this] { return stop(); };
  if (params.shortcut) shortcutPath(grid, cost, sight, stopped, wp);
  if (params.refine && params.safety_mode == SafetyCostMode::PerMetre && wp.size() > 2 && !stop()) {
    RefineOptions ro;
    ro.gamma = cost.gamma;
    ro.checker = sight.checker();
    ro.stop = stopped;
    const RefineStats rs = refinePath(grid, wp, ro);
    sight.checks += rs.segment_checks;
    if (params.shortcut && rs.moves > 0) shortcutPath(grid, cost, sight, stopped, wp);
  }
}

GridSearch::GridSearch(const VoxelGrid& grid, const DistanceField* clearance)
    : impl_(std::make_unique<Impl>(grid, clearance)) {}
GridSearch::~GridSearch() = default;

void GridSearch::setSegmentChecker(const SegmentChecker* checker) {
  impl_->sight.setChecker(checker);
}

const VoxelGrid& GridSearch::grid() const { return impl_->grid; }

SearchResult GridSearch::plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                              const SearchParams& params, const SearchLimits& limits) {
  params.validate();
  Impl& im = *impl_;
  im.params = params;
  im.cost.gamma = params.gamma;
  im.cost.mode = params.safety_mode;
  const Clock::time_point t0 = Clock::now();
  im.stop.reset(limits, t0);
  SearchResult res = im.run(start, goal);
  // Planning time: the search and its post-processing; the figures are reporting, not planning.
  res.planning_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (res.solved())
    res.metrics = computePathMetrics(im.grid, res.waypoints, im.cost.gamma, im.clearance);
  return res;
}

}  // namespace skyplan
