// Map benchmark: builds data/city1k.cfg (1000 x 1000 x 100 cells, 10^8 voxels) and prints the
// generation and safety-buffer seconds and the peak RSS against the budget
// (generation + buffer <= 5 s on a 2-core machine; peak memory <= 3 bytes per voxel + 100 MB).
// Usage: skyplan_map_bench [CONFIG] [--threads N] [--repeat N] [--buffer METRES]
// (--buffer overrides the config's width: > 4 cells exercises the lower-envelope passes.)
#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/CityGenerator.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

long long procStatusKb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string f = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.rfind(f, 0) == 0) return std::atoll(line.c_str() + f.size());
  return 0;
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string config = std::string(SKYPLAN_DATA_DIR) + "/city1k.cfg";
  unsigned threads = 0;
  int repeat = 1;
  double buffer = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      threads = unsigned(std::atoi(argv[++i]));
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--buffer" && i + 1 < argc) {
      buffer = std::atof(argv[++i]);
    } else if (a == "--help" || a == "-h") {
      std::cout << "usage: skyplan_map_bench [CONFIG] [--threads N] [--repeat N] [--buffer METRES]\n";
      return 0;
    } else {
      config = a;
    }
  }
  try {
    const auto cfg = skyplan::ConfigFile::load(config);
    auto mc = skyplan::parseMapConfig(cfg);
    if (buffer >= 0) mc.buffer = buffer;
    const auto pc = skyplan::parseProblemConfig(cfg);
    if (mc.source != "generate") {
      std::cerr << "map_bench: " << config << " does not generate its map\n";
      return 1;
    }
    std::vector<Eigen::Vector3d> keep;
    if (pc.has_start) keep.push_back(pc.start);
    if (pc.has_goal) keep.push_back(pc.goal);
    const long long rss0 = procStatusKb("VmHWM");
    double best_gen = 1e30, best_buf = 1e30;
    std::size_t voxels = 0;
    skyplan::VoxelGrid::Counts counts;
    std::size_t buildings = 0;
    double density = 0;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      auto city = skyplan::generateCity(mc, keep, mc.buffer + mc.resolution);
      const auto t1 = std::chrono::steady_clock::now();
      skyplan::applySafetyBuffer(city.grid, mc.buffer, threads);
      const auto t2 = std::chrono::steady_clock::now();
      best_gen = std::min(best_gen, seconds(t0, t1));
      best_buf = std::min(best_buf, seconds(t1, t2));
      voxels = city.grid.size();
      counts = city.grid.counts();
      buildings = city.buildings.size();
      density = city.density;
    }
    const long long peak = procStatusKb("VmHWM") * 1024;
    const double budget = 3.0 * double(voxels) + 100e6;
    std::cout << "config:            " << config << "\n"
              << "voxels:            " << voxels << " (" << counts.obstacle << " obstacle, "
              << counts.buffer << " buffer, " << counts.free << " free)\n"
              << "buffer width m:    " << mc.buffer << "\n"
              << "buildings:         " << buildings << ", density " << density << "\n"
              << "threads:           " << (threads == 0 ? std::string("auto") : std::to_string(threads))
              << ", best of " << repeat << "\n"
              << "generation s:      " << best_gen << "\n"
              << "buffer s:          " << best_buf << "\n"
              << "total s:           " << best_gen + best_buf << "  (target <= 5 s)\n"
              << "peak RSS bytes:    " << peak << "  (" << double(peak) / double(voxels)
              << " B/voxel; at start " << rss0 * 1024 << ")\n"
              << "budget bytes:      " << static_cast<long long>(budget)
              << "  (3 B/voxel + 100 MB): " << (double(peak) <= budget ? "within" : "OVER") << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "map_bench: error: " << e.what() << "\n";
    return 1;
  }
}
