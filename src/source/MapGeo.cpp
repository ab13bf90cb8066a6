#include "skyplan/source/MapGeo.h"

namespace skyplan {

std::optional<GeoFrame> mapGeoFrame(const UrbanMap& map) {
  const MapGeoreference& g = map.georef;
  if (!g.georeferenced()) return std::nullopt;
  try {
    return GeoFrame(g.crs, g.offset);
  } catch (const GeoError& e) {
    throw GeoError((g.origin.empty() ? std::string("the map's CRS") : g.origin) + ": " + e.what());
  }
}

GeoWaypoint toGeoWaypoint(const GeoFrame& frame, const MapGeoreference& georef,
                          const Eigen::Vector3d& world) {
  const GeoPoint p = frame.toWgs84(world);
  return GeoWaypoint{p.lat, p.lon, p.alt, world.z() - georef.ground_z};
}

}  // namespace skyplan
