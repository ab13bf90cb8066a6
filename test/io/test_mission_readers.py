#!/usr/bin/env python3
"""Reads skyplan's mission exports with the readers ground stations and GIS tools use.

Usage: test_mission_readers.py DIR, where DIR holds the files of export_mission_fixtures and its
expected.json (the missions' inputs). Readers: pymavlink's mission loader (mavwp.MAVWPLoader) for
.waypoints; json and the fields QGroundControl documents and its loader requires
(MissionController::_loadJsonMissionFileV2, MissionItem::load, QGCFencePolygon) for .plan; the
geojson package for .geojson; fastkml, validating against the OGC KML 2.2 schema, for .kml; csv
for .csv. Prints 'N passed, N failed' and exits 1 on any failure.
"""
import csv
import json
import math
import os
import sys
import traceback

from fastkml import kml
import geojson
from pymavlink import mavwp

DEG = 5e-10  # the files hold 9 decimals of a degree
M = 5e-4  # and 3 of a metre

CMD_WAYPOINT, CMD_LAND, CMD_TAKEOFF, CMD_CHANGE_SPEED = 16, 21, 22, 178


def close(a, b, tol, what):
    assert a is not None and math.isclose(a, b, rel_tol=0.0, abs_tol=tol), f"{what}: {a} != {b}"


def expected_items(m):
    """(command, latitude, longitude, altitude or speed) in the order the vehicle flies them."""
    wps = m["waypoints"]
    home = wps[0]["alt_amsl"] - wps[0]["alt_agl"]

    def ref(amsl):
        return amsl if m["reference"] == "amsl" else amsl - home

    items = [(CMD_TAKEOFF, wps[0]["lat"], wps[0]["lon"], ref(wps[0]["alt_amsl"]))]
    speeds = m["leg_speeds"]
    for i in range(1, len(wps)):
        if speeds and (i == 1 or speeds[i - 1] != speeds[i - 2]):
            items.append((CMD_CHANGE_SPEED, None, None, speeds[i - 1]))
        items.append((CMD_WAYPOINT, wps[i]["lat"], wps[i]["lon"], ref(wps[i]["alt_amsl"])))
    if m["land"]:
        last = wps[-1]
        items.append((CMD_LAND, last["lat"], last["lon"], ref(last["alt_amsl"] - last["alt_agl"])))
    return items


def check_waypoints(path, m):
    loader = mavwp.MAVWPLoader()
    n = loader.load(path)
    items = expected_items(m)
    assert n == len(items) + 1, f"{path}: pymavlink read {n} items, expected {len(items) + 1}"
    home = loader.wp(0)
    wp0 = m["waypoints"][0]
    assert (home.seq, home.current, home.frame, home.command) == (0, 1, 0, CMD_WAYPOINT)
    close(home.x, wp0["lat"], DEG, "home latitude")
    close(home.y, wp0["lon"], DEG, "home longitude")
    close(home.z, wp0["alt_amsl"] - wp0["alt_agl"], M, "home altitude")
    frame = 0 if m["reference"] == "amsl" else 3
    for i, (cmd, lat, lon, alt) in enumerate(items, start=1):
        w = loader.wp(i)
        assert w.seq == i and w.command == cmd and w.autocontinue == 1, f"{path} item {i}: {w}"
        if cmd == CMD_CHANGE_SPEED:
            assert w.frame == 2 and w.param1 == 1 and w.param3 == -1, f"{path} item {i}: {w}"
            close(w.param2, alt, M, f"{path} item {i} speed")
        else:
            assert w.frame == frame, f"{path} item {i}: frame {w.frame}, expected {frame}"
            close(w.x, lat, DEG, f"{path} item {i} latitude")
            close(w.y, lon, DEG, f"{path} item {i} longitude")
            close(w.z, alt, M, f"{path} item {i} altitude")
    return loader


