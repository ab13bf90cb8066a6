// City-model map build time (target: delft.json at 0.5 m, map and buffer in <= 2 s).
//
//   skyplan_city_bench [--resolution R] [--buffer B] [--repeat N] [FILE ...]
//
// Default: data/delft.json at 0.5 m with a 1 m buffer, 5 runs. For each file it prints the
// model's figures (buildings, height range, origin, grid) and the median / min time of reading,
// rasterising, voxelising and buffering, and the total (what buildMap spends on the source).

#include "skyplan/city/CityModelLoader.h"
#include "skyplan/config/Numbers.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace {

using skyplan::median;

int usage() {
  std::cerr << "usage: skyplan_city_bench [--resolution R] [--buffer B] [--repeat N] [FILE ...]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double resolution = 0.5, buffer = 1.0;
  int repeat = 5;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&](double& out) {
      if (a + 1 >= argc || !skyplan::parseFiniteDouble(argv[a + 1], out)) return false;
      ++a;
      return true;
    };
    double v = 0;
    if (arg == "--resolution") {
      if (!value(resolution) || resolution <= 0) return usage();
    } else if (arg == "--buffer") {
      if (!value(buffer) || buffer < 0) return usage();
    } else if (arg == "--repeat") {
      if (!value(v) || v < 1 || v > 1000) return usage();
      repeat = static_cast<int>(v);
    } else if (!arg.empty() && arg[0] == '-') {
      return usage();
    } else {
      files.push_back(arg);
    }
  }
  if (files.empty()) files.push_back(std::string(SKYPLAN_DATA_DIR) + "/delft.json");

  for (const auto& file : files) {
    skyplan::MapConfig cfg;
    cfg.source = cfg.source_path = file;
    cfg.resolution = resolution;
    cfg.buffer = buffer;
    std::vector<double> read, raster, voxel, buf, total;
    skyplan::CityMapReport rep;
    skyplan::UrbanMap map;
    try {
      for (int run = 0; run < repeat; ++run) {
        map = skyplan::loadCityModel(cfg, &rep);
        read.push_back(rep.read_seconds);
        raster.push_back(rep.raster_seconds);
        voxel.push_back(rep.voxel_seconds);
        buf.push_back(rep.buffer_seconds);
        total.push_back(map.build_seconds);
      }
    } catch (const std::exception& e) {
      std::cerr << "skyplan_city_bench: " << e.what() << "\n";
      return 1;
    }
    for (const auto& w : rep.warnings) std::cerr << "warning: " << w << "\n";
    const auto counts = map.grid.counts();
    std::printf("%s\n", map.description.c_str());
    std::printf("  buildings %zu (parts %zu, blocks %zu), skipped geometries %zu\n",
                rep.buildings, rep.parts, rep.blocks, rep.skipped_geometries);
    std::printf("  z range %.3f .. %.3f m, building heights %.3f .. %.3f m\n", rep.z_min,
                rep.z_max, rep.height_min, rep.height_max);
    std::printf("  grid %d x %d x %d = %zu voxels at %.3f m, buffer %.2f m: obstacle %zu, "
                "buffer %zu, free %zu; footprint density %.4f\n",
                map.grid.nx(), map.grid.ny(), map.grid.nz(), map.grid.size(), resolution, buffer,
                counts.obstacle, counts.buffer, counts.free, map.density);
    std::printf("  seconds over %d runs (median / min): read %.4f / %.4f, rasterise %.4f / %.4f, "
                "voxelise %.4f / %.4f, buffer %.4f / %.4f, total %.4f / %.4f\n",
                repeat, median(read), *std::min_element(read.begin(), read.end()), median(raster),
                *std::min_element(raster.begin(), raster.end()), median(voxel),
                *std::min_element(voxel.begin(), voxel.end()), median(buf),
                *std::min_element(buf.begin(), buf.end()), median(total),
                *std::min_element(total.begin(), total.end()));
    std::printf("  target: map and buffer built in <= 2 s: %s (median total %.3f s)\n",
                median(total) <= 2.0 ? "met" : "NOT met", median(total));
  }
  return 0;
}
