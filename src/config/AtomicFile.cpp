#include "skyplan/config/AtomicFile.h"

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace skyplan {

namespace {

const char kTempMarker[] = ".skyplan-";
constexpr std::size_t kRandomChars = 6;

std::string why(int err) { return std::strerror(err); }

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw OutputError("cannot write '" + path + "': " + reason);
}

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string baseOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// The final target of `path`: symbolic links are followed (relative ones from the link's
/// folder), so that writing replaces the file a link points to and keeps the link.
std::string resolveLinks(const std::string& path) {
  std::string cur = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(cur.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return cur;
    std::vector<char> buf(PATH_MAX + 1);
    const ssize_t n = ::readlink(cur.c_str(), buf.data(), buf.size() - 1);
    if (n < 0) fail(path, why(errno));
    const std::string target(buf.data(), static_cast<std::size_t>(n));
    cur = (!target.empty() && target[0] == '/') ? target : folderOf(cur) + "/" + target;
  }
  fail(path, why(ELOOP));
}

const char* kindOf(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISDIR(mode)) return "a directory";
  return "not a regular file";
}

std::string randomSuffix() {
  static const char chars[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  static std::atomic<unsigned long long> counter{0};
  thread_local std::mt19937_64 rng([] {
    std::random_device rd;
    return (static_cast<unsigned long long>(rd()) << 32) ^ rd() ^
           (static_cast<unsigned long long>(::getpid()) << 16) ^ counter.fetch_add(1);
  }());
  std::string s;
  for (std::size_t i = 0; i < kRandomChars; ++i) s += chars[rng() % (sizeof(chars) - 1)];
  return s;
}

/// A new, empty temporary beside `target` (O_EXCL: never shared), mode 0666 minus the umask.
/// Returns -1 with the reason in `err`.
int createTemporary(const std::string& target, std::string& tmp, int& err) {
  const std::string dir = folderOf(target);
  long nameMax = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (nameMax <= 0) nameMax = NAME_MAX;
  const std::size_t overhead = 1 + (sizeof(kTempMarker) - 1) + kRandomChars;
  std::string base = baseOf(target);
  if (base.size() + overhead > static_cast<std::size_t>(nameMax)) {
    base.resize(static_cast<std::size_t>(nameMax) > overhead ? std::size_t(nameMax) - overhead : 0);
    // Do not cut a UTF-8 sequence in half.
    while (!base.empty() && (static_cast<unsigned char>(base.back()) & 0xC0) == 0x80) base.pop_back();
    if (!base.empty() && (static_cast<unsigned char>(base.back()) & 0x80)) base.pop_back();
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    tmp = dir + "/." + base + kTempMarker + randomSuffix();
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    err = errno;
    if (err != EEXIST) return -1;
  }
  return -1;
}

void writeAll(int fd, const std::string& content, const std::string& reported) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(reported, why(errno));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void syncFolder(const std::string& dir, const std::string& reported) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename is done; a folder we cannot open cannot be synced either
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL && err != EROFS) fail(reported, "syncing its folder: " + why(err));
}

/// The common path: checks the target, creates the temporary, lets `fill` write it (through the
/// open descriptor or by name), syncs, renames and syncs the folder.
void replaceAtomically(const std::string& path, const std::function<void(int, const std::string&)>& fill) {
  if (path.empty()) throw OutputError("cannot write '': empty file name");
  const std::string target = resolveLinks(path);
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (exists) {
    if (!S_ISREG(st.st_mode)) fail(path, std::string("is ") + kindOf(st.st_mode) + ": refusing to replace it");
    if ((st.st_mode & 0222) == 0) {
      std::ostringstream mode;
      mode << std::oct << (st.st_mode & 07777);
      fail(path, "is read-only (mode 0" + mode.str() + "): refusing to replace it");
    }
    if (::access(target.c_str(), W_OK) != 0) fail(path, why(errno));
  }
  std::string tmp;
  int err = 0;
  const int fd = createTemporary(target, tmp, err);
  if (fd < 0) fail(path, "cannot create a temporary file in '" + folderOf(target) + "': " + why(err));
  bool closed = false;
  try {
    if (exists) {
      ::fchmod(fd, st.st_mode & 07777);
      if (::geteuid() == 0 && ::fchown(fd, st.st_uid, st.st_gid) != 0) {
        // Keeping the owner is best effort (e.g. a file system without owners).
      }
    }
    fill(fd, tmp);
    if (::fsync(fd) != 0) fail(path, why(errno));
    closed = true;
    if (::close(fd) != 0) fail(path, why(errno));
  } catch (...) {
    if (!closed) ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, why(err));
  }
  syncFolder(folderOf(target), path);
}

}  // namespace

