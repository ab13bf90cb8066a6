#include "skyplan/io/OctoMapIO.h"

#include "map/MapFileUtil.h"
#include "skyplan/config/AtomicFile.h"
#include "skyplan/map/SafetyBuffer.h"

#include <octomap/OcTree.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <array>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>

namespace skyplan {

namespace {

constexpr int kTreeDepth = 16;
constexpr long long kKeyCentre = 1LL << 15;  // key of the voxel whose lower corner is 0
constexpr long long kKeyMax = (1LL << 16) - 1;

/// The lowest key of the grid along each axis in the requested frame.
bool gridKeyOrigin(const VoxelGrid& g, bool local, std::array<long long, 3>& k0) {
  const int n[3] = {g.nx(), g.ny(), g.nz()};
  for (int a = 0; a < 3; ++a) {
    long long o = 0;
    if (!local) {
      const double q = g.origin()[a] / g.resolution();
      const double rq = std::round(q);
      if (!(std::abs(q - rq) <= 1e-6 * std::max(1.0, std::abs(q)))) return false;
      if (std::abs(rq) > 1e9) return false;
      o = static_cast<long long>(rq);
    }
    k0[std::size_t(a)] = kKeyCentre + o;
    if (k0[std::size_t(a)] < 0 || k0[std::size_t(a)] + n[a] - 1 > kKeyMax) return false;
  }
  return true;
}

/// Obstacle pyramid over key-space blocks: state 0 all free, 1 all obstacle, 2 mixed or partly
/// outside the grid.
class KeyPyramid {
 public:
  KeyPyramid(const VoxelGrid& g, const std::array<long long, 3>& k0) : g_(g), k0_(k0) {
    const long long n[3] = {g.nx(), g.ny(), g.nz()};
    lo_.resize(kTreeDepth + 1);
    dim_.resize(kTreeDepth + 1);
    state_.resize(kTreeDepth + 1);
    for (int l = 0; l <= kTreeDepth; ++l)
      for (int a = 0; a < 3; ++a) {
        lo_[l][a] = k0[a] >> l;
        dim_[l][a] = ((k0[a] + n[a] - 1) >> l) - lo_[l][a] + 1;
      }
    for (int l = 1; l <= kTreeDepth; ++l) {
      auto& st = state_[std::size_t(l)];
      st.assign(std::size_t(dim_[l][0] * dim_[l][1] * dim_[l][2]), 2);
      for (long long z = 0; z < dim_[l][2]; ++z)
        for (long long y = 0; y < dim_[l][1]; ++y)
          for (long long x = 0; x < dim_[l][0]; ++x) {
            const std::array<long long, 3> b = {lo_[l][0] + x, lo_[l][1] + y, lo_[l][2] + z};
            if (!fullyInside(l, b)) continue;
            int s = -1;
            for (int c = 0; c < 8 && s != 2; ++c) {
              const int cs = state(l - 1, child(b, c));
              s = (s < 0 || s == cs) ? cs : 2;
            }
            st[std::size_t((z * dim_[l][1] + y) * dim_[l][0] + x)] = std::uint8_t(s);
          }
    }
  }

  static std::array<long long, 3> child(const std::array<long long, 3>& b, int c) {
    return {2 * b[0] + (c & 1), 2 * b[1] + ((c >> 1) & 1), 2 * b[2] + ((c >> 2) & 1)};
  }
  bool inRange(int l, const std::array<long long, 3>& b) const {
    for (int a = 0; a < 3; ++a)
      if (b[a] < lo_[l][a] || b[a] >= lo_[l][a] + dim_[l][a]) return false;
    return true;
  }
  bool fullyInside(int l, const std::array<long long, 3>& b) const {
    const long long n[3] = {g_.nx(), g_.ny(), g_.nz()};
    for (int a = 0; a < 3; ++a)
      if ((b[a] << l) < k0_[a] || ((b[a] + 1) << l) - 1 > k0_[a] + n[a] - 1) return false;
    return true;
  }
  /// State of an in-range block.
  int state(int l, const std::array<long long, 3>& b) const {
    if (l == 0) {
      return g_.at(int(b[0] - k0_[0]), int(b[1] - k0_[1]), int(b[2] - k0_[2])) == Voxel::Obstacle ? 1 : 0;
    }
    const long long x = b[0] - lo_[l][0], y = b[1] - lo_[l][1], z = b[2] - lo_[l][2];
    return state_[std::size_t(l)][std::size_t((z * dim_[l][1] + y) * dim_[l][0] + x)];
  }

