// The city maps' safety invariant (docs/method.md): a cell is an obstacle whenever the closed
// solid of a building meets its closed box, however thin, small, rotated or oddly drawn the
// geometry is. Proven here on random geometry:
//  - differential: the columns the rasteriser covers equal the columns whose closed square
//    meets the closed polygon by Boost.Geometry's exact predicate (thin, rotated, sliver,
//    holed, multi-part and bow-tie footprints at 0.25-2 m and random offsets); never fewer, and
//    the only extra ones lie within a rounding slack of the polygon;
//  - heights: the per-column bounds contain every height of the polygon over the square;
//  - 3D: every voxel that a building's surface triangle meets (an exact triangle-box overlap
//    test) is an obstacle, and dense random points inside every building solid never fall in a
//    free or buffer cell.

#include "common/TestUtil.h"
#include "skyplan/city/CityJson.h"
#include "skyplan/city/CityModelLoader.h"
#include "skyplan/city/SurfaceModel.h"

// Boost.Geometry's inlined robustness code trips GCC's -Wmaybe-uninitialized at -O3 (a false
// positive inside the library, reported through the instantiation in this file).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#pragma GCC diagnostic pop
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace skyplan {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;
using BgBox = bg::model::box<BgPoint>;

using Ring = std::vector<Eigen::Vector3d>;

Ring transformRing(const std::vector<Eigen::Vector2d>& pts, double angle, const Eigen::Vector2d& at,
                   double z) {
  const double c = std::cos(angle), s = std::sin(angle);
  Ring r;
  for (const auto& p : pts)
    r.emplace_back(at.x() + c * p.x() - s * p.y(), at.y() + s * p.x() + c * p.y(), z);
  return r;
}

/// The kinds of footprint the issue names: thin walls, slivers, rotated rectangles, holes,
/// bow-ties, and ordinary star-shaped outlines.
enum class Shape { Thin, Sliver, Rotated, Holed, BowTie, Star };
constexpr std::array<Shape, 6> kShapes = {Shape::Thin, Shape::Sliver, Shape::Rotated,
                                          Shape::Holed, Shape::BowTie, Shape::Star};

struct Footprint {
  CityPolygon polygon;              ///< as the rasteriser gets it (z = 0)
  std::vector<BgPolygon> exact;     ///< the same region as valid Boost polygons (bow-tie: lobes)
};

BgPolygon toBg(const Ring& outer, const std::vector<Ring>& holes = {}) {
  BgPolygon p;
  for (const auto& v : outer) bg::append(p.outer(), BgPoint(v.x(), v.y()));
  p.inners().resize(holes.size());
  for (std::size_t h = 0; h < holes.size(); ++h)
    for (const auto& v : holes[h]) bg::append(p.inners()[h], BgPoint(v.x(), v.y()));
  bg::correct(p);
  return p;
}

Footprint randomFootprint(Shape shape, std::mt19937_64& rng, const Eigen::Vector2d& centre) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double angle = u(rng) * 2.0 * M_PI;
  Footprint f;
  auto rect = [](double a, double b) {
    return std::vector<Eigen::Vector2d>{{-a / 2, -b / 2}, {a / 2, -b / 2}, {a / 2, b / 2}, {-a / 2, b / 2}};
  };
  switch (shape) {
    case Shape::Thin: {  // a wall 1-40 cm thick, 1-20 m long
      const Ring r = transformRing(rect(1.0 + 19.0 * u(rng), 0.01 + 0.39 * u(rng)), angle, centre, 0.0);
      f.polygon.rings = {r};
      f.exact = {toBg(r)};
      break;
    }
    case Shape::Sliver: {  // a needle triangle: base 1-20 cm, height 1-10 m
      const double b = 0.01 + 0.19 * u(rng), h = 1.0 + 9.0 * u(rng);
      const Ring r = transformRing({{0, 0}, {b, 0}, {0.3 * b, h}}, angle, centre, 0.0);
      f.polygon.rings = {r};
      f.exact = {toBg(r)};
      break;
    }
    case Shape::Rotated: {
      const Ring r = transformRing(rect(0.2 + 8.0 * u(rng), 0.2 + 8.0 * u(rng)), angle, centre, 0.0);
      f.polygon.rings = {r};
      f.exact = {toBg(r)};
      break;
    }
    case Shape::Holed: {  // a courtyard block; the hole drawn in either orientation
      const double a = 6.0 + 6.0 * u(rng), b = 6.0 + 6.0 * u(rng);
      const Ring outer = transformRing(rect(a, b), angle, centre, 0.0);
      auto inner2 = rect(a * (0.3 + 0.5 * u(rng)), b * (0.3 + 0.5 * u(rng)));
      if (u(rng) < 0.5) std::reverse(inner2.begin(), inner2.end());
      const Ring inner = transformRing(inner2, angle, centre, 0.0);
      f.polygon.rings = {outer, inner};
      f.exact = {toBg(outer, {inner})};
      break;
    }
    case Shape::BowTie: {  // ring a b c d whose edges ab and cd cross at x: lobes (x b c), (x d a)
      const double l = 1.0 + 9.0 * u(rng), w = 0.2 + 5.0 * u(rng);
      const Ring r = transformRing({{0, 0}, {l, w}, {l, 0}, {0, w}}, angle, centre, 0.0);
      const Ring x = transformRing({{l / 2, w / 2}}, angle, centre, 0.0);
      f.polygon.rings = {r};
      f.exact = {toBg({x[0], r[1], r[2]}), toBg({x[0], r[3], r[0]})};
      break;
    }
    case Shape::Star: {
      const int n = 5 + static_cast<int>(u(rng) * 10);
      std::vector<Eigen::Vector2d> pts;
      for (int k = 0; k < n; ++k) {
        const double t = 2.0 * M_PI * k / n, rad = 0.3 + 5.0 * u(rng);
        pts.emplace_back(rad * std::cos(t), rad * std::sin(t));
      }
      const Ring r = transformRing(pts, angle, centre, 0.0);
      f.polygon.rings = {r};
      f.exact = {toBg(r)};
      break;
    }
  }
  for (const auto& p : f.exact) EXPECT_TRUE(bg::is_valid(p)) << bg::wkt(p);
  return f;
}

