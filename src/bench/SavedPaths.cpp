#include "SavedPaths.h"

#include "skyplan/io/SceneFile.h"

#include <cctype>

namespace skyplan {
namespace planbench {

std::string safeName(const std::string& name) {
  std::string out;
  for (char c : name)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c
                                                                                           : '_';
  return out.empty() ? std::string("planbench") : out;
}

void writeSavedPaths(const std::string& path, const BenchmarkConfig& config, const UrbanMap& map,
                     const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     const std::vector<PlannerResult>& results) {
  std::vector<ScenePath> paths;
  auto add = [&](const PlannerResult& p, const RunFigures& r) {
    ScenePath sp;
    sp.planner = p.label;
    sp.status = "solved";
    sp.waypoints = r.waypoints;
    sp.metrics = r.metrics;
    sp.planning_seconds = r.time;
    sp.expansions = r.expansions;
    sp.los_checks = r.los_checks;
    paths.push_back(std::move(sp));
  };
  for (const auto& p : results) {
    const RunFigures* best = nullptr;
    for (const auto& r : p.runs) {
      if (!r.solved) continue;
      if (config.benchmark.save_paths == SavePaths::All) add(p, r);
      else if (!best || r.metrics.flight_cost < best->metrics.flight_cost) best = &r;
    }
    if (best) add(p, *best);
  }
  writeScene(path, map, config.file, start, goal, paths);
}

}  // namespace planbench
}  // namespace skyplan
