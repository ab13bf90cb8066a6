// planbench's config model: a valid file, and each class of bad input (docs/formats.md,
// docs/bad-input.md): unknown section or key, missing start, wrong type, NaN, unknown planner, unknown
// parameter of a known planner, a value out of its declared range.
#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/PlannerRegistry.h"
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/ompl/GridPlanner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

using namespace skyplan;

namespace {

// Line numbers matter below: the tests check that errors point at the right line.
const char* kValid =
    "[problem]\n"                       // 1
    "name = tiny\n"                     // 2
    "start.x = 1.5\n"                   // 3
    "start.y = 1.5\n"                   // 4
    "start.z = 1.5\n"                   // 5
    "goal.x = 18.5\n"                   // 6
    "goal.y = 18.5\n"                   // 7
    "goal.z = 1.5\n"                    // 8
    "objective = length\n"              // 9
    "[map]\n"                           // 10
    "size = 20 20 5\n"                  // 11
    "density = 0.1\n"                   // 12
    "seed = 3\n"                        // 13
    "[benchmark]\n"                     // 14
    "time_limit = 2.5\n"                // 15
    "mem_limit = 512\n"                 // 16
    "run_count = 4\n"                   // 17
    "simplify = 0\n"                    // 18
    "save_paths = shortest\n"           // 19
    "output = out/tiny\n"               // 20
    "[planner]\n"                       // 21
    "rrtstar=\n"                        // 22
    "rrtstar.range=5\n"                 // 23
    "rrtstar.name=RRTstar-range5\n"     // 24
    "rrtstar=\n"                        // 25
    "prm=\n"                            // 26
    "prm.max_nearest_neighbors = 12\n"  // 27
    "bitstar=\n";                       // 28

ConfigFile withLine(const std::string& base, int line, const std::string& replacement) {
  std::string out;
  int n = 0;
  std::size_t pos = 0;
  while (pos < base.size()) {
    const std::size_t end = base.find('\n', pos);
    const std::string l = base.substr(pos, end - pos);
    ++n;
    out += (n == line ? replacement : l) + "\n";
    pos = end + 1;
  }
  return ConfigFile::parse(out, "test.cfg");
}

template <typename F>
std::string configError(F&& f, int* line = nullptr) {
  try {
    f();
  } catch (const ConfigError& e) {
    if (line) *line = e.line();
    return e.what();
  }
  return "no ConfigError";
}

const PlannerRegistry& registry() {
  static const PlannerRegistry r = PlannerRegistry::ompl();
  return r;
}

}  // namespace

TEST(BenchConfig, ValidFile) {
  const ConfigFile cfg = ConfigFile::parse(kValid, "test.cfg");
  const BenchmarkConfig c = parseBenchmarkConfig(cfg, registry());
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front().text();
  EXPECT_EQ(c.problem.name, "tiny");
  EXPECT_EQ(c.problem.objective, "length");
  EXPECT_DOUBLE_EQ(c.problem.goal.x(), 18.5);
  EXPECT_EQ(c.map.nx, 20);
  EXPECT_DOUBLE_EQ(c.benchmark.time_limit, 2.5);
  EXPECT_DOUBLE_EQ(c.benchmark.mem_limit, 512.0);
  EXPECT_EQ(c.benchmark.run_count, 4u);
  EXPECT_EQ(c.benchmark.simplify, Simplify::Off);
  EXPECT_EQ(c.benchmark.save_paths, SavePaths::Shortest);
  EXPECT_EQ(c.benchmark.output, "out/tiny");
  ASSERT_EQ(c.planners.size(), 4u);
  EXPECT_EQ(c.planners[0].type, "rrtstar");
  EXPECT_EQ(c.planners[0].label, "RRTstar-range5");
  ASSERT_EQ(c.planners[0].params.size(), 1u);
  EXPECT_EQ(c.planners[0].params[0].param, "range");
  EXPECT_EQ(c.planners[0].params[0].line, 23);
  EXPECT_EQ(c.planners[1].type, "rrtstar");
  EXPECT_TRUE(c.planners[1].label.empty());
  EXPECT_EQ(c.planners[2].type, "prm");
  EXPECT_EQ(c.planners[3].type, "bitstar");

  const auto inst = instantiatePlanners(c, registry(), makeProbeSpaceInformation());
  ASSERT_EQ(inst.size(), 4u);
  EXPECT_EQ(inst[0].label, "RRTstar-range5");
  EXPECT_EQ(inst[0].planner->getName(), "RRTstar-range5");
  std::string range;
  ASSERT_TRUE(inst[0].planner->params().getParam("range", range));
  EXPECT_DOUBLE_EQ(std::stod(range), 5.0);
  EXPECT_EQ(inst[1].label, "RRTstar");  // the second instance keeps OMPL's name
  std::string k;
  ASSERT_TRUE(inst[2].planner->params().getParam("max_nearest_neighbors", k));
  EXPECT_EQ(k, "12");
}

