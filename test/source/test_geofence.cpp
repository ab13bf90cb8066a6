// Geofences and altitude limits (skyplan/source/Geofence.h): the config syntax and its errors,
// the conservative rasterisation against an exact Boost.Geometry check on random polygons, and
// routes of the search on random fenced maps checked against the fence prisms themselves.
#include "skyplan/source/Geofence.h"

#include "common/GeofenceCheck.h"
#include "common/TestUtil.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapSource.h"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace skyplan;
using testutil::expectThrowWith;
using testutil::segmentEntersPrism;

namespace {

namespace bg = boost::geometry;
using Pt = bg::model::d2::point_xy<double>;
using Poly = bg::model::polygon<Pt>;
using Box = bg::model::box<Pt>;

Poly toPoly(const std::vector<Eigen::Vector2d>& ring) {
  Poly p;
  for (const auto& v : ring) p.outer().emplace_back(v.x(), v.y());
  bg::correct(p);
  return p;
}

MapConfig parse(const std::string& text) {
  return parseMapConfig(ConfigFile::parse(text, "f.cfg"));
}

/// A random simple polygon around (cx, cy): convex (points on a circle) or star-shaped concave
/// (random radii), vertices in angle order.
std::vector<Eigen::Vector2d> randomPolygon(std::mt19937& rng, double cx, double cy, double rmax,
                                           bool convex) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 3 + int(u(rng) * 9);
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(u(rng) * 2 * M_PI);
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](double a, double b) { return b - a < 1e-3; }),
               angles.end());
  std::vector<Eigen::Vector2d> out;
  const double r0 = rmax * (0.3 + 0.7 * u(rng));
  for (double a : angles) {
    const double r = convex ? r0 : rmax * (0.2 + 0.8 * u(rng));
    out.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return out;
}

/// An empty map (all free) for rasterisation checks.
UrbanMap emptyMap(int nx, int ny, int nz, double r, const Eigen::Vector3d& origin, double buffer) {
  UrbanMap m;
  m.grid = VoxelGrid(nx, ny, nz, r, origin, Voxel::Free);
  m.config.buffer = buffer;
  m.description = "test map";
  return m;
}

Geofence sourceFence(const std::string& name, const std::vector<Eigen::Vector2d>& poly) {
  Geofence f;
  f.name = name;
  f.file = "t.cfg";
  f.line = 1;
  f.frame = GeofenceFrame::Source;
  f.polygon = poly;
  return f;
}

}  // namespace

TEST(Geofence, ParsesFencesAndAirspace) {
  const MapConfig m = parse(
      "[map]\nsource = generate\n"
      "[geofence.tower]\nframe = map\npolygon = 10 10, 20 10, 20 20, 10 20, 10 10\nceiling = 12\n"
      "[geofence.Park]\npolygon = 52.0 4.3, 52.001 4.3, 52.001 4.301\nfloor = 5\nceiling = 60\n"
      "altitude = AMSL\nkind = exclusion\n"
      "[airspace]\nceiling = 120\nfloor = 2\n");
  ASSERT_EQ(m.geofences.size(), 2u);
  const Geofence& t = m.geofences[0];
  EXPECT_EQ(t.name, "tower");
  EXPECT_EQ(t.line, 3);
  EXPECT_EQ(t.frame, GeofenceFrame::Map);
  EXPECT_EQ(t.polygon.size(), 4u);  // the closing point is dropped
  EXPECT_FALSE(t.has_floor);
  EXPECT_TRUE(t.has_ceiling);
  EXPECT_EQ(t.ceiling, 12.0);
  const Geofence& p = m.geofences[1];
  EXPECT_EQ(p.name, "park");  // section names are case-insensitive
  EXPECT_EQ(p.frame, GeofenceFrame::Wgs84);
  EXPECT_EQ(p.altitude, AltitudeReference::Amsl);
  EXPECT_EQ(p.polygon.size(), 3u);  // implicitly closed
  EXPECT_EQ(p.polygon[0], Eigen::Vector2d(52.0, 4.3));
  EXPECT_TRUE(m.airspace.has_ceiling && m.airspace.has_floor);
  EXPECT_EQ(m.airspace.ceiling, 120.0);
  EXPECT_EQ(m.airspace.line, 13);
  // No warnings for the fence and airspace keys.
  const ConfigFile cfg = ConfigFile::parse(
      "[geofence.a]\nframe = map\npolygon = 0 0, 1 0, 0 1\n[airspace]\nceiling = 9\naltitude = agl\n", "w.cfg");
  EXPECT_TRUE(configWarnings(cfg).empty()) << configWarnings(cfg).front().text();
}

