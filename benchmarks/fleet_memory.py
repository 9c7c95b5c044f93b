"""A fleet's memory in both backends: a 10-minute window on a robot-year, and parallel ingest throughput.

Budget: a 10-minute window query under 10 ms on a memory of one robot-year
(about 10 M records), in SQLite and in PostgreSQL. The year is synthetic rows
written in bulk (not simulated): one episode a day, a record every 3.15 s,
the record types in the paper's mix. Then ingest throughput: synthetic
episodes of 20,000 records stored with ``ingest_records`` by 1, 2 and 4
processes at once into PostgreSQL, against one process into SQLite.

PostgreSQL: ``REVIEW_APP_PG_URL`` names an empty database to use; without it a
server is started from Debian's binaries in a temporary folder (as the tests do).
``REVIEW_APP_FLEET_RECORDS`` sets the memory's size (default 10 M; quick: 200 k).
"""

from __future__ import annotations

import json
import multiprocessing
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from review_app.episode import EpisodeMeta
from review_app.memory import GraspRecord, Memory, PlatformRecord, Record, ingest_records

T0 = 1_490_757_888.0
DAY_S = 86_400.0
_TYPES = ("platform", "endEffector", "endEffector", "action", "grasp", "release")


def _year_rows(n: int, start: int, stop: int) -> list[tuple[Any, ...]]:
    """Record rows ``start`` .. ``stop`` of a synthetic robot-year of ``n`` records (with ids)."""
    step = 365 * DAY_S / n
    out = []
    rng = np.random.default_rng(start)
    jitter = rng.uniform(0.5, 2.5, size=stop - start)
    for k in range(start, stop):
        t0 = T0 + k * step
        t1 = t0 + float(jitter[k - start])
        kind = _TYPES[k % len(_TYPES)]
        eid = f"day-{int((t0 - T0) // DAY_S):03d}"
        p: list[float | None] = [None] * 12
        name: str | None = None
        hand: str | None = None
        obj: str | None = None
        rng_name: str | None = None
        outcome: str | None = None
        params: str | None = None
        roles: str | None = None
        if kind == "platform":
            p[:6] = [1.0, 2.0, 0.1, 1.5, 2.5, 0.2]
        elif kind == "endEffector":
            hand, rng_name = "right", "sink"
            p = [0.1 * i for i in range(12)]
        elif kind == "action":
            name, outcome = "move", "success"
            params, roles = '["robot", "sink", "table"]', '["agent", "from", "to"]'
        else:
            t1 = t0
            hand, obj = "left", f"cup{k % 7}"
        out.append((k + 1, eid, kind, t0, t1, name, hand, obj, rng_name, outcome, params, roles, *p))
    return out


def _build_year(memory: Memory, n: int) -> float:
    """Fill ``memory`` with a synthetic robot-year of ``n`` records in bulk; seconds taken."""
    w0 = time.perf_counter()
    conn = memory._conn
    conn.execute("BEGIN IMMEDIATE")
    episodes = [
        (f"day-{d:03d}", "pr2", "armar3", "synthetic", "synthetic", T0 + d * DAY_S, T0 + d * DAY_S)
        + (T0 + (d + 1) * DAY_S, "UTC", "synthetic", "", 0, 3.0, time.time(), "pr2-lab")
        for d in range(366)
    ]
    memory._insert_rows(
        "episodes",
        "episode_id, robot, map, scene, task, start_time, t_start, t_stop, timezone, source, source_path, "
        "n_samples, max_record_s, ingested_at, robot_id",
        episodes,
    )
    columns = (
        "id, episode_id, type, t_start, t_stop, name, hand, object, range, outcome, parameters, roles, "
        "p0, p1, p2, p3, p4, p5, p6, p7, p8, p9, p10, p11"
    )
    chunk = 200_000
    for start in range(0, n, chunk):
        memory._insert_rows("records", columns, _year_rows(n, start, min(n, start + chunk)))
    if memory._server is not None:
        memory._server.advance_sequences(("records",))
    conn.execute("COMMIT")
    if memory._server is not None:
        conn.execute("ANALYZE records")
    return time.perf_counter() - w0


