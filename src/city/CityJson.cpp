#include "skyplan/city/CityJson.h"

#include "city/CityIo.h"
#include "skyplan/city/CityModelChecks.h"
#include "skyplan/config/Numbers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace skyplan {

using nlohmann::json;
using city_detail::fail;

Eigen::Vector3d CityModel::min() const {
  Eigen::Vector3d m = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& b : buildings) m = m.cwiseMin(b.min);
  return m;
}

Eigen::Vector3d CityModel::max() const {
  Eigen::Vector3d m = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const auto& b : buildings) m = m.cwiseMax(b.max);
  return m;
}

void updateBounds(CityBuilding& b) {
  b.min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  b.max = -b.min;
  for (const auto& poly : b.polygons)
    for (const auto& ring : poly.rings)
      for (const auto& v : ring) {
        b.min = b.min.cwiseMin(v);
        b.max = b.max.cwiseMax(v);
      }
}

namespace {

/// Reads one CityJSON file's content; one instance per parse.
class CityJsonReader {
 public:
  CityJsonReader(const std::string& name, const CityReadOptions& options)
      : name_(name), options_(options) {}

  CityModel read(const json& doc) {
    if (!doc.is_object()) fail(name_, "not a CityJSON file (the top level is not a JSON object)");
    std::string version = "unknown version";
    if (const auto v = doc.find("version"); v != doc.end() && v->is_string())
      version = v->get<std::string>();
    else if (v != doc.end() && v->is_number())  // a few 0.x writers wrote "version": 0.6
      version = v->dump();
    const bool old_version = version.rfind("0.", 0) == 0;
    // Before 1.0 the type was "CityModel" in some writers' files; both names are accepted
    // there. From 1.0 on only "CityJSON" is.
    const auto type = doc.find("type");
    const std::string type_name =
        type != doc.end() && type->is_string() ? type->get<std::string>() : "";
    if (type_name == "CityModel" && !old_version && version != "unknown version")
      fail(name_, "\"type\": \"CityModel\" is the name of CityJSON 0.x, but \"version\" is '" +
                      version + "' (version 1.0 and later use \"type\": \"CityJSON\")");
    if (type_name != "CityJSON" && type_name != "CityModel")
      fail(name_, "not a CityJSON file (no \"type\": \"CityJSON\")");
    static const char* const known[] = {"0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8",
                                        "0.9", "1.0", "1.1", "2.0"};
    const bool known_version =
        std::any_of(std::begin(known), std::end(known), [&](const char* k) {
          // "1.0.3" is a 1.0 file: compare the major.minor prefix.
          const std::string kk = k;
          return version == kk || version.rfind(kk + ".", 0) == 0;
        });
    if (version == "unknown version")
      warn("no \"version\"; read as CityJSON 2.0");
    else if (!known_version)
      warn("\"version\" '" + version + "' is not one this reader knows (0.2-0.9, 1.0, 1.1, 2.0); "
           "read as CityJSON 2.0");
    model_.format = "CityJSON " + version;
    model_.source = name_;
    readCrs(doc);
    readVertices(doc);
    readExtent(doc);

    const auto objects = doc.find("CityObjects");
    if (objects == doc.end() || !objects->is_object())
      fail(name_, "no \"CityObjects\" object");

    // Parents of parts, from either side of the link (2.0/1.x: children / parents; 0.x: Parts).
    std::map<std::string, std::string> parent_of;
    for (const auto& [id, obj] : objects->items()) {
      if (!obj.is_object()) fail(name_, "CityObject '" + id + "' is not a JSON object");
      for (const char* key : {"children", "Parts"}) {
        const auto c = obj.find(key);
        if (c == obj.end() || !c->is_array()) continue;
        for (const auto& child : *c)
          if (child.is_string()) parent_of.emplace(child.get<std::string>(), id);
      }
      const auto p = obj.find("parents");
      if (p != obj.end() && p->is_array() && !p->empty() && (*p)[0].is_string())
        parent_of[id] = (*p)[0].get<std::string>();
    }

    std::set<std::string> buildings_with_geometry;
    std::size_t building_objects = 0;
    std::map<std::string, std::size_t> ignored_types;
    for (const auto& [id, obj] : objects->items()) {
      const auto t = obj.find("type");
      if (t == obj.end() || !t->is_string()) fail(name_, "CityObject '" + id + "' has no type");
      const std::string type_name = t->get<std::string>();
      if (type_name == "Building") {
        ++building_objects;
        if (readBuilding(id, obj, type_name, "")) buildings_with_geometry.insert(id);
      } else if (type_name == "BuildingPart") {
        ++model_.part_count;
        const auto p = parent_of.find(id);
        const std::string parent = p == parent_of.end() ? "" : p->second;
        if (readBuilding(id, obj, type_name, parent))
          buildings_with_geometry.insert(parent.empty() ? id : parent);
      } else if (type_name == "TINRelief") {
        readTerrain(id, obj);
      } else {
        ++ignored_types[type_name];
      }
    }
    // A building counts when it or one of its parts has geometry; an orphan part counts alone.
    model_.building_count = buildings_with_geometry.size();
    if (model_.buildings.empty()) {
      std::string what = "no buildings: no Building or BuildingPart with LOD1/LOD2 geometry";
      what += " (" + std::to_string(building_objects) + " Building objects";
      for (const auto& [t, n] : ignored_types) what += ", " + std::to_string(n) + " " + t;
      what += ")";
      fail(name_, what);
    }
    if (building_objects > model_.building_count)
      warn(std::to_string(building_objects - model_.building_count) +
           " Building object(s) without usable geometry were left out");
    return std::move(model_);
  }