TEST(Geofence, BadFencesAreErrorsWithTheirLine) {
  const std::string head = "[map]\nsource = generate\n[geofence.z]\n";  // fence keys from line 4
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {"polygon = 0 0, 10 0\n", {"f.cfg:4:", "at least 3 distinct points, got 2"}},
      {"polygon = 0 0, 10 0, 0 0\n", {"f.cfg:4:", "at least 3 distinct points"}},
      {"polygon = 0 0, 10 10, 10 0, 0 10\n", {"f.cfg:4:", "crosses or touches itself"}},
      {"polygon = 0 0, 5 5, 10 10\n", {"f.cfg:4:", "enclose no area"}},
      {"polygon = 0 0, 10 0, 10 10, 5 0, 0 10\n", {"f.cfg:4:", "crosses or touches itself"}},
      {"polygon = 0 0, 10 0, 10 10, 12 10, 10 10, 0 10\n", {"f.cfg:4:", "itself"}},
      {"polygon = 0 0, 10 0, 10 nan\n", {"f.cfg:4:", "point 3", "finite"}},
      {"polygon = 0 0, 10 0 5, 10 10\n", {"f.cfg:4:", "point 2", "expected 'lat lon'"}},
      {"polygon = 0 0, 10 0, 10 10,\n", {"f.cfg:4:", "trailing ','"}},
      {"polygon = 91 4, 52 4, 52 5\n", {"f.cfg:4:", "latitude 91 is outside [-90, 90]"}},
      {"polygon = 52 4, 52 181, 53 5\n", {"f.cfg:4:", "longitude 181"}},
      {"frame = map\npolygon = 0 0, 10 0, 10 10\nfloor = 20\nceiling = 10\n", {"f.cfg:6:", "floor 20 m is not below its ceiling 10 m"}},
      {"frame = map\npolygon = 0 0, 10 0, 10 10\nfloor = 10\nceiling = 10\n", {"f.cfg:6:", "not below"}},
      {"frame = map\npolygon = 0 0, 10 0, 10 10\nceiling = inf\n", {"f.cfg:6:", "finite number of metres"}},
      {"frame = map\npolygon = 0 0, 10 0, 10 10\ncieling = 10\n", {"f.cfg:6:", "unknown key 'cieling' in [geofence.z]; did you mean 'ceiling'?"}},
      {"frame = mapp\n", {"f.cfg:4:", "expected 'wgs84'"}},
      {"frame = map\npolygon = 0 0, 10 0, 10 10\naltitude = msl\n", {"f.cfg:6:", "expected 'agl'"}},
      {"frame = map\npolygon = 0 0, 10 0, 10 10\nkind = inclusion\n", {"f.cfg:6:", "only 'exclusion'"}},
      {"frame = map\nceiling = 10\n", {"f.cfg:3:", "has no polygon"}},
  };
  for (const auto& [body, parts] : cases)
    expectThrowWith<ConfigError>([&] { parse(head + body); }, parts, body);
  expectThrowWith<ConfigError>([&] { parse("[geofence]\npolygon = 0 0, 1 0, 0 1\n"); },
                               {"f.cfg:1:", "needs a name"});
  expectThrowWith<ConfigError>([&] { parse("[geofense.x]\npolygon = 0 0, 1 0, 0 1\n"); },
                               {"f.cfg:1:", "did you mean [geofence.NAME]?"});
  expectThrowWith<ConfigError>([&] { parse("[geofence airport]\npolygon = 0 0, 1 0, 0 1\n"); },
                               {"f.cfg:1:", "did you mean [geofence.NAME]?"});
  expectThrowWith<ConfigError>([&] { parse("[air_space]\nceiling = 10\n"); },
                               {"f.cfg:1:", "did you mean [airspace]?"});
  expectThrowWith<ConfigError>([&] { parse("[airspace]\nceilng = 10\n"); },
                               {"f.cfg:2:", "did you mean 'ceiling'?"});
  expectThrowWith<ConfigError>([&] { parse("[airspace]\naltitude = agl\n"); },
                               {"f.cfg:1:", "neither ceiling nor floor"});
  expectThrowWith<ConfigError>([&] { parse("[airspace]\nfloor = 50\nceiling = 40\n"); },
                               {"f.cfg:2:", "floor 50 m is not below the ceiling 40 m"});
}

