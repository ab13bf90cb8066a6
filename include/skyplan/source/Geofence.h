#pragma once
/// \file Geofence.h
/// Geofences and altitude limits (docs/formats.md, "Geofences and altitude limits"): the
/// [geofence.NAME] sections (no-fly prisms over a polygon in WGS84, map or source coordinates)
/// and the [airspace] band, read from a config and made obstacles of a built map's safety grid.
///
/// Conservative, as every obstacle of the safety map: a cell becomes Obstacle when its closed
/// square meets the closed polygon (however thin the sliver) and its z interval overlaps the
/// fence's [floor, ceiling]; fences are part of the obstacles the safety buffer surrounds.
/// The [airspace] band is applied last and makes no buffer: every cell whose box reaches above
/// the ceiling or below the floor is Obstacle, so any point of a non-obstacle cell lies inside
/// the band (to within 1e-9 of a cell, the tolerance that keeps round heights exact).

#include "skyplan/config/ConfigFile.h"
#include "skyplan/map/UrbanMap.h"

#include <string>

namespace skyplan {

/// Reads every [geofence.NAME] and the [airspace] section into m.geofences and m.airspace.
/// Throws ConfigError (file:line) for: a [geofence] without a name, a name with a '.', a
/// misspelt section ([geofense.x], [air_space]: a fence that would be ignored is an error), an
/// unknown key (with did-you-mean), a missing or malformed polygon (fewer than 3 distinct points,
/// a ring that crosses or touches itself, zero area, non-finite numbers, a latitude outside
/// [-90, 90] or a longitude outside [-180, 180]), a bad frame / altitude / kind, a non-finite or
/// absurd (|v| > 10^6 m) floor or ceiling, a floor not below its ceiling, an [airspace] with
/// neither floor nor ceiling. A ring given closed (last point = first) is accepted.
void parseGeofenceConfig(const ConfigFile& cfg, MapConfig& m);

/// Applies map.config's geofences and airspace to a built map: resolves them into the world
/// frame (map.geofences, map.airspace), makes the fence cells Obstacle and adds their safety
/// buffer (map.config.buffer; the source's own buffer is kept), then makes the cells outside the
/// airspace band Obstacle, and appends geofenceSummary to map.description. Throws ConfigError
/// at the fence's line for a WGS84 fence or an AMSL altitude on a map without a CRS (or a CRS
/// PROJ cannot use, or a vertex outside its domain), a fence entirely outside the map, and an
/// airspace band that leaves no layer of the map free. A fence partly outside the map adds a
/// warning to map.warnings. Does nothing when the config has neither.
void applyGeofences(UrbanMap& map);

/// One line on the applied fences and band, e.g. "geofence tower: 1240 cells (up to z 12);
/// airspace: ceiling 15 m AGL (z 15), 30000 cells outside"; "" when there are none.
std::string geofenceSummary(const UrbanMap& map);

}  // namespace skyplan
