// OctoMap scans at the resolution asked for: load time and peak memory of buildMap on two
// synthetic 0.05 m scans, at their own resolution and at 0.2 m, against the OcTree path a user
// had before map.resolution was honoured (octomap::OcTree::readBinary, the full fine grid via
// gridFromOcTree, then an any-obstacle max-pool to 0.2 m), each case in its own process so that
// its peak RSS (VmHWM) is its own.
//
// The scans are synthetic and reproducible (seeded): a rough ground heightfield (per 5 cm column
// a smooth relief plus 0-2 voxels of noise), box buildings (walls occupied from the ground to
// the roof, roofs occupied, their insides unknown), tree canopies (each canopy voxel occupied
// with probability 0.35), missed rays (air voxels in the lowest 3 m unknown with probability
// 0.002), free air above up to the top of the box, unknown below the ground. The .bt is written
// directly in OctoMap's binary encoding, pruned as OctoMap prunes (a node whose eight children
// are the same leaf is that leaf), so leaves do not prune along the rough surfaces.
//
//   skyplan_scan_bench [--seed N] [--no-old-large] [--keep DIR]
#include "skyplan/io/OctoMapIO.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/source/MapSource.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace {

std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double unit(std::uint64_t seed, long long x, long long y, long long z) {
  const std::uint64_t h = mix(seed ^ mix(std::uint64_t(x) * 0x1F123BB5ULL ^ mix(std::uint64_t(y) * 0x5F356495ULL ^ std::uint64_t(z))));
  return double(h >> 11) * (1.0 / 9007199254740992.0);
}

