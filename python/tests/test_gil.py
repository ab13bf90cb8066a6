"""Map.plan, Map.plan_many and Map.from_config release the GIL: other Python threads run."""
import os
import threading
import time

import numpy as np

import skyplan


def long_map():
    # An open 120 x 120 x 30 box whose goal is walled in: the traditional A* expands every
    # reachable cell (430,000) before it answers no_path (a long search with a known end).
    occ = np.zeros((120, 120, 30), dtype=bool)
    occ[90:95, 90:95, 10:15] = True
    occ[91:94, 91:94, 11:14] = False
    return skyplan.Map.from_occupancy(occ, 1.0, buffer=0.0)


def ticks_while(fn):
    """Runs fn() in a thread while this thread counts loop turns; (fn's seconds, turns per
    second of this thread meanwhile, fn's result)."""
    done = threading.Event()
    box = {}

    def work():
        t0 = time.perf_counter()
        box["result"] = fn()
        box["seconds"] = time.perf_counter() - t0
        done.set()

    t = threading.Thread(target=work)
    t0 = time.perf_counter()
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
    wall = time.perf_counter() - t0
    t.join()
    return box["seconds"], ticks / wall, box["result"]


def this_thread_keeps_running(fn):
    """fn()'s result, after checking that this thread ran at least a quarter as fast while fn ran
    in another thread as while that thread only sleeps (which releases the GIL). A call that
    holds the GIL stops this thread but for the interpreter's rare switches: about 2 % here."""
    _, rate_sleep, _ = ticks_while(lambda: time.sleep(0.2))
    seconds, rate, result = ticks_while(fn)
    assert seconds > 0.05, "the call is too short to tell"
    assert rate > 0.25 * rate_sleep, "this thread ran %.1f %% as fast: the GIL was held" % (
        100 * rate / rate_sleep)
    return result


def test_plan_releases_the_gil():
    m = long_map()
    r = this_thread_keeps_running(
        lambda: m.plan((2.5, 2.5, 2.5), (92.5, 92.5, 12.5), preset="traditional", time_limit=None))
    assert r.status == "no_path"


def test_plan_many_releases_the_gil():
    m = long_map()
    starts = [(2.5, 2.5, 2.5), (2.5, 2.5, 2.5)]
    goals = [(92.5, 92.5, 12.5), (50.5, 50.5, 5.5)]
    rs = this_thread_keeps_running(
        lambda: m.plan_many(starts, goals, threads=1, preset="traditional", time_limit=None))
    assert [r.status for r in rs] == ["no_path", "solved"]


def test_from_config_releases_the_gil(data_dir):
    m = this_thread_keeps_running(
        lambda: skyplan.Map.from_config(os.path.join(data_dir, "city1k.cfg")))
    assert m.shape[0] >= 1000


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