def check_plan(path, m, loader):
    with open(path) as f:
        plan = json.load(f)
    assert plan["fileType"] == "Plan" and plan["version"] == 1
    assert isinstance(plan["groundStation"], str)
    mission = plan["mission"]
    assert mission["version"] == 2
    assert mission["firmwareType"] == m["autopilot"] and mission["vehicleType"] == 2
    for key in ("cruiseSpeed", "hoverSpeed"):
        assert isinstance(mission[key], (int, float)) and mission[key] > 0
    amsl = m["reference"] == "amsl"
    assert mission["globalPlanAltitudeMode"] == (2 if amsl else 1)
    home = mission["plannedHomePosition"]
    assert len(home) == 3 and all(isinstance(v, (int, float)) for v in home)
    wp0 = m["waypoints"][0]
    close(home[0], wp0["lat"], DEG, "plannedHomePosition latitude")
    close(home[1], wp0["lon"], DEG, "plannedHomePosition longitude")
    close(home[2], wp0["alt_amsl"] - wp0["alt_agl"], M, "plannedHomePosition altitude (AMSL)")
    items = mission["items"]
    assert len(items) == len(expected_items(m)) and len(items) >= 1
    for i, it in enumerate(items):
        # MissionItem::load's required keys and types
        assert it["type"] == "SimpleItem"
        assert isinstance(it["frame"], int) and isinstance(it["command"], int)
        assert isinstance(it["autoContinue"], bool) and it["autoContinue"]
        assert it["doJumpId"] == i + 1
        assert len(it["params"]) == 7
        assert all(p is None or isinstance(p, (int, float)) for p in it["params"])
        w = loader.wp(i + 1)  # the same item in the .waypoints file
        assert (it["command"], it["frame"]) == (w.command, w.frame), f"{path} item {i}"
        for k, v in enumerate((w.param1, w.param2, w.param3, w.param4, w.x, w.y, w.z)):
            p = it["params"][k]
            close(0.0 if p is None else p, v, 1e-12, f"{path} item {i} param {k + 1} vs .waypoints")
        if it["command"] != CMD_CHANGE_SPEED:
            assert it["AltitudeMode"] == (2 if amsl else 1) and it["Altitude"] == it["params"][6]
    fence = plan["geoFence"]
    assert fence["version"] == 2 and fence["circles"] == []
    assert len(fence["polygons"]) == len(m["fences"])
    for got, want in zip(fence["polygons"], m["fences"]):
        assert got["version"] == 1 and got["inclusion"] is want["inclusion"]
        assert len(got["polygon"]) == len(want["ring"])
        for (lat, lon), (wlat, wlon) in zip(got["polygon"], want["ring"]):
            close(lat, wlat, DEG, "fence latitude")
            close(lon, wlon, DEG, "fence longitude")
    assert plan["rallyPoints"] == {"points": [], "version": 2}


def check_geojson(path, m):
    # The package rounds coordinates to geojson.geometry.DEFAULT_PRECISION (6) decimals as it
    # loads them; the files hold 9, so read them at 9.
    geojson.geometry.DEFAULT_PRECISION = 9
    with open(path) as f:
        doc = geojson.load(f)
    assert isinstance(doc, geojson.FeatureCollection), type(doc)
    assert doc.is_valid, doc.errors()
    wps = m["waypoints"]
    features = doc["features"]
    lines = [f for f in features if isinstance(f.geometry, geojson.LineString)]
    points = [f for f in features if isinstance(f.geometry, geojson.Point)]
    assert len(lines) == (1 if len(wps) >= 2 else 0) and len(points) == len(wps)
    coords = lines[0].geometry.coordinates if lines else []
    for i, wp in enumerate(wps):
        for c in ([coords[i]] if lines else []) + [points[i].geometry.coordinates]:
            assert len(c) == 3
            close(c[0], wp["lon"], DEG, f"{path} waypoint {i} longitude (RFC 7946: lon first)")
            close(c[1], wp["lat"], DEG, f"{path} waypoint {i} latitude")
            close(c[2], wp["alt_amsl"], M, f"{path} waypoint {i} altitude")
        props = points[i].properties
        assert props["index"] == i
        close(props["alt_agl"], wp["alt_agl"], M, "alt_agl")
        for k in ("x", "y", "z"):
            close(props[k], wp[k], M, k)


