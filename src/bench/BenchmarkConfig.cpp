#include "skyplan/bench/BenchmarkConfig.h"

#include "skyplan/search/SearchTypes.h"
#include "skyplan/source/MapSource.h"

#include "config/Text.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace skyplan {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

BenchmarkSettings parseSettings(const ConfigFile& cfg) {
  BenchmarkSettings s;
  if (cfg.has("benchmark.time_limit")) {  // the one rule of every tool (SearchTypes.h)
    try {
      s.time_limit = parseTimeLimit(cfg.getString("benchmark.time_limit"));
    } catch (const std::invalid_argument& e) {
      cfg.fail("benchmark.time_limit", e.what());
    }
  }
  s.mem_limit = cfg.getDoubleOr("benchmark.mem_limit", s.mem_limit);
  if (s.mem_limit <= 0.0) cfg.fail("benchmark.mem_limit", "must be > 0 MB");
  if (cfg.has("benchmark.run_count")) {
    const long long n = cfg.getInt("benchmark.run_count");
    if (n < 1 || n > 1000000) cfg.fail("benchmark.run_count", "must be between 1 and 1000000");
    s.run_count = static_cast<unsigned>(n);
  }
  if (cfg.has("benchmark.simplify")) {
    const std::string v = text::lower(text::trim(cfg.getString("benchmark.simplify")));
    if (v == "off" || v == "0" || v == "false" || v == "no") s.simplify = Simplify::Off;
    else if (v == "length" || v == "1" || v == "true" || v == "yes" || v == "on")
      s.simplify = Simplify::Length;
    else if (v == "cost") s.simplify = Simplify::Cost;
    else
      cfg.fail("benchmark.simplify",
               "expected off, length or cost (or a boolean: 1/true/yes/on = length, "
               "0/false/no/off = off), got '" + v + "'");
  }
  if (cfg.has("benchmark.save_paths")) {
    const std::string v = cfg.getString("benchmark.save_paths");
    if (v == "none" || v == "0") s.save_paths = SavePaths::None;
    else if (v == "all" || v == "1") s.save_paths = SavePaths::All;
    else if (v == "shortest") s.save_paths = SavePaths::Shortest;
    else cfg.fail("benchmark.save_paths", "expected none, all or shortest, got '" + v + "'");
  }
  if (cfg.has("benchmark.export_paths")) {
    // A list of format names (the extensions without their dot); "none" or empty: no export.
    std::string list = cfg.getString("benchmark.export_paths");
    std::replace(list.begin(), list.end(), ',', ' ');
    std::istringstream words(list);
    const std::vector<std::string> names = {"plan", "waypoints", "geojson", "kml", "csv"};
    for (std::string w; words >> w;) {
      w = text::lower(w);
      if (w == "none") continue;
      if (std::find(names.begin(), names.end(), w) == names.end())
        cfg.fail("benchmark.export_paths", "unknown format '" + w + "'" + didYouMean(w, names) +
                                               ": expected a list of plan, waypoints, geojson, "
                                               "kml, csv (or none)");
      const ExportFormat f = *exportFormatOf("x." + w);
      if (std::find(s.export_paths.begin(), s.export_paths.end(), f) == s.export_paths.end())
        s.export_paths.push_back(f);
    }
    const ConfigEntry* e = cfg.find("benchmark.export_paths");
    s.export_paths_line = e ? e->line : 0;
    s.export_paths_from_cli = e && e->line == 0;
  }
  if (cfg.has("benchmark.output")) {
    s.output = cfg.getString("benchmark.output");
    if (s.output.empty()) cfg.fail("benchmark.output", "expected a folder, got an empty value");
  }
  s.update_interval = cfg.getDoubleOr("benchmark.update_interval", s.update_interval);
  if (s.update_interval < 0.001 || s.update_interval > 10.0)
    cfg.fail("benchmark.update_interval", "must be between 0.001 and 10 seconds");
  if (cfg.has("benchmark.seed")) {
    const long long seed = cfg.getInt("benchmark.seed");
    if (seed < 1 || seed > 4294967295LL)
      cfg.fail("benchmark.seed", "must be an integer between 1 and 4294967295");
    s.seed = static_cast<unsigned long>(seed);
  }
  return s;
}

