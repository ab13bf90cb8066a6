#include "skyplan/io/MissionExport.h"

#include "skyplan/config/AtomicFile.h"
#include "skyplan/config/Numbers.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

namespace skyplan {

namespace {

// MAVLink numbers (common.xml): commands and frames the exports use.
constexpr int kCmdNavWaypoint = 16;
constexpr int kCmdNavLand = 21;
constexpr int kCmdNavTakeoff = 22;
constexpr int kCmdDoChangeSpeed = 178;
constexpr int kFrameGlobal = 0;             // altitude above mean sea level
constexpr int kFrameMission = 2;            // not a position (DO_ commands)
constexpr int kFrameGlobalRelativeAlt = 3;  // altitude above home
constexpr int kMavTypeQuadrotor = 2;
// QGroundControl's AltitudeMode (QGroundControlQmlGlobal::AltMode): 1 relative, 2 absolute.
constexpr int kQgcAltitudeRelative = 1;
constexpr int kQgcAltitudeAbsolute = 2;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Degrees to 1e-9 (0.1 mm on the ground), metres and m/s to 1 mm: the same figures in every format.
double roundDeg(double v) { return std::round(v * 1e9) / 1e9; }
double roundMetre(double v) { return std::round(v * 1e3) / 1e3; }
std::string deg(double v) { return formatTrimmed(v, 9); }
std::string metre(double v) { return formatTrimmed(v, 3); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string triple(const Eigen::Vector3d& v) {
  return "(" + formatNumber(v.x()) + ", " + formatNumber(v.y()) + ", " + formatNumber(v.z()) + ")";
}

[[noreturn]] void fail(const std::string& what, const std::string& message) {
  throw ExportError(what + ": " + message);
}

void checkGeo(const std::string& what, const std::string& item, double lat, double lon,
              const std::vector<std::pair<const char*, double>>& alts) {
  if (!std::isfinite(lat) || !std::isfinite(lon))
    fail(what, item + " has a non-finite latitude/longitude (" + formatNumber(lat) + ", " +
                   formatNumber(lon) + ")");
  if (std::abs(lat) > 90.0 || std::abs(lon) > 180.0)
    fail(what, item + " has latitude/longitude (" + formatNumber(lat, 10) + ", " +
                   formatNumber(lon, 10) + ") outside [-90, 90] x [-180, 180]");
  for (const auto& [name, v] : alts)
    if (!std::isfinite(v)) fail(what, item + " has a non-finite " + name + " (" + formatNumber(v) + ")");
}

// Checks what every format reads: waypoints, leg speeds, the speeds; and latitude/longitude where
// the format needs them.
void validate(const Mission& m, ExportFormat format, const std::string& what) {
  const std::size_t n = m.waypoints.size();
  if (n == 0) fail(what, "the mission has no waypoints");
  bool any_geo = false;
  for (std::size_t i = 0; i < n; ++i) {
    const MissionPoint& p = m.waypoints[i];
    const std::string item = "waypoint " + std::to_string(i);
    if (!p.map.allFinite()) fail(what, item + " has a non-finite map position " + triple(p.map));
    if (p.has_geo) {
      any_geo = true;
      checkGeo(what, item, p.lat, p.lon, {{"alt_amsl", p.alt_amsl}, {"alt_agl", p.alt_agl}});
    }
  }
  if (needsGeo(format)) {
    if (!any_geo)
      fail(what, missingGeoReason(format));
    for (std::size_t i = 0; i < n; ++i)
      if (!m.waypoints[i].has_geo)
        fail(what, "waypoint " + std::to_string(i) + " has no latitude/longitude (" +
                       extensionOf(format) + " needs them for every waypoint)");
  }
  if (!m.leg_speeds.empty() && m.leg_speeds.size() != n - 1)
    fail(what, std::to_string(m.leg_speeds.size()) + " leg speeds for " + std::to_string(n) +
                   " waypoints (need " + std::to_string(n - 1) + ", one a leg, or none)");
  for (std::size_t i = 0; i < m.leg_speeds.size(); ++i)
    if (!std::isfinite(m.leg_speeds[i]) || m.leg_speeds[i] <= 0.0)
      fail(what, "leg " + std::to_string(i) + " has speed " + formatNumber(m.leg_speeds[i]) +
                     " m/s (need a finite speed > 0)");
  if (!std::isfinite(m.default_speed) || m.default_speed <= 0.0)
    fail(what, "default speed " + formatNumber(m.default_speed) + " m/s (need a finite speed > 0)");
}

void validateSamples(const Mission& m, const std::string& what) {
  double last_t = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.samples.size(); ++i) {
    const MissionSample& s = m.samples[i];
    const std::string item = "trajectory sample " + std::to_string(i);
    if (!std::isfinite(s.t)) fail(what, item + " has a non-finite time (" + formatNumber(s.t) + ")");
    if (s.t < last_t)
      fail(what, item + " has time " + formatNumber(s.t, 10) + " s, before the previous sample's " +
                     formatNumber(last_t, 10) + " s");
    last_t = s.t;
    if (!s.map.allFinite()) fail(what, item + " has a non-finite map position " + triple(s.map));
    if (!s.velocity.allFinite())
      fail(what, item + " has a non-finite velocity " + triple(s.velocity));
    if (s.has_geo) checkGeo(what, item, s.lat, s.lon, {{"alt_amsl", s.alt_amsl}});
  }
}

void validateFences(const Mission& m, const std::string& what) {
  for (std::size_t i = 0; i < m.fences.size(); ++i) {
    const std::string item = "geofence polygon " + std::to_string(i);
    if (m.fences[i].ring.size() < 3)
      fail(what, item + " has " + std::to_string(m.fences[i].ring.size()) +
                     " vertices (need at least 3)");
    for (std::size_t k = 0; k < m.fences[i].ring.size(); ++k)
      checkGeo(what, item + " vertex " + std::to_string(k), m.fences[i].ring[k].first,
               m.fences[i].ring[k].second, {});
  }
}

// The home position: the ground below waypoint 0, above mean sea level.
double homeAmsl(const Mission& m) { return m.waypoints.front().alt_amsl - m.waypoints.front().alt_agl; }

// An altitude above mean sea level in the mission's reference.
double inReference(const Mission& m, double alt_amsl) {
  return m.altitude == MissionAltitude::Amsl ? alt_amsl : alt_amsl - homeAmsl(m);
}

// One MAVLink mission item, in the order the vehicle flies them.
struct Item {
  int command;
  int frame;
  double params[7];  // param1-4, latitude, longitude, altitude; NaN = "unset" (yaw)
  bool nav;          // has a position (QGroundControl adds Altitude/AltitudeMode)
};

// Takeoff at waypoint 0 to its altitude, a speed change before each leg whose speed differs from
// the one before (the first leg's always, when leg speeds are given), a waypoint for each further
// waypoint, and a landing at the last one's ground.
std::vector<Item> missionItems(const Mission& m) {
  const int frame = m.altitude == MissionAltitude::Amsl ? kFrameGlobal : kFrameGlobalRelativeAlt;
  std::vector<Item> items;
  auto nav = [&](int command, const MissionPoint& p, double alt_amsl) {
    items.push_back({command, frame,
                     {0, 0, 0, kNaN, roundDeg(p.lat), roundDeg(p.lon), roundMetre(inReference(m, alt_amsl))},
                     true});
  };
  auto speed = [&](std::size_t leg) {
    if (m.leg_speeds.empty()) return;
    if (leg > 0 && m.leg_speeds[leg] == m.leg_speeds[leg - 1]) return;
    // param1 1 = ground speed, param2 the speed, param3 -1 = throttle unchanged.
    items.push_back({kCmdDoChangeSpeed, kFrameMission, {1, roundMetre(m.leg_speeds[leg]), -1, 0, 0, 0, 0}, false});
  };
  const std::size_t n = m.waypoints.size();
  nav(kCmdNavTakeoff, m.waypoints[0], m.waypoints[0].alt_amsl);
  for (std::size_t i = 1; i < n; ++i) {
    speed(i - 1);
    nav(kCmdNavWaypoint, m.waypoints[i], m.waypoints[i].alt_amsl);
  }
  if (m.land) nav(kCmdNavLand, m.waypoints[n - 1], m.waypoints[n - 1].alt_amsl - m.waypoints[n - 1].alt_agl);
  return items;
}

nlohmann::json jsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string qgcPlan(const Mission& m) {
  const bool amsl = m.altitude == MissionAltitude::Amsl;
  nlohmann::json items = nlohmann::json::array();
  int jump_id = 1;
  for (const Item& it : missionItems(m)) {
    nlohmann::json j;
    j["type"] = "SimpleItem";
    j["autoContinue"] = true;
    j["command"] = it.command;
    j["doJumpId"] = jump_id++;
    j["frame"] = it.frame;
    j["params"] = nlohmann::json::array();
    for (double p : it.params) j["params"].push_back(jsonNumber(p));
    if (it.nav) {
      j["AMSLAltAboveTerrain"] = nullptr;
      j["Altitude"] = it.params[6];
      j["AltitudeMode"] = amsl ? kQgcAltitudeAbsolute : kQgcAltitudeRelative;
    }
    items.push_back(j);
  }
  const double speed = m.leg_speeds.empty() ? m.default_speed : m.leg_speeds.front();
  const MissionPoint& home = m.waypoints.front();
  nlohmann::json mission;
  mission["version"] = 2;
  mission["firmwareType"] = static_cast<int>(m.autopilot);
  mission["vehicleType"] = kMavTypeQuadrotor;
  mission["globalPlanAltitudeMode"] = amsl ? kQgcAltitudeAbsolute : kQgcAltitudeRelative;
  mission["cruiseSpeed"] = roundMetre(speed);
  mission["hoverSpeed"] = roundMetre(speed);
  mission["plannedHomePosition"] = {roundDeg(home.lat), roundDeg(home.lon), roundMetre(homeAmsl(m))};
  mission["items"] = items;

  nlohmann::json polygons = nlohmann::json::array();
  for (const FencePolygon& f : m.fences) {
    nlohmann::json ring = nlohmann::json::array();
    for (const auto& [lat, lon] : f.ring) ring.push_back({roundDeg(lat), roundDeg(lon)});
    polygons.push_back({{"inclusion", f.inclusion}, {"polygon", ring}, {"version", 1}});
  }
  nlohmann::json plan;
  plan["fileType"] = "Plan";
  plan["version"] = 1;
  plan["groundStation"] = "skyplan";
  plan["mission"] = mission;
  plan["geoFence"] = {{"circles", nlohmann::json::array()}, {"polygons", polygons}, {"version", 2}};
  plan["rallyPoints"] = {{"points", nlohmann::json::array()}, {"version", 2}};
  return plan.dump(4) + "\n";
}

std::string qgcWpl(const Mission& m) {
  std::ostringstream os;
  os << "QGC WPL 110\n";
  const MissionPoint& home = m.waypoints.front();
  // Item 0 is the home position (frame 0, AMSL; ArduPilot replaces it with the vehicle's own).
  os << "0\t1\t" << kFrameGlobal << '\t' << kCmdNavWaypoint << "\t0\t0\t0\t0\t" << deg(home.lat) << '\t'
     << deg(home.lon) << '\t' << metre(homeAmsl(m)) << "\t1\n";
  int seq = 1;
  for (const Item& it : missionItems(m)) {
    os << seq++ << "\t0\t" << it.frame << '\t' << it.command;
    // An unset yaw is 0 here: the text format's readers (Mission Planner among them) expect numbers.
    for (int k = 0; k < 4; ++k) os << '\t' << formatTrimmed(std::isfinite(it.params[k]) ? it.params[k] : 0.0, 6);
    os << '\t' << deg(it.params[4]) << '\t' << deg(it.params[5]) << '\t' << metre(it.params[6]) << "\t1\n";
  }
  return os.str();
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// The KML/GeoJSON description: the map's CRS and what the altitudes are.
std::string metadataText(const Mission& m, bool amsl) {
  std::string altitudes = amsl
                              ? "altitudes in metres above mean sea level"
                              : "altitudes in metres above the map's ground";
  if (amsl && !m.vertical_datum.empty())
    altitudes += " (" + m.vertical_datum + ")";
  return "skyplan route; map CRS " + (m.crs.empty() ? std::string("not given") : m.crs) + "; " +
         altitudes;
}

std::string kml(const Mission& m) {
  const bool amsl = m.altitude == MissionAltitude::Amsl;
  const std::string mode = amsl ? "absolute" : "relativeToGround";
  auto coord = [&](const MissionPoint& p) {
    return deg(p.lon) + "," + deg(p.lat) + "," + metre(amsl ? p.alt_amsl : p.alt_agl);
  };
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n"
     << "<name>" << xmlEscape(m.name.empty() ? "skyplan route" : m.name) << "</name>\n"
     << "<description>" << xmlEscape(metadataText(m, amsl)) << "</description>\n";
  if (m.waypoints.size() >= 2) {  // a KML LineString needs two or more coordinates
    os << "<Placemark>\n<name>route</name>\n<LineString>\n<altitudeMode>" << mode
       << "</altitudeMode>\n<coordinates>\n";
    for (const MissionPoint& p : m.waypoints) os << coord(p) << '\n';
    os << "</coordinates>\n</LineString>\n</Placemark>\n";
  }
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    os << "<Placemark>\n<name>waypoint " << i << "</name>\n<Point>\n<altitudeMode>" << mode
       << "</altitudeMode>\n<coordinates>" << coord(m.waypoints[i])
       << "</coordinates>\n</Point>\n</Placemark>\n";
  }
  os << "</Document>\n</kml>\n";
  return os.str();
}

std::string geoJson(const Mission& m) {
  auto position = [](const MissionPoint& p) {
    return nlohmann::json::array({roundDeg(p.lon), roundDeg(p.lat), roundMetre(p.alt_amsl)});
  };
  nlohmann::json features = nlohmann::json::array();
  if (m.waypoints.size() >= 2) {  // an RFC 7946 LineString needs two or more positions
    nlohmann::json line = nlohmann::json::array();
    for (const MissionPoint& p : m.waypoints) line.push_back(position(p));
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                        {"properties", {{"kind", "route"}, {"name", m.name}}}});
  }
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    const MissionPoint& p = m.waypoints[i];
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", position(p)}}},
                        {"properties",
                         {{"kind", "waypoint"},
                          {"index", i},
                          {"alt_amsl", roundMetre(p.alt_amsl)},
                          {"alt_agl", roundMetre(p.alt_agl)},
                          {"x", roundMetre(p.map.x())},
                          {"y", roundMetre(p.map.y())},
                          {"z", roundMetre(p.map.z())}}}});
  }
  nlohmann::json j;
  j["type"] = "FeatureCollection";
  j["name"] = m.name;
  // A foreign member (RFC 7946 section 6.1): the third coordinate is above mean sea level, not the
  // ellipsoidal height the RFC names, and the map's own CRS for the x/y/z properties.
  j["skyplan"] = {{"altitude", "metres above mean sea level"},
                  {"vertical_datum", m.vertical_datum},
                  {"map_crs", m.crs},
                  {"description", metadataText(m, true)}};
  j["features"] = features;
  return j.dump(2) + "\n";
}