  /// Emits OctoMap's binary node encoding (OccupancyOcTreeBase::writeBinaryNode) for the node
  /// of level l (its children are at level l - 1); counts nodes.
  void emit(int l, const std::array<long long, 3>& b, std::string& out, std::size_t& nodes) const {
    unsigned bits[2] = {0, 0};
    bool recurse[8] = {};
    for (int c = 0; c < 8; ++c) {
      const auto cb = child(b, c);
      if (!inRange(l - 1, cb)) continue;  // 00: unknown
      const int s = state(l - 1, cb);
      const int i = c & 3;
      unsigned& byte = bits[c >> 2];
      ++nodes;
      if (s == 0) {
        byte |= 1u << (2 * i);  // 10: free leaf
      } else if (s == 1) {
        byte |= 1u << (2 * i + 1);  // 01: occupied leaf
      } else {
        byte |= (1u << (2 * i)) | (1u << (2 * i + 1));  // 11: inner node
        recurse[c] = true;
      }
    }
    out.push_back(static_cast<char>(bits[0]));
    out.push_back(static_cast<char>(bits[1]));
    for (int c = 0; c < 8; ++c)
      if (recurse[c]) emit(l - 1, child(b, c), out, nodes);
  }

 private:
  const VoxelGrid& g_;
  std::array<long long, 3> k0_;
  std::vector<std::array<long long, 3>> lo_, dim_;
  std::vector<std::vector<std::uint8_t>> state_;
};

// ---- reading ----

struct Header {
  bool binary = true;
  std::string id;
  long long size = -1;
  double res = 0;
  std::size_t data = 0;  // offset of the first data byte
};

Header parseHeader(const std::string& path, const std::string& bytes) {
  Header h;
  std::size_t pos = 0;
  int line = 0;
  auto next = [&](std::string& s) {
    if (pos >= bytes.size()) return false;
    std::size_t e = bytes.find('\n', pos);
    if (e == std::string::npos) e = bytes.size();
    s = bytes.substr(pos, e - pos);
    if (!s.empty() && s.back() == '\r') s.pop_back();
    pos = e + 1;
    ++line;
    return true;
  };
  std::string s;
  next(s);
  if (s.rfind("# Octomap OcTree binary file", 0) == 0) {
    h.binary = true;
  } else if (s.rfind("# Octomap OcTree file", 0) == 0) {
    h.binary = false;
  } else {
    throw MapError(path + ": not an OctoMap file (the first line must be '# Octomap OcTree binary "
                          "file' or '# Octomap OcTree file')");
  }
  bool data = false;
  while (line < 1000 && next(s)) {
    std::istringstream in(s);
    std::string tok;
    if (!(in >> tok) || tok[0] == '#') continue;
    if (tok == "data") {
      data = true;
      break;
    }
    std::string rest;
    in >> rest;
    if (tok == "id") {
      h.id = rest;
    } else if (tok == "size") {
      char* end = nullptr;
      h.size = std::strtoll(rest.c_str(), &end, 10);
      if (rest.empty() || *end != '\0' || h.size < 0)
        throw MapError(path + ":" + std::to_string(line) + ": bad OctoMap header line '" + s + "'");
    } else if (tok == "res") {
      char* end = nullptr;
      h.res = std::strtod(rest.c_str(), &end);
      if (rest.empty() || *end != '\0' || !std::isfinite(h.res) || !(h.res >= 1e-6) || h.res > 1e5)
        throw MapError(path + ":" + std::to_string(line) + ": bad OctoMap resolution '" + s + "'");
    }
  }
  if (!data) throw MapError(path + ": OctoMap header has no 'data' line (truncated or corrupt file)");
  if (h.id.empty()) throw MapError(path + ": OctoMap header has no 'id' line (legacy files are not supported)");
  if (h.size < 0 || h.res <= 0) throw MapError(path + ": OctoMap header lacks 'size' or 'res'");
  h.data = pos;
  return h;
}

/// Walks the full .ot encoding once (`payload` value bytes per node, then a child mask) without
/// building anything, checking bounds, depth and values. Calls v.leaf(k, s, occupied) for every
/// leaf and v.unknown(k, s) for every absent child, where k is the box's lowest key and s its
/// side in keys: the leaves and the unknown boxes partition the root's key cube. As OctoMap's
/// reader, a node without children is a leaf, occupied when its log-odds value is >= 0 (the
/// default threshold of isNodeOccupied).
template <class V>
class Walker {
 public:
  Walker(const std::string& bytes, std::size_t pos, std::size_t payload, V& v)
      : b_(bytes), pos_(pos), payload_(payload), v_(v) {}
  /// Returns an empty string when the stream is valid, else what is wrong.
  std::string run() {
    const std::array<long long, 3> k{0, 0, 0};
    return plainNode(0, k);
  }
  std::size_t nodes = 1;  // the root

