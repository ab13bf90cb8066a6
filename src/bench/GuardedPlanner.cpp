#include "GuardedPlanner.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>

#include <exception>
#include <memory>

namespace skyplan {
namespace planbench {

namespace ob = ompl::base;

GuardedPlanner::GuardedPlanner(ob::PlannerPtr inner, const std::atomic<int>* stop,
                               double time_limit)
    : ob::Planner(inner->getSpaceInformation(), inner->getName()), inner_(std::move(inner)),
      stop_(stop), time_limit_(time_limit) {
  specs_ = inner_->getSpecs();
  params_ = inner_->params();
  plannerProgressProperties_ = inner_->getPlannerProgressProperties();
}

void GuardedPlanner::setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) {
  ob::Planner::setProblemDefinition(pdef);
  inner_->setProblemDefinition(pdef);
}

void GuardedPlanner::setup() {
  if (!inner_->isSetup()) inner_->setup();
  ob::Planner::setup();
  setName(inner_->getName());  // e.g. BIT* renames itself kBITstar in setup()
  specs_ = inner_->getSpecs();
  plannerProgressProperties_ = inner_->getPlannerProgressProperties();
}

void GuardedPlanner::clear() {
  ob::Planner::clear();
  inner_->clear();
  last_error_.clear();
}

ob::PlannerStatus GuardedPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  const Clock::time_point start = clock_start_.value_or(Clock::now());
  clock_start_.reset();
  try {
    const std::atomic<int>* stop = stop_;
    // A limit too long for a clock duration is left to Benchmark's own condition.
    const bool timed = time_limit_ < 1e6;
    const Clock::time_point deadline =
        timed ? start + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(time_limit_))
              : Clock::time_point::max();
    return inner_->solve(ob::PlannerTerminationCondition([&ptc, stop, timed, deadline] {
      return ptc() || (stop && stop->load() != 0) || (timed && Clock::now() >= deadline);
    }));
  } catch (const std::exception& e) {
    last_error_ = e.what();
    OMPL_ERROR("%s: %s", getName().c_str(), e.what());
    return ob::PlannerStatus::CRASH;
  } catch (...) {
    last_error_ = "unknown exception";
    OMPL_ERROR("%s: unknown exception", getName().c_str());
    return ob::PlannerStatus::CRASH;
  }
}

void GuardedPlanner::getPlannerData(ob::PlannerData& data) const { inner_->getPlannerData(data); }

const ob::Planner& unwrap(const ob::PlannerPtr& p) {
  if (const auto* g = dynamic_cast<const GuardedPlanner*>(p.get())) return *g->inner();
  return *p;
}

void guardPlanners(std::vector<PlannerInstance>& instances, const ob::ProblemDefinitionPtr& pdef,
                   const std::atomic<int>* stop, double time_limit) {
  for (auto& inst : instances) {
    auto guarded = std::make_shared<GuardedPlanner>(inst.planner, stop, time_limit);
    guarded->setProblemDefinition(pdef);
    guarded->setup();
    inst.planner = guarded;
    inst.label = guarded->getName();
  }
}

}  // namespace planbench
}  // namespace skyplan
