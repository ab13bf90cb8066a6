// planbench's command line, in-process: exit codes (0 ok, 1 bad input with file:line, 2 usage),
// the summary on stdout, the --paper table and the planner list; and its outputs (a read-only,
// full or locked output folder fails before any run, SIGINT writes the runs done and exits 130,
// a planner killing the process leaves the log of the runs before it).
#include "common/TestUtil.h"
#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/bench/PlanbenchCli.h"
#include "skyplan/bench/PlannerRegistry.h"
#include "skyplan/config/AtomicFile.h"

#include <gtest/gtest.h>

#include <ompl/base/Planner.h>

#include <sys/wait.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace skyplan;
namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out, err;
};

Result planbench(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = planbenchMain(args, out, err);
  return {code, out.str(), err.str()};
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(SKYPLAN_BINARY_DIR) / "test-bench-tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string writeConfig(const fs::path& dir, const std::string& name, const std::string& extra) {
  const fs::path p = dir / name;
  std::ofstream f(p);
  f << "[problem]\nname = cli\n"                                   // 1-2
       "start.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\n"             // 3-5
       "goal.x = 18.5\ngoal.y = 18.5\ngoal.z = 1.5\n"              // 6-8
       "[map]\nsize = 20 20 6\ndensity = 0.1\nseed = 5\nheight = 2 5\n"  // 9-13
       "[benchmark]\ntime_limit = 0.2\nrun_count = 1\nsimplify = 0\n"   // 14-17
    << extra;
  return p.string();
}

#ifdef SKYPLAN_TOOL
/// `skyplan ARGS` with stderr merged into the output.
Result skyplanTool(const std::string& args) {
  const auto r = skyplan::testutil::runCommand(std::string(SKYPLAN_TOOL) + " " + args + " 2>&1");
  return Result{r.rc, r.out, ""};
}
#endif

}  // namespace