TEST(Geofence, BuildTimeErrors) {
  // A WGS84 fence or an AMSL altitude on a map without CRS, a fence outside the map, a band
  // without a free layer: ConfigError at the fence's line.
  const std::string map = "[map]\nsource = generate\nsize = 20 20 10\ndensity = 0\n";
  const auto build = [&](const std::string& text) { buildMap(parse(map + text)); };
  expectThrowWith<ConfigError>([&] { build("[geofence.w]\npolygon = 52 4, 52.1 4, 52.1 4.1\n"); },
                               {"f.cfg:5:", "[geofence.w]: a WGS84 fence needs a georeferenced map", "frame = map"});
  expectThrowWith<ConfigError>(
      [&] { build("[geofence.w]\nframe = map\npolygon = 0 0, 5 0, 5 5\naltitude = amsl\nceiling = 3\n"); },
      {"f.cfg:9:", "altitude = amsl needs a georeferenced map"});
  expectThrowWith<ConfigError>([&] { build("[geofence.far]\nframe = map\npolygon = 30 0, 40 0, 40 10\n"); },
                               {"f.cfg:5:", "[geofence.far] lies entirely outside the map", "x [30, 40]", "x [0, 20]"});
  expectThrowWith<ConfigError>([&] { build("[geofence.high]\nframe = map\npolygon = 0 0, 5 0, 5 5\nfloor = 11\n"); },
                               {"f.cfg:5:", "entirely outside the map"});
  expectThrowWith<ConfigError>([&] { build("[airspace]\nceiling = 0.5\n"); },
                               {"f.cfg:5:", "leaves no layer of the map free"});
  // Partly outside: a warning, and the part inside is obstacle.
  const UrbanMap m = buildMap(parse(map + "[geofence.edge]\nframe = map\npolygon = -5 -5, 5 -5, 5 5, -5 5\n"));
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("f.cfg:5: [geofence.edge] extends beyond the map"), std::string::npos) << m.warnings[0];
  EXPECT_EQ(m.grid.at(0, 0, 9), Voxel::Obstacle);
  EXPECT_EQ(m.grid.at(4, 4, 0), Voxel::Obstacle);
  EXPECT_EQ(m.grid.at(5, 5, 0), Voxel::Obstacle);  // touches the corner (5, 5): conservative
  EXPECT_EQ(m.grid.at(6, 6, 0), Voxel::Buffer);    // the fence's one-metre buffer
  EXPECT_EQ(m.grid.at(8, 8, 0), Voxel::Free);
  EXPECT_NE(m.description.find("geofence edge: 360 cells"), std::string::npos) << m.description;
}

// Every cell whose box meets the prism is obstacle (exact check: Boost.Geometry on the cell's
// square, the z intervals overlapping); no obstacle cell lies away from the prism (empty map, no
// buffer); random convex and concave polygons, resolutions, origins and floors / ceilings.
TEST(Geofence, RasterisationIsConservativeOnRandomPolygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    const double r = 0.25 + u(rng) * 1.75;
    const Eigen::Vector3d origin(u(rng) * 200 - 100, u(rng) * 200 - 100, u(rng) * 10 - 5);
    const int nx = 10 + int(u(rng) * 30), ny = 10 + int(u(rng) * 30), nz = 4 + int(u(rng) * 10);
    const double buffer = trial % 3 == 0 ? 0.0 : u(rng) * 2.0;
    UrbanMap m = emptyMap(nx, ny, nz, r, origin, buffer);
    const double cx = origin.x() + u(rng) * nx * r, cy = origin.y() + u(rng) * ny * r;
    Geofence f = sourceFence("p", randomPolygon(rng, cx, cy, (0.2 + u(rng)) * nx * r * 0.4, trial % 2 == 0));
    if (u(rng) < 0.6) {
      f.has_floor = true;
      f.floor = u(rng) * nz * r * 0.5;
    }
    if (u(rng) < 0.6) {
      f.has_ceiling = true;
      f.ceiling = (f.has_floor ? f.floor : 0.0) + 0.1 + u(rng) * nz * r * 0.6;
    }
    m.georef.ground_z = origin.z();
    m.config.geofences = {f};
    applyGeofences(m);
    const Geofence& g = m.geofences[0];
    const Poly poly = toPoly(g.ring);
    std::size_t missing = 0, extra = 0, obstacles = 0, unbuffered = 0;
    for (int k = 0; k < nz; ++k) {
      const double z0 = origin.z() + k * r, z1 = z0 + r;
      const bool zIn = z1 > g.z_floor + 1e-9 * r && z0 < g.z_ceiling - 1e-9 * r;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const Box cell(Pt(origin.x() + i * r, origin.y() + j * r), Pt(origin.x() + (i + 1) * r, origin.y() + (j + 1) * r));
          const bool meets = zIn && bg::intersects(cell, poly);
          const bool obstacle = m.grid.at(i, j, k) == Voxel::Obstacle;
          obstacles += obstacle;
          if (meets && !obstacle) ++missing;
          if (obstacle && !meets && !(zIn && bg::distance(cell, poly) < 1e-6 * r)) ++extra;
          if (m.grid.at(i, j, k) == Voxel::Free) {
            // The buffer surrounds the fence: a free cell's centre is farther than its width.
            const Pt c(origin.x() + (i + 0.5) * r, origin.y() + (j + 0.5) * r);
            const double zc = z0 + 0.5 * r;
            const double dxy = bg::within(c, poly) ? 0.0 : bg::distance(c, poly);
            const double dz = std::max({0.0, g.z_floor - zc, zc - g.z_ceiling});
            if (!(std::hypot(dxy, dz) > buffer - 1e-9)) ++unbuffered;
          }
        }
    }
    EXPECT_EQ(missing, 0u) << "trial " << trial << ": cells meeting the prism left free";
    EXPECT_EQ(extra, 0u) << "trial " << trial << ": obstacle cells away from the prism";
    EXPECT_EQ(obstacles, g.cells) << "trial " << trial;
    EXPECT_EQ(unbuffered, 0u) << "trial " << trial << ": free cells within the buffer width of the prism";
  }
}