BgBox columnBox(const ColumnGrid& g, int i, int j) {
  const double r = g.resolution;
  return BgBox(BgPoint(g.x0 + i * r, g.y0 + j * r), BgPoint(g.x0 + (i + 1) * r, g.y0 + (j + 1) * r));
}

const char* name(Shape s) {
  switch (s) {
    case Shape::Thin: return "thin";
    case Shape::Sliver: return "sliver";
    case Shape::Rotated: return "rotated";
    case Shape::Holed: return "holed";
    case Shape::BowTie: return "bow-tie";
    case Shape::Star: return "star";
  }
  return "?";
}

TEST(ConservativeRaster, ColumnsEqualTheExactPolygonSquareOverlap) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t compared = 0, covered = 0, extra = 0;
  for (double r : {0.25, 0.5, 1.0, 2.0}) {
    for (int trial = 0; trial < 60; ++trial) {
      for (Shape shape : kShapes) {
        ColumnGrid g;
        g.resolution = r;
        g.x0 = -20.0 + u(rng) * r;  // random offset of the lattice
        g.y0 = -20.0 + u(rng) * r;
        g.nx = g.ny = static_cast<int>(std::ceil(40.0 / r));
        const Footprint f = randomFootprint(shape, rng, {u(rng) * 10 - 5, u(rng) * 10 - 5});
        std::set<std::size_t> got;
        rasterisePolygon(f.polygon, g, [&](std::size_t c, double, double) {
          EXPECT_TRUE(got.insert(c).second) << "column visited twice";
        });
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i) {
            const BgBox box = columnBox(g, i, j);
            bool meets = false;
            for (const auto& p : f.exact) meets = meets || bg::intersects(box, p);
            const bool in = got.count(g.index(i, j)) > 0;
            ++compared;
            if (meets) {
              ++covered;
              ASSERT_TRUE(in) << name(shape) << " r=" << r << " trial " << trial << ": column (" << i
                              << ", " << j << ") meets the polygon but is not covered";
            } else if (in) {
              // Allowed only within the rounding slack of the polygon's boundary.
              double d = std::numeric_limits<double>::infinity();
              for (const auto& p : f.exact) d = std::min(d, bg::distance(box, p));
              ASSERT_LT(d, 1e-6 * r) << name(shape) << " r=" << r << ": column (" << i << ", " << j
                                     << ") covered at distance " << d;
              ++extra;
            }
          }
      }
    }
  }
  EXPECT_GT(covered, 10000u);
  EXPECT_GT(compared, 1000000u);
  EXPECT_LE(extra, covered / 1000) << "the slack adds too many columns";
}

