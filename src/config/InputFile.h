#pragma once
// Private helper of the core (config and the areas above it): the one function through which
// every input file (configs, map files of every kind, scenario files) is read, with clear errors
// (docs/formats.md). It sits in the config area, the lowest that reads files: the config reader
// uses it, and map/MapFileUtil.h builds the map readers' helpers on it.
#include <cstdint>
#include <functional>
#include <string>

namespace skyplan::detail {

/// Size cap of text inputs that are not maps: config files and Moving AI .3dscen scenarios.
constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t(64) << 20;  // 64 MiB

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

/// The size of `path` when it is a regular file (readInputFile's checks, nothing read); errors
/// go through `fail` as there.
std::uint64_t regularInputFileSize(const std::string& path, const std::string& what,
                                   const ReadFail& fail);

/// "12.3 MB" (decimal megabytes, as map.mem_limit).
std::string megabytes(double bytes);

}  // namespace skyplan::detail
