// Fuzz target: the GeoJSON reader, then the rasteriser on what it accepted (see CityFuzz.h).
#include "CityFuzz.h"
#include "skyplan/city/GeoJson.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto parse = [](const std::string& text, const std::string& name) {
    return skyplan::parseGeoJson(text, name);
  };
  return skyplan::fuzz::fuzzCityModel(data, size, "fuzz.geojson", parse);
}