 private:
  static std::array<long long, 3> childKey(const std::array<long long, 3>& k, int c, long long half) {
    return {k[0] + ((c & 1) ? half : 0), k[1] + ((c & 2) ? half : 0), k[2] + ((c & 4) ? half : 0)};
  }
  std::string plainNode(int depth, const std::array<long long, 3>& k) {
    if (pos_ + payload_ + 1 > b_.size()) return "truncated data";
    float value = 0;
    std::memcpy(&value, b_.data() + pos_, sizeof value);
    if (!std::isfinite(value)) return "a non-finite node value (corrupt data)";
    pos_ += payload_;
    const auto children = static_cast<unsigned char>(b_[pos_++]);
    const long long side = 1LL << (kTreeDepth - depth);
    if (children == 0) {
      v_.leaf(k, side, value >= 0.0f);
      return {};
    }
    const long long half = side / 2;
    for (int c = 0; c < 8; ++c) {
      const auto ck = childKey(k, c, half);
      if (!(children & (1u << c))) {
        v_.unknown(ck, half);
        continue;
      }
      if (depth + 1 > kTreeDepth) return "a node deeper than 16 levels (corrupt data)";
      ++nodes;
      std::string e = plainNode(depth + 1, ck);
      if (!e.empty()) return e;
    }
    return {};
  }

  const std::string& b_;
  std::size_t pos_, payload_;
  V& v_;
};

/// Pass 1: the key bounding box of the known leaves.
struct BoundsVisitor {
  std::array<long long, 3> lo{kKeyMax + 1, kKeyMax + 1, kKeyMax + 1}, hi{-1, -1, -1};  // [lo, hi)
  std::size_t leaves = 0;
  void leaf(const std::array<long long, 3>& k, long long s, bool) {
    ++leaves;
    for (int a = 0; a < 3; ++a) {
      lo[std::size_t(a)] = std::min(lo[std::size_t(a)], k[std::size_t(a)]);
      hi[std::size_t(a)] = std::max(hi[std::size_t(a)], k[std::size_t(a)] + s);
    }
  }
  void unknown(const std::array<long long, 3>&, long long) {}
  bool contains(const std::array<long long, 3>& k, long long s) const {
    for (int a = 0; a < 3; ++a)
      if (k[std::size_t(a)] < lo[std::size_t(a)] || k[std::size_t(a)] + s > hi[std::size_t(a)]) return false;
    return true;
  }
};

long long floorDiv(long long a, long long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
long long ceilDiv(long long a, long long b) { return -floorDiv(-a, b); }

/// Pass 2: marks every cell that a box overlaps with positive volume. Cell c along an axis spans
/// [c P, (c + 1) P) and a key box [a, a + s) spans [(a - o) m, (a + s - o) m), both in units of
/// 1/m key: the open intervals meet exactly for c = floor((a - o) m / P) .. ceil((a + s - o) m / P) - 1.
/// Both bounds are tabulated per axis for every key 0 .. 2^16, so a box costs six look-ups and no
/// division.
struct RasterVisitor {
  bool unknown_is_obstacle;
  long long n[3];
  std::uint8_t* cells;
  std::vector<std::int32_t> first[3], last[3];  // first[a][k] = floor(..), last[a][k] = ceil(..) - 1
  RasterVisitor(VoxelGrid& grid, const std::array<long long, 3>& o, long long m, long long P, bool uo)
      : unknown_is_obstacle(uo), n{grid.nx(), grid.ny(), grid.nz()}, cells(grid.data()) {
    for (std::size_t a = 0; a < 3; ++a) {
      first[a].resize(std::size_t(kKeyMax + 2));
      last[a].resize(std::size_t(kKeyMax + 2));
      for (long long k = 0; k <= kKeyMax + 1; ++k) {
        const long long A = (k - o[a]) * m;
        first[a][std::size_t(k)] = std::int32_t(floorDiv(A, P));
        last[a][std::size_t(k)] = std::int32_t(ceilDiv(A, P) - 1);
      }
    }
  }
  void mark(const std::array<long long, 3>& k, long long s) {
    long long lo[3], hi[3];
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::max<long long>(first[a][std::size_t(k[a])], 0);
      hi[a] = std::min<long long>(last[a][std::size_t(k[a] + s)], n[a] - 1);
      if (lo[a] > hi[a]) return;
    }
    const auto ob = static_cast<std::uint8_t>(Voxel::Obstacle);
    for (long long z = lo[2]; z <= hi[2]; ++z)
      for (long long y = lo[1]; y <= hi[1]; ++y) {
        std::uint8_t* row = cells + std::size_t((z * n[1] + y) * n[0]);
        if (lo[0] == hi[0]) {
          row[lo[0]] = ob;
        } else {
          std::memset(row + lo[0], ob, std::size_t(hi[0] - lo[0] + 1));
        }
      }
  }
  /// The grid cell holding all of box [k, k + s) when there is one, else null (a box reaching
  /// outside the grid has no such cell: its unknown part outside must not mark a cell).
  std::uint8_t* singleCell(const std::array<long long, 3>& k, long long s) const {
    std::int32_t c[3];
    for (std::size_t a = 0; a < 3; ++a) {
      c[a] = first[a][std::size_t(k[a])];
      if (c[a] != last[a][std::size_t(k[a] + s)] || c[a] < 0 || c[a] >= n[a]) return nullptr;
    }
    return cells + std::size_t((c[2] * n[1] + c[1]) * n[0] + c[0]);
  }
  void leaf(const std::array<long long, 3>& k, long long s, bool occ) {
    if (occ) mark(k, s);
  }
  void unknown(const std::array<long long, 3>& k, long long s) {
    if (unknown_is_obstacle) mark(k, s);
  }
};

/// The binary (.bt) encoding: per inner node a 16-bit record, child c in bits 2c (low) and
/// 2c + 1 (high): low alone = free leaf, high alone = occupied leaf, both = inner node (its record
/// follows, depth first, in child order), none = unknown. As OctoMap's readBinaryNode, an inner
/// child whose record is 0 (no children) becomes a free leaf (the maximum of no children). These
/// walks read the records with bit masks, one step per inner node, and skip whole subtrees that
/// cannot change the result.
class BinaryWalk {
 public:
  static constexpr unsigned kLow = 0x5555;
  BinaryWalk(const std::string& bytes, std::size_t pos)
      : b_(reinterpret_cast<const unsigned char*>(bytes.data())), pos_(pos), end_(bytes.size()) {}
  std::size_t nodes = 1;  // the root
  std::string error;

