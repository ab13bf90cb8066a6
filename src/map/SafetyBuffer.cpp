#include "skyplan/map/SafetyBuffer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <string>
#include <thread>
#include <vector>

namespace skyplan {

namespace {

constexpr auto kObstacle = static_cast<std::uint8_t>(Voxel::Obstacle);
constexpr auto kBuffer = static_cast<std::uint8_t>(Voxel::Buffer);
constexpr auto kFree = static_cast<std::uint8_t>(Voxel::Free);

unsigned threadCount(unsigned requested, std::size_t work) {
  unsigned t = requested;
  if (t == 0) t = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  if (work < 2) t = 1;
  return static_cast<unsigned>(std::min<std::size_t>(t, std::max<std::size_t>(work, 1)));
}

/// Runs body(begin, end) on `threads` contiguous chunks of [0, n).
template <class F>
void parallelFor(int n, unsigned threads, F body) {
  if (threads <= 1 || n < 2) {
    body(0, n);
    return;
  }
  std::vector<std::thread> pool;
  const int chunk = (n + int(threads) - 1) / int(threads);
  for (unsigned t = 0; t < threads; ++t) {
    const int b = int(t) * chunk, e = std::min(n, b + chunk);
    if (b >= e) break;
    pool.emplace_back([=] { body(b, e); });
  }
  for (auto& th : pool) th.join();
}

/// Saturated squared distances in quarter-cell² units; values >= cap mean "beyond the buffer".
template <class S>
class Transform {
 public:
  Transform(VoxelGrid& grid, long long threshold, unsigned threads)
      : g_(grid), T_(threshold), cap_(threshold + 1), threads_(threads) {
    // Largest offset whose kernel (2|d| - 1)² is within the threshold.
    R_ = 0;
    while ((2LL * (R_ + 1) - 1) * (2LL * (R_ + 1) - 1) <= T_) ++R_;
    // The window scan costs 2R+1 operations per voxel and pass, the envelope about 10.
    useWindow_ = R_ <= 16;
  }

  void run() {
    const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
    d_.reset(new S[g_.size()]);  // every value is written by pass 1
    // Pass 1 (x): nearest obstacle in the row, two sweeps.
    parallelFor(nz, threadCount(threads_, std::size_t(nz)), [&](int k0, int k1) {
      for (int k = k0; k < k1; ++k)
        for (int j = 0; j < ny; ++j) rowPass(g_.index(0, j, k), nx);
    });
    // Pass 2 (y), slice by slice; pass 3 (z), xz-plane by xz-plane.
    if (ny > 1) {
      parallelFor(nz, threadCount(threads_, std::size_t(nz)), [&](int k0, int k1) {
        std::vector<S> scratch(std::size_t(nx) * std::size_t(ny));
        std::vector<Line> line;
        for (int k = k0; k < k1; ++k)
          axisPass(d_.get() + g_.index(0, 0, k), nx, ny, std::size_t(nx), scratch, line);
      });
    }
    if (nz > 1) {
      parallelFor(ny, threadCount(threads_, std::size_t(ny)), [&](int j0, int j1) {
        std::vector<S> scratch(std::size_t(nx) * std::size_t(nz));
        std::vector<Line> line;
        for (int j = j0; j < j1; ++j)
          axisPass(d_.get() + g_.index(0, j, 0), nx, nz, std::size_t(nx) * std::size_t(ny),
                   scratch, line);
      });
    }
    // Classify.
    std::uint8_t* cells = g_.data();
    const std::size_t n = g_.size();
    const int parts = int(std::min<std::size_t>(n, 64));
    parallelFor(parts, threadCount(threads_, n), [&](int p0, int p1) {
      const std::size_t b = n * std::size_t(p0) / std::size_t(parts);
      const std::size_t e = n * std::size_t(p1) / std::size_t(parts);
      for (std::size_t i = b; i < e; ++i) {
        if (cells[i] == kObstacle) continue;
        cells[i] = (static_cast<long long>(d_[i]) <= T_) ? kBuffer : kFree;
      }
    });
  }

 private:
  struct Line {
    double v = 0;  // value F at position p
    long long p = 0;
  };

  S sat(long long v) const { return S(v < cap_ ? v : cap_); }

  void rowPass(std::size_t base, int nx) {
    const std::uint8_t* c = g_.data() + base;
    S* d = d_.get() + base;
    // Forward: distance in cells to the last obstacle at or before i.
    long long last = -1;
    for (int i = 0; i < nx; ++i) {
      if (c[i] == kObstacle) last = i;
      if (last >= 0) {
        const long long dd = i - last;
        d[i] = sat(dd == 0 ? 0 : (2 * dd - 1) * (2 * dd - 1));
      } else {
        d[i] = S(cap_);
      }
    }
    if (last < 0) return;  // no obstacle in the row
    last = -1;
    for (int i = nx - 1; i >= 0; --i) {
      if (c[i] == kObstacle) last = i;
      if (last >= 0) {
        const long long dd = last - i;
        const S v = sat(dd == 0 ? 0 : (2 * dd - 1) * (2 * dd - 1));
        if (v < d[i]) d[i] = v;
      }
    }
  }

