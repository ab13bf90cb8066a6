#include "skyplan/map/MovingAiIO.h"

#include "map/MapFileUtil.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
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

}  // namespace

VoxelGrid readMovingAiMap(const std::string& path, std::size_t max_voxels) {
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
}

MovingAiScenario readMovingAiScenario(const std::string& path) {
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
}

}  // namespace skyplan