/// The synthetic scene, column by column, in 0.05 m voxels with keys 2^15 + (x, y, z).
class Scene {
 public:
  Scene(int nx, int ny, int nz, std::uint64_t seed) : nx_(nx), ny_(ny), nz_(nz), seed_(seed) {
    col_.resize(std::size_t(nx) * std::size_t(ny));
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        Col& c = at(x, y);
        c.g = std::int16_t(5 + std::lround(3.0 * std::sin(x / 97.0) * std::cos(y / 131.0)) +
                           int(unit(seed, x, y, -1) * 3.0));
      }
    std::mt19937_64 rng(seed);
    const double area = double(nx) * ny * 0.0025;  // m²
    const int buildings = int(area / 260.0), trees = int(area / 60.0);
    for (int b = 0; b < buildings; ++b) {
      const int w = std::uniform_int_distribution<int>(80, 240)(rng), d = std::uniform_int_distribution<int>(80, 240)(rng);
      const int x0 = std::uniform_int_distribution<int>(0, std::max(0, nx - w))(rng);
      const int y0 = std::uniform_int_distribution<int>(0, std::max(0, ny - d))(rng);
      const int t = std::uniform_int_distribution<int>(60, std::min(nz - 4, 200))(rng);
      for (int y = y0; y < std::min(ny, y0 + d); ++y)
        for (int x = x0; x < std::min(nx, x0 + w); ++x) {
          Col& c = at(x, y);
          const bool wall = x == x0 || y == y0 || x == x0 + w - 1 || y == y0 + d - 1;
          const int top = t + int(unit(seed, x, y, -2) * 2.0);
          if (c.kind == 0 || top > c.t) {
            c.kind = wall ? 1 : 2;
            c.t = std::int16_t(top);
          }
        }
    }
    for (int k = 0; k < trees; ++k) {
      const int cx = std::uniform_int_distribution<int>(0, nx - 1)(rng), cy = std::uniform_int_distribution<int>(0, ny - 1)(rng);
      const int rad = std::uniform_int_distribution<int>(20, 60)(rng);
      const int lo = std::uniform_int_distribution<int>(30, 60)(rng), hi = lo + std::uniform_int_distribution<int>(30, 80)(rng);
      for (int y = std::max(0, cy - rad); y < std::min(ny, cy + rad); ++y)
        for (int x = std::max(0, cx - rad); x < std::min(nx, cx + rad); ++x) {
          Col& c = at(x, y);
          if (c.kind != 0 || (x - cx) * (x - cx) + (y - cy) * (y - cy) > rad * rad) continue;
          c.c0 = std::int16_t(std::min(nz - 1, c.g + lo));
          c.c1 = std::int16_t(std::min(nz - 1, c.g + hi));
        }
    }
    // Column summaries: below zlo all unknown, above zhi all free.
    for (auto& c : col_) {
      if (c.kind == 2) {
        c.zlo = c.zhi = c.t;
      } else if (c.kind == 1) {
        c.zlo = c.g;
        c.zhi = c.t;
      } else {
        c.zlo = c.g;
        c.zhi = std::int16_t(std::max<int>(c.g + kNoiseBand, c.c1));
      }
    }
    // Min / max pyramids of zlo / zhi over aligned 2^l x 2^l column blocks.
    for (int l = 0; l <= 15; ++l) {
      const int bx = ((nx - 1) >> l) + 1, by = ((ny - 1) >> l) + 1;
      Level L;
      L.bx = bx;
      L.lo.assign(std::size_t(bx) * std::size_t(by), std::int16_t(32767));
      L.hi.assign(std::size_t(bx) * std::size_t(by), std::int16_t(-32768));
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const Col& c = at(x, y);
          const std::size_t i = std::size_t(y >> l) * std::size_t(bx) + std::size_t(x >> l);
          L.lo[i] = std::min(L.lo[i], c.zlo);
          L.hi[i] = std::max(L.hi[i], c.zhi);
        }
      levels_.push_back(std::move(L));
      if (bx == 1 && by == 1) break;
    }
  }

  /// The .bt file of the scene at 0.05 m.
  std::string bt(std::size_t& nodes) {
    std::string data;
    nodes = 1;
    emit(16, 0, 0, 0, data, nodes);
    std::ostringstream h;
    h << "# Octomap OcTree binary file\n# synthetic scan written by skyplan_scan_bench\nid OcTree\nsize "
      << nodes << "\nres 0.05\ndata\n";
    return h.str() + data;
  }

 private:
  static constexpr int kNoiseBand = 60;  // 3 m of air above the ground with missed rays
  struct Col {
    std::int16_t g = 0, t = 0, c0 = 0, c1 = 0, zlo = 0, zhi = 0;
    std::uint8_t kind = 0;  // 0 ground (maybe a canopy), 1 building wall, 2 roof
  };
  struct Level {
    int bx = 1;
    std::vector<std::int16_t> lo, hi;
  };
  Col& at(int x, int y) { return col_[std::size_t(y) * std::size_t(nx_) + std::size_t(x)]; }

  /// 0 unknown, 1 free, 2 occupied.
  int voxel(int x, int y, int z) {
    const Col& c = at(x, y);
    if (z < c.zlo) return 0;
    if (z > c.zhi) return 1;
    if (c.kind == 2) return 2;  // z == t
    if (c.kind == 1) return 2;  // g <= z <= t
    if (z == c.g) return 2;
    if (c.c1 > 0 && z >= c.c0 && z <= c.c1) return unit(seed_, x, y, z) < 0.35 ? 2 : 1;
    if (z < c.g + kNoiseBand && unit(seed_ + 1, x, y, z) < 0.002) return 0;
    return 1;
  }

  /// Emits the block of level l at block coordinates (kx, ky, kz) (keys kx 2^l ...); returns
  /// its code (0 unknown, 1 free, 2 occupied, 3 inner) and appends an inner block's encoding.
  int emit(int l, long long kx, long long ky, long long kz, std::string& out, std::size_t& nodes) {
    const long long s = 1LL << l;
    const long long x0 = kx * s - 32768, y0 = ky * s - 32768, z0 = kz * s - 32768;
    if (x0 >= nx_ || y0 >= ny_ || z0 >= nz_ || x0 + s <= 0 || y0 + s <= 0 || z0 + s <= 0) return 0;
    const bool inside = x0 >= 0 && y0 >= 0 && z0 >= 0 && x0 + s <= nx_ && y0 + s <= ny_ && z0 + s <= nz_;
    if (inside && l <= 15 && std::size_t(l) < levels_.size()) {
      const Level& L = levels_[std::size_t(l)];
      const std::size_t i = std::size_t(y0 >> l) * std::size_t(L.bx) + std::size_t(x0 >> l);
      if (z0 > L.hi[i]) return 1;
      if (z0 + s - 1 < L.lo[i]) return 0;
    }
    if (l == 0) return voxel(int(x0), int(y0), int(z0));
    const std::size_t at0 = out.size();
    out.push_back(0);
    out.push_back(0);
    int code[8];
    for (int c = 0; c < 8; ++c)
      code[c] = emit(l - 1, 2 * kx + (c & 1), 2 * ky + ((c >> 1) & 1), 2 * kz + ((c >> 2) & 1), out, nodes);
    bool same = code[0] != 3;
    for (int c = 1; c < 8 && same; ++c) same = code[c] == code[0];
    if (same) {
      out.resize(at0);
      return code[0];
    }
    unsigned bits = 0;
    for (int c = 0; c < 8; ++c) {
      bits |= unsigned(code[c]) << (2 * c);
      if (code[c] != 0) ++nodes;
    }
    out[at0] = char(bits & 0xFF);
    out[at0 + 1] = char(bits >> 8);
    return 3;
  }

  int nx_, ny_, nz_;
  std::uint64_t seed_;
  std::vector<Col> col_;
  std::vector<Level> levels_;
};