  /// Pass 1: validates, counts nodes and finds the bounding box of the leaves.
  bool bounds(BoundsVisitor& bb) { return boundsNode(0, {0, 0, 0}, bb); }
  /// Pass 2 (on a validated stream).
  void raster(RasterVisitor& r) {
    pos_ = start_;
    rasterNode(0, {0, 0, 0}, r);
  }
  void markStart() { start_ = pos_; }

 private:
  static std::array<long long, 3> childKey(const std::array<long long, 3>& k, unsigned c, long long half) {
    return {k[0] + ((c & 1) ? half : 0), k[1] + ((c & 2) ? half : 0), k[2] + ((c & 4) ? half : 0)};
  }
  static unsigned child(unsigned mask) { return unsigned(__builtin_ctz(mask)) / 2; }
  /// Set bits of a mask of low positions (bits 0, 2, ..., 14).
  static unsigned count(unsigned x) {
    x = (x & 0x3333u) + ((x >> 2) & 0x3333u);
    x = (x + (x >> 4)) & 0x0F0Fu;
    return (x + (x >> 8)) & 0x1Fu;
  }
  bool read(unsigned& v) {
    if (pos_ + 2 > end_) {
      error = "truncated data";
      return false;
    }
    v = unsigned(b_[pos_]) | (unsigned(b_[pos_ + 1]) << 8);
    pos_ += 2;
    return true;
  }
  /// Reads a record, counts its children and checks that inner children may exist at this depth.
  bool record(int depth, unsigned& v) {
    if (!read(v)) return false;
    const unsigned L = v & kLow, H = (v >> 1) & kLow;
    nodes += count(L | H);
    if ((L & H) != 0 && depth + 1 >= kTreeDepth) {
      error = "an inner node deeper than 16 levels (corrupt data)";
      return false;
    }
    return true;
  }
  /// Validates and counts a subtree without looking at its boxes.
  bool skip(int depth) {
    unsigned v = 0;
    if (!record(depth, v)) return false;
    for (unsigned in = v & (v >> 1) & kLow; in != 0; in &= in - 1)
      if (!skip(depth + 1)) return false;
    return true;
  }
  bool boundsNode(int depth, const std::array<long long, 3>& k, BoundsVisitor& bb) {
    unsigned v = 0;
    if (!record(depth, v)) return false;
    const unsigned L = v & kLow, H = (v >> 1) & kLow, leaf = L ^ H;
    const long long half = 1LL << (kTreeDepth - 1 - depth);
    if (leaf != 0) {
      // The leaf children's box: per axis the lower half when a leaf has offset 0 there, up to
      // the upper half when one has offset 1 (child c's offsets are its bits 0, 1, 2).
      static constexpr unsigned kAt0[3] = {0x1111, 0x0505, 0x0055}, kAt1[3] = {0x4444, 0x5050, 0x5500};
      bb.leaves += count(leaf);
      for (std::size_t a = 0; a < 3; ++a) {
        bb.lo[a] = std::min(bb.lo[a], k[a] + ((leaf & kAt0[a]) ? 0 : half));
        bb.hi[a] = std::max(bb.hi[a], k[a] + ((leaf & kAt1[a]) ? 2 * half : half));
      }
    }
    for (unsigned in = L & H; in != 0; in &= in - 1) {
      const auto ck = childKey(k, child(in), half);
      if (pos_ + 2 <= end_ && b_[pos_] == 0 && b_[pos_ + 1] == 0) {  // no children: a free leaf
        pos_ += 2;
        bb.leaf(ck, half, false);
        continue;
      }
      if (bb.contains(ck, half) ? !skip(depth + 1) : !boundsNode(depth + 1, ck, bb)) return false;
    }
    return true;
  }
  /// Whether a subtree holds an occupied leaf, or (with `unknown`) an unknown child.
  bool anyObstacle(bool unknown) {
    const unsigned v = unsigned(b_[pos_]) | (unsigned(b_[pos_ + 1]) << 8);
    pos_ += 2;
    if (v == 0) return false;  // a free leaf
    const unsigned L = v & kLow, H = (v >> 1) & kLow;
    bool any = (H & ~L) != 0 || (unknown && (~(L | H) & kLow) != 0);
    for (unsigned in = L & H; in != 0; in &= in - 1) any = anyObstacle(unknown) || any;
    return any;
  }
  void skipValid() {
    const unsigned v = unsigned(b_[pos_]) | (unsigned(b_[pos_ + 1]) << 8);
    pos_ += 2;
    for (unsigned in = v & (v >> 1) & kLow; in != 0; in &= in - 1) skipValid();
  }
  void rasterNode(int depth, const std::array<long long, 3>& k, RasterVisitor& r) {
    const unsigned v = unsigned(b_[pos_]) | (unsigned(b_[pos_ + 1]) << 8);
    pos_ += 2;
    const unsigned L = v & kLow, H = (v >> 1) & kLow;
    const long long half = 1LL << (kTreeDepth - 1 - depth);
    for (unsigned occ = H & ~L; occ != 0; occ &= occ - 1) r.mark(childKey(k, child(occ), half), half);
    if (r.unknown_is_obstacle)
      for (unsigned unk = ~(L | H) & kLow; unk != 0; unk &= unk - 1) r.mark(childKey(k, child(unk), half), half);
    for (unsigned in = L & H; in != 0; in &= in - 1) {
      const auto ck = childKey(k, child(in), half);
      if (b_[pos_] == 0 && b_[pos_ + 1] == 0) {  // a free leaf
        pos_ += 2;
        continue;
      }
      // A subtree inside one cell decides that cell alone: skip it when the cell is already an
      // obstacle, else scan it for an obstacle.
      std::uint8_t* cell = r.singleCell(ck, half);
      if (cell == nullptr) {
        rasterNode(depth + 1, ck, r);
      } else if (*cell == static_cast<std::uint8_t>(Voxel::Obstacle)) {
        skipValid();
      } else if (anyObstacle(r.unknown_is_obstacle)) {
        *cell = static_cast<std::uint8_t>(Voxel::Obstacle);
      }
    }
  }

