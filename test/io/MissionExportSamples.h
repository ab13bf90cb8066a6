#pragma once
// Missions for the export tests (test_mission_export and export_mission_fixtures, whose files
// test_mission_readers.py reads with pymavlink, geojson, fastkml and the standard library).
#include "skyplan/io/MissionExport.h"

#include <random>
#include <string>

namespace skyplan {
namespace testutil {

/// A point near Zurich (47.37 N, 8.54 E) `east`/`north` metres from the origin, `agl` metres above
/// a ground at `ground` metres AMSL (a small equirectangular offset: the exports do not convert).
inline MissionPoint geoPoint(double east, double north, double agl, double ground = 408.0) {
  MissionPoint p;
  p.map = Eigen::Vector3d(east, north, agl);
  p.has_geo = true;
  p.lat = 47.3769 + north / 111195.0;
  p.lon = 8.5417 + east / (111195.0 * 0.677);
  p.alt_amsl = ground + agl;
  p.alt_agl = agl;
  return p;
}

/// A five-waypoint mission with leg speeds (one change back to an earlier speed, one repeated),
/// a trajectory, two geofences, AMSL altitudes and a name that needs XML escaping.
inline Mission sampleMission() {
  Mission m;
  m.name = "Route <A & B>";
  m.crs = "EPSG:2056";
  m.vertical_datum = "EGM96";
  m.altitude = MissionAltitude::Amsl;
  m.waypoints = {geoPoint(0, 0, 2.0), geoPoint(40, 0, 30.0, 410.0), geoPoint(40, 60, 35.5, 411.25),
                 geoPoint(100, 80, 35.5, 409.0), geoPoint(120, 80, 3.0, 407.5)};
  m.leg_speeds = {5.0, 5.0, 8.25, 5.0};
  for (int i = 0; i <= 20; ++i) {
    MissionSample s;
    s.t = 0.5 * i;
    s.map = Eigen::Vector3d(6.0 * i, 0.25 * i, 2.0 + i);
    s.velocity = Eigen::Vector3d(12.0, 0.5, 2.0);
    s.has_geo = true;
    s.lat = 47.3769 + s.map.y() / 111195.0;
    s.lon = 8.5417 + s.map.x() / (111195.0 * 0.677);
    s.alt_amsl = 408.0 + s.map.z();
    m.samples.push_back(s);
  }
  FencePolygon in;
  in.ring = {{47.3760, 8.5400}, {47.3790, 8.5400}, {47.3790, 8.5440}, {47.3760, 8.5440}};
  FencePolygon out;
  out.inclusion = false;
  out.ring = {{47.3772, 8.5420}, {47.3774, 8.5420}, {47.3774, 8.5423}};
  m.fences = {in, out};
  return m;
}

/// A random mission: 1-12 waypoints anywhere on Earth (|lat| <= 80), speeds or none, either
/// altitude reference and autopilot, a trajectory or none.
inline Mission randomMission(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Mission m;
  m.name = "random";
  m.crs = "EPSG:4326";
  m.altitude = u(rng) < 0.5 ? MissionAltitude::Amsl : MissionAltitude::Home;
  m.autopilot = u(rng) < 0.33 ? Autopilot::Px4 : (u(rng) < 0.5 ? Autopilot::ArduPilot : Autopilot::Generic);
  m.land = u(rng) < 0.8;
  const int n = 1 + static_cast<int>(u(rng) * 12);
  for (int i = 0; i < n; ++i) {
    MissionPoint p;
    p.map = Eigen::Vector3d(u(rng) * 2000 - 1000, u(rng) * 2000 - 1000, u(rng) * 120);
    p.has_geo = true;
    p.lat = u(rng) * 160 - 80;
    p.lon = u(rng) * 360 - 180;
    p.alt_agl = p.map.z();
    p.alt_amsl = u(rng) * 3000 - 400 + p.alt_agl;
    m.waypoints.push_back(p);
  }
  if (n > 1 && u(rng) < 0.7)
    for (int i = 0; i + 1 < n; ++i) m.leg_speeds.push_back(u(rng) < 0.3 && i > 0 ? m.leg_speeds.back() : 0.5 + u(rng) * 15);
  if (u(rng) < 0.5) {
    double t = 0.0;
    for (int i = 0; i < 1 + static_cast<int>(u(rng) * 30); ++i) {
      MissionSample s;
      t += u(rng);
      s.t = t;
      s.map = Eigen::Vector3d(u(rng) * 100, u(rng) * 100, u(rng) * 100);
      s.velocity = Eigen::Vector3d(u(rng) * 10 - 5, u(rng) * 10 - 5, u(rng) * 4 - 2);
      s.has_geo = true;
      s.lat = u(rng) * 160 - 80;
      s.lon = u(rng) * 360 - 180;
      s.alt_amsl = u(rng) * 1000;
      m.samples.push_back(s);
    }
  }
  return m;
}

/// The sample mission on a map without a CRS: map coordinates only.
inline Mission metricMission() {
  Mission m = sampleMission();
  for (MissionPoint& p : m.waypoints) p.has_geo = false;
  for (MissionSample& s : m.samples) s.has_geo = false;
  m.fences.clear();
  return m;
}

}  // namespace testutil
}  // namespace skyplan