double vmHwmMb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return -1;
}

double memAvailableMb() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("MemAvailable:", 0) == 0) return std::atof(line.c_str() + 13) / 1024.0;
  return -1;
}

/// Child: one case. Prints "seconds peak_mb nx ny nz obstacle".
int runCase(const std::string& path, double res, const std::string& how, double buffer) {
  const auto t0 = std::chrono::steady_clock::now();
  skyplan::VoxelGrid g;
  if (how == "new") {
    skyplan::MapConfig mc;
    mc.source = mc.source_path = path;
    mc.resolution_given = res > 0;
    mc.resolution = res > 0 ? res : 1.0;
    mc.buffer = buffer;
    skyplan::UrbanMap map = skyplan::buildMap(mc);
    g = std::move(map.grid);
  } else {
    // The OcTree path: OctoMap's reader, the full fine grid, then a max-pool by hand.
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(path)) return 2;
    skyplan::VoxelGrid fine = skyplan::gridFromOcTree(tree, skyplan::UnknownPolicy::Obstacle);
    if (res > 0 && std::abs(res - fine.resolution()) > 1e-12) {
      const int f = int(std::lround(res / fine.resolution()));
      skyplan::VoxelGrid c((fine.nx() + f - 1) / f, (fine.ny() + f - 1) / f, (fine.nz() + f - 1) / f, res, fine.origin());
      for (int k = 0; k < fine.nz(); ++k)
        for (int j = 0; j < fine.ny(); ++j)
          for (int i = 0; i < fine.nx(); ++i)
            if (fine.at(i, j, k) == skyplan::Voxel::Obstacle) c.set(i / f, j / f, k / f, skyplan::Voxel::Obstacle);
      g = std::move(c);
    } else {
      g = std::move(fine);
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << secs << " " << vmHwmMb() << " " << g.nx() << " " << g.ny() << " " << g.nz() << " "
            << g.counts().obstacle << "\n";
  return 0;
}

struct Result {
  bool ok = false;
  double secs = 0, mb = 0;
  long long nx = 0, ny = 0, nz = 0, obstacle = 0;
};

Result spawn(const std::string& self, const std::string& path, double res, const std::string& how, double buffer) {
  std::ostringstream cmd;
  cmd << "'" << self << "' --case '" << path << "' " << std::setprecision(17) << res << " " << how << " " << buffer;
  Result r;
  FILE* p = popen(cmd.str().c_str(), "r");
  if (p == nullptr) return r;
  char buf[512] = {};
  if (std::fgets(buf, sizeof buf, p) != nullptr) {
    std::istringstream in(buf);
    r.ok = bool(in >> r.secs >> r.mb >> r.nx >> r.ny >> r.nz >> r.obstacle);
  }
  r.ok = pclose(p) == 0 && r.ok;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "--case") {
    try {
      return runCase(argv[2], std::atof(argv[3]), argv[4], std::atof(argv[5]));
    } catch (const std::exception& e) {
      std::cerr << "skyplan_scan_bench: " << e.what() << "\n";
      return 1;
    }
  }
  std::uint64_t seed = 1;
  bool oldLarge = true;
  std::string keep;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--no-old-large") {
      oldLarge = false;
    } else if (a == "--keep" && i + 1 < argc) {
      keep = argv[++i];
    } else {
      std::cerr << "usage: skyplan_scan_bench [--seed N] [--no-old-large] [--keep DIR]\n";
      return 2;
    }
  }
  char self[4096] = {};
  const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) return 2;
  std::string dir = keep;
  if (!dir.empty()) mkdir(dir.c_str(), 0755);
  if (dir.empty()) {
    char tmpl[] = "/tmp/skyplan_scan_bench_XXXXXX";
    if (mkdtemp(tmpl) == nullptr) return 2;
    dir = tmpl;
  }
  struct Scan {
    const char* name;
    int nx, ny, nz;
    std::string path;
  } scans[] = {{"small 52 x 34 x 11 m", 1040, 680, 220, dir + "/scan_52x34x11.bt"},
               {"large 137 x 121 x 11 m", 2740, 2420, 220, dir + "/scan_137x121x11.bt"}};
  std::cout << "synthetic 0.05 m scans (seed " << seed << ") in " << dir << "\n";
  for (auto& s : scans) {
    const auto t0 = std::chrono::steady_clock::now();
    Scene scene(s.nx, s.ny, s.nz, seed);
    std::size_t nodes = 0;
    const std::string bytes = scene.bt(nodes);
    std::ofstream out(s.path, std::ios::binary);
    out << bytes;
    out.close();
    if (!out) {
      std::cerr << "skyplan_scan_bench: cannot write " << s.path << "\n";
      return 1;
    }
    std::cout << "  " << s.name << ": " << s.nx << " x " << s.ny << " x " << s.nz << " voxels, " << nodes
              << " nodes, " << std::setprecision(3) << double(bytes.size()) / 1e6 << " MB file, written in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  }
  struct Case {
    const char* label;
    int scan;
    double res, buffer;
  } cases[] = {{"(a) small at 0.05 m", 0, 0.0, 0.0},
               {"(a') small at 0.05 m, buffer 1 m", 0, 0.0, 1.0},
               {"(b) small at 0.2 m", 0, 0.2, 0.0},
               {"(b') small at 0.2 m, buffer 1 m", 0, 0.2, 1.0},
               {"(c) large at 0.2 m", 1, 0.2, 0.0},
               {"(c') large at 0.2 m, buffer 1 m", 1, 0.2, 1.0}};
  std::cout << "\n" << std::left << std::setw(34) << "case" << std::right << std::setw(18) << "grid" << std::setw(10)
            << "new s" << std::setw(10) << "new MB" << std::setw(10) << "old s" << std::setw(10) << "old MB"
            << std::setw(9) << "speedup" << std::setw(9) << "mem /" << "  (one run per case)\n";
  for (const Case& c : cases) {
    const Scan& s = scans[c.scan];
    const Result n = spawn(self, s.path, c.res, "new", c.buffer);
    Result o;
    const bool runOld = c.buffer == 0.0 && (c.scan == 0 || oldLarge);
    // The OcTree path's fine grid alone is a byte per 0.05 m voxel; skip it when it cannot fit.
    const double fineMb = double(s.nx) * s.ny * s.nz / 1e6;
    if (runOld && memAvailableMb() > 3.5 * fineMb) o = spawn(self, s.path, c.res, "old", 0.0);
    std::ostringstream grid;
    grid << n.nx << "x" << n.ny << "x" << n.nz;
    std::cout << std::left << std::setw(34) << c.label << std::right << std::setw(18) << grid.str() << std::fixed
              << std::setprecision(2) << std::setw(10) << n.secs << std::setw(10) << std::setprecision(0) << n.mb;
    if (o.ok) {
      std::cout << std::setprecision(2) << std::setw(10) << o.secs << std::setw(10) << std::setprecision(0) << o.mb
                << std::setprecision(1) << std::setw(8) << o.secs / n.secs << "x" << std::setw(8) << o.mb / n.mb << "x";
      if (o.nx != n.nx || o.ny != n.ny || o.nz != n.nz) std::cout << "  (grids differ in size)";
      else if (c.res == 0.0 && o.obstacle != n.obstacle) std::cout << "  (obstacle counts differ!)";
    } else {
      std::cout << std::setw(10) << "-" << std::setw(10) << "-";
    }
    std::cout << std::defaultfloat << (n.ok ? "" : "  (new path failed)") << "\n";
  }
  if (keep.empty()) {
    for (auto& s : scans) std::remove(s.path.c_str());
    rmdir(dir.c_str());
  }
  return 0;
}
