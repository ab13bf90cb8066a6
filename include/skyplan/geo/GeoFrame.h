#pragma once
/// \file GeoFrame.h
/// The link between a map's metric frame and the Earth: a coordinate reference system (CRS) that
/// the map's world coordinates are in, up to a constant offset, and the transform between them and
/// WGS84 latitude / longitude, done by PROJ.
///
/// World coordinates (the frame of UrbanMap, VoxelGrid::origin and every planned waypoint) are
/// CRS coordinates minus `offset`: crs = world + offset. A CityJSON map in RD New has offset zero;
/// a scan whose (0, 0, 0) is a surveyed point gives that point's CRS coordinates as the offset.
///
/// Only the horizontal part is transformed: latitude and longitude come from the CRS's horizontal
/// component (the first component of a compound CRS such as EPSG:7415 = RD New + NAP height), and
/// the altitude is the world z plus offset.z, a height in the CRS's own vertical datum (NAP for
/// EPSG:7415; what the map's [map] vertical_datum names for a 2D CRS). No geoid model is applied,
/// so the altitude is never silently moved to another datum.

#include <Eigen/Core>

#include <memory>
#include <stdexcept>
#include <string>

namespace skyplan {

/// A bad CRS or a point PROJ cannot transform; the message names the CRS and the point.
class GeoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A WGS84 position: latitude and longitude in degrees (north, east positive), altitude in metres
/// in the vertical datum of the frame it came from.
struct GeoPoint {
  double lat = 0.0;
  double lon = 0.0;
  double alt = 0.0;
};

/// A map's CRS and offset, and the transforms world <-> WGS84. Each GeoFrame owns its PROJ
/// context: one object must not be used by two threads at once (give each thread its own copy).
class GeoFrame {
 public:
  /// `crs` is anything PROJ accepts as a CRS: "EPSG:28992", a WKT string, or a PROJ string
  /// ("+proj=tmerc ..."; "+type=crs" is added when missing). Throws GeoError when PROJ does not
  /// know it, when it is geographic (degrees are not a metric frame), or when no transform to
  /// WGS84 exists.
  explicit GeoFrame(const std::string& crs, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero());
  /// The transverse Mercator frame centred on (lon0, lat0) on the WGS84 ellipsoid, scale 1: the
  /// local metric frame that GeoJSON maps are projected to.
  static GeoFrame localTransverseMercator(double lon0, double lat0);

  GeoFrame(const GeoFrame& other);
  GeoFrame& operator=(const GeoFrame& other);
  GeoFrame(GeoFrame&&) noexcept;
  GeoFrame& operator=(GeoFrame&&) noexcept;
  ~GeoFrame();

  /// WGS84 latitude / longitude of a world point; altitude = world.z + offset.z. Throws GeoError
  /// for a non-finite point or one outside the CRS's domain.
  GeoPoint toWgs84(const Eigen::Vector3d& world) const;
  /// The world point of a WGS84 position (the inverse of toWgs84). Throws GeoError as toWgs84.
  Eigen::Vector3d fromWgs84(const GeoPoint& geo) const;

  /// The name of the vertical datum the CRS itself declares: its vertical component's name less
  /// a trailing " height" ("NAP" for EPSG:7415, "EGM96" for EPSG:5773 in a compound), or ""
  /// when the CRS is 2D (then the map says which datum its heights are in).
  const std::string& verticalDatum() const;

  /// Largest deviation of the point scale from 1 (meridional or parallel) of the CRS's
  /// projection at a WGS84 position: how far a metre of the map is from a metre on the ground.
  /// Throws GeoError when PROJ cannot tell.
  double scaleError(double lat, double lon) const;

  /// The CRS as given (e.g. "EPSG:28992").
  const std::string& crs() const;
  /// PROJ's name of the CRS (e.g. "Amersfoort / RD New + NAP height").
  const std::string& name() const;
  const Eigen::Vector3d& offset() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The CRS names files use in the PROJ form: "https://www.opengis.net/def/crs/EPSG/0/7415",
/// "http://www.opengis.net/def/crs/EPSG/0/7415" (CityJSON 1.x / 2.0) and
/// "urn:ogc:def:crs:EPSG::7415" / "urn:ogc:def:crs:EPSG:0:7415" (CityJSON 0.x, GML) become
/// "EPSG:7415"; "epsg:7415" becomes "EPSG:7415"; anything else is returned as it is.
std::string canonicalCrsName(const std::string& crs);

}  // namespace skyplan