  /// One separable pass along an axis of length n: `base` holds n rows of nx values each, row t
  /// at base + t * stride. out(t) = min_u in(u) + kernel(t - u), kernel(0) = 0,
  /// kernel(Δ) = (2|Δ| - 1)².
  void axisPass(S* base, int nx, int n, std::size_t stride, std::vector<S>& scratch,
                std::vector<Line>& env) {
    for (int t = 0; t < n; ++t)
      std::copy(base + std::size_t(t) * stride, base + std::size_t(t) * stride + nx,
                scratch.data() + std::size_t(t) * std::size_t(nx));
    if (useWindow_) {
      for (int t = 0; t < n; ++t) {
        S* out = base + std::size_t(t) * stride;
        const int u0 = std::max(0, t - R_), u1 = std::min(n - 1, t + R_);
        for (int u = u0; u <= u1; ++u) {
          const long long dd = std::abs(t - u);
          const unsigned long long kern = dd == 0 ? 0 : (2 * dd - 1) * (2 * dd - 1);
          const S* in = scratch.data() + std::size_t(u) * std::size_t(nx);
          if (u == t) continue;  // out already holds in(t) + 0
          // Values and kernel are <= cap, so the sum fits in twice the width of S.
          using Wide = typename std::conditional<
              sizeof(S) == 1, std::uint16_t,
              typename std::conditional<sizeof(S) == 2, std::uint32_t, std::uint64_t>::type>::type;
          const Wide k = static_cast<Wide>(std::min<long long>(static_cast<long long>(kern), cap_));
          const Wide cap = static_cast<Wide>(cap_);
          for (int i = 0; i < nx; ++i) {
            Wide v = static_cast<Wide>(in[i] + k);
            v = v < cap ? v : cap;
            const S sv = static_cast<S>(v);
            out[i] = sv < out[i] ? sv : out[i];
          }
        }
      }
      return;
    }
    // Lower envelope of parabolas on the half-cell lattice: position 2u+1 holds in(u), position
    // 2u holds min(in(u-1), in(u)) (a face belongs to both cells); query positions 2t+1.
    const int m = 2 * n + 1;
    std::vector<double> z(std::size_t(m) + 1);
    env.resize(std::size_t(m));
    for (int i = 0; i < nx; ++i) {
      auto F = [&](int p) -> long long {
        auto at = [&](int u) -> long long {
          return static_cast<long long>(scratch[std::size_t(u) * std::size_t(nx) + std::size_t(i)]);
        };
        if (p & 1) return at(p / 2);
        const int u = p / 2;
        long long v = cap_;
        if (u - 1 >= 0) v = std::min(v, at(u - 1));
        if (u < n) v = std::min(v, at(u));
        return v;
      };
      int kk = -1;
      for (int p = 0; p < m; ++p) {
        const long long fp = F(p);
        if (fp >= cap_) continue;
        const double vp = double(fp) + double(p) * double(p);
        double s = 0;
        while (kk >= 0) {
          const Line& q = env[std::size_t(kk)];
          s = (vp - (q.v + double(q.p) * double(q.p))) / (2.0 * double(p - q.p));
          if (s <= z[std::size_t(kk)]) {
            --kk;
          } else {
            break;
          }
        }
        ++kk;
        env[std::size_t(kk)] = Line{double(fp), p};
        z[std::size_t(kk)] = kk == 0 ? -1e300 : s;
        z[std::size_t(kk) + 1] = 1e300;
      }
      if (kk < 0) {  // no obstacle within the cap on this line
        for (int t = 0; t < n; ++t) base[std::size_t(t) * stride + std::size_t(i)] = S(cap_);
        continue;
      }
      int e = 0;
      for (int t = 0; t < n; ++t) {
        const double q = 2.0 * t + 1.0;
        while (z[std::size_t(e) + 1] < q) ++e;
        const double dq = q - double(env[std::size_t(e)].p);
        const double v = dq * dq + env[std::size_t(e)].v;
        base[std::size_t(t) * stride + std::size_t(i)] =
            v < double(cap_) ? S(static_cast<long long>(v)) : S(cap_);
      }
    }
  }

  VoxelGrid& g_;
  long long T_, cap_;
  unsigned threads_;
  int R_ = 0;
  bool useWindow_ = true;
  std::unique_ptr<S[]> d_;
};

}  // namespace

long long safetyBufferThreshold(double width_m, double resolution) {
  const double w = 2.0 * width_m / resolution;
  return static_cast<long long>(std::floor(w * w * (1.0 + 1e-9) + 1e-9));
}

void applySafetyBuffer(VoxelGrid& grid, double width_m, unsigned threads) {
  if (!(std::isfinite(width_m) && width_m >= 0.0)) {
    throw GridError("safety buffer width must be a finite number of metres >= 0, got " +
                    std::to_string(width_m));
  }
  if (grid.empty()) return;
  if (width_m / grid.resolution() > 4096.0) {
    throw GridError("safety buffer width " + std::to_string(width_m) + " m is more than 4096 cells");
  }
  const long long T = safetyBufferThreshold(width_m, grid.resolution());
  if (T < 1) {  // no non-obstacle centre is that close: no buffer at all
    grid.clearBuffer();
    return;
  }
  if (T + 1 <= 0xFF) {
    Transform<std::uint8_t>(grid, T, threads).run();
  } else if (T + 1 <= 0xFFFF) {
    Transform<std::uint16_t>(grid, T, threads).run();
  } else {
    Transform<std::uint32_t>(grid, T, threads).run();
  }
}

}  // namespace skyplan