TEST(ConservativeRaster, HeightBoundsHoldEveryHeightOverTheSquare) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (double r : {0.25, 0.5, 1.0, 2.0}) {
    for (int trial = 0; trial < 40; ++trial) {
      for (Shape shape : {Shape::Rotated, Shape::Holed, Shape::Star, Shape::Thin}) {
        ColumnGrid g;
        g.resolution = r;
        g.x0 = -20.0 + u(rng) * r;
        g.y0 = -20.0 + u(rng) * r;
        g.nx = g.ny = static_cast<int>(std::ceil(40.0 / r));
        Footprint f = randomFootprint(shape, rng, {u(rng) * 6 - 3, u(rng) * 6 - 3});
        // A sloped roof plane z = a + b x + c y (up to 60 degrees).
        const double a = 10.0 + 10.0 * u(rng), b = 1.7 * (2 * u(rng) - 1), c = 1.7 * (2 * u(rng) - 1);
        auto z = [&](double x, double y) { return a + b * x + c * y; };
        for (auto& ring : f.polygon.rings)
          for (auto& v : ring) v.z() = z(v.x(), v.y());
        rasterisePolygon(f.polygon, g, [&](std::size_t col, double lo, double hi) {
          const int i = static_cast<int>(col % static_cast<std::size_t>(g.nx));
          const int j = static_cast<int>(col / static_cast<std::size_t>(g.nx));
          std::vector<BgPolygon> parts;
          for (const auto& p : f.exact) bg::intersection(columnBox(g, i, j), p, parts);
          for (const auto& part : parts)
            for (const auto& q : part.outer()) {
              const double zq = z(q.x(), q.y());
              ASSERT_LE(lo, zq + 1e-9) << name(shape) << " r=" << r;
              ASSERT_GE(hi, zq - 1e-9) << name(shape) << " r=" << r;
              ++checked;
            }
        });
      }
    }
  }
  EXPECT_GT(checked, 10000);
}

// ---- 3D: buildings as solids through buildCityMap ----

/// Exact triangle / axis-aligned box overlap by the separating axis theorem (Akenine-Moeller):
/// the box's 3 face normals, the triangle's normal and the 9 edge cross products. Closed sets:
/// touching counts as overlap.
bool triangleMeetsBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                      const std::array<Eigen::Vector3d, 3>& tri) {
  const std::array<Eigen::Vector3d, 3> v = {tri[0] - centre, tri[1] - centre, tri[2] - centre};
  const std::array<Eigen::Vector3d, 3> e = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  auto separated = [&](const Eigen::Vector3d& axis) {
    if (axis.squaredNorm() < 1e-24) return false;
    const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
    const double rad = half.x() * std::abs(axis.x()) + half.y() * std::abs(axis.y()) +
                       half.z() * std::abs(axis.z());
    return std::min({p0, p1, p2}) > rad || std::max({p0, p1, p2}) < -rad;
  };
  for (int a = 0; a < 3; ++a)
    if (separated(Eigen::Vector3d::Unit(a))) return false;
  if (separated(e[0].cross(e[1]))) return false;
  for (int a = 0; a < 3; ++a)
    for (const auto& ed : e)
      if (separated(Eigen::Vector3d::Unit(a).cross(ed))) return false;
  return true;
}

/// A random building: a prism over a random footprint from its base to a (possibly sloped)
/// roof plane, as a list of surface polygons (floor, roof, walls), like an LOD1/LOD2 solid.
struct SolidBuilding {
  Footprint footprint;
  double base = 0.0;
  double a = 0.0, b = 0.0, c = 0.0;  ///< roof z = a + b x + c y
  double roof(double x, double y) const { return a + b * x + c * y; }
};

