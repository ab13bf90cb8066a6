#include "skyplan/ompl/GridPlanner.h"

#include "FallbackGrid.h"
#include "OmplConversions.h"
#include "PathRepair.h"

#include "skyplan/ompl/FclMotionValidator.h"
#include "skyplan/ompl/FclSegmentChecker.h"
#include "skyplan/ompl/OctoMapValidityChecker.h"
#include "skyplan/ompl/SafetyCostObjective.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace skyplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

ob::PlannerStatus noPathStatus() {
#if OMPL_VERSION_VALUE >= 1006000
  return ob::PlannerStatus::INFEASIBLE;
#else
  return ob::PlannerStatus::ABORT;
#endif
}

ob::PlannerStatus toPlannerStatus(SearchStatus s) {
  switch (s) {
    case SearchStatus::Solved: return ob::PlannerStatus::EXACT_SOLUTION;
    case SearchStatus::InvalidStart: return ob::PlannerStatus::INVALID_START;
    case SearchStatus::InvalidGoal: return ob::PlannerStatus::INVALID_GOAL;
    case SearchStatus::NoPath: return noPathStatus();
    case SearchStatus::Timeout:
    case SearchStatus::Cancelled: return ob::PlannerStatus::TIMEOUT;
  }
  return ob::PlannerStatus::ABORT;
}

void requireFiniteAtLeast(const std::string& who, const char* name, double v, double lo) {
  if (!std::isfinite(v) || v < lo) {
    std::ostringstream os;
    os << "parameter '" << name << "' must be a finite number >= " << lo << ", got " << v;
    throw ompl::Exception(who, os.str());
  }
}

}  // namespace

struct GridPlanner::Impl {
  unsigned int dim = 3;
  // Map mode.
  std::shared_ptr<const UrbanMap> map;
  std::shared_ptr<const FclSegmentChecker> fcl;
  // Fallback mode, and the repaired copy of a map's grid.
  std::unique_ptr<VoxelGrid> own_grid;
  bool own_grid_is_copy = false;
  std::unique_ptr<FallbackGrid> fallback;  // fallback mode: the discretisation and its line of sight
  std::unique_ptr<SegmentChecker> repaired_checker;
  const VoxelGrid* grid = nullptr;
  std::unique_ptr<GridSearch> search;
  // Map mode with a repaired copy: the search on the map itself, kept for clear() to take back
  // (no setup() work, and no new search, inside the next timed solve()).
  std::unique_ptr<GridSearch> map_search;
  // The query, kept across solve() calls until clear().
  std::vector<ob::State*> starts;
  std::size_t planned_starts = 0;
  ob::State* goal = nullptr;
  std::shared_ptr<og::PathGeometric> best;
  ob::Cost best_cost{std::numeric_limits<double>::infinity()};

  void freeQuery(const ob::SpaceInformationPtr& si) {
    for (ob::State* s : starts) si->freeState(s);
    starts.clear();
    planned_starts = 0;
    if (goal != nullptr) si->freeState(goal);
    goal = nullptr;
    best.reset();
    best_cost = ob::Cost(std::numeric_limits<double>::infinity());
  }
};

GridPlanner::GridPlanner(const ob::SpaceInformationPtr& si, const std::string& name,
                         const SearchParams& defaults)
    : ob::Planner(si, name), params_(defaults), impl_(new Impl) {
  best_cost_.store(std::numeric_limits<double>::infinity());
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = true;
  specs_.directed = true;
  specs_.multithreaded = false;
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  declareParams();
  addPlannerProgressProperty("best cost REAL", [this] {
    std::ostringstream os;
    os << std::setprecision(17) << best_cost_.load();
    return os.str();
  });
  addPlannerProgressProperty("expanded nodes INTEGER",
                             [this] { return std::to_string(expansions_.load()); });
  addPlannerProgressProperty("line-of-sight checks INTEGER",
                             [this] { return std::to_string(los_checks_.load()); });
}

GridPlanner::~GridPlanner() {
  if (impl_) impl_->freeQuery(si_);
}