 private:
  void warn(const std::string& what) { model_.warnings.push_back(name_ + ": " + what); }

  void readCrs(const json& doc) {
    const auto meta = doc.find("metadata");
    if (meta == doc.end() || !meta->is_object()) return;
    if (const auto rs = meta->find("referenceSystem"); rs != meta->end() && rs->is_string()) {
      model_.crs = rs->get<std::string>();
    } else if (const auto crs = meta->find("crs"); crs != meta->end() && crs->is_object()) {
      const auto epsg = crs->find("epsg");  // 0.x: "crs": {"epsg": 7415}
      if (epsg != crs->end() && epsg->is_number_integer())
        model_.crs = "EPSG:" + std::to_string(epsg->get<long long>());
    }
  }

  void readExtent(const json& doc) {
    model_.extent_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    model_.extent_max = -model_.extent_min;
    const auto meta = doc.find("metadata");
    if (meta != doc.end() && meta->is_object()) {
      const auto ext = meta->find("geographicalExtent");
      if (ext != meta->end() && ext->is_array() && ext->size() == 6) {
        bool ok = true;
        for (const auto& v : *ext) ok = ok && v.is_number() && std::isfinite(v.get<double>());
        if (ok) {
          model_.extent_min = {(*ext)[0].get<double>(), (*ext)[1].get<double>(),
                               (*ext)[2].get<double>()};
          model_.extent_max = {(*ext)[3].get<double>(), (*ext)[4].get<double>(),
                               (*ext)[5].get<double>()};
          if ((model_.extent_min.array() <= model_.extent_max.array()).all()) return;
          warn("metadata.geographicalExtent is not min <= max; using the vertices' extent");
        }
      }
    }
    model_.extent_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    model_.extent_max = -model_.extent_min;
    for (const auto& v : vertices_) {
      model_.extent_min = model_.extent_min.cwiseMin(v);
      model_.extent_max = model_.extent_max.cwiseMax(v);
    }
  }

  void readVertices(const json& doc) {
    Eigen::Vector3d scale = Eigen::Vector3d::Ones(), translate = Eigen::Vector3d::Zero();
    if (const auto tr = doc.find("transform"); tr != doc.end()) {
      if (!tr->is_object()) fail(name_, "\"transform\" is not a JSON object");
      const auto s = tr->find("scale"), t = tr->find("translate");
      if (s == tr->end()) fail(name_, "transform.scale is missing");
      if (t == tr->end()) fail(name_, "transform.translate is missing");
      scale = triple(*s, "transform.scale");
      translate = triple(*t, "transform.translate");
      checkScale(scale);
    }
    const auto verts = doc.find("vertices");
    if (verts == doc.end() || !verts->is_array()) fail(name_, "no \"vertices\" array");
    vertices_.reserve(verts->size());
    for (std::size_t i = 0; i < verts->size(); ++i) {
      const Eigen::Vector3d v = triple((*verts)[i], "vertex " + std::to_string(i));
      const Eigen::Vector3d w = v.cwiseProduct(scale) + translate;
      if (!w.allFinite())
        fail(name_, "vertex " + std::to_string(i) + " is not finite after the transform (" +
                        formatNumber(v.x()) + ", " + formatNumber(v.y()) + ", " + formatNumber(v.z()) +
                        ") * transform.scale + transform.translate");
      vertices_.push_back(w);
    }
  }

