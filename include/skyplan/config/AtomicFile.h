#pragma once
/// \file AtomicFile.h
/// Outputs (logs, saved paths, maps, figures) are written to a temporary file beside the target
/// and renamed over it, so an interrupted run never leaves a truncated file that looks complete.

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace skyplan {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` atomically. Throws OutputError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& content);
/// Calls `write(stream)` on a temporary file beside `path`, then renames it over `path`.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);
/// For writers that need a file name (e.g. OctoMap, OMPL): `write(tmp_path)` must create
/// tmp_path; it is renamed to `path` when write returns true. The temporary is removed on failure.
void writePathAtomically(const std::string& path, const std::function<bool(const std::string&)>& write);

}  // namespace skyplan
