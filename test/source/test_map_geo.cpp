// mapGeoFrame / toGeoWaypoint: a map's georeference as a transform.
#include "skyplan/source/MapGeo.h"

#include <gtest/gtest.h>

#include <string>

using namespace skyplan;

TEST(MapGeo, NoCrsNoFrame) {
  UrbanMap map;
  EXPECT_FALSE(mapGeoFrame(map).has_value());
}

TEST(MapGeo, FrameAndAltitudesFollowTheGeoreference) {
  UrbanMap map;
  map.georef.crs = "EPSG:7415";
  map.georef.offset = Eigen::Vector3d(84000.0, 446000.0, -1.5);
  map.georef.ground_z = 2.0;
  map.georef.vertical_datum = "NAP";
  const auto frame = mapGeoFrame(map);
  ASSERT_TRUE(frame.has_value());
  const Eigen::Vector3d p(12.0, 34.0, 40.0);
  const GeoWaypoint w = toGeoWaypoint(*frame, map.georef, p);
  EXPECT_DOUBLE_EQ(w.alt_amsl, 38.5);  // world z + offset z
  EXPECT_DOUBLE_EQ(w.alt_agl, 38.0);   // world z - ground z
  const Eigen::Vector3d back = frame->fromWgs84({w.lat, w.lon, w.alt_amsl});
  EXPECT_LT((back - p).norm(), 1e-3);
}

TEST(MapGeo, BadCrsNamesWhereItCameFrom) {
  UrbanMap map;
  map.georef.crs = "EPSG:4326";
  map.georef.origin = "city.cfg:3: [map] crs";
  try {
    mapGeoFrame(map);
    FAIL() << "a geographic CRS was accepted";
  } catch (const GeoError& e) {
    EXPECT_NE(std::string(e.what()).find("city.cfg:3: [map] crs: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a projected CRS"), std::string::npos) << e.what();
  }
}
