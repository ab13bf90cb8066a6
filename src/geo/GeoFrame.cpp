#include "skyplan/geo/GeoFrame.h"

#include <proj.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>

namespace skyplan {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(12) << v;
  return s.str();
}

/// A PROJ string names a conversion unless it says it is a CRS.
std::string asCrsDefinition(const std::string& crs) {
  const auto first = crs.find_first_not_of(" \t");
  if (first != std::string::npos && crs[first] == '+' && crs.find("+type=crs") == std::string::npos)
    return crs + " +type=crs";
  return crs;
}

std::string projError(PJ_CONTEXT* ctx) {
  const int err = proj_context_errno(ctx);
  const char* text = err != 0 ? proj_context_errno_string(ctx, err) : nullptr;
  return text != nullptr ? text : "unknown PROJ error";
}

}  // namespace

struct GeoFrame::Impl {
  std::string crs;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::string name;
  std::string vertical_datum;  ///< the compound CRS's vertical component, less " height"
  PJ_CONTEXT* ctx = nullptr;
  PJ* horizontal = nullptr;  ///< the projected CRS (a compound CRS's first component)
  PJ* to_wgs84 = nullptr;  ///< horizontal CRS -> EPSG:4326, normalised to (east, north), (lon, lat)

  Impl(const std::string& crs_in, const Eigen::Vector3d& offset_in) : crs(crs_in), offset(offset_in) {
    if (!offset.allFinite()) throw GeoError("CRS '" + crs + "': the offset is not finite");
    ctx = proj_context_create();
    if (ctx == nullptr) throw GeoError("PROJ: cannot create a context");
    proj_log_level(ctx, PJ_LOG_NONE);
    try {
      build();
    } catch (...) {
      release();
      throw;
    }
  }
  ~Impl() { release(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void release() {
    if (to_wgs84 != nullptr) proj_destroy(to_wgs84);
    if (horizontal != nullptr) proj_destroy(horizontal);
    if (ctx != nullptr) proj_context_destroy(ctx);
    to_wgs84 = nullptr;
    horizontal = nullptr;
    ctx = nullptr;
  }

  void build() {
    PJ* source = proj_create(ctx, asCrsDefinition(crs).c_str());
    if (source == nullptr || !proj_is_crs(source)) {
      const std::string why = source == nullptr ? projError(ctx) : "not a coordinate reference system";
      if (source != nullptr) proj_destroy(source);
      throw GeoError("CRS '" + crs + "' is not usable: " + why);
    }
    const char* pj_name = proj_get_name(source);
    name = pj_name != nullptr ? pj_name : crs;
    horizontal = source;
    if (proj_get_type(source) == PJ_TYPE_COMPOUND_CRS) {
      horizontal = proj_crs_get_sub_crs(ctx, source, 0);
      if (PJ* vertical = proj_crs_get_sub_crs(ctx, source, 1); vertical != nullptr) {
        const char* v = proj_get_name(vertical);
        vertical_datum = v != nullptr ? v : "";
        const std::string suffix = " height";
        if (vertical_datum.size() > suffix.size() &&
            vertical_datum.compare(vertical_datum.size() - suffix.size(), suffix.size(), suffix) == 0)
          vertical_datum.resize(vertical_datum.size() - suffix.size());
        proj_destroy(vertical);
      }
      proj_destroy(source);
      if (horizontal == nullptr)
        throw GeoError("CRS '" + crs + "': PROJ cannot split the compound CRS: " + projError(ctx));
    }
    const PJ_TYPE type = proj_get_type(horizontal);
    if (type == PJ_TYPE_GEOGRAPHIC_2D_CRS || type == PJ_TYPE_GEOGRAPHIC_3D_CRS ||
        type == PJ_TYPE_GEOCENTRIC_CRS) {
      throw GeoError("CRS '" + crs + "' (" + name +
                     ") is not a projected CRS: a map's frame must be in metres");
    }
    PJ* wgs84 = proj_create(ctx, "EPSG:4326");
    if (wgs84 == nullptr) {
      throw GeoError("PROJ cannot find EPSG:4326 (is proj.db installed?): " + projError(ctx));
    }
    PJ* op = proj_create_crs_to_crs_from_pj(ctx, horizontal, wgs84, nullptr, nullptr);
    proj_destroy(wgs84);
    if (op == nullptr)
      throw GeoError("CRS '" + crs + "': PROJ finds no transform to WGS84: " + projError(ctx));
    to_wgs84 = proj_normalize_for_visualization(ctx, op);
    proj_destroy(op);
    if (to_wgs84 == nullptr)
      throw GeoError("CRS '" + crs + "': PROJ cannot order the axes: " + projError(ctx));
  }

  Eigen::Vector2d trans(PJ_DIRECTION dir, double a, double b, const char* what) const {
    proj_errno_reset(to_wgs84);
    const PJ_COORD out = proj_trans(to_wgs84, dir, proj_coord(a, b, 0, 0));
    if (proj_errno(to_wgs84) != 0 || !std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) ||
        out.xy.x == HUGE_VAL || out.xy.y == HUGE_VAL)
      throw GeoError("CRS '" + crs + "': cannot transform " + what + " (" + fmt(a) + ", " +
                     fmt(b) + "): " + projError(ctx));
    return {out.xy.x, out.xy.y};
  }
};

GeoFrame::GeoFrame(const std::string& crs, const Eigen::Vector3d& offset)
    : impl_(std::make_unique<Impl>(crs, offset)) {}

GeoFrame GeoFrame::localTransverseMercator(double lon0, double lat0) {
  if (!std::isfinite(lon0) || !std::isfinite(lat0) || std::abs(lat0) > 90.0 || std::abs(lon0) > 180.0)
    throw GeoError("a local transverse Mercator frame needs a longitude in [-180, 180] and a "
                   "latitude in [-90, 90], not (" + fmt(lon0) + ", " + fmt(lat0) + ")");
  return GeoFrame("+proj=tmerc +lat_0=" + fmt(lat0) + " +lon_0=" + fmt(lon0) +
                  " +k=1 +x_0=0 +y_0=0 +ellps=WGS84 +units=m +type=crs");
}

GeoFrame::GeoFrame(const GeoFrame& other)
    : impl_(std::make_unique<Impl>(other.impl_->crs, other.impl_->offset)) {}
GeoFrame& GeoFrame::operator=(const GeoFrame& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(other.impl_->crs, other.impl_->offset);
  return *this;
}
GeoFrame::GeoFrame(GeoFrame&&) noexcept = default;
GeoFrame& GeoFrame::operator=(GeoFrame&&) noexcept = default;
GeoFrame::~GeoFrame() = default;

GeoPoint GeoFrame::toWgs84(const Eigen::Vector3d& world) const {
  if (!world.allFinite())
    throw GeoError("CRS '" + impl_->crs + "': cannot transform a non-finite point");
  const Eigen::Vector3d c = world + impl_->offset;
  const Eigen::Vector2d lonlat = impl_->trans(PJ_FWD, c.x(), c.y(), "the point");
  return GeoPoint{lonlat.y(), lonlat.x(), c.z()};
}

Eigen::Vector3d GeoFrame::fromWgs84(const GeoPoint& geo) const {
  if (!std::isfinite(geo.lat) || !std::isfinite(geo.lon) || !std::isfinite(geo.alt) ||
      std::abs(geo.lat) > 90.0 || std::abs(geo.lon) > 180.0)
    throw GeoError("not a WGS84 position: latitude " + fmt(geo.lat) + ", longitude " +
                   fmt(geo.lon) + ", altitude " + fmt(geo.alt) +
                   " (latitude in [-90, 90], longitude in [-180, 180] degrees)");
  const Eigen::Vector2d en = impl_->trans(PJ_INV, geo.lon, geo.lat, "the longitude/latitude");
  return Eigen::Vector3d(en.x(), en.y(), geo.alt) - impl_->offset;
}

const std::string& GeoFrame::verticalDatum() const { return impl_->vertical_datum; }

double GeoFrame::scaleError(double lat, double lon) const {
  // proj_factors takes a projected CRS and geographic radians (longitude, latitude) of its base
  // CRS; the base datum's shift from WGS84 (metres) does not change the scale in any figure
  // that matters here.
  proj_errno_reset(impl_->horizontal);
  const PJ_FACTORS f =
      proj_factors(impl_->horizontal, proj_coord(proj_torad(lon), proj_torad(lat), 0, 0));
  if (proj_errno(impl_->horizontal) != 0 || !std::isfinite(f.meridional_scale) ||
      !std::isfinite(f.parallel_scale))
    throw GeoError("CRS '" + impl_->crs + "': PROJ cannot give the scale at latitude " + fmt(lat) +
                   ", longitude " + fmt(lon) + ": " + projError(impl_->ctx));
  return std::max(std::abs(f.meridional_scale - 1.0), std::abs(f.parallel_scale - 1.0));
}

std::string canonicalCrsName(const std::string& crs) {
  std::string low;
  for (char c : crs) low += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto code = [&](const std::string& prefix) -> std::string {
    if (low.compare(0, prefix.size(), prefix) != 0) return "";
    const std::string rest = crs.substr(prefix.size());
    if (rest.empty() || rest.size() > 9 ||
        rest.find_first_not_of("0123456789") != std::string::npos)
      return "";
    return "EPSG:" + rest;
  };
  for (const char* prefix : {"https://www.opengis.net/def/crs/epsg/0/",
                             "http://www.opengis.net/def/crs/epsg/0/", "urn:ogc:def:crs:epsg::",
                             "urn:ogc:def:crs:epsg:0:", "epsg:"})
    if (std::string c = code(prefix); !c.empty()) return c;
  return crs;
}

const std::string& GeoFrame::crs() const { return impl_->crs; }
const std::string& GeoFrame::name() const { return impl_->name; }
const Eigen::Vector3d& GeoFrame::offset() const { return impl_->offset; }

}  // namespace skyplan
