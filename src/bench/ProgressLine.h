#pragma once
// Private to the bench area: planbench's progress display.
#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace skyplan {
namespace planbench {

/// Progress display: one line per planner switch, or an in-place line per run on a terminal.
class ProgressLine {
 public:
  /// `os` nullptr: no display. `total` runs of at most `timeLimit` seconds each.
  ProgressLine(std::ostream* os, bool inPlace, std::size_t total, double timeLimit);

  /// Run `run` (from 0) of `runs` of planner `index` (from 0) of `planners` starts.
  void run(const std::string& planner, unsigned run, unsigned runs, std::size_t index,
           std::size_t planners);
  /// Every run done.
  void finish();
  /// A stop request ended the benchmark after `done` of `planned` runs.
  void interrupted(std::size_t done, std::size_t planned);

 private:
  std::ostream* os_;
  bool in_place_;
  std::size_t total_, done_ = 0;
  double time_limit_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace planbench
}  // namespace skyplan
