// The map-source layer: which kind a map.source is, that parseMapConfig accepts exactly the
// sources of a known kind, and that buildMap sends each kind to its own reader.
#include "skyplan/source/MapSource.h"

#include "skyplan/map/UrbanMap.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

using skyplan::ConfigError;
using skyplan::ConfigFile;
using skyplan::MapSourceKind;

namespace {

std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }

/// The MapError of building `source` (a missing file), or "" when it builds.
std::string buildError(const std::string& source) {
  try {
    skyplan::buildMap(skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = " + source + "\n", "t.cfg")));
  } catch (const skyplan::MapError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MapSource, KindByNameCaseInsensitive) {
  EXPECT_EQ(skyplan::mapSourceKind("generate"), MapSourceKind::Generate);
  EXPECT_EQ(skyplan::mapSourceKind("Generate"), MapSourceKind::Generate);
  EXPECT_EQ(skyplan::mapSourceKind("a/b.bt"), MapSourceKind::OctoMap);
  EXPECT_EQ(skyplan::mapSourceKind("B.OT"), MapSourceKind::OctoMap);
  EXPECT_EQ(skyplan::mapSourceKind("x.3dmap"), MapSourceKind::MovingAi3D);
  EXPECT_EQ(skyplan::mapSourceKind("x.3DMAP"), MapSourceKind::MovingAi3D);
  EXPECT_EQ(skyplan::mapSourceKind("x.map"), MapSourceKind::MovingAi2D);
  EXPECT_EQ(skyplan::mapSourceKind("x.json"), MapSourceKind::CityJson);
  EXPECT_EQ(skyplan::mapSourceKind("x.city.json"), MapSourceKind::CityJson);
  EXPECT_EQ(skyplan::mapSourceKind("x.GeoJSON"), MapSourceKind::GeoJson);
  for (const char* s : {"", "generated", "x.cfg", "x.bt.txt", "x.dmap", "map", "json", "x.ply"})
    EXPECT_EQ(skyplan::mapSourceKind(s), std::nullopt) << s;
  // A file is never the generator.
  EXPECT_EQ(skyplan::mapFileKind("generate"), std::nullopt);
  EXPECT_EQ(skyplan::mapFileKind("/d/m.bt"), MapSourceKind::OctoMap);
  EXPECT_TRUE(skyplan::isCityModelKind(MapSourceKind::CityJson));
  EXPECT_TRUE(skyplan::isCityModelKind(MapSourceKind::GeoJson));
  for (MapSourceKind k : {MapSourceKind::Generate, MapSourceKind::OctoMap, MapSourceKind::MovingAi3D,
                          MapSourceKind::MovingAi2D})
    EXPECT_FALSE(skyplan::isCityModelKind(k));
}

TEST(MapSource, ConfigAcceptsExactlyTheKnownKinds) {
  const std::vector<std::string> names = {"generate", "GENERATE", "m.bt", "m.ot", "m.3dmap", "m.map",
                                          "m.json", "m.city.json", "m.geojson", "m.GEOJSON",
                                          "m.cfg", "m.txt", "m.bt~", "generated", "m.3ds", "m.jsonl"};
  for (const std::string& n : names) {
    SCOPED_TRACE(n);
    bool accepted = true;
    try {
      skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = " + n + "\n", "t.cfg"));
    } catch (const ConfigError& e) {
      accepted = false;
      EXPECT_EQ(e.line(), 2) << e.what();
    }
    EXPECT_EQ(accepted, skyplan::mapSourceKind(n).has_value());
  }
}

TEST(MapSource, EachKindGoesToItsReader) {
  // A missing file of each kind is refused by that kind's reader, which names what it reads.
  EXPECT_NE(buildError("/nonexistent/m.bt").find("OctoMap file"), std::string::npos);
  EXPECT_NE(buildError("/nonexistent/m.3dmap").find("Moving AI .3dmap map"), std::string::npos);
  EXPECT_NE(buildError("/nonexistent/m.map").find("Moving AI .map map"), std::string::npos);
  EXPECT_NE(buildError("/nonexistent/m.json").find("city model file"), std::string::npos);
  EXPECT_NE(buildError("/nonexistent/m.geojson").find("city model file"), std::string::npos);
  // Real files of each kind build, each with its reader's description.
  const auto build = [](const std::string& file) {
    return skyplan::buildMap(skyplan::parseMapConfig(ConfigFile::parse("[map]\nsource = " + file + "\n", data("x.cfg"))));
  };
  const auto gen = skyplan::buildMap(skyplan::parseMapConfig(ConfigFile::parse("[map]\nsize = 8 8 4\n", "t.cfg")));
  EXPECT_EQ(gen.description.rfind("generated 8x8x4", 0), 0u) << gen.description;
  const auto movingAi = build("Simple.3dmap");
  EXPECT_NE(movingAi.description.find("1 m cells"), std::string::npos) << movingAi.description;
  EXPECT_TRUE(movingAi.buildings.empty());
  const auto octo = build("geb079.bt");
  EXPECT_NE(octo.description.find("geb079.bt"), std::string::npos) << octo.description;
  EXPECT_TRUE(octo.buildings.empty());
  const auto city = build("delft.json");
  EXPECT_FALSE(city.buildings.empty());
}
