#pragma once
// Private to the bench area: the crash guard and deadline around every planner planbench runs.
#include "skyplan/bench/BenchmarkConfig.h"

#include <ompl/base/Planner.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace skyplan {
namespace planbench {

/// Runs a planner and turns any exception its solve() throws into a CRASH status. OMPL 1.5.2's
/// Benchmark aborts the process (a joinable progress thread is destroyed) when a planner with
/// progress properties throws; behind this guard the run is logged as crashed instead.
/// Parameters and progress properties are the inner planner's own (shared, not copied).
///
/// The deadline: Benchmark hands solve() a termination condition that a helper thread evaluates
/// only every 0.1 s (Planner::solve(fn, 0.1) in its RunPlanner), so on its own a planner learns
/// of the time limit 0.1 s or more after it passed. The guard adds its own deadline, read from
/// the clock at every check: `time_limit` seconds from startClock() (called at the end of the
/// pre-run event, just before Benchmark starts its "time" clock) or, without that, from the
/// call to solve().
class GuardedPlanner : public ompl::base::Planner {
 public:
  using Clock = std::chrono::steady_clock;
  GuardedPlanner(ompl::base::PlannerPtr inner, const std::atomic<int>* stop, double time_limit);
  const ompl::base::PlannerPtr& inner() const { return inner_; }
  const std::string& lastError() const { return last_error_; }
  /// Starts the next solve()'s time limit now.
  void startClock() { clock_start_ = Clock::now(); }

  void setProblemDefinition(const ompl::base::ProblemDefinitionPtr& pdef) override;
  void setup() override;
  void clear() override;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

 private:
  ompl::base::PlannerPtr inner_;
  const std::atomic<int>* stop_;
  double time_limit_;
  std::optional<Clock::time_point> clock_start_;
  std::string last_error_;
};

/// The planner behind the guard (`p` itself when it is not guarded).
const ompl::base::Planner& unwrap(const ompl::base::PlannerPtr& p);

/// Puts every instance's planner behind a GuardedPlanner on `pdef`, sets it up now and takes its
/// final name (the log's name) as the instance's label.
void guardPlanners(std::vector<PlannerInstance>& instances,
                   const ompl::base::ProblemDefinitionPtr& pdef, const std::atomic<int>* stop,
                   double time_limit);

}  // namespace planbench
}  // namespace skyplan
