#pragma once
// Private to the bench area: the OMPL benchmark log planbench writes (the Planner Arena format).
#include "skyplan/bench/BenchmarkRunner.h"

#include <ompl/tools/benchmark/Benchmark.h>

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace skyplan {
namespace planbench {

/// ompl::tools::Benchmark with two repairs for the log: property names reach SQL as column
/// names in ompl_benchmark_statistics, so characters other than letters, digits, '_' and ' '
/// (e.g. "line-of-sight checks") become spaces; and OMPL 1.5.2 writes an empty OMPL_VERSION,
/// so the first line gets the version from OMPL_VERSION_VALUE.
class SkyplanBenchmark : public ompl::tools::Benchmark {
 public:
  using ompl::tools::Benchmark::Benchmark;

  void sanitizePropertyNames();
  bool saveResultsToStream(std::ostream& out) const override;
  /// The log text as saveResultsToStream writes it ("" when OMPL has nothing to save).
  std::string logText();
  /// The log of the runs done so far, while benchmark() is still running.
  std::string partialLogText();
  /// Keeps the first keep[i] runs of planner i (drops a run cut short by a stop request).
  void truncateRuns(const std::vector<std::size_t>& keep);
  static std::string omplVersionString();
};

/// Writes the log at the end of the benchmark, atomically, to report.log_path: the partial log
/// after a stop request, none (log_path cleared, so that an earlier log of the same name is
/// kept) after a stop before the first run ended. Throws BenchmarkError when OMPL recorded
/// nothing, OutputError when the file cannot be written.
void writeFinalLog(SkyplanBenchmark& bench, BenchmarkReport& report);

}  // namespace planbench
}  // namespace skyplan
