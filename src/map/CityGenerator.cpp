#include "skyplan/map/CityGenerator.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace skyplan {

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/// Metres to whole cells: the nearest count, robust to 2.9999999 style rounding.
int cellsCeil(double metres, double r) { return static_cast<int>(std::ceil(metres / r - 1e-9)); }
int cellsFloor(double metres, double r) { return static_cast<int>(std::floor(metres / r + 1e-9)); }

}  // namespace

CityRng::CityRng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

std::uint64_t CityRng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

std::int64_t CityRng::uniformInt(std::int64_t lo, std::int64_t hi) {
  if (hi <= lo) return lo;
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;  // >= 2
  // Largest multiple of span that fits: reject above it so every value is equally likely.
  const std::uint64_t limit = span == 0 ? 0 : (~std::uint64_t(0) / span) * span;
  std::uint64_t v = next();
  while (limit != 0 && v >= limit) v = next();
  return lo + static_cast<std::int64_t>(span == 0 ? v : v % span);
}

GeneratedCity generateCity(const MapConfig& c, const std::vector<Eigen::Vector3d>& keep_free,
                           double keep_free_margin) {
  GeneratedCity city;
  city.grid = VoxelGrid(c.nx, c.ny, c.nz, c.resolution);
  const double r = c.resolution;
  const int nx = c.nx, ny = c.ny, nz = c.nz;
  const int fmin = std::max(1, cellsCeil(c.footprint_min, r));
  const int fmax = std::max(fmin, cellsFloor(c.footprint_max, r));
  const int hmin = std::max(1, cellsCeil(c.height_min, r));
  const int hmax = std::max(hmin, cellsFloor(c.height_max, r));
  const int sp = std::max(0, cellsCeil(c.spacing, r));
  const std::int64_t N = std::int64_t(nx) * std::int64_t(ny);
  const std::int64_t target = std::llround(c.density * double(N));
  const std::int64_t tol = static_cast<std::int64_t>(std::floor(0.005 * double(N) + 1e-9));
  const std::string what = "generate " + std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                           std::to_string(nz) + " seed " + std::to_string(c.seed);
  if (target == 0) return city;
  if (fmin > nx || fmin > ny) {
    throw MapError(what + ": the smallest building footprint (" + std::to_string(fmin) +
                   " cells) does not fit in the map");
  }

  std::vector<std::uint8_t> mask(static_cast<std::size_t>(N), 0);  // building footprint cells
  CityRng rng(c.seed);
  std::int64_t covered = 0;
  const std::int64_t minArea = std::int64_t(fmin) * fmin;
  const std::int64_t maxAttempts =
      20000 + 200 * (target / std::max<std::int64_t>(1, minArea));

  auto farFromKeepFree = [&](int x, int y, int w, int d) {
    const double x0 = x * r, x1 = (x + w) * r, y0 = y * r, y1 = (y + d) * r;
    for (const auto& p : keep_free) {
      if (!p.allFinite()) continue;
      const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
      const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
      if (dx * dx + dy * dy <= keep_free_margin * keep_free_margin) return false;
    }
    return true;
  };
  auto clearOfBuildings = [&](int x, int y, int w, int d) {
    const int xa = std::max(0, x - sp), xb = std::min(nx, x + w + sp);
    const int ya = std::max(0, y - sp), yb = std::min(ny, y + d + sp);
    for (int j = ya; j < yb; ++j) {
      const std::uint8_t* row = mask.data() + std::size_t(j) * std::size_t(nx);
      for (int i = xa; i < xb; ++i)
        if (row[i]) return false;
    }
    return true;
  };

  for (std::int64_t attempt = 0; attempt < maxAttempts && covered < target; ++attempt) {
    // Overshoot at most a quarter of the tolerance; the last buildings shrink to fit.
    const std::int64_t allow = target + tol / 4 - covered;
    if (allow < minArea) break;
    int w = static_cast<int>(rng.uniformInt(fmin, std::min(fmax, nx)));
    int d = static_cast<int>(rng.uniformInt(fmin, std::min(fmax, ny)));
    const int h = static_cast<int>(rng.uniformInt(hmin, hmax));
    const int x = static_cast<int>(rng.uniformInt(0, nx - w));
    const int y = static_cast<int>(rng.uniformInt(0, ny - d));
    if (std::int64_t(w) * d > allow) {
      d = static_cast<int>(std::min<std::int64_t>(d, allow / w));
      if (d < fmin) {
        d = fmin;
        w = static_cast<int>(std::min<std::int64_t>(w, allow / fmin));
        if (w < fmin) continue;
      }
    }
    if (!clearOfBuildings(x, y, w, d) || !farFromKeepFree(x, y, w, d)) continue;
    for (int j = y; j < y + d; ++j)
      std::fill_n(mask.data() + std::size_t(j) * std::size_t(nx) + std::size_t(x), w, 1);
    covered += std::int64_t(w) * d;
    const int top = std::min(h, nz);
    city.grid.fillBox({x, y, 0}, {x + w - 1, y + d - 1, top - 1}, Voxel::Obstacle);
    Building b;
    b.x0 = x * r;
    b.x1 = (x + w) * r;
    b.y0 = y * r;
    b.y1 = (y + d) * r;
    b.base = 0.0;
    b.top = top * r;
    city.buildings.push_back(b);
  }
  city.density = double(covered) / double(N);
  if (std::abs(covered - target) > tol || std::abs(city.density - c.density) > 0.005 + 1e-12) {
    throw MapError(what + ": could not reach footprint density " + std::to_string(c.density) +
                   " within 0.5 percentage points (reached " + std::to_string(city.density) +
                   " with " + std::to_string(city.buildings.size()) +
                   " buildings); lower the density or the spacing, or enlarge the map");
  }
  return city;
}

}  // namespace skyplan
