// The atomic writer (skyplan/config/AtomicFile.h, docs/formats.md "Output files"): concurrent
// writers of one path never tear the file or fail, targets that are not regular files or are
// read-only are refused, links are written through, 251-255 byte names work, a full disk is
// reported with the system's reason and leaves the old file, a killed writer leaves only a
// recognisable temporary, and the output-folder lock and probe.
#include "common/TestUtil.h"
#include "skyplan/config/AtomicFile.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace skyplan;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(SKYPLAN_BINARY_DIR) / "test-atomic-tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string readAll(const fs::path& p) { return skyplan::testutil::readFile(p.string()); }

std::vector<std::string> temporariesIn(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (isAtomicTemporaryName(e.path().filename().string())) out.push_back(e.path().filename());
  return out;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

using skyplan::testutil::Tmpfs;

/// Fills the file system holding `dir` until a write fails.
void fill(const fs::path& dir) {
  const int fd = ::open((dir / "filler").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  const std::string block(4096, 'f');
  while (::write(fd, block.data(), block.size()) > 0) {
  }
  if (::write(fd, block.data(), 1) < 0) {
    // the last partial block did not fit either: the file system is full
  }
  ::close(fd);
}

}  // namespace

TEST(AtomicFile, WritesReplacesAndKeepsTheMode) {
  const fs::path dir = tempDir("basic");
  const std::string p = (dir / "out.txt").string();
  writeFileAtomically(p, "first\n");
  EXPECT_EQ(readAll(p), "first\n");
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(fs::status(p).permissions(), fs::perms(0666 & ~mask));
  ::chmod(p.c_str(), 0640);
  writeFileAtomically(p, [](std::ostream& os) { os << "second\n"; });
  EXPECT_EQ(readAll(p), "second\n");
  EXPECT_EQ(fs::status(p).permissions(), fs::perms(0640));
  // A writer that needs a file name.
  writePathAtomically(p, [](const std::string& tmp) {
    std::ofstream(tmp) << "third\n";
    return true;
  });
  EXPECT_EQ(readAll(p), "third\n");
  EXPECT_NE(errorOf([&] { writePathAtomically(p, [](const std::string&) { return false; }); }), "");
  EXPECT_EQ(readAll(p), "third\n");
  EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(AtomicFile, ConcurrentWritersOfOnePathNeverTearOrFail) {
  const fs::path dir = tempDir("concurrent");
  const std::string p = (dir / "shared.log").string();
  constexpr int kThreads = 6, kWrites = 20;
  // Writer t writes 'a'+t repeated (t+1)*20000 times: any mix or truncation is detectable.
  auto payload = [](int t) { return std::string(std::size_t(t + 1) * 20000, char('a' + t)); };
  writeFileAtomically(p, payload(0));
  std::atomic<int> errors{0}, torn{0}, running{kThreads};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kWrites; ++i) {
        try {
          writeFileAtomically(p, payload(t));
        } catch (const std::exception&) {
          ++errors;
        }
      }
      --running;
    });
  std::thread reader([&] {
    while (running.load() > 0) {
      const std::string s = readAll(p);
      const int t = s.empty() ? -1 : s[0] - 'a';
      if (t < 0 || t >= kThreads || s != payload(t)) ++torn;
    }
  });
  for (auto& th : threads) th.join();
  reader.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(torn.load(), 0);
  EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(AtomicFile, RefusesTargetsThatAreNotRegularFiles) {
  const fs::path dir = tempDir("special");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string e = errorOf([&] { writeFileAtomically(fifo.string(), "x"); });
  EXPECT_NE(e.find("'" + fifo.string() + "': is a FIFO: refusing to replace it"), std::string::npos)
      << e;
  EXPECT_TRUE(fs::is_fifo(fifo));
  e = errorOf([&] { writeFileAtomically("/dev/null", "x"); });
  EXPECT_NE(e.find("is a character device: refusing to replace it"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  fs::create_directory(dir / "sub");
  e = errorOf([&] { writeFileAtomically((dir / "sub").string(), "x"); });
  EXPECT_NE(e.find("is a directory: refusing to replace it"), std::string::npos) << e;
  // A link to a FIFO is refused as well (the link is followed).
  fs::create_symlink("pipe", dir / "to_pipe");
  e = errorOf([&] { writeFileAtomically((dir / "to_pipe").string(), "x"); });
  EXPECT_NE(e.find("is a FIFO"), std::string::npos) << e;
  // A folder that does not exist: the system's reason.
  e = errorOf([&] { writeFileAtomically((dir / "no" / "such.txt").string(), "x"); });
  EXPECT_NE(e.find("No such file or directory"), std::string::npos) << e;
  EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(AtomicFile, RefusesReadOnlyFilesAlsoForRoot) {
  const fs::path dir = tempDir("readonly");
  const fs::path p = dir / "keep.txt";
  writeFileAtomically(p.string(), "precious\n");
  ::chmod(p.c_str(), 0444);
  const std::string e = errorOf([&] { writeFileAtomically(p.string(), "x"); });
  EXPECT_NE(e.find("is read-only (mode 0444): refusing to replace it"), std::string::npos) << e;
  EXPECT_EQ(readAll(p), "precious\n");
  EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(AtomicFile, WritesThroughSymbolicLinks) {
  const fs::path dir = tempDir("links");
  fs::create_directories(dir / "real");
  writeFileAtomically((dir / "real" / "data.txt").string(), "old\n");
  fs::create_symlink("real/data.txt", dir / "link.txt");           // relative
  fs::create_symlink(dir / "link.txt", dir / "link2.txt");         // absolute, to a link
  writeFileAtomically((dir / "link2.txt").string(), "new\n");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_TRUE(fs::is_symlink(dir / "link2.txt"));
  EXPECT_EQ(readAll(dir / "real" / "data.txt"), "new\n");
  // A dangling link: its target is created, the link kept.
  fs::create_symlink("real/created.txt", dir / "dangling.txt");
  writeFileAtomically((dir / "dangling.txt").string(), "made\n");
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.txt"));
  EXPECT_EQ(readAll(dir / "real" / "created.txt"), "made\n");
  // A loop.
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  const std::string e = errorOf([&] { writeFileAtomically((dir / "loop_a").string(), "x"); });
  EXPECT_NE(e.find("Too many levels of symbolic links"), std::string::npos) << e;
  EXPECT_TRUE(temporariesIn(dir).empty());
  EXPECT_TRUE(temporariesIn(dir / "real").empty());
}

TEST(AtomicFile, NamesUpToNameMaxWork) {
  const fs::path dir = tempDir("long");
  for (std::size_t n : {240u, 249u, 251u, 254u, 255u}) {
    const fs::path p = dir / std::string(n, 'n');
    writeFileAtomically(p.string(), "long " + std::to_string(n));
    EXPECT_EQ(readAll(p), "long " + std::to_string(n)) << n;
  }
  // Multi-byte UTF-8 names are cut on a character boundary for the temporary.
  std::string utf;
  while (utf.size() + 2 <= 254) utf += "\xC3\xA9";  // 'é'
  writeFileAtomically((dir / utf).string(), "utf");
  EXPECT_EQ(readAll(dir / utf), "utf");
  EXPECT_TRUE(temporariesIn(dir).empty());
  EXPECT_NE(errorOf([&] { writeFileAtomically((dir / std::string(256, 'n')).string(), "x"); }), "");
}

TEST(AtomicFile, TemporaryNamesAreRecognisable) {
  EXPECT_TRUE(isAtomicTemporaryName(".run.log.skyplan-Ab3x9Z"));
  EXPECT_FALSE(isAtomicTemporaryName("run.log"));
  EXPECT_FALSE(isAtomicTemporaryName("run.log.skyplan-Ab3x9Z"));
  EXPECT_FALSE(isAtomicTemporaryName(".skyplan.lock"));
  // A writer killed mid-write leaves the target as it was and one hidden temporary.
  const fs::path dir = tempDir("killed");
  const fs::path p = dir / "result.log";
  writeFileAtomically(p.string(), "complete\n");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    writePathAtomically(p.string(), [](const std::string& tmp) {
      std::ofstream(tmp) << "half";
      ::kill(::getpid(), SIGKILL);
      return true;
    });
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(readAll(p), "complete\n");
  const auto temps = temporariesIn(dir);
  ASSERT_EQ(temps.size(), 1u);
  EXPECT_EQ(temps[0].rfind(".result.log.skyplan-", 0), 0u) << temps[0];
}

TEST(AtomicFile, WriteFailureNamesTheReasonAndKeepsTheOldFile) {
  // A file size limit (RLIMIT_FSIZE, in a child): write() fails with EFBIG.
  const fs::path dir = tempDir("efbig");
  const fs::path p = dir / "big.log";
  writeFileAtomically(p.string(), "old\n");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    struct rlimit rl {1000, 1000};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    const std::string e = errorOf([&] { writeFileAtomically(p.string(), std::string(5000, 'x')); });
    ::_exit(e.find("cannot write '" + p.string() + "': File too large") != std::string::npos ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(readAll(p), "old\n");
  EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(AtomicFile, FullDiskSaysNoSpaceLeftOnDevice) {
  const fs::path base = tempDir("full");
  Tmpfs fs64(base / "mnt", "size=64k");
  if (!fs64.mounted) GTEST_SKIP() << "cannot mount a tmpfs (not root?)";
  const fs::path p = fs64.dir / "out.log";
  writeFileAtomically(p.string(), "old\n");
  fill(fs64.dir);
  const std::string e = errorOf([&] { writeFileAtomically(p.string(), std::string(20000, 'x')); });
  EXPECT_NE(e.find("cannot write '" + p.string() + "': No space left on device"), std::string::npos)
      << e;
  EXPECT_EQ(readAll(p), "old\n");
  EXPECT_TRUE(temporariesIn(fs64.dir).empty());
  // The folder probe finds it too.
  const std::string f = errorOf([&] { OutputFolderLock lock(fs64.dir.string(), "planbench"); });
  EXPECT_NE(f.find("output folder '" + fs64.dir.string() + "' is not writable: No space left on device"),
            std::string::npos)
      << f;
}

TEST(OutputFolderLock, SecondHolderIsRefusedWithThePid) {
  const fs::path dir = tempDir("lock") / "new" / "folder";
  {
    OutputFolderLock first(dir.string(), "planbench");
    EXPECT_TRUE(fs::is_directory(dir));
    const std::string e = errorOf([&] { OutputFolderLock second(dir.string(), "planbench"); });
    EXPECT_EQ(e, "output folder '" + dir.string() + "' is in use by another planbench (pid " +
                     std::to_string(::getpid()) + ")");
  }
  OutputFolderLock again(dir.string(), "planbench");  // released with the first
  EXPECT_TRUE(temporariesIn(dir).empty());            // the probe is gone
  const fs::path file = dir / "plain";
  writeFileAtomically(file.string(), "x");
  const std::string e = errorOf([&] { OutputFolderLock l(file.string(), "planbench"); });
  EXPECT_NE(e.find("cannot create output folder"), std::string::npos) << e;
}

TEST(OutputFolderLock, ReadOnlyFolderIsFoundByTheProbe) {
  const fs::path base = tempDir("rofolder");
  Tmpfs ro(base / "mnt", "ro,size=64k");
  if (!ro.mounted) {
    if (::geteuid() == 0) GTEST_SKIP() << "cannot mount a tmpfs";
    ::chmod(base.c_str(), 0555);  // not root: a folder without write permission does it
  }
  const fs::path dir = ro.mounted ? ro.dir : base;
  const std::string e = errorOf([&] { OutputFolderLock lock(dir.string(), "planbench"); });
  ::chmod(base.c_str(), 0755);
  EXPECT_NE(e.find("output folder '" + dir.string() + "' is not writable: "), std::string::npos) << e;
  EXPECT_NE(e.find(ro.mounted ? "Read-only file system" : "Permission denied"), std::string::npos)
      << e;
}
