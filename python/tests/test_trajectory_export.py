"""Map.trajectory against `skyplan plan --trajectory --json` and the limits; Map.export against
`skyplan plan --export` (byte-identical files) and its errors."""
import json
import os

import numpy as np
import pytest

import skyplan
from test_gil import this_thread_keeps_running


@pytest.fixture(scope="module")
def delft_cfg(data_dir):
    return os.path.join(data_dir, "delft_fenced.cfg")


@pytest.fixture(scope="module")
def delft(delft_cfg):
    return skyplan.Map.from_config(delft_cfg)


def test_trajectory_equals_skyplan_plan_trajectory_json(city25, tool, city25_cfg):
    r = city25.plan(city25.start, city25.goal)
    tr = city25.trajectory(r)
    out = tool("plan", "--config", city25_cfg, "--trajectory", "--json")
    assert out.returncode == 0, out.stderr
    j = json.loads(out.stdout)
    assert r.waypoints.tolist() == j["waypoints"]
    jt = j["trajectory"]
    for key in ("duration", "length", "max_speed", "max_accel", "max_climb", "max_descent",
                "buffer_cost"):
        assert getattr(tr, key) == pytest.approx(jt[key], abs=1e-9), key
    assert tr.collision_free == jt["collision_free"] is True
    assert tr.limits.to_dict() == jt["limits"] and tr.limits == city25.vehicle_limits
    for key in ("waypoint_times", "waypoint_deviations", "leg_speeds"):
        np.testing.assert_allclose(getattr(tr, key), jt[key], rtol=0, atol=1e-9, err_msg=key)
    s = jt["samples"]
    assert tr.t.shape == (len(s),) and tr.positions.shape == (len(s), 3)
    cols = lambda *k: np.array([[x[c] for c in k] for x in s])  # noqa: E731
    np.testing.assert_allclose(tr.t, cols("t")[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(tr.positions, cols("x", "y", "z"), rtol=0, atol=1e-9)
    np.testing.assert_allclose(tr.velocities, cols("vx", "vy", "vz"), rtol=0, atol=1e-9)
    np.testing.assert_allclose(tr.accelerations, cols("ax", "ay", "az"), rtol=0, atol=1e-9)
    # An array of the same waypoints gives the same trajectory; evaluate agrees with the samples.
    tr2 = city25.trajectory(np.array(j["waypoints"]))
    np.testing.assert_array_equal(tr2.positions, tr.positions)
    np.testing.assert_array_equal(tr.waypoints, r.waypoints)
    assert not tr.positions.flags.writeable and not tr.t.flags.writeable
    p, v, a = tr.evaluate(tr.t[7])
    np.testing.assert_allclose(p, tr.positions[7], atol=1e-12)
    np.testing.assert_allclose(v, tr.velocities[7], atol=1e-12)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_trajectory_respects_limits(city25, seed):
    limits = skyplan.VehicleLimits(max_speed=4.0, max_accel=1.5, max_climb=1.0, max_descent=0.7)
    rng = np.random.default_rng(seed)
    free = np.argwhere(city25.classes == 0)
    ends = np.asarray(city25.origin) + (free[rng.integers(0, len(free), size=(4, 2))] + 0.5)
    solved = 0
    for start, goal in ends:
        r = city25.plan(start, goal)
        if not r.solved:
            continue
        solved += 1
        for dev in (0.0, 2.0):
            tr = city25.trajectory(r, limits=limits, sample_dt=0.05, max_deviation=dev)
            speed = np.linalg.norm(tr.velocities, axis=1)
            assert speed.max() <= limits.max_speed * 1.01
            assert tr.max_speed <= limits.max_speed * (1 + 1e-9)
            assert np.linalg.norm(tr.accelerations, axis=1).max() <= limits.max_accel * 1.01
            assert tr.velocities[:, 2].max() <= limits.max_climb * 1.01
            assert (-tr.velocities[:, 2]).max() <= limits.max_descent * 1.01
            assert tr.t[0] == 0.0 and tr.t[-1] == pytest.approx(tr.duration)
            assert np.all(np.diff(tr.t) > 0)
            np.testing.assert_allclose(tr.positions[0], r.waypoints[0], atol=1e-9)
            np.testing.assert_allclose(tr.positions[-1], r.waypoints[-1], atol=1e-9)
            assert speed[0] == pytest.approx(0.0, abs=1e-9)
            assert speed[-1] == pytest.approx(0.0, abs=1e-9)
            assert len(tr.leg_speeds) == len(r.waypoints) - 1
            assert tr.collision_free
    assert solved >= 2


def test_trajectory_bad_arguments(city25):
    r = city25.plan(city25.start, city25.goal)
    with pytest.raises(ValueError, match="sample_dt"):
        city25.trajectory(r, sample_dt=0.0)
    with pytest.raises(ValueError, match="max_deviation"):
        city25.trajectory(r, max_deviation=-1.0)
    with pytest.raises(ValueError, match="max_speed"):
        city25.trajectory(r, limits=skyplan.VehicleLimits(max_speed=-1.0))
    with pytest.raises(ValueError, match="at least 2 waypoints"):
        city25.trajectory([[5.5, 5.5, 1.5]])
    with pytest.raises(TypeError, match="did you mean 'max_speed'"):
        skyplan.VehicleLimits(max_sped=3.0)
    bad = city25.plan((-50, 0, 0), city25.goal)
    with pytest.raises(ValueError, match="not solved"):
        city25.trajectory(bad)


def test_trajectory_releases_the_gil():
    m = skyplan.Map.from_occupancy(np.zeros((100, 100, 30), bool), 1.0, buffer=0.0)
    rng = np.random.default_rng(1)
    w = rng.uniform(5, 95, (30000, 3))
    w[:, 2] = rng.uniform(3, 27, len(w))
    tr = this_thread_keeps_running(lambda: m.trajectory(w, sample_dt=10.0))
    assert tr.collision_free and len(tr.waypoint_times) == len(w)


@pytest.mark.parametrize("ext,altitude", [(".plan", "home"), (".plan", "amsl"),
                                          (".waypoints", "home"), (".geojson", "home"),
                                          (".kml", "amsl"), (".csv", "home")])
def test_export_equals_skyplan_plan_export(delft, delft_cfg, tool, tmp_path, ext, altitude):
    cli, py = str(tmp_path / ("cli" + ext)), str(tmp_path / ("py" + ext))
    out = tool("plan", "--config", delft_cfg, "--export", cli, "--export-altitude", altitude)
    assert out.returncode == 0, out.stderr
    r = delft.plan(delft.start, delft.goal)
    assert delft.export(py, r, delft.trajectory(r), altitude=altitude) is None
    with open(cli, "rb") as a, open(py, "rb") as b:
        assert a.read() == b.read()
    if ext == ".plan":
        plan = json.load(open(py))
        assert plan["geoFence"]["polygons"], "the WGS84 no-fly zone is the .plan's geofence"


def test_export_errors(city25, delft, tmp_path):
    r = city25.plan(city25.start, city25.goal)
    path = str(tmp_path / "route.plan")
    with pytest.raises(skyplan.ExportError) as e:
        city25.export(path, r)
    assert str(e.value).startswith(path + ": the map has no CRS")
    assert isinstance(e.value, skyplan.SkyplanError)
    assert not os.path.exists(path)
    city25.export(str(tmp_path / "route.csv"), r.waypoints, city25.trajectory(r))  # metric: fine
    assert open(str(tmp_path / "route.csv")).readline().startswith("t,x,y,z")
    with pytest.raises(skyplan.ExportError, match="known extensions"):
        city25.export(str(tmp_path / "route.gpx"), r)
    with pytest.raises(ValueError, match="altitude must be home or amsl"):
        city25.export(str(tmp_path / "route.csv"), r, altitude="agl")
    with pytest.raises(ValueError, match="made for other waypoints"):
        city25.export(str(tmp_path / "route.csv"), r.waypoints[:-1], city25.trajectory(r))
    with pytest.raises(skyplan.OutputError):
        d = delft.plan(delft.start, delft.goal)
        delft.export(str(tmp_path / "no" / "such" / "dir.plan"), d)
