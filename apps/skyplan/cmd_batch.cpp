// skyplan batch: many start / goal pairs on one config's map, on every core (planMany), one
// result line per query in input order.
#include "CliArgs.h"
#include "Command.h"
#include "PlannerChoice.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/io/QueryFile.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/search/BatchPlanner.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapSource.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace po = boost::program_options;
using namespace skyplan;

namespace {

using Clock = std::chrono::steady_clock;

/// The progress display on stderr: an in-place line on a terminal, at most every 0.2 s; nothing
/// when stderr is not a terminal (logs get the summary only).
class Progress {
 public:
  Progress(bool enabled, std::size_t total) : enabled_(enabled), total_(total), t0_(Clock::now()) {}
  void update(std::size_t done) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (done != total_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - t0_).count();
    std::fprintf(stderr, "\rskyplan batch: %zu/%zu queries (%.0f %%), %.0f queries/s   ", done,
                 total_, total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0,
                 s > 0 ? static_cast<double>(done) / s : 0.0);
    if (done == total_) std::fputc('\n', stderr);
  }

 private:
  bool enabled_;
  std::size_t total_;
  Clock::time_point t0_, last_{};
};

nlohmann::json resultLine(const QueryLine& q, const SearchResult& r, bool valid,
                          const std::string& invalid_reason, const std::optional<GeoFrame>& frame,
                          const UrbanMap& map) {
  nlohmann::json j;
  j["id"] = q.id;
  j["line"] = q.line;
  if (!valid) {
    j["status"] = "invalid_query";
    j["message"] = invalid_reason;
    j["waypoints"] = nlohmann::json::array();
    return j;
  }
  j["status"] = toString(r.status);
  if (!r.solved()) j["message"] = r.message;
  j["planning_seconds"] = r.planning_seconds;
  j["length"] = r.metrics.length;
  j["flight_cost"] = r.metrics.flight_cost;
  j["safety_cost"] = r.metrics.safety_cost;
  j["expansions"] = r.expansions;
  nlohmann::json wp = nlohmann::json::array();
  for (const auto& w : r.waypoints) wp.push_back({w.x(), w.y(), w.z()});
  j["waypoints"] = std::move(wp);
  if (frame) {
    nlohmann::json geo = nlohmann::json::array();
    for (const auto& w : r.waypoints) {
      const GeoWaypoint g = toGeoWaypoint(*frame, map.georef, w);
      geo.push_back({{"lat", g.lat}, {"lon", g.lon}, {"alt_amsl", g.alt_amsl}, {"alt_agl", g.alt_agl}});
    }
    j["waypoints_wgs84"] = std::move(geo);
  }
  return j;
}

