#include "skyplan/bench/PlanbenchCli.h"

#include "skyplan/bench/BenchmarkConfig.h"
#include "skyplan/bench/BenchmarkRunner.h"
#include "skyplan/bench/PaperTable.h"
#include "skyplan/config/AtomicFile.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/VoxelGrid.h"

#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include <boost/program_options.hpp>

#include <atomic>
#include <csignal>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <signal.h>
#include <unistd.h>

namespace skyplan {

namespace po = boost::program_options;

namespace {

const char* kUsage =
    "usage: planbench FILE.cfg [--runs N] [--time-limit S] [--output DIR] [--planners a,b,...]\n"
    "                 [--seed N] [--export-paths plan,geojson,...] [--quiet]\n"
    "       planbench --paper FILE.cfg... [--runs N]\n"
    "       planbench --list-planners\n";

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      const auto b = cur.find_first_not_of(" \t");
      const auto e = cur.find_last_not_of(" \t");
      if (b != std::string::npos) out.push_back(cur.substr(b, e - b + 1));
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

void listPlanners(std::ostream& out) {
  // Reading some deprecated BIT* parameters makes OMPL warn; the list needs no warnings.
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  struct Restore {
    ompl::msg::LogLevel level;
    ~Restore() { ompl::msg::setLogLevel(level); }
  } restore{level};
  const PlannerRegistry registry = skyplanPlannerRegistry();
  const auto si = makeProbeSpaceInformation();
  out << "planners (set parameters in [planner] as name.param=value):\n";
  for (const auto& name : registry.names()) {
    const auto& e = registry.entry(name);
    out << "\n" << name << "  " << e.description << "\n";
    const auto planner = registry.create(name, si);
    for (const auto& p : describeParams(*planner)) {
      out << "    " << std::left << std::setw(36) << p.name << std::setw(18) << toString(p.type)
          << " default " << p.default_value;
      if (!p.range.empty()) out << ", range " << p.range;
      out << "\n";
    }
  }
}

/// SIGINT / SIGTERM during a benchmark: the handler only records the signal; runBenchmark ends
/// the run in progress, writes the runs done and returns; planbench then exits 128 + signal.
/// Before the first run (e.g. a long map build) nothing is measured yet: exit at once.
/// SA_RESETHAND: a second Ctrl-C kills at once (the log of the runs before stays on disk).
std::atomic<int> stopSignal{0};
std::atomic<bool> runsStarted{false};
extern "C" void onStopSignal(int sig) {
  if (!runsStarted.load()) ::_exit(128 + sig);
  stopSignal.store(sig);
}

class StopSignals {
 public:
  StopSignals() {
    stopSignal.store(0);
    runsStarted.store(false);
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

int planbenchMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                  bool errIsTerminal) {
  po::options_description visible("options");
  visible.add_options()
      ("help,h", "show this help")
      ("runs", po::value<std::string>(), "runs per planner (overrides [benchmark] run_count; "
                                         "--paper: default 10)")
      ("time-limit", po::value<std::string>(), "seconds per run (overrides time_limit)")
      ("output", po::value<std::string>(), "folder for the log and saved paths (overrides output)")
      ("planners", po::value<std::string>(), "comma-separated planner names or labels to run")
      ("export-paths", po::value<std::string>(),
       "mission formats of the kept paths, e.g. plan,geojson (overrides [benchmark] export_paths)")
      ("seed", po::value<std::string>(), "OMPL random seed (overrides [benchmark] seed)")
      ("paper", "print the paper's Table 1 for the given configs")
      ("list-planners", "list the known planners and their parameters")
      ("quiet,q", "no progress display");
  po::options_description hidden;
  hidden.add_options()("config", po::value<std::vector<std::string>>(), "config files");
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description positional;
  positional.add("config", -1);

  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    err << "planbench: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (vm.count("help")) {
    out << kUsage << "\n" << visible
        << "\nExit codes: 0 ok, 1 bad input or unwritable output, 2 usage, 130 interrupted (SIGINT;\n"
           "143 SIGTERM: the runs done are written).\n";
    return 0;
  }
  const std::vector<std::string> configs =
      vm.count("config") ? vm["config"].as<std::vector<std::string>>() : std::vector<std::string>{};

