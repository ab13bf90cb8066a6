#pragma once
/// \file GridPlanner.h
/// The common OMPL face of skyplan's grid planners (ImprovedAStar, GridAStar): an
/// ompl::base::Planner around one GridSearch (docs/method.md §3). Construct it from a
/// SpaceInformationPtr alone, so SimpleSetup, tools::Benchmark::addPlanner, a PlannerAllocator
/// and MoveIt's registerPlannerAllocator all work.
///
/// Two modes, chosen in setup():
/// - **Map mode**: the space information's validity checker is a skyplan::OctoMapValidityChecker.
///   The planner searches that checker's map directly (its voxel grid, safety buffer and exact
///   segment routine): fast.
/// - **Fallback mode**: any other 2D or 3D RealVectorStateSpace problem. The bounds are
///   discretised at `resolution` (0 = automatic: the longest side / 100, coarsened by 1.25x steps to at most
///   250 000 cells); every cell centre is tested once with si->isValid (obstacle when invalid),
///   line-of-sight jumps are tested with si->checkMotion, and there is no safety buffer. This is
///   slower (one validity call per cell before the first search, cached across solves until
///   clear()), but it works on problems skyplan did not build.
///
/// In both modes every segment of the found path is finally checked with si->checkMotion (e.g.
/// the FclMotionValidator with a UAV radius). A failing segment blocks the cell of its first
/// contact in a private copy of the grid and the search runs again, until the path is valid, the
/// termination condition fires, or no path is left.
///
/// The algorithm is the planner's, by name (SearchParams::algorithm, algorithm()): ImprovedAStar
/// runs SearchAlgorithm::ImprovedAStar, GridAStar SearchAlgorithm::TraditionalAStar; no
/// parameter changes it. Both declare the same parameters. The traditional A* has
/// alpha = beta = 1: GridAStar does not read `alpha`, `beta`, `alpha_max` and `beta_min`, and its
/// improved-only switches must keep their values (`adaptive_weights` 0, `line_of_sight` off,
/// `stride` 1), else solve() throws ompl::Exception naming the contradiction
/// (SearchParams::validate).
///
/// Parameters (declareParam; set with params().setParam or a Benchmark / MoveIt config):
/// - `alpha`, `beta` (>= 1, paper 1.5): alpha0 and beta0 of eqs. (2)-(3).
/// - `alpha_max` (>= 1), `beta_min` (> 0): the caps of alpha(n) and beta(n).
/// - `adaptive_weights` (bool): false gives F = G + gamma S + H.
/// - `gamma` (>= 0; < 0 = from the problem's objective: a SafetyCostObjective's gamma, 0 for any
///   other objective, e.g. path length): weight of the safety cost.
/// - `line_of_sight` (`off`, `lazy`, `eager`): Lazy Theta* or Theta* expansion (3.2.4).
/// - `shortcut` (bool): the cost-aware post-processing of Fig. 3 e-f.
/// - `refine` (bool; off in GridAStar and the paper preset, on in ImprovedAStar's default fast
///   preset): skyplan's waypoint refinement after the shortcut
///   (skyplan/search/PathRefinement.h).
/// - `stride` (1 or 2; ImprovedAStar's default fast preset 2, else 1): search every cell, or the lattice of every other cell
///   (SearchParams::stride). SearchParams::fast() is alpha_max = 1, beta = beta_min = 1.2,
///   refine = 1, stride = 2; SearchParams::precise() the same with beta = beta_min = 1.1.
/// - `heuristic` (`euclidean`, `octile`), `safety_mode` (`per_metre`, `per_node`).
/// - `los_backend` (`voxel`, `fcl`): exact voxel walk or FCL swept sphere (map mode; the FCL
///   radius is the installed FclMotionValidator's, else 0). Fallback mode always uses checkMotion.
/// - `resolution` (metres, fallback mode; 0 = automatic).
///
/// Status: EXACT_SOLUTION; TIMEOUT when the termination condition fired; INVALID_START /
/// INVALID_GOAL for a start / goal that is invalid, outside the bounds or (fallback) in a cell
/// whose centre is invalid; UNRECOGNIZED_GOAL_TYPE for a goal that cannot be sampled; ABORT (or
/// INFEASIBLE, OMPL >= 1.6) when no path exists. The solution's cost is the problem objective's
/// cost of the returned path. The state space must be a RealVectorStateSpace of dimension 2 or 3
/// (map mode: 3); anything else throws ompl::Exception from setup().
///
/// Progress properties: `best cost REAL`, `expanded nodes INTEGER`, `line-of-sight checks INTEGER`.

