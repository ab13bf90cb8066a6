// Fuzz target: the INI config reader and every section parser behind it ([map] incl. the city
// keys, [problem], [benchmark]/[planner]). Bad input must end in ConfigError (file:line); any
// other exception or a crash is a finding.
#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/PlannerRegistry.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skyplan;
  static const PlannerRegistry registry = PlannerRegistry::ompl();
  const std::string text(reinterpret_cast<const char*>(data), size);
  ConfigFile cfg;
  try {
    cfg = ConfigFile::parse(text, "fuzz.cfg");
  } catch (const ConfigError& e) {
    if (e.file() != "fuzz.cfg") std::abort();  // the message must name the input
    return 0;
  }
  try {
    (void)parseMapConfig(cfg);
  } catch (const ConfigError&) {
  }
  try {
    (void)parseProblemConfig(cfg);
  } catch (const ConfigError&) {
  }
  try {
    (void)parseBenchmarkConfig(cfg, registry);
  } catch (const ConfigError&) {
  }
  (void)unknownMapProblemKeys(cfg);
  return 0;
}
