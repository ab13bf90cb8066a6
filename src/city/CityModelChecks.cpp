#include "skyplan/city/CityModelChecks.h"

#include "skyplan/config/Numbers.h"

#include "city/CityIo.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

namespace skyplan {

using city_detail::fail;

namespace {

std::string point(const Eigen::Vector3d& p) {
  return "(" + formatNumber(p.x(), 10) + ", " + formatNumber(p.y(), 10) + ", " + formatNumber(p.z(), 10) + ")";
}

double ringArea(const std::vector<Eigen::Vector3d>& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector3d& u = ring[i];
    const Eigen::Vector3d& v = ring[(i + 1) % ring.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * std::abs(a);
}

std::string objectName(const CityBuilding& b) {
  return (b.type == "BuildingPart" ? "building part '" : "building '") + b.id + "'";
}

/// Layers a grid may have (VoxelGrid's own cap on one dimension is far above this; the voxel
/// count and memory checks then bound the whole grid).
constexpr double kMaxLayers = 1e7;

}  // namespace

CityReadOptions cityReadOptions(const MapConfig& config) {
  CityReadOptions o;
  o.lod = config.lod;
  o.storey_height = config.storey_height;
  o.mem_limit_mb = config.mem_limit_mb;
  o.height_key = config.height_key;
  if (config.missing_height == "skip") {
    o.missing_height = MissingHeight::Skip;
  } else if (config.missing_height == "error") {
    o.missing_height = MissingHeight::Error;
  } else {
    o.missing_height = MissingHeight::Metres;
    o.missing_height_metres = config.missing_height_metres;
  }
  return o;
}

double footprintArea(const CityBuilding& b) {
  double area = 0.0;
  for (const auto& poly : b.polygons) {
    if (poly.rings.empty()) continue;
    double a = ringArea(poly.rings[0]);
    for (std::size_t h = 1; h < poly.rings.size(); ++h) a -= ringArea(poly.rings[h]);
    area += std::max(0.0, a);
  }
  return area;
}

bool hasNoFootprint(const CityBuilding& b) {
  const double dx = b.max.x() - b.min.x(), dy = b.max.y() - b.min.y();
  // A mean width below 1e-6 of the box's diagonal: nearly vertical walls, or a "line" of
  // lon/lat positions that projection bends by micrometres, leave only such a trace.
  return footprintArea(b) <= 1e-6 * (dx * dx + dy * dy);
}

void addBoundingBoxFaces(CityBuilding& b) {
  const Eigen::Vector3d lo = b.min, hi = b.max;
  auto quad = [&](Eigen::Vector3d a, Eigen::Vector3d c, Eigen::Vector3d d, Eigen::Vector3d e) {
    b.polygons.push_back(CityPolygon{{{a, c, d, e}}});
  };
  quad({lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()}, {hi.x(), hi.y(), hi.z()},
       {lo.x(), hi.y(), hi.z()});  // top
  quad({lo.x(), lo.y(), lo.z()}, {lo.x(), hi.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
       {hi.x(), lo.y(), lo.z()});  // bottom
  quad({lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), hi.z()},
       {lo.x(), lo.y(), hi.z()});
  quad({hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()}, {hi.x(), hi.y(), hi.z()},
       {hi.x(), lo.y(), hi.z()});
  quad({hi.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), hi.z()},
       {hi.x(), hi.y(), hi.z()});
  quad({lo.x(), hi.y(), lo.z()}, {lo.x(), lo.y(), lo.z()}, {lo.x(), lo.y(), hi.z()},
       {lo.x(), hi.y(), hi.z()});
}

void checkCityModel(const CityModel& model, const MapConfig& config) {
  const std::string& name = model.source;
  if (model.buildings.empty()) fail(name, "no buildings");
  const double r = config.resolution;
  if (!(r > 0.0) || !std::isfinite(r)) return;  // buildCityMap refuses it (GridError)

  // 1. Every building's box is finite (the readers refuse non-finite vertices; a model made in
  // code may still hold one).
  for (const auto& b : model.buildings)
    if (!b.min.allFinite() || !b.max.allFinite())
      fail(name, objectName(b) + ": a coordinate is not finite (box " + point(b.min) + " to " +
                     point(b.max) + ")");

  // 2. Heights over the ground (before the precision check: an absurd roof is named as such).
  const Eigen::Vector3d lo = model.min(), hi = model.max();
  double ground = lo.z();
  std::string ground_name = "the lowest building base";
  for (const auto& b : model.buildings)
    if (b.min.z() == lo.z()) {
      ground_name += ", of " + objectName(b);
      break;
    }
  const bool terrain_ground =
      config.ground == "terrain" || (config.ground == "auto" && !model.terrain.empty());
  if (terrain_ground) {
    for (const auto& poly : model.terrain)
      for (const auto& ring : poly.rings)
        for (const auto& v : ring)
          if (v.x() >= lo.x() && v.x() <= hi.x() && v.y() >= lo.y() && v.y() <= hi.y() &&
              v.z() < ground) {
            ground = v.z();
            ground_name = "the lowest terrain point under the buildings";
          }
  }
  std::vector<std::pair<double, const CityBuilding*>> too_high;
  for (const auto& b : model.buildings)
    if (b.max.z() - ground > config.max_height) too_high.emplace_back(b.max.z() - ground, &b);
  if (!too_high.empty()) {
    std::sort(too_high.begin(), too_high.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    const CityBuilding& b = *too_high.front().second;
    std::string what = objectName(b) + ": roof at z = " + formatNumber(b.max.z(), 10) + " is " +
                       formatNumber(too_high.front().first, 10) + " m above the ground (" + ground_name +
                       ", z = " + formatNumber(ground, 10) + "), more than [map] max_height = " +
                       formatNumber(config.max_height, 10) + " m";
    if (too_high.size() > 1) {
      what += "; " + std::to_string(too_high.size()) + " buildings exceed it (also";
      for (std::size_t i = 1; i < std::min<std::size_t>(too_high.size(), 4); ++i)
        what += (i > 1 ? ", '" : " '") + too_high[i].second->id + "'";
      what += too_high.size() > 4 ? ", ...)" : ")";
    }
    what += "; fix the heights or raise max_height";
    fail(name, what);
  }

  // 3. The grid must hold the height (ground to the highest roof plus the headroom).
  const double layers = (hi.z() + config.headroom - ground) / r;
  if (!(layers <= kMaxLayers))
    fail(name, "the map would need " + formatNumber(std::ceil(layers), 10) + " layers of " + formatNumber(r, 10) +
                   " m (ground z = " + formatNumber(ground, 10) + " to roof z = " + formatNumber(hi.z(), 10) +
                   " plus headroom), more than a grid holds (" + formatNumber(kMaxLayers, 10) +
                   "); use a coarser resolution");

  // 4. Precision: a double's step near |c| is at most |c| 2^-52; cells must be placed to 1/100.
  double largest = 0.0;
  std::string where;
  auto consider = [&](const Eigen::Vector3d& p, const std::string& what) {
    const double m = p.cwiseAbs().maxCoeff();
    if (m > largest) {
      largest = m;
      where = what;
    }
  };
  for (const auto& b : model.buildings) {
    consider(b.min, objectName(b));
    consider(b.max, objectName(b));
  }
  for (const auto& poly : model.terrain)
    for (const auto& ring : poly.rings)
      for (const auto& v : ring)
        if (v.allFinite()) consider(v, "the terrain");
  if (config.extent == "file" && model.extent_min.allFinite() && model.extent_max.allFinite()) {
    consider(model.extent_min, "the file's extent");
    consider(model.extent_max, "the file's extent");
  }
  const double step = std::ldexp(largest, -52);
  if (step > r / 100.0)
    fail(name, "coordinate " + formatNumber(largest, 10) + " (in " + where + ") is too large for resolution " +
                   formatNumber(r, 10) + " m: a double there has steps of " + formatNumber(step, 10) +
                   " m, more than 1/100 of a cell; translate the data nearer to the origin "
                   "(e.g. subtract its extent's corner, or a CityJSON transform.translate)");

  // The surface model (SurfaceModel.h) keeps heights as single-precision floats, whose step
  // near |z| is at most |z| 2^-23: heights too must stay within 1/100 of a cell.
  double largest_z = 0.0;
  std::string where_z;
  for (const auto& b : model.buildings) {
    const double m = std::max(std::abs(b.min.z()), std::abs(b.max.z()));
    if (m > largest_z) {
      largest_z = m;
      where_z = objectName(b);
    }
  }
  for (const auto& poly : model.terrain)
    for (const auto& ring : poly.rings)
      for (const auto& v : ring)
        if (std::isfinite(v.z()) && std::abs(v.z()) > largest_z) {
          largest_z = std::abs(v.z());
          where_z = "the terrain";
        }
  const double step_z = std::ldexp(largest_z, -23);
  if (step_z > r / 100.0)
    fail(name, "height z = " + formatNumber(largest_z, 10) + " (in " + where_z + ") is too large for resolution " +
                   formatNumber(r, 10) + " m: the surface model's single-precision heights have steps of " +
                   formatNumber(step_z, 10) + " m there, more than 1/100 of a cell; translate the heights "
                   "nearer to 0 (e.g. a CityJSON transform.translate)");

  // 5. The file as a whole must have volume.
  if (lo == hi)
    fail(name, "every building vertex is the same point " + point(lo) + ": no volume");
  if (hi.z() == lo.z())
    fail(name, "every building vertex lies at height z = " + formatNumber(lo.z(), 10) +
                   ": no volume (footprints without heights?)");
  const bool any_footprint =
      std::any_of(model.buildings.begin(), model.buildings.end(),
                  [](const CityBuilding& b) { return !hasNoFootprint(b); });
  if (!any_footprint)
    fail(name, "no building has a footprint area (every surface is vertical or degenerate): "
               "no volume");
}

}  // namespace skyplan
