"""skyplan: UAV route planning through cities (Python bindings of the C++ library).

    >>> import skyplan
    >>> m = skyplan.Map.from_config("data/city25.cfg")
    >>> r = m.plan(m.start, m.goal, preset="fast")
    >>> r.status, r.length, r.waypoints.shape
    ('solved', ..., (n, 3))

Maps come from a config file (Map.from_config) or from an occupancy array (Map.from_occupancy);
Map.classes is a read-only numpy view of the voxel classes (0 free, 1 buffer, 2 obstacle) without
a copy; Map.plan / Map.plan_many plan with the GIL released; Map.trajectory makes the flyable trajectory
of a route and Map.export writes it as a mission (.plan, .waypoints, .geojson, .kml, .csv). The C++ errors arrive as the
exception classes below (ConfigError, MapError, GridError, ...), with the same messages.
docs/python.md describes the whole API, the Dask example and the benchmark.
"""

from ._skyplan import (  # noqa: F401
    DEFAULT_TIME_LIMIT,
    PRESETS,
    ConfigError,
    ExportError,
    GeoError,
    GridError,
    Map,
    MapError,
    OutputError,
    PlanResult,
    Query,
    QueryFileError,
    SearchParams,
    SkyplanError,
    Trajectory,
    VehicleLimits,
    read_query_file,
)

__all__ = [
    "DEFAULT_TIME_LIMIT",
    "PRESETS",
    "ConfigError",
    "ExportError",
    "GeoError",
    "GridError",
    "Map",
    "MapError",
    "OutputError",
    "PlanResult",
    "Query",
    "QueryFileError",
    "SearchParams",
    "SkyplanError",
    "Trajectory",
    "VehicleLimits",
    "batch_line",
    "read_query_file",
]


def batch_line(query, result, wgs84=None):
    """The JSON object `skyplan batch` writes for one query (docs/formats.md), as a dict.

    `query` is a Query (Map.read_queries) or a dict of read_query_file whose 'error' says why it
    is invalid ('' when valid), `result` its PlanResult (None for an invalid query), `wgs84` the
    (n, 4) array of Map.to_wgs84(result.waypoints) for a map with a CRS, else None.
    """
    def get(key):
        return query[key] if isinstance(query, dict) else getattr(query, key)

    line = {"id": get("id"), "line": get("line")}
    if get("error"):
        line.update(status="invalid_query", message=get("error"), waypoints=[])
        return line
    line["status"] = result.status
    if not result.solved:
        line["message"] = result.message
    line["planning_seconds"] = result.planning_seconds
    line["length"] = result.length
    line["flight_cost"] = result.flight_cost
    line["safety_cost"] = result.safety_cost
    line["expansions"] = result.expansions
    line["waypoints"] = result.waypoints.tolist()
    if wgs84 is not None:
        line["waypoints_wgs84"] = [
            {"lat": g[0], "lon": g[1], "alt_amsl": g[2], "alt_agl": g[3]} for g in wgs84.tolist()]
    return line