std::string csv(const Mission& m) {
  std::ostringstream os;
  os << "t,x,y,z,lat,lon,alt,vx,vy,vz\n";
  auto geo = [](bool has, double lat, double lon, double alt) {
    return has ? deg(lat) + "," + deg(lon) + "," + metre(alt) : std::string(",,");
  };
  if (!m.samples.empty()) {
    for (const MissionSample& s : m.samples)
      os << formatTrimmed(s.t, 3) << ',' << metre(s.map.x()) << ',' << metre(s.map.y()) << ','
         << metre(s.map.z()) << ',' << geo(s.has_geo, s.lat, s.lon, s.alt_amsl) << ','
         << metre(s.velocity.x()) << ',' << metre(s.velocity.y()) << ',' << metre(s.velocity.z())
         << '\n';
  } else {
    // Without a trajectory: the waypoints, their time and velocity empty.
    for (const MissionPoint& p : m.waypoints)
      os << ',' << metre(p.map.x()) << ',' << metre(p.map.y()) << ',' << metre(p.map.z()) << ','
         << geo(p.has_geo, p.lat, p.lon, p.alt_amsl) << ",,,\n";
  }
  return os.str();
}

}  // namespace

std::optional<ExportFormat> exportFormatOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0) return std::nullopt;
  const std::string ext = lower(name.substr(dot));
  for (ExportFormat f : {ExportFormat::QgcPlan, ExportFormat::QgcWpl, ExportFormat::GeoJson,
                         ExportFormat::Kml, ExportFormat::Csv})
    if (ext == extensionOf(f)) return f;
  return std::nullopt;
}

