#include "skyplan/map/OctoMapIO.h"

#include "map/MapFileUtil.h"
#include "skyplan/config/AtomicFile.h"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <algorithm>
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

/// Walks the node encoding without building anything: depth, length and node count.
class Validator {
 public:
  Validator(const std::string& bytes, std::size_t pos, std::size_t payload)
      : b_(bytes), pos_(pos), payload_(payload) {}
  /// Returns an empty string when valid, else what is wrong.
  std::string binaryNode(int depth) {
    if (pos_ + 2 > b_.size()) return "truncated data";
    const unsigned char c[2] = {static_cast<unsigned char>(b_[pos_]),
                                static_cast<unsigned char>(b_[pos_ + 1])};
    pos_ += 2;
    for (int h = 0; h < 2; ++h)
      for (int i = 0; i < 4; ++i) {
        const unsigned code = (c[h] >> (2 * i)) & 3u;
        if (code == 0) continue;
        ++nodes_;
        if (code == 3) {
          if (depth + 1 >= kTreeDepth) return "an inner node deeper than 16 levels (corrupt data)";
          std::string e = binaryNode(depth + 1);
          if (!e.empty()) return e;
        }
      }
    return {};
  }
  std::string plainNode(int depth) {
    if (pos_ + payload_ + 1 > b_.size()) return "truncated data";
    float v = 0;
    std::memcpy(&v, b_.data() + pos_, sizeof v);
    if (!std::isfinite(v)) return "a non-finite node value (corrupt data)";
    pos_ += payload_;
    const auto children = static_cast<unsigned char>(b_[pos_++]);
    for (int i = 0; i < 8; ++i) {
      if (!(children & (1u << i))) continue;
      if (depth + 1 > kTreeDepth) return "a node deeper than 16 levels (corrupt data)";
      ++nodes_;
      std::string e = plainNode(depth + 1);
      if (!e.empty()) return e;
    }
    return {};
  }
  std::size_t nodes_ = 1;  // the root
  std::size_t pos() const { return pos_; }

 private:
  const std::string& b_;
  std::size_t pos_, payload_;
};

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
  std::istringstream in(octreeBinary(grid, local_frame));
  auto tree = std::make_shared<octomap::OcTree>(grid.resolution());
  if (!tree->readBinary(in)) throw MapError("OctoMap rejected the exported octree");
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

VoxelGrid readOctoMap(const std::string& path, UnknownPolicy unknown, std::size_t max_voxels) {
  const std::string bytes = detail::readWholeFile(path, "OctoMap file");
  const Header h = parseHeader(path, bytes);
  std::size_t payload = 0;
  if (h.binary) {
    if (h.id != "OcTree") throw MapError(path + ": binary octree of type '" + h.id + "' (expected OcTree)");
  } else if (h.id == "OcTree") {
    payload = 4;
  } else if (h.id == "ColorOcTree") {
    payload = 7;
  } else if (h.id == "OcTreeStamped") {
    payload = 8;
  } else {
    throw MapError(path + ": unsupported octree type '" + h.id +
                   "' (supported: OcTree, ColorOcTree, OcTreeStamped)");
  }
  if (h.data >= bytes.size()) throw MapError(path + ": OctoMap file has no data after its header (truncated)");
  Validator v(bytes, h.data, payload);
  const std::string err = h.binary ? v.binaryNode(0) : v.plainNode(0);
  if (!err.empty()) throw MapError(path + ": corrupt OctoMap file: " + err);
  if (v.nodes_ != static_cast<std::size_t>(h.size)) {
    throw MapError(path + ": corrupt OctoMap file: the header says " + std::to_string(h.size) +
                   " nodes, the data holds " + std::to_string(v.nodes_));
  }
  std::istringstream in(bytes);
  if (h.binary) {
    octomap::OcTree tree(h.res);
    if (!tree.readBinary(in)) throw MapError(path + ": OctoMap could not read the file");
    return treeToGrid(tree, unknown, max_voxels, path);
  }
  std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(in));
  if (!t) throw MapError(path + ": OctoMap could not read the file");
  if (auto* o = dynamic_cast<octomap::OcTree*>(t.get())) return treeToGrid(*o, unknown, max_voxels, path);
  if (auto* c = dynamic_cast<octomap::ColorOcTree*>(t.get())) return treeToGrid(*c, unknown, max_voxels, path);
  if (auto* s = dynamic_cast<octomap::OcTreeStamped*>(t.get())) return treeToGrid(*s, unknown, max_voxels, path);
  throw MapError(path + ": unsupported octree type '" + t->getTreeType() + "'");
}

}  // namespace skyplan