TEST(BenchConfig, DefaultsWhenSectionsAreAbsent) {
  const ConfigFile cfg = ConfigFile::parse(
      "[problem]\nstart.x=1\nstart.y=1\nstart.z=1\ngoal.x=2\ngoal.y=2\ngoal.z=1\n", "d.cfg");
  PlannerRegistry r = PlannerRegistry::ompl();
  const BenchmarkConfig c = parseBenchmarkConfig(cfg, r);
  EXPECT_EQ(c.problem.objective, "flight_cost");
  EXPECT_EQ(c.benchmark.run_count, 10u);
  EXPECT_EQ(c.benchmark.simplify, Simplify::Length);
  EXPECT_EQ(c.benchmark.save_paths, SavePaths::None);
  // The issue's OMPL planners are all there (improved_astar / astar are not in this registry).
  std::vector<std::string> types;
  for (const auto& p : c.planners) types.push_back(p.type);
  for (const char* t : {"rrtstar", "informed_rrtstar", "rrtconnect", "prm", "prmstar",
                        "lazyprmstar", "fmt", "bitstar"})
    EXPECT_NE(std::find(types.begin(), types.end(), t), types.end()) << t;
}

TEST(BenchConfig, UnknownSectionAndKeyWarnWithLine) {
  ConfigFile cfg = withLine(kValid, 18, "simplfy = 0");
  cfg = ConfigFile::parse(std::string(kValid) + "[extras]\nfoo = 1\nbar = 2\n", "test.cfg");
  BenchmarkConfig c = parseBenchmarkConfig(cfg, registry());
  ASSERT_EQ(c.warnings.size(), 1u);  // one warning per unknown section, at its header
  EXPECT_EQ(c.warnings[0].line, 29);
  EXPECT_NE(c.warnings[0].text().find("test.cfg:29: warning: unknown section [extras]"),
            std::string::npos)
      << c.warnings[0].text();

  cfg = withLine(kValid, 18, "simplfy = 0");
  c = parseBenchmarkConfig(cfg, registry());
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_EQ(c.warnings[0].line, 18);
  EXPECT_NE(c.warnings[0].message.find("benchmark.simplfy"), std::string::npos);
  EXPECT_NE(c.warnings[0].message.find("did you mean 'benchmark.simplify'"), std::string::npos);

  cfg = withLine(kValid, 9, "objectiv = length");
  c = parseBenchmarkConfig(cfg, registry());
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_EQ(c.warnings[0].line, 9);
}

TEST(BenchConfig, MissingStartOrGoal) {
  std::string text = kValid;
  for (const char* k : {"start.x = 1.5\n", "start.y = 1.5\n", "start.z = 1.5\n"})
    text.replace(text.find(k), std::string(k).size(), "# removed\n");
  const ConfigFile cfg = ConfigFile::parse(text, "test.cfg");
  const std::string msg = configError([&] { parseBenchmarkConfig(cfg, registry()); });
  EXPECT_NE(msg.find("test.cfg"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no start"), std::string::npos) << msg;

  // An incomplete start is caught by [problem]'s parser at a line.
  int line = 0;
  const std::string partial = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 4, "# no y"), registry()); }, &line);
  EXPECT_NE(partial.find("start"), std::string::npos) << partial;
  EXPECT_GT(line, 0);
}

