#pragma once
/// \file BenchmarkConfig.h
/// planbench's configuration: an OMPL.app-style benchmark file (docs/formats.md) with
/// `[problem]`, `[benchmark]`, `[planner]` and the `[map]` section of `skyplan map`.
///
/// `[planner]` follows OMPL.app: `rrtstar=` (an empty value) makes an instance;
/// `rrtstar.range=20` sets a declared parameter of the latest `rrtstar` instance;
/// `rrtstar.name=RRT*-range20` renames it. Repeat `rrtstar=` for a second instance.
/// Unknown sections and keys are warnings (with file:line and, for a near miss, a suggestion);
/// bad values are ConfigErrors with file:line.

#include "skyplan/bench/PlannerRegistry.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/io/MissionExport.h"
#include "skyplan/map/UrbanMap.h"

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <optional>
#include <string>
#include <vector>

namespace skyplan {

/// Which paths `save_paths` writes as scene JSON: none, every solved run, or per planner the run
/// with the lowest flight cost.
enum class SavePaths { None, All, Shortest };
const char* toString(SavePaths s);

/// What `simplify` runs on a copy of every solved path (the planner's own figures stay those of
/// its path): nothing (`off`); OMPL's PathSimplifier::simplify (`length`: shortcutPath, then
/// reduceVertices, collapseCloseVertices and a B-spline, which look at the length and validity
/// only, so they raise the flight cost of a path that bends round buffer cells); or only its
/// objective-aware shortcutPath (`cost`: a shortcut is kept only when the objective's cost of
/// the stretch it replaces is not lower). `1`/`true`/`yes`/`on` mean `length` (the boolean key
/// of earlier versions), `0`/`false`/`no`/`off` mean `off`.
enum class Simplify { Off, Length, Cost };
const char* toString(Simplify s);  ///< "off", "length", "cost"

/// The `[benchmark]` section. Defaults follow ompl::tools::Benchmark::Request where it has one.
struct BenchmarkSettings {
  double time_limit = 5.0;      ///< seconds per run (`time_limit`)
  double mem_limit = 4096.0;    ///< MB per run (`mem_limit`)
  unsigned run_count = 10;      ///< runs per planner (`run_count`)
  Simplify simplify = Simplify::Length;  ///< `simplify` = off | length | cost (see Simplify)
  SavePaths save_paths = SavePaths::None;  ///< `save_paths` = none | all | shortest
  std::string output = ".";     ///< folder for the log and saved paths (`output`), relative to
                                ///< the working directory
  double update_interval = 0.01;  ///< s between samples of planner progress (`update_interval`)
  std::optional<unsigned long> seed;  ///< OMPL's random seed (`seed`); absent: OMPL picks one
  /// `export_paths` = a comma/space list of plan, waypoints, geojson, kml, csv (default none):
  /// each kept path (as save_paths keeps them; `shortest` when save_paths = none) written as a
  /// mission, OUTPUT/paths/<planner>_<run>.<ext> (skyplan/io/MissionExport.h), each format once.
  std::vector<ExportFormat> export_paths;
  int export_paths_line = 0;        ///< the key's line (0: none, or the command line)
  bool export_paths_from_cli = false;  ///< set by --export-paths
};

/// One `name.param=value` line.
struct PlannerParamSetting {
  std::string param;
  std::string value;
  std::string key;  ///< the config key, e.g. "planner.rrtstar.range"
  int line = 0;
};

/// One planner instance of `[planner]` (or of `--planners`).
struct PlannerSpec {
  std::string type;   ///< registry name, e.g. "rrtstar"
  std::string label;  ///< from `type.name=`; empty: the planner's own name
  std::string key;    ///< config key that made it ("planner.rrtstar"), "" for a default one
  int line = 0;
  int label_line = 0;
  std::vector<PlannerParamSetting> params;
};

struct ConfigWarning {
  std::string file;
  int line = 0;
  std::string message;
  /// "file:line: warning: message"
  std::string text() const;
};

struct BenchmarkConfig {
  std::string file;  ///< the config's name, as in messages
  ProblemConfig problem;
  MapConfig map;
  VehicleConfig vehicle;  ///< [vehicle] uav_radius: every planner's FCL swept sphere
  BenchmarkSettings benchmark;
  std::vector<PlannerSpec> planners;
  std::vector<ConfigWarning> warnings;
};

/// Command-line flags that override the file (`--runs`, `--time-limit`, `--output`,
/// `--export-paths`, `--planners`).
struct BenchmarkOverrides {
  std::optional<std::string> runs;
  std::optional<std::string> time_limit;
  std::optional<std::string> output;
  std::optional<std::string> export_paths;  ///< `benchmark.export_paths`
  std::optional<std::vector<std::string>> planners;  ///< planner types or labels, in order
};

/// The planners benchmarked when `[planner]` lists none: the paper's pair and OMPL's
/// sampling-based planners that cost-aware route planning is compared with.
std::vector<std::string> defaultPlannerTypes();

/// Writes the scalar overrides into `cfg` as command-line entries (line 0), so that a bad value
/// is reported as coming from the command line.
void applyOverrides(ConfigFile& cfg, const BenchmarkOverrides& overrides);

/// Reads and validates every section. Planner names are checked against `registry`;
/// parameters are checked when planners are instantiated (instantiatePlanners). Throws
/// ConfigError (file:line) for bad input: a wrong type, NaN, a missing start or goal, an
/// unknown planner, a value out of range, an unknown `--planners` name.
BenchmarkConfig parseBenchmarkConfig(const ConfigFile& cfg, const PlannerRegistry& registry,
                                     const BenchmarkOverrides& overrides = {});

/// Loads `path`, applies the overrides and parses. Throws ConfigError.
BenchmarkConfig loadBenchmarkConfig(const std::string& path, const PlannerRegistry& registry,
                                    const BenchmarkOverrides& overrides = {});

/// A planner instance made from a spec, its name set, its parameters applied.
struct PlannerInstance {
  PlannerSpec spec;
  ompl::base::PlannerPtr planner;
  std::string label;  ///< planner->getName() after renaming
};

/// Creates each spec's planner on `si` and applies its parameters and label. Labels are made
/// unique ("RRTstar", "RRTstar_2", ...) so that runs of different instances never mix in the
/// log. Throws ConfigError at the parameter's line for an unknown parameter, a bad value or a
/// value outside the declared range, and for a duplicate explicit label.
/// Specs whose type `registry` lacks are skipped when `skip_unknown` is true (the early check on
/// a probe space, before the map exists), else they are an error.
std::vector<PlannerInstance> instantiatePlanners(const BenchmarkConfig& config,
                                                 const PlannerRegistry& registry,
                                                 const ompl::base::SpaceInformationPtr& si,
                                                 bool skip_unknown = false);

}  // namespace skyplan
