// skyplan plan: one query on a config's map with the improved or the traditional A*.
#include "CliArgs.h"
#include "Command.h"
#include "PlanTrajectory.h"
#include "PlannerChoice.h"
#include "PointQuery.h"

#include "skyplan/bench/PlannerRegistry.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/ompl/GridAStar.h"
#include "skyplan/ompl/ImprovedAStar.h"
#include "skyplan/ompl/UrbanSpace.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/io/MissionExport.h"
#include "skyplan/io/SceneFile.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapMission.h"
#include "skyplan/source/MapSource.h"
#include "skyplan/trajectory/Trajectory.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace po = boost::program_options;
using namespace skyplan;

namespace {

/// A coordinate in fixed notation (never 7.825e+04: city data sits at 1e5-1e7 m) with at most
/// `decimals` decimals, trailing zeros dropped ("78250", "5.5", "-0.125").
std::string coord(double v, int decimals) {
  if (std::isnan(v)) return "nan";  // whatever its sign bit
  return formatTrimmed(v, decimals);
}

/// A point in metres to the millimetre.
std::string fmt(const Eigen::Vector3d& p) {
  return "(" + coord(p.x(), 3) + ", " + coord(p.y(), 3) + ", " + coord(p.z(), 3) + ")";
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string fmt6(const Eigen::Vector3d& p) {
  return "(" + coord(p.x(), 6) + ", " + coord(p.y(), 6) + ", " + coord(p.z(), 6) + ")";
}

std::string fmtCell(const CellIndex& c) {  // as GridSearch's messages write a cell
  return "(" + std::to_string(c.i) + ", " + std::to_string(c.j) + ", " + std::to_string(c.k) + ")";
}

/// Why a start or goal is not a point a plan can start from as it is (isFreePoint is false).
std::string whyBlocked(const VoxelGrid& g, const Eigen::Vector3d& p) {
  const CellIndex c = g.worldToCell(p);
  switch (skyplan_app::classify(g, p)) {
    case skyplan_app::PointClass::Outside:
      return "is outside the map " + fmt6(g.origin()) + " - " + fmt6(g.maxCorner());
    case skyplan_app::PointClass::Obstacle:
      return "lies inside an obstacle (cell " + fmtCell(c) + ")";
    case skyplan_app::PointClass::Buffer:
      return "lies in the safety buffer (cell " + fmtCell(c) + ")";
    default:
      return "touches an obstacle cell (it lies on the obstacle's face, cell " + fmtCell(c) + ")";
  }
}

/// One move of --snap: from the given point to the nearest Free cell centre.
struct Snap {
  const char* what;
  Eigen::Vector3d from, to;
  double distance;
};

/// The query with a UAV of radius > 0: the same search (GridSearch's parameters) as an OMPL
/// planner (ImprovedAStar / GridAStar) on the map's space information, whose FCL motion validator
/// sweeps the sphere along every segment; a segment that fails it blocks its cell and the search
/// runs again (GridPlanner.h). The figures are the search core's, for the path it returns.
SearchResult planWithRadius(const std::shared_ptr<const UrbanMap>& map, const DistanceField& clearance,
                            const SearchParams& params, double uav_radius,
                            double time_limit, const Eigen::Vector3d& start,
                            const Eigen::Vector3d& goal) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // the tool says what happened itself
  UrbanSpaceOptions options;
  options.uav_radius = uav_radius;
  options.gamma = params.gamma;
  auto ss = createSimpleSetup(map, options);
  setStartAndGoal(*ss, start, goal);
  const auto si = ss->getSpaceInformation();
  std::shared_ptr<GridPlanner> planner;
  if (params.algorithm == SearchAlgorithm::TraditionalAStar)
    planner = std::make_shared<GridAStar>(si);
  else
    planner = std::make_shared<ImprovedAStar>(si);
  planner->setAlpha(params.alpha0);
  planner->setBeta(params.beta0);
  planner->setAlphaMax(params.alpha_max);
  planner->setBetaMin(params.beta_min);
  planner->setGamma(params.gamma);
  planner->setAdaptiveWeights(params.adaptive_weights);
  planner->setLineOfSight(params.line_of_sight == LineOfSightMode::Off     ? "off"
                          : params.line_of_sight == LineOfSightMode::Eager ? "eager"
                                                                           : "lazy");
  planner->setShortcut(params.shortcut);
  planner->setRefine(params.refine);
  planner->setStride(params.stride);
  planner->setHeuristic(params.heuristic == HeuristicType::Octile ? "octile" : "euclidean");
  planner->setSafetyMode(params.safety_mode == SafetyCostMode::PerNode ? "per_node" : "per_metre");
  planner->setLosBackend("fcl");  // line of sight by the same swept sphere
  ss->setPlanner(planner);
  const auto t0 = std::chrono::steady_clock::now();
  const ompl::base::PlannerStatus st =
      ss->solve(ompl::base::timedPlannerTerminationCondition(omplTimeLimit(time_limit)));
  SearchResult r = planner->lastResult();
  r.planning_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (st == ompl::base::PlannerStatus::EXACT_SOLUTION && ss->haveExactSolutionPath()) {
    r.status = SearchStatus::Solved;
    r.message.clear();
    r.waypoints = toWaypoints(ss->getSolutionPath());
    r.metrics = computePathMetrics(map->grid, r.waypoints, params.gamma, &clearance);
    return r;
  }
  r.waypoints.clear();
  r.metrics = PathMetrics{};
  if (st == ompl::base::PlannerStatus::TIMEOUT) {
    r.status = SearchStatus::Timeout;
  } else if (r.status == SearchStatus::Solved || r.message.empty()) {
    // OMPL refused the query before any search (its validity checker).
    r.status = st == ompl::base::PlannerStatus::INVALID_GOAL ? SearchStatus::InvalidGoal
             : st == ompl::base::PlannerStatus::INVALID_START ? SearchStatus::InvalidStart
                                                              : SearchStatus::NoPath;
    r.message = std::string("OMPL: ") + st.asString() + " with uav_radius " +
                std::to_string(uav_radius) + " m";
  }
  return r;
}

int run(int argc, char** argv) {
  po::options_description opts(
      "skyplan plan --config FILE.cfg [options]\n"
      "Plans one query on the config's map ([map] and [problem] sections). Exit status: 0 when\n"
      "solved, 1 for an invalid start or goal, no path, a timeout or a bad input, 2 for usage.\n"
      "options");
  std::string config, planner = "improved_astar", save, los, preset = "fast", time_limit_text,
      uav_radius_text, export_path, export_altitude = "home";
  std::vector<double> start_v, goal_v, start_geo_v, goal_geo_v;
  std::string altitude_text;
  opts.add_options()("help,h", "this help")(
      "config", po::value(&config), "config file (.cfg) with [map] and [problem]")(
      "planner", po::value(&planner)->default_value("improved_astar"),
      "improved_astar (the paper's improved A*) or astar (traditional A*), planbench's names")(
      "preset", po::value(&preset)->default_value("fast"),
      "improved_astar: fast (skyplan's preset: alpha 1, beta 1.2, stride 2, with the refinement), "
      "paper (the paper's weights: alpha = beta = 1.5, stride 1, no refinement; it floods large "
      "maps) or precise (fast with beta 1.1); the options below override it")(
      "start", po::value(&start_v)->multitoken(), "start X Y Z (problem frame), overrides the config's (the map stays the config's: a start inside "
      "a building is refused, see --snap)")(
      "goal", po::value(&goal_v)->multitoken(), "goal X Y Z (problem frame), overrides the config's")(
      "start-geo", po::value(&start_geo_v)->multitoken(),
      "start LAT LON ALT in WGS84 (degrees, metres; see --altitude), overrides the config's; the "
      "map needs a CRS (docs/formats.md, Coordinates)")(
      "goal-geo", po::value(&goal_geo_v)->multitoken(), "goal LAT LON ALT in WGS84, as --start-geo")(
      "altitude", po::value(&altitude_text),
      "agl | amsl: a WGS84 altitude is over the map's ground or in the map's vertical datum "
      "(overrides [problem] altitude; default agl)")(
      "json", "print one JSON object instead of text")(
      "save", po::value(&save), "write the scene (map reference, path, figures) to this JSON file")(
      "export", po::value(&export_path),
      "FILE: write the route for a ground station or GIS tool, the format by the extension "
      "(docs/formats.md, Exports): .plan (QGroundControl), .waypoints (QGC WPL 110), .geojson, "
      ".kml (these need a map with a CRS) or .csv (the sampled trajectory, map coordinates and "
      "WGS84 when the map has a CRS); the trajectory under [vehicle] gives the leg speeds")(
      "export-altitude", po::value(&export_altitude)->default_value("home"),
      "altitudes of --export's mission items: home (above the home position, the ground below "
      "the start: MAV_FRAME_GLOBAL_RELATIVE_ALT) or amsl (above the map's vertical datum: "
      "MAV_FRAME_GLOBAL)")(
      "time-limit", po::value(&time_limit_text),
      "seconds, a finite number > 0 (default 10; the same rule as planbench's); a query not "
      "finished by then stops: 'time limit of S s reached after N expansions', exit 1")(
      "gamma", po::value<double>(), "safety cost weight (default 1)")(
      "uav-radius", po::value(&uav_radius_text),
      "metres >= 0, overrides the config's [vehicle] uav_radius (default 0, a point): every "
      "segment keeps this far from the obstacle cells (FCL swept sphere)")(
      "alpha0", po::value<double>(), "improved_astar: alpha0 (fast and paper 1.5)")(
      "beta0", po::value<double>(), "improved_astar: beta0 (fast 1.2, paper 1.5)")(
      "alpha-max", po::value<double>(), "improved_astar: cap of alpha(n) (fast 1, paper alpha0)")(
      "beta-min", po::value<double>(), "improved_astar: floor of beta(n) (fast 1.2, paper 1)")(
      "los", po::value(&los), "improved_astar: line of sight lazy | eager | off (default lazy)")(
      "no-shortcut", "improved_astar: no post-processing")(
      "refine", "improved_astar: refine the waypoints after the shortcut (skyplan's own stage; "
      "on in fast and precise)")(
      "no-refine", "improved_astar: no waypoint refinement")(
      "stride", po::value<int>(), "improved_astar: 1 searches every cell, 2 every other cell (skyplan's "
      "lattice, SearchParams::stride)")(
      "no-adaptive", "improved_astar: alpha = beta = 1")(
      "octile", "octile heuristic instead of Euclidean")(
      "snap", po::value<double>(), "R: a start or goal not in a free cell (inside a building, "
      "in the buffer, outside the map) moves to the nearest free cell centre within R metres; "
      "the output reports the move in world coordinates, as its start and goal (none within R: "
      "invalid start or goal, exit 1)");
  skyplan_app::LimitOverrides limit_overrides;  // --trajectory and the [vehicle] limits
  limit_overrides.addOptions(opts);
  if (skyplan_app::wantsHelp(argc, argv)) {
    std::cout << opts << "\n";
    return 0;
  }
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv)
                  .options(opts)
                  .style(skyplan_app::longOptionStyle())
                  .run(),
              vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "skyplan plan: " << e.what() << "\n" << opts << "\n";
    return 2;
  }
  if (config.empty()) {
    std::cerr << "skyplan plan: --config FILE.cfg is required\n" << opts << "\n";
    return 2;
  }
  // --export: the format from the extension, checked before any work.
  if (export_altitude != "home" && export_altitude != "amsl") {
    std::cerr << "skyplan plan: --export-altitude must be home or amsl, got '" << export_altitude
              << "'\n";
    return 2;
  }
  std::optional<ExportFormat> export_format;
  if (!export_path.empty()) {
    export_format = exportFormatOf(export_path);
    if (!export_format) {
      std::cerr << "skyplan plan: --export " << export_path
                << ": the format comes from the extension; " << knownExportExtensions() << "\n";
      return 2;
    }
  }
  std::string planner_error;
  const std::optional<SearchParams> chosen =
      skyplan_app::plannerParams(planner, preset, planner_error);
  if (!chosen) {
    std::cerr << "skyplan plan: " << planner_error << "\n";
    return 2;
  }
  SearchParams params = *chosen;
  const std::string planner_label = planner;
  // A preset names weights of the improved A*; the traditional A* has none to set.
  if (planner == "astar" && !vm["preset"].defaulted())
    std::cerr << "skyplan plan: warning: --preset applies to improved_astar only; ignored for astar\n";
  double time_limit = kDefaultPlanTimeLimit;
  if (vm.count("time-limit")) {
    try {
      time_limit = parseTimeLimit(time_limit_text);
    } catch (const std::invalid_argument& e) {
      std::cerr << "skyplan plan: --time-limit " << e.what() << "\n";
      return 2;
    }
  }
  if (vm.count("gamma")) params.gamma = vm["gamma"].as<double>();
  if (vm.count("alpha0")) {
    params.alpha0 = vm["alpha0"].as<double>();
    if (!vm.count("alpha-max")) params.alpha_max = params.alpha0;
  }
  if (vm.count("beta0")) params.beta0 = vm["beta0"].as<double>();
  if (vm.count("alpha-max")) params.alpha_max = vm["alpha-max"].as<double>();
  if (vm.count("beta-min")) params.beta_min = vm["beta-min"].as<double>();
  if (vm.count("los")) {
    if (los == "lazy") params.line_of_sight = LineOfSightMode::Lazy;
    else if (los == "eager") params.line_of_sight = LineOfSightMode::Eager;
    else if (los == "off") params.line_of_sight = LineOfSightMode::Off;
    else {
      std::cerr << "skyplan plan: --los must be lazy, eager or off, got '" << los << "'\n";
      return 2;
    }
  }
  if (vm.count("no-shortcut")) params.shortcut = false;
  if (vm.count("refine")) params.refine = true;
  if (vm.count("no-refine")) params.refine = false;
  if (vm.count("stride")) params.stride = vm["stride"].as<int>();
  if (vm.count("no-adaptive")) params.adaptive_weights = false;
  if (vm.count("octile")) params.heuristic = HeuristicType::Octile;
  if (params.algorithm == SearchAlgorithm::TraditionalAStar) {
    // The traditional A* has alpha = beta = 1 (its weights are not read), searches every cell
    // and has no line of sight: line of sight or the lattice would make it another algorithm.
    for (const char* weight : {"alpha0", "beta0", "alpha-max", "beta-min"})
      if (vm.count(weight))
        std::cerr << "skyplan plan: warning: --" << weight
                  << " applies to improved_astar only; ignored for astar (alpha = beta = 1)\n";
    if (params.line_of_sight != LineOfSightMode::Off) {
      std::cerr << "skyplan plan: --los " << los
                << " applies to improved_astar only: the traditional A* (astar) has no line of "
                   "sight\n";
      return 2;
    }
    if (params.stride != 1) {
      std::cerr << "skyplan plan: --stride " << params.stride
                << " applies to improved_astar only: the traditional A* (astar) searches every "
                   "cell (--stride 1)\n";
      return 2;
    }
  }
  try {
    params.validate();
  } catch (const std::invalid_argument& e) {
    std::cerr << "skyplan plan: " << e.what() << "\n";
    return 2;
  }
  const bool json = vm.count("json") > 0;
  const bool snap = vm.count("snap") > 0;
  const double snap_radius = snap ? vm["snap"].as<double>() : 0.0;
  if (snap && !(std::isfinite(snap_radius) && snap_radius >= 0.0)) {
    std::cerr << "skyplan plan: --snap R must be a finite number of metres >= 0, got "
              << vm["snap"].as<double>() << "\n";
    return 2;
  }

  Eigen::Vector3d start_p = Eigen::Vector3d::Zero(), goal_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_geo = Eigen::Vector3d::Zero(), goal_geo = Eigen::Vector3d::Zero();
  try {
    if (!start_v.empty()) start_p = skyplan_app::parsePoint(start_v, "start");
    if (!goal_v.empty()) goal_p = skyplan_app::parsePoint(goal_v, "goal");
    if (!start_v.empty() && !start_geo_v.empty())
      throw po::error("--start and --start-geo are two forms of one point: give one");
    if (!goal_v.empty() && !goal_geo_v.empty())
      throw po::error("--goal and --goal-geo are two forms of one point: give one");
    if (!start_geo_v.empty()) start_geo = skyplan_app::parseGeoPoint(start_geo_v, "start-geo");
    if (!goal_geo_v.empty()) goal_geo = skyplan_app::parseGeoPoint(goal_geo_v, "goal-geo");
    if (vm.count("altitude") && altitude_text != "agl" && altitude_text != "amsl")
      throw po::error("--altitude must be agl or amsl, got '" + altitude_text + "'");
  } catch (const po::error& e) {
    std::cerr << "skyplan plan: " << e.what() << "\n";
    return 2;
  }

  // Map and problem (ConfigError / MapError carry file:line; main() prints them, exit 1).
  const ConfigFile cfg = ConfigFile::load(config);
  const MapConfig mc = parseMapConfig(cfg);
  const ProblemConfig file_pc = parseProblemConfig(cfg);
  VehicleConfig vehicle = parseVehicleConfig(cfg);
  if (vm.count("uav-radius")) {
    double v = 0.0;
    if (!parseFiniteDouble(uav_radius_text, v) || v < 0.0) {
      std::cerr << "skyplan plan: --uav-radius must be a finite number of metres >= 0, got '"
                << uav_radius_text << "'\n";
      return 2;
    }
    vehicle.uav_radius = v;
  }
  if (std::string e; !limit_overrides.apply(vm, vehicle, e)) {
    std::cerr << "skyplan plan: " << e << "\n";
    return 2;
  }
  ProblemConfig pc = file_pc;  // with the command line's --start / --goal
  for (const auto& w : unknownMapProblemKeys(cfg)) std::cerr << "skyplan plan: warning: " << w << "\n";
  if (!start_v.empty()) {
    pc.start = start_p;
    pc.has_start = true;
  }
  if (!goal_v.empty()) {
    pc.goal = goal_p;
    pc.has_goal = true;
  }
  // A command-line point replaces the file's, whichever form either has.
  if (!start_v.empty()) pc.start_geo = ProblemGeoPoint{};
  if (!goal_v.empty()) pc.goal_geo = ProblemGeoPoint{};
  if (!start_geo_v.empty()) {
    pc.start_geo = ProblemGeoPoint{true, start_geo.x(), start_geo.y(), start_geo.z(), "--start-geo", 0};
    pc.has_start = true;
  }
  if (!goal_geo_v.empty()) {
    pc.goal_geo = ProblemGeoPoint{true, goal_geo.x(), goal_geo.y(), goal_geo.z(), "--goal-geo", 0};
    pc.has_goal = true;
  }
  if (vm.count("altitude")) pc.altitude = altitude_text;
  if (!pc.has_start || !pc.has_goal) {
    std::cerr << "skyplan plan: " << cfg.name() << ": no " << (pc.has_start ? "goal" : "start")
              << " (give [problem] start.x/y/z and goal.x/y/z or start.lat/lon/alt and "
                 "goal.lat/lon/alt, or --start / --goal or --start-geo / --goal-geo)\n";
    return 1;
  }
  // The map depends on the config file only: a generator keeps the file's start and goal free,
  // never the command line's, so a --start inside a building is refused, not cleared.
  const auto map_ptr = std::make_shared<const UrbanMap>(buildConfigMap(mc, file_pc));
  const UrbanMap& map = *map_ptr;
  for (const std::string& w : map.warnings) std::cerr << "skyplan plan: warning: " << w << "\n";
  Eigen::Vector3d start = resolveProblemStart(pc, map);
  Eigen::Vector3d goal = resolveProblemGoal(pc, map);
  // The WGS84 view of the outputs' points, when the map has a CRS (docs/formats.md, Coordinates).
  const std::optional<GeoFrame> geo = mapGeoFrame(map);
  auto geoJson = [&](const Eigen::Vector3d& p) {
    const GeoWaypoint w = toGeoWaypoint(*geo, map.georef, p);
    return nlohmann::json{{"lat", w.lat}, {"lon", w.lon}, {"alt_amsl", w.alt_amsl},
                          {"alt_agl", w.alt_agl}};
  };
  auto geoText = [&](const Eigen::Vector3d& p) {
    const GeoWaypoint w = toGeoWaypoint(*geo, map.georef, p);
    return "lat " + coord(w.lat, 8) + " lon " + coord(w.lon, 8) + " alt " + coord(w.alt_amsl, 3) +
           " m AMSL, " + coord(w.alt_agl, 3) + " m AGL";
  };
  // A geographic export needs the map's CRS: refused now, before the search, with the reason
  // writeMission would give.
  if (export_format && needsGeo(*export_format) && !geo) {
    std::cerr << "skyplan plan: error: " << export_path << ": " << missingGeoReason(*export_format)
              << "\n";
    return 1;
  }
  SearchResult r;
  bool snap_failed = false;
  std::vector<Snap> snaps;
  if (snap) {
    using Query = std::tuple<const char*, Eigen::Vector3d*, SearchStatus>;
    for (auto [what, p, bad] : {Query{"start", &start, SearchStatus::InvalidStart},
                                Query{"goal", &goal, SearchStatus::InvalidGoal}}) {
      if (skyplan_app::isFreePoint(map.grid, *p)) continue;
      const skyplan_app::NearestFree nf = skyplan_app::nearestFree(map.grid, *p, snap_radius);
      if (!nf.found) {
        char b[64];
        std::snprintf(b, sizeof b, "%g", snap_radius);
        r.status = bad;
        r.message = std::string(what) + " " + fmt6(*p) + " " + whyBlocked(map.grid, *p) +
                    " and no free cell centre lies within --snap " + b + " m of it";
        snap_failed = true;
        break;
      }
      snaps.push_back({what, *p, nf.point, nf.distance});
      *p = nf.point;
    }
  }
  for (const auto& [what, p] : {std::pair<const char*, Eigen::Vector3d>{"start", start},
                                std::pair<const char*, Eigen::Vector3d>{"goal", goal}}) {
    if (!snap_failed && map.grid.contains(p) && map.grid.atPoint(p) == Voxel::Buffer)
      std::cerr << "skyplan plan: warning: " << what << " " << fmt(p)
                << " lies in the safety buffer (within " << map.config.buffer
                << " m of a building); planning anyway\n";
  }

  if (!snap_failed) {
    const DistanceField clearance(map.grid);
    if (vehicle.uav_radius > 0.0) {
      r = planWithRadius(map_ptr, clearance, params,
                         vehicle.uav_radius, time_limit, start, goal);
    } else {
      GridSearch search(map.grid, &clearance);
      SearchLimits limits;
      limits.time_limit_seconds = time_limit;
      r = search.plan(start, goal, params, limits);
    }
    if (r.status == SearchStatus::Timeout) {
      char b[64];
      std::snprintf(b, sizeof b, "%g", time_limit);
      r.message = std::string("time limit of ") + b + " s reached after " +
                  std::to_string(r.expansions) + " expansions" +
                  (vm.count("time-limit") ? "" : " (the default; give more with --time-limit S)");
    }
  }

  // --trajectory: the flyable trajectory of the path (skyplan/trajectory/Trajectory.h).
  const VehicleLimits limits = vehicleLimits(vehicle);
  // An export carries the trajectory's leg speeds (.plan, .waypoints) and samples (.csv), so it
  // makes one too; only --trajectory prints it.
  const bool show_trajectory = vm.count("trajectory") > 0;
  std::unique_ptr<Trajectory> trajectory;
  if ((show_trajectory || export_format) && r.solved())
    trajectory = std::make_unique<Trajectory>(planTrajectory(r.waypoints, limits, map.grid));
  if (trajectory && !trajectory->collision_free)
    std::cerr << "skyplan plan: warning: the trajectory is not collision free at uav_radius "
              << limits.uav_radius << " m (the path itself comes closer to an obstacle)\n";
  if (!save.empty()) {
    writeScene(save, map, config, start, goal, {scenePathFrom(planner_label, r)});
  }
  const bool exported = export_format && r.solved();
  if (exported) {
    const Mission mission = missionOf(map, r.waypoints, trajectory.get(),
                                      export_altitude == "amsl" ? MissionAltitude::Amsl
                                                                : MissionAltitude::Home,
                                      pc.name.empty() ? config : pc.name);
    writeMission(mission, export_path);
  } else if (export_format) {
    std::cerr << "skyplan plan: no route: nothing exported to " << export_path << "\n";
  }
  const PathMetrics& m = r.metrics;
  if (json) {
    nlohmann::json j;
    j["planner"] = planner_label;
    j["status"] = toString(r.status);
    if (!r.solved()) j["message"] = r.message;
    j["map"] = map.description;
    j["config"] = config;
    j["start"] = {start.x(), start.y(), start.z()};
    j["goal"] = {goal.x(), goal.y(), goal.z()};
    if (snap) {
      j["snap_radius"] = snap_radius;
      nlohmann::json moved = nlohmann::json::object();
      for (const Snap& s : snaps)
        moved[s.what] = {{"from", {s.from.x(), s.from.y(), s.from.z()}},
                         {"to", {s.to.x(), s.to.y(), s.to.z()}},
                         {"distance", s.distance}};
      j["snapped"] = std::move(moved);
    }
    nlohmann::json wp = nlohmann::json::array();
    for (const auto& w : r.waypoints) wp.push_back({w.x(), w.y(), w.z()});
    j["waypoints"] = std::move(wp);
    if (geo) {
      j["crs"] = {{"crs", geo->crs()},
                  {"name", geo->name()},
                  {"vertical_datum", map.georef.vertical_datum},
                  {"offset", {geo->offset().x(), geo->offset().y(), geo->offset().z()}},
                  {"ground_z", map.georef.ground_z}};
      j["start_geo"] = geoJson(start);
      j["goal_geo"] = geoJson(goal);
      nlohmann::json gw = nlohmann::json::array();
      for (const auto& w : r.waypoints) gw.push_back(geoJson(w));
      j["waypoints_geo"] = std::move(gw);
    }
    j["path_nodes"] = m.path_nodes;
    j["length"] = m.length;
    j["flight_cost"] = m.flight_cost;
    j["safety_cost"] = m.safety_cost;
    j["planning_seconds"] = r.planning_seconds;
    j["expansions"] = r.expansions;
    j["los_checks"] = r.los_checks;
    j["turns"] = m.turns;
    j["total_turn_deg"] = m.total_turn_deg;
    j["max_turn_deg"] = m.max_turn_deg;
    j["min_clearance"] = num(m.min_clearance);
    j["gamma"] = params.gamma;
    if (planner == "improved_astar") j["preset"] = preset;
    j["time_limit"] = time_limit;
    j["uav_radius"] = vehicle.uav_radius;
    if (!save.empty()) j["saved"] = save;
    if (exported) j["exported"] = export_path;
    if (trajectory && show_trajectory) j["trajectory"] = skyplan_app::trajectoryJson(*trajectory, limits);
    std::cout << j.dump(1) << "\n";
  } else {
    std::cout << planner_label << " on " << map.description << "\n"
              << "  start " << fmt(start) << "  goal " << fmt(goal) << "\n";
    if (geo) {
      std::cout << "  CRS " << geo->crs() << " (" << geo->name() << "), altitudes AMSL in "
                << map.georef.vertical_datum << ", AGL over the map's ground z = "
                << coord(map.georef.ground_z, 3) << "\n"
                << "  start " << geoText(start) << "\n  goal  " << geoText(goal) << "\n";
    }
    if (vehicle.uav_radius > 0.0)
      std::printf("  UAV radius %g m (every segment checked with the swept sphere)\n",
                  vehicle.uav_radius);
    for (const Snap& s : snaps)
      std::printf("  %s snapped from %s to %s, %.6g m\n", s.what, fmt6(s.from).c_str(),
                  fmt6(s.to).c_str(), s.distance);
    std::cout
              << "  status: " << toString(r.status) << (r.solved() ? "" : " (" + r.message + ")")
              << "\n";
    if (r.solved()) {
      std::printf("  path nodes %zu, length %.4f m, flight cost %.4f, safety cost %.4f\n",
                  m.path_nodes, m.length, m.flight_cost, m.safety_cost);
      std::printf("  turns %zu (total %.1f deg, largest %.1f deg), min clearance %.3f m\n", m.turns,
                  m.total_turn_deg, m.max_turn_deg, m.min_clearance);
      std::cout << "  waypoints (" << r.waypoints.size() << "):\n";
      for (const auto& w : r.waypoints)
        std::cout << "    " << fmt(w) << (geo ? "  " + geoText(w) : std::string()) << "\n";
      if (trajectory && show_trajectory) skyplan_app::printTrajectory(*trajectory, limits);
    }
    std::printf("  planning %.6f s, %zu expansions, %zu line-of-sight checks\n", r.planning_seconds,
                r.expansions, r.los_checks);
    if (!save.empty()) std::cout << "  scene saved to " << save << "\n";
    if (exported) std::cout << "  route exported to " << export_path << "\n";
  }
  if (!r.solved() && !json) std::cerr << "skyplan plan: " << r.message << "\n";
  if (!r.solved() && json) std::cerr << "skyplan plan: " << toString(r.status) << ": " << r.message << "\n";
  return r.solved() ? 0 : 1;
}

const skyplan_app::RegisterCommand reg("plan", "plan one query (improved or traditional A*)", run);

}  // namespace
