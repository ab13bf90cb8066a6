#include "skyplan/io/MovingAiIO.h"

#include "map/MapFileUtil.h"

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace skyplan {

namespace {

/// Splits a line into whitespace-separated tokens.
std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

bool parseLong(const std::string& s, long long& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtoll(s.c_str(), &end, 10);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

std::string at(const std::string& path, int line) { return path + ":" + std::to_string(line) + ": "; }

/// Iterates over the lines of `text` (without '\n' or '\r'), with their 1-based numbers.
template <class F>
void forLines(const std::string& text, F f) {
  std::size_t pos = 0;
  int n = 0;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    std::string line = text.substr(pos, e - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    ++n;
    if (!f(n, line)) return;
    pos = e + 1;
  }
}

/// Splits a 2D scenario line: on tabs when it has any (the format's separator), else on blanks.
std::vector<std::string> scenFields(const std::string& line) {
  if (line.find('\t') == std::string::npos) return tokens(line);
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t e = line.find('\t', pos);
    std::string f = line.substr(pos, e == std::string::npos ? std::string::npos : e - pos);
    const auto b = f.find_first_not_of(' '), l = f.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? std::string() : f.substr(b, l - b + 1));
    if (e == std::string::npos) break;
    pos = e + 1;
  }
  while (!out.empty() && out.back().empty()) out.pop_back();  // trailing tabs
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string printable(char c) {
  if (c >= 0x20 && c < 0x7f) return std::string("'") + c + "'";
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", unsigned(static_cast<unsigned char>(c)));
  return buf;
}

}  // namespace

VoxelGrid readMovingAiMap(const std::string& path, std::size_t max_voxels) {
  return detail::guardAllocation(path, "Moving AI .3dmap map", [&] {
    const std::string text = detail::readWholeFile(path, "Moving AI .3dmap map");
    if (text.find('\0') != std::string::npos) throw MapError(path + ": not a text file (NUL byte)");
    VoxelGrid grid;
    bool header = false;
    forLines(text, [&](int n, const std::string& line) {
      const auto t = tokens(line);
      if (t.empty()) return true;
      if (!header) {
        long long X = 0, Y = 0, Z = 0;
        if (t.size() != 4 || t[0] != "voxel" || !parseLong(t[1], X) || !parseLong(t[2], Y) ||
            !parseLong(t[3], Z)) {
          throw MapError(at(path, n) + "bad .3dmap header '" + line + "': expected 'voxel X Y Z'");
        }
        if (X < 1 || Y < 1 || Z < 1 || X > 1000000 || Y > 1000000 || Z > 1000000) {
          throw MapError(at(path, n) + "bad .3dmap size " + std::to_string(X) + " x " +
                         std::to_string(Y) + " x " + std::to_string(Z) +
                         ": each side must be 1 to 10^6 voxels");
        }
        if (double(X) * double(Y) * double(Z) > double(max_voxels)) {
          throw MapError(at(path, n) + ".3dmap size " + std::to_string(X) + " x " +
                         std::to_string(Y) + " x " + std::to_string(Z) + " exceeds the limit of " +
                         std::to_string(max_voxels) + " voxels");
        }
        grid = VoxelGrid(int(X), int(Y), int(Z), 1.0);
        header = true;
        return true;
      }
      long long x = 0, y = 0, z = 0;
      if (t.size() != 3 || !parseLong(t[0], x) || !parseLong(t[1], y) || !parseLong(t[2], z)) {
        throw MapError(at(path, n) + "bad voxel line '" + line + "': expected 'x y z' integers");
      }
      if (x < 0 || y < 0 || z < 0 || x >= grid.nx() || y >= grid.ny() || z >= grid.nz()) {
        throw MapError(at(path, n) + "voxel (" + std::to_string(x) + ", " + std::to_string(y) +
                       ", " + std::to_string(z) + ") lies outside the map's size " +
                       std::to_string(grid.nx()) + " x " + std::to_string(grid.ny()) + " x " +
                       std::to_string(grid.nz()));
      }
      grid.set(int(x), int(y), int(z), Voxel::Obstacle);
      return true;
    });
    if (!header) throw MapError(path + ": .3dmap has no 'voxel X Y Z' header (blank file)");
    return grid;
  });
}

VoxelGrid readMovingAi2DMap(const std::string& path, std::size_t max_voxels) {
  return detail::guardAllocation(path, "Moving AI .map map", [&] {
    const std::string text = detail::readWholeFile(path, "Moving AI .map map");
    if (text.find('\0') != std::string::npos) throw MapError(path + ": not a text file (NUL byte)");
    VoxelGrid grid;
    // Header: `type octile`, then `height H` and `width W` (either order), then `map`.
    bool type = false, map = false;
    long long H = -1, W = -1;
    int row = 0, last_line = 0;
    forLines(text, [&](int n, const std::string& line) {
      last_line = n;
      if (!map) {
        const auto t = tokens(line);
        if (t.empty()) return true;
        const std::string key = lower(t[0]);
        if (!type) {
          if (key != "type" || t.size() != 2)
            throw MapError(at(path, n) + "bad .map header '" + line + "': expected 'type octile'");
          if (lower(t[1]) != "octile")
            throw MapError(at(path, n) + "unsupported map type '" + t[1] + "': expected 'type octile'");
          type = true;
          return true;
        }
        if (key == "height" || key == "width") {
          long long v = 0;
          if (t.size() != 2 || !parseLong(t[1], v))
            throw MapError(at(path, n) + "bad .map header line '" + line + "': expected '" + key + " N'");
          if (v < 1 || v > 1000000)
            throw MapError(at(path, n) + "bad .map " + key + " " + std::to_string(v) +
                           ": must be 1 to 10^6 cells");
          long long& dst = key == "height" ? H : W;
          if (dst >= 0) throw MapError(at(path, n) + "the .map header gives its " + key + " twice");
          dst = v;
          return true;
        }
        if (key == "map" && t.size() == 1) {
          if (H < 0 || W < 0)
            throw MapError(at(path, n) + "the .map header lacks its " +
                           std::string(H < 0 ? "height" : "width") + " line before 'map'");
          if (double(W) * double(H) > double(max_voxels)) {
            throw MapError(at(path, n) + ".map size " + std::to_string(W) + " x " +
                           std::to_string(H) + " exceeds the limit of " + std::to_string(max_voxels) +
                           " cells");
          }
          // H rows of W characters cannot fit in a shorter file: refused before the allocation.
          if (double(W) * double(H) > double(text.size())) {
            throw MapError(at(path, n) + "the header says " + std::to_string(W) + " x " +
                           std::to_string(H) + " cells, more than the file's " +
                           std::to_string(text.size()) + " bytes can hold");
          }
          grid = VoxelGrid(int(W), int(H), 1, 1.0);
          map = true;
          return true;
        }
        throw MapError(at(path, n) + "bad .map header line '" + line +
                       "': expected 'height H', 'width W' or 'map'");
      }
      if (row == H) {  // after the last row only blank lines may follow
        if (line.find_first_not_of(" \t") == std::string::npos) return true;
        throw MapError(at(path, n) + "extra line after the map's " + std::to_string(H) +
                       " rows (the header says height " + std::to_string(H) + ")");
      }
      if ((long long)line.size() != W) {
        throw MapError(at(path, n) + "map row " + std::to_string(row) + " has " +
                       std::to_string(line.size()) + " characters, the header says width " +
                       std::to_string(W));
      }
      for (int x = 0; x < int(W); ++x) {
        switch (line[std::size_t(x)]) {
          case '.': case 'G': case 'S':
            break;
          case '@': case 'O': case 'T': case 'W':
            grid.set(x, row, 0, Voxel::Obstacle);
            break;
          default:
            throw MapError(at(path, n) + "column " + std::to_string(x + 1) + ": bad map character " +
                           printable(line[std::size_t(x)]) +
                           " (expected . G S passable, @ O T W blocked)");
        }
      }
      ++row;
      return true;
    });
    if (!type) throw MapError(path + ": .map has no 'type octile' header (blank file)");
    if (!map) throw MapError(path + ": .map header ends before its 'map' line");
    if (row < H) {
      throw MapError(at(path, last_line) + "the file ends after " + std::to_string(row) +
                     " map rows, the header says height " + std::to_string(H));
    }
    return grid;
  });
}

MovingAiScenario readMovingAi2DScenario(const std::string& path) {
  return detail::guardAllocation(path, "Moving AI .map.scen scenario", [&] {
    const std::string text = detail::readWholeFile(path, "Moving AI .map.scen scenario");
    if (text.find('\0') != std::string::npos) throw MapError(path + ": not a text file (NUL byte)");
    MovingAiScenario sc;
    bool version = false;
    const auto slash = path.find_last_of('/');
    const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    forLines(text, [&](int n, const std::string& line) {
      if (line.find_first_not_of(" \t") == std::string::npos) return true;
      if (!version) {
        const auto t = tokens(line);
        if (t.size() != 2 || t[0] != "version" || (t[1] != "1" && t[1] != "1.0"))
          throw MapError(at(path, n) + "bad .map.scen header '" + line + "': expected 'version 1'");
        version = true;
        return true;
      }
      const auto f = scenFields(line);
      long long c[7];  // bucket, width, height, sx, sy, gx, gy
      bool ok = f.size() == 9 && !f[1].empty();
      for (int a = 0; ok && a < 7; ++a) {
        const std::string& s = f[std::size_t(a == 0 ? 0 : a + 1)];
        ok = parseLong(s, c[a]) && c[a] >= 0 && c[a] < (1LL << 30);
      }
      MovingAiProblem p;
      if (ok) {
        char* end = nullptr;
        p.optimal_cost = std::strtod(f[8].c_str(), &end);
        ok = end == f[8].c_str() + f[8].size() && std::isfinite(p.optimal_cost) && p.optimal_cost >= 0;
      }
      if (!ok) {
        throw MapError(at(path, n) + "bad problem line '" + line +
                       "': expected 'bucket map width height start_x start_y goal_x goal_y "
                       "optimal_length' (9 tab-separated columns: non-negative integers but the "
                       "map name, a number last)");
      }
      if (sc.problems.empty()) {
        sc.map_name = f[1];
        sc.map_path = sc.map_name.front() == '/' ? sc.map_name : folder + sc.map_name;
      } else if (f[1] != sc.map_name) {
        throw MapError(at(path, n) + "the line names map '" + f[1] + "', the file's first problem '" +
                       sc.map_name + "' (one scenario file is for one map)");
      }
      p.bucket = int(c[0]);
      p.map_width = int(c[1]);
      p.map_height = int(c[2]);
      p.start = {int(c[3]), int(c[4]), 0};
      p.goal = {int(c[5]), int(c[6]), 0};
      p.line = n;
      sc.problems.push_back(p);
      return true;
    });
    if (!version) throw MapError(path + ": .map.scen has no 'version 1' line (blank file)");
    return sc;
  });
}

void checkMovingAi2DScenario(const MovingAiScenario& scenario, const VoxelGrid& map,
                             const std::string& scenario_path) {
  for (const MovingAiProblem& p : scenario.problems) {
    if (p.map_width != map.nx() || p.map_height != map.ny() || map.nz() != 1) {
      throw MapError(at(scenario_path, p.line) + "the problem is for a " +
                     std::to_string(p.map_width) + " x " + std::to_string(p.map_height) +
                     " map, the map is " + std::to_string(map.nx()) + " x " +
                     std::to_string(map.ny()) + (map.nz() == 1 ? "" : " x " + std::to_string(map.nz())));
    }
    for (int e = 0; e < 2; ++e) {
      const CellIndex& c = e == 0 ? p.start : p.goal;
      if (!map.inBounds(c)) {
        throw MapError(at(scenario_path, p.line) + (e == 0 ? "start" : "goal") + " (" +
                       std::to_string(c.i) + ", " + std::to_string(c.j) + ") lies outside the " +
                       std::to_string(map.nx()) + " x " + std::to_string(map.ny()) + " map");
      }
    }
  }
}

bool isMovingAi2DMap(const std::string& path) {
  // Sniff the first word of a regular file only, and only its first bytes: a FIFO or a device
  // (/dev/zero) must not be read here; the reader that follows refuses it with its message.
  std::istringstream words(detail::regularFileHead(path));
  std::string word;
  if (words >> word) {
    if (lower(word) == "type") return true;
    if (word == "voxel") return false;
  }
  const std::string low = lower(path);
  return endsWith(low, ".map") && !endsWith(low, ".3dmap");
}

MovingAiScenario readMovingAiScenario(const std::string& path) {
  return detail::guardAllocation(path, "Moving AI .3dscen scenario", [&] {
    const std::string text = detail::readWholeFile(path, "Moving AI .3dscen scenario", false, detail::kMaxTextFileBytes);
    if (text.find('\0') != std::string::npos) throw MapError(path + ": not a text file (NUL byte)");
    MovingAiScenario sc;
    int stage = 0;  // 0: version line, 1: map line, 2: problems
    forLines(text, [&](int n, const std::string& line) {
      const auto t = tokens(line);
      if (t.empty()) return true;
      if (stage == 0) {
        if (t.size() != 2 || t[0] != "version")
          throw MapError(at(path, n) + "bad .3dscen header '" + line + "': expected 'version 1'");
        stage = 1;
        return true;
      }
      if (stage == 1) {
        sc.map_name = t[0];
        const auto slash = path.find_last_of('/');
        const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
        sc.map_path = (sc.map_name.front() == '/') ? sc.map_name : folder + sc.map_name;
        stage = 2;
        return true;
      }
      long long c[6];
      bool ok = t.size() == 8;
      for (int a = 0; ok && a < 6; ++a) ok = parseLong(t[std::size_t(a)], c[a]) && c[a] >= 0 && c[a] < (1LL << 30);
      MovingAiProblem p;
      if (ok) {
        char* end = nullptr;
        p.optimal_cost = std::strtod(t[6].c_str(), &end);
        ok = end == t[6].c_str() + t[6].size() && std::isfinite(p.optimal_cost) && p.optimal_cost >= 0;
        p.ratio = std::strtod(t[7].c_str(), &end);
        ok = ok && end == t[7].c_str() + t[7].size() && std::isfinite(p.ratio);
      }
      if (!ok) {
        throw MapError(at(path, n) + "bad problem line '" + line +
                       "': expected 'sx sy sz gx gy gz optimal_cost ratio' (non-negative integers, "
                       "then two numbers)");
      }
      p.start = {int(c[0]), int(c[1]), int(c[2])};
      p.goal = {int(c[3]), int(c[4]), int(c[5])};
      p.line = n;
      sc.problems.push_back(p);
      return true;
    });
    if (stage < 2) throw MapError(path + ": .3dscen lacks its 'version' and map-name lines");
    return sc;
  });
}

namespace {

/// The fine voxels [lo, hi] that coarse cell c of side p / q overlaps with positive length:
/// voxel v spans [v, v + 1), the cell [c p / q, (c + 1) p / q). `hi` may reach past the map.
void overlap(long long c, long long p, long long q, long long& lo, long long& hi) {
  lo = (c * p) / q;                      // floor: both non-negative
  hi = ((c + 1) * p + q - 1) / q - 1;    // ceil((c + 1) p / q) - 1
}

}  // namespace

bool resolutionFraction(double resolution, long long& p, long long& q) {
  if (!(resolution > 0.0) || !std::isfinite(resolution) || resolution > 1e9) return false;
  for (long long d = 1; d <= 1000; ++d) {
    const double x = resolution * double(d);
    const double r = std::round(x);
    if (r >= 1.0 && std::abs(x - r) <= 1e-9 * x) {
      p = static_cast<long long>(r);
      q = d;
      return true;
    }
  }
  return false;
}

VoxelGrid resampleMovingAiGrid(const VoxelGrid& grid, double resolution, bool keep_layers,
                               std::size_t max_voxels, const std::string& what, bool* partial) {
  if (grid.resolution() != 1.0 || grid.origin() != Eigen::Vector3d::Zero())
    throw std::invalid_argument("resampleMovingAiGrid: the grid must have resolution 1, origin 0");
  if (!(resolution > 0.0) || !std::isfinite(resolution) || resolution > 1e4)
    throw MapError(what + ": resolution " + std::to_string(resolution) + " m is not in (0, 10^4]");
  long long p = 0, q = 0;
  if (!resolutionFraction(resolution, p, q)) {
    std::ostringstream os;
    os << what << ": resolution " << resolution
       << " m is not a fraction p/q with q <= 1000 (give e.g. 0.25, 1.5 or 2)";
    throw MapError(os.str());
  }
  const long long n[3] = {grid.nx(), grid.ny(), grid.nz()};
  long long m[3];
  for (int a = 0; a < 3; ++a) m[a] = (keep_layers && a == 2) ? n[a] : (n[a] * q + p - 1) / p;
  if (double(m[0]) * double(m[1]) * double(m[2]) > double(max_voxels) || m[0] > (1LL << 30) ||
      m[1] > (1LL << 30) || m[2] > (1LL << 30)) {
    std::ostringstream os;
    os << what << ": at resolution " << resolution << " m the map would have " << m[0] << " x "
       << m[1] << " x " << m[2] << " cells, more than the limit of " << max_voxels;
    throw MapError(os.str());
  }
  VoxelGrid out(static_cast<int>(m[0]), static_cast<int>(m[1]), static_cast<int>(m[2]),
                double(p) / double(q));
  bool any_partial = false;
  // Per axis, the fine range of every coarse index (clipped to the map), and whether the cell
  // reaches beyond the map.
  std::vector<long long> lo[3], hi[3];
  std::vector<char> beyond[3];
  for (int a = 0; a < 3; ++a) {
    lo[a].resize(std::size_t(m[a]));
    hi[a].resize(std::size_t(m[a]));
    beyond[a].assign(std::size_t(m[a]), 0);
    for (long long c = 0; c < m[a]; ++c) {
      long long l = c, h = c;
      if (!(keep_layers && a == 2)) overlap(c, p, q, l, h);
      if (h >= n[a]) {
        beyond[a][std::size_t(c)] = 1;
        any_partial = true;
        h = n[a] - 1;
      }
      lo[a][std::size_t(c)] = l;
      hi[a][std::size_t(c)] = h;
    }
  }
  // Each coarse cell scans the fine voxels it overlaps until it meets an obstacle.
  for (long long k = 0; k < m[2]; ++k)
    for (long long j = 0; j < m[1]; ++j)
      for (long long i = 0; i < m[0]; ++i) {
        bool blocked = beyond[0][std::size_t(i)] || beyond[1][std::size_t(j)] ||
                       beyond[2][std::size_t(k)];
        for (long long z = lo[2][std::size_t(k)]; !blocked && z <= hi[2][std::size_t(k)]; ++z)
          for (long long y = lo[1][std::size_t(j)]; !blocked && y <= hi[1][std::size_t(j)]; ++y)
            for (long long x = lo[0][std::size_t(i)]; x <= hi[0][std::size_t(i)]; ++x)
              if (grid.at(int(x), int(y), int(z)) == Voxel::Obstacle) {
                blocked = true;
                break;
              }
        if (blocked) out.set(int(i), int(j), int(k), Voxel::Obstacle);
      }
  if (partial) *partial = any_partial;
  return out;
}

}  // namespace skyplan