TEST(PlanbenchCli, UsageErrorsExitTwo) {
  EXPECT_EQ(planbench({}).code, 2);
  const Result r = planbench({"--no-such-flag", "x.cfg"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("usage: planbench"), std::string::npos) << r.err;
  EXPECT_EQ(planbench({"a.cfg", "b.cfg"}).code, 2);
  EXPECT_EQ(planbench({"--paper"}).code, 2);
  EXPECT_EQ(planbench({"--paper", "a.cfg", "--planners", "rrtstar"}).code, 2);
  EXPECT_EQ(planbench({"--runs"}).code, 2);
  const Result help = planbench({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--time-limit"), std::string::npos);
}

TEST(PlanbenchCli, BadInputExitsOneWithFileAndLine) {
  const fs::path dir = tempDir("cli_bad");
  // Unknown planner at line 19 ([planner] is line 18).
  std::string cfg = writeConfig(dir, "bad_planner.cfg", "[planner]\nrrtstr=\n");
  Result r = planbench({cfg, "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("planbench: error: " + cfg + ":19: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("known planners:"), std::string::npos) << r.err;

  // A parameter out of its declared range, at line 20.
  cfg = writeConfig(dir, "bad_param.cfg", "[planner]\nrrtstar=\nrrtstar.goal_bias=7\n");
  r = planbench({cfg, "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(cfg + ":20: "), std::string::npos) << r.err;

  // A bad value from the command line.
  cfg = writeConfig(dir, "ok.cfg", "");
  r = planbench({cfg, "--runs", "zero", "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("from the command line"), std::string::npos) << r.err;
  r = planbench({cfg, "--time-limit", "nan", "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  r = planbench({cfg, "--planners", "rrtstar,bogus", "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown planner 'bogus'"), std::string::npos) << r.err;

  // A missing file and a directory.
  r = planbench({(dir / "missing.cfg").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.cfg"), std::string::npos) << r.err;
  EXPECT_EQ(planbench({dir.string()}).code, 1);
}

TEST(PlanbenchCli, RunsAndSummarizes) {
  const fs::path dir = tempDir("cli_run");
  const std::string cfg =
      writeConfig(dir, "run.cfg", "[planner]\nimproved_astar=\nastar=\nrrtconnect=\n[typo]\nx=1\n");
  const Result r = planbench({cfg, "--output", (dir / "out").string(), "--seed", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "cli.log"));
  EXPECT_NE(r.err.find(cfg + ":22: warning: unknown section [typo]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planbench: [100%]"), std::string::npos) << r.err;  // progress display
  for (const char* s : {"| ImprovedAStar |", "| GridAStar |", "| RRTConnect |", "success",
                        "median flight cost", "improved A* (ImprovedAStar)"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;

  // --planners picks from the file (and adds defaults); --quiet drops the progress display.
  const Result q = planbench({cfg, "--planners", "astar", "--runs", "1", "--quiet", "--output",
                              (dir / "out").string()});
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(q.out.find("ImprovedAStar |"), std::string::npos) << q.out;
  EXPECT_NE(q.out.find("| GridAStar |"), std::string::npos) << q.out;
  EXPECT_EQ(q.err.find("[100%]"), std::string::npos) << q.err;
}

TEST(PlanbenchCli, LengthObjective) {
  const fs::path dir = tempDir("cli_length");
  std::string cfg = writeConfig(dir, "len.cfg", "[planner]\nimproved_astar=\nrrtstar=\n");
  // objective = length: every planner optimizes and is compared by path length.
  std::ifstream in(cfg);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  text.replace(text.find("name = cli\n"), 11, "name = cli\nobjective = length\n");
  std::ofstream(cfg) << text;
  const Result r = planbench({cfg, "--output", dir.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("objective length"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("improved A* (ImprovedAStar): length"), std::string::npos) << r.out;
}

// The time-limit rule of every tool (skyplan plan's: SkyplanPlan.TimeLimitByDefaultAndItsMessage):
// a finite number of seconds > 0, the same message; a huge limit (1e10 s) is a limit no run
// reaches, not one every run has passed (OMPL's int64 nanosecond time point overflowed there,
// so every grid planner stopped at once).
TEST(PlanbenchCli, TimeLimitRulesAreSkyplanPlans) {
  const fs::path dir = tempDir("cli_time");
  const std::string cfg = writeConfig(dir, "t.cfg", "[planner]\nimproved_astar=\nastar=\n");
  for (const char* bad : {"0", "-1", "nan", "inf", "-inf", "abc", "1e999", ""}) {
    const Result r = planbench({cfg, "--time-limit", bad, "--output", dir.string()});
    EXPECT_EQ(r.code, 1) << bad;
    EXPECT_NE(r.err.find("must be a finite number of seconds > 0, got '" + std::string(bad) + "'"),
              std::string::npos)
        << r.err;
  }
  const std::string in_file = writeConfig(dir, "zero.cfg", "");
  std::string text;
  {
    std::ifstream in(in_file);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  text.replace(text.find("time_limit = 0.2"), 16, "time_limit = 0");
  std::ofstream(in_file) << text;
  Result r = planbench({in_file, "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(in_file + ":15: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("must be a finite number of seconds > 0, got '0'"), std::string::npos)
      << r.err;
  for (const char* huge : {"1e10", "1e300"}) {
    r = planbench({cfg, "--time-limit", huge, "--runs", "1", "--quiet", "--output", dir.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("| ImprovedAStar | 1/1 (100 %)"), std::string::npos) << huge << r.out;
    EXPECT_NE(r.out.find("| GridAStar | 1/1 (100 %)"), std::string::npos) << huge << r.out;
  }
  EXPECT_EQ(omplTimeLimit(1e10), kMaxOmplTimeLimit);
  EXPECT_EQ(omplTimeLimit(2.5), 2.5);
}

// A planner name near a known one gets a did-you-mean in planbench too ([planner], --planners).
TEST(PlanbenchCli, PlannerNamesHaveDidYouMean) {
  const fs::path dir = tempDir("cli_names");
  std::string cfg = writeConfig(dir, "n.cfg", "[planner]\nimproved_astr=\n");
  Result r = planbench({cfg, "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown planner 'improved_astr' (did you mean 'improved_astar'?)"),
            std::string::npos)
      << r.err;
  cfg = writeConfig(dir, "ok.cfg", "");
  r = planbench({cfg, "--planners", "improved", "--output", dir.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown planner 'improved' (did you mean 'improved_astar'?)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(didYouMean("rrtstr", skyplanPlannerRegistry().names()), " (did you mean 'rrtstar'?)");
  EXPECT_EQ(didYouMean("dstar_lite", skyplanPlannerRegistry().names()), "");
  try {
    skyplanPlannerRegistry().entry("astr");
    FAIL() << "no error";
  } catch (const UnknownPlannerError& e) {
    EXPECT_NE(std::string(e.what()).find("(did you mean 'astar'?)"), std::string::npos) << e.what();
  }
}

#ifdef SKYPLAN_TOOL
// A start on an obstacle's top face: one rule and one message in both tools, a non-zero exit
// (planbench ran it as an 'invalid start' run and exited 0).
TEST(PlanbenchCli, StartOnATopFaceIsRefusedAsBySkyplanPlan) {
  const fs::path dir = tempDir("cli_face");
  {
    std::ofstream m(dir / "block.3dmap");
    m << "voxel 20 10 6\n";  // a block x 9..11, y 3..6, z 0..2: its top face at z = 3
    for (int i = 9; i <= 11; ++i)
      for (int j = 3; j <= 6; ++j)
        for (int k = 0; k <= 2; ++k) m << i << " " << j << " " << k << "\n";
  }
  for (const char* which : {"start", "goal"}) {
    const bool start = std::string(which) == "start";
    const std::string face = "x = 10.5\n" + std::string(which) + ".y = 4.5\n" + which + ".z = 3\n";
    const std::string other = start ? "goal" : "start";
    const fs::path cfg = dir / (std::string(which) + ".cfg");
    std::ofstream(cfg) << "[problem]\n" << which << "." << face << other << ".x = 2.5\n" << other
                       << ".y = 4.5\n" << other << ".z = 1.5\n"
                       << "[map]\nsource = block.3dmap\nbuffer = 1\n"
                       << "[benchmark]\ntime_limit = 1\nrun_count = 1\n"
                       << "[planner]\nimproved_astar=\nastar=\nrrtconnect=\n";
    const std::string message = std::string(which) +
                                " (10.5, 4.5, 3) touches an obstacle cell next to cell (10, 4, 3) "
                                "(it lies on the obstacle's face)";
    const Result plan = skyplanTool("plan --config " + cfg.string());
    EXPECT_EQ(plan.code, 1) << plan.out;
    EXPECT_NE(plan.out.find("skyplan plan: " + message + "\n"), std::string::npos) << plan.out;
    const Result bench = planbench({cfg.string(), "--output", dir.string(), "--quiet"});
    EXPECT_EQ(bench.code, 1) << bench.out;
    EXPECT_NE(bench.err.find("planbench: error: " + cfg.string() + ": " + message + "\n"),
              std::string::npos)
        << bench.err;
    EXPECT_TRUE(bench.out.empty()) << bench.out;
  }
}
#endif

TEST(PlanbenchCli, PaperTableAndPlannerList) {
  const Result r =
      planbench({"--paper", std::string(SKYPLAN_DATA_DIR) + "/city10.cfg", "--runs", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("| density | A* nodes |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 10 % |"), std::string::npos) << r.out;

  const Result l = planbench({"--list-planners"});
  ASSERT_EQ(l.code, 0) << l.err;
  for (const char* name : {"improved_astar", "astar", "rrtstar", "informed_rrtstar", "rrtconnect",
                           "prm", "prmstar", "lazyprmstar", "fmt", "bitstar"})
    EXPECT_NE(l.out.find("\n" + std::string(name) + "  "), std::string::npos) << name;
  EXPECT_NE(l.out.find("goal_bias"), std::string::npos);
}

namespace {

std::string readAll(const fs::path& p) { return skyplan::testutil::readFile(p.string()); }

using skyplan::testutil::Tmpfs;

#ifdef SKYPLAN_PLANBENCH
/// The planbench executable, started with stdout and stderr to files.
struct Process {
  pid_t pid = -1;
  fs::path out, err;
  Process(const std::vector<std::string>& args, const fs::path& dir, const std::string& tag)
      : out(dir / (tag + ".out")), err(dir / (tag + ".err")) {
    pid = ::fork();
    if (pid == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      std::vector<char*> argv{const_cast<char*>(SKYPLAN_PLANBENCH)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(SKYPLAN_PLANBENCH, argv.data());
      ::_exit(127);
    }
  }
  int wait() {
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);  // killed: 1000+
  }
};
#endif

bool waitFor(const std::function<bool()>& ready, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return ready();
}

/// A planner that kills the process (as a planner crashing with SIGSEGV would).
class KillingPlanner : public ompl::base::Planner {
 public:
  explicit KillingPlanner(const ompl::base::SpaceInformationPtr& si) : Planner(si, "Killer") {}
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition&) override {
    ::signal(SIGSEGV, SIG_DFL);
    ::raise(SIGSEGV);
    return ompl::base::PlannerStatus::CRASH;
  }
};

}  // namespace

TEST(PlanbenchOutputs, ReadOnlyOrFullFolderFailsBeforeAnyRun) {
  const fs::path dir = tempDir("out_ro");
  const std::string cfg = writeConfig(dir, "long.cfg", "[planner]\nrrtstar=\n");
  {
    Tmpfs ro(dir / "ro", "ro,size=64k");
    if (!ro.mounted && ::geteuid() == 0) GTEST_SKIP() << "cannot mount a tmpfs";
    if (!ro.mounted) ::chmod(ro.dir.c_str(), 0555);  // not root: no write permission does it
    // time_limit 30 s x 100 runs: reaching the first run would show a progress line.
    const Result r = planbench({cfg, "--output", ro.dir.string(), "--runs", "100", "--time-limit", "30"});
    ::chmod(ro.dir.c_str(), 0755);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("planbench: error: output folder '" + ro.dir.string() + "' is not writable: " +
                         (ro.mounted ? "Read-only file system" : "Permission denied")),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("planbench: ["), std::string::npos) << r.err;
    // A folder to be created inside it.
    const Result sub = planbench({cfg, "--output", (ro.dir / "sub").string(), "--runs", "100",
                                  "--time-limit", "30"});
    EXPECT_EQ(sub.code, 1);
    EXPECT_NE(sub.err.find("cannot create output folder"), std::string::npos) << sub.err;
  }
  Tmpfs full(dir / "full", "size=64k");
  if (!full.mounted) return;
  {
    const int fd = ::open((full.dir / "filler").c_str(), O_WRONLY | O_CREAT, 0644);
    const std::string block(4096, 'f');
    while (::write(fd, block.data(), block.size()) > 0) {
    }
    ::close(fd);
  }
  const Result r = planbench({cfg, "--output", full.dir.string(), "--runs", "100", "--time-limit", "30"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is not writable: No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("planbench: ["), std::string::npos) << r.err;
}

TEST(PlanbenchOutputs, FolderInUseIsRefused) {
  const fs::path dir = tempDir("out_lock");
  const std::string cfg = writeConfig(dir, "long.cfg", "[planner]\nrrtstar=\n");
  const OutputFolderLock held((dir / "out").string(), "planbench");
  const Result r = planbench({cfg, "--output", (dir / "out").string(), "--runs", "100"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("planbench: error: output folder '" + (dir / "out").string() +
                       "' is in use by another planbench (pid " + std::to_string(::getpid()) + ")"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("planbench: ["), std::string::npos) << r.err;
}

#ifdef SKYPLAN_PLANBENCH
TEST(PlanbenchOutputs, TwoProcessesAndSigintWritesTheRunsDone) {
  const fs::path dir = tempDir("out_sigint");
  const std::string cfg = writeConfig(dir, "sig.cfg", "[planner]\nastar=\nrrtstar=\n");
  const fs::path out = dir / "out";
  // GridAStar's 20 runs take milliseconds, RRT*'s would take 20 x 0.5 s: wait for the first
  // checkpoint (the log appears at the switch to RRT*), then interrupt during RRT*'s runs.
  Process first({cfg, "--output", out.string(), "--runs", "20", "--time-limit", "0.5"}, dir, "first");
  ASSERT_TRUE(waitFor([&] { return fs::exists(out / "cli.log"); }, 60)) << readAll(first.err);
  Process second({cfg, "--output", out.string(), "--quiet"}, dir, "second");
  EXPECT_EQ(second.wait(), 1);
  EXPECT_NE(readAll(second.err).find("output folder '" + out.string() +
                                     "' is in use by another planbench (pid " +
                                     std::to_string(first.pid) + ")"),
            std::string::npos)
      << readAll(second.err);
  ::kill(first.pid, SIGINT);
  EXPECT_EQ(first.wait(), 130) << readAll(first.err);
  const std::string err = readAll(first.err), stdoutText = readAll(first.out);
  EXPECT_NE(err.find("planbench: interrupted (SIGINT): "), std::string::npos) << err;
  EXPECT_NE(stdoutText.find("interrupted: "), std::string::npos) << stdoutText;
  EXPECT_NE(stdoutText.find("| GridAStar | 20/20"), std::string::npos) << stdoutText;
  EXPECT_EQ(stdoutText.find("| RRTstar | 20/20"), std::string::npos) << stdoutText;
  const std::string log = readAll(out / "cli.log");
  EXPECT_NE(log.find("2 planners"), std::string::npos) << log;
  EXPECT_NE(log.find("\n20 runs\n"), std::string::npos) << log;  // GridAStar's
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(isAtomicTemporaryName(e.path().filename().string())) << e.path();
  // The folder is free again.
  Process third({cfg, "--output", out.string(), "--quiet", "--runs", "1", "--planners", "astar"},
                dir, "third");
  EXPECT_EQ(third.wait(), 0) << readAll(third.err);
}
#endif

#ifdef SKYPLAN_PLANBENCH
TEST(PlanbenchOutputs, SigintBeforeTheFirstRunExitsAtOnce) {
  // A 1200 x 1200 x 20 map takes about a second to build; the lock is taken before the build.
  const fs::path dir = tempDir("out_sigint_early");
  std::string cfg = writeConfig(dir, "early.cfg", "[planner]\nastar=\n");
  std::string text = readAll(cfg);
  text.replace(text.find("size = 20 20 6"), 14, "size = 1200 1200 20");
  std::ofstream(cfg) << text;
  const fs::path out = dir / "out";
  Process p({cfg, "--output", out.string(), "--runs", "5"}, dir, "early");
  ASSERT_TRUE(waitFor([&] { return !readAll(out / ".skyplan.lock").empty(); }, 60));
  ::kill(p.pid, SIGINT);
  EXPECT_EQ(p.wait(), 130) << readAll(p.err);
  EXPECT_EQ(readAll(p.err).find("planbench: ["), std::string::npos) << readAll(p.err);
  EXPECT_FALSE(fs::exists(out / "cli.log"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(isAtomicTemporaryName(e.path().filename().string())) << e.path();
}
#endif

TEST(PlanbenchOutputs, APlannerKillingTheProcessLeavesTheRunsBefore) {
  const fs::path dir = tempDir("out_crash");
  const std::string cfg = writeConfig(dir, "crash.cfg", "[planner]\nastar=\nkiller=\n");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    PlannerRegistry registry = skyplanPlannerRegistry();
    registry.add("killer", "raises SIGSEGV", [](const ompl::base::SpaceInformationPtr& si) {
      return std::make_shared<KillingPlanner>(si);
    });
    BenchmarkOverrides overrides;
    overrides.output = (dir / "out").string();
    overrides.runs = "2";
    const BenchmarkConfig config = loadBenchmarkConfig(cfg, registry, overrides);
    RunOptions options;
    options.registry = &registry;
    runBenchmark(config, options);
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGSEGV);
  const std::string log = readAll(dir / "out" / "cli.log");
  EXPECT_NE(log.find("geometric_GridAStar\n"), std::string::npos) << log;
  EXPECT_NE(log.find("\n2 runs\n"), std::string::npos) << log;
  EXPECT_NE(log.find("\n0 runs\n"), std::string::npos) << log;  // the killer's
}

TEST(PlanbenchCli, ReadsConfigsAsEveryTool) {
  const fs::path dir = tempDir("cli_reader");
  auto bench = [&](const std::string& cfg) {
    // OctoMap's library prints straight to std::cerr: catch that too (the OMPL planners'
    // validity checker builds an OcTree, which must not say "Reading binary octree ...").
    std::ostringstream cerrText;
    std::streambuf* old = std::cerr.rdbuf(cerrText.rdbuf());
    Result r = planbench({cfg, "--output", (dir / "out").string(), "--quiet"});
    std::cerr.rdbuf(old);
    r.err += cerrText.str();
    return r;
  };
  // A typo'd section and key: warnings with a suggestion, the run goes on; a BOM is accepted;
  // [ MAP ] is [map].
  std::string text = "\xEF\xBB\xBF" + std::string("[problem]\nname = rd\n"
      "start.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\ngoal.x = 18.5\ngoal.y = 18.5\ngoal.z = 1.5\n"  // 1-8
      "[ MAP ]\nsize = 20 20 6\ndensity = 0.1\nseed = 5\nheight = 2 5\n"                           // 9-13
      "[benchmark]\ntime_limit = 0.2\nrun_count = 1\nsimplfy = 0\n"                                 // 14-17
      "[planner]\nrrtconnect=\n[maps]\nlod = 2\n");                                                  // 18-21
  std::string cfg = (dir / "reader.cfg").string();
  std::ofstream(cfg, std::ios::binary) << text;
  Result r = bench(cfg);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "planbench: " + cfg + ":17: warning: unknown key 'benchmark.simplfy' (ignored); "
                   "did you mean 'benchmark.simplify'?\n"
                   "planbench: " + cfg + ":20: warning: unknown section [maps] (ignored, with its keys); "
                   "did you mean [map]?\n");
  // Duplicates are errors naming both lines (exit 1).
  cfg = writeConfig(dir, "twice.cfg", "[planner]\nrrtconnect=\n[benchmark]\nrun_count = 2\n");
  r = bench(cfg);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "planbench: error: " + cfg + ":20: section [benchmark] given twice (first at line 14); "
                   "merge the two\n");
  cfg = writeConfig(dir, "twice_key.cfg", "time_limit = 1\n");
  r = bench(cfg);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "planbench: error: " + cfg + ":18: benchmark.time_limit given twice (first at line 15); "
                   "keep one\n");
  // A key the generated map ignores.
  cfg = (dir / "ignored.cfg").string();
  std::ofstream(cfg) << "[problem]\nname = ig\nstart.x = 1.5\nstart.y = 1.5\nstart.z = 1.5\n"
                        "goal.x = 18.5\ngoal.y = 18.5\ngoal.z = 1.5\n"          // 1-8
                        "[map]\nsize = 20 20 6\nunknown = free\n"               // 9-11
                        "[benchmark]\ntime_limit = 0.2\nrun_count = 1\n[planner]\nrrtconnect=\n";
  r = bench(cfg);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "planbench: " + cfg + ":11: warning: key 'map.unknown' is ignored with a generated "
                   "map: it applies to OctoMap sources only (.bt, .ot: the only maps with unknown space)\n");
}

TEST(PlanbenchCli, ExportPathsFlagAndKey) {
  const fs::path dir = tempDir("cli_export");
  // --export-paths overrides [benchmark] export_paths (line 18): csv works without a CRS...
  const std::string cfg =
      writeConfig(dir, "export.cfg", "export_paths = plan\n[planner]\nimproved_astar=\n");
  Result r = planbench({cfg, "--output", dir.string(), "--quiet", "--export-paths", "csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "paths" / "ImprovedAStar_1.csv"));
  EXPECT_NE(r.out.find("missions: " + (dir / "paths").string() + " (1 file)"), std::string::npos) << r.out;
  // ...the file's own `plan` is refused at its line, before any run; a typo gets a suggestion.
  r = planbench({cfg, "--output", (dir / "geo").string(), "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("planbench: error: " + cfg +
                       ":18: key 'benchmark.export_paths': the map has no CRS"),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "geo" / "cli.log"));
  r = planbench({cfg, "--output", dir.string(), "--quiet", "--export-paths", "csv,kmll"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("(from the command line): unknown format 'kmll' (did you mean 'kml'?)"),
            std::string::npos) << r.err;
  EXPECT_EQ(planbench({"--paper", cfg, "--export-paths", "csv"}).code, 2);
}
