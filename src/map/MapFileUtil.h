#pragma once
// Private helpers of the map area: reading whole input files with clear errors.
#include "skyplan/map/UrbanMap.h"

#include <string>

namespace skyplan::detail {

/// Reads a whole file. Throws MapError naming the file for a missing or unreadable file, a
/// directory, or (when `allow_empty` is false) an empty file.
std::string readWholeFile(const std::string& path, const std::string& what, bool allow_empty = false);

}  // namespace skyplan::detail