  const unsigned char* b_;
  std::size_t pos_, end_, start_ = 0;
};

/// R / r as a fraction p / m (m <= 1000) within 1e-9 relative; false when it is none.
bool ratioAsFraction(double R, double r, long long& p, long long& m) {
  const double q = R / r;
  for (long long d = 1; d <= 1000; ++d) {
    const double x = q * double(d);
    const double rx = std::round(x);
    if (rx >= 1.0 && std::abs(x - rx) <= 1e-9 * x) {
      p = static_cast<long long>(rx);
      m = d;
      return true;
    }
  }
  return false;
}

/// Extra bytes per voxel that applySafetyBuffer's distance transform allocates (SafetyBuffer.h).
int bufferBytesPerVoxel(double width_m, double res) {
  if (!(width_m > 0.0)) return 0;
  if (width_m / res > 4096.0) return 4;
  const long long T = safetyBufferThreshold(width_m, res);
  if (T < 1) return 0;
  return T + 1 <= 0xFF ? 1 : T + 1 <= 0xFFFF ? 2 : 4;
}

std::string mb(double bytes) {
  std::ostringstream os;
  if (bytes < 1e7) {
    os << std::setprecision(2) << bytes / 1e6;
  } else {
    os << std::fixed << std::setprecision(0) << bytes / 1e6;
  }
  return os.str();
}

std::string metres(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

/// The whole file through the project's one input reader (regular files only, opened without
/// blocking); a file larger than `limit` bytes is refused before it is read, naming mem_limit.
std::string readFileWithin(const std::string& path, double limit, double mem_limit_mb) {
  return detail::readInputFile(
      path, "OctoMap file", detail::kMaxMapFileBytes,
      [&](const std::string& message) { throw MapError(path + ": " + message); }, false,
      [&](std::uint64_t size) {
        if (double(size) > limit) {
          throw MapError(path + ": reading it needs at least " + mb(double(size)) +
                         " MB (the file's size), more than map.mem_limit = " + metres(mem_limit_mb) +
                         " MB");
        }
      });
}

template <class TREE>
VoxelGrid treeToGrid(const TREE& tree, UnknownPolicy unknown, std::size_t max_voxels,
                     const std::string& what) {
  long long lo[3] = {kKeyMax + 1, kKeyMax + 1, kKeyMax + 1}, hi[3] = {-1, -1, -1};
  const unsigned depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const auto key = it.getIndexKey();
    const long long s = 1LL << (depth - it.getDepth());
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min<long long>(lo[a], key[a]);
      hi[a] = std::max<long long>(hi[a], key[a] + s - 1);
    }
  }
  if (hi[0] < 0) throw MapError(what + ": the octree has no known voxels");
  const long long n[3] = {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
  if (double(n[0]) * double(n[1]) * double(n[2]) > double(max_voxels)) {
    throw MapError(what + ": its bounding box of " + std::to_string(n[0]) + " x " +
                   std::to_string(n[1]) + " x " + std::to_string(n[2]) + " voxels exceeds the limit of " +
                   std::to_string(max_voxels) + " voxels (raise map.mem_limit)");
  }
  const double r = tree.getResolution();
  const Eigen::Vector3d origin(double(lo[0] - kKeyCentre) * r, double(lo[1] - kKeyCentre) * r,
                               double(lo[2] - kKeyCentre) * r);
  VoxelGrid g(static_cast<int>(n[0]), static_cast<int>(n[1]), static_cast<int>(n[2]), r, origin,
              unknown == UnknownPolicy::Obstacle ? Voxel::Obstacle : Voxel::Free);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const auto key = it.getIndexKey();
    const int s = 1 << (depth - it.getDepth());
    const CellIndex a{int(key[0] - lo[0]), int(key[1] - lo[1]), int(key[2] - lo[2])};
    const CellIndex b{a.i + s - 1, a.j + s - 1, a.k + s - 1};
    g.fillBox(a, b, tree.isNodeOccupied(*it) ? Voxel::Obstacle : Voxel::Free);
  }
  return g;
}

}  // namespace

