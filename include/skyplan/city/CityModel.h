#pragma once
/// \file CityModel.h
/// A city model as read from a file (CityJSON or GeoJSON), reduced to what a flight map needs:
/// per building (or building part) its surface polygons in one metric frame, plus the terrain's
/// polygons where the file has a terrain. Readers: CityJson.h, GeoJson.h. Rasteriser:
/// SurfaceModel.h. Map builder: CityModelLoader.h.

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace skyplan {

/// One planar (or nearly planar) surface polygon in metres: rings[0] is the outer ring, further
/// rings are holes. Rings are open (the first vertex is not repeated at the end).
struct CityPolygon {
  std::vector<std::vector<Eigen::Vector3d>> rings;
};

/// One Building or BuildingPart that carries geometry.
struct CityBuilding {
  std::string id;                     ///< the CityObject id (GeoJSON: feature id or "feature N")
  std::string type = "Building";      ///< "Building" or "BuildingPart"
  std::string parent;                 ///< for a part: its Building's id ("" when unknown)
  double lod = 0.0;                   ///< level of detail of the geometry used (GeoJSON: 1)
  std::vector<CityPolygon> polygons;  ///< every surface of the geometry used (roofs, walls, ...)
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< bounding box of the polygons
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

struct CityModel {
  std::string source;       ///< the file name
  std::string format;       ///< "CityJSON 2.0", "CityJSON 0.9", "GeoJSON", ...
  std::string crs;          ///< reference system as the file names it ("" when it names none)
  std::vector<CityBuilding> buildings;  ///< every Building / BuildingPart with usable geometry
  /// The file's own extent: CityJSON metadata.geographicalExtent, else the box of all its
  /// vertices (roads, land use, ... included); GeoJSON: the box of the footprints.
  Eigen::Vector3d extent_min = Eigen::Vector3d::Zero(), extent_max = Eigen::Vector3d::Zero();
  std::size_t building_count = 0;  ///< Building objects (a building split in parts counts once)
  std::size_t part_count = 0;      ///< BuildingPart objects
  std::vector<CityPolygon> terrain;  ///< TINRelief surfaces (CityJSON); empty when none
  std::size_t skipped_geometries = 0;  ///< geometries skipped (unsupported type or LOD)
  std::vector<std::string> warnings;   ///< one line per skipped or doubtful item
  /// GeoJSON: how lon/lat became metres and how accurate that is over the extent.
  std::string projection;
  double projection_scale_error = 0.0;  ///< max |k - 1| of the projection over the extent
  /// GeoJSON: the CRS (a PROJ string, skyplan/geo/GeoFrame.h) of the metric frame the footprints
  /// were projected to; "" for CityJSON (its frame is `crs`).
  std::string local_crs;

  /// Bounding box of all buildings (min > max when there are none).
  Eigen::Vector3d min() const;
  Eigen::Vector3d max() const;
};

/// GeoJSON: what to do with a footprint that has no height property ([map] missing_height).
enum class MissingHeight {
  Error,  ///< refuse the file, naming the count and the first feature ids (the default)
  Skip,   ///< leave them out, with one summary warning (count and first ids)
  Metres  ///< give them CityReadOptions::missing_height_metres
};

/// What the readers take from the [map] section.
struct CityReadOptions {
  double lod = 0.0;            ///< CityJSON LOD to use; 0: the highest LOD1/LOD2 each building has
  /// GeoJSON: metres per level (`levels`, `building:levels`); [map] level_height (alias
  /// storey_height).
  double storey_height = 3.0;
  std::string height_key;      ///< GeoJSON: a property read (as metres) before `height`
  MissingHeight missing_height = MissingHeight::Error;
  double missing_height_metres = 0.0;  ///< the height given when missing_height is Metres
  double mem_limit_mb = 8192.0;  ///< refuse a file whose text and parsed document would need more
};

/// Sets b.min / b.max from b.polygons.
void updateBounds(CityBuilding& b);

}  // namespace skyplan