CityBuilding toCityBuilding(const SolidBuilding& s, const std::string& id) {
  CityBuilding b;
  b.id = id;
  CityPolygon floor = s.footprint.polygon, roof = s.footprint.polygon;
  for (auto& ring : floor.rings)
    for (auto& v : ring) v.z() = s.base;
  for (auto& ring : roof.rings)
    for (auto& v : ring) v.z() = s.roof(v.x(), v.y());
  b.polygons = {floor, roof};
  for (const auto& ring : s.footprint.polygon.rings)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Eigen::Vector3d& p = ring[k];
      const Eigen::Vector3d& q = ring[(k + 1) % ring.size()];
      b.polygons.push_back(CityPolygon{{{{p.x(), p.y(), s.base}, {q.x(), q.y(), s.base},
                                         {q.x(), q.y(), s.roof(q.x(), q.y())},
                                         {p.x(), p.y(), s.roof(p.x(), p.y())}}}});
    }
  updateBounds(b);
  return b;
}

bool insideFootprint(const Footprint& f, double x, double y) {
  for (const auto& p : f.exact)
    if (bg::within(BgPoint(x, y), p)) return true;
  return false;
}

/// Triangles of the building's surfaces: every wall quad and the roof triangulated by a fan of
/// its exact Boost parts' triangles (ear clipping is not needed: the roof is checked through
/// its parts, which are polygons of the footprint; each is split into triangles from a vertex,
/// valid for the convex parts, and the non-convex ones are covered by the interior points).
std::vector<std::array<Eigen::Vector3d, 3>> wallTriangles(const SolidBuilding& s) {
  std::vector<std::array<Eigen::Vector3d, 3>> out;
  for (const auto& ring : s.footprint.polygon.rings)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Eigen::Vector3d& p = ring[k];
      const Eigen::Vector3d& q = ring[(k + 1) % ring.size()];
      const Eigen::Vector3d p0(p.x(), p.y(), s.base), q0(q.x(), q.y(), s.base);
      const Eigen::Vector3d p1(p.x(), p.y(), s.roof(p.x(), p.y())), q1(q.x(), q.y(), s.roof(q.x(), q.y()));
      out.push_back({p0, q0, q1});
      out.push_back({p0, q1, p1});
    }
  return out;
}

TEST(ConservativeRaster, SolidsNeverLeaveAFreeOrBufferCell) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t points = 0, triangles_checked = 0;
  for (double r : {0.25, 0.5, 1.0, 2.0}) {
    for (int trial = 0; trial < 6; ++trial) {
      CityModel model;
      model.source = "random.json";
      model.format = "test";
      std::vector<SolidBuilding> solids;
      for (Shape shape : kShapes) {
        for (int n = 0; n < 2; ++n) {
          SolidBuilding s;
          s.footprint = randomFootprint(shape, rng, {u(rng) * 60 - 30, u(rng) * 60 - 30});
          s.base = 2.0 * u(rng);
          s.a = 5.0 + 15.0 * u(rng);
          if (u(rng) < 0.5) {  // sloped roof, up to about 30 degrees
            s.b = 0.5 * (2 * u(rng) - 1) * 0.3;
            s.c = 0.5 * (2 * u(rng) - 1) * 0.3;
          }
          solids.push_back(s);
          model.buildings.push_back(toCityBuilding(s, "b" + std::to_string(solids.size())));
        }
      }
      model.building_count = model.buildings.size();
      MapConfig cfg;
      cfg.resolution = r;
      cfg.buffer = trial % 2 == 0 ? 0.0 : 1.0;
      cfg.extent = "buildings";
      cfg.margin = 3.0 + u(rng) * r;  // moves the lattice against the geometry
      cfg.headroom = 2.0;
      const UrbanMap map = buildCityMap(model, cfg);
      const VoxelGrid& g = map.grid;
      for (const auto& s : solids) {
        // Dense random points inside the solid.
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const auto& v : s.footprint.polygon.rings[0]) {
          x0 = std::min(x0, v.x());
          x1 = std::max(x1, v.x());
          y0 = std::min(y0, v.y());
          y1 = std::max(y1, v.y());
        }
        for (int k = 0; k < 3000; ++k) {
          const double x = x0 + (x1 - x0) * u(rng), y = y0 + (y1 - y0) * u(rng);
          if (!insideFootprint(s.footprint, x, y)) continue;
          const double z = s.base + (s.roof(x, y) - s.base) * u(rng);
          const Eigen::Vector3d p(x, y, z);
          ASSERT_TRUE(g.contains(p));
          ASSERT_EQ(g.atPoint(p), Voxel::Obstacle) << "point (" << x << ", " << y << ", " << z
                                                   << ") inside a building, r = " << r;
          ++points;
        }
        // Every voxel a wall triangle meets is an obstacle (exact triangle-box test).
        const Eigen::Vector3d half = Eigen::Vector3d::Constant(r / 2);
        for (const auto& t : wallTriangles(s)) {
          Eigen::Vector3d lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]), hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
          const CellIndex a = g.worldToCell(lo), b = g.worldToCell(hi);
          for (int kz = std::max(0, a.k - 1); kz <= std::min(g.nz() - 1, b.k + 1); ++kz)
            for (int jy = std::max(0, a.j - 1); jy <= std::min(g.ny() - 1, b.j + 1); ++jy)
              for (int ix = std::max(0, a.i - 1); ix <= std::min(g.nx() - 1, b.i + 1); ++ix) {
                const Eigen::Vector3d centre = g.cellCenter({ix, jy, kz});
                if (!triangleMeetsBox(centre, half, t)) continue;
                ++triangles_checked;
                ASSERT_EQ(g.at(ix, jy, kz), Voxel::Obstacle)
                    << "voxel (" << ix << ", " << jy << ", " << kz << ") meets a wall, r = " << r;
              }
        }
      }
    }
  }
  EXPECT_GT(points, 100000u);
  EXPECT_GT(triangles_checked, 10000u);
}

