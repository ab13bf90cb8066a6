#pragma once
/// \file CityModelChecks.h
/// Checks of a city model that need the map's settings (resolution, max_height, headroom), run
/// by buildCityMap before anything is rasterised, and the degenerate-geometry helpers the
/// readers share. Every refusal is a MapError whose message starts with the file name and names
/// the object (docs/bad-input.md, "City models").

#include "skyplan/city/CityModel.h"
#include "skyplan/map/UrbanMap.h"

#include <string>

namespace skyplan {

/// The reader options a map config asks for (lod, level_height, height_key, missing_height).
CityReadOptions cityReadOptions(const MapConfig& config);

/// Refuses (MapError naming the file and the object) a model the map cannot represent safely:
///  - a building with a non-finite bounding box;
///  - a coordinate so large that a double at its magnitude has steps above resolution / 100
///    (max |c| * 2^-52 > resolution / 100): the grid could not place cells to 1/100 of a cell;
///    likewise a height whose single-precision step (|z| * 2^-23, the surface model's floats)
///    is above resolution / 100;
///  - a file whose buildings together have no volume (every vertex at one height, or no
///    building with footprint area);
///  - a building whose roof stands more than config.max_height above the ground (the lowest
///    building base, or the lowest terrain point under the buildings' box when the ground is
///    the terrain);
///  - a grid whose height (ground to the highest roof plus headroom) would need more layers than
///    a grid can have.
void checkCityModel(const CityModel& model, const MapConfig& config);

/// The area of the xy projections of b's polygons (outer rings less holes, absolute values).
double footprintArea(const CityBuilding& b);

/// True when b's polygons cover no xy area relative to its box (only vertical walls, lines or
/// one point; precisely: footprintArea <= 1e-6 (dx^2 + dy^2) of its box): the rasteriser's
/// cell-centre sampling would give it no column.
bool hasNoFootprint(const CityBuilding& b);

/// Adds to b the six faces of its bounding box (b.min/b.max must be set), so that a building
/// whose own surfaces have no footprint area is mapped as the box around them.
void addBoundingBoxFaces(CityBuilding& b);

}  // namespace skyplan
