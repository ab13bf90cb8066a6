// skyplan probe: what the map of a config holds at one point (class, clearance, nearest free
// point), so that a user of a scanned map can pick a start and a goal.
#include "CliArgs.h"
#include "Command.h"
#include "PointQuery.h"

#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace po = boost::program_options;
using namespace skyplan;

namespace {

std::string fmt(const Eigen::Vector3d& p) {
  char b[160];
  std::snprintf(b, sizeof b, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return b;
}

std::string fmtCell(const CellIndex& c) {
  return std::to_string(c.i) + " " + std::to_string(c.j) + " " + std::to_string(c.k);
}

nlohmann::json arr(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
nlohmann::json arr(const CellIndex& c) { return {c.i, c.j, c.k}; }

int run(int argc, char** argv) {
  po::options_description opts(
      "skyplan probe --config FILE.cfg --point X Y Z [--json]\n"
      "Builds the config's map and reports one point: the cell holding it, the cell's class (free,\n"
      "buffer, obstacle, or outside the map), its clearance (the exact distance to the nearest\n"
      "obstacle cell; space beyond the map is not counted) and the nearest free point (the centre\n"
      "of the nearest Free cell, by Euclidean distance, in the whole map). X Y Z are in the\n"
      "frame of the config's [problem] (problem.frame), as --start of skyplan plan takes them,\n"
      "and so is the nearest free point. A point outside the map is answered too (class\n"
      "outside, exit 0).\n"
      "Exit status: 0 answered, 1 bad input (the config or its map), 2 usage.\n"
      "options");
  std::string config;
  std::vector<double> point_v;
  opts.add_options()("help,h", "this help")(
      "config", po::value(&config), "config file (.cfg) with [map] (and [problem])")(
      "point", po::value(&point_v)->multitoken(), "the point X Y Z (problem frame)")(
      "json", "print one JSON object instead of text");
  if (skyplan_app::wantsHelp(argc, argv)) {
    std::cout << opts << "\n";
    return 0;
  }
  po::variables_map vm;
  Eigen::Vector3d point;
  try {
    po::store(po::command_line_parser(argc, argv)
                  .options(opts)
                  .style(skyplan_app::longOptionStyle())
                  .run(),
              vm);
    po::notify(vm);
    if (config.empty()) throw po::error("--config FILE.cfg is required");
    if (point_v.empty()) throw po::error("--point X Y Z is required");
    point = skyplan_app::parsePoint(point_v, "point");
  } catch (const po::error& e) {
    std::cerr << "skyplan probe: " << e.what() << "\n" << opts << "\n";
    return 2;
  }
  const bool json = vm.count("json") > 0;

  // ConfigError / MapError carry file:line; main() prints them, exit 1.
  const ConfigFile cfg = ConfigFile::load(config);
  const MapConfig mc = parseMapConfig(cfg);
  const ProblemConfig pc = parseProblemConfig(cfg);
  for (const auto& w : unknownMapProblemKeys(cfg)) std::cerr << "skyplan probe: warning: " << w << "\n";
  const UrbanMap map = buildConfigMap(mc, pc);
  for (const std::string& w : map.warnings) std::cerr << "skyplan probe: warning: " << w << "\n";
  const VoxelGrid& g = map.grid;
  const Eigen::Vector3d world = resolveProblemPoint(pc, map, point);
  const Eigen::Vector3d frame_shift = world - point;  // world = problem frame + shift

  const skyplan_app::PointClass cls = skyplan_app::classify(g, world);
  const bool inside = cls != skyplan_app::PointClass::Outside;
  const bool touches = skyplan_app::touchesObstacle(g, world);
  const CellIndex cell = g.worldToCell(world);
  double clearance = std::nan("");
  if (inside) clearance = DistanceField(g).distance(world);  // +inf: the map has no obstacle
  const skyplan_app::NearestFree nf = skyplan_app::nearestFree(g, world);

  const std::string bounds = fmt(g.origin()) + " - " + fmt(g.maxCorner());
  if (json) {
    nlohmann::ordered_json j;
    j["config"] = config;
    j["map"] = map.description;
    j["frame"] = pc.frame;
    j["point"] = arr(point);
    j["world"] = arr(world);
    j["cell"] = arr(cell);
    j["class"] = skyplan_app::toString(cls);
    if (!inside) j["map_bounds"] = {arr(g.origin()), arr(g.maxCorner())};
    j["touches_obstacle"] = touches;
    j["clearance"] = std::isfinite(clearance) ? nlohmann::ordered_json(clearance) : nullptr;
    if (nf.found) {
      j["nearest_free"] = {{"point", arr(nf.point - frame_shift)},
                           {"world", arr(nf.point)},
                           {"cell", arr(nf.cell)},
                           {"distance", nf.distance}};
    } else {
      j["nearest_free"] = nullptr;
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "map:        " << map.description << "\n"
            << "point:      " << fmt(point) << " (problem frame " << pc.frame << ")";
  if (pc.frame == "map") std::cout << ", world " << fmt(world);
  std::cout << "\n";
  if (inside) {
    std::cout << "cell:       " << fmtCell(cell) << "\n"
              << "class:      " << skyplan_app::toString(cls);
    if (touches) std::cout << " (on the face of an obstacle cell: a start or goal here is refused)";
    std::cout << "\n";
    char b[64];
    if (std::isinf(clearance)) {
      std::cout << "clearance:  none (the map has no obstacle cell)\n";
    } else {
      std::snprintf(b, sizeof b, "%.6g", clearance);
      std::cout << "clearance:  " << b << " m"
                << (clearance == 0.0 ? " (in or on an obstacle)" : " to the nearest obstacle")
                << "\n";
    }
  } else {
    std::cout << "cell:       " << fmtCell(cell) << " (outside the map " << bounds << ")\n"
              << "class:      outside (the planner treats it as blocked)\n"
              << "clearance:  - (outside the map)\n";
  }
  if (nf.found) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", nf.distance);
    std::cout << "nearest free point: " << fmt(nf.point - frame_shift) << ", " << b
              << " m away (cell " << fmtCell(nf.cell) << ")\n";
  } else {
    std::cout << "nearest free point: none (the map has no free cell)\n";
  }
  return 0;
}

const skyplan_app::RegisterCommand reg(
    "probe", "report one point of a config's map: class, clearance, nearest free point", run);

}  // namespace
