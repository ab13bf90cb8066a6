// Fuzz target: the CityJSON reader, then the rasteriser on what it accepted (a small resolution
// cap keeps the grid small). Bad input must end in MapError (or GridError for an impossible
// grid); anything else is a finding.
#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/map/UrbanMap.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skyplan;
  const std::string text(reinterpret_cast<const char*>(data), size);
  CityModel model;
  try {
    model = parseCityJson(text, "fuzz.city.json");
  } catch (const MapError&) {
    return 0;
  }
  MapConfig cfg;
  cfg.source = cfg.source_path = "fuzz.city.json";
  cfg.resolution = 4.0;
  cfg.mem_limit_mb = 16.0;  // the loader must refuse bigger grids before allocating
  try {
    (void)buildCityMap(model, cfg);
  } catch (const MapError&) {
  } catch (const GridError&) {
  }
  return 0;
}
