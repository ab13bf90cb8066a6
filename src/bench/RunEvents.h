#pragma once
// Private to the bench area: what planbench does around each run of ompl::tools::Benchmark (the
// pre-run and post-run events) and the figures it takes from each run.
#include "BenchProblem.h"
#include "PlannerArenaLog.h"
#include "ProgressLine.h"

#include "skyplan/bench/BenchmarkRunner.h"

#include <ompl/geometric/SimpleSetup.h>

#include <chrono>
#include <cstddef>
#include <exception>
#include <map>
#include <string>
#include <vector>

namespace skyplan {
namespace planbench {

/// Runs the benchmark and collects every run's figures. Before a run (the pre-run event): a stop
/// request ends the benchmark; the log of the runs done so far is written at each planner switch
/// and otherwise at most once a second (checkpoints, so that a process killed mid-benchmark
/// leaves what it measured); the progress line; the guard's deadline starts. After a run (the
/// post-run event): the figures of RunFigures, and planbench's extra run properties in the log.
class RunEvents {
 public:
  /// `instances` are guarded (GuardedPlanner) and added to `bench` in this order; `log_path` is
  /// where checkpoints go.
  RunEvents(SkyplanBenchmark& bench, ompl::geometric::SimpleSetup& ss, const BenchProblem& problem,
            const BenchmarkConfig& config, const RunOptions& options,
            const std::vector<PlannerInstance>& instances, const std::string& log_path);
  RunEvents(const RunEvents&) = delete;
  RunEvents& operator=(const RunEvents&) = delete;

  /// Runs every planner run_count times, then sets report.runs_planned, runs_done and
  /// interrupted; after a stop request the log keeps only the complete runs. Rethrows the
  /// OutputError of a checkpoint that could not be written.
  void run(BenchmarkReport& report);
  /// The figures, one PlannerResult per instance (after run()).
  std::vector<PlannerResult> takeResults() { return std::move(results_); }

 private:
  bool stopRequested() const;
  void preRun(const ompl::base::PlannerPtr& planner);
  void postRun(const ompl::base::PlannerPtr& planner,
               ompl::tools::Benchmark::RunProperties& run);
  /// The figures of the path the planner returned, and of its simplified copy.
  void pathFigures(RunFigures& f, ompl::tools::Benchmark::RunProperties& run);
  void simplifiedFigures(RunFigures& f, const ompl::geometric::PathGeometric& path,
                         ompl::tools::Benchmark::RunProperties& run);
  /// Best-cost progress of each run, from the samples Benchmark collected.
  void collectProgress();

  SkyplanBenchmark& bench_;
  ompl::geometric::SimpleSetup& ss_;
  const BenchProblem& problem_;
  const BenchmarkConfig& config_;
  const RunOptions& options_;
  const std::string& log_path_;
  std::vector<PlannerResult> results_;
  std::map<const ompl::base::Planner*, std::size_t> index_of_;
  ProgressLine progress_;
  std::vector<unsigned> runs_started_;
  std::chrono::steady_clock::time_point last_checkpoint_;
  std::size_t runs_done_ = 0, runs_checkpointed_ = 0;
  std::exception_ptr checkpoint_error_;
};

}  // namespace planbench
}  // namespace skyplan
