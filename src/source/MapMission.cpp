#include "skyplan/source/MapMission.h"

#include "skyplan/source/MapGeo.h"

#include <optional>
#include <stdexcept>

namespace skyplan {

Mission missionOf(const UrbanMap& map, const std::vector<Eigen::Vector3d>& waypoints,
                  const Trajectory* trajectory, MissionAltitude altitude, const std::string& name) {
  if (waypoints.empty()) throw std::invalid_argument("a mission needs at least one waypoint");
  const std::optional<GeoFrame> frame = mapGeoFrame(map);
  Mission m;
  m.name = name;
  m.altitude = altitude;
  m.crs = map.georef.crs;
  m.vertical_datum = map.georef.vertical_datum;
  for (const Eigen::Vector3d& w : waypoints) {
    MissionPoint p;
    p.map = w;
    if (frame) {
      const GeoWaypoint g = toGeoWaypoint(*frame, map.georef, w);
      p.has_geo = true;
      p.lat = g.lat;
      p.lon = g.lon;
      p.alt_amsl = g.alt_amsl;
      p.alt_agl = g.alt_agl;
    }
    m.waypoints.push_back(p);
  }
  if (trajectory != nullptr) {
    // Leg speeds per leg of the exported waypoints: the trajectory's legs are those of its input,
    // which must be these waypoints.
    if (trajectory->leg_speeds.size() + 1 == waypoints.size()) m.leg_speeds = trajectory->leg_speeds;
    for (const TrajectorySample& s : trajectory->samples) {
      MissionSample ms;
      ms.t = s.t;
      ms.map = s.position;
      ms.velocity = s.velocity;
      if (frame) {
        const GeoWaypoint g = toGeoWaypoint(*frame, map.georef, s.position);
        ms.has_geo = true;
        ms.lat = g.lat;
        ms.lon = g.lon;
        ms.alt_amsl = g.alt_amsl;
      }
      m.samples.push_back(ms);
    }
  }
  if (frame) {
    for (const Geofence& f : map.geofences) {
      FencePolygon poly;
      poly.inclusion = false;  // no-fly zones
      if (f.frame == GeofenceFrame::Wgs84) {
        // The outline as the operator wrote it (the world ring is its densified projection).
        for (const Eigen::Vector2d& v : f.polygon) poly.ring.emplace_back(v.x(), v.y());
      } else {
        for (const Eigen::Vector2d& v : f.ring) {
          const GeoPoint g = frame->toWgs84(Eigen::Vector3d(v.x(), v.y(), 0.0));
          poly.ring.emplace_back(g.lat, g.lon);
        }
      }
      if (poly.ring.size() > 1 && poly.ring.front() == poly.ring.back()) poly.ring.pop_back();
      if (poly.ring.size() >= 3) m.fences.push_back(std::move(poly));
    }
  }
  return m;
}

}  // namespace skyplan
