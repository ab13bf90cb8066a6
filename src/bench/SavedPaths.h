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

/// One kept run: its planner and the run's index in PlannerResult::runs.
struct KeptRun {
  const PlannerResult* planner = nullptr;
  std::size_t run = 0;
};

/// The runs whose paths are kept, planner by planner: every solved run (`all`) or each planner's
/// solved run of lowest flight cost (`shortest`, and for `none`: what export_paths exports then).
std::vector<KeptRun> keptRuns(SavePaths mode, const std::vector<PlannerResult>& results);

/// The mission file of a kept run: `<planner>_<run>.<ext>` (planner label as safeName, run from
/// 1) in `folder`.
std::string exportedPathName(const std::string& folder, const std::string& planner_label,
                             std::size_t run, ExportFormat format);

/// export_paths: each kept run's path as a mission (MissionExport.h) in every listed format, with
/// the trajectory under the config's [vehicle] limits (leg speeds, .csv samples), into `folder`
/// (created). Appends the files written to `written` and a message per trajectory that is not
/// collision free to `warnings`. Throws ExportError / GeoError / OutputError.
void writeExportedPaths(const std::string& folder, const BenchmarkConfig& config,
                        const std::string& experiment, const UrbanMap& map,
                        const std::vector<PlannerResult>& results,
                        std::vector<std::string>& written, std::vector<std::string>& warnings);

/// save_paths: every solved run (all) or each planner's cheapest one (shortest) as a scene file.
void writeSavedPaths(const std::string& path, const BenchmarkConfig& config, const UrbanMap& map,
                     const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     const std::vector<PlannerResult>& results);

}  // namespace planbench
}  // namespace skyplan
