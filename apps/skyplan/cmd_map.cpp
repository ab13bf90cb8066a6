// skyplan map: builds the map a config file describes and prints its figures.
#include "Command.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapSource.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace {

const char* const kUsage =
    "usage: skyplan map --config FILE.cfg [--out FILE.bt] [--json]\n"
    "\n"
    "Builds the map of the config's [map] section (generated city or a .bt/.ot/.3dmap file),\n"
    "applies the safety buffer and prints its figures.\n"
    "\n"
    "  --config FILE  OMPL.app-style config with [map] (and [problem]) sections\n"
    "  --out FILE.bt  also write the map as an OctoMap binary tree (obstacles occupied, the rest\n"
    "                 free); world coordinates when they fit the octree, else map-local\n"
    "  --json         print one JSON object instead of text\n"
    "  --help         this text\n"
    "\n"
    "Exit status: 0 ok, 1 bad input (the message names the file and line), 2 usage.\n";

/// Peak resident set size of this process (VmHWM), bytes; 0 when unknown.
long long peakRssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream s(line.substr(6));
      long long kb = 0;
      s >> kb;
      return kb * 1024;
    }
  }
  return 0;
}

int usageError(const std::string& msg) {
  std::cerr << "skyplan map: " << msg << "\n" << kUsage;
  return 2;
}

int runMap(int argc, char** argv) {
  std::string config, out;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--config" || a == "--out") {
      if (i + 1 >= argc) return usageError("option " + a + " needs a value");
      (a == "--config" ? config : out) = argv[++i];
    } else if (a.rfind("--config=", 0) == 0) {
      config = a.substr(9);
    } else if (a.rfind("--out=", 0) == 0) {
      out = a.substr(6);
    } else {
      return usageError("unknown argument '" + a + "'");
    }
  }
  if (config.empty()) return usageError("--config FILE is required");

  try {
    const skyplan::ConfigFile cfg = skyplan::ConfigFile::load(config);
    const skyplan::MapConfig mc = skyplan::parseMapConfig(cfg);
    const skyplan::ProblemConfig pc = skyplan::parseProblemConfig(cfg);
    for (const auto& w : skyplan::unknownMapProblemKeys(cfg)) std::cerr << "skyplan map: warning: " << w << "\n";
    skyplan::UrbanMap map;
    try {
      // A generated map keeps the file's start and goal free (and says so in its description).
      map = skyplan::buildConfigMap(mc, pc);
    } catch (const skyplan::MapError& e) {
      // Say which config line chose the failing source.
      if (mc.source == "generate") throw;
      throw skyplan::MapError(cfg.where("map.source") + ": map.source: " + e.what());
    }
    for (const auto& w : map.warnings) std::cerr << "skyplan map: warning: " << w << "\n";
    bool local = false;
    if (!out.empty()) local = skyplan::writeBtAuto(map.grid, out);
    const auto n = map.grid.counts();
    const auto& g = map.grid;
    // Start and goal in world coordinates (x/y/z in the problem's frame, or WGS84).
    const Eigen::Vector3d start_w = pc.has_start ? skyplan::resolveProblemStart(pc, map) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d goal_w = pc.has_goal ? skyplan::resolveProblemGoal(pc, map) : Eigen::Vector3d::Zero();
    auto pointState = [&](const Eigen::Vector3d& w) {
      if (!g.contains(w)) return std::string("outside");
      switch (g.atPoint(w)) {
        case skyplan::Voxel::Free: return std::string("free");
        case skyplan::Voxel::Buffer: return std::string("buffer");
        default: return std::string("obstacle");
      }
    };
    const long long rss = peakRssBytes();
    if (json) {
      nlohmann::ordered_json j;
      j["config"] = config;
      j["description"] = map.description;
      j["source"] = mc.source;
      j["size"] = {g.nx(), g.ny(), g.nz()};
      j["resolution"] = g.resolution();
      j["origin"] = {g.origin().x(), g.origin().y(), g.origin().z()};
      j["buffer"] = mc.buffer;
      j["voxels"] = {{"obstacle", n.obstacle}, {"buffer", n.buffer}, {"free", n.free}};
      j["density"] = map.density;
      j["buildings"] = map.buildings.size();
      if (pc.has_start) {
        const Eigen::Vector3d& s = start_w;
        j["start"] = {s.x(), s.y(), s.z()};
        j["start_cell"] = pointState(s);
      }
      if (pc.has_goal) {
        const Eigen::Vector3d& s = goal_w;
        j["goal"] = {s.x(), s.y(), s.z()};
        j["goal_cell"] = pointState(s);
      }
      if (!out.empty()) {
        j["out"] = out;
        j["out_frame"] = local ? "local" : "world";
      }
      // Geofences and the airspace band as applied (world z; null: unbounded).
      const auto zOrNull = [](double z) { return std::isfinite(z) ? nlohmann::ordered_json(z) : nlohmann::ordered_json(); };
      j["geofences"] = nlohmann::ordered_json::array();
      for (const auto& f : map.geofences)
        j["geofences"].push_back({{"name", f.name}, {"cells", f.cells}, {"z_floor", zOrNull(f.z_floor)},
                                  {"z_ceiling", zOrNull(f.z_ceiling)}});
      if (map.airspace.given())
        j["airspace"] = {{"z_floor", zOrNull(map.airspace.z_floor)},
                         {"z_ceiling", zOrNull(map.airspace.z_ceiling)}, {"cells", map.airspace.cells}};
      j["warnings"] = map.warnings;
      j["build_seconds"] = map.build_seconds;
      j["peak_rss_bytes"] = rss;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << std::setprecision(6);
      std::cout << "map:        " << map.description << "\n"
                << "size:       " << g.nx() << " x " << g.ny() << " x " << g.nz() << " cells of "
                << g.resolution() << " m, origin (" << g.origin().x() << ", " << g.origin().y()
                << ", " << g.origin().z() << ")\n"
                << "voxels:     " << n.obstacle << " obstacle, " << n.buffer << " buffer ("
                << mc.buffer << " m), " << n.free << " free\n"
                << "density:    " << map.density * 100.0 << " % of ground cells covered";
      if (!map.buildings.empty()) std::cout << ", " << map.buildings.size() << " buildings";
      std::cout << "\n";
      auto show = [](const Eigen::Vector3d& p) {
        std::ostringstream s;
        s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
        return s.str();
      };
      if (pc.has_start)
        std::cout << "start:      " << show(pc.start_geo.given ? start_w : pc.start) << " " << pointState(start_w) << "\n";
      if (pc.has_goal)
        std::cout << "goal:       " << show(pc.goal_geo.given ? goal_w : pc.goal) << " " << pointState(goal_w) << "\n";
      std::cout << "built in:   " << map.build_seconds << " s, peak RSS " << double(rss) / 1e6 << " MB\n";
      if (!out.empty()) {
        std::cout << "written:    " << out << " ("
                  << (local ? "map-local frame: world = file + origin; the world frame does not fit an octree"
                            : "world frame")
                  << ")\n";
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "skyplan map: error: " << e.what() << "\n";
    return 1;
  }
}

const skyplan_app::RegisterCommand kRegister("map", "build a map from a config and print its figures", runMap);

}  // namespace
