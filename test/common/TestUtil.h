#pragma once
// Helpers shared by the test programs: reading and writing whole files, running a command and
// capturing its output, a small tmpfs for the full-disk tests, and expecting an exception whose
// message names given fragments. (skyplan_add_test puts test/ on the include path.)
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>
#include <sstream>
#include <string>
#include <sys/mount.h>
#include <sys/wait.h>

namespace skyplan {
namespace testutil {

/// The whole file, as bytes ("" when it cannot be read).
inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `bytes` to `path` (truncating) and returns `path`.
inline std::string writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

struct CliRun {
  int rc = -1;      ///< exit status; -1 when it did not exit normally (or could not start)
  std::string out;  ///< what the command wrote to its stdout
};

/// Runs `command` through the shell (redirections included) and captures its stdout.
inline CliRun runCommand(const std::string& command) {
  CliRun r;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// A small tmpfs (root only; the tests that need one skip when `mounted` is false).
struct Tmpfs {
  std::filesystem::path dir;
  bool mounted = false;
  Tmpfs(const std::filesystem::path& d, const std::string& options) : dir(d) {
    std::filesystem::create_directories(d);
    mounted = ::mount("tmpfs", d.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
};

/// Expects `f` to throw E whose what() contains every one of `parts`.
template <class E>
void expectThrowWith(const std::function<void()>& f, const std::vector<std::string>& parts,
                     const std::string& context = "") {
  try {
    f();
    ADD_FAILURE() << context << ": no exception";
  } catch (const E& e) {
    for (const std::string& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << context << ": '" << e.what() << "' lacks '" << p << "'";
  }
}

}  // namespace testutil
}  // namespace skyplan
