#include "skyplan/bench/BenchmarkRunner.h"

#include "skyplan/config/Numbers.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace skyplan {

std::string formatTimeToCost(const ReferenceFigures& f, const std::string& unit) {
  // Ratios: whole numbers from 1000 up (general notation would print 1e+04), else four digits.
  auto ratio = [](double v) { return v >= 1000.0 ? formatFixed(v, 0) : formatNumber(v, 4); };
  std::ostringstream os;
  os << "  first OMPL planner to reach its " << unit << ": ";
  if (f.reached) {
    os << f.reach_label << " after " << formatFixed(f.reach_time, 3) << " s = "
       << ratio(f.time_ratio)
       << " x its planning time ("
       << ratio(f.reach_time / std::max(f.reference_search_time, 1e-9))
       << " x its search alone)\n";
  } else {
    os << "not reached in " << formatNumber(f.time_limit) << " s: ratio >= ceiling\n";
  }
  os << "    ceiling " << ratio(f.ceiling) << " x = " << formatNumber(f.time_limit) << " s limit / "
     << formatNumber(f.reference_time, 4) << " s (" << ratio(f.search_ceiling)
     << " x against its search alone)";
  if (f.near_ceiling)
    os << "; at " << formatNumber(100.0 * f.time_ratio / f.ceiling, 3)
       << " % of it: near the ceiling, the time limit bounds this figure (later is not reached)";
  os << "\n    over the runs: the earliest of " << f.ompl_runs << " runs of " << f.ompl_planners
     << " OMPL planner" << (f.ompl_planners == 1 ? "" : "s") << " (more runs can only lower it)"
     << " against the median of " << f.reference_runs << " solved " << f.reference_label
     << " run" << (f.reference_runs == 1 ? "" : "s") << "\n";
  return os.str();
}

std::string formatSummary(const BenchmarkReport& report) {
  std::ostringstream os;
  const auto& s = report.settings;
  os << "planbench: " << report.experiment << " (" << report.config_file << "), "
     << report.map_description << "\n";
  os << "objective " << report.objective << "; " << s.run_count << " runs per planner, "
     << formatNumber(s.time_limit) << " s per run; simplify " << toString(s.simplify)
     << (s.simplify == Simplify::Length ? " (OMPL's length-driven PathSimplifier::simplify)"
         : s.simplify == Simplify::Cost  ? " (OMPL's objective-aware shortcutPath only)"
                                         : "")
     << "\n\n";
  auto cell = [](double v, int prec) {
    return std::isnan(v) ? std::string("-") : formatFixed(v, prec);
  };
  const bool simp = s.simplify != Simplify::Off;
  os << "| planner | success | median time s | best time s | median flight cost | best flight cost"
        " | median length m | median nodes | median turns |"
     << (simp ? " median " + simplifiedLabel(s.simplify) + " flight cost |" : "") << "\n";
  os << "|---|---|---|---|---|---|---|---|---|" << (simp ? "---|" : "") << "\n";
  for (const auto& p : report.summaries) {
    os << "| " << p.label << " | " << p.solved << "/" << p.runs << " ("
       << cell(100.0 * p.success_rate, 0) << " %) | " << cell(p.median_time, 4) << " | "
       << cell(p.best_time, 4) << " | " << cell(p.median_cost, 3) << " | " << cell(p.best_cost, 3)
       << " | " << cell(p.median_length, 3) << " | " << cell(p.median_nodes, 0) << " | "
       << cell(p.median_turns, 0) << " |";
    if (simp) os << " " << cell(p.median_simplified_cost, 3) << " |";
    os << "\n";
  }
  const std::string unit = report.objective == "length" ? "length" : "flight cost";
  if (report.references.empty()) {
    os << "\nimproved A* figures: improved_astar did not run\n";
  }
  for (const ReferenceFigures& f : report.references) {
    os << "\n";
    if (!f.available) {
      os << f.reference_label << ": no path, no figures\n";
      continue;
    }
    os << "improved A* (" << f.reference_label << "): " << unit << " " << cell(f.reference_cost, 3)
       << " in " << cell(f.reference_time, 4) << " s (its search alone: "
       << cell(f.reference_search_time, 4) << " s)\n";
    os << "  best " << unit << " of any planner in " << formatNumber(f.time_limit) << " s: "
       << cell(f.best_cost, 3) << " (" << f.best_label << "); " << f.reference_label << " is "
       << cell(f.gap_percent, 2) << " % above it\n";
    os << formatTimeToCost(f, unit);
  }
  if (report.interrupted)
    os << "\ninterrupted: " << report.runs_done << " of " << report.runs_planned
       << " runs done; the figures and the log cover those\n";
  if (report.log_path.empty())
    os << "\nlog: none written (no run finished)\n";
  else
    os << "\nlog: " << report.log_path << " (Planner Arena database: ompl_benchmark_statistics "
       << report.log_path << " -d " << report.experiment << ".db)\n";
  if (!report.scene_path.empty()) os << "paths: " << report.scene_path << "\n";
  if (!report.exported_paths.empty())
    os << "missions: " << std::filesystem::path(report.exported_paths.front()).parent_path().string()
       << " (" << report.exported_paths.size()
       << (report.exported_paths.size() == 1 ? " file" : " files") << ")\n";
  os << "total " << cell(report.total_seconds, 1) << " s\n";
  return os.str();
}

}  // namespace skyplan
