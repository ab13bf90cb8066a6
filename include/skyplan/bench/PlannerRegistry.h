#pragma once
/// \file PlannerRegistry.h
/// Planners by name, as planbench's `[planner]` section and `--planners` name them: OMPL's
/// geometric planners (`rrtstar`, `informed_rrtstar`, `rrtconnect`, `prm`, `prmstar`,
/// `lazyprmstar`, `fmt`, `bitstar`, ...) and any planner a caller adds (skyplan's
/// `improved_astar` and `astar` are added by the benchmark runner, which knows the map).
///
/// Parameters are set the way MoveIt and OMPL.app set them: through the planner's declared
/// `params()`. Before a value reaches OMPL's setter it is checked against the parameter's type
/// (bool, integer, real, string) and against its declared range suggestion
/// (`GenericParam::getRangeSuggestion`, "lo:hi", "lo:step:hi" or "a,b,c"), so a typo or an
/// absurd value is an error with its reason rather than OMPL's silent warning.

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace skyplan {

/// Thrown for an unknown planner name; the message lists the known names.
class UnknownPlannerError : public std::invalid_argument {
 public:
  UnknownPlannerError(const std::string& name, const std::vector<std::string>& known);
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

/// Why a parameter could not be set.
enum class ParamErrorKind { UnknownParameter, BadValue, OutOfRange, Rejected };

/// Thrown by setPlannerParam; the message says which planner, parameter and value, and why
/// (listing the declared parameters for an unknown one, the range for an out-of-range value).
class PlannerParamError : public std::invalid_argument {
 public:
  PlannerParamError(ParamErrorKind kind, const std::string& message)
      : std::invalid_argument(message), kind_(kind) {}
  ParamErrorKind kind() const { return kind_; }

 private:
  ParamErrorKind kind_;
};

/// The value type of a declared OMPL parameter, found from its SpecificParam<T>.
enum class ParamType { Bool, Integer, Unsigned, Real, String, Other };

/// What a planner declares about one parameter (for `planbench --list-planners`).
struct ParamInfo {
  std::string name;
  ParamType type = ParamType::Other;
  std::string range;          ///< the declared range suggestion ("" when none)
  std::string default_value;  ///< the value right after construction
};

/// Type of a declared parameter.
ParamType paramType(const ompl::base::GenericParam& param);
const char* toString(ParamType type);

/// Checks `value` against the parameter's type and range suggestion, then sets it. Throws
/// PlannerParamError. `planner_label` names the planner in messages.
void setPlannerParam(ompl::base::Planner& planner, const std::string& param,
                     const std::string& value, const std::string& planner_label);

/// Declared parameters of a planner instance, sorted by name.
std::vector<ParamInfo> describeParams(const ompl::base::Planner& planner);

using PlannerFactory =
    std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&)>;

class PlannerRegistry {
 public:
  struct Entry {
    std::string name;         ///< the config name, e.g. "rrtstar"
    std::string description;  ///< one line, e.g. "OMPL RRT* (Karaman & Frazzoli 2011)"
    PlannerFactory factory;
    bool optimizing = false;  ///< keeps improving until the time limit
  };

  /// An empty registry.
  PlannerRegistry() = default;
  /// OMPL's geometric planners that work on any R^n space with a motion validator.
  static PlannerRegistry ompl();

  /// Adds or replaces a planner. Names are lower case letters, digits and '_'; throws
  /// std::invalid_argument otherwise or for an empty factory.
  void add(const std::string& name, const std::string& description, PlannerFactory factory,
           bool optimizing = false);
  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  /// Throws UnknownPlannerError.
  const Entry& entry(const std::string& name) const;
  /// Known names, sorted.
  std::vector<std::string> names() const;
  /// A new planner instance. Throws UnknownPlannerError.
  ompl::base::PlannerPtr create(const std::string& name,
                                const ompl::base::SpaceInformationPtr& si) const;

 private:
  std::map<std::string, Entry> entries_;
};

/// " (did you mean 'x'?)" for the candidate nearest to `name` (at most two edits, or `name` is the
/// part of a candidate before an '_', e.g. `improved` -> `improved_astar`), else "". The one
/// suggestion every tool gives for a planner name (planbench's [planner] and --planners,
/// `skyplan plan --planner`).
std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates);

/// The longest time limit handed to OMPL, in seconds (about 31.7 years).
constexpr double kMaxOmplTimeLimit = 1e9;
/// A time limit (isValidTimeLimit) as OMPL can take it: min(seconds, kMaxOmplTimeLimit). OMPL
/// turns a limit into a system_clock time point, now + seconds in int64 nanoseconds
/// (ompl::time::seconds; Benchmark's run thread and timedPlannerTerminationCondition): beyond
/// about 9.2e9 s the duration overflows, and now + the duration beyond about 7e9 s, to a time
/// point in the past, so that every planner stops at once. No run reaches 1e9 s, so the clamp
/// changes no result.
double omplTimeLimit(double seconds);

/// A small always-valid 3D space to instantiate planners on before the map exists (to check
/// their parameters early). Setup is done.
ompl::base::SpaceInformationPtr makeProbeSpaceInformation();

}  // namespace skyplan
