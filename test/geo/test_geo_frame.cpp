// GeoFrame: world <-> WGS84 through PROJ. Known points of RD New and UTM, the round trip to 1 mm
// on random points of several CRSs, offsets, compound CRSs, and every refusal.
#include "skyplan/geo/GeoFrame.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

using skyplan::GeoError;
using skyplan::GeoFrame;
using skyplan::GeoPoint;

namespace {

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const GeoError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GeoFrame, RdNewOriginIsAmersfoort) {
  // The RD New false origin (155000, 463000), the Amersfoort tower, is 52.15517440 N 5.38720621 E
  // in WGS84 (the reference point of the published RD <-> WGS84 approximation series; on the
  // Bessel ellipsoid of the RD definition it is 52.1561606 N 5.3876389 E). PROJ without the
  // RDNAPTRANS grid is within about a metre.
  const GeoFrame rd("EPSG:28992");
  const GeoPoint g = rd.toWgs84({155000.0, 463000.0, 12.5});
  EXPECT_NEAR(g.lat, 52.15517440, 2e-5);
  EXPECT_NEAR(g.lon, 5.38720621, 2e-5);
  EXPECT_DOUBLE_EQ(g.alt, 12.5);  // the height stays in the CRS's vertical datum
}

TEST(GeoFrame, CompoundCrsUsesItsHorizontalPart) {
  const GeoFrame rd("EPSG:28992"), rdnap("EPSG:7415");
  const GeoPoint a = rd.toWgs84({85000.0, 447000.0, 3.0});
  const GeoPoint b = rdnap.toWgs84({85000.0, 447000.0, 3.0});
  EXPECT_NEAR(a.lat, b.lat, 1e-9);
  EXPECT_NEAR(a.lon, b.lon, 1e-9);
  EXPECT_DOUBLE_EQ(b.alt, 3.0);
  EXPECT_NE(rdnap.name().find("NAP"), std::string::npos) << rdnap.name();
}

TEST(GeoFrame, UtmCentralMeridianAndEquator) {
  // UTM zone 31N: easting 500000 is the central meridian 3 E, northing 0 the equator.
  const GeoFrame utm("EPSG:32631");
  const GeoPoint g = utm.toWgs84({500000.0, 0.0, 0.0});
  EXPECT_NEAR(g.lat, 0.0, 1e-9);
  EXPECT_NEAR(g.lon, 3.0, 1e-9);
}

TEST(GeoFrame, LocalTransverseMercatorCentreIsItsOrigin) {
  const GeoFrame local = GeoFrame::localTransverseMercator(4.36, 52.01);
  const GeoPoint g = local.toWgs84({0.0, 0.0, 7.0});
  EXPECT_NEAR(g.lat, 52.01, 1e-10);
  EXPECT_NEAR(g.lon, 4.36, 1e-10);
  // 1 km north along the central meridian is about 1/111.25 of a degree of latitude at 52 N.
  const GeoPoint n = local.toWgs84({0.0, 1000.0, 0.0});
  EXPECT_NEAR(n.lon, 4.36, 1e-10);
  EXPECT_NEAR((n.lat - 52.01) * 111250.0, 1000.0, 5.0);
}

TEST(GeoFrame, OffsetShiftsTheWorldFrame) {
  // A scan whose (0, 0, 0) is the surveyed point (84000, 446000, -2) of RD New + NAP.
  const GeoFrame shifted("EPSG:7415", {84000.0, 446000.0, -2.0});
  const GeoFrame plain("EPSG:7415");
  const GeoPoint a = shifted.toWgs84({10.0, 20.0, 30.0});
  const GeoPoint b = plain.toWgs84({84010.0, 446020.0, 28.0});
  EXPECT_NEAR(a.lat, b.lat, 1e-12);
  EXPECT_NEAR(a.lon, b.lon, 1e-12);
  EXPECT_DOUBLE_EQ(a.alt, 28.0);
  const Eigen::Vector3d back = shifted.fromWgs84(a);
  EXPECT_LT((back - Eigen::Vector3d(10.0, 20.0, 30.0)).norm(), 1e-3);
}

