"""Map.plan, Map.plan_many and Map.from_config release the GIL: other Python threads run."""
import threading
import time

import numpy as np

import skyplan


def long_map():
    # An open 100 x 100 x 30 box whose goal is walled in: the traditional A* expands every
    # reachable cell (300,000) before it answers no_path (a long search with a known end).
    occ = np.zeros((100, 100, 30), dtype=bool)
    occ[90:95, 90:95, 10:15] = True
    occ[91:94, 91:94, 11:14] = False
    return skyplan.Map.from_occupancy(occ, 1.0, buffer=0.0)


def max_gap_while(fn):
    """Runs fn() in a thread; returns (its seconds, the largest pause of this thread meanwhile)."""
    done = threading.Event()
    box = {}

    def work():
        t0 = time.perf_counter()
        box["result"] = fn()
        box["seconds"] = time.perf_counter() - t0
        done.set()

    t = threading.Thread(target=work)
    t.start()
    last, gap, ticks = time.perf_counter(), 0.0, 0
    while not done.is_set():
        now = time.perf_counter()
        gap = max(gap, now - last)
        last = now
        ticks += 1
    t.join()
    return box["seconds"], gap, ticks, box["result"]


def test_plan_releases_the_gil():
    m = long_map()
    seconds, gap, ticks, r = max_gap_while(
        lambda: m.plan((2.5, 2.5, 2.5), (92.5, 92.5, 12.5), preset="traditional", time_limit=None))
    assert r.status == "no_path"
    assert seconds > 0.2, "the query is too short to tell"
    # Holding the GIL would stop this loop for the whole search; released, it keeps ticking
    # (pauses up to Python's switch interval, 5 ms, when the thread takes the GIL back).
    assert gap < 0.5 * seconds and ticks > 1000


def test_plan_many_releases_the_gil():
    m = long_map()
    starts = [(2.5, 2.5, 2.5), (2.5, 2.5, 2.5)]
    goals = [(92.5, 92.5, 12.5), (50.5, 50.5, 5.5)]
    seconds, gap, ticks, rs = max_gap_while(
        lambda: m.plan_many(starts, goals, threads=1, preset="traditional", time_limit=None))
    assert [r.status for r in rs] == ["no_path", "solved"]
    assert seconds > 0.2 and gap < 0.5 * seconds and ticks > 1000


def test_threads_share_one_map(city25):
    starts = [city25.start] * 8
    goals = [city25.goal] * 8
    out = [None] * 8

    def work(i):
        out[i] = city25.plan(starts[i], goals[i])

    ts = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for r in out:
        np.testing.assert_array_equal(r.waypoints, out[0].waypoints)
