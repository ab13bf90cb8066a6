#pragma once
// Private helpers of the map area: the map readers' file access (config/InputFile.h's reader
// with MapError), and the memory estimates of a map load (docs/formats.md, mem_limit row).
#include "config/InputFile.h"
#include "skyplan/map/UrbanMap.h"

#include <cstdint>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>

namespace skyplan::detail {

/// Size cap of a map file read without a map.mem_limit (the library readers called directly):
/// the default map.mem_limit, 8192 MB.
constexpr std::uint64_t kMaxMapFileBytes = std::uint64_t(8192) * 1000 * 1000;

/// readInputFile with MapError("<path>: <message>").
std::string readWholeFile(const std::string& path, const std::string& what, bool allow_empty = false,
                          std::uint64_t max_bytes = kMaxMapFileBytes);

/// The size of `path` when it is a regular file (same checks as readInputFile, nothing read),
/// for the memory estimate of a load before its reader runs. Throws MapError.
std::uint64_t inputFileSize(const std::string& path, const std::string& what);

/// The first bytes (at most `max_bytes`) of `path` when it is a regular file, else "": for
/// sniffing a format or a header without reading a FIFO or a device.
std::string regularFileHead(const std::string& path, std::size_t max_bytes = 63);

/// Peak memory of parsing a JSON map file with nlohmann-json, as a multiple of its size: the
/// text plus its parsed document, measured on the repository's CityJSON (data/delft.json) and on
/// synthetic CityJSON / GeoJSON files (docs/formats.md). The load is refused before reading when
/// this estimate exceeds map.mem_limit; the parse itself also counts the document's memory and
/// stops at map.mem_limit (a document denser than the estimate).
constexpr double kJsonLoadFactor = 14.0;

/// Runs a reader, turning an allocation failure (std::bad_alloc, or std::length_error from a
/// size past what a container holds) into MapError "<path>: out of memory while reading the
/// <what>: ..." with the file's size, so that no reader lets a bare std::bad_alloc escape.
std::string outOfMemoryMessage(const std::string& path, const std::string& what);
/// The MapError of guardAllocation (buildMap rethrows it with what the whole load needs).
class OutOfMemoryError : public MapError {
 public:
  using MapError::MapError;
};
template <class F>
auto guardAllocation(const std::string& path, const std::string& what, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const std::bad_alloc&) {
    throw OutOfMemoryError(outOfMemoryMessage(path, what));
  } catch (const std::length_error&) {
    throw OutOfMemoryError(outOfMemoryMessage(path, what));
  }
}

}  // namespace skyplan::detail