bool fitsOctreeWorldFrame(const VoxelGrid& grid) {
  std::array<long long, 3> k0{};
  return !grid.empty() && gridKeyOrigin(grid, false, k0);
}

std::string octreeBinary(const VoxelGrid& grid, bool local_frame) {
  if (grid.empty()) throw MapError("cannot export an empty grid as an octree");
  std::array<long long, 3> k0{};
  if (!gridKeyOrigin(grid, local_frame, k0)) {
    throw MapError(local_frame
                       ? "the grid has more than 32768 cells along an axis: too large for an octree"
                       : "the grid does not fit an octree in world coordinates (origin off the "
                         "resolution lattice or beyond ±32768 cells); export in the local frame");
  }
  const KeyPyramid pyr(grid, k0);
  std::string data;
  std::size_t nodes = 1;
  pyr.emit(kTreeDepth, {0, 0, 0}, data, nodes);
  std::ostringstream head;
  head << "# Octomap OcTree binary file\n"
       << "# (feel free to add / change comments, but leave the first line as it is!)\n"
       << "# written by skyplan, " << (local_frame ? "map-local frame (world - origin)" : "world frame")
       << "\n"
       << "id OcTree\nsize " << nodes << "\nres " << std::setprecision(17) << grid.resolution()
       << "\ndata\n";
  return head.str() + data;
}

