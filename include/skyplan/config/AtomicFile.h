#pragma once
/// \file AtomicFile.h
/// Outputs (logs, saved paths, maps, figures) are written to a temporary file beside the target
/// and renamed over it, so an interrupted run never leaves a truncated file that looks complete.
///
/// The rules (docs/formats.md, "Output files"):
/// - The temporary is `DIR/.NAME.skyplan-XXXXXX` (XXXXXX random, created with O_EXCL, NAME cut so
///   that the temporary fits the folder's NAME_MAX), so threads and processes writing one path
///   never share a temporary: the last rename wins and the file is never torn. The data and then
///   the folder are fsync'ed; a failure names the path and the system's reason ("No space left on
///   device") and leaves the target as it was. A process killed mid-write leaves only such a
///   hidden, recognisable temporary (safe to delete when no skyplan tool is writing there).
/// - A target that is a FIFO, a device, a socket or a directory is refused ("is a FIFO: refusing
///   to replace it"), as is a regular file without any write permission (mode 0444), also for
///   root. A symbolic link is written through: its final target is replaced and the link kept.
///   A replaced file keeps its permission bits; a new one gets 0666 minus the umask.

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
/// Calls `write(stream)` (into memory), then writes the text to `path` atomically.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);
/// For writers that need a file name (e.g. OctoMap, OMPL): `write(tmp_path)` must write the
/// (already created, empty) file tmp_path; it is synced and renamed to `path` when write returns
/// true. The temporary is removed on failure.
void writePathAtomically(const std::string& path, const std::function<bool(const std::string&)>& write);

/// Whether `name` (a file name without folder) is a temporary left by the writers above.
bool isAtomicTemporaryName(const std::string& name);

/// An output folder held by one writer for its lifetime. The constructor creates `dir` if needed,
/// checks that it can be written (a 4 KiB probe file is written, synced and removed, so a
/// read-only or full file system fails here, before any work is done), then takes an exclusive
/// flock on `DIR/.skyplan.lock`, which records the holder's pid and tool. Throws OutputError:
/// "output folder 'DIR' is in use by another planbench (pid N)", or names the reason. The lock
/// ends with the object (or the process); the small lock file stays.
class OutputFolderLock {
 public:
  OutputFolderLock(const std::string& dir, const std::string& tool);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace skyplan
