"""python/examples/dask_batch.py on a LocalCluster of two worker processes gives the lines of
`skyplan batch` (planning_seconds aside), in input order, each worker loading the map once."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import skyplan

EXAMPLES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples")
sys.path.insert(0, EXAMPLES)
import dask_batch  # noqa: E402


def write_queries(m, folder, n=30):
    rng = np.random.default_rng(11)
    free = np.argwhere(m.classes == 0)
    pick = free[rng.integers(0, len(free), size=(n, 2))] + 0.5
    csv = ["id,start_x,start_y,start_z,goal_x,goal_y,goal_z"]
    jsonl = []
    for k, (s, g) in enumerate(pick):
        csv.append("q%d,%s,%s" % (k, ",".join(map(str, s)), ",".join(map(str, g))))
        jsonl.append(json.dumps({"id": k, "start": s.tolist(), "goal": g.tolist()}))
    obstacle = np.argwhere(m.classes == 2)[0] + 0.5
    csv.insert(5, "blocked,%s,5.5,5.5,1.5" % ",".join(map(str, obstacle)))  # InvalidStart
    csv.insert(9, "bad,abc,1,1,2,2,2")  # not a number: an invalid line in place
    csv_path, jsonl_path = os.path.join(folder, "q.csv"), os.path.join(folder, "q.jsonl")
    with open(csv_path, "w") as f:
        f.write("\n".join(csv) + "\n")
    jsonl.insert(3, '{"id": "geo", "start": {"lat": 52, "lon": 4, "alt": 10}, "goal": [5.5, 5.5, 1.5]}')
    with open(jsonl_path, "w") as f:
        f.write("\n".join(jsonl) + "\n")
    return csv_path, jsonl_path


def batch_lines(tool, cfg, queries, out):
    r = tool("batch", "--config", cfg, "--queries", queries, "--out", out, "--no-progress")
    assert r.returncode in (0, 1), r.stderr
    with open(out) as f:
        return [json.loads(line) for line in f]


def strip(lines):
    return [{k: v for k, v in line.items() if k != "planning_seconds"} for line in lines]


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster
    # The workers import dask_batch (its functions pickle by reference) and skyplan.
    os.environ["PYTHONPATH"] = os.pathsep.join(
        [EXAMPLES] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_local_cluster_equals_skyplan_batch(client, city25, city25_cfg, tool, tmp_path):
    csv_path, _ = write_queries(city25, str(tmp_path))
    expected = batch_lines(tool, city25_cfg, csv_path, str(tmp_path / "ref.jsonl"))
    got = dask_batch.route(client, city25_cfg, csv_path, chunk_size=7)
    assert len(got) == len(expected) == 32
    assert strip(got) == strip(expected)
    assert [l["status"] for l in got[4:9]].count("invalid_start") == 1
    assert any(l["status"] == "invalid_query" for l in got)
    # both workers took chunks, and each loaded the map at most once
    loads = client.run(lambda dask_worker: dask_worker.__dict__.get("skyplan_map_loads", {}))
    assert len(loads) == 2
    assert all(v.get(city25_cfg, 0) <= 1 for v in loads.values())
    assert sum(v.get(city25_cfg, 0) for v in loads.values()) == 2
    # the same without a cluster: route_chunk in this process
    local = dask_batch.route_chunk(city25_cfg, csv_path, skyplan.read_query_file(csv_path))
    assert strip(local) == strip(expected)


def test_script_jsonl_equals_skyplan_batch(city25, city25_cfg, tool, tmp_path):
    _, jsonl_path = write_queries(city25, str(tmp_path), n=12)
    expected = batch_lines(tool, city25_cfg, jsonl_path, str(tmp_path / "ref.jsonl"))
    out = tmp_path / "dask.jsonl"
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, "dask_batch.py"), "--config",
                        city25_cfg, "--queries", jsonl_path, "--out", str(out), "--workers", "2",
                        "--chunk", "5"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stderr  # the WGS84 line on a map without a CRS is not solved
    assert "dask_batch: 13 queries, " in r.stderr
    got = [json.loads(line) for line in out.read_text().splitlines()]
    assert strip(got) == strip(expected)
    assert got[3]["status"] == "invalid_query" and "needs a map with a CRS" in got[3]["message"]
