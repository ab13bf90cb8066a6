#pragma once
// Private to the bench area: the output file names and the saved paths (save_paths).
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/map/UrbanMap.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace skyplan {
namespace planbench {

/// `name` as a file name: characters other than letters, digits, '-', '_' and '.' become '_'
/// ("planbench" for an empty name).
std::string safeName(const std::string& name);

/// save_paths: every solved run (all) or each planner's cheapest one (shortest) as a scene file.
void writeSavedPaths(const std::string& path, const BenchmarkConfig& config, const UrbanMap& map,
                     const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     const std::vector<PlannerResult>& results);

}  // namespace planbench
}  // namespace skyplan
