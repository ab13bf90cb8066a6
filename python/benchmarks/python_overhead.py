#!/usr/bin/env python3
"""What the Python call adds to a fast-preset city25 query (target: at most 5 %).

    PYTHONPATH=build/python python3 python/benchmarks/python_overhead.py [--queries N] [--repeats R]

The same queries are planned in the same process by a C++ loop (Map._time_plans_cpp: the search
Map.plan runs, one pooled GridSearch, timed in C++) and by a Python loop of Map.plan calls
(argument conversion, GIL release, the result object and its waypoint array included), with the
clearance figure (the default, as the tools) and without it (clearance=False: the search alone,
where a fixed cost weighs most). Two query sets: data/city25.cfg's own query repeated, and random
pairs of free cell centres; each runs --repeats times, C++ and Python alternating per block of 50
queries, and the median ratio is reported. A third set, queries refused before any search, shows
the fixed cost of one call in microseconds. Prints figures; asserts nothing.
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

import skyplan

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def random_queries(m, n, seed):
    rng = np.random.default_rng(seed)
    free = np.argwhere(m.classes == 0)
    pick = free[rng.integers(0, len(free), size=(n, 2))]
    centre = lambda ijk: np.asarray(m.origin) + (ijk + 0.5) * m.resolution  # noqa: E731
    return centre(pick[:, 0]).tolist(), centre(pick[:, 1]).tolist()


def python_loop(m, starts, goals, clearance):
    plan = m.plan
    t0 = time.perf_counter()
    for s, g in zip(starts, goals):
        plan(s, g, preset="fast", clearance=clearance)
    return time.perf_counter() - t0


def measure(m, name, starts, goals, repeats, clearance=True, block=50):
    """Median over the repeats of Python time / C++ time; C++ and Python alternate per block of
    queries, so that a change of the machine's load meets both alike."""
    m._time_plans_cpp(starts, goals, clearance=clearance)  # warm-up: the pooled search, caches
    python_loop(m, starts, goals, clearance)
    ratios, cpp_all, py_all = [], [], []
    for _ in range(repeats):
        c = p = 0.0
        for i in range(0, len(starts), block):
            s, g = starts[i:i + block], goals[i:i + block]
            c += m._time_plans_cpp(s, g, clearance=clearance)
            p += python_loop(m, s, g, clearance)
        ratios.append(p / c)
        cpp_all.append(c)
        py_all.append(p)
    c, p, r = statistics.median(cpp_all), statistics.median(py_all), statistics.median(ratios)
    n = len(starts)
    print("%-26s %6d queries: C++ %8.2f us/query, Python %8.2f us/query, Python / C++ %.4f "
          "(%+.2f %%, %+.2f us per call)" % (name, n, 1e6 * c / n, 1e6 * p / n, r,
                                             100 * (r - 1), 1e6 * (p - c) / n))
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default=os.path.join(ROOT, "data", "city25.cfg"))
    ap.add_argument("--queries", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    m = skyplan.Map.from_config(a.config)
    print("python_overhead: %s, fast preset, median of %d repeats, Python %s" % (
        m.description, a.repeats, sys.version.split()[0]))
    n = a.queries
    starts, goals = [m.start] * (n // 4), [m.goal] * (n // 4)
    ratios = [measure(m, "the config's query", starts, goals, a.repeats),
              measure(m, "  clearance=False", starts, goals, a.repeats, clearance=False),
              measure(m, "random free pairs", *random_queries(m, n, 2026), a.repeats),
              measure(m, "  clearance=False", *random_queries(m, n, 2026), a.repeats,
                      clearance=False)]
    # The fixed cost of a call: a query the search refuses at once (start outside the map).
    out = [(-1.0, -1.0, -1.0)] * n
    measure(m, "refused at once (no search)", out, [m.goal] * n, a.repeats, clearance=False)
    worst = max(ratios)
    print("python_overhead: worst Python / C++ %.4f: the Python call adds %.2f %% (target <= 5 %%)"
          % (worst, 100 * (worst - 1)))


if __name__ == "__main__":
    main()
