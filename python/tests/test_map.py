"""Maps from config files and from occupancy arrays; the classes view; distances."""
import gc

import numpy as np
import pytest

import skyplan


def test_from_config_city25(city25, tool, city25_cfg):
    assert city25.shape == (100, 100, 20)
    assert city25.resolution == 1.0
    assert city25.origin == (0.0, 0.0, 0.0)
    assert city25.max_corner == (100.0, 100.0, 20.0)
    assert city25.buffer == 1.0
    assert city25.start == (5.5, 5.5, 1.5) and city25.goal == (89.5, 89.5, 1.5)
    assert city25.config_path == city25_cfg
    assert city25.crs == ""
    r = tool("map", "--config", city25_cfg, "--json")
    assert r.returncode == 0, r.stderr
    import json
    j = json.loads(r.stdout)
    assert city25.description == j["description"]
    c = city25.counts()
    assert (c["free"], c["buffer"], c["obstacle"]) == (
        j["voxels"]["free"], j["voxels"]["buffer"], j["voxels"]["obstacle"])
    assert sum(c.values()) == 100 * 100 * 20


def test_classes_is_a_view_without_copy(city25):
    a = city25.classes
    b = city25.classes
    assert a.dtype == np.uint8 and a.shape == (100, 100, 20)
    assert np.shares_memory(a, b)  # both views of the grid's one storage
    assert not a.flags.writeable and not a.flags.owndata
    with pytest.raises(ValueError):
        a[0, 0, 0] = 2
    counts = city25.counts()
    assert int((a == 0).sum()) == counts["free"]
    assert int((a == 1).sum()) == counts["buffer"]
    assert int((a == 2).sum()) == counts["obstacle"]


def test_classes_view_keeps_the_map_alive(city25_cfg):
    m = skyplan.Map.from_config(city25_cfg)
    view = m.classes
    expected = view.copy()
    del m
    gc.collect()
    np.testing.assert_array_equal(view, expected)  # the storage is still the map's


def test_classes_index_order_is_x_y_z():
    occ = np.zeros((4, 5, 6), dtype=bool)
    occ[3, 1, 5] = True
    m = skyplan.Map.from_occupancy(occ, 0.5, origin=(10, 20, 30), buffer=0.0)
    assert m.shape == (4, 5, 6)
    assert m.classes[3, 1, 5] == 2 and int(m.classes.sum()) == 2
    # the cell (3, 1, 5) spans origin + (3, 1, 5) * 0.5 .. + 0.5: its centre is an obstacle
    assert m.distances([[10 + 1.75, 20 + 0.75, 30 + 2.75]])[0] == 0.0
    assert m.distances([[10 + 1.75 - 1.0, 20 + 0.75, 30 + 2.75]])[0] == pytest.approx(0.75)


def test_from_occupancy_round_trip_of_classes(city25):
    occ = city25.classes == 2
    m = skyplan.Map.from_occupancy(occ, city25.resolution, origin=city25.origin,
                                   buffer=city25.buffer)
    np.testing.assert_array_equal(m.classes, city25.classes)  # the same buffer as the C++ map
    # any integer or bool array, in either memory order
    m2 = skyplan.Map.from_occupancy(np.ascontiguousarray(occ.astype(np.int32)), 1.0, buffer=1.0)
    np.testing.assert_array_equal(m2.classes, city25.classes)
    r1 = city25.plan(city25.start, city25.goal)
    r2 = m.plan(city25.start, city25.goal)
    np.testing.assert_array_equal(r1.waypoints, r2.waypoints)


def test_buffer_is_the_26_neighbour_ring_for_one_cell():
    occ = np.zeros((5, 5, 5), dtype=np.uint8)
    occ[2, 2, 2] = 1
    m = skyplan.Map.from_occupancy(occ, 1.0, buffer=1.0)
    c = m.classes
    assert c[2, 2, 2] == 2
    ring = c[1:4, 1:4, 1:4].copy()
    ring[1, 1, 1] = 1
    assert (ring == 1).all()
    assert int((c == 1).sum()) == 26
    wide = skyplan.Map.from_occupancy(occ, 1.0, buffer=2.0)
    assert int((wide.classes == 1).sum()) > 26
    none = skyplan.Map.from_occupancy(occ, 1.0, buffer=0.0)
    assert int((none.classes == 1).sum()) == 0


def test_distances(city25):
    d = city25.distances()
    assert d.shape == city25.shape and d.dtype == np.float64
    assert (d[city25.classes == 2] == 0).all()
    assert (d[city25.classes != 2] > 0).all()
    # buffer cells (width 1 m) lie within 1 m of an obstacle cube, free cells farther
    assert (d[city25.classes == 1] <= 1.0 + 1e-12).all()
    assert (d[city25.classes == 0] > 1.0).all()
    pts = np.array([[5.5, 5.5, 1.5], [89.5, 89.5, 1.5]])
    np.testing.assert_array_equal(city25.distances(pts), [d[5, 5, 1], d[89, 89, 1]])


def test_from_occupancy_bad_arguments():
    with pytest.raises(ValueError, match="3-D array"):
        skyplan.Map.from_occupancy(np.zeros((4, 4)), 1.0)
    with pytest.raises(ValueError, match="origin must be three numbers"):
        skyplan.Map.from_occupancy(np.zeros((4, 4, 4)), 1.0, origin=(0, 0))
    with pytest.raises(ValueError, match="buffer"):
        skyplan.Map.from_occupancy(np.zeros((4, 4, 4)), 1.0, buffer=-1)
    with pytest.raises(skyplan.GridError) as e:
        skyplan.Map.from_occupancy(np.zeros((4, 4, 4)), 0.0)
    assert isinstance(e.value, ValueError) and isinstance(e.value, skyplan.SkyplanError)
