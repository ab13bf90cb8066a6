#include "config/InputFile.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace skyplan::detail {

namespace {

/// What a non-regular file is, for "PATH: is a FIFO, not a config file".
std::string kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// Closes the descriptor on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void failWith(const ReadFail& fail, const std::string& message) {
  fail(message);
  throw std::logic_error("readInputFile: the fail callback returned");  // callers always throw
}

/// Opens `path` for reading without blocking and checks it is a regular file; returns its size.
std::uint64_t openRegular(const std::string& path, const std::string& what, const ReadFail& fail,
                          Fd& f) {
  if (path.empty()) failWith(fail, "no " + what + " given (empty path)");
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (f.fd < 0) {
    const int e = errno;
    // A directory cannot be opened on some systems with O_RDONLY semantics of their own; say so.
    if (e == EISDIR) failWith(fail, "is a directory, not a " + what);
    failWith(fail, "cannot open " + what + ": " + std::strerror(e));
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) failWith(fail, "cannot stat " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) failWith(fail, "is " + kindOf(st.st_mode) + ", not a " + what);
  return static_cast<std::uint64_t>(st.st_size);
}

std::string sizeText(std::uint64_t bytes) {
  return std::to_string(bytes) + " bytes (" + megabytes(double(bytes)) + ")";
}

}  // namespace

std::string megabytes(double bytes) {
  char buf[64];
  const double mb = bytes / 1e6;
  std::snprintf(buf, sizeof buf, mb < 10 ? "%.1f MB" : "%.0f MB", mb);
  return buf;
}

std::string readInputFile(const std::string& path, const std::string& what,
                          std::uint64_t max_bytes, const ReadFail& fail, bool allow_empty,
                          const std::function<void(std::uint64_t)>& before_read) {
  Fd f;
  const std::uint64_t size = openRegular(path, what, fail, f);
  if (size > max_bytes) {
    failWith(fail, what + " is " + sizeText(size) + ", over the cap of " + sizeText(max_bytes) +
                       " for this input (docs/formats.md)");
  }
  if (before_read) before_read(size);
  std::string text;
  try {
    text.resize(static_cast<std::size_t>(size));
  } catch (const std::bad_alloc&) {
    failWith(fail, "out of memory while reading the " + what + ": needed about " +
                       megabytes(double(size)) + " for its text");
  }
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(f.fd, &text[got], text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      failWith(fail, "read error in " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;  // shrank while read
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  // A file that grew while read (or a regular file whose size fstat() does not know, as in
  // /proc) is read on in chunks, up to the cap.
  char chunk[65536];
  for (;;) {
    const ssize_t n = ::read(f.fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      failWith(fail, "read error in " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    if (text.size() + std::uint64_t(n) > max_bytes)
      failWith(fail, what + " grew past the cap of " + sizeText(max_bytes) + " while it was read");
    try {
      text.append(chunk, static_cast<std::size_t>(n));
    } catch (const std::bad_alloc&) {
      failWith(fail, "out of memory while reading the " + what + ": needed about " +
                         megabytes(double(text.size()) + double(n)) + " for its text");
    }
  }
  if (!allow_empty && text.empty()) failWith(fail, what + " is empty");
  return text;
}

std::uint64_t regularInputFileSize(const std::string& path, const std::string& what,
                                   const ReadFail& fail) {
  Fd f;
  return openRegular(path, what, fail, f);
}

}  // namespace skyplan::detail