std::vector<PlannerSpec> parsePlanners(const ConfigFile& cfg, const PlannerRegistry& registry) {
  std::vector<PlannerSpec> specs;
  for (const ConfigEntry& e : cfg.section("planner")) {
    cfg.markUsed(e.key);
    const std::string rest = e.key.substr(std::string("planner.").size());
    const auto dot = rest.find('.');
    const std::string type = rest.substr(0, dot);
    auto fail = [&](const std::string& msg) {
      throw ConfigError(cfg.name(), e.line, "key '" + e.key + "': " + msg);
    };
    if (!registry.has(type)) {
      fail("unknown planner '" + type + "'" + didYouMean(type, registry.names()) +
           "; known planners: " + join(registry.names()));
    }
    if (dot == std::string::npos) {
      if (!e.value.empty()) {
        fail("a planner instance is made by an empty value ('" + type + "='); set parameters as '" +
             type + ".param=value', got '" + e.value + "'");
      }
      PlannerSpec spec;
      spec.type = type;
      spec.key = e.key;
      spec.line = e.line;
      specs.push_back(spec);
      continue;
    }
    const std::string param = rest.substr(dot + 1);
    auto it = std::find_if(specs.rbegin(), specs.rend(),
                           [&](const PlannerSpec& s) { return s.type == type; });
    if (it == specs.rend()) {
      fail("sets a parameter of '" + type + "' before '" + type + "=' makes an instance");
    }
    if (param.empty()) fail("empty parameter name");
    if (param == "name") {
      if (e.value.empty()) fail("expected a planner label, got an empty value");
      const bool ok = std::all_of(e.value.begin(), e.value.end(), [](unsigned char c) {
        return std::isgraph(c) && c != ';' && c != ',';
      });
      if (!ok) fail("a planner label may not contain spaces, ';' or ',', got '" + e.value + "'");
      it->label = e.value;
      it->label_line = e.line;
    } else {
      it->params.push_back(PlannerParamSetting{param, e.value, e.key, e.line});
    }
  }
  return specs;
}

std::vector<PlannerSpec> selectPlanners(const std::vector<PlannerSpec>& fromFile,
                                        const std::vector<std::string>& names,
                                        const PlannerRegistry& registry, const std::string& file) {
  std::vector<PlannerSpec> out;
  for (const auto& name : names) {
    bool matched = false;
    for (const auto& spec : fromFile) {
      if (spec.type == name || (!spec.label.empty() && spec.label == name)) {
        out.push_back(spec);
        matched = true;
      }
    }
    if (matched) continue;
    if (!registry.has(name)) {
      throw ConfigError(file, 0, "--planners: unknown planner '" + name + "'" +
                                     didYouMean(name, registry.names()) +
                                     "; known planners: " + join(registry.names()));
    }
    PlannerSpec spec;
    spec.type = name;
    out.push_back(spec);
  }
  return out;
}

}  // namespace

const char* toString(SavePaths s) {
  switch (s) {
    case SavePaths::All: return "all";
    case SavePaths::Shortest: return "shortest";
    default: return "none";
  }
}

const char* toString(Simplify s) {
  switch (s) {
    case Simplify::Off: return "off";
    case Simplify::Cost: return "cost";
    default: return "length";
  }
}

std::string ConfigWarning::text() const {
  return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": warning: " + message;
}

std::vector<std::string> defaultPlannerTypes() {
  return {"improved_astar", "astar",       "rrtconnect", "rrtstar", "informed_rrtstar",
          "prm",            "prmstar",     "lazyprmstar", "fmt",    "bitstar"};
}

void applyOverrides(ConfigFile& cfg, const BenchmarkOverrides& o) {
  if (o.runs) cfg.set("benchmark.run_count", *o.runs);
  if (o.time_limit) cfg.set("benchmark.time_limit", *o.time_limit);
  if (o.output) cfg.set("benchmark.output", *o.output);
  if (o.export_paths) cfg.set("benchmark.export_paths", *o.export_paths);
}