bool isAtomicTemporaryName(const std::string& name) {
  const std::size_t marker = sizeof(kTempMarker) - 1;
  if (name.size() < 1 + marker + kRandomChars || name[0] != '.') return false;
  return name.compare(name.size() - kRandomChars - marker, marker, kTempMarker) == 0;
}

void writePathAtomically(const std::string& path,
                         const std::function<bool(const std::string&)>& write) {
  replaceAtomically(path, [&](int fd, const std::string& tmp) {
    if (!write(tmp)) fail(path, "the writer failed");
    // A writer that replaced tmp (its own rename) leaves fd on the old inode: sync by name.
    const int byName = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
    if (byName < 0) fail(path, why(errno));
    const int rc = ::fsync(byName);
    const int err = errno;
    ::close(byName);
    if (rc != 0) fail(path, why(err));
    (void)fd;
  });
}

void writeFileAtomically(const std::string& path,
                         const std::function<void(std::ostream&)>& write) {
  std::ostringstream text;
  write(text);
  if (!text) fail(path, "the writer failed");
  writeFileAtomically(path, text.str());
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  replaceAtomically(path, [&](int fd, const std::string&) { writeAll(fd, content, path); });
}

OutputFolderLock::OutputFolderLock(const std::string& dir, const std::string& tool) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output folder '" + dir + "': " + ec.message());
  if (!std::filesystem::is_directory(dir, ec))
    throw OutputError("output folder '" + dir + "' is not a folder");

  // The probe: a file written, synced and removed, so a read-only or full file system is found
  // now. Named like a temporary, so that a kill at this moment leaves a recognisable file.
  {
    std::string probe;
    int err = 0;
    const int fd = createTemporary(dir + "/probe", probe, err);
    if (fd < 0) throw OutputError("output folder '" + dir + "' is not writable: " + why(err));
    const std::string block(4096, '\0');
    const char* p = block.data();
    std::size_t left = block.size();
    while (left > 0 && err == 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0) {
        if (errno != EINTR) err = errno;
        continue;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    if (err == 0 && ::fsync(fd) != 0) err = errno;
    ::close(fd);
    ::unlink(probe.c_str());
    if (err != 0) throw OutputError("output folder '" + dir + "' is not writable: " + why(err));
  }

  const std::string lockPath = dir + "/.skyplan.lock";
  fd_ = ::open(lockPath.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw OutputError("cannot create lock file '" + lockPath + "': " + why(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    char buf[128] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof(buf) - 1, 0);
    if (n > 0) holder.assign(buf, static_cast<std::size_t>(n));
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw OutputError("cannot lock '" + lockPath + "': " + why(err));
    std::istringstream in(holder);
    long pid = 0;
    std::string who;
    in >> pid >> who;
    throw OutputError("output folder '" + dir + "' is in use by another " +
                      (who.empty() ? std::string("skyplan tool") : who) + " (pid " +
                      (pid > 0 ? std::to_string(pid) : std::string("unknown")) + ")");
  }
  const std::string line = std::to_string(::getpid()) + " " + tool + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, line.data(), line.size(), 0) < 0) {
    // The pid is only for the message of a second writer; the lock itself holds.
  }
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace skyplan
