#pragma once
/// \file GeoJson.h
/// GeoJSON (RFC 7946) building footprints: Polygon and MultiPolygon features in WGS84
/// longitude/latitude with a `height` property (metres above ground) or `building:levels`
/// (times CityReadOptions::storey_height). Each footprint becomes a prism from z = 0 (the
/// ground) to its height. Coordinates are projected with PROJ to a local transverse Mercator
/// frame centred on the data (metres east and north of the centre of the lon/lat extent); the
/// model's `projection` says which projection and its largest scale error over the extent.
///
/// Errors (MapError, naming the file): unreadable or empty file, invalid JSON, not a
/// FeatureCollection / Feature, coordinates that are not lon/lat, a `crs` other than WGS84, no
/// usable footprint. Features of another geometry type, or without a usable height, are skipped
/// with a warning and counted.

#include "skyplan/city/CityModel.h"

#include <string>

namespace skyplan {

/// Reads a GeoJSON file. Throws MapError.
CityModel readGeoJson(const std::string& path, const CityReadOptions& options = {});
/// Parses GeoJSON text; `name` stands for the file in messages. Throws MapError.
CityModel parseGeoJson(const std::string& text, const std::string& name,
                       const CityReadOptions& options = {});

}  // namespace skyplan
