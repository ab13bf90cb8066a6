#pragma once
/// \file ImprovedAStar.h
/// The paper's improved A* as an OMPL planner.
///
/// Chen et al., "Three-dimensional path planning of UAV in complex urban environment": A* on the
/// 26-connected voxel grid with the adaptive priority F(n) = alpha(n) G(n) + beta(n) H(n) +
/// gamma S(n) (alpha(n) = min(alpha^(1 - H/D), alpha_max), beta(n) = max(beta^(H/D), beta_min)),
/// line-of-sight expansion (Lazy Theta* by default) and cost-aware shortcutting. Fast and
/// near-optimal; the priority is not admissible, so the path is not guaranteed optimal.
/// Defaults (the paper's): alpha = beta = 1.5, alpha_max = 1.5, beta_min = 1, gamma from the
/// objective, line_of_sight = lazy, shortcut = true, refine = false, stride = 1. skyplan's fast
/// preset (SearchParams::fast()): alpha_max = 1, beta = beta_min = 1.2, refine = true, stride = 2
/// — under a millisecond instead of about 0.2 s on data/city25.cfg, and a cheaper path; precise():
/// the same with beta = beta_min = 1.1 (README, search figures). All parameters: GridPlanner.h;
/// this planner also declares `preset` (`paper`, `fast`, `precise`), which sets every search
/// parameter to that preset's at once (gamma and los_backend stay); its value reads `custom` once
/// another parameter departs from it. planbench applies an instance's `preset` before its other
/// keys, so `improved_astar.preset=fast` with `improved_astar.beta=1.25` is the fast preset with
/// beta 1.25 in either order.

#include "skyplan/ompl/GridPlanner.h"

#include <string>

namespace skyplan {

class ImprovedAStar : public GridPlanner {
 public:
  explicit ImprovedAStar(const ompl::base::SpaceInformationPtr& si);
  /// paper | fast | precise (SearchParams::improved / fast / precise); else ompl::Exception.
  void setPreset(const std::string& name);
  /// The preset the search parameters equal, else "custom".
  std::string getPreset() const;
};

}  // namespace skyplan
