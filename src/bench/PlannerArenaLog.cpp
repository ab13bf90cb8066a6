#include "PlannerArenaLog.h"

#include "skyplan/config/AtomicFile.h"

#include <ompl/config.h>
#include <ompl/util/Time.h>

#include <cctype>
#include <map>
#include <sstream>

namespace skyplan {
namespace planbench {

namespace {

std::string sanitizeName(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != ' ') c = ' ';
  return out;
}

std::map<std::string, std::string> sanitized(const std::map<std::string, std::string>& m) {
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : m) out[sanitizeName(k)] = v;
  return out;
}

}  // namespace

void SkyplanBenchmark::sanitizePropertyNames() {
  for (auto& planner : exp_.planners) {
    for (auto& run : planner.runs) run = sanitized(run);
    for (auto& name : planner.progressPropertyNames) name = sanitizeName(name);
    for (auto& runProgress : planner.runsProgressData)
      for (auto& sample : runProgress) sample = sanitized(sample);
  }
}

bool SkyplanBenchmark::saveResultsToStream(std::ostream& out) const {
  std::ostringstream text;
  if (!ompl::tools::Benchmark::saveResultsToStream(text)) return false;
  std::string s = text.str();
  const std::string empty = "OMPL version \n";
  if (s.compare(0, empty.size(), empty) == 0) {
    s = "OMPL version " + omplVersionString() + "\n" + s.substr(empty.size());
  }
  out << s;
  return out.good();
}

std::string SkyplanBenchmark::logText() {
  sanitizePropertyNames();  // idempotent; Benchmark only appends runs
  std::ostringstream text;
  return saveResultsToStream(text) ? text.str() : std::string();
}

std::string SkyplanBenchmark::partialLogText() {
  exp_.totalDuration = ompl::time::seconds(ompl::time::now() - exp_.startTime);
  return logText();
}

void SkyplanBenchmark::truncateRuns(const std::vector<std::size_t>& keep) {
  for (std::size_t i = 0; i < exp_.planners.size() && i < keep.size(); ++i) {
    auto& p = exp_.planners[i];
    if (p.runs.size() > keep[i]) p.runs.resize(keep[i]);
    if (p.runsProgressData.size() > keep[i]) p.runsProgressData.resize(keep[i]);
  }
}

std::string SkyplanBenchmark::omplVersionString() {
  const int v = OMPL_VERSION_VALUE;
  return std::to_string(v / 1000000) + "." + std::to_string(v / 1000 % 1000) + "." +
         std::to_string(v % 1000);
}

void writeFinalLog(SkyplanBenchmark& bench, BenchmarkReport& report) {
  if (report.interrupted && report.runs_done == 0) {
    report.log_path.clear();
    return;
  }
  const std::string logText = report.interrupted ? bench.partialLogText() : bench.logText();
  if (logText.empty())
    throw BenchmarkError("OMPL recorded no benchmark data for '" + report.log_path + "'");
  writeFileAtomically(report.log_path, logText);
}

}  // namespace planbench
}  // namespace skyplan
