// Fuzz target: the CityJSON reader, then the rasteriser on what it accepted (see CityFuzz.h).
#include "CityFuzz.h"
#include "skyplan/city/CityJson.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto parse = [](const std::string& text, const std::string& name) {
    return skyplan::parseCityJson(text, name);
  };
  return skyplan::fuzz::fuzzCityModel(data, size, "fuzz.city.json", parse);
}
