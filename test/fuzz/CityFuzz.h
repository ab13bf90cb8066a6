#pragma once
// The body of the city-model fuzz targets: a reader (CityJSON or GeoJSON), then the rasteriser on
// what it accepted (a small resolution cap keeps the grid small). Bad input must end in MapError
// (or GridError for an impossible grid); anything else is a finding.
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/map/UrbanMap.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace skyplan {
namespace fuzz {

template <typename Parse>
int fuzzCityModel(const std::uint8_t* data, std::size_t size, const std::string& name,
                  Parse parse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  CityModel model;
  try {
    model = parse(text, name);
  } catch (const MapError&) {
    return 0;
  }
  MapConfig cfg;
  cfg.source = cfg.source_path = name;
  cfg.resolution = 4.0;
  cfg.mem_limit_mb = 16.0;  // the loader must refuse bigger grids before allocating
  try {
    (void)buildCityMap(model, cfg);
  } catch (const MapError&) {
  } catch (const GridError&) {
  }
  return 0;
}

}  // namespace fuzz
}  // namespace skyplan