void GridPlanner::declareParams() {
  declareParam<double>("alpha", this, &GridPlanner::setAlpha, &GridPlanner::getAlpha, "1.:0.1:5.");
  declareParam<double>("beta", this, &GridPlanner::setBeta, &GridPlanner::getBeta, "1.:0.1:5.");
  declareParam<double>("alpha_max", this, &GridPlanner::setAlphaMax, &GridPlanner::getAlphaMax,
                       "1.:0.1:5.");
  declareParam<double>("beta_min", this, &GridPlanner::setBetaMin, &GridPlanner::getBetaMin,
                       "0.1:0.1:5.");
  declareParam<double>("gamma", this, &GridPlanner::setGamma, &GridPlanner::getGamma, "-1.:0.1:10.");
  declareParam<bool>("adaptive_weights", this, &GridPlanner::setAdaptiveWeights,
                     &GridPlanner::getAdaptiveWeights, "0,1");
  declareParam<std::string>("line_of_sight", this, &GridPlanner::setLineOfSight,
                            &GridPlanner::getLineOfSight);
  declareParam<bool>("shortcut", this, &GridPlanner::setShortcut, &GridPlanner::getShortcut, "0,1");
  declareParam<bool>("refine", this, &GridPlanner::setRefine, &GridPlanner::getRefine, "0,1");
  declareParam<int>("stride", this, &GridPlanner::setStride, &GridPlanner::getStride, "1:1:2");
  declareParam<std::string>("heuristic", this, &GridPlanner::setHeuristic,
                            &GridPlanner::getHeuristic);
  declareParam<std::string>("safety_mode", this, &GridPlanner::setSafetyMode,
                            &GridPlanner::getSafetyMode);
  declareParam<std::string>("los_backend", this, &GridPlanner::setLosBackend,
                            &GridPlanner::getLosBackend);
  declareParam<double>("resolution", this, &GridPlanner::setResolution, &GridPlanner::getResolution,
                       "0.:0.1:100.");
}

// ---- parameters ----

void GridPlanner::setSearchParams(const SearchParams& p) {
  if (p.algorithm != params_.algorithm)
    throw ompl::Exception(getName(), std::string("runs the ") + toString(params_.algorithm) +
                                         " algorithm, not " + toString(p.algorithm));
  params_ = p;
}