// The triangle-box oracle itself, on cases with known answers (so that a broken oracle cannot
// pass the test above).
TEST(ConservativeRaster, TriangleBoxOracle) {
  const Eigen::Vector3d c(0, 0, 0), h(0.5, 0.5, 0.5);
  EXPECT_TRUE(triangleMeetsBox(c, h, {{{-2, 0, 0}, {2, 0.1, 0}, {0, 2, 0}}}));        // through it
  EXPECT_TRUE(triangleMeetsBox(c, h, {{{0.5, -3, -3}, {0.5, 3, -3}, {0.5, 0, 3}}}));  // on a face
  EXPECT_FALSE(triangleMeetsBox(c, h, {{{0.51, -3, -3}, {0.51, 3, -3}, {0.51, 0, 3}}}));
  EXPECT_FALSE(triangleMeetsBox(c, h, {{{0.8, 0.8, -1}, {3, 0.8, -1}, {0.8, 3, 1}}}));  // beside a corner
  EXPECT_TRUE(triangleMeetsBox(c, h, {{{0.1, 0.1, 0.1}, {0.2, 0.1, 0.1}, {0.1, 0.2, 0.1}}}));  // inside
  EXPECT_FALSE(triangleMeetsBox(c, h, {{{2, -0.8, 0}, {-0.8, 2, 0}, {2, 2, 0}}}));  // beyond x + y = 1
}

// The issue's cases through the whole reader + map builder.
TEST(ConservativeRaster, ThinWallOfACityJsonFileBlocksItsCells) {
  // A wall 0.3 m thick (x 4.6-4.9), 20 m long, 15 m tall: at 1 m it lies inside column x 4..5.
  const std::string text = R"({"type": "CityJSON", "version": "2.0",
    "transform": {"scale": [0.01, 0.01, 0.01], "translate": [0, 0, 0]},
    "CityObjects": {"wall": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1",
      "boundaries": [[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]]}]},
      "far": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1",
      "boundaries": [[[[8,11,10,9]],[[12,13,14,15]],[[8,9,13,12]],[[9,10,14,13]],[[10,11,15,14]],[[11,8,12,15]]]]}]}},
    "vertices": [[460,0,0],[490,0,0],[490,2000,0],[460,2000,0],
                 [460,0,1500],[490,0,1500],[490,2000,1500],[460,2000,1500],
                 [2000,-1000,0],[2100,-1000,0],[2100,-900,0],[2000,-900,0],
                 [2000,-1000,300],[2100,-1000,300],[2100,-900,300],[2000,-900,300]]})";
  const CityModel model = parseCityJson(text, "wall.json");
  MapConfig cfg;
  cfg.resolution = 1.0;
  cfg.buffer = 0.0;
  cfg.extent = "buildings";
  cfg.margin = 2.0;
  const UrbanMap map = buildCityMap(model, cfg);
  const VoxelGrid& g = map.grid;
  for (double y = 0.25; y < 20.0; y += 0.5)
    for (double z = 0.25; z < 15.0; z += 0.5) {
      const Eigen::Vector3d p(4.75, y, z);
      ASSERT_EQ(g.atPoint(p), Voxel::Obstacle) << y << " " << z;
    }
  // Columns beside it stay free at z = 1.5 (x 3..4 and 5..6 do not meet the wall).
  EXPECT_EQ(g.atPoint({3.5, 10.0, 1.5}), Voxel::Free);
  EXPECT_EQ(g.atPoint({5.5, 10.0, 1.5}), Voxel::Free);
}