#include "skyplan/search/GridSearch.h"
#include "skyplan/search/SearchTypes.h"

#include <ompl/base/Planner.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace skyplan {

class OctoMapValidityChecker;
class FclSegmentChecker;

class GridPlanner : public ompl::base::Planner {
 public:
  ~GridPlanner() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  // ---- parameters (each setter validates its value and throws ompl::Exception if bad) ----
  void setAlpha(double v);
  double getAlpha() const { return params_.alpha0; }
  void setBeta(double v);
  double getBeta() const { return params_.beta0; }
  void setAlphaMax(double v);
  double getAlphaMax() const { return params_.alpha_max; }
  void setBetaMin(double v);
  double getBetaMin() const { return params_.beta_min; }
  /// < 0: take gamma from the problem's objective (the default).
  void setGamma(double v);
  double getGamma() const { return gamma_; }
  void setAdaptiveWeights(bool v) { params_.adaptive_weights = v; }
  bool getAdaptiveWeights() const { return params_.adaptive_weights; }
  void setLineOfSight(const std::string& mode);  ///< off | lazy | eager
  std::string getLineOfSight() const;
  void setShortcut(bool v) { params_.shortcut = v; }
  bool getShortcut() const { return params_.shortcut; }
  void setRefine(bool v) { params_.refine = v; }
  bool getRefine() const { return params_.refine; }
  void setStride(int v);  ///< 1 | 2
  int getStride() const { return params_.stride; }
  void setHeuristic(const std::string& h);  ///< euclidean | octile
  std::string getHeuristic() const;
  void setSafetyMode(const std::string& m);  ///< per_metre | per_node
  std::string getSafetyMode() const;
  void setLosBackend(const std::string& b);  ///< voxel | fcl
  std::string getLosBackend() const { return los_backend_; }
  void setResolution(double metres);  ///< fallback mode; 0 = automatic
  double getResolution() const { return resolution_; }

  /// The search parameters as they will be used (gamma resolved once setup() has run).
  const SearchParams& searchParams() const { return params_; }
  /// The planner's algorithm (fixed at construction).
  SearchAlgorithm algorithm() const { return params_.algorithm; }
  /// Result of the last search run by solve() (figures, expansions, line-of-sight checks). Its
  /// min_clearance is not computed (infinity): sampling the distance field along the path is
  /// reporting, not planning, and on a short path it costs more than the search itself.
  /// computePathMetrics() with the validity checker's distanceField() gives it.
  const SearchResult& lastResult() const { return last_; }
  /// True when setup() found a skyplan map (map mode), false for the fallback.
  bool usesMap() const { return map_mode_; }

 protected:
  GridPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& name,
              const SearchParams& defaults);
  /// Replaces every search parameter (the planner's gamma and LOS backend stay); `p` must name
  /// the planner's algorithm (ompl::Exception otherwise).
  void setSearchParams(const SearchParams& p);

 private:
  struct Impl;
  void declareParams();
  // The two modes of setup().
  void setupMapMode(const OctoMapValidityChecker& checker);
  void setupFallbackMode();
  std::shared_ptr<const FclSegmentChecker> fclCheckerFor(const OctoMapValidityChecker& checker) const;
  void ensureObjective();
  double resolvedGamma() const;
  // The steps of solve(); a step that ends the call returns its status.
  std::optional<ompl::base::PlannerStatus> readQuery(const ompl::base::PlannerTerminationCondition& ptc);
  std::optional<ompl::base::PlannerStatus> prepareGrid(const ompl::base::PlannerTerminationCondition& ptc);
  ompl::base::PlannerStatus searchStarts(const ompl::base::PlannerTerminationCondition& ptc);
  SearchResult searchAndRepair(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                               const SearchParams& params, const SearchLimits& limits,
                               const ompl::base::PlannerTerminationCondition& ptc);
  void copyGridForRepairs();
  void keepIfCheaper(const std::vector<Eigen::Vector3d>& waypoints);
  ompl::base::PlannerStatus publish(ompl::base::PlannerStatus status);

  SearchParams params_;
  double gamma_ = -1.0;
  std::string los_backend_ = "voxel";
  double resolution_ = 0.0;
  bool map_mode_ = false;
  SearchResult last_;
  std::atomic<double> best_cost_;
  std::atomic<unsigned long long> expansions_{0}, los_checks_{0};
  std::unique_ptr<Impl> impl_;
};

}  // namespace skyplan