  try {
    if (vm.count("list-planners")) {
      listPlanners(out);
      return 0;
    }
    if (vm.count("paper")) {
      if (configs.empty()) {
        err << "planbench: --paper needs at least one config file\n" << kUsage;
        return 2;
      }
      for (const char* flag : {"time-limit", "output", "planners", "seed", "export-paths"}) {
        if (vm.count(flag)) {
          err << "planbench: --" << flag << " does not apply to --paper\n" << kUsage;
          return 2;
        }
      }
      unsigned runs = 10;
      if (vm.count("runs")) {
        ConfigFile flags = ConfigFile::parse("[paper]\nruns = " + vm["runs"].as<std::string>() + "\n",
                                             "--runs");
        const long long n = flags.getInt("paper.runs");
        if (n < 1 || n > 100000) {
          err << "planbench: error: --runs must be between 1 and 100000\n";
          return 1;
        }
        runs = static_cast<unsigned>(n);
      }
      const auto rows = runPaperTable(configs, runs, vm.count("quiet") ? nullptr : &err);
      out << formatPaperTable(rows);
      return 0;
    }
    if (configs.size() != 1) {
      err << "planbench: expected exactly one config file, got " << configs.size() << "\n"
          << kUsage;
      return 2;
    }
    BenchmarkOverrides overrides;
    if (vm.count("runs")) overrides.runs = vm["runs"].as<std::string>();
    if (vm.count("time-limit")) overrides.time_limit = vm["time-limit"].as<std::string>();
    if (vm.count("output")) overrides.output = vm["output"].as<std::string>();
    if (vm.count("export-paths")) overrides.export_paths = vm["export-paths"].as<std::string>();
    if (vm.count("planners")) overrides.planners = splitList(vm["planners"].as<std::string>());

    ConfigFile cfg = ConfigFile::load(configs.front());
    applyOverrides(cfg, overrides);
    if (vm.count("seed")) cfg.set("benchmark.seed", vm["seed"].as<std::string>());
    const BenchmarkConfig config = parseBenchmarkConfig(cfg, skyplanPlannerRegistry(), overrides);
    for (const auto& w : config.warnings) err << "planbench: " << w.text() << "\n";

    RunOptions options;
    if (!vm.count("quiet")) {
      options.progress = &err;
      options.progress_in_place = errIsTerminal;
    }
    options.stop = &stopSignal;
    options.runs_started = &runsStarted;
    const StopSignals stopSignals;
    const BenchmarkReport report = runBenchmark(config, options);
    if (!options.progress)  // otherwise runBenchmark printed them as soon as the map was built
      for (const std::string& w : report.map_warnings) err << "planbench: warning: " << w << "\n";
    for (const std::string& w : report.export_warnings) err << "planbench: warning: " << w << "\n";
    out << formatSummary(report);
    if (report.interrupted) {
      const int sig = stopSignal.load();
      err << "planbench: interrupted (" << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << "): "
          << report.runs_done << " of " << report.runs_planned << " runs written to "
          << (report.log_path.empty() ? std::string("no log") : report.log_path) << "\n";
      return 128 + (sig > 0 ? sig : SIGINT);
    }
    return 0;
  } catch (const ConfigError& e) {
    err << "planbench: error: " << e.what() << "\n";
    return 1;
  } catch (const MapError& e) {
    err << "planbench: error: " << e.what() << "\n";
    return 1;
  } catch (const GridError& e) {
    err << "planbench: error: " << e.what() << "\n";
    return 1;
  } catch (const BenchmarkError& e) {
    err << "planbench: error: " << e.what() << "\n";
    return 1;
  } catch (const OutputError& e) {
    err << "planbench: error: " << e.what() << "\n";
    return 1;
  } catch (const ompl::Exception& e) {
    err << "planbench: error: OMPL: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "planbench: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace skyplan