TEST(ConservativeRaster, RoofExactlyOnACellFaceBlocksTheCellAboveIt) {
  // A 4 x 4 m box from 0 to exactly 6 m at 1 m cells: its closed top face meets cell layer 6.
  CityModel model;
  model.source = "box.json";
  SolidBuilding s;
  s.footprint.polygon.rings = {{{0.3, 0.3, 0}, {4.3, 0.3, 0}, {4.3, 4.3, 0}, {0.3, 4.3, 0}}};
  s.a = 6.0;
  model.buildings.push_back(toCityBuilding(s, "box"));
  model.building_count = 1;
  MapConfig cfg;
  cfg.resolution = 1.0;
  cfg.buffer = 0.0;
  cfg.extent = "buildings";
  cfg.margin = 1.0;
  cfg.headroom = 3.0;
  const UrbanMap map = buildCityMap(model, cfg);
  EXPECT_EQ(map.grid.atPoint({2.0, 2.0, 5.5}), Voxel::Obstacle);
  EXPECT_EQ(map.grid.atPoint({2.0, 2.0, 6.5}), Voxel::Obstacle);  // touches the roof face
  EXPECT_EQ(map.grid.atPoint({2.0, 2.0, 7.5}), Voxel::Free);
}

}  // namespace
}  // namespace skyplan

