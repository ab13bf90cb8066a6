"""Tests of planviz (apps/planviz/planviz): every figure from a short run is a PNG of the requested
size, not blank, with the start and goal markers where the map coordinates put them; bad inputs
give a clear message naming the file and exit status 1.

Run from ctest (test/viz/CMakeLists.txt) or by hand:  cd test/viz && python3 -m unittest -v
Environment: PLANVIZ (the script), PLANVIZ_TEST_OUT (scratch folder), OMPL_BENCHMARK_STATISTICS.
"""

import atexit
import copy
import json
import math
import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PLANVIZ = os.environ.get("PLANVIZ", os.path.join(ROOT, "apps", "planviz", "planviz"))
DATA = os.path.join(HERE, "data")
OMPL_STATS = os.environ.get("OMPL_BENCHMARK_STATISTICS", "/usr/bin/ompl_benchmark_statistics")

sys.path.insert(0, os.path.dirname(PLANVIZ))
import synthetic_scene  # noqa: E402  (apps/planviz/synthetic_scene.py)

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import to_rgb  # noqa: E402

START_COLOR = "#00b050"
GOAL_COLOR = "#e4002b"
# PNG stores 8 bits a channel and the marker's centre pixel is fully covered (13 pt markers
# are 20 px wide at the 112 dpi planviz picks for 900 x 700), so its colour is the marker's face
# colour up to rounding: 0.03 is ~8 grey levels.
COLOR_TOL = 0.03
# Marker centres are drawn at sub-pixel positions and snapped by Agg: half a pixel, plus half a
# pixel of rounding in the image row/column we read.
POSITION_TOL_PX = 1.5
# A figure with axes, text and buildings has a pixel variance of ~0.02-0.1 (values in 0..1);
# a blank or single-colour picture has 0.
MIN_VARIANCE = 0.005


_BASE = os.environ.get("PLANVIZ_TEST_OUT")
if not _BASE:
    _BASE = tempfile.mkdtemp(prefix="planviz-test-")
    atexit.register(shutil.rmtree, _BASE, True)