BenchmarkConfig parseBenchmarkConfig(const ConfigFile& cfg, const PlannerRegistry& registry,
                                     const BenchmarkOverrides& overrides) {
  BenchmarkConfig out;
  out.file = cfg.name();
  out.problem = parseProblemConfig(cfg);
  if (!out.problem.has_start) {
    cfg.fail("problem.start.x", "[problem] has no start: set start.x, start.y and start.z");
  }
  if (!out.problem.has_goal) {
    cfg.fail("problem.goal.x", "[problem] has no goal: set goal.x, goal.y and goal.z");
  }
  if (out.problem.objective != "flight_cost" && out.problem.objective != "length") {
    cfg.fail("problem.objective",
             "expected flight_cost or length, got '" + out.problem.objective + "'");
  }
  out.map = parseMapConfig(cfg);
  out.vehicle = parseVehicleConfig(cfg);
  out.benchmark = parseSettings(cfg);
  out.planners = parsePlanners(cfg, registry);
  if (overrides.planners) {
    if (overrides.planners->empty()) throw ConfigError(cfg.name(), 0, "--planners: empty list");
    out.planners = selectPlanners(out.planners, *overrides.planners, registry, cfg.name());
  } else if (out.planners.empty()) {
    for (const auto& type : defaultPlannerTypes()) {
      if (!registry.has(type)) continue;
      PlannerSpec spec;
      spec.type = type;
      out.planners.push_back(spec);
    }
  }
  if (out.planners.empty()) throw ConfigError(cfg.name(), 0, "no planners to benchmark");

  // Unknown sections and keys, keys the map source ignores: the warnings every tool prints.
  for (const ConfigNote& n : configWarnings(cfg)) out.warnings.push_back({n.file, n.line, n.message});
  return out;
}

BenchmarkConfig loadBenchmarkConfig(const std::string& path, const PlannerRegistry& registry,
                                    const BenchmarkOverrides& overrides) {
  ConfigFile cfg = ConfigFile::load(path);
  applyOverrides(cfg, overrides);
  return parseBenchmarkConfig(cfg, registry, overrides);
}

std::vector<PlannerInstance> instantiatePlanners(const BenchmarkConfig& config,
                                                 const PlannerRegistry& registry,
                                                 const ompl::base::SpaceInformationPtr& si,
                                                 bool skip_unknown) {
  std::vector<PlannerInstance> out;
  std::set<std::string> explicitLabels;
  for (const auto& spec : config.planners) {
    if (!spec.label.empty() && !explicitLabels.insert(spec.label).second) {
      throw ConfigError(config.file, spec.label_line,
                        "planner label '" + spec.label + "' is used twice");
    }
  }
  std::set<std::string> taken = explicitLabels;
  for (const auto& spec : config.planners) {
    if (!registry.has(spec.type)) {
      if (skip_unknown) continue;
      throw ConfigError(config.file, spec.line,
                        UnknownPlannerError(spec.type, registry.names()).what());
    }
    PlannerInstance inst;
    inst.spec = spec;
    inst.planner = registry.create(spec.type, si);
    const std::string shown = spec.label.empty() ? spec.type : spec.label;
    // A `preset` (improved_astar) sets every search parameter at once: it goes first, so that the
    // instance's other keys refine it whatever their order in the file.
    for (const bool presets : {true, false}) {
      for (const auto& p : spec.params) {
        if ((p.param == "preset") != presets) continue;
        try {
          setPlannerParam(*inst.planner, p.param, p.value, shown);
        } catch (const PlannerParamError& e) {
          throw ConfigError(config.file, p.line, "key '" + p.key + "': " + e.what());
        }
      }
    }
    std::string label = spec.label;
    if (label.empty()) {
      // Unnamed instances get the planner's own name, then _2, _3, ... so that runs of different
      // instances never mix in the log (and never clash with an explicit label).
      const std::string base = inst.planner->getName();
      label = base;
      for (int n = 2; taken.count(label); ++n) label = base + "_" + std::to_string(n);
    }
    taken.insert(label);
    inst.planner->setName(label);
    inst.label = label;
    out.push_back(std::move(inst));
  }
  return out;
}

}  // namespace skyplan