void GridPlanner::setAlpha(double v) {
  requireFiniteAtLeast(getName(), "alpha", v, 1.0);
  params_.alpha0 = v;
}
void GridPlanner::setBeta(double v) {
  requireFiniteAtLeast(getName(), "beta", v, 1.0);
  params_.beta0 = v;
}
void GridPlanner::setAlphaMax(double v) {
  requireFiniteAtLeast(getName(), "alpha_max", v, 1.0);
  params_.alpha_max = v;
}
void GridPlanner::setBetaMin(double v) {
  if (!std::isfinite(v) || v <= 0.0)
    throw ompl::Exception(getName(), "parameter 'beta_min' must be a finite number > 0, got " +
                                         ompl::toString(v));
  params_.beta_min = v;
}
void GridPlanner::setStride(int v) {
  if (v != 1 && v != 2)
    throw ompl::Exception(getName(), "parameter 'stride' must be 1 (every cell) or 2 (every other "
                                     "cell), got " + std::to_string(v));
  params_.stride = v;
}
void GridPlanner::setGamma(double v) {
  if (!std::isfinite(v))
    throw ompl::Exception(getName(), "parameter 'gamma' must be finite (< 0: from the objective)");
  gamma_ = v;
}
void GridPlanner::setLineOfSight(const std::string& mode) {
  if (mode == "off") params_.line_of_sight = LineOfSightMode::Off;
  else if (mode == "lazy") params_.line_of_sight = LineOfSightMode::Lazy;
  else if (mode == "eager") params_.line_of_sight = LineOfSightMode::Eager;
  else
    throw ompl::Exception(getName(), "parameter 'line_of_sight' must be off, lazy or eager, got '" +
                                         mode + "'");
}
std::string GridPlanner::getLineOfSight() const {
  switch (params_.line_of_sight) {
    case LineOfSightMode::Off: return "off";
    case LineOfSightMode::Lazy: return "lazy";
    case LineOfSightMode::Eager: return "eager";
  }
  return "lazy";
}
void GridPlanner::setHeuristic(const std::string& h) {
  if (h == "euclidean") params_.heuristic = HeuristicType::Euclidean;
  else if (h == "octile") params_.heuristic = HeuristicType::Octile;
  else
    throw ompl::Exception(getName(),
                          "parameter 'heuristic' must be euclidean or octile, got '" + h + "'");
}
std::string GridPlanner::getHeuristic() const {
  return params_.heuristic == HeuristicType::Octile ? "octile" : "euclidean";
}
void GridPlanner::setSafetyMode(const std::string& m) {
  if (m == "per_metre") params_.safety_mode = SafetyCostMode::PerMetre;
  else if (m == "per_node") params_.safety_mode = SafetyCostMode::PerNode;
  else
    throw ompl::Exception(getName(),
                          "parameter 'safety_mode' must be per_metre or per_node, got '" + m + "'");
}
std::string GridPlanner::getSafetyMode() const {
  return params_.safety_mode == SafetyCostMode::PerNode ? "per_node" : "per_metre";
}
void GridPlanner::setLosBackend(const std::string& b) {
  if (b != "voxel" && b != "fcl")
    throw ompl::Exception(getName(), "parameter 'los_backend' must be voxel or fcl, got '" + b + "'");
  if (b != los_backend_) {
    los_backend_ = b;
    if (setup_) setup_ = false;  // the next solve() re-selects the backend
  }
}
void GridPlanner::setResolution(double metres) {
  requireFiniteAtLeast(getName(), "resolution", metres, 0.0);
  if (metres != resolution_) {
    resolution_ = metres;
    if (!map_mode_ && impl_->own_grid) {  // the fallback grid must be rebuilt
      impl_->search.reset();
      impl_->repaired_checker.reset();
      impl_->own_grid.reset();
      impl_->grid = nullptr;
    }
  }
}

double GridPlanner::resolvedGamma() const {
  if (gamma_ >= 0.0) return gamma_;
  const auto& opt = pdef_ ? pdef_->getOptimizationObjective() : ob::OptimizationObjectivePtr();
  if (const auto* sc = dynamic_cast<const SafetyCostObjective*>(opt.get())) return sc->gamma();
  if (opt) return 0.0;  // another objective (path length, ...): the buffer costs nothing there
  return 1.0;
}

// ---- setup / clear ----

void GridPlanner::setup() {
  ob::Planner::setup();
  const ob::RealVectorStateSpace* space = detail::requireRealVector(si_.get(), getName());
  impl_->dim = space->getDimension();
  const auto* checker =
      dynamic_cast<const OctoMapValidityChecker*>(si_->getStateValidityChecker().get());
  if (checker != nullptr && impl_->dim == 3) setupMapMode(*checker);
  else setupFallbackMode();
  ensureObjective();
}

void GridPlanner::setupMapMode(const OctoMapValidityChecker& checker) {
  Impl& m = *impl_;
  // A new map, a switch from the fallback, a repaired copy or no search yet: a new search on
  // the checker's map itself.
  if (m.map != checker.map() || !map_mode_ || m.own_grid || !m.search) {
    m.map = checker.map();
    m.repaired_checker.reset();
    m.own_grid.reset();
    m.own_grid_is_copy = false;
    m.grid = &m.map->grid;
    m.search = std::make_unique<GridSearch>(*m.grid);
    m.map_search.reset();
  }
  m.fallback.reset();
  m.fcl = fclCheckerFor(checker);
  m.search->setSegmentChecker(m.fcl.get());
  map_mode_ = true;
}

std::shared_ptr<const FclSegmentChecker> GridPlanner::fclCheckerFor(
    const OctoMapValidityChecker& checker) const {
  // los_backend = fcl: the installed FclMotionValidator's checker when it is on this map (its
  // UAV radius), else one of radius 0; voxel: none (the search's exact voxel walk).
  if (los_backend_ != "fcl") return nullptr;
  const auto* mv = dynamic_cast<const FclMotionValidator*>(si_->getMotionValidator().get());
  if (mv != nullptr && mv->checker()->map() == impl_->map) return mv->checker();
  return std::make_shared<const FclSegmentChecker>(impl_->map, checker.localOcTree(), 0.0);
}

