#include "Statistics.h"

#include "skyplan/config/Numbers.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skyplan {

std::vector<PlannerSummary> summarize(const std::vector<PlannerResult>& planners) {
  std::vector<PlannerSummary> out;
  for (const auto& p : planners) {
    PlannerSummary s;
    s.type = p.type;
    s.label = p.label;
    s.runs = p.runs.size();
    std::vector<double> times, costs, lengths, nodes, turns, simplified;
    for (const auto& r : p.runs) {
      if (!r.solved) continue;
      ++s.solved;
      times.push_back(r.time);
      costs.push_back(r.metrics.flight_cost);
      lengths.push_back(r.metrics.length);
      nodes.push_back(double(r.metrics.path_nodes));
      turns.push_back(double(r.metrics.turns));
      if (r.simplified) simplified.push_back(r.simplified_flight_cost);
    }
    s.success_rate = s.runs ? double(s.solved) / double(s.runs) : 0.0;
    if (s.solved) {
      s.median_time = median(times);
      s.best_time = *std::min_element(times.begin(), times.end());
      s.median_cost = median(costs);
      s.best_cost = *std::min_element(costs.begin(), costs.end());
      s.median_length = median(lengths);
      s.median_nodes = median(nodes);
      s.median_turns = median(turns);
      s.median_simplified_cost = median(simplified);
    }
    out.push_back(s);
  }
  return out;
}

ReferenceFigures referenceFigures(const std::vector<PlannerResult>& planners, double timeLimit,
                                  const std::string& label) {
  ReferenceFigures f;
  f.time_limit = timeLimit;
  const PlannerResult* ref = nullptr;
  for (const auto& p : planners)
    if (label.empty() ? p.type == "improved_astar" : p.label == label) {
      ref = &p;
      break;
    }
  if (!ref) return f;
  f.reference_label = ref->label;
  std::vector<double> costs, times;
  for (const auto& r : ref->runs)
    if (r.solved) {
      costs.push_back(r.objective_cost);
      times.push_back(r.time);
    }
  if (costs.empty()) return f;
  f.available = true;
  f.reference_cost = median(costs);
  f.reference_time = median(times);
  std::vector<double> search;
  for (const auto& r : ref->runs)
    if (r.solved) search.push_back(r.search_seconds);
  f.reference_search_time = median(search);
  f.reference_runs = costs.size();
  f.best_cost = std::numeric_limits<double>::infinity();
  for (const auto& p : planners)
    for (const auto& r : p.runs)
      if (r.solved && r.objective_cost < f.best_cost) {
        f.best_cost = r.objective_cost;
        f.best_label = p.label;
      }
  f.gap_percent = 100.0 * (f.reference_cost - f.best_cost) / f.best_cost;
  // The first moment an OMPL planner's best cost is at most improved A*'s: from its "best cost"
  // progress samples, or, where the samples miss it, the end of a run whose path gets there.
  // A relative 1e-9 allows for the rounding of costs printed into the progress samples.
  const double target = f.reference_cost * (1.0 + 1e-9);
  f.reach_time = std::numeric_limits<double>::infinity();
  for (const auto& p : planners) {
    if (p.grid_planner) continue;
    f.ompl_planners += p.runs.empty() ? 0 : 1;
    f.ompl_runs += p.runs.size();
    for (const auto& r : p.runs) {
      double t = std::numeric_limits<double>::infinity();
      for (const auto& [time, cost] : r.progress)
        if (cost <= target) {
          t = time;
          break;
        }
      if (r.solved && r.objective_cost <= target) t = std::min(t, r.time);
      if (t < f.reach_time) {
        f.reach_time = t;
        f.reach_label = p.label;
      }
    }
  }
  f.reached = std::isfinite(f.reach_time);
  f.ceiling = timeLimit / std::max(f.reference_time, 1e-9);
  f.search_ceiling = timeLimit / std::max(f.reference_search_time, 1e-9);
  if (f.reached) {
    f.time_ratio = f.reach_time / std::max(f.reference_time, 1e-9);
    f.near_ceiling = f.time_ratio >= ReferenceFigures::kNearCeiling * f.ceiling;
  } else {
    f.reach_time = 0.0;
  }
  return f;
}

namespace planbench {

void summarizeReport(BenchmarkReport& report) {
  report.summaries = summarize(report.planners);
  report.reference = referenceFigures(report.planners, report.settings.time_limit);
  for (const auto& p : report.planners)
    if (p.type == "improved_astar")
      report.references.push_back(
          referenceFigures(report.planners, report.settings.time_limit, p.label));
}

}  // namespace planbench
}  // namespace skyplan