std::shared_ptr<octomap::OcTree> toOcTree(const VoxelGrid& grid, bool local_frame) {
  // The node stream only, through readBinaryData: OcTree::readBinary would parse the header we
  // just wrote and print "Reading binary octree type OcTree" on std::cerr (the distributions'
  // liboctomap is built with its debug output on), on every OMPL planner run.
  const std::string bin = octreeBinary(grid, local_frame);
  const auto sizeAt = bin.find("\nsize ");
  const auto dataAt = bin.find("\ndata\n");
  if (sizeAt == std::string::npos || dataAt == std::string::npos || sizeAt > dataAt)
    throw MapError("OctoMap rejected the exported octree: no header");
  const std::size_t nodes = std::stoull(bin.substr(sizeAt + 6, dataAt - sizeAt - 6));
  std::istringstream in(bin.substr(dataAt + 6));
  auto tree = std::make_shared<octomap::OcTree>(grid.resolution());
  tree->readBinaryData(in);
  if (!in || tree->size() != nodes)
    throw MapError("OctoMap rejected the exported octree: read " + std::to_string(tree->size()) +
                   " nodes of " + std::to_string(nodes));
  return tree;
}

void writeBt(const VoxelGrid& grid, const std::string& path, bool local_frame) {
  writeFileAtomically(path, octreeBinary(grid, local_frame));
}

bool writeBtAuto(const VoxelGrid& grid, const std::string& path) {
  const bool local = !fitsOctreeWorldFrame(grid);
  writeBt(grid, path, local);
  return local;
}

VoxelGrid gridFromOcTree(const octomap::OcTree& tree, UnknownPolicy unknown, std::size_t max_voxels) {
  return treeToGrid(tree, unknown, max_voxels, "octree");
}

