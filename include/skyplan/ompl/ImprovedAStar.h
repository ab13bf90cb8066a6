#pragma once
/// \file ImprovedAStar.h
/// The paper's improved A* as an OMPL planner.
///
/// Chen et al., "Three-dimensional path planning of UAV in complex urban environment": A* on the
/// 26-connected voxel grid with the adaptive priority F(n) = alpha(n) G(n) + beta(n) H(n) +
/// gamma S(n) (alpha(n) = min(alpha^(1 - H/D), alpha_max), beta(n) = max(beta^(H/D), beta_min)),
/// line-of-sight expansion (Lazy Theta* by default) and cost-aware shortcutting. Fast and
/// near-optimal; the priority is not admissible, so the path is not guaranteed optimal.
///
/// Default: skyplan's fast preset (`preset` = `fast`, SearchParams::fast()): alpha_max = 1,
/// beta = beta_min = 1.2, refine = true, stride = 2, line_of_sight = lazy, shortcut = true: the
/// paper's weights flood the map (seconds of search on data/delft.cfg, where the fast preset
/// takes about a millisecond and finds a slightly cheaper path; docs/results.md, "Search core"). The paper's
/// configuration is one setting away: `preset` = `paper` (setPreset("paper"),
/// SearchParams::paper(): alpha = beta = 1.5, alpha_max = 1.5, beta_min = 1, lazy line of sight,
/// shortcut, refine = false, stride = 1); planbench's shipped configs name it explicitly for
/// each instance that means it. `precise`: the fast preset with beta = beta_min = 1.1. gamma
/// comes from the objective in every preset. All parameters: GridPlanner.h; `preset` sets every
/// search parameter to that preset's at once (gamma and los_backend stay); its value reads
/// `custom` once another parameter departs from it. planbench applies an instance's `preset`
/// before its other keys, so `improved_astar.preset=paper` with `improved_astar.refine=1` is the
/// paper's configuration with the refinement in either order.

#include "skyplan/ompl/GridPlanner.h"

#include <string>

namespace skyplan {

class ImprovedAStar : public GridPlanner {
 public:
  explicit ImprovedAStar(const ompl::base::SpaceInformationPtr& si);
  /// paper | fast | precise (SearchParams::paper / fast / precise); else ompl::Exception.
  void setPreset(const std::string& name);
  /// The preset the search parameters equal, else "custom".
  std::string getPreset() const;
};

}  // namespace skyplan
