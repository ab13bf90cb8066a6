#!/usr/bin/env python3
"""Rendering benchmark of planviz on a city1k-sized scene (target: the 3D view in <= 30 s).

  python3 apps/benchmarks/planviz_city1k.py [SCENE.json] [--out DIR] [--repeat N]

Without SCENE it renders a synthetic 1000 x 1000 x 100 m city of about 5000 boxes (one building
per 14 m block: denser than data/city1k.cfg's ~20 % footprint cover, so a harder case) with two
paths. Each figure is timed as a whole `planviz scene` run (interpreter start, matplotlib import,
drawing, PNG writing): the wall time a user waits. Prints seconds; the best of N repeats.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PLANVIZ_DIR = os.path.normpath(os.path.join(HERE, "..", "planviz"))
PLANVIZ = os.path.join(PLANVIZ_DIR, "planviz")
sys.path.insert(0, PLANVIZ_DIR)
import synthetic_scene  # noqa: E402

TARGET_3D_SECONDS = 30.0


def python_with_matplotlib():
    for py in (sys.executable, "/usr/bin/python3"):
        if py and subprocess.run([py, "-c", "import matplotlib"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL).returncode == 0:
            return py
    sys.exit("planviz_city1k: no python3 with matplotlib (install python3-matplotlib)")


def timed(py, args, repeat):
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run([py, PLANVIZ] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True)
        dt = time.perf_counter() - t0
        if r.returncode != 0:
            sys.exit("planviz failed: %s" % r.stderr.strip())
        best = dt if best is None else min(best, dt)
    return best


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene", nargs="?", help="scene file (default: synthetic city1k)")
    p.add_argument("--out", help="folder for the pictures (default: a temporary one)")
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args()
    py = python_with_matplotlib()
    out = a.out or tempfile.mkdtemp(prefix="planviz-city1k-")
    os.makedirs(out, exist_ok=True)
    scene = a.scene
    if scene is None:
        doc = synthetic_scene.make_scene(size=1000.0, height=100.0, pitch=14.0, seed=1000,
                                         footprint=(5.0, 12.0))
        scene = os.path.join(out, "synthetic_city1k.json")
        with open(scene, "w") as f:
            json.dump(doc, f)
    with open(scene) as f:
        nboxes = len(json.load(f)["map"]["obstacle_boxes"])
    print("planviz_city1k: %s, %d boxes, best of %d runs, 1200 x 900 px" % (scene, nboxes,
                                                                          a.repeat))
    rows = [("3d view", ["--only", "3d"]),
            ("3d view + buffer", ["--only", "3d", "--buffer"]),
            ("top view", ["--only", "top"]),
            ("altitude", ["--only", "altitude"]),
            ("all three + buffer", ["--buffer"])]
    results = {}
    for name, extra in rows:
        results[name] = timed(py, ["scene", scene, "--out", out] + extra, a.repeat)
        print("  %-20s %6.2f s" % (name, results[name]))
    print("  3d view target <= %.0f s: %s (%.1fx margin)"
          % (TARGET_3D_SECONDS, "met" if results["3d view"] <= TARGET_3D_SECONDS else "MISSED",
             TARGET_3D_SECONDS / results["3d view"]))
    print("  pictures in %s" % out)


if __name__ == "__main__":
    main()
