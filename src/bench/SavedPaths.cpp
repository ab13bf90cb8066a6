#include "SavedPaths.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/io/SceneFile.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/source/MapMission.h"
#include "skyplan/trajectory/Trajectory.h"

#include <cctype>
#include <filesystem>
#include <sstream>

namespace skyplan {
namespace planbench {

std::string safeName(const std::string& name) {
  std::string out;
  for (char c : name)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c
                                                                                           : '_';
  return out.empty() ? std::string("planbench") : out;
}

std::vector<KeptRun> keptRuns(SavePaths mode, const std::vector<PlannerResult>& results) {
  std::vector<KeptRun> kept;
  for (const auto& p : results) {
    const RunFigures* best = nullptr;
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < p.runs.size(); ++i) {
      const RunFigures& r = p.runs[i];
      if (!r.solved) continue;
      if (mode == SavePaths::All) kept.push_back({&p, i});
      else if (!best || r.metrics.flight_cost < best->metrics.flight_cost) {
        best = &r;
        best_i = i;
      }
    }
    if (best) kept.push_back({&p, best_i});
  }
  return kept;
}

std::string exportedPathName(const std::string& folder, const std::string& planner_label,
                             std::size_t run, ExportFormat format) {
  return (std::filesystem::path(folder) /
          (safeName(planner_label) + "_" + std::to_string(run + 1) + extensionOf(format)))
      .string();
}

void writeExportedPaths(const std::string& folder, const BenchmarkConfig& config,
                        const std::string& experiment, const UrbanMap& map,
                        const std::vector<PlannerResult>& results,
                        std::vector<std::string>& written, std::vector<std::string>& warnings) {
  const std::vector<KeptRun> kept = keptRuns(config.benchmark.save_paths, results);
  if (kept.empty() || config.benchmark.export_paths.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw OutputError(folder + ": cannot create the folder: " + ec.message());
  const VehicleLimits limits = vehicleLimits(config.vehicle);
  const DistanceField clearance(map.grid);  // once, for every trajectory on this map
  for (const KeptRun& k : kept) {
    const RunFigures& r = k.planner->runs[k.run];
    const std::string label = k.planner->label + " run " + std::to_string(k.run + 1);
    const Trajectory trajectory = planTrajectory(r.waypoints, limits, map.grid, clearance);
    if (!trajectory.collision_free) {
      std::ostringstream w;
      w << "the trajectory of " << label << " is not collision free at uav_radius "
        << limits.uav_radius << " m (its exported mission flies it)";
      warnings.push_back(w.str());
    }
    const Mission mission =
        missionOf(map, r.waypoints, &trajectory, MissionAltitude::Home, experiment + " " + label);
    for (const ExportFormat f : config.benchmark.export_paths) {
      const std::string file = exportedPathName(folder, k.planner->label, k.run, f);
      writeMission(mission, file);
      written.push_back(file);
    }
  }
}

void writeSavedPaths(const std::string& path, const BenchmarkConfig& config, const UrbanMap& map,
                     const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     const std::vector<PlannerResult>& results) {
  std::vector<ScenePath> paths;
  for (const KeptRun& k : keptRuns(config.benchmark.save_paths, results)) {
    const RunFigures& r = k.planner->runs[k.run];
    ScenePath sp;
    sp.planner = k.planner->label;
    sp.status = "solved";
    sp.waypoints = r.waypoints;
    sp.metrics = r.metrics;
    sp.planning_seconds = r.time;
    sp.expansions = r.expansions;
    sp.los_checks = r.los_checks;
    paths.push_back(std::move(sp));
  }
  writeScene(path, map, config.file, start, goal, paths);
}

}  // namespace planbench
}  // namespace skyplan