void GridPlanner::setupFallbackMode() {
  Impl& m = *impl_;
  if (map_mode_) {  // switching from a map to the fallback: drop everything of the map
    m.search.reset();
    m.map_search.reset();
    m.repaired_checker.reset();
    m.own_grid.reset();
    m.own_grid_is_copy = false;
    m.grid = nullptr;
    m.map.reset();
    m.fcl.reset();
  }
  m.fallback = std::make_unique<FallbackGrid>(si_.get(), m.dim);
  if (m.search) m.search->setSegmentChecker(m.fallback->segmentChecker());
  map_mode_ = false;
}

void GridPlanner::ensureObjective() {
  if (!pdef_ || pdef_->hasOptimizationObjective()) return;
  if (map_mode_)
    pdef_->setOptimizationObjective(
        std::make_shared<SafetyCostObjective>(si_, impl_->map, gamma_ >= 0.0 ? gamma_ : 1.0));
  else
    pdef_->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si_));
}

void GridPlanner::clear() {
  ob::Planner::clear();  // resets pis_: the start and goal states are read again
  impl_->freeQuery(si_);
  if (impl_->own_grid_is_copy && map_mode_ && impl_->map_search && impl_->map) {
    // Drop the repairs and go back to the search on the map: setup() need not run again.
    impl_->search = std::move(impl_->map_search);
    impl_->search->setSegmentChecker(impl_->fcl.get());
    impl_->repaired_checker.reset();
    impl_->own_grid.reset();
    impl_->own_grid_is_copy = false;
    impl_->grid = &impl_->map->grid;
  } else if (impl_->own_grid_is_copy || !map_mode_) {  // drop repairs and the fallback grid
    impl_->map_search.reset();
    impl_->search.reset();
    impl_->repaired_checker.reset();
    impl_->own_grid.reset();
    impl_->own_grid_is_copy = false;
    impl_->grid = nullptr;
    if (map_mode_) setup_ = false;  // rebuilds the search on the map at the next solve
  }
  last_ = SearchResult{};
  best_cost_.store(std::numeric_limits<double>::infinity());
  expansions_.store(0);
  los_checks_.store(0);
}

// ---- solve ----

ob::PlannerStatus GridPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  if (!setup_) setup();
  if (!pdef_) throw ompl::Exception(getName(), "no problem definition set");
  ensureObjective();
  if (const auto failed = readQuery(ptc)) return *failed;    // 1) the start and goal states
  if (const auto failed = prepareGrid(ptc)) return *failed;  // 2) the map's grid or the fallback's
  const ob::PlannerStatus status = searchStarts(ptc);        // 3) search and repair, each start
  return publish(status);                                    // 4) the cheapest path, if any
}