int run(int argc, char** argv) {
  po::options_description opts(
      "skyplan batch --config FILE.cfg --queries Q.csv|Q.jsonl [options]\n"
      "Plans every query of the file on the config's map, on every core, and writes one JSON\n"
      "line per query in input order (id, status, planning_seconds, length, flight_cost,\n"
      "waypoints; docs/formats.md). A failed query never stops the batch. A summary goes to\n"
      "stderr. Exit status: 0 when every query was solved, 1 when any was not (all lines are\n"
      "still written) or for a bad config or query file, 2 for usage.\n"
      "options");
  std::string config, queries_path, out, planner = "improved_astar", preset = "fast",
                                        time_limit_text, altitude;
  unsigned threads = 0;
  opts.add_options()("help,h", "this help")(
      "config", po::value(&config), "config file (.cfg) with [map] (and [problem] frame)")(
      "queries", po::value(&queries_path),
      "query file: .csv (header id,start_x,start_y,start_z,goal_x,goal_y,goal_z, or the "
      "_lat,_lon,_alt form) or .jsonl ({\"id\", \"start\": [x, y, z], \"goal\": [x, y, z]})")(
      "threads", po::value(&threads)->default_value(0), "worker threads (0: every core)")(
      "out", po::value(&out), "write the result lines to this file (atomically) instead of stdout")(
      "json", "the summary as one JSON object (on stderr) instead of text")(
      "no-progress", "no progress line on stderr")(
      "planner", po::value(&planner)->default_value("improved_astar"), "improved_astar or astar")(
      "preset", po::value(&preset)->default_value("fast"), "improved_astar: fast, paper or precise")(
      "gamma", po::value<double>(), "safety cost weight (default 1)")(
      "time-limit", po::value(&time_limit_text),
      "seconds per query, a finite number > 0 (default 10): a query not finished by then is a "
      "Timeout line")(
      "altitude", po::value(&altitude),
      "WGS84 queries: agl (altitudes above the map's ground) or amsl (above its vertical datum); "
      "default the config's [problem] altitude (itself agl by default)");
  if (skyplan_app::wantsHelp(argc, argv)) {
    std::cout << opts << "\n";
    return 0;
  }
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(opts).style(skyplan_app::longOptionStyle()).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "skyplan batch: " << e.what() << "\n" << opts << "\n";
    return 2;
  }
  if (config.empty() || queries_path.empty()) {
    std::cerr << "skyplan batch: --config FILE.cfg and --queries FILE are required\n" << opts << "\n";
    return 2;
  }
  std::string error;
  std::optional<SearchParams> chosen = skyplan_app::plannerParams(planner, preset, error);
  if (!chosen) {
    std::cerr << "skyplan batch: " << error << "\n";
    return 2;
  }
  BatchOptions options;
  options.params = *chosen;
  options.threads = threads;
  if (vm.count("gamma")) options.params.gamma = vm["gamma"].as<double>();
  try {
    options.params.validate();
  } catch (const std::invalid_argument& e) {
    std::cerr << "skyplan batch: " << e.what() << "\n";
    return 2;
  }
  options.limits.time_limit_seconds = kDefaultPlanTimeLimit;
  if (vm.count("time-limit")) {
    try {
      options.limits.time_limit_seconds = parseTimeLimit(time_limit_text);
    } catch (const std::invalid_argument& e) {
      std::cerr << "skyplan batch: --time-limit " << e.what() << "\n";
      return 2;
    }
  }
  if (!altitude.empty() && altitude != "agl" && altitude != "amsl") {
    std::cerr << "skyplan batch: --altitude must be agl or amsl, got '" << altitude << "'\n";
    return 2;
  }

  const ConfigFile cfg = ConfigFile::load(config);
  const MapConfig mc = parseMapConfig(cfg);
  const ProblemConfig pc = parseProblemConfig(cfg);
  if (altitude.empty()) altitude = pc.altitude;
  const VehicleConfig vehicle = parseVehicleConfig(cfg);
  for (const auto& w : unknownMapProblemKeys(cfg)) std::cerr << "skyplan batch: warning: " << w << "\n";
  if (vehicle.uav_radius > 0.0) {
    std::cerr << "skyplan batch: " << config << ": [vehicle] uav_radius " << vehicle.uav_radius
              << " m: the batch plans for a point UAV (the swept-sphere check runs in skyplan "
                 "plan); the safety buffer ([map] buffer) is the margin here\n";
    return 1;
  }
  std::vector<QueryLine> lines;
  try {
    lines = readQueryFile(queries_path);
  } catch (const QueryFileError& e) {
    std::cerr << "skyplan batch: " << e.what() << "\n";
    return 1;
  }
  const UrbanMap map = buildConfigMap(mc, pc);
  for (const std::string& w : map.warnings) std::cerr << "skyplan batch: warning: " << w << "\n";
  const std::optional<GeoFrame> frame = mapGeoFrame(map);

  // Valid lines become planMany's queries; the others keep their place with their reason.
  std::vector<PlanQuery> queries;
  std::vector<std::size_t> query_of(lines.size(), SIZE_MAX);
  std::vector<std::string> invalid(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!lines[i].valid()) {
      invalid[i] = lines[i].error;
      continue;
    }
    PlanQuery q;
    std::string why = resolveQueryPoint(lines[i].start, pc, map, frame, altitude, q.start);
    if (why.empty()) why = resolveQueryPoint(lines[i].goal, pc, map, frame, altitude, q.goal);
    if (!why.empty()) {
      invalid[i] = queries_path + ":" + std::to_string(lines[i].line) + ": " + why;
      continue;
    }
    query_of[i] = queries.size();
    queries.push_back(q);
  }

  Progress progress(!vm.count("no-progress") && isatty(STDERR_FILENO) != 0, queries.size());
  options.progress = [&](std::size_t done, std::size_t) { progress.update(done); };
  const auto t0 = Clock::now();
  const std::vector<SearchResult> results = planMany(map.grid, queries, options);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  std::ostringstream text;
  std::size_t solved = 0;
  const SearchResult none;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const bool valid = query_of[i] != SIZE_MAX;
    const SearchResult& r = valid ? results[query_of[i]] : none;
    if (valid && r.solved()) ++solved;
    text << resultLine(lines[i], r, valid, invalid[i], frame, map).dump() << "\n";
  }
  if (out.empty()) {
    std::cout << text.str() << std::flush;
  } else {
    writeFileAtomically(out, text.str());
  }
  const unsigned used = batchThreads(options.threads, queries.size());
  const double qps = seconds > 0 ? static_cast<double>(queries.size()) / seconds : 0.0;
  const std::size_t failed = lines.size() - solved;
  if (vm.count("json")) {
    nlohmann::json s;
    s["queries"] = lines.size();
    s["solved"] = solved;
    s["failed"] = failed;
    s["invalid"] = lines.size() - queries.size();
    s["seconds"] = seconds;
    s["queries_per_second"] = qps;
    s["threads"] = used;
    s["planner"] = planner;
    if (planner == "improved_astar") s["preset"] = preset;
    if (!out.empty()) s["out"] = out;
    std::cerr << s.dump() << "\n";
  } else {
    std::cerr << "skyplan batch: " << lines.size() << " queries, " << solved << " solved, " << failed
              << " failed (" << (lines.size() - queries.size()) << " invalid lines) in "
              << formatNumber(seconds, 4) << " s, " << formatNumber(qps, 4) << " queries/s on "
              << used << " thread" << (used == 1 ? "" : "s")
              << (out.empty() ? "" : "; results in " + out) << "\n";
  }
  return failed == 0 ? 0 : 1;
}

const skyplan_app::RegisterCommand reg(
    "batch", "plan many queries of a file on one map, on every core (one JSON line each)", run);

}  // namespace