OctoMapScan loadOctoMap(const std::string& path, const OctoMapLoadOptions& opt) {
  return detail::guardAllocation(path, "OctoMap file", [&] {
    const double limit = opt.mem_limit_mb > 0.0 ? opt.mem_limit_mb * 1e6 : std::numeric_limits<double>::infinity();
    const std::string bytes = readFileWithin(path, limit, opt.mem_limit_mb);
    const Header h = parseHeader(path, bytes);
    std::size_t payload = 0;
    if (h.binary) {
      if (h.id != "OcTree") throw MapError(path + ": binary octree of type '" + h.id + "' (expected OcTree)");
    } else if (h.id == "OcTree" || h.id == "OcTreeStamped") {
      payload = 4;  // the float log-odds (OcTreeNodeStamped does not write its timestamp)
    } else if (h.id == "ColorOcTree") {
      payload = 7;  // log-odds and r, g, b
    } else {
      throw MapError(path + ": unsupported octree type '" + h.id +
                     "' (supported: OcTree, ColorOcTree, OcTreeStamped)");
    }
    if (h.data >= bytes.size()) throw MapError(path + ": OctoMap file has no data after its header (truncated)");
  
    OctoMapScan scan;
    scan.tree_type = h.id;
    scan.file_resolution = h.res;
    BoundsVisitor bounds;
    BinaryWalk bin(bytes, h.data);
    bin.markStart();
    {
      std::string err;
      std::size_t nodes = 0;
      if (h.binary) {
        if (!bin.bounds(bounds)) err = bin.error;
        nodes = bin.nodes;
      } else {
        Walker<BoundsVisitor> w(bytes, h.data, payload, bounds);
        err = w.run();
        nodes = w.nodes;
      }
      if (!err.empty()) throw MapError(path + ": corrupt OctoMap file: " + err);
      if (nodes != static_cast<std::size_t>(h.size)) {
        throw MapError(path + ": corrupt OctoMap file: the header says " + std::to_string(h.size) +
                       " nodes, the data holds " + std::to_string(nodes));
      }
      scan.nodes = nodes;
    }
    if (bounds.leaves == 0) throw MapError(path + ": the octree has no known voxels");
  
    // Cells of R = (p / m) r: a cell is p / m keys. The file's own resolution keeps it exactly.
    long long p = 1, m = 1;
    double R = h.res;
    if (opt.resolution > 0.0) {
      if (!ratioAsFraction(opt.resolution, h.res, p, m)) {
        throw MapError(path + ": map.resolution = " + metres(opt.resolution) +
                       " m is not a simple fraction p/q (q <= 1000) of the file's resolution " +
                       metres(h.res) + " m; choose e.g. a multiple of it");
      }
      if (p != m) R = opt.resolution;
      if (p == m) p = m = 1;
    }
    scan.resolution = R;
    long long n[3];
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) {
      const long long fine = bounds.hi[std::size_t(a)] - bounds.lo[std::size_t(a)];
      n[a] = ceilDiv(fine * m, p);
      cells *= double(n[a]);
    }
    const std::string dims = std::to_string(n[0]) + " x " + std::to_string(n[1]) + " x " + std::to_string(n[2]);
    if (cells > double(VoxelGrid::kMaxVoxels) || n[0] > std::numeric_limits<int>::max() ||
        n[1] > std::numeric_limits<int>::max() || n[2] > std::numeric_limits<int>::max()) {
      throw MapError(path + ": its bounding box of " + dims + " voxels at " + metres(R) +
                     " m exceeds the limit of any grid (2^34 voxels); choose a coarser map.resolution");
    }
    if (cells > double(opt.max_voxels)) {
      throw MapError(path + ": its bounding box of " + dims + " voxels at " + metres(R) +
                     " m exceeds the limit of " + std::to_string(opt.max_voxels) +
                     " voxels (raise map.mem_limit)");
    }
    const int extra = bufferBytesPerVoxel(opt.buffer_m, R);
    scan.needed_bytes = double(bytes.size()) + cells * double(1 + extra);
    if (scan.needed_bytes > limit) {
      throw MapError(path + ": loading it at " + metres(R) + " m needs about " + mb(scan.needed_bytes) +
                     " MB (the file " + mb(double(bytes.size())) + " MB + " + dims + " = " +
                     metres(cells) + " voxels x " + std::to_string(1 + extra) +
                     " bytes), more than map.mem_limit = " + metres(opt.mem_limit_mb) + " MB");
    }
  
    const Eigen::Vector3d origin(double(bounds.lo[0] - kKeyCentre) * h.res,
                                 double(bounds.lo[1] - kKeyCentre) * h.res,
                                 double(bounds.lo[2] - kKeyCentre) * h.res);
    scan.grid = VoxelGrid(int(n[0]), int(n[1]), int(n[2]), R, origin, Voxel::Free);
    const bool uo = opt.unknown == UnknownPolicy::Obstacle;
    RasterVisitor raster(scan.grid, bounds.lo, m, p, uo);  // cells of p/m keys
    if (h.binary) {
      bin.raster(raster);  // validated above
    } else {
      Walker<RasterVisitor> w(bytes, h.data, payload, raster);
      w.run();
    }
    if (uo) {
      // The last layer of cells along an axis may reach past the known bounding box: unknown.
      for (int a = 0; a < 3; ++a) {
        const long long fine = bounds.hi[std::size_t(a)] - bounds.lo[std::size_t(a)];
        if (n[a] * p == fine * m) continue;
        CellIndex lo{0, 0, 0}, hi{int(n[0]) - 1, int(n[1]) - 1, int(n[2]) - 1};
        (a == 0 ? lo.i : a == 1 ? lo.j : lo.k) = int(n[a]) - 1;
        scan.grid.fillBox(lo, hi, Voxel::Obstacle);
      }
    }
    return scan;
  });
}

VoxelGrid readOctoMap(const std::string& path, UnknownPolicy unknown, std::size_t max_voxels) {
  return detail::guardAllocation(path, "OctoMap file", [&] {
    OctoMapLoadOptions opt;
    opt.unknown = unknown;
    opt.max_voxels = max_voxels;
    return loadOctoMap(path, opt).grid;
  });
}

std::string describeOctoMapScan(const std::string& path, const OctoMapScan& scan) {
  std::ostringstream d;
  d << path << " (OctoMap " << scan.tree_type << ", file resolution " << metres(scan.file_resolution)
    << " m; ";
  if (scan.resolution == scan.file_resolution) {
    d << "loaded at its own resolution)";
  } else {
    d << "resampled conservatively to " << metres(scan.resolution) << " m)";
  }
  return d.str();
}

}  // namespace skyplan
