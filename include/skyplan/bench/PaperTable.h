#pragma once
/// \file PaperTable.h
/// The paper's Table 1 (Chen et al. section 4, docs/method.md §5) reproduced on skyplan's maps:
/// traditional and improved A* run `runs` times per map directly on the search core
/// (GridSearch, no OMPL in between), the best run taken as the paper did (the fastest: both
/// searches are deterministic, so every run finds the same path and only the time varies), and
/// printed as a markdown table with the paper's columns, each cell "ours (paper's)".
///
/// The paper's numbers come from MATLAB R2019a on its own random maps with an unpublished start
/// and goal; ours come from `[map]` / `[problem]` of each config. Compare shapes (node counts,
/// lengths, the speed-up), not digits.

#include "skyplan/search/SearchTypes.h"

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace skyplan {

/// One row of the paper's Table 1.
struct PaperReferenceRow {
  double density = 0.0;  ///< footprint density, 0.05 ... 0.25
  int astar_nodes = 0;
  double astar_length = 0.0, astar_time = 0.0;
  int improved_nodes = 0;
  double improved_length = 0.0, improved_time = 0.0;
};

/// The paper's Table 1, as printed (method.md §5).
const std::vector<PaperReferenceRow>& paperTable1();
/// The paper's row for a density (within 1e-6), or nullptr.
const PaperReferenceRow* paperRowFor(double density);

/// The best run of one planner on one map.
struct PaperRunFigures {
  SearchStatus status = SearchStatus::NoPath;
  std::string message;
  std::size_t path_nodes = 0;
  double length = 0.0;
  double flight_cost = 0.0;
  double best_seconds = 0.0;    ///< planning time of the best (fastest) run
  double median_seconds = 0.0;  ///< for reference
  std::size_t expansions = 0;
  bool same_path_every_run = true;  ///< the determinism the "best run" rule relies on
  bool solved() const { return status == SearchStatus::Solved; }
};

struct PaperRow {
  std::string config;            ///< the config file
  std::string name;              ///< [problem] name
  double density = 0.0;          ///< [map] density (the target)
  double measured_density = 0.0; ///< of the built map
  unsigned runs = 0;
  PaperRunFigures astar, improved;
  const PaperReferenceRow* paper = nullptr;  ///< the paper's row for this density, if any
};

/// Builds each config's map and runs both searches `runs` times each. Throws ConfigError for a
/// bad config (file:line; a missing start or goal included), MapError / GridError for a map that
/// cannot be built, std::invalid_argument for runs == 0. `progress` (optional) gets one line per
/// map.
std::vector<PaperRow> runPaperTable(const std::vector<std::string>& config_files,
                                    unsigned runs = 10, std::ostream* progress = nullptr);

/// The markdown table: | density | A* nodes | A* length m | A* time s | improved A* nodes |
/// improved A* length m | improved A* time s |, cells "ours (paper)", then a note line.
std::string formatPaperTable(const std::vector<PaperRow>& rows);

}  // namespace skyplan