def check_kml(path, m):
    doc = kml.KML.parse(path, validate=True)  # against the OGC KML 2.2 schema
    document = doc.features[0]
    if m["name"]:
        assert document.name == m["name"], document.name
    amsl = m["reference"] == "amsl"
    placemarks = list(document.features)
    wps = m["waypoints"]
    assert len(placemarks) == len(wps) + (1 if len(wps) >= 2 else 0)
    for pm in placemarks:
        assert pm.kml_geometry.altitude_mode.value == ("absolute" if amsl else "relativeToGround")
    routes = [pm for pm in placemarks if pm.name == "route"]
    points = [pm for pm in placemarks if pm.name != "route"]
    line = list(routes[0].geometry.coords) if routes else []
    for i, wp in enumerate(wps):
        alt = wp["alt_amsl"] if amsl else wp["alt_agl"]
        for c in ([line[i]] if routes else []) + [points[i].geometry.coords[0]]:
            close(c[0], wp["lon"], DEG, f"{path} waypoint {i} longitude")
            close(c[1], wp["lat"], DEG, f"{path} waypoint {i} latitude")
            close(c[2], alt, M, f"{path} waypoint {i} altitude")


def check_csv(path, m):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "x", "y", "z", "lat", "lon", "alt", "vx", "vy", "vz"], rows[0]
    body = rows[1:]
    if m["samples"]:
        want = m["samples"]
    else:
        want = [[None, w["x"], w["y"], w["z"]] + ([w["lat"], w["lon"], w["alt_amsl"]] if w["has_geo"] else [None] * 3)
                + [None] * 3 for w in m["waypoints"]]
    assert len(body) == len(want)
    for r, w in zip(body, want):
        assert len(r) == 10
        for k in range(10):
            if w[k] is None:
                assert r[k] == "", f"{path}: column {rows[0][k]} '{r[k]}' should be empty"
            else:
                close(float(r[k]), w[k], DEG if k in (4, 5) else M, f"{path} column {rows[0][k]}")


def main():
    folder = sys.argv[1]
    with open(os.path.join(folder, "expected.json")) as f:
        expected = json.load(f)
    passed, failed = 0, 0

    def run(name, fn, *args):
        nonlocal passed, failed
        try:
            result = fn(*args)
            passed += 1
            return result
        except Exception:  # noqa: BLE001 - report every check, then fail
            failed += 1
            print(f"FAILED {name}:")
            traceback.print_exc()
            return None

    for name, m in sorted(expected.items()):
        base = os.path.join(folder, name)
        if not m["waypoints"][0]["has_geo"]:
            def metric_only():
                for ext in (".plan", ".waypoints", ".geojson", ".kml"):
                    assert not os.path.exists(base + ext), base + ext
                    msg = m["errors"][ext]
                    assert "no CRS" in msg and ".csv" in msg and ext in msg, msg
            run(f"{name}: geographic formats refused", metric_only)
            run(f"{name}.csv", check_csv, base + ".csv", m)
            continue
        loader = run(f"{name}.waypoints (pymavlink)", check_waypoints, base + ".waypoints", m)
        if loader is not None:
            run(f"{name}.plan", check_plan, base + ".plan", m, loader)
        run(f"{name}.geojson (geojson)", check_geojson, base + ".geojson", m)
        run(f"{name}.kml (fastkml)", check_kml, base + ".kml", m)
        run(f"{name}.csv", check_csv, base + ".csv", m)
    print(f"{passed} passed, {failed} failed")
    return 1 if failed or not passed else 0


if __name__ == "__main__":
    sys.exit(main())
