#include "skyplan/city/GeoJson.h"

#include "city/CityIo.h"
#include "skyplan/city/CityModelChecks.h"
#include "skyplan/config/Numbers.h"
#include "skyplan/geo/GeoFrame.h"

#include <proj.h>  // PROJ_VERSION_* for the description

// Boost.Geometry's validity check: its robustness code trips GCC's -Wmaybe-uninitialized at -O3
// (a false positive inside Boost); silenced for this header and its use below only.
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wmaybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

namespace skyplan {

using nlohmann::json;
using city_detail::fail;

namespace {

/// A footprint in lon/lat degrees before projection: rings[0] outer, then holes.
struct Footprint {
  std::string id;
  std::vector<std::vector<Eigen::Vector2d>> rings;
  double base = 0.0;    ///< min_height: the bottom of the prism above the ground
  double height = 0.0;  ///< the roof above the ground
};

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;

/// Boost.Geometry's reason why the footprint (lon/lat, after fixing orientation and closure) is
/// not a valid polygon, or "" when it is. Duplicate points and spikes are allowed.
std::string invalidReason(const Footprint& fp) {
  BgPolygon poly;
  for (std::size_t r = 0; r < fp.rings.size(); ++r) {
    auto& ring = r == 0 ? poly.outer() : (poly.inners().emplace_back(), poly.inners().back());
    for (const auto& p : fp.rings[r]) ring.emplace_back(p.x(), p.y());
  }
  bg::correct(poly);
  std::string message;
  if (bg::is_valid(poly, message)) return "";
  // A symmetric bow-tie has no signed area, so its first failure is the orientation; say that
  // it crosses itself too.
  bool crosses = false;
  try {
    crosses = bg::intersects(poly);
  } catch (const bg::exception&) {
  }
  if (crosses && message.find("self-intersections") == std::string::npos)
    message = "the rings cross themselves; " + message;
  return message;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// The metre and level properties of a footprint, in the order they are tried.
const char* const kHeightKeys[] = {"height", "building:height"};
const char* const kLevelKeys[] = {"building:levels", "levels"};
const char* const kBaseKeys[] = {"min_height", "building:min_height"};

/// The local transverse Mercator frame (skyplan/geo/GeoFrame.h) centred on (lon0, lat0), with
/// the file named in its errors.
GeoFrame localFrame(double lon0, double lat0, const std::string& name) {
  try {
    return GeoFrame::localTransverseMercator(lon0, lat0);
  } catch (const GeoError& e) {
    fail(name, std::string("PROJ: ") + e.what());
  }
}

class GeoJsonReader {
 public:
  GeoJsonReader(const std::string& name, const CityReadOptions& options)
      : name_(name), options_(options) {}

  CityModel read(const json& doc) {
    model_.source = name_;
    model_.format = "GeoJSON";
    if (!doc.is_object()) fail(name_, "not a GeoJSON file (the top level is not a JSON object)");
    checkCrs(doc);
    const auto type = doc.find("type");
    const std::string t = type != doc.end() && type->is_string() ? type->get<std::string>() : "";
    if (t == "FeatureCollection") {
      const auto features = doc.find("features");
      if (features == doc.end() || !features->is_array())
        fail(name_, "FeatureCollection without a \"features\" array");
      for (std::size_t i = 0; i < features->size(); ++i) readFeature((*features)[i], i);
    } else if (t == "Feature") {
      readFeature(doc, 0);
    } else {
      fail(name_, "not a GeoJSON FeatureCollection or Feature (\"type\": \"" + t + "\")");
    }
    reportMissingHeights();
    if (footprints_.empty())
      fail(name_, "no buildings: no Polygon or MultiPolygon feature with a usable height (" +
                      std::to_string(model_.skipped_geometries) + " feature(s) skipped)");
    project();
    model_.building_count = model_.buildings.size();
    return std::move(model_);
  }

 private:
  void warn(const std::string& what) { model_.warnings.push_back(name_ + ": " + what); }

  void checkCrs(const json& doc) {
    // RFC 7946 removed "crs"; old files may still name one. Only WGS84 lon/lat is accepted.
    const auto crs = doc.find("crs");
    if (crs == doc.end() || crs->is_null()) {
      model_.crs = "WGS84 (RFC 7946)";
      return;
    }
    std::string crs_name;
    if (crs->is_object()) {
      const auto props = crs->find("properties");
      if (props != crs->end() && props->is_object()) {
        const auto n = props->find("name");
        if (n != props->end() && n->is_string()) crs_name = n->get<std::string>();
      }
    }
    const bool wgs84 = crs_name.find("CRS84") != std::string::npos ||
                       crs_name.find("4326") != std::string::npos;
    if (!wgs84)
      fail(name_, "unsupported \"crs\" '" + crs_name +
                      "': GeoJSON coordinates must be WGS84 longitude/latitude");
    model_.crs = crs_name;
  }

  std::string featureId(const json& f, std::size_t index) const {
    const auto id = f.find("id");
    if (id != f.end() && id->is_string()) return id->get<std::string>();
    if (id != f.end() && id->is_number_integer()) return std::to_string(id->get<long long>());
    return "feature " + std::to_string(index);
  }

  /// Reads a length property (metres, or levels when `levels`): false when absent, null or 0
  /// (0 levels is OSM's roof without walls: no height of its own); a positive number or a
  /// numeric string ("12", "12.5 m") is the value; anything else is an error naming the
  /// feature and the property.
  bool lengthProperty(const json& props, const std::string& key, const std::string& id,
                      bool levels, double& out) const {
    const auto p = props.find(key);
    if (p == props.end() || p->is_null()) return false;
    bool ok = false;
    if (p->is_number()) {
      out = p->get<double>();
      ok = std::isfinite(out);
    } else if (p->is_string()) {
      std::string t = p->get<std::string>();
      auto trim = [&t] {
        while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
        std::size_t b = 0;
        while (b < t.size() && std::isspace(static_cast<unsigned char>(t[b]))) ++b;
        t.erase(0, b);
      };
      trim();
      if (!levels && !t.empty() && t.back() == 'm') {  // OSM style "12 m" / "12m"
        t.pop_back();
        trim();
      }
      ok = parseFiniteDouble(t, out);
    }
    if (!ok || out < 0.0)
      fail(name_, "feature '" + id + "': property \"" + key + "\" = " + p->dump() + " is not " +
                      (levels ? "a number of levels (a non-negative number, or a string such as "
                                "\"4\")"
                              : "a height in metres (a non-negative number, or a string such as "
                                "\"12\" or \"12.5 m\")"));
    return out > 0.0;
  }

  /// The height of a footprint from its properties (height_key, height, building:height, then
  /// building:levels, levels times the level height); false when it has none.
  bool readHeight(const json* props, const std::string& id, double& height,
                  std::string& from) const {
    if (props == nullptr) return false;
    if (!options_.height_key.empty() &&
        lengthProperty(*props, options_.height_key, id, false, height)) {
      from = options_.height_key;
      return true;
    }
    for (const char* key : kHeightKeys)
      if (lengthProperty(*props, key, id, false, height)) {
        from = key;
        return true;
      }
    for (const char* key : kLevelKeys) {
      double levels = 0.0;
      if (lengthProperty(*props, key, id, true, levels)) {
        height = levels * options_.storey_height;
        from = key;
        return true;
      }
    }
    return false;
  }

  void readFeature(const json& f, std::size_t index) {
    if (!f.is_object()) fail(name_, "feature " + std::to_string(index) + " is not a JSON object");
    const std::string id = featureId(f, index);
    const auto geom = f.find("geometry");
    if (geom == f.end() || !geom->is_object()) {
      ++model_.skipped_geometries;
      warn("feature '" + id + "' has no geometry, skipped");
      return;
    }
    const auto gt = geom->find("type");
    const std::string gtype = gt != geom->end() && gt->is_string() ? gt->get<std::string>() : "";
    if (gtype != "Polygon" && gtype != "MultiPolygon") {
      ++model_.skipped_geometries;
      warn("feature '" + id + "': geometry type '" + gtype + "' is not a footprint, skipped");
      return;
    }
    ++footprint_features_;
    const auto props_it = f.find("properties");
    const json* props =
        props_it != f.end() && props_it->is_object() ? &*props_it : nullptr;
    double height = 0.0;
    std::string from;
    if (!readHeight(props, id, height, from)) {
      missing_ids_.push_back(id);
      if (options_.missing_height == MissingHeight::Error) return;  // refused after the loop
      if (options_.missing_height == MissingHeight::Skip) {
        ++model_.skipped_geometries;
        return;
      }
      height = options_.missing_height_metres;
      from = "missing_height";
    }
    double base = 0.0;
    if (props != nullptr)
      for (const char* key : kBaseKeys)
        if (lengthProperty(*props, key, id, false, base)) {
          if (base >= height)
            fail(name_, "feature '" + id + "': \"" + key + "\" = " + formatNumber(base) +
                            " m is not below its height " + formatNumber(height) + " m (from \"" +
                            from + "\")");
          break;
        }
    const auto coords = geom->find("coordinates");
    if (coords == geom->end() || !coords->is_array())
      fail(name_, "feature '" + id + "': geometry without \"coordinates\" array");
    if (gtype == "Polygon") {
      addPolygon(*coords, id, base, height);
    } else {
      std::size_t part = 0;
      for (const auto& poly : *coords)
        addPolygon(poly, id + "#" + std::to_string(part++), base, height);
    }
  }

  /// After every feature: the footprints without a height, by the missing_height policy.
  void reportMissingHeights() {
    if (missing_ids_.empty()) return;
    std::string ids;
    for (std::size_t i = 0; i < std::min<std::size_t>(missing_ids_.size(), 5); ++i)
      ids += (i > 0 ? ", '" : "'") + missing_ids_[i] + "'";
    if (missing_ids_.size() > 5) ids += ", ...";
    std::string keys = "\"height\", \"building:height\", \"building:levels\", \"levels\"";
    if (!options_.height_key.empty()) keys = "\"" + options_.height_key + "\", " + keys;
    const std::string count = std::to_string(missing_ids_.size()) + " of " +
                              std::to_string(footprint_features_) + " footprint feature(s)";
    switch (options_.missing_height) {
      case MissingHeight::Error:
        fail(name_, count + " have no height (none of " + keys + "): " + ids +
                        "; set [map] missing_height = skip to leave them out, or "
                        "missing_height = METRES (e.g. 10) to give them that height");
      case MissingHeight::Skip:
        warn(count + " have no height (none of " + keys + ") and were left out " +
             "([map] missing_height = skip): " + ids);
        break;
      case MissingHeight::Metres:
        warn(count + " have no height (none of " + keys + ") and were given [map] " +
             "missing_height = " + formatNumber(options_.missing_height_metres) + " m: " + ids);
        break;
    }
  }

  void addPolygon(const json& poly, const std::string& id, double base, double height) {
    if (!poly.is_array()) fail(name_, "feature '" + id + "': polygon is not an array of rings");
    Footprint fp;
    fp.id = id;
    fp.base = base;
    fp.height = height;
    for (const auto& ring : poly) {
      if (!ring.is_array()) fail(name_, "feature '" + id + "': ring is not an array");
      std::vector<Eigen::Vector2d> pts;
      for (const auto& c : ring) {
        if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number())
          fail(name_, "feature '" + id + "': a position is not [longitude, latitude]");
        const Eigen::Vector2d p(c[0].get<double>(), c[1].get<double>());
        if (!p.allFinite() || std::abs(p.x()) > 180.0 || std::abs(p.y()) > 90.0)
          fail(name_, "feature '" + id + "': position (" + std::to_string(p.x()) + ", " +
                          std::to_string(p.y()) +
                          ") is not WGS84 longitude/latitude (projected coordinates?)");
        pts.push_back(p);
      }
      if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
      // An outer ring of 1 or 2 positions still places the building (as its box, below); a
      // hole that short removes nothing.
      if (fp.rings.empty() ? !pts.empty() : pts.size() >= 3) fp.rings.push_back(std::move(pts));
      if (fp.rings.empty()) break;  // an empty outer ring: nothing to place
    }
    if (fp.rings.empty()) {
      ++model_.skipped_geometries;
      warn("feature '" + id + "': polygon without positions in its outer ring, skipped");
      return;
    }
    // A bow-tie or a hole outside its outer ring is kept as drawn: the rasteriser covers what
    // the rings enclose; the warning says the outline is doubtful.
    const std::string reason = invalidReason(fp);
    if (!reason.empty())
      warn("feature '" + id + "': the polygon is not valid (Boost.Geometry: " + reason +
           "); kept as drawn");
    footprints_.push_back(std::move(fp));
  }

  /// Projects every footprint to a transverse Mercator frame centred on the lon/lat extent and
  /// records the projection's largest scale error over the extent.
  void project() {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const auto& fp : footprints_)
      for (const auto& ring : fp.rings)
        for (const auto& p : ring) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
    if (hi.x() - lo.x() > 180.0)
      fail(name_, "footprints span more than 180 degrees of longitude (crossing the antimeridian "
                  "is not supported)");
    const Eigen::Vector2d centre = 0.5 * (lo + hi);
    const GeoFrame proj = localFrame(centre.x(), centre.y(), name_);
    model_.local_crs = proj.crs();
    for (const auto& fp : footprints_) {
      CityBuilding b;
      b.id = fp.id;
      b.lod = 1.0;
      CityPolygon roof, floor;
      for (const auto& ring : fp.rings) {
        std::vector<Eigen::Vector3d> top, bottom;
        for (const auto& p : ring) {
          Eigen::Vector3d xy;
          try {
            xy = proj.fromWgs84(GeoPoint{p.y(), p.x(), 0.0});
          } catch (const GeoError& e) {
            fail(name_, "feature '" + fp.id + "': projection failed: " + e.what());
          }
          top.emplace_back(xy.x(), xy.y(), fp.height);
          bottom.emplace_back(xy.x(), xy.y(), fp.base);
        }
        roof.rings.push_back(std::move(top));
        floor.rings.push_back(std::move(bottom));
      }
      b.polygons.push_back(roof);
      b.polygons.push_back(std::move(floor));
      updateBounds(b);
      if (roof.rings.front().size() < 3) b.polygons.clear();  // a point or a segment: its box only
      if (hasNoFootprint(b)) {
        warn("feature '" + fp.id + "': the footprint encloses no area (collinear or repeated "
             "positions: no volume); mapped as its bounding box");
        addBoundingBoxFaces(b);
      }
      model_.buildings.push_back(std::move(b));
    }
    // The point scale of transverse Mercator grows away from the central meridian, and is largest
    // at the corners of the extent; sample the corners and edge midpoints.
    double err = 0.0;
    for (double fx : {0.0, 0.5, 1.0})
      for (double fy : {0.0, 0.5, 1.0})
        err = std::max(err, proj.scaleError(lo.y() + fy * (hi.y() - lo.y()),
                                            lo.x() + fx * (hi.x() - lo.x())));
    const Eigen::Vector3d mn = model_.min(), mx = model_.max();
    model_.extent_min = mn;
    model_.extent_max = mx;
    const double diagonal = std::hypot(mx.x() - mn.x(), mx.y() - mn.y());
    model_.projection_scale_error = err;
    std::ostringstream s;
    s << "PROJ " << PROJ_VERSION_MAJOR << "." << PROJ_VERSION_MINOR << "." << PROJ_VERSION_PATCH
      << " transverse Mercator centred at lon " << std::setprecision(9) << centre.x() << ", lat "
      << centre.y() << " (" << proj.crs() << "); largest scale error over the extent "
      << std::setprecision(2) << std::scientific << err << std::defaultfloat
      << ", i.e. at most " << std::setprecision(3) << err * diagonal * 1000.0
      << " mm over the " << std::fixed << std::setprecision(0) << diagonal
      << " m diagonal";
    model_.projection = s.str();
  }

  std::string name_;
  CityReadOptions options_;
  CityModel model_;
  std::vector<Footprint> footprints_;
  std::size_t footprint_features_ = 0;   ///< Polygon / MultiPolygon features
  std::vector<std::string> missing_ids_;  ///< footprint features without a height
};


}  // namespace

namespace city_detail {
CityModel readGeoJsonDocument(const json& doc, const std::string& name,
                              const CityReadOptions& options) {
  try {
    return GeoJsonReader(name, options).read(doc);
  } catch (const json::exception& e) {
    fail(name, std::string("malformed GeoJSON: ") + e.what());
  }
}
}  // namespace city_detail

CityModel parseGeoJson(const std::string& text, const std::string& name,
                       const CityReadOptions& options) {
  return city_detail::readGeoJsonDocument(city_detail::parseJson(text, name, options.mem_limit_mb), name, options);
}

CityModel readGeoJson(const std::string& path, const CityReadOptions& options) {
  return parseGeoJson(city_detail::readWholeFile(path, options.mem_limit_mb), path, options);
}

}  // namespace skyplan