// A WGS84 fence (georeference set by hand, RD New around Delft) lands where the same polygon in
// the source frame does, its edges densified; AGL and AMSL altitudes follow the georeference.
TEST(Geofence, Wgs84FenceFollowsTheGeoreference) {
  UrbanMap m = emptyMap(60, 60, 20, 1.0, Eigen::Vector3d(0, 0, 0), 0.0);
  m.georef.crs = "EPSG:28992";
  m.georef.offset = Eigen::Vector3d(84000.0, 446000.0, -2.0);
  m.georef.ground_z = 1.0;
  const GeoFrame frame = *mapGeoFrame(m);
  const std::vector<Eigen::Vector2d> world{{10.3, 12.7}, {47.9, 9.2}, {40.1, 50.6}, {25.0, 30.0}, {12.2, 44.4}};
  Geofence w = sourceFence("w", {});
  w.frame = GeofenceFrame::Wgs84;
  for (const auto& p : world) {
    const GeoPoint g = frame.toWgs84(Eigen::Vector3d(p.x(), p.y(), 0.0));
    w.polygon.emplace_back(g.lat, g.lon);
  }
  w.has_ceiling = true;
  w.ceiling = 10.0;
  w.altitude = AltitudeReference::Amsl;
  m.config.geofences = {w};
  applyGeofences(m);
  const Geofence& g = m.geofences[0];
  EXPECT_NEAR(g.z_ceiling, 12.0, 1e-12);  // 10 m AMSL = world z 10 - offset z
  EXPECT_GT(g.ring.size(), 5u * 10u);     // densified, pieces of at most one cell
  for (std::size_t a = 0; a < world.size(); ++a) {
    bool found = false;
    for (const auto& p : g.ring) found = found || (p - world[a]).norm() < 1e-3;
    EXPECT_TRUE(found) << "vertex " << a;
  }
  UrbanMap s = emptyMap(60, 60, 20, 1.0, Eigen::Vector3d(0, 0, 0), 0.0);
  Geofence sf = sourceFence("s", world);
  sf.has_ceiling = true;
  sf.ceiling = 11.0;  // AGL: ground 1 + 11 = world z 12
  s.georef = m.georef;
  s.config.geofences = {sf};
  applyGeofences(s);
  EXPECT_NEAR(s.geofences[0].z_ceiling, 12.0, 1e-12);
  std::size_t differ = 0;
  for (std::size_t c = 0; c < m.grid.size(); ++c) differ += m.grid.at(c) != s.grid.at(c);
  EXPECT_LE(differ, 12u * 20u) << "the WGS84 fence differs from the source-frame one by more than a few columns";
  EXPECT_EQ(m.grid.at(11, 13, 11), Voxel::Obstacle);
  EXPECT_EQ(m.grid.at(11, 13, 12), Voxel::Free);
}

