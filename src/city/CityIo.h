#pragma once
// Private helpers of the city readers: file reading and JSON parsing with MapError messages.

#include "skyplan/city/CityModel.h"
#include "skyplan/map/UrbanMap.h"

#include <nlohmann/json.hpp>

#include <string>

namespace skyplan {
namespace city_detail {

/// The whole file as text. Throws MapError for a missing, unreadable or empty file.
std::string readWholeFile(const std::string& path);

/// Parses JSON; throws MapError "<name>: invalid JSON: ... at line L, column C ...".
nlohmann::json parseJson(const std::string& text, const std::string& name);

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
