#include "ProgressLine.h"

#include <iomanip>
#include <sstream>

namespace skyplan {
namespace planbench {

ProgressLine::ProgressLine(std::ostream* os, bool inPlace, std::size_t total, double timeLimit)
    : os_(os), in_place_(inPlace), total_(total), time_limit_(timeLimit),
      start_(std::chrono::steady_clock::now()) {}

void ProgressLine::run(const std::string& planner, unsigned run, unsigned runs, std::size_t index,
                       std::size_t planners) {
  ++done_;
  if (!os_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double worst = double(total_ - done_ + 1) * time_limit_;
  std::ostringstream line;
  line << "planbench: [" << std::setw(3) << int(100.0 * double(done_ - 1) / double(total_))
       << "%] planner " << index + 1 << "/" << planners << " " << planner << ", run " << run + 1
       << "/" << runs << "  (" << std::fixed << std::setprecision(1) << elapsed
       << " s elapsed, at most " << worst << " s left)";
  if (in_place_) {
    *os_ << "\r" << line.str() << "\x1b[K" << std::flush;
  } else if (run == 0) {
    *os_ << line.str() << "\n" << std::flush;
  }
}

void ProgressLine::finish() {
  if (!os_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::ostringstream line;
  line << "planbench: [100%] " << total_ << " runs in " << std::fixed << std::setprecision(1)
       << elapsed << " s";
  if (in_place_) *os_ << "\r" << line.str() << "\x1b[K\n" << std::flush;
  else *os_ << line.str() << "\n" << std::flush;
}

void ProgressLine::interrupted(std::size_t done, std::size_t planned) {
  if (!os_) return;
  *os_ << (in_place_ ? "\n" : "") << "planbench: interrupted after " << done << " of " << planned
       << " runs\n" << std::flush;
}

}  // namespace planbench
}  // namespace skyplan