TEST(BenchConfig, WrongTypeStopsWithLine) {
  int line = 0;
  std::string msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 17, "run_count = three"), registry()); }, &line);
  EXPECT_EQ(line, 17) << msg;
  EXPECT_NE(msg.find("test.cfg:17:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer"), std::string::npos) << msg;

  msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 18, "simplify = maybe"), registry()); }, &line);
  EXPECT_EQ(line, 18) << msg;
  EXPECT_NE(msg.find("key 'benchmark.simplify'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected off, length or cost"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 'maybe'"), std::string::npos) << msg;
  msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 19, "save_paths = some"), registry()); }, &line);
  EXPECT_EQ(line, 19) << msg;
  msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 17, "run_count = 0"), registry()); }, &line);
  EXPECT_EQ(line, 17) << msg;
  msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 15, "time_limit = -1"), registry()); }, &line);
  EXPECT_EQ(line, 15) << msg;
  msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 9, "objective = speed"), registry()); }, &line);
  EXPECT_EQ(line, 9) << msg;
}

TEST(BenchConfig, NaNAndInfinityStopWithLine) {
  for (const char* bad : {"time_limit = nan", "time_limit = inf", "time_limit = 1e999"}) {
    int line = 0;
    const std::string msg =
        configError([&] { parseBenchmarkConfig(withLine(kValid, 15, bad), registry()); }, &line);
    EXPECT_EQ(line, 15) << bad << ": " << msg;
  }
  int line = 0;
  const std::string msg =
      configError([&] { parseBenchmarkConfig(withLine(kValid, 6, "goal.x = nan"), registry()); },
                  &line);
  EXPECT_EQ(line, 6) << msg;
}

TEST(BenchConfig, UnknownPlannerListsKnownOnes) {
  int line = 0;
  const std::string msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 26, "prn="), registry()); }, &line);
  EXPECT_EQ(line, 26) << msg;
  EXPECT_NE(msg.find("unknown planner 'prn'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'prm'"), std::string::npos) << msg;
  for (const char* known : {"rrtstar", "informed_rrtstar", "bitstar", "lazyprmstar", "fmt"})
    EXPECT_NE(msg.find(known), std::string::npos) << known;

  // The same from --planners.
  BenchmarkOverrides o;
  o.planners = std::vector<std::string>{"rrtstar", "nosuch"};
  const std::string cli = configError(
      [&] { parseBenchmarkConfig(ConfigFile::parse(kValid, "test.cfg"), registry(), o); });
  EXPECT_NE(cli.find("--planners: unknown planner 'nosuch'"), std::string::npos) << cli;
}

TEST(BenchConfig, PlannerSyntaxErrors) {
  int line = 0;
  std::string msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 22, "rrtstar=yes"), registry()); }, &line);
  EXPECT_EQ(line, 22) << msg;
  // A parameter before its instance.
  msg = configError(
      [&] { parseBenchmarkConfig(withLine(kValid, 26, "fmt.num_samples=10"), registry()); },
      &line);
  EXPECT_EQ(line, 26) << msg;
  EXPECT_NE(msg.find("before 'fmt='"), std::string::npos) << msg;
  // A label used twice.
  const ConfigFile twice = withLine(kValid, 28, "prm.name=RRTstar-range5");
  const BenchmarkConfig c = parseBenchmarkConfig(twice, registry());
  msg = configError([&] { instantiatePlanners(c, registry(), makeProbeSpaceInformation()); },
                    &line);
  EXPECT_NE(msg.find("used twice"), std::string::npos) << msg;
}