  /// Each scale component must be a positive finite number: 0 folds every vertex onto one plane,
  /// a negative one mirrors the model.
  void checkScale(const Eigen::Vector3d& scale) const {
    static const char* const axis[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      if (!(scale[k] > 0.0) || !std::isfinite(scale[k]))
        fail(name_, std::string("transform.scale ") + axis[k] + " = " + formatNumber(scale[k]) +
                        " is not a positive finite number (it is the size of one integer step "
                        "of the vertices, e.g. 0.001 for millimetres)");
  }

  Eigen::Vector3d triple(const json& a, const std::string& what) const {
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() ||
        !a[2].is_number())
      fail(name_, what + " is not an array of 3 numbers");
    Eigen::Vector3d v(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
    if (!v.allFinite()) fail(name_, what + " is not finite");
    return v;
  }

  static bool parseLod(const json& geom, double& lod) {
    const auto l = geom.find("lod");
    if (l == geom.end()) return false;
    if (l->is_number()) {
      lod = l->get<double>();
      return std::isfinite(lod);
    }
    if (l->is_string()) return parseFiniteDouble(l->get<std::string>(), lod);
    return false;
  }

  /// Surface nesting depth above the surface level for a geometry type, or -1 if unsupported.
  static int surfaceDepth(const std::string& type) {
    if (type == "MultiSurface" || type == "CompositeSurface") return 0;
    if (type == "Solid") return 1;
    if (type == "MultiSolid" || type == "CompositeSolid") return 2;
    return -1;
  }

  /// Adds the surfaces of `boundaries` (nested `depth` levels above surfaces) to `out`.
  void collectSurfaces(const json& boundaries, int depth, const std::string& owner,
                       std::vector<CityPolygon>& out) {
    if (!boundaries.is_array()) fail(name_, "malformed boundaries (not an array) in " + owner);
    if (depth > 0) {
      for (const auto& inner : boundaries) collectSurfaces(inner, depth - 1, owner, out);
      return;
    }
    for (const auto& surface : boundaries) {
      if (!surface.is_array()) fail(name_, "malformed boundaries (surface not an array) in " + owner);
      CityPolygon poly;
      for (const auto& ring : surface) {
        if (!ring.is_array()) fail(name_, "malformed boundaries (ring not an array) in " + owner);
        std::vector<Eigen::Vector3d> pts;
        pts.reserve(ring.size());
        for (const auto& idx : ring) {
          if (!idx.is_number_integer())
            fail(name_, "malformed boundaries (vertex index not an integer) in " + owner);
          const long long i = idx.get<long long>();
          if (i < 0 || static_cast<std::size_t>(i) >= vertices_.size())
            fail(name_, "vertex index " + std::to_string(i) + " out of range (file has " +
                            std::to_string(vertices_.size()) + " vertices) in " + owner);
          pts.push_back(vertices_[static_cast<std::size_t>(i)]);
          touched_lo_ = touched_lo_.cwiseMin(pts.back());
          touched_hi_ = touched_hi_.cwiseMax(pts.back());
        }
        // Some writers close rings by repeating the first vertex; rings here are open.
        if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
        if (pts.size() < 3) {  // degenerate ring: no area (its vertices still span the box)
          ++short_rings_;
          continue;
        }
        poly.rings.push_back(std::move(pts));
      }
      if (!poly.rings.empty()) out.push_back(std::move(poly));
    }
  }

  bool readBuilding(const std::string& id, const json& obj, const std::string& type,
                    const std::string& parent) {
    const std::string owner = (type == "Building" ? "building '" : "building part '") + id + "'";
    const auto geoms = obj.find("geometry");
    if (geoms == obj.end()) return false;
    if (!geoms->is_array()) fail(name_, "\"geometry\" of " + owner + " is not an array");
    // Choose the geometry: the requested LOD when given, else the highest LOD in [1, 3).
    const json* best = nullptr;
    double best_lod = -1.0;
    bool any_supported = false;
    for (const auto& g : *geoms) {
      if (!g.is_object()) fail(name_, "a geometry of " + owner + " is not a JSON object");
      const auto gt = g.find("type");
      const std::string gtype = gt != g.end() && gt->is_string() ? gt->get<std::string>() : "";
      if (surfaceDepth(gtype) < 0) {
        ++model_.skipped_geometries;
        warn(owner + ": geometry type '" + (gtype.empty() ? "(none)" : gtype) +
             "' is not supported, skipped");
        continue;
      }
      double lod = 0.0;
      if (!parseLod(g, lod)) {
        ++model_.skipped_geometries;
        warn(owner + ": " + gtype + " geometry without a valid \"lod\", skipped");
        continue;
      }
      any_supported = true;
      const bool usable = options_.lod > 0.0 ? std::abs(lod - options_.lod) < 1e-9
                                             : (lod >= 1.0 && lod < 3.0);
      if (usable && lod > best_lod) {
        best = &g;
        best_lod = lod;
      }
    }
    if (best == nullptr) {
      if (any_supported) {
        ++model_.skipped_geometries;
        warn(owner + ": no geometry of " +
             (options_.lod > 0.0 ? "LOD " + formatNumber(options_.lod) : std::string("LOD1/LOD2")) +
             ", skipped");
      }
      return false;
    }
    const auto bt = best->find("boundaries");
    if (bt == best->end()) fail(name_, "geometry of " + owner + " has no \"boundaries\"");
    CityBuilding b;
    b.id = id;
    b.type = type;
    b.parent = parent;
    b.lod = best_lod;
    touched_lo_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    touched_hi_ = -touched_lo_;
    short_rings_ = 0;
    collectSurfaces(*bt, surfaceDepth((*best)["type"].get<std::string>()), owner, b.polygons);
    if (!touched_lo_.allFinite()) {  // empty boundaries: nothing to place anywhere
      ++model_.skipped_geometries;
      warn(owner + ": geometry has no vertices, skipped");
      return false;
    }
    // Degenerate geometry keeps its place: every vertex it names, even of rings too short to
    // be polygons, spans the box it is mapped as.
    if (touched_lo_ == touched_hi_)
      fail(name_, owner + ": every vertex of its geometry is the same point (" +
                      formatNumber(touched_lo_.x()) + ", " + formatNumber(touched_lo_.y()) + ", " +
                      formatNumber(touched_lo_.z()) + "): no extent to map; fix or remove it");
    updateBounds(b);
    // Short rings that reach beyond the surfaces' box (a mast drawn as a segment) would be lost
    // from the map: then the building is mapped as its whole box.
    const bool reaches_out =
        !b.polygons.empty() && ((touched_lo_.array() < b.min.array()).any() ||
                                (touched_hi_.array() > b.max.array()).any());
    if (b.polygons.empty()) {
      b.min = touched_lo_;
      b.max = touched_hi_;
    } else {
      b.min = b.min.cwiseMin(touched_lo_);
      b.max = b.max.cwiseMax(touched_hi_);
    }
    if (short_rings_ > 0 && !b.polygons.empty()) {
      warn(owner + ": " + std::to_string(short_rings_) +
           " ring(s) of fewer than 3 distinct vertices (no area) left out of its surfaces" +
           (reaches_out ? "; they reach beyond the surfaces, so its bounding box is mapped"
                        : ""));
      if (reaches_out) addBoundingBoxFaces(b);
    }
    if (hasNoFootprint(b)) {
      warn(owner + ": its surfaces enclose no footprint area (vertical, collinear or too short "
                   "rings: no volume); mapped as its bounding box (" +
           formatNumber(b.min.x()) + ", " + formatNumber(b.min.y()) + ", " + formatNumber(b.min.z()) +
           ") to (" + formatNumber(b.max.x()) + ", " + formatNumber(b.max.y()) + ", " +
           formatNumber(b.max.z()) + ")");
      addBoundingBoxFaces(b);
    } else if (b.max.z() == b.min.z()) {
      warn(owner + ": every vertex lies at z = " + formatNumber(b.min.z()) +
           " (a flat surface with no volume of its own); mapped as a column from the ground "
           "up to that height");
    }
    model_.buildings.push_back(std::move(b));
    return true;
  }

  void readTerrain(const std::string& id, const json& obj) {
    const auto geoms = obj.find("geometry");
    if (geoms == obj.end() || !geoms->is_array()) return;
    for (const auto& g : *geoms) {
      if (!g.is_object()) continue;
      const auto gt = g.find("type");
      const std::string gtype = gt != g.end() && gt->is_string() ? gt->get<std::string>() : "";
      const int depth = surfaceDepth(gtype);
      const auto bt = g.find("boundaries");
      if (depth < 0 || bt == g.end()) {
        ++model_.skipped_geometries;
        warn("terrain '" + id + "': geometry type '" + gtype + "' is not supported, skipped");
        continue;
      }
      collectSurfaces(*bt, depth, "terrain '" + id + "'", model_.terrain);
      break;  // one geometry (LOD) of the terrain is enough
    }
  }

  std::string name_;
  CityReadOptions options_;
  CityModel model_;
  std::vector<Eigen::Vector3d> vertices_;
  Eigen::Vector3d touched_lo_, touched_hi_;  ///< box of the vertices the current geometry names
  std::size_t short_rings_ = 0;               ///< its rings of fewer than 3 vertices
};

}  // namespace

namespace city_detail {
CityModel readCityJsonDocument(const json& doc, const std::string& name,
                               const CityReadOptions& options) {
  try {
    return CityJsonReader(name, options).read(doc);
  } catch (const json::exception& e) {  // a type the checks above did not foresee
    fail(name, std::string("malformed CityJSON: ") + e.what());
  }
}
}  // namespace city_detail

CityModel parseCityJson(const std::string& text, const std::string& name,
                        const CityReadOptions& options) {
  return city_detail::readCityJsonDocument(city_detail::parseJson(text, name, options.mem_limit_mb), name, options);
}

CityModel readCityJson(const std::string& path, const CityReadOptions& options) {
  return parseCityJson(city_detail::readWholeFile(path, options.mem_limit_mb), path, options);
}

}  // namespace skyplan
