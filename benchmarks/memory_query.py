"""Episodic memory: ingestion time and query latency (budget: a 10-minute window in < 10 ms).

One synthetic hour is segmented and ingested (timed), then its records are
stored again, shifted by whole hours, as further episodes (eight hours a day)
until the memory holds over 100,000 records. Then random 10-minute windows,
an object and a day are queried.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.segmentation import generated_hour
from review_app.memory import GraspRecord, Memory, Record, ingest_episode, ingest_records
from review_app.robot import load_robot
from review_app.world import load_kitchen


def _shift(r: Record, dt_s: float) -> Record:
    if isinstance(r, GraspRecord):
        return dataclasses.replace(r, t_happen=r.t_happen + dt_s)
    return dataclasses.replace(r, t_start=r.t_start + dt_s, t_stop=r.t_stop + dt_s)


def run(*, quick: bool = False) -> dict[str, float | str]:
    robot = load_robot()
    kitchen = load_kitchen("armar3")
    hour_s = 600.0 if quick else 3600.0
    target = 5_000 if quick else 100_000
    episode, source = generated_hour(robot, 0, hour_s=hour_s)
    episode = dataclasses.replace(episode, meta=dataclasses.replace(episode.meta, episode_id="hour-0"))
    t0 = episode.t_start
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "memory.sqlite"
        with Memory.open(path) as memory:
            w0 = time.perf_counter()
            report = ingest_episode(memory, episode, robot=robot, kitchen=kitchen)
            ingest_s = time.perf_counter() - w0
            base = memory.query(episode_id="hour-0")
            per_hour = len(base)
            k = 1
            w0 = time.perf_counter()
            while memory.count() < target:
                day, hour = divmod(k, 8)
                shift = day * 86400.0 + hour * hour_s
                meta = dataclasses.replace(episode.meta, episode_id=f"hour-{k}", start_time=t0 + shift)
                ingest_records(
                    memory,
                    meta,
                    [_shift(r, shift) for r in base],
                    t_start=episode.t_start + shift,
                    t_stop=episode.t_stop + shift,
                    n_samples=episode.n_samples,
                )
                k += 1
            bulk_s = time.perf_counter() - w0
            n_records = memory.count()
            rng = np.random.default_rng(0)
            windows = []
            for _ in range(200 if not quick else 20):
                day, hour = divmod(int(rng.integers(k)), 8)
                start = t0 + day * 86400.0 + hour * hour_s + float(rng.uniform(0, hour_s - 600))
                windows.append(start)
            memory.query(t_from=windows[0], t_to=windows[0] + 600)  # warm the page cache
            lat, cpu, sizes = [], [], []
            for start in windows:
                q0, c0 = time.perf_counter(), time.process_time()
                out = memory.query(t_from=start, t_to=start + 600.0)
                lat.append(time.perf_counter() - q0)
                cpu.append(time.process_time() - c0)
                sizes.append(len(out))
            grasps = [r for r in base if isinstance(r, GraspRecord)]
            obj = grasps[0].object if grasps else memory.object_names()[0]
            q0 = time.perf_counter()
            by_object = memory.query(objects=[obj])
            object_ms = (time.perf_counter() - q0) * 1e3
            q0 = time.perf_counter()
            by_day = memory.query(day=dt.datetime.fromtimestamp(t0 + 86400.0, dt.UTC).date())
            day_ms = (time.perf_counter() - q0) * 1e3
            q0 = time.perf_counter()
            window_grasps = memory.query(
                t_from=windows[0], t_to=windows[0] + 600.0, types=["grasp", "release"]
            )
            typed_ms = (time.perf_counter() - q0) * 1e3
            size_mb = path.stat().st_size / 1e6
    lat_ms = sorted(x * 1e3 for x in lat)
    return {
        "memory_records": float(n_records),
        "memory_episodes": float(k),
        "memory_file_mb": size_mb,
        "ingest_one_episode_s": ingest_s,
        "ingest_segment_s": report.segment_s,
        "ingest_write_s": report.write_s,
        "ingest_episode_duration_s": episode.duration_s,
        "ingest_records_per_episode": float(per_hour),
        "bulk_store_records_per_s": (n_records - per_hour) / bulk_s if bulk_s > 0 else 0.0,
        "query_10min_window_ms_median": statistics.median(lat_ms),
        "query_10min_window_ms_p95": lat_ms[int(0.95 * (len(lat_ms) - 1))],
        "query_10min_window_cpu_ms_median": statistics.median(cpu) * 1e3,
        "query_10min_window_records_median": float(statistics.median(sizes)),
        "budget_query_10min_window_ms": 10.0,
        "query_object_ms": object_ms,
        "query_object_records": float(len(by_object)),
        "query_day_ms": day_ms,
        "query_day_records": float(len(by_day)),
        "query_window_grasps_ms": typed_ms,
        "query_window_grasps_records": float(len(window_grasps)),
        "note": f"episodes from {source}, copied by whole hours to 100k+ records; shared 2-core machine",
    }
