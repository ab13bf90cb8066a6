#pragma once
/// \file CityJson.h
/// CityJSON reader (cityjson.org): versions 2.0, 1.1, 1.0 and the older 0.2-0.9 files
/// (`"type": "CityJSON"`, or `"CityModel"` in 0.x; optional `transform`, plain float vertices).
/// Reads the LOD1 / LOD2 geometry (Solid, MultiSolid, CompositeSolid, MultiSurface,
/// CompositeSurface) of every Building and BuildingPart, and the TINRelief terrain. Coordinates
/// stay in the file's own (metric) reference system.
///
/// Errors (MapError, the message starts with the file name): unreadable or empty file, invalid
/// JSON (with line and column), not a CityJSON object, a transform.scale part that is not a
/// positive finite number, a missing scale or translate, a vertex index out of range, malformed
/// boundaries, non-finite coordinates (also after the transform), a building whose vertices are
/// all one point, no building geometry at all. Geometry of an unsupported type
/// (GeometryInstance, MultiPoint, ...) or of an unsupported LOD is skipped with a warning and
/// counted in CityModel::skipped_geometries. A building whose surfaces enclose no footprint area
/// is kept as its bounding box, with a warning (CityModelChecks.h).

#include "skyplan/city/CityModel.h"

#include <string>

namespace skyplan {

/// Reads a CityJSON file. Throws MapError.
CityModel readCityJson(const std::string& path, const CityReadOptions& options = {});
/// Parses CityJSON text; `name` stands for the file in messages. Throws MapError.
CityModel parseCityJson(const std::string& text, const std::string& name,
                        const CityReadOptions& options = {});

}  // namespace skyplan
