// planbench's time limit reaches the planner when it passes. OMPL 1.5.2's Benchmark
// gives solve() a termination condition that a helper thread re-evaluates only every 0.1 s, so a
// planner alone learned of a 0.01 s limit after 0.11-0.29 s; runBenchmark adds a deadline that is
// read from the clock at every check. A probe planner waits until the limit has passed by its own
// clock and then asks the condition: it must say stop. No duration is measured against a bound
// (a loaded machine can only delay the probe, and a later check sees the deadline all the more).
#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/config/ConfigFile.h"

#include <ompl/base/Planner.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace skyplan;
namespace fs = std::filesystem;
namespace ob = ompl::base;

namespace {

struct ProbeLog {
  double wait_seconds = 0.0;    ///< how long past its start the probe waits before asking
  std::vector<bool> answers;    ///< the condition's answer, one per run
};

/// Waits (sleeping, not polling the condition) until wait_seconds have passed since solve()
/// began, then records what the termination condition says.
class DeadlineProbe : public ob::Planner {
 public:
  DeadlineProbe(const ob::SpaceInformationPtr& si, std::shared_ptr<ProbeLog> log)
      : ob::Planner(si, "DeadlineProbe"), log_(std::move(log)) {
    addPlannerProgressProperty("best cost REAL", [] { return std::string("inf"); });
  }
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(log_->wait_seconds));
    while (std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    log_->answers.push_back(ptc());
    return ob::PlannerStatus::TIMEOUT;
  }

 private:
  std::shared_ptr<ProbeLog> log_;
};

BenchmarkReport runProbe(const std::string& name, const std::string& time_limit,
                         const std::shared_ptr<ProbeLog>& log) {
  const fs::path dir = fs::path(SKYPLAN_BINARY_DIR) / "test-bench-tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  PlannerRegistry registry = skyplanPlannerRegistry();
  registry.add("probe", "asks the termination condition once the limit has passed",
               [log](const ob::SpaceInformationPtr& si) {
                 return std::make_shared<DeadlineProbe>(si, log);
               });
  const std::string text =
      "[problem]\nname = deadline_probe\n"
      "start.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\ngoal.x = 18.5\ngoal.y = 18.5\ngoal.z = 1.5\n"
      "[map]\nsize = 20 20 6\ndensity = 0.1\nseed = 3\nheight = 2 5\n"
      "[benchmark]\ntime_limit = " + time_limit + "\nrun_count = 3\nsimplify = 0\n"
      "update_interval = 0.001\n[planner]\nprobe=\n";
  ConfigFile cfg = ConfigFile::parse(text, (dir / "probe.cfg").string());
  BenchmarkOverrides o;
  o.output = dir.string();
  applyOverrides(cfg, o);
  const BenchmarkConfig config = parseBenchmarkConfig(cfg, registry, o);
  RunOptions options;
  options.registry = &registry;
  return runBenchmark(config, options);
}

}  // namespace

// 0.01 s limit, asked 0.02 s after solve() began: OMPL's own condition would still say "go on"
// (its thread looks again at 0.1 s); planbench's deadline has passed.
TEST(BenchmarkDeadline, TheConditionFiresOnceTheTimeLimitHasPassed) {
  auto log = std::make_shared<ProbeLog>();
  log->wait_seconds = 0.02;
  const BenchmarkReport report = runProbe("deadline_passed", "0.01", log);
  ASSERT_EQ(report.planners.size(), 1u);
  ASSERT_EQ(log->answers.size(), 3u);
  for (std::size_t r = 0; r < log->answers.size(); ++r) EXPECT_TRUE(log->answers[r]) << "run " << r;
}

// The deadline does not fire early: with a 30 s limit (and with a limit too large for a clock
// duration) the condition says "go on" right after solve() begins.
TEST(BenchmarkDeadline, TheConditionDoesNotFireBeforeTheTimeLimit) {
  for (const char* limit : {"30", "1e300"}) {
    auto log = std::make_shared<ProbeLog>();
    log->wait_seconds = 0.0;
    runProbe("deadline_not_yet", limit, log);
    ASSERT_EQ(log->answers.size(), 3u) << limit;
    for (std::size_t r = 0; r < log->answers.size(); ++r)
      EXPECT_FALSE(log->answers[r]) << "limit " << limit << ", run " << r;
  }
}
