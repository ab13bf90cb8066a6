#!/usr/bin/env python3
"""Route a query file across a Dask cluster: `skyplan batch` beyond one machine.

    python3 python/examples/dask_batch.py --config data/city25.cfg --queries Q.csv [--out R.jsonl]
        [--scheduler tcp://HOST:8786] [--workers 2] [--chunk 64] [--preset fast] [--time-limit S]

The client reads the query file (skyplan.read_query_file: the CSV / JSON Lines formats of
`skyplan batch`, docs/formats.md) and cuts it into chunks of consecutive lines. Each task gets a
chunk and the config's path only: the worker loads the map once (a cache on the Dask worker,
keyed by the config's path; the map is never pickled or sent) and plans its chunk with
Map.plan_many. The results are gathered in input order and written as the JSON lines
`skyplan batch` writes (id, line, status, planning_seconds, length, flight_cost, ..., waypoints).

Without --scheduler a LocalCluster of --workers processes runs on this machine. With
--scheduler ADDRESS the tasks go to that cluster (`dask-scheduler`, `dask-worker ADDRESS`):
every worker must be able to import skyplan and read the config file (and the map file it
names) at the same path (docs/python.md, "Dask").
Exit status as `skyplan batch`: 0 when every query was solved, 1 otherwise.
"""

import argparse
import json
import sys
import time

import skyplan

# Maps loaded by this process when a task runs outside a Dask worker (tests, a plain call).
_LOCAL_MAPS = {}


def worker_map(config):
    """The map of `config`, loaded once per worker process (cached on the Dask worker object)."""
    try:
        from distributed import get_worker
        worker = get_worker()
        cache = worker.__dict__.setdefault("skyplan_maps", {})
        loads = worker.__dict__.setdefault("skyplan_map_loads", {})
    except (ImportError, ValueError):  # not inside a Dask task
        cache, loads = _LOCAL_MAPS, {}
    m = cache.get(config)
    if m is None:
        m = skyplan.Map.from_config(config)
        cache[config] = m
        loads[config] = loads.get(config, 0) + 1
    return m


def route_chunk(config, queries_path, chunk, preset="fast", time_limit=skyplan.DEFAULT_TIME_LIMIT,
                altitude="agl", threads=1):
    """The batch lines (dicts) of one chunk of read_query_file's dicts, in chunk order."""
    m = worker_map(config)
    starts, goals, planned = [], [], []
    errors = {}
    for k, q in enumerate(chunk):
        if q["error"]:
            continue
        try:
            s = m.resolve_point(q["start"], altitude)
            g = m.resolve_point(q["goal"], altitude)
        except ValueError as e:  # as skyplan batch: "FILE:LINE: why"
            errors[k] = "%s:%d: %s" % (queries_path, q["line"], e)
            continue
        starts.append(s)
        goals.append(g)
        planned.append(k)
    results = {}
    if planned:
        rs = m.plan_many(starts, goals, threads=threads, preset=preset, time_limit=time_limit)
        results = dict(zip(planned, rs))
    lines = []
    for k, q in enumerate(chunk):
        if k in errors:
            q = dict(q, error=errors[k])
        r = results.get(k)
        wgs84 = m.to_wgs84(r.waypoints) if r is not None and m.crs else None
        lines.append(skyplan.batch_line(q, r, wgs84))
    return lines


def route(client, config, queries_path, chunk_size=64, preset="fast",
          time_limit=skyplan.DEFAULT_TIME_LIMIT, altitude="agl"):
    """Every line of the query file routed on the client's cluster; batch lines in input order."""
    queries = skyplan.read_query_file(queries_path)
    chunks = [queries[i:i + chunk_size] for i in range(0, len(queries), chunk_size)]
    futures = client.map(route_chunk, [config] * len(chunks), [queries_path] * len(chunks), chunks,
                         preset=preset, time_limit=time_limit, altitude=altitude, pure=False)
    out = []
    for lines in client.gather(futures):  # futures in chunk order: the input order
        out.extend(lines)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="config file (.cfg) with [map]")
    ap.add_argument("--queries", required=True, help="query file (.csv or .jsonl)")
    ap.add_argument("--out", help="write the JSON lines here instead of stdout")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://HOST:8786); "
                                        "default: a LocalCluster on this machine")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--chunk", type=int, default=64, help="queries per task")
    ap.add_argument("--preset", default="fast", choices=skyplan.PRESETS)
    ap.add_argument("--time-limit", type=float, default=skyplan.DEFAULT_TIME_LIMIT,
                    help="seconds per query")
    ap.add_argument("--altitude", default="agl", choices=["agl", "amsl"],
                    help="WGS84 queries: altitudes above the map's ground or its vertical datum")
    a = ap.parse_args(argv)
    if a.chunk < 1 or a.workers < 1:
        ap.error("--chunk and --workers must be >= 1")

    from distributed import Client, LocalCluster
    t0 = time.monotonic()
    if a.scheduler:
        client, cluster = Client(a.scheduler), None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        lines = route(client, a.config, a.queries, a.chunk, a.preset, a.time_limit, a.altitude)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    text = "".join(json.dumps(line) + "\n" for line in lines)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    solved = sum(1 for line in lines if line["status"] == "solved")
    print("dask_batch: %d queries, %d solved, %d failed in %.2f s" % (
        len(lines), solved, len(lines) - solved, time.monotonic() - t0), file=sys.stderr)
    return 0 if solved == len(lines) else 1


if __name__ == "__main__":
    sys.exit(main())
