#pragma once
// Shared helpers of the fuzz targets: a per-process temporary file for readers that take a path.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

namespace skyplan {
namespace fuzz {

/// Writes the input to a file named after this process (the readers under test take paths) and
/// returns its name; the extension selects the reader where a reader dispatches by name.
inline std::string writeTemp(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/skyplan_fuzz_" +
                           std::to_string(::getpid()) + ext;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace fuzz
}  // namespace skyplan