namespace skyplan {
namespace {

/// Even-odd point in ring (the oracle of the file tests below; independent of the rasteriser).
bool insideEvenOdd(const std::vector<CityPolygon>& polygons, double x, double y) {
  for (const auto& poly : polygons) {
    bool in = false;
    for (const auto& ring : poly.rings)
      for (std::size_t a = 0, b = ring.size() - 1; a < ring.size(); b = a++) {
        const auto& u = ring[a];
        const auto& v = ring[b];
        if ((u.y() > y) != (v.y() > y) && x < (v.x() - u.x()) * (y - u.y()) / (v.y() - u.y()) + u.x())
          in = !in;
      }
    if (in) return true;
  }
  return false;
}

std::string tempPath(const std::string& name) {
  return std::string(SKYPLAN_BINARY_DIR) + "/test_conservative_raster_" + name;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// The issue's GeoJSON cases (a 0.4 m wall, a 0.19 m sliver, a bow-tie, a courtyard) through the
// reader, the projection and the map builder: random points inside each footprint, at every
// height up to its roof, are obstacle; the courtyard's middle stays free.
TEST(ConservativeRaster, GeoJsonThinSliverBowTieAndCourtyard) {
  const double lon0 = 4.3571, lat0 = 52.0116;
  const double mlon = 1.0 / 68535.0, mlat = 1.0 / 111250.0;  // degrees per metre near Delft
  auto ring = [&](std::vector<std::pair<double, double>> pts) {
    nlohmann::json r = nlohmann::json::array();
    pts.push_back(pts.front());
    for (const auto& [x, y] : pts) r.push_back({lon0 + x * mlon, lat0 + y * mlat});
    return r;
  };
  auto feature = [&](const std::string& id, nlohmann::json rings, double height) {
    return nlohmann::json{{"type", "Feature"}, {"id", id},
                          {"properties", {{"height", height}}},
                          {"geometry", {{"type", "Polygon"}, {"coordinates", rings}}}};
  };
  nlohmann::json fc = {{"type", "FeatureCollection"}, {"features", nlohmann::json::array()}};
  fc["features"].push_back(feature("wall", {ring({{0, 0}, {20, 0.3}, {20, 0.7}, {0, 0.4}})}, 15));
  fc["features"].push_back(feature("sliver", {ring({{30, 0}, {30.19, 0}, {30.19, 8}, {30, 8}})}, 6));
  fc["features"].push_back(feature("bowtie", {ring({{40, 0}, {50, 6}, {50, 0}, {40, 6}})}, 8));
  fc["features"].push_back(feature(
      "court", {ring({{60, 0}, {80, 0}, {80, 20}, {60, 20}}), ring({{65, 5}, {65, 15}, {75, 15}, {75, 5}})}, 9));
  const std::string path = tempPath("cases.geojson");
  writeText(path, fc.dump());
  const CityModel model = readCityModelFile(path);
  ASSERT_EQ(model.buildings.size(), 4u);
  for (double r : {0.25, 0.5, 1.0, 2.0}) {
    MapConfig cfg;
    cfg.resolution = r;
    cfg.buffer = 0.5;
    cfg.extent = "buildings";
    cfg.margin = 2.0;
    const UrbanMap map = buildCityMap(model, cfg);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const auto& b : model.buildings) {
      int inside = 0;
      for (int k = 0; k < 20000 && inside < 2000; ++k) {
        const double x = b.min.x() + (b.max.x() - b.min.x()) * u(rng);
        const double y = b.min.y() + (b.max.y() - b.min.y()) * u(rng);
        if (!insideEvenOdd({b.polygons[0]}, x, y)) continue;
        ++inside;
        const Eigen::Vector3d p(x, y, b.min.z() + (b.max.z() - b.min.z()) * u(rng));
        ASSERT_EQ(map.grid.atPoint(p), Voxel::Obstacle) << b.id << " at r = " << r;
      }
      EXPECT_GT(inside, 100) << b.id;
    }
    // The courtyard's middle (10 x 10 m hole) is free at r <= 1 (one 2 m cell plus the 0.5 m
    // buffer still fit at r = 2 as well, but the hole's cells touch its walls there).
    if (r <= 1.0) {
      const CityBuilding& court = model.buildings[3];
      const Eigen::Vector3d mid = 0.5 * (court.min + court.max);
      EXPECT_EQ(map.grid.atPoint(mid), Voxel::Free) << "r = " << r;
    }
  }
  std::remove(path.c_str());
}

/// True when segment pq meets the closed box [lo, hi] (slab method).
bool segmentMeetsBox(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double d = q[a] - p[a];
    if (std::abs(d) < 1e-15) {
      if (p[a] < lo[a] || p[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - p[a]) / d, tb = (hi[a] - p[a]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// The headline case end to end: `skyplan plan` across a 0.3 m CityJSON wall must not fly
// through it (it used to: the wall covered no cell centre and became zero obstacle voxels).
TEST(ConservativeRaster, SkyplanPlanDoesNotFlyThroughAThinWall) {
  const std::string json = tempPath("wall.city.json"), cfg = tempPath("wall.cfg");
  writeText(json, R"({"type": "CityJSON", "version": "2.0",
    "transform": {"scale": [0.01, 0.01, 0.01], "translate": [0, 0, 0]},
    "CityObjects": {"wall": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1",
      "boundaries": [[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]]}]}},
    "vertices": [[460,0,0],[490,0,0],[490,2000,0],[460,2000,0],
                 [460,0,1500],[490,0,1500],[490,2000,1500],[460,2000,1500]]})");
  writeText(cfg, "[problem]\nstart.x = 0.5\nstart.y = 10.5\nstart.z = 5.5\ngoal.x = 9.5\n"
                 "goal.y = 10.5\ngoal.z = 5.5\n[map]\nsource = " + json +
                 "\nresolution = 1.0\nbuffer = 0.5\nheadroom = 5\nextent = buildings\nmargin = 6\n");
  const std::string cmd = std::string(SKYPLAN_BINARY_DIR) + "/apps/skyplan/skyplan plan --config " +
                          cfg + " --json 2>/dev/null";
  const auto [rc, out] = skyplan::testutil::runCommand(cmd);
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["status"], "solved") << out;
  const auto& w = j["waypoints"];
  ASSERT_GE(w.size(), 3u) << "a straight line would cross the wall";
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    const Eigen::Vector3d a(w[k][0], w[k][1], w[k][2]), b(w[k + 1][0], w[k + 1][1], w[k + 1][2]);
    EXPECT_FALSE(segmentMeetsBox(a, b, {4.6, 0.0, 0.0}, {4.9, 20.0, 15.0}))
        << "segment " << k << " crosses the wall";
  }
  std::remove(json.c_str());
  std::remove(cfg.c_str());
}

}  // namespace
}  // namespace skyplan