bool needsGeo(ExportFormat format) { return format != ExportFormat::Csv; }

std::string extensionOf(ExportFormat format) {
  switch (format) {
    case ExportFormat::QgcPlan: return ".plan";
    case ExportFormat::QgcWpl: return ".waypoints";
    case ExportFormat::GeoJson: return ".geojson";
    case ExportFormat::Kml: return ".kml";
    case ExportFormat::Csv: return ".csv";
  }
  return "";
}

std::string knownExportExtensions() {
  return "the known extensions are .plan (QGroundControl), .waypoints (QGC WPL 110), .geojson, "
         ".kml, .csv";
}

std::string missingGeoReason(ExportFormat format) {
  return "the map has no CRS (set [map] crs = EPSG:NNNN and its origin): " + extensionOf(format) +
         " needs latitude/longitude; the metric formats need none: .csv";
}

std::string missionText(const Mission& mission, ExportFormat format, const std::string& what) {
  validate(mission, format, what);
  switch (format) {
    case ExportFormat::QgcPlan:
      validateFences(mission, what);
      return qgcPlan(mission);
    case ExportFormat::QgcWpl: return qgcWpl(mission);
    case ExportFormat::GeoJson: return geoJson(mission);
    case ExportFormat::Kml: return kml(mission);
    case ExportFormat::Csv:
      validateSamples(mission, what);
      return csv(mission);
  }
  fail(what, "unknown export format");
}

void writeMission(const Mission& mission, const std::string& path) {
  const std::optional<ExportFormat> format = exportFormatOf(path);
  if (!format) {
    const std::size_t slash = path.find_last_of('/');
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const std::size_t dot = name.find_last_of('.');
    fail(path, (dot == std::string::npos || dot == 0
                    ? std::string("no extension to tell the export format")
                    : "unknown export format '" + name.substr(dot) + "'") +
                   "; " + knownExportExtensions());
  }
  const std::string text = missionText(mission, *format, path);
  writeFileAtomically(path, text);
}

}  // namespace skyplan
