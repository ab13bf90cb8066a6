// Scene files (docs/formats.md): the JSON a plan writes for planviz.
#include "skyplan/config/AtomicFile.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/io/SceneFile.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

using namespace skyplan;

TEST(SceneFile, WritesFormatWithBoxesPathAndFigures) {
  UrbanMap map;
  map.grid = VoxelGrid(10, 8, 4, 0.5, Eigen::Vector3d(1.0, 2.0, 0.0));
  map.grid.fillBox({3, 0, 0}, {4, 5, 2}, Voxel::Obstacle);
  map.description = "hand-made";
  map.config.buffer = 0.0;
  GridSearch search(map.grid);
  const Eigen::Vector3d s(1.3, 2.3, 0.3), t(5.7, 2.4, 0.2);
  const SearchResult r = search.plan(s, t);
  ASSERT_TRUE(r.solved());
  const std::string path = std::string(SKYPLAN_BINARY_DIR) + "/test_scene_file.json";
  writeScene(path, map, "hand.cfg", s, t, {scenePathFrom("improved_astar", r)});
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "skyplan-scene/1");
  EXPECT_EQ(j["map"]["config"], "hand.cfg");
  EXPECT_EQ(j["map"]["size"], nlohmann::json::array({10, 8, 4}));
  // The boxes' volume is the obstacle volume: 2 x 6 x 3 cells of 0.125 m^3.
  double vol = 0.0;
  for (const auto& b : j["map"]["obstacle_boxes"])
    vol += (b[3].get<double>() - b[0].get<double>()) * (b[4].get<double>() - b[1].get<double>()) *
           (b[5].get<double>() - b[2].get<double>());
  EXPECT_NEAR(vol, 36 * 0.125, 1e-12);
  ASSERT_EQ(j["paths"].size(), 1u);
  const auto& p = j["paths"][0];
  EXPECT_EQ(p["status"], "solved");
  EXPECT_EQ(p["waypoints"].size(), r.waypoints.size());
  EXPECT_EQ(p["waypoints"][0], nlohmann::json::array({s.x(), s.y(), s.z()}));
  EXPECT_DOUBLE_EQ(p["figures"]["length"].get<double>(), r.metrics.length);
  EXPECT_EQ(p["figures"]["path_nodes"].get<std::size_t>(), r.metrics.path_nodes);
  EXPECT_TRUE(p["figures"]["min_clearance"].is_null());  // no DistanceField given: infinite
  std::remove(path.c_str());
}

TEST(SceneFile, UnwritablePathThrowsOutputError) {
  UrbanMap map;
  map.grid = VoxelGrid(2, 2, 2, 1.0);
  EXPECT_THROW(writeScene("/nonexistent-dir/x/scene.json", map, "", {0.5, 0.5, 0.5},
                          {1.5, 1.5, 1.5}, {}),
               OutputError);
}