std::optional<ob::PlannerStatus> GridPlanner::readQuery(const ob::PlannerTerminationCondition& ptc) {
  // Start states (all valid ones) and one goal state, kept until clear().
  Impl& m = *impl_;
  if (pdef_->getStartStateCount() == 0) {
    OMPL_ERROR("%s: the problem has no start state", getName().c_str());
    return ob::PlannerStatus(ob::PlannerStatus::INVALID_START);
  }
  const ob::GoalPtr& goal_region = pdef_->getGoal();
  if (!goal_region) {
    OMPL_ERROR("%s: the problem has no goal", getName().c_str());
    return ob::PlannerStatus(ob::PlannerStatus::INVALID_GOAL);
  }
  if (!goal_region->hasType(ob::GOAL_SAMPLEABLE_REGION)) {
    OMPL_ERROR("%s: the goal must be a GoalSampleableRegion (e.g. a GoalState)", getName().c_str());
    return ob::PlannerStatus(ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
  }
  while (const ob::State* st = pis_.nextStart()) m.starts.push_back(si_->cloneState(st));
  if (m.starts.empty()) {
    OMPL_ERROR("%s: no valid start state (outside the bounds or in an obstacle)", getName().c_str());
    return ob::PlannerStatus(ob::PlannerStatus::INVALID_START);
  }
  if (m.goal == nullptr) {
    const ob::State* g = pis_.nextGoal();  // one attempt; a GoalState has exactly one sample
    if (g == nullptr && pis_.haveMoreGoalStates()) g = pis_.nextGoal(ptc);
    if (g == nullptr) {
      if (ptc) return ob::PlannerStatus(ob::PlannerStatus::TIMEOUT);
      OMPL_ERROR("%s: no valid goal state (outside the bounds or in an obstacle)", getName().c_str());
      return ob::PlannerStatus(ob::PlannerStatus::INVALID_GOAL);
    }
    m.goal = si_->cloneState(g);
  }
  return std::nullopt;
}

std::optional<ob::PlannerStatus> GridPlanner::prepareGrid(const ob::PlannerTerminationCondition& ptc) {
  // Map mode: setup() chose the map's grid. Fallback mode: discretise the bounds once (kept,
  // with its repairs, until clear() or a new resolution).
  Impl& m = *impl_;
  if (map_mode_ || m.grid != nullptr) return std::nullopt;
  std::unique_ptr<VoxelGrid> grid = m.fallback->discretise(resolution_, ptc, getName());
  if (!grid) {
    OMPL_INFORM("%s: interrupted while discretising the bounds", getName().c_str());
    return ob::PlannerStatus(ob::PlannerStatus::TIMEOUT);
  }
  m.own_grid = std::move(grid);
  m.own_grid_is_copy = false;
  m.grid = m.own_grid.get();
  m.search = std::make_unique<GridSearch>(*m.grid);
  m.search->setSegmentChecker(m.fallback->segmentChecker());
  return std::nullopt;
}

ob::PlannerStatus GridPlanner::searchStarts(const ob::PlannerTerminationCondition& ptc) {
  // Search from every start not planned yet; keep the cheapest path by the objective.
  Impl& m = *impl_;
  SearchParams params = params_;
  params.gamma = resolvedGamma();
  try {
    params.validate();
  } catch (const std::invalid_argument& e) {
    throw ompl::Exception(getName(), e.what());
  }
  SearchLimits limits;
  limits.cancel = [&ptc] { return ptc(); };
  const Eigen::Vector3d goal = detail::toEigen(m.goal, m.dim);

  ob::PlannerStatus status = m.best ? ob::PlannerStatus(ob::PlannerStatus::EXACT_SOLUTION) : noPathStatus();
  bool first_failure = true;
  for (; m.planned_starts < m.starts.size(); ++m.planned_starts) {
    const Eigen::Vector3d start = detail::toEigen(m.starts[m.planned_starts], m.dim);
    const SearchResult res = searchAndRepair(start, goal, params, limits, ptc);
    last_ = res;
    if (!res.solved()) {
      if (res.status == SearchStatus::Timeout || res.status == SearchStatus::Cancelled) {
        OMPL_INFORM("%s: stopped by the termination condition", getName().c_str());
        if (!m.best) status = ob::PlannerStatus::TIMEOUT;
        break;  // this start is planned again by the next solve()
      }
      OMPL_WARN("%s: %s (%s)", getName().c_str(), toString(res.status), res.message.c_str());
      if (!m.best && first_failure) status = toPlannerStatus(res.status);
      first_failure = false;
      continue;
    }
    keepIfCheaper(res.waypoints);
    status = ob::PlannerStatus::EXACT_SOLUTION;
  }
  return status;
}

SearchResult GridPlanner::searchAndRepair(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                          const SearchParams& params, const SearchLimits& limits,
                                          const ob::PlannerTerminationCondition& ptc) {
  // Search; check every segment with the space information's motion validator; block the cell
  // of the first contact of a failing one (in the planner's own grid) and search again.
  Impl& m = *impl_;
  PathRepair repair(si_.get(), m.dim);
  for (;;) {
    SearchResult res = m.search->plan(start, goal, params, limits);
    expansions_ += res.expansions;
    los_checks_ += res.los_checks;
    if (!res.solved()) return res;
    Eigen::Vector3d hit;
    const std::size_t bad = repair.firstInvalidSegment(res.waypoints, m.grid->resolution(), hit);
    if (bad == 0) return res;
    if (!m.own_grid) {
      // Copying the grid is the one long step here that does not poll the condition: look
      // before it (the path found is invalid, so a stop now returns no path, as a stop in the
      // search would).
      if (ptc) {
        res.status = SearchStatus::Cancelled;
        return res;
      }
      copyGridForRepairs();
    }
    if (!repair.block(*m.own_grid, hit)) {
      res.status = SearchStatus::NoPath;
      res.message = "the path's segment " + std::to_string(bad) +
                    " fails si->checkMotion and cannot be repaired on the grid";
      return res;
    }
  }
}

void GridPlanner::copyGridForRepairs() {
  // Map mode keeps the search on the map for clear() to take back (no setup() work, and no new
  // search, inside the next timed solve()).
  Impl& m = *impl_;
  m.own_grid = std::make_unique<VoxelGrid>(*m.grid);
  m.own_grid_is_copy = true;
  m.grid = m.own_grid.get();
  if (map_mode_) m.map_search = std::move(m.search);
  m.search = std::make_unique<GridSearch>(*m.grid);
  if (map_mode_) {
    m.repaired_checker = PathRepair::repairedChecker(*m.grid, m.fcl.get());
    m.search->setSegmentChecker(m.repaired_checker.get());
  } else {
    m.search->setSegmentChecker(m.fallback->segmentChecker());
  }
}

void GridPlanner::keepIfCheaper(const std::vector<Eigen::Vector3d>& waypoints) {
  Impl& m = *impl_;
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (const Eigen::Vector3d& w : waypoints) {
    ob::State* s = si_->allocState();
    detail::fromEigen(w, s, m.dim);
    path->append(s);
    si_->freeState(s);
  }
  const ob::OptimizationObjectivePtr& opt = pdef_->getOptimizationObjective();
  const ob::Cost cost = path->cost(opt);
  if (!m.best || opt->isCostBetterThan(cost, m.best_cost)) {
    m.best = path;
    m.best_cost = cost;
    best_cost_.store(cost.value());
  }
}

ob::PlannerStatus GridPlanner::publish(ob::PlannerStatus status) {
  // The best path of this query (this solve's or an earlier one's) goes to the problem.
  const Impl& m = *impl_;
  if (!m.best) return status;
  const ob::OptimizationObjectivePtr& opt = pdef_->getOptimizationObjective();
  ob::PlannerSolution sol(m.best);
  sol.setPlannerName(getName());
  sol.setOptimized(opt, m.best_cost, opt->isSatisfied(m.best_cost));
  pdef_->addSolutionPath(sol);
  return {true, false};
}

void GridPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  const Impl& m = *impl_;
  data.properties["expanded nodes INTEGER"] = std::to_string(expansions_.load());
  data.properties["line-of-sight checks INTEGER"] = std::to_string(los_checks_.load());
  if (!m.best) {  // no path: the query only
    for (const ob::State* s : m.starts) data.addStartVertex(ob::PlannerDataVertex(s));
    if (m.goal != nullptr) data.addGoalVertex(ob::PlannerDataVertex(m.goal));
    return;
  }
  // The path: its first state is the start vertex, its last the goal vertex.
  const auto& states = m.best->getStates();
  const ob::OptimizationObjectivePtr& opt = pdef_->getOptimizationObjective();
  for (std::size_t i = 1; i < states.size(); ++i) {
    const ob::PlannerDataVertex a(states[i - 1]), b(states[i]);
    if (i == 1) data.addStartVertex(a);
    if (i + 1 == states.size()) data.addGoalVertex(b);
    data.addEdge(a, b, ob::PlannerDataEdge(),
                 opt ? opt->motionCost(states[i - 1], states[i])
                     : ob::Cost(si_->distance(states[i - 1], states[i])));
  }
}
}  // namespace skyplan
