#pragma once
// Private helpers of the map area: the one function through which every input file (configs,
// map files of every kind, scenario files) is read, with clear errors, and the memory
// estimates of a map load (docs/formats.md, mem_limit row).
#include "skyplan/map/UrbanMap.h"

#include <cstdint>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>

namespace skyplan::detail {

/// Size cap of text inputs that are not maps: config files and Moving AI .3dscen scenarios.
constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t(64) << 20;  // 64 MiB
/// Size cap of a map file read without a map.mem_limit (the library readers called directly):
/// the default map.mem_limit, 8192 MB.
constexpr std::uint64_t kMaxMapFileBytes = std::uint64_t(8192) * 1000 * 1000;

/// Throws the caller's error type with `message` (which does not repeat the path).
using ReadFail = std::function<void(const std::string& message)>;

/// Reads the whole of `path`, the single entry of every input reader. The file is opened
/// without blocking (O_NONBLOCK: opening a FIFO with no writer would block), then the opened
/// descriptor is fstat()ed (no stat-then-open race): anything but a regular file (reached
/// directly or through symlinks) is refused ("is a FIFO", "is a character device", "is a
/// directory", ...); a file over `max_bytes` is refused before anything is read, with its size
/// and the cap; `before_read(size)`, when given, may refuse the size too (the memory estimate
/// of a map load). At most `max_bytes` are read: a file that grows past the cap while it is
/// read is refused. An allocation failure is reported with the size. Errors go through `fail`
/// ("cannot open <what>: <reason>", "<what> is empty" when `allow_empty` is false, ...).
std::string readInputFile(const std::string& path, const std::string& what,
                          std::uint64_t max_bytes, const ReadFail& fail, bool allow_empty = false,
                          const std::function<void(std::uint64_t size)>& before_read = {});

/// readInputFile with MapError("<path>: <message>").
std::string readWholeFile(const std::string& path, const std::string& what, bool allow_empty = false,
                          std::uint64_t max_bytes = kMaxMapFileBytes);

/// The size of `path` when it is a regular file (same checks as readInputFile, nothing read),
/// for the memory estimate of a load before its reader runs. Throws MapError.
std::uint64_t inputFileSize(const std::string& path, const std::string& what);

/// The first bytes (at most `max_bytes`) of `path` when it is a regular file, else "": for
/// sniffing a format or a header without reading a FIFO or a device.
std::string regularFileHead(const std::string& path, std::size_t max_bytes = 63);

/// "12.3 MB" (decimal megabytes, as map.mem_limit).
std::string megabytes(double bytes);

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