def _window_ms(memory: Memory, n_queries: int) -> tuple[float, float, float]:
    """Median and 95th-percentile latency (ms) of random 10-minute windows; median records returned."""
    rng = np.random.default_rng(1)
    starts = T0 + rng.uniform(0, 364 * DAY_S, size=n_queries)
    memory.query(t_from=float(starts[0]), t_to=float(starts[0]) + 600)
    lat, sizes = [], []
    for s in starts:
        q0 = time.perf_counter()
        out = memory.query(t_from=float(s), t_to=float(s) + 600.0)
        lat.append((time.perf_counter() - q0) * 1000)
        sizes.append(len(out))
    return statistics.median(lat), float(np.percentile(lat, 95)), statistics.median(sizes)


def _episode_records(k: int, n: int) -> list[Record]:
    t0 = T0 + k * DAY_S
    out: list[Record] = []
    for i in range(n):
        t = t0 + i * 2.0
        if i % 3:
            out.append(PlatformRecord((1.0, 2.0, 0.1), (1.5, 2.5, 0.2), t, t + 1.5))
        else:
            out.append(GraspRecord("grasp", f"cup{i % 5}", t, "left"))
    return out


def _ingest_worker(target: str, first: int, count: int, per_episode: int) -> None:
    with Memory.open(target) as memory:
        for k in range(first, first + count):
            meta = EpisodeMeta(f"ingest-{k}", "pr2", "armar3", "", "", T0 + k * DAY_S, "UTC", "bench")
            ingest_records(memory, meta, _episode_records(k, per_episode))


def _throughput(target: str, processes: int, episodes: int, per_episode: int) -> float:
    """Records per second stored by ``processes`` processes ingesting ``episodes`` episodes in all."""
    context = multiprocessing.get_context("spawn")
    share = episodes // processes
    procs = [
        context.Process(
            target=_ingest_worker, args=(target, 100_000 * processes + 10_000 * (p + 1), share, per_episode)
        )
        for p in range(processes)
    ]
    w0 = time.perf_counter()
    for p in procs:
        p.start()
    for p in procs:
        p.join()
        if p.exitcode != 0:
            raise RuntimeError(f"an ingest process failed (exit {p.exitcode})")
    return share * processes * per_episode / (time.perf_counter() - w0)


def _postgres() -> tuple[Any, Any]:
    """A function giving new database URLs, and the server to stop (None when REVIEW_APP_PG_URL is given)."""
    given = os.environ.get("REVIEW_APP_PG_URL")
    if given:
        return (lambda _name: given), None
    from tests.pg import start_server  # the tests' server: Debian's initdb/pg_ctl in a temporary folder

    server = start_server()
    return server.new_database, server


def run(*, quick: bool = False) -> dict[str, float | str]:
    n = int(os.environ.get("REVIEW_APP_FLEET_RECORDS", 200_000 if quick else 10_000_000))
    per_episode = 2_000 if quick else 20_000
    episodes = 4 if quick else 8
    figures: dict[str, float | str] = {"records": n, "budget_window_ms": 10.0}
    new_database, server = _postgres()
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for backend, target in (
                ("sqlite", str(Path(tmp) / "year.sqlite")),
                ("postgresql", new_database("year")),
            ):
                with Memory.open(target) as memory:
                    figures[f"{backend}_build_s"] = round(_build_year(memory, n), 1)
                    median, p95, size = _window_ms(memory, 20 if quick else 200)
                figures[f"{backend}_window_ms_median"] = round(median, 3)
                figures[f"{backend}_window_ms_p95"] = round(p95, 3)
                figures[f"{backend}_window_records_median"] = size
            sqlite_target = str(Path(tmp) / "ingest.sqlite")
            Memory.open(sqlite_target).close()
            figures["ingest_sqlite_1proc_records_s"] = round(
                _throughput(sqlite_target, 1, episodes, per_episode)
            )
            for processes in (1, 2, 4):
                url = new_database(f"ingest{processes}")
                Memory.open(url).close()
                figures[f"ingest_postgresql_{processes}proc_records_s"] = round(
                    _throughput(url, processes, episodes, per_episode)
                )
    finally:
        if server is not None:
            from review_app.memory.postgres import _close_pools

            _close_pools()
            server.stop()
            shutil.rmtree(server.data_dir.parent, ignore_errors=True)
    return figures


if __name__ == "__main__":
    print(json.dumps(run(quick=bool(os.environ.get("QUICK"))), indent=2))
