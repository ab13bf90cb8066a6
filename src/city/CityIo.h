#pragma once
// Private helpers of the city readers: file reading and JSON parsing with MapError messages.

#include "skyplan/city/CityModel.h"
#include "skyplan/map/UrbanMap.h"

#include <nlohmann/json.hpp>

#include <string>

namespace skyplan {
namespace city_detail {

/// The whole file as text (through detail::readInputFile: regular files only). Throws MapError
/// for a missing, unreadable, non-regular or empty file, and, before reading, for a file whose
/// load (its text and parsed document, detail::kJsonLoadFactor times its size) would exceed
/// `mem_limit_mb`.
std::string readWholeFile(const std::string& path, double mem_limit_mb = 8192.0);

/// Parses JSON; throws MapError "<name>: invalid JSON: ... at line L, column C ...", and stops
/// with a MapError when the text plus the parsed document would exceed `mem_limit_mb` (the
/// document's memory is counted as it is built) or an allocation fails.
nlohmann::json parseJson(const std::string& text, const std::string& name,
                         double mem_limit_mb = 8192.0);

/// A MapError whose message starts with the file name.
[[noreturn]] void fail(const std::string& name, const std::string& what);

/// Readers of a parsed document (CityJson.cpp, GeoJson.cpp). Throw MapError.
CityModel readCityJsonDocument(const nlohmann::json& doc, const std::string& name,
                               const CityReadOptions& options);
CityModel readGeoJsonDocument(const nlohmann::json& doc, const std::string& name,
                              const CityReadOptions& options);

/// The file name without its folders, for messages and descriptions.
std::string baseName(const std::string& path);

}  // namespace city_detail
}  // namespace skyplan
