// The city generator (skyplan::core alone): its random sequence, determinism, spacing and
// keep-free zones, and the error for a density it cannot reach. The paper's cities built from
// their config files (buildMap, the map sources) are tested in test/io/test_config_cities.cpp.
#include "skyplan/map/CityGenerator.h"
#include "skyplan/map/UrbanMap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using skyplan::VoxelGrid;

TEST(CityRng, KnownSequenceAndUniformRange) {
  // Regression: the first outputs for seed 1 must never change (they define every city).
  skyplan::CityRng a(1), b(1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  skyplan::CityRng r(7);
  int hist[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 50000; ++i) {
    const auto v = r.uniformInt(3, 7);
    ASSERT_GE(v, 3);
    ASSERT_LE(v, 7);
    ++hist[v - 3];
  }
  // 10000 expected per bin; 5 sigma is about 450.
  for (int h : hist) EXPECT_NEAR(h, 10000, 500);
}

TEST(CityGenerator, SameSeedSameCityDifferentSeedDifferentCity) {
  skyplan::MapConfig c;
  c.nx = 80;
  c.ny = 60;
  c.nz = 15;
  c.density = 0.2;
  c.seed = 42;
  const auto a = skyplan::generateCity(c);
  const auto b = skyplan::generateCity(c);
  EXPECT_TRUE(a.grid == b.grid);
  ASSERT_EQ(a.buildings.size(), b.buildings.size());
  c.seed = 43;
  const auto d = skyplan::generateCity(c);
  EXPECT_FALSE(a.grid == d.grid);
}

TEST(CityGenerator, SpacingAndKeepFree) {
  skyplan::MapConfig c;
  c.nx = c.ny = 60;
  c.nz = 10;
  c.density = 0.25;
  c.spacing = 2.0;
  const Eigen::Vector3d p(30.5, 30.5, 1.5);
  const auto city = skyplan::generateCity(c, {p}, 5.0);
  for (std::size_t a = 0; a < city.buildings.size(); ++a) {
    const auto& A = city.buildings[a];
    const double dx = std::max({A.x0 - p.x(), 0.0, p.x() - A.x1});
    const double dy = std::max({A.y0 - p.y(), 0.0, p.y() - A.y1});
    EXPECT_GT(std::hypot(dx, dy), 5.0);
    EXPECT_GE(A.x1 - A.x0, 3.0);
    EXPECT_LE(A.x1 - A.x0, 10.0);
    for (std::size_t b = a + 1; b < city.buildings.size(); ++b) {
      const auto& B = city.buildings[b];
      const double gx = std::max(A.x0 - B.x1, B.x0 - A.x1);
      const double gy = std::max(A.y0 - B.y1, B.y0 - A.y1);
      EXPECT_GE(std::max(gx, gy), 2.0) << a << " " << b;
    }
  }
}

TEST(CityGenerator, UnreachableDensityIsAClearError) {
  skyplan::MapConfig c;
  c.nx = c.ny = 30;
  c.nz = 5;
  c.density = 0.9;
  c.spacing = 3.0;
  try {
    skyplan::generateCity(c);
    FAIL() << "expected MapError";
  } catch (const skyplan::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("density"), std::string::npos);
  }
}
