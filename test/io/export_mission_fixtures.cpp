// Writes missions in every export format into DIR, with DIR/expected.json holding their inputs,
// for test_mission_readers.py (pymavlink, geojson, fastkml, json, csv read them back). A mission
// without a CRS is exported to .csv only; its geographic exports must fail with ExportError.
#include "MissionExportSamples.h"

#include "skyplan/io/MissionExport.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace {

using namespace skyplan;

nlohmann::json describe(const Mission& m) {
  nlohmann::json j;
  j["reference"] = m.altitude == MissionAltitude::Amsl ? "amsl" : "home";
  j["autopilot"] = static_cast<int>(m.autopilot);
  j["land"] = m.land;
  j["default_speed"] = m.default_speed;
  j["leg_speeds"] = m.leg_speeds;
  j["name"] = m.name;
  j["vertical_datum"] = m.vertical_datum;
  j["crs"] = m.crs;
  j["waypoints"] = nlohmann::json::array();
  for (const MissionPoint& p : m.waypoints)
    j["waypoints"].push_back({{"has_geo", p.has_geo}, {"lat", p.lat}, {"lon", p.lon}, {"alt_amsl", p.alt_amsl},
                              {"alt_agl", p.alt_agl}, {"x", p.map.x()}, {"y", p.map.y()}, {"z", p.map.z()}});
  j["samples"] = nlohmann::json::array();
  for (const MissionSample& s : m.samples)
    j["samples"].push_back({s.t, s.map.x(), s.map.y(), s.map.z(), s.has_geo ? nlohmann::json(s.lat) : nlohmann::json(),
                            s.has_geo ? nlohmann::json(s.lon) : nlohmann::json(),
                            s.has_geo ? nlohmann::json(s.alt_amsl) : nlohmann::json(), s.velocity.x(),
                            s.velocity.y(), s.velocity.z()});
  j["fences"] = nlohmann::json::array();
  for (const FencePolygon& f : m.fences) j["fences"].push_back({{"inclusion", f.inclusion}, {"ring", f.ring}});
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: export_mission_fixtures DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<std::pair<std::string, Mission>> missions;
  missions.emplace_back("sample", testutil::sampleMission());
  Mission home = testutil::sampleMission();
  home.altitude = MissionAltitude::Home;
  home.autopilot = Autopilot::ArduPilot;
  home.leg_speeds.clear();
  home.samples.clear();
  missions.emplace_back("home", home);
  std::mt19937 rng(7);
  for (int i = 0; i < 6; ++i) missions.emplace_back("random" + std::to_string(i), testutil::randomMission(rng));
  missions.emplace_back("metric", testutil::metricMission());

  nlohmann::json expected;
  try {
    for (const auto& [name, m] : missions) {
      expected[name] = describe(m);
      for (const char* ext : {".plan", ".waypoints", ".geojson", ".kml", ".csv"}) {
        const std::string path = (dir / (name + ext)).string();
        const bool geo = m.waypoints.front().has_geo;
        if (geo || std::string(ext) == ".csv") {
          writeMission(m, path);
          continue;
        }
        try {
          writeMission(m, path);
          std::cerr << path << ": written for a mission without a CRS\n";
          return 1;
        } catch (const ExportError& e) {
          expected[name]["errors"][ext] = e.what();
        }
      }
    }
    std::ofstream(dir / "expected.json") << expected.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "export_mission_fixtures: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