TEST(GeoFrame, RoundTripIsExactToAMillimetreOnRandomPoints) {
  struct Case {
    std::string crs;
    Eigen::Vector3d lo, hi;
  };
  const Case cases[] = {
      {"EPSG:28992", {10000, 300000, -10}, {280000, 620000, 300}},   // RD New
      {"EPSG:7415", {80000, 440000, -5}, {90000, 450000, 200}},      // RD New + NAP (Delft)
      {"EPSG:32631", {200000, 5000000, 0}, {800000, 6000000, 500}},  // UTM 31N
      {"EPSG:3857", {-2e7, -1.5e7, 0}, {2e7, 1.5e7, 100}},           // web Mercator
      {"+proj=tmerc +lat_0=52.01 +lon_0=4.36 +k=1 +x_0=0 +y_0=0 +ellps=WGS84 +units=m",
       {-5000, -5000, 0}, {5000, 5000, 150}},
  };
  std::mt19937 rng(7);
  for (const Case& c : cases) {
    const GeoFrame frame(c.crs);
    double worst = 0.0;
    for (int n = 0; n < 2000; ++n) {
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a)
        p[a] = std::uniform_real_distribution<double>(c.lo[a], c.hi[a])(rng);
      const Eigen::Vector3d back = frame.fromWgs84(frame.toWgs84(p));
      worst = std::max(worst, (back - p).norm());
    }
    EXPECT_LT(worst, 1e-3) << c.crs;
  }
}

TEST(GeoFrame, CopiesAreIndependentAndEqual) {
  GeoFrame a("EPSG:28992", {1.0, 2.0, 3.0});
  const GeoFrame b = a;
  GeoFrame c("EPSG:32631");
  c = a;
  const GeoPoint ga = a.toWgs84({85000, 447000, 0}), gb = b.toWgs84({85000, 447000, 0}),
                 gc = c.toWgs84({85000, 447000, 0});
  EXPECT_EQ(ga.lat, gb.lat);
  EXPECT_EQ(ga.lon, gc.lon);
  EXPECT_EQ(c.crs(), "EPSG:28992");
  EXPECT_EQ(c.offset(), Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(GeoFrame, RefusesWhatIsNotAMetricCrs) {
  EXPECT_NE(errorOf([] { GeoFrame("EPSG:999999"); }).find("EPSG:999999"), std::string::npos);
  EXPECT_NE(errorOf([] { GeoFrame("not a crs"); }).find("'not a crs' is not usable"),
            std::string::npos);
  EXPECT_NE(errorOf([] { GeoFrame("EPSG:4326"); }).find("not a projected CRS"), std::string::npos);
  EXPECT_NE(errorOf([] { GeoFrame("EPSG:4979"); }).find("not a projected CRS"), std::string::npos);
  EXPECT_NE(errorOf([] { GeoFrame("EPSG:28992", {0.0, NAN, 0.0}); }).find("offset is not finite"),
            std::string::npos);
  EXPECT_NE(errorOf([] { GeoFrame::localTransverseMercator(200.0, 0.0); }).find("longitude"),
            std::string::npos);
}

TEST(GeoFrame, RefusesBadPoints) {
  const GeoFrame rd("EPSG:28992");
  EXPECT_NE(errorOf([&] { rd.toWgs84({NAN, 0.0, 0.0}); }).find("non-finite"), std::string::npos);
  EXPECT_NE(errorOf([&] { rd.fromWgs84({91.0, 5.0, 0.0}); }).find("not a WGS84 position"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { rd.fromWgs84({52.0, 5.0, INFINITY}); }).find("not a WGS84 position"),
            std::string::npos);
}
