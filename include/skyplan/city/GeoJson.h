#pragma once
/// \file GeoJson.h
/// GeoJSON (RFC 7946) building footprints: Polygon and MultiPolygon features in WGS84
/// longitude/latitude. Each footprint becomes a prism from its base (`min_height` or
/// `building:min_height`, else z = 0, the ground) to its height: the first of the property named
/// by CityReadOptions::height_key, `height`, `building:height` (metres: numbers or strings such
/// as "12", "12.5 m"), `building:levels`, `levels` (times CityReadOptions::storey_height, the
/// level height). A footprint with none follows CityReadOptions::missing_height (error, skip
/// with one summary warning, or a given height). Holes and MultiPolygon parts keep their rings;
/// a ring Boost.Geometry finds invalid (bow-tie, ...) is kept with a warning; a footprint with no
/// area is mapped as its bounding box with a warning. Coordinates are projected with PROJ to a
/// local transverse Mercator frame centred on the data (metres east and north of the centre of
/// the lon/lat extent); the model's `projection` says which projection and its largest scale
/// error over the extent.
///
/// Errors (MapError, naming the file and the feature): unreadable or empty file, invalid JSON,
/// not a FeatureCollection / Feature, coordinates that are not lon/lat, a `crs` other than
/// WGS84, a height property that is not a non-negative number, a base not below its height,
/// footprints without a height (by default), no usable footprint. Features of another geometry
/// type are skipped with a warning and counted.

#include "skyplan/city/CityModel.h"

#include <string>

namespace skyplan {

/// Reads a GeoJSON file. Throws MapError.
CityModel readGeoJson(const std::string& path, const CityReadOptions& options = {});
/// Parses GeoJSON text; `name` stands for the file in messages. Throws MapError.
CityModel parseGeoJson(const std::string& text, const std::string& name,
                       const CityReadOptions& options = {});

}  // namespace skyplan
