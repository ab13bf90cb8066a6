#!/usr/bin/env python3
"""Synthetic skyplan-scene/1 files for planviz's tests and its city1k rendering benchmark.

A city of one building per block on a regular street grid (seeded, so repeatable), a start and a
goal in opposite corners and two made-up routes between them: a grid-like staircase ("astar",
many nodes, low) and a few long segments that climb and descend ("improved_astar"). The routes
are drawing fixtures, not planner output: they are not checked against the buildings.

  python3 synthetic_scene.py OUT.json [--size 100] [--height 20] [--pitch 14] [--seed 25]
"""

import argparse
import json
import math
import random


def make_scene(size=100.0, height=20.0, pitch=14.0, seed=25, resolution=1.0, buffer=1.0,
               footprint=(4.0, 10.0), heights=None):
    heights = heights or (0.2 * height, 0.9 * height)
    rng = random.Random(seed)
    boxes = []
    n = int(size // pitch)
    margin = pitch  # keep the corners with start and goal free
    for i in range(n):
        for j in range(n):
            cx0, cy0 = i * pitch, j * pitch
            if cx0 < margin and cy0 < margin:
                continue
            if cx0 + pitch > size - margin and cy0 + pitch > size - margin:
                continue
            w = rng.uniform(*footprint)
            d = rng.uniform(*footprint)
            x0 = cx0 + rng.uniform(1.0, max(1.0, pitch - w - 1.0))
            y0 = cy0 + rng.uniform(1.0, max(1.0, pitch - d - 1.0))
            h = min(rng.uniform(*heights), height)
            boxes.append([round(x0, 3), round(y0, 3), 0.0, round(min(x0 + w, size), 3),
                          round(min(y0 + d, size), 3), round(h, 3)])
    start = [0.05 * size, 0.05 * size, 0.1 * height]
    goal = [0.95 * size, 0.92 * size, 0.15 * height]

    # "astar": a staircase of unit steps in x and y at low altitude (many nodes)
    stair = [list(start)]
    x, y, z = start
    step = max(resolution, size / 80.0)
    while abs(x - goal[0]) > step or abs(y - goal[1]) > step:
        if abs(x - goal[0]) > step:
            x += step if goal[0] > x else -step
        if abs(y - goal[1]) > step and (len(stair) % 3 != 0):
            y += step if goal[1] > y else -step
        z = start[2] + (goal[2] - start[2]) * (x - start[0]) / (goal[0] - start[0])
        stair.append([round(x, 3), round(y, 3), round(z, 3)])
    stair.append(list(goal))

    # "improved_astar": few waypoints, climbing over the middle of the city
    mid = [0.5 * (start[k] + goal[k]) for k in range(3)]
    few = [list(start), [0.3 * size, 0.2 * size, 0.55 * height],
           [mid[0], mid[1] + 0.05 * size, 0.8 * height],
           [0.75 * size, 0.8 * size, 0.5 * height], list(goal)]

    def length(pts):
        return sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))

    paths = []
    for name, pts, secs in (("astar", stair, 0.0123), ("improved_astar", few, 0.0004)):
        paths.append({"planner": name, "status": "solved", "waypoints": pts,
                      "figures": {"length": round(length(pts), 3),
                                  "flight_cost": round(length(pts) * 1.01, 3),
                                  "safety_cost": 0.5, "path_nodes": len(pts),
                                  "planning_seconds": secs}})
    nz = int(math.ceil(height / resolution))
    return {
        "format": "skyplan-scene/1",
        "map": {"description": "synthetic %gx%g m, %d boxes, seed %d" % (size, size, len(boxes),
                                                                         seed),
                "config": "", "size": [int(size / resolution), int(size / resolution), nz],
                "resolution": resolution, "origin": [0, 0, 0], "buffer": buffer,
                "obstacle_boxes": boxes},
        "start": start, "goal": goal, "paths": paths}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--size", type=float, default=100.0, help="side of the square map, metres")
    p.add_argument("--height", type=float, default=20.0, help="map height, metres")
    p.add_argument("--pitch", type=float, default=14.0, help="block pitch, metres")
    p.add_argument("--seed", type=int, default=25)
    a = p.parse_args()
    scene = make_scene(a.size, a.height, a.pitch, a.seed)
    with open(a.out, "w", encoding="utf-8") as f:
        json.dump(scene, f)
    print("%s: %d boxes" % (a.out, len(scene["map"]["obstacle_boxes"])))


if __name__ == "__main__":
    main()