TEST(BenchConfig, UnknownParameterOfKnownPlanner) {
  const BenchmarkConfig c =
      parseBenchmarkConfig(withLine(kValid, 23, "rrtstar.rnage=5"), registry());
  int line = 0;
  const std::string msg =
      configError([&] { instantiatePlanners(c, registry(), makeProbeSpaceInformation()); }, &line);
  EXPECT_EQ(line, 23) << msg;
  EXPECT_NE(msg.find("no parameter 'rnage'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("range"), std::string::npos) << msg;       // the declared ones are listed
  EXPECT_NE(msg.find("goal_bias"), std::string::npos) << msg;
}

TEST(BenchConfig, ParameterValueOutOfDeclaredRangeOrOfWrongType) {
  struct Case {
    const char* line;
    const char* expect;
  };
  // RRT*'s goal_bias is declared "0.:.05:1.", PRM's max_nearest_neighbors "8:1:1000" (unsigned).
  const Case cases[] = {
      {"rrtstar.goal_bias=1.5", "outside its declared range [0, 1]"},
      {"rrtstar.goal_bias=nan", "finite real"},
      {"rrtstar.goal_bias=abc", "finite real"},
      {"rrtstar.delay_collision_checking=perhaps", "boolean"},
      {"rrtstar.max_nearest_neighbors=1", ""},  // not an RRT* parameter: unknown
  };
  for (const auto& cs : cases) {
    const BenchmarkConfig c = parseBenchmarkConfig(withLine(kValid, 23, cs.line), registry());
    int line = 0;
    const std::string msg = configError(
        [&] { instantiatePlanners(c, registry(), makeProbeSpaceInformation()); }, &line);
    EXPECT_EQ(line, 23) << cs.line << ": " << msg;
    EXPECT_NE(msg.find(cs.expect), std::string::npos) << cs.line << ": " << msg;
  }
  for (const char* bad : {"prm.max_nearest_neighbors = -3", "prm.max_nearest_neighbors = 2",
                          "prm.max_nearest_neighbors = 7.5"}) {
    const BenchmarkConfig c = parseBenchmarkConfig(withLine(kValid, 27, bad), registry());
    int line = 0;
    const std::string msg = configError(
        [&] { instantiatePlanners(c, registry(), makeProbeSpaceInformation()); }, &line);
    EXPECT_EQ(line, 27) << bad << ": " << msg;
  }
}

// improved_astar's `preset` goes first whatever its place among the instance's keys, so that the
// other keys refine it; a preset that is not declared is a bad value with its line.
TEST(BenchConfig, PresetIsAppliedBeforeTheOtherKeys) {
  std::string text = kValid;
  text += "improved_astar=\n"              // 29
          "improved_astar.beta=1.25\n"     // 30
          "improved_astar.preset=fast\n"   // 31
          "improved_astar.name=Fast125\n"; // 32
  const PlannerRegistry reg = skyplanPlannerRegistry();
  const BenchmarkConfig c = parseBenchmarkConfig(ConfigFile::parse(text, "test.cfg"), reg);
  const auto inst = instantiatePlanners(c, reg, makeProbeSpaceInformation());
  ASSERT_EQ(inst.size(), 5u);
  const auto* gp = dynamic_cast<const GridPlanner*>(inst[4].planner.get());
  ASSERT_NE(gp, nullptr);
  EXPECT_DOUBLE_EQ(gp->getBeta(), 1.25);  // the file's beta, over the preset's 1.2
  EXPECT_EQ(gp->getStride(), 2);          // the rest from the preset
  EXPECT_TRUE(gp->getRefine());

  int line = 0;
  const BenchmarkConfig bad = parseBenchmarkConfig(
      withLine(text, 31, "improved_astar.preset=quick"), reg);
  const std::string msg =
      configError([&] { instantiatePlanners(bad, reg, makeProbeSpaceInformation()); }, &line);
  EXPECT_EQ(line, 31);
  EXPECT_NE(msg.find("preset"), std::string::npos) << msg;
  EXPECT_NE(msg.find("quick"), std::string::npos) << msg;
}

TEST(BenchConfig, CommandLineOverridesTheFile) {
  ConfigFile cfg = ConfigFile::parse(kValid, "test.cfg");
  BenchmarkOverrides o;
  o.runs = "2";
  o.time_limit = "0.5";
  o.output = "elsewhere";
  o.planners = std::vector<std::string>{"RRTstar-range5", "fmt"};
  applyOverrides(cfg, o);
  const BenchmarkConfig c = parseBenchmarkConfig(cfg, registry(), o);
  EXPECT_EQ(c.benchmark.run_count, 2u);
  EXPECT_DOUBLE_EQ(c.benchmark.time_limit, 0.5);
  EXPECT_EQ(c.benchmark.output, "elsewhere");
  ASSERT_EQ(c.planners.size(), 2u);
  EXPECT_EQ(c.planners[0].label, "RRTstar-range5");  // by label, with its parameters
  EXPECT_EQ(c.planners[0].params.size(), 1u);
  EXPECT_EQ(c.planners[1].type, "fmt");  // not in the file: a default instance

  ConfigFile bad = ConfigFile::parse(kValid, "test.cfg");
  BenchmarkOverrides ob;
  ob.runs = "many";
  applyOverrides(bad, ob);
  const std::string msg = configError([&] { parseBenchmarkConfig(bad, registry(), ob); });
  EXPECT_NE(msg.find("from the command line"), std::string::npos) << msg;
}

TEST(PlannerRegistry, KnowsTheIssuesPlannersAndRejectsOthers) {
  const PlannerRegistry& r = registry();
  const auto si = makeProbeSpaceInformation();
  for (const auto& name : r.names()) {
    const auto p = r.create(name, si);
    ASSERT_TRUE(p) << name;
    EXPECT_EQ(p->getSpaceInformation(), si) << name;
  }
  EXPECT_THROW(r.create("nosuch", si), UnknownPlannerError);
  PlannerRegistry mine;
  EXPECT_THROW(mine.add("Bad Name", "x", [](const auto&) { return nullptr; }),
               std::invalid_argument);
  EXPECT_THROW(mine.add("ok", "x", PlannerFactory()), std::invalid_argument);
}

TEST(PlannerRegistry, ParameterTypesAndRanges) {
  const auto p = registry().create("rrtstar", makeProbeSpaceInformation());
  const auto params = describeParams(*p);
  bool sawRange = false;
  for (const auto& info : params) {
    if (info.name == "range") {
      sawRange = true;
      EXPECT_EQ(info.type, ParamType::Real);
      EXPECT_FALSE(info.range.empty());
    }
    if (info.name == "delay_collision_checking") {
      EXPECT_EQ(info.type, ParamType::Bool);
    }
  }
  EXPECT_TRUE(sawRange);
  setPlannerParam(*p, "delay_collision_checking", "false", "x");
  std::string v;
  ASSERT_TRUE(p->params().getParam("delay_collision_checking", v));
  EXPECT_EQ(v, "0");
  try {
    setPlannerParam(*p, "goal_bias", "-0.1", "x");
    FAIL() << "no error";
  } catch (const PlannerParamError& e) {
    EXPECT_EQ(e.kind(), ParamErrorKind::OutOfRange);
  }
}

TEST(BenchConfig, KnownKeysAreRead) {
  // Every key of knownConfigKeys (what the unknown-key warnings accept), in a valid file: the
  // parsers read every one, and read no key that is not in the list.
  std::string text = "[problem]\nstart.x=1.5\nstart.y=1.5\nstart.z=1.5\ngoal.x=8.5\ngoal.y=8.5\n"
                     "goal.z=1.5\nname=k\nobjective=length\nframe=map\n[map]\n";
  const std::map<std::string, std::string> values = {
      {"source", "generate"}, {"size", "10 10 4"},   {"resolution", "1"},   {"density", "0.1"},
      {"seed", "2"},          {"footprint", "2 3"},  {"height", "2 3"},     {"spacing", "1"},
      {"buffer", "0.5"},      {"unknown", "free"},   {"mem_limit", "100"},  {"extent", "file"},
      {"margin", "0"},        {"headroom", "5"},     {"ground", "auto"},    {"lod", "0"},
      {"level_height", "3"},  {"storey_height", "3"}, {"height_key", "h"}, {"missing_height", "skip"},
      {"max_height", "100"},  {"time_limit", "1"},   {"run_count", "1"},    {"simplify", "0"},
      {"save_paths", "none"}, {"output", "o"},       {"update_interval", "0.1"},
      {"export_paths", "csv"},
      {"uav_radius", "0"},
      {"max_speed", "8"},     {"max_accel", "2"},    {"max_climb", "2"},    {"max_descent", "1"},
      {"crs", "EPSG:28992"},  {"origin", "155000 463000 0"}, {"vertical_datum", "NAP"},
      {"ground_z", "0"},      {"ground_altitude", "0"},
      {"ceiling", "4"},      {"floor", "0"},        {"altitude", "agl"}};
  std::string bench = "[benchmark]\n", vehicle = "[vehicle]\n", airspace = "[airspace]\n";
  for (const auto& k : knownConfigKeys()) {
    const std::string sec = k.substr(0, k.find('.')), bare = k.substr(k.find('.') + 1);
    if (sec == "problem") continue;
    (sec == "map" ? text : sec == "vehicle" ? vehicle : sec == "airspace" ? airspace : bench) += bare + " = " + values.at(bare) + "\n";
  }
  const ConfigFile cfg = ConfigFile::parse(text + vehicle + airspace + bench + "[planner]\nrrtconnect=\n", "k.cfg");
  const BenchmarkConfig c = parseBenchmarkConfig(cfg, registry());
  for (const auto& e : cfg.unused()) EXPECT_EQ(e.key.rfind("planner.", 0), 0u) << e.key << " is never read";
  const auto& known = knownConfigKeys();
  for (const auto& k : cfg.askedKeys())
    EXPECT_NE(std::find(known.begin(), known.end(), k), known.end())
        << k << " is read but missing from knownConfigKeys (it would warn as unknown)";
  // This generated map ignores the city keys, `unknown` and `ground_altitude`: warnings, no
  // unknown-key warning.
  for (const auto& w : c.warnings) EXPECT_NE(w.message.find("is ignored with a generated map"), std::string::npos) << w.text();
  EXPECT_EQ(c.warnings.size(), 12u);
}

// simplify = off | length | cost; the boolean spellings of earlier versions keep their meaning
// (on = OMPL's length-driven simplifier), in any case.
TEST(BenchConfig, SimplifyIsOffLengthOrCost) {
  const std::vector<std::pair<std::string, Simplify>> cases{
      {"off", Simplify::Off},       {"0", Simplify::Off},       {"false", Simplify::Off},
      {"no", Simplify::Off},        {"OFF", Simplify::Off},     {"length", Simplify::Length},
      {"1", Simplify::Length},      {"true", Simplify::Length}, {"yes", Simplify::Length},
      {"on", Simplify::Length},     {"Length", Simplify::Length}, {"cost", Simplify::Cost},
      {" Cost ", Simplify::Cost}};
  for (const auto& [value, mode] : cases) {
    const BenchmarkConfig c =
        parseBenchmarkConfig(withLine(kValid, 18, "simplify = " + value), registry());
    EXPECT_EQ(c.benchmark.simplify, mode) << value;
    EXPECT_TRUE(c.warnings.empty()) << value;
  }
  EXPECT_STREQ(toString(Simplify::Off), "off");
  EXPECT_STREQ(toString(Simplify::Length), "length");
  EXPECT_STREQ(toString(Simplify::Cost), "cost");
  for (const char* bad : {"costs", "shortcut", "2", ""}) {
    int line = 0;
    const std::string msg = configError(
        [&] { parseBenchmarkConfig(withLine(kValid, 18, std::string("simplify = ") + bad), registry()); },
        &line);
    EXPECT_EQ(line, 18) << bad << ": " << msg;
    EXPECT_NE(msg.find("expected off, length or cost"), std::string::npos) << msg;
  }
}