// Routes of the search (presets fast and paper) between random free points of random fenced
// maps never enter a fence prism (checked on the fences' polygons, not the grid) and never
// leave the airspace band.
TEST(Geofence, RoutesAvoidFencesAndStayInTheBand) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int solved = 0, planned = 0;
  for (int trial = 0; trial < 30; ++trial) {
    MapConfig c;
    c.nx = 40;
    c.ny = 40;
    c.nz = 14;
    c.density = 0.1;
    c.seed = 100 + trial;
    c.buffer = trial % 3 == 0 ? 0.0 : 1.0;
    c.height_min = 3;
    c.height_max = 10;
    const int fences = 1 + trial % 3;
    for (int n = 0; n < fences; ++n) {
      Geofence f = sourceFence("f" + std::to_string(n), randomPolygon(rng, 8 + u(rng) * 24, 8 + u(rng) * 24, 9, n % 2 == 0));
      if (u(rng) < 0.5) {
        f.has_ceiling = true;
        f.ceiling = 3 + u(rng) * 6;
      }
      if (u(rng) < 0.3) {
        f.has_floor = true;
        f.floor = 1 + u(rng) * 2;
        if (f.has_ceiling) f.ceiling += f.floor;
      }
      c.geofences.push_back(f);
    }
    c.airspace.line = 1;
    c.airspace.has_ceiling = true;
    c.airspace.ceiling = 8.5 + u(rng) * 4;
    if (trial % 2 == 0) {
      c.airspace.has_floor = true;
      c.airspace.floor = 1.0;
    }
    const UrbanMap m = buildMap(c);
    std::vector<Eigen::Vector3d> free;
    for (std::size_t idx = 0; idx < m.grid.size(); ++idx)
      if (m.grid.at(idx) == Voxel::Free) free.push_back(m.grid.cellCenter(m.grid.cellOf(idx)));
    ASSERT_FALSE(free.empty());
    GridSearch search(m.grid);
    for (int q = 0; q < 4; ++q) {
      const Eigen::Vector3d a = free[std::size_t(u(rng) * free.size())];
      const Eigen::Vector3d b = free[std::size_t(u(rng) * free.size())];
      for (const SearchParams& p : {SearchParams::fast(), SearchParams::paper()}) {
        const SearchResult res = search.plan(a, b, p);
        ++planned;
        if (!res.solved()) continue;
        ++solved;
        const auto& w = res.waypoints;
        for (const auto& pt : w) {
          EXPECT_LE(pt.z(), m.airspace.z_ceiling + 1e-9) << "trial " << trial;
          EXPECT_GE(pt.z(), m.airspace.z_floor - 1e-9) << "trial " << trial;
        }
        for (std::size_t s = 0; s + 1 < w.size(); ++s)
          for (const Geofence& f : m.geofences)
            EXPECT_FALSE(segmentEntersPrism(w[s], w[s + 1], f))
                << "trial " << trial << " query " << q << ": segment " << s << " enters " << f.name;
      }
    }
  }
  EXPECT_GT(solved, planned / 2) << "too few routes to test anything";
}

// A route that must cross a fence goes around it, or over it when the fence is lower than the
// airspace ceiling; a wall across the whole map up to the ceiling leaves no route.
TEST(Geofence, RoutesGoAroundOrOver) {
  const auto plan = [](const std::string& fence) {
    const std::string text = "[map]\nsource = generate\nsize = 60 20 12\ndensity = 0\nbuffer = 1\n"
                             "[airspace]\nceiling = 10\n" + fence;
    const UrbanMap m = buildMap(parse(text));
    GridSearch search(m.grid);
    return search.plan({5.5, 10.5, 1.5}, {55.5, 10.5, 1.5}, SearchParams::fast());
  };
  const auto maxOf = [](const SearchResult& r, int axis) {
    double v = -1e9;
    for (const auto& p : r.waypoints) v = std::max(v, p[axis]);
    return v;
  };
  const SearchResult open = plan("");
  ASSERT_TRUE(open.solved());
  EXPECT_LT(maxOf(open, 1), 11.0);  // straight along y = 10.5
  const SearchResult around = plan("[geofence.block]\nframe = map\npolygon = 28 -1, 32 -1, 32 15, 28 15\n");
  ASSERT_TRUE(around.solved()) << around.message;
  EXPECT_GT(maxOf(around, 1), 15.0);  // around its end at y = 15
  EXPECT_LE(maxOf(around, 2), 10.0);
  const SearchResult over = plan("[geofence.low]\nframe = map\npolygon = 28 -1, 32 -1, 32 21, 28 21\nceiling = 6\n");
  ASSERT_TRUE(over.solved()) << over.message;
  EXPECT_GT(maxOf(over, 2), 6.0);   // over it
  EXPECT_LE(maxOf(over, 2), 10.0);  // under the airspace ceiling
  const SearchResult none = plan("[geofence.wall]\nframe = map\npolygon = 28 -1, 32 -1, 32 21, 28 21\n");
  EXPECT_FALSE(none.solved());
}