def scratch_dir(name):
    path = os.path.join(_BASE, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def run_planviz(*args):
    return subprocess.run([sys.executable, PLANVIZ] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=300)


def png_size(path):
    """(width, height) from the PNG header; fails unless the file is a PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError("%s is not a PNG file" % path)
    return struct.unpack(">II", head[16:24])


def read_rgb(path):
    img = mpimg.imread(path)
    return img[:, :, :3]


def pixel(img, col_row):
    c, r = int(round(col_row[0] - 0.5)), int(round(col_row[1] - 0.5))
    return img[r, c]


def color_centroid(img, color, near, radius=30):
    """Centre (column, row) of the pixels of `color` within `radius` px of `near`."""
    c0, r0 = int(near[0]), int(near[1])
    r_lo, c_lo = max(r0 - radius, 0), max(c0 - radius, 0)
    win = img[r_lo:r0 + radius, c_lo:c0 + radius]
    mask = np.all(np.abs(win - np.array(to_rgb(color))) < COLOR_TOL, axis=2)
    rows, cols = np.nonzero(mask)
    if len(rows) == 0:
        return None, 0
    # +0.5: a pixel's centre is half a pixel into it
    return (c_lo + cols.mean() + 0.5, r_lo + rows.mean() + 0.5), len(rows)


def expected_pixel(box, xlim, ylim, x, y):
    """Image (column, row) of data point (x, y) in a linear 2D axes whose image box is
    [left, top, right, bottom]: computed here from the axes limits, not by matplotlib."""
    left, top, right, bottom = box
    return (left + (x - xlim[0]) / (xlim[1] - xlim[0]) * (right - left),
            bottom - (y - ylim[0]) / (ylim[1] - ylim[0]) * (bottom - top))


def path_length(pts):
    pts = np.asarray(pts, dtype=float)
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))


class FigureChecks(unittest.TestCase):
    def check_png(self, path, width, height):
        self.assertTrue(os.path.isfile(path), path + " not written")
        self.assertEqual(png_size(path), (width, height), path)
        img = read_rgb(path)
        self.assertEqual(img.shape[:2], (height, width))
        self.assertGreater(float(np.var(img)), MIN_VARIANCE, path + " looks blank")
        return img

    def check_marker(self, img, where, color, name, others=()):
        """The pixel at `where` has the marker colour and, unless another marker of that colour
        (`others`) is near enough to merge with it, the marker's pixels are centred there."""
        got = pixel(img, where)
        self.assertTrue(np.all(np.abs(got - np.array(to_rgb(color))) < COLOR_TOL),
                        "%s: pixel at %s is %s, expected %s" % (name, where, got, color))
        if any(o is not where and math.hypot(o[0] - where[0], o[1] - where[1]) < 60
               for o in others):
            return
        centre, n = color_centroid(img, color, where)
        self.assertGreater(n, 30, name + ": marker too small")  # a 13 px disc has ~100 px
        self.assertLess(abs(centre[0] - where[0]), POSITION_TOL_PX + 1.0, name)
        self.assertLess(abs(centre[1] - where[1]), POSITION_TOL_PX + 1.0, name)


class SceneFigures(FigureChecks):
    """planviz scene: Figure 4 (a) 3D view, (b) top view, (c) altitude."""

    W, H = 900, 700

    @classmethod
    def setUpClass(cls):
        cls.dir = scratch_dir("scene")
        scene = synthetic_scene.make_scene(size=100.0, height=20.0, pitch=14.0, seed=25)
        # Move start and goal off the symmetric corners, so a swapped axis would show.
        scene["start"] = [8.0, 3.0, 2.0]
        scene["goal"] = [93.0, 96.0, 4.0]
        for p in scene["paths"]:
            p["waypoints"][0] = scene["start"]
            p["waypoints"][-1] = scene["goal"]
        scene["paths"].append({"planner": "rrt_failed", "status": "timeout", "waypoints": [],
                               "figures": {}})
        cls.scene = scene
        cls.scene_path = os.path.join(cls.dir, "city.json")
        with open(cls.scene_path, "w") as f:
            json.dump(scene, f)
        cls.markers_path = os.path.join(cls.dir, "markers.json")
        cls.proc = run_planviz("scene", cls.scene_path, "--out", cls.dir, "--width", str(cls.W),
                              "--height", str(cls.H), "--buffer", "--svg", "--marker-json",
                              cls.markers_path)
        with open(cls.markers_path) as f:
            cls.markers = json.load(f)

    def test_run_succeeded(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIn("fig4a_3d.png", self.proc.stdout)

    def test_3d_view(self):
        img = self.check_png(os.path.join(self.dir, "fig4a_3d.png"), self.W, self.H)
        m = self.markers["fig4a_3d.png"]
        self.check_marker(img, m["start"], START_COLOR, "3d start")
        self.check_marker(img, m["goal"][0], GOAL_COLOR, "3d goal")
        # Start (x=8, y=3) is nearer the viewer at azimuth -58 than goal (x=93, y=96): lower on
        # the picture, and the goal is to its right.
        self.assertGreater(m["start"][1], m["goal"][0][1])
        self.assertLess(m["start"][0], m["goal"][0][0])
        # The roof and two walls of every box (3 faces), and the same again for the buffer.
        self.assertEqual(m["faces"], 2 * 3 * len(self.scene["map"]["obstacle_boxes"]))
        self.assertTrue(os.path.isfile(os.path.join(self.dir, "fig4a_3d.svg")))

    def test_3d_markers_at_the_map_corners(self):
        """Start and goal at the extreme corners of the map are drawn, not clipped away by the
        3D axes' box (the 3D view's projection reaches beyond it)."""
        out = scratch_dir("scene_corners")
        scene = copy.deepcopy(self.scene)
        scene["start"], scene["goal"] = [0.5, 0.5, 0.5], [99.5, 99.5, 0.5]
        scene["paths"] = []
        path = os.path.join(out, "corners.json")
        with open(path, "w") as f:
            json.dump(scene, f)
        markers = os.path.join(out, "m.json")
        r = run_planviz("scene", path, "--out", out, "--width", str(self.W), "--height",
                        str(self.H), "--only", "3d", "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)["fig4a_3d.png"]
        img = self.check_png(os.path.join(out, "fig4a_3d.png"), self.W, self.H)
        self.check_marker(img, m["start"], START_COLOR, "3d start at the corner")
        self.check_marker(img, m["goal"][0], GOAL_COLOR, "3d goal at the corner")

    def test_top_view(self):
        img = self.check_png(os.path.join(self.dir, "fig4b_top.png"), self.W, self.H)
        m = self.markers["fig4b_top.png"]
        # The axes span the map exactly, so the markers are where the map coordinates put them.
        self.assertEqual(m["xlim"], [0.0, 100.0])
        self.assertEqual(m["ylim"], [0.0, 100.0])
        for key, pt, color in (("start", self.scene["start"], START_COLOR),
                               ("goal", self.scene["goal"], GOAL_COLOR)):
            want = expected_pixel(m["axes_box"], m["xlim"], m["ylim"], pt[0], pt[1])
            got = m[key] if key == "start" else m[key][0]
            self.assertLess(abs(got[0] - want[0]), POSITION_TOL_PX, key)
            self.assertLess(abs(got[1] - want[1]), POSITION_TOL_PX, key)
            self.check_marker(img, want, color, "top " + key)
        # A square map is drawn square (equal aspect): 1 m is as many pixels across as up.
        left, top, right, bottom = m["axes_box"]
        self.assertAlmostEqual(right - left, bottom - top, delta=1.0)

    def test_altitude(self):
        img = self.check_png(os.path.join(self.dir, "fig4c_altitude.png"), self.W, self.H)
        m = self.markers["fig4c_altitude.png"]
        want = expected_pixel(m["axes_box"], m["xlim"], m["ylim"], 0.0, self.scene["start"][2])
        self.assertLess(abs(m["start"][0] - want[0]), POSITION_TOL_PX)
        self.assertLess(abs(m["start"][1] - want[1]), POSITION_TOL_PX)
        self.check_marker(img, want, START_COLOR, "altitude start")
        # One goal marker per drawn path, at (distance flown, goal altitude); none for the
        # failed planner.
        drawn = [p for p in self.scene["paths"] if len(p["waypoints"]) >= 2]
        self.assertEqual(m["goal_planners"], [p["planner"] for p in drawn])
        for p, got in zip(drawn, m["goal"]):
            want = expected_pixel(m["axes_box"], m["xlim"], m["ylim"],
                                  path_length(p["waypoints"]), self.scene["goal"][2])
            self.assertLess(abs(got[0] - want[0]), POSITION_TOL_PX, p["planner"])
            self.assertLess(abs(got[1] - want[1]), POSITION_TOL_PX, p["planner"])
            self.check_marker(img, want, GOAL_COLOR, "altitude goal " + p["planner"])

    def test_requested_size_and_no_buffer(self):
        out = scratch_dir("scene_small")
        r = run_planviz("scene", self.scene_path, "--out", out, "--width", "640", "--height",
                        "480")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("fig4a_3d.png", "fig4b_top.png", "fig4c_altitude.png"):
            self.check_png(os.path.join(out, name), 640, 480)
        self.assertFalse(os.path.exists(os.path.join(out, "fig4a_3d.svg")))

    def test_buffer_changes_the_picture(self):
        out = scratch_dir("scene_nobuffer")
        r = run_planviz("scene", self.scene_path, "--out", out, "--width", str(self.W),
                        "--height", str(self.H), "--only", "top")
        self.assertEqual(r.returncode, 0, r.stderr)
        with_buffer = read_rgb(os.path.join(self.dir, "fig4b_top.png"))
        without = read_rgb(os.path.join(out, "fig4b_top.png"))
        self.assertEqual(sorted(os.listdir(out)), ["fig4b_top.png"])
        amber = np.array(to_rgb("#f2c14e")) * 0.35 + 0.65  # translucent buffer on white
        near_amber = lambda im: int(np.sum(np.all(np.abs(im - amber) < 0.04, axis=2)))
        self.assertGreater(near_amber(with_buffer), 1000)
        # Without the buffer only stray pixels match: antialiased edges of the orange path
        # blend with the white ground into the same tint (28 here).
        self.assertLess(near_amber(without), 200)

    def test_several_paths_per_planner(self):
        """planbench save_paths = all: many paths of one planner share its colour; its cheapest
        carries the legend and the goal marker of the altitude plot."""
        out = scratch_dir("scene_all_runs")
        scene = copy.deepcopy(self.scene)
        astar = scene["paths"][0]
        self.assertEqual(astar["planner"], "astar")
        for k in (1, 2):
            worse = copy.deepcopy(astar)
            worse["waypoints"] = [[x, y, z + 3.0 * k] for x, y, z in astar["waypoints"][:-1]]
            worse["waypoints"].append(scene["goal"])
            worse["figures"]["flight_cost"] = astar["figures"]["flight_cost"] + 10.0 * k
            scene["paths"].insert(0, worse)  # the cheapest comes last in the file
        path = os.path.join(out, "all.json")
        with open(path, "w") as f:
            json.dump(scene, f)
        markers = os.path.join(out, "m.json")
        r = run_planviz("scene", path, "--out", out, "--width", str(self.W), "--height",
                        str(self.H), "--only", "altitude", "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)["fig4c_altitude.png"]
        self.assertEqual(m["goal_planners"], ["astar", "improved_astar"])
        want = expected_pixel(m["axes_box"], m["xlim"], m["ylim"],
                              path_length(astar["waypoints"]), scene["goal"][2])
        self.assertLess(abs(m["goal"][0][0] - want[0]), POSITION_TOL_PX)
        img = self.check_png(os.path.join(out, "fig4c_altitude.png"), self.W, self.H)
        self.check_marker(img, want, GOAL_COLOR, "goal of the cheapest astar path")

    def test_altitude_shades_buildings_under_the_path(self):
        """One 6 m building under a straight 8 m high path from x = 2 to 18 (at y = 10): the
        altitude plot shades x 8-12 (distance 6-10) from the ground to 6 m, nothing beside."""
        out = scratch_dir("scene_profile")
        scene = {"format": "skyplan-scene/1",
                 "map": {"size": [20, 20, 10], "resolution": 1.0, "origin": [0, 0, 0],
                         "buffer": 1.0, "obstacle_boxes": [[8, 8, 0, 12, 12, 6]]},
                 "start": [2, 10, 8], "goal": [18, 10, 8],
                 "paths": [{"planner": "line", "status": "solved",
                            "waypoints": [[2, 10, 8], [18, 10, 8]]}]}
        path = os.path.join(out, "one.json")
        with open(path, "w") as f:
            json.dump(scene, f)
        markers = os.path.join(out, "m.json")
        r = run_planviz("scene", path, "--out", out, "--width", str(self.W), "--height",
                        str(self.H), "--only", "altitude", "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)["fig4c_altitude.png"]
        img = read_rgb(os.path.join(out, "fig4c_altitude.png"))
        # The first planner's colour (#1f77b4) at alpha 0.18 over the white background.
        shade = 0.82 + 0.18 * np.array(to_rgb("#1f77b4"))
        at = lambda d, z: pixel(img, expected_pixel(m["axes_box"], m["xlim"], m["ylim"], d, z))
        for d, z in ((7.1, 3.1), (8.9, 1.1), (8.1, 5.6)):  # inside the shaded block
            self.assertTrue(np.all(np.abs(at(d, z) - shade) < COLOR_TOL), (d, z, at(d, z)))
        for d, z in ((3.1, 3.1), (11.9, 3.1), (8.1, 6.6)):  # beside it and above the roof
            self.assertFalse(np.all(np.abs(at(d, z) - shade) < COLOR_TOL), (d, z, at(d, z)))

    def test_planner_selection(self):
        out = scratch_dir("scene_select")
        markers = os.path.join(out, "m.json")
        r = run_planviz("scene", self.scene_path, "--out", out, "--width", "640", "--height",
                        "480", "--only", "altitude", "--planners", "improved_astar",
                        "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            self.assertEqual(json.load(f)["fig4c_altitude.png"]["goal_planners"],
                             ["improved_astar"])
        r = run_planviz("scene", self.scene_path, "--out", out, "--planners", "improved_astar,rrt")
        self.assertEqual(r.returncode, 1)
        self.assertIn("no paths of planner 'rrt'", r.stderr)
        self.assertIn(self.scene_path, r.stderr)

    def test_empty_map(self):
        out = scratch_dir("scene_empty")
        scene = copy.deepcopy(self.scene)
        scene["map"]["obstacle_boxes"] = []
        path = os.path.join(out, "empty.json")
        with open(path, "w") as f:
            json.dump(scene, f)
        r = run_planviz("scene", path, "--out", out, "--width", "400", "--height", "300")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("fig4a_3d.png", "fig4b_top.png", "fig4c_altitude.png"):
            self.check_png(os.path.join(out, name), 400, 300)


class BenchFigures(FigureChecks):
    """planbench log (OMPL 1.5.2 format, data/tiny_bench.log) and its database."""

    W, H = 800, 600
    LOG = os.path.join(DATA, "tiny_bench.log")
    NAMES = ("bench_time.png", "bench_cost.png", "bench_nodes.png", "bench_success.png")

    def render(self, src, name):
        out = scratch_dir(name)
        markers = os.path.join(out, "markers.json")
        r = run_planviz("bench", src, "--out", out, "--width", str(self.W), "--height",
                        str(self.H), "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            return out, json.load(f)

    def test_from_log(self):
        if not os.path.exists(OMPL_STATS):
            self.skipTest("ompl_benchmark_statistics (ompl-demos) not installed")
        out, m = self.render(self.LOG, "bench_log")
        for name in self.NAMES:
            self.check_png(os.path.join(out, name), self.W, self.H)
        # tiny_bench.log: 5 runs each; geometric_RRTConnect fails its first two.
        self.assertEqual(m["bench_success.png"]["rates"],
                         {"improved_astar": 100.0, "astar": 100.0, "RRTConnect": 60.0})
        self.assertEqual(m["bench_cost.png"]["column"], "flight_cost")
        self.assertEqual(m["bench_nodes.png"]["column"], "path_nodes")

    def test_from_database_matches_log(self):
        if not os.path.exists(OMPL_STATS):
            self.skipTest("ompl_benchmark_statistics (ompl-demos) not installed")
        tmp = scratch_dir("bench_db_src")
        db = os.path.join(tmp, "bench.db")
        subprocess.run([OMPL_STATS, self.LOG, "-d", db], check=True, stdout=subprocess.PIPE)
        out, m = self.render(db, "bench_db")
        for name in self.NAMES:
            self.check_png(os.path.join(out, name), self.W, self.H)
        _, m_log = self.render(self.LOG, "bench_log2")
        self.assertEqual(m["bench_success.png"]["rates"], m_log["bench_success.png"]["rates"])

    def test_plain_ompl_columns(self):
        """A log of stock OMPL planners (no flight cost, no path nodes): cost falls back to
        best cost, nodes to solution segments + 1; a planner that never succeeds is charted."""
        tmp = scratch_dir("bench_plain")
        db = os.path.join(tmp, "plain.db")
        conn = sqlite3.connect(db)
        conn.executescript("""
            CREATE TABLE experiments (id INTEGER PRIMARY KEY, name VARCHAR(512));
            CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY, name VARCHAR(512), settings TEXT);
            CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT);
            CREATE TABLE runs (id INTEGER PRIMARY KEY, experimentid INTEGER, plannerid INTEGER,
                               time REAL, solved BOOLEAN, best_cost REAL,
                               solution_segments INTEGER);
            INSERT INTO experiments VALUES (1, 'plain');
            INSERT INTO plannerConfigs VALUES (1, 'geometric_RRT', ''), (2, 'geometric_PRM', ''),
                                              (3, 'geometric_EST', '');
            INSERT INTO runs VALUES (1,1,1,0.5,1,10.0,4), (2,1,1,0.7,0,NULL,NULL),
                                    (3,1,2,1.0,1,9.0,6), (4,1,2,1.0,1,9.5,7),
                                    (5,1,3,2.0,0,NULL,NULL);
        """)
        conn.commit()
        conn.close()
        out, m = self.render(db, "bench_plain_out")
        self.assertEqual(m["bench_cost.png"]["column"], "best_cost")
        self.assertEqual(m["bench_nodes.png"]["column"], "solution_segments")
        self.assertEqual(m["bench_success.png"]["rates"],
                         {"RRT": 50.0, "PRM": 100.0, "EST": 0.0})
        for name in self.NAMES:
            self.check_png(os.path.join(out, name), self.W, self.H)


PLANBENCH = os.environ.get("SKYPLAN_PLANBENCH", "")

SMOKE_CFG = """# planviz smoke test: a small generated city, skyplan's two A* planners, every path saved.
[problem]
name = vizsmoke
start.x = 1.5
start.y = 1.5
start.z = 2.5
goal.x = 38.5
goal.y = 36.5
goal.z = 2.5

[map]
source = generate
size = 40 40 12
resolution = 1.0
density = 0.15
seed = 7
footprint = 3 6
height = 3 9
spacing = 2.0
buffer = 1.0

[benchmark]
time_limit = 5
mem_limit = 2000
run_count = 2
simplify = 0
save_paths = all
output = out

[planner]
improved_astar=
astar=
"""


class _PlanbenchRun(FigureChecks):
    """Runs skyplan's own planbench once (SMOKE_CFG, save_paths as SAVE_PATHS) for a class."""

    W, H = 800, 600
    SAVE_PATHS = "none"

    @classmethod
    def setUpClass(cls):
        if not PLANBENCH:
            raise unittest.SkipTest("SKYPLAN_PLANBENCH unset (ctest sets it once planbench "
                                    "is a target)")
        if not os.path.exists(PLANBENCH):
            raise AssertionError("%s does not exist: build planbench before running this "
                                 "test" % PLANBENCH)
        cls.dir = scratch_dir("planbench_" + cls.SAVE_PATHS)
        cfg = os.path.join(cls.dir, "vizsmoke.cfg")
        with open(cfg, "w") as f:
            f.write(SMOKE_CFG.replace("save_paths = all", "save_paths = " + cls.SAVE_PATHS))
        r = subprocess.run([PLANBENCH, cfg, "--quiet"], cwd=cls.dir, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, timeout=600)
        if r.returncode != 0:
            raise AssertionError("planbench failed (%d): %s" % (r.returncode, r.stderr))
        outdir = os.path.join(cls.dir, "out")
        names = sorted(os.listdir(outdir))
        cls.scenes = [os.path.join(outdir, n) for n in names if n.endswith(".scene.json")]
        cls.logs = [os.path.join(outdir, n) for n in names if n.endswith(".log")]


class FromPlanbenchScene(_PlanbenchRun):
    """Figure 4 from the scene file of a short planbench run (save_paths = all)."""

    SAVE_PATHS = "all"

    def test_scene_figures(self):
        self.assertEqual(len(self.scenes), 1, "no scene file from save_paths = all")
        with open(self.scenes[0]) as f:
            scene = json.load(f)
        out = scratch_dir("planbench_scene")
        markers = os.path.join(out, "m.json")
        r = run_planviz("scene", self.scenes[0], "--out", out, "--width", str(self.W),
                        "--height", str(self.H), "--buffer", "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)
        for name in ("fig4a_3d.png", "fig4b_top.png", "fig4c_altitude.png"):
            img = self.check_png(os.path.join(out, name), self.W, self.H)
            self.check_marker(img, m[name]["start"], START_COLOR, name + " start")
            # The altitude plot has a goal star per planner: paths of similar length overlap.
            for goal in m[name]["goal"]:
                self.check_marker(img, goal, GOAL_COLOR, name + " goal", m[name]["goal"])
        top = m["fig4b_top.png"]
        want = expected_pixel(top["axes_box"], top["xlim"], top["ylim"], scene["start"][0],
                              scene["start"][1])
        self.assertLess(abs(top["start"][0] - want[0]), POSITION_TOL_PX)
        self.assertLess(abs(top["start"][1] - want[1]), POSITION_TOL_PX)


class FromPlanbenchLog(_PlanbenchRun):
    """The benchmark charts from the log of a short planbench run."""

    def test_bench_figures(self):
        self.assertEqual(len(self.logs), 1)
        out = scratch_dir("planbench_bench")
        markers = os.path.join(out, "m.json")
        r = run_planviz("bench", self.logs[0], "--out", out, "--width", str(self.W),
                        "--height", str(self.H), "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)
        for name in BenchFigures.NAMES:
            self.check_png(os.path.join(out, name), self.W, self.H)
        self.assertEqual(m["bench_cost.png"]["column"], "flight_cost")
        self.assertEqual(m["bench_nodes.png"]["column"], "path_nodes")
        # Two planners (named as planbench labels them), both solve this open little city.
        self.assertEqual(len(m["bench_success.png"]["rates"]), 2)


class NoSolvedRuns(FigureChecks):
    """A benchmark in which nothing was solved (OMPL then logs no path properties at all) still
    gives all four charts, with 0 % success."""

    def test_all_charts(self):
        tmp = scratch_dir("bench_none_solved")
        db = os.path.join(tmp, "none.db")
        conn = sqlite3.connect(db)
        conn.executescript("""
            CREATE TABLE experiments (id INTEGER PRIMARY KEY, name VARCHAR(512));
            CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY, name VARCHAR(512), settings TEXT);
            CREATE TABLE runs (id INTEGER PRIMARY KEY, experimentid INTEGER, plannerid INTEGER,
                               time REAL, solved BOOLEAN);
            INSERT INTO experiments VALUES (1, 'city1k');
            INSERT INTO plannerConfigs VALUES (1, 'geometric_ImprovedAStar', '');
            INSERT INTO runs VALUES (1,1,1,120.0,0), (2,1,1,120.2,0);
        """)
        conn.commit()
        conn.close()
        markers = os.path.join(tmp, "m.json")
        r = run_planviz("bench", db, "--out", tmp, "--width", "640", "--height", "480",
                        "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)
        self.assertEqual(m["bench_success.png"]["rates"], {"ImprovedAStar": 0.0})
        for name in BenchFigures.NAMES:
            self.check_png(os.path.join(tmp, name), 640, 480)


class BadInputs(unittest.TestCase):
    """A missing or malformed input: exit 1 and a message naming the file and the fault."""

    @classmethod
    def setUpClass(cls):
        cls.dir = scratch_dir("bad")
        cls.good = synthetic_scene.make_scene(size=40.0, height=10.0, pitch=10.0, seed=3)

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def scene_with(self, name, change):
        doc = copy.deepcopy(self.good)
        change(doc)
        return self.write(name, json.dumps(doc))

    def assert_fails(self, args, *fragments):
        r = run_planviz(*args)
        self.assertEqual(r.returncode, 1, "stdout: %s\nstderr: %s" % (r.stdout, r.stderr))
        self.assertNotIn("Traceback", r.stderr)
        for frag in fragments:
            self.assertIn(frag, r.stderr)
        return r

    def test_missing_scene(self):
        path = os.path.join(self.dir, "nope.json")
        self.assert_fails(["scene", path, "--out", self.dir], path, "no such file")

    def test_scene_not_json(self):
        path = self.write("broken.json", '{"format": "skyplan-scene/1",\n "map": {,}}')
        self.assert_fails(["scene", path, "--out", self.dir], path, "not valid JSON", "line 2")

    def test_scene_wrong_format(self):
        path = self.scene_with("v2.json", lambda d: d.update(format="skyplan-scene/2"))
        self.assert_fails(["scene", path, "--out", self.dir], path, "'format'", "skyplan-scene/1")

    def test_scene_bad_box(self):
        path = self.scene_with("box.json",
                               lambda d: d["map"]["obstacle_boxes"].__setitem__(1, [0, 0, 0, 1]))
        self.assert_fails(["scene", path, "--out", self.dir], path, "map.obstacle_boxes[1]")

    def test_scene_inverted_box(self):
        path = self.scene_with("inv.json", lambda d: d["map"]["obstacle_boxes"].__setitem__(
            0, [5, 5, 0, 4, 6, 3]))
        self.assert_fails(["scene", path, "--out", self.dir], path, "map.obstacle_boxes[0]",
                          "inverted")

    def test_scene_missing_map(self):
        path = self.scene_with("nomap.json", lambda d: d.pop("map"))
        self.assert_fails(["scene", path, "--out", self.dir], path, "'map'")

    def test_scene_bad_waypoint(self):
        path = self.scene_with("wp.json", lambda d: d["paths"][1]["waypoints"].__setitem__(
            2, [1, "two", 3]))
        self.assert_fails(["scene", path, "--out", self.dir], path, "paths[1].waypoints[2]")

    def test_scene_bad_start(self):
        path = self.scene_with("start.json", lambda d: d.update(start=[1, 2]))
        self.assert_fails(["scene", path, "--out", self.dir], path, "start")

    def test_missing_bench(self):
        path = os.path.join(self.dir, "nope.log")
        self.assert_fails(["bench", path, "--out", self.dir], path, "no such file")

    def test_bench_garbage_log(self):
        if not os.path.exists(OMPL_STATS):
            self.skipTest("ompl_benchmark_statistics (ompl-demos) not installed")
        path = self.write("garbage.log", "this is not\nan OMPL benchmark log\n")
        self.assert_fails(["bench", path, "--out", self.dir], path, "line 1",
                          "expected 'Experiment NAME'")
        path = self.write("noexp.log", "OMPL version 1.5.2\nExperimant typo\n")
        self.assert_fails(["bench", path, "--out", self.dir], path, "line 2",
                          "expected 'Experiment NAME'")

    def test_bench_truncated_log(self):
        if not os.path.exists(OMPL_STATS):
            self.skipTest("ompl_benchmark_statistics (ompl-demos) not installed")
        with open(os.path.join(DATA, "tiny_bench.log")) as f:
            lines = f.readlines()
        path = self.write("truncated.log", "".join(lines[:30]))
        self.assert_fails(["bench", path, "--out", self.dir], path,
                          "not a valid OMPL benchmark log")

    def test_bench_empty_file(self):
        path = self.write("empty.log", "")
        self.assert_fails(["bench", path, "--out", self.dir], path, "empty")

    def test_bench_foreign_database(self):
        path = os.path.join(self.dir, "other.db")
        if os.path.exists(path):
            os.remove(path)
        conn = sqlite3.connect(path)
        conn.execute("CREATE TABLE things (a INTEGER)")
        conn.commit()
        conn.close()
        self.assert_fails(["bench", path, "--out", self.dir], path, "'experiments' table")

    def test_bench_corrupt_database(self):
        path = self.write("corrupt.db", "")
        with open(path, "wb") as f:
            f.write(b"SQLite format 3\x00" + b"\x07" * 200)
        self.assert_fails(["bench", path, "--out", self.dir], path)

    def test_bench_database_without_runs(self):
        path = os.path.join(self.dir, "noruns.db")
        if os.path.exists(path):
            os.remove(path)
        conn = sqlite3.connect(path)
        conn.executescript("""
            CREATE TABLE experiments (id INTEGER PRIMARY KEY, name TEXT);
            CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY, name TEXT, settings TEXT);
            CREATE TABLE runs (id INTEGER PRIMARY KEY, experimentid INTEGER, plannerid INTEGER,
                               time REAL);
            INSERT INTO experiments VALUES (1, 'x');""")
        conn.commit()
        conn.close()
        self.assert_fails(["bench", path, "--out", self.dir], path, "no runs")

    def test_unknown_experiment(self):
        if not os.path.exists(OMPL_STATS):
            self.skipTest("ompl_benchmark_statistics (ompl-demos) not installed")
        log = os.path.join(DATA, "tiny_bench.log")
        self.assert_fails(["bench", log, "--out", self.dir, "--experiment", "nope"], log,
                          "no experiment named 'nope'", "city25_fixture")

    def test_usage_errors_exit_2(self):
        r = run_planviz("scene")
        self.assertEqual(r.returncode, 2)
        r = run_planviz("scene", "x.json", "--out", self.dir, "--width", "-5")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--width", r.stderr)


if __name__ == "__main__":
    unittest.main()


def _inside(box, width, height, slack=0.5):
    left, top, right, bottom = box
    return left >= -slack and top >= -slack and right <= width + slack and bottom <= height + slack


def _overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _bench_db(path, nodes, solved=None):
    """An ompl_benchmark_statistics-like database: one run per planner with these path_nodes."""
    conn = sqlite3.connect(path)
    conn.executescript("""
        CREATE TABLE experiments (id INTEGER PRIMARY KEY, name VARCHAR(512));
        CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY, name VARCHAR(512), settings TEXT);
        CREATE TABLE runs (id INTEGER PRIMARY KEY, experimentid INTEGER, plannerid INTEGER,
                           time REAL, solved BOOLEAN, flight_cost REAL, path_nodes INTEGER);
        INSERT INTO experiments VALUES (1, 'city25');
    """)
    for i, (name, n) in enumerate(nodes.items(), 1):
        conn.execute("INSERT INTO plannerConfigs VALUES (?, ?, '')", (i, "geometric_" + name))
        conn.execute("INSERT INTO runs VALUES (?, 1, ?, ?, ?, ?, ?)",
                     (i, i, 0.01 * i, 1 if solved is None else solved[i - 1], 120.0 + i, n))
    conn.commit()
    conn.close()


THIRTEEN = ["ImprovedAStar", "ImprovedAStar-refine", "ImprovedAStar-fast",
            "ImprovedAStar-precise", "GridAStar", "RRTConnect", "RRTstar", "InformedRRTstar",
            "PRM", "PRMstar", "LazyPRMstar", "FMT", "kBITstar"]


class UserFacing(FigureChecks):
    """What a user sees: titles, tick labels and legends inside the picture, labels that do not
    run into each other, a log axis for an outlier, words that fit a scan, messages instead of
    tracebacks."""

    W, H = 1200, 900

    def scene_markers(self, doc, name, *extra):
        tmp = scratch_dir(name)
        path = os.path.join(tmp, "scene.json")
        with open(path, "w") as f:
            json.dump(doc, f)
        markers = os.path.join(tmp, "m.json")
        r = run_planviz("scene", path, "--out", tmp, "--marker-json", markers, *extra)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            return tmp, json.load(f)

    def test_rd_coordinates_long_title(self):
        # Delft's RD coordinates (84616, 447422): 6-digit y ticks must show in full, and a
        # 230-character description must wrap inside the picture.
        doc = synthetic_scene.make_scene(size=100.0, height=10.0, pitch=14.0, seed=5)
        ox, oy = 84616.0, 447422.0
        for b in doc["map"]["obstacle_boxes"]:
            b[0] += ox; b[3] += ox; b[1] += oy; b[4] += oy  # noqa: E702
        for p in [doc["start"], doc["goal"]] + [w for q in doc["paths"] for w in q["waypoints"]]:
            p[0] += ox
            p[1] += oy
        doc["map"]["origin"] = [ox, oy, 0.0]
        doc["map"]["description"] = ("CityJSON 2.0 delft.json (https://www.opengis.net/def/crs/"
                                     "EPSG/0/7415): 160 buildings, z -0.34..8.57 m, heights "
                                     "0.73..8.29 m; ground = lowest building base; origin "
                                     "(84616.000, 447422.000, -0.340); 525x329x29 cells at 1 m")
        tmp, m = self.scene_markers(doc, "user_rd")
        for fig in ("fig4a_3d.png", "fig4b_top.png", "fig4c_altitude.png"):
            self.check_png(os.path.join(tmp, fig), self.W, self.H)
            self.assertTrue(_inside(m[fig]["title_box"], self.W, self.H),
                            "%s: title %s outside the picture" % (fig, m[fig]["title_box"]))
            self.assertTrue(_inside(m[fig]["legend_box"], self.W, self.H),
                            "%s: legend %s outside the picture" % (fig, m[fig]["legend_box"]))
        top = m["fig4b_top.png"]
        self.assertTrue(_inside(top["tight_box"], self.W, self.H), top["tight_box"])
        ys = [float(t.replace("\u2212", "-")) for t in top["yticklabels"]]
        self.assertTrue(ys and all(447400 <= y <= 447550 for y in ys), top["yticklabels"])
        xs = [float(t.replace("\u2212", "-")) for t in top["xticklabels"]]
        self.assertTrue(xs and all(84600 <= x <= 84720 for x in xs), top["xticklabels"])
        # The legend sits beside the map (after the colour bar), not far off to the side.
        ax, leg = top["axes_box"], top["legend_box"]
        self.assertLess(leg[0] - ax[2], 0.2 * self.W, (ax, leg))
        self.assertTrue(_inside(m["fig4c_altitude.png"]["tight_box"], self.W, self.H))

    def test_thirteen_planners_labels_apart(self):
        tmp = scratch_dir("user_13")
        db = os.path.join(tmp, "b.db")
        _bench_db(db, {n: 8 + i for i, n in enumerate(THIRTEEN)},
                  solved=[1] * 12 + [0])
        markers = os.path.join(tmp, "m.json")
        r = run_planviz("bench", db, "--out", tmp, "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)
        s = m["bench_success.png"]
        boxes = s["label_boxes"]
        self.assertEqual(len(boxes), 13)
        for i in range(len(boxes)):
            self.assertTrue(_inside(boxes[i], self.W, self.H))
            for j in range(i + 1, len(boxes)):
                self.assertFalse(_overlap(boxes[i], boxes[j]),
                                 "labels %d and %d overlap: %s %s" % (i, j, boxes[i], boxes[j]))
        for name in BenchFigures.NAMES:
            self.check_png(os.path.join(tmp, name), self.W, self.H)
            self.assertTrue(_inside(m[name]["tight_box"], self.W, self.H), name)
            self.assertTrue(_inside(m[name]["title_box"], self.W, self.H), name)
        self.assertFalse(m["bench_nodes.png"]["log_scale"])  # 8..20: linear

    def test_outlier_log_scale(self):
        tmp = scratch_dir("user_outlier")
        db = os.path.join(tmp, "b.db")
        nodes = {n: 8 + i for i, n in enumerate(THIRTEEN)}
        nodes["RRTConnect"] = 246
        _bench_db(db, nodes)
        markers = os.path.join(tmp, "m.json")
        r = run_planviz("bench", db, "--out", tmp, "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(markers) as f:
            m = json.load(f)
        self.assertTrue(m["bench_nodes.png"]["log_scale"])
        self.assertTrue(any("log scale" in t for t in m["bench_nodes.png"]["texts"]))

    def test_scan_words(self):
        # A scan: a ground layer of voxels, a few voxel columns, an OctoMap description.
        res = 0.1
        boxes = [[x * 1.0, y * 1.0, 0.0, x + 1.0, y + 1.0, res] for x in range(10)
                 for y in range(8)]
        boxes += [[2.0 + 2 * i, 3.0, res, 2.3 + 2 * i, 3.3, 1.0 + 0.3 * i] for i in range(4)]
        doc = {"format": "skyplan-scene/1",
               "map": {"description": "room.bt (OctoMap OcTree, file resolution 0.1 m; loaded "
                                      "at its own resolution)", "config": "",
                       "size": [100, 80, 25], "resolution": res, "origin": [0, 0, 0],
                       "buffer": 0.2, "obstacle_boxes": boxes},
               "start": [0.5, 0.5, 1.5], "goal": [9.5, 7.5, 1.5],
               "paths": [{"planner": "improved_astar", "status": "solved",
                          "waypoints": [[0.5, 0.5, 1.5], [9.5, 7.5, 1.5]], "figures": {}}]}
        tmp, m = self.scene_markers(doc, "user_scan", "--buffer")
        text = " ".join(t for fig in ("fig4a_3d.png", "fig4b_top.png", "fig4c_altitude.png")
                        for t in m[fig]["texts"])
        self.assertIn("occupied voxels", text)
        self.assertNotIn("building", text.lower())
        self.assertIn("top of the occupied voxels, z (m)", m["fig4b_top.png"]["texts"])
        self.assertIsNotNone(m["fig4a_3d.png"]["grid_cell"])
        # The ground is no buffer: a ground-only point of the top view has the scan's colour,
        # not the buffer's amber.
        top = m["fig4b_top.png"]
        img = self.check_png(os.path.join(tmp, "fig4b_top.png"), self.W, self.H)
        px = pixel(img, expected_pixel(top["axes_box"], top["xlim"], top["ylim"], 6.0, 6.0))
        amber = np.array(to_rgb("#f2c14e"))
        self.assertGreater(float(np.abs(px - amber).max()), 0.15, px)

    def assert_error(self, args, rc, *needles):
        r = run_planviz(*args)
        self.assertEqual(r.returncode, rc, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertIn("error:", r.stderr)
        for n in needles:
            self.assertIn(n, r.stderr)

    def test_errors_not_tracebacks(self):
        tmp = scratch_dir("user_errors")
        good = synthetic_scene.make_scene(size=40.0, height=10.0, pitch=10.0, seed=3)

        def write(name, change=None, text=None):
            path = os.path.join(tmp, name)
            doc = copy.deepcopy(good)
            if change:
                change(doc)
            with open(path, "w") as f:
                f.write(text if text is not None else json.dumps(doc))
            return path

        out = os.path.join(tmp, "o")
        scene = write("good.json")
        for opt in ("--elev", "--azim"):
            for v in ("nan", "inf", "1e9"):
                self.assert_error(["scene", scene, "--out", out, opt, v], 2, opt)
        self.assert_error(["scene", scene, "--out", out, "--dpi", "1e308"], 2, "--dpi")
        cases = [
            ("size.json", lambda d: d["map"].update(size=[1e300, 10, 10]), "map.size"),
            ("res.json", lambda d: d["map"].update(resolution=1e300), "map extent"),
            ("origin.json", lambda d: d["map"].update(origin=[1e308, 0, 0]), "map extent"),
            ("wp.json", lambda d: d["paths"][0]["waypoints"].append([1e300, 1e300, 1.0]),
             "paths[0].waypoints"),
            ("buffer.json", lambda d: d["map"].update(buffer=1e308), "map.buffer"),
            ("box.json", lambda d: d["map"]["obstacle_boxes"].append([0, 0, 0, 1e300, 1, 1]),
             "map.obstacle_boxes"),
        ]
        for name, change, needle in cases:
            path = write(name, change)
            self.assert_error(["scene", path, "--out", out], 1, path, needle)
        nan = write("nan.json", text=json.dumps(good).replace('"buffer": 1.0', '"buffer": NaN'))
        self.assert_error(["scene", nan, "--out", out], 1, nan, "map.buffer")
        empty = write("empty.json", text="")
        self.assert_error(["scene", empty, "--out", out], 1, empty)
        empty_log = write("empty.log", text="")
        self.assert_error(["bench", empty_log, "--out", out], 1, empty_log, "empty")
        self.assert_error(["bench", scene, "--out", out], 1, scene, "Experiment")


def _trajectory_plan(duration=12.0, climb=1.5):
    """A `skyplan plan --trajectory --json`-shaped object: a straight climbing leg flown as a
    trapezoid (accelerate, cruise, decelerate) at 2.5 m/s^2 up to 5 m/s."""
    a, vmax, dt = 2.5, 5.0, 0.1
    t1 = vmax / a
    samples = []
    n = int(round(duration / dt))
    for k in range(n + 1):
        t = k * dt
        if t < t1:
            v, s = a * t, 0.5 * a * t * t
        elif t < duration - t1:
            v, s = vmax, 0.5 * a * t1 * t1 + vmax * (t - t1)
        else:
            r = duration - t
            v, s = a * r, vmax * (duration - t1) - 0.5 * a * r * r
        f = climb / vmax  # the share of the speed that climbs
        samples.append({"t": t, "x": s, "y": 0.0, "z": 2.0 + f * s, "vx": v, "vy": 0.0,
                        "vz": f * v, "ax": 0.0, "ay": 0.0, "az": 0.0})
    return {"status": "solved", "trajectory": {
        "duration": duration, "max_speed": vmax, "max_accel": a, "max_climb": climb,
        "max_descent": 0.0, "buffer_cost": 0.0, "collision_free": True,
        "limits": {"max_speed": 10.0, "max_accel": 2.5, "max_climb": 3.0, "max_descent": 2.0},
        "waypoint_times": [0.0, duration], "samples": samples}}


class TrajectoryFigure(FigureChecks):
    """planviz trajectory: speed and altitude against time from a plan's trajectory object."""

    def test_speed_and_altitude_against_time(self):
        out = scratch_dir("trajectory")
        plan = os.path.join(out, "plan.json")
        with open(plan, "w") as f:
            json.dump(_trajectory_plan(), f)
        markers = os.path.join(out, "markers.json")
        r = run_planviz("trajectory", plan, "--out", out, "--width", "900", "--height", "700",
                        "--marker-json", markers)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("trajectory.png", r.stdout)
        self.check_png(os.path.join(out, "trajectory.png"), 900, 700)
        with open(markers) as f:
            info = json.load(f)["trajectory.png"]
        self.assertEqual(info["samples"], 121)
        speed, alt = info["speed_axes"], info["altitude_axes"]
        self.assertLess(speed[3], alt[1])  # speed above altitude, not overlapping
        self.assertGreater(alt[2] - alt[0], 450)  # both span most of the width

    def test_bad_inputs_name_the_file(self):
        out = scratch_dir("trajectory-bad")
        cases = []
        plan = _trajectory_plan()
        del plan["trajectory"]
        cases.append((plan, 'no "trajectory" object'))
        plan = _trajectory_plan()
        plan["trajectory"]["samples"][3]["z"] = "high"
        cases.append((plan, "trajectory.samples[3].z must be a finite number"))
        plan = _trajectory_plan()
        plan["trajectory"]["samples"][5]["t"] = -1.0
        cases.append((plan, "trajectory.samples[5].t goes back in time"))
        plan = _trajectory_plan()
        plan["trajectory"]["samples"] = []
        cases.append((plan, "trajectory.samples must be a non-empty list"))
        for i, (obj, message) in enumerate(cases):
            path = os.path.join(out, "bad%d.json" % i)
            with open(path, "w") as f:
                json.dump(obj, f)
            r = run_planviz("trajectory", path, "--out", out)
            self.assertEqual(r.returncode, 1, message)
            self.assertIn(path, r.stderr)
            self.assertIn(message, r.stderr)
        r = run_planviz("trajectory", os.path.join(out, "missing.json"), "--out", out)
        self.assertEqual(r.returncode, 1)
        self.assertIn("no such file", r.stderr)
