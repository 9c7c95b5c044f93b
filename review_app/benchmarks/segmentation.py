"""Segmentation throughput on a generated day of 100 Hz logs (budget: >= 1 M samples/s).

The day is 24 one-hour synthetic PR2 episodes (drive, reach, grasp, carry,
place), generated one at a time so only one hour is in memory; only
:func:`review_app.segment.segment_episode` is timed. Peak memory of segmenting
one hour is measured separately with tracemalloc (numpy allocations included).
"""

from __future__ import annotations

import time
import tracemalloc

from review_app.kitchen import load_kitchen
from review_app.robot import load_robot
from review_app.segment import segment_episode

from .synthetic import synthetic_day


def run(*, quick: bool = False) -> dict[str, float | str]:
    robot = load_robot()
    kitchen = load_kitchen("armar3")
    hours, hour_s = (1, 120.0) if quick else (24, 3600.0)
    segment_episode(synthetic_day(robot, duration_s=10.0).build(), robot, kitchen)  # warm up
    wall = cpu = 0.0
    samples = records = 0
    for h in range(hours):
        episode = synthetic_day(robot, duration_s=hour_s, seed=h, t0=1490757888.0 + h * hour_s).build()
        w0, c0 = time.perf_counter(), time.process_time()
        out = segment_episode(episode, robot, kitchen)
        wall += time.perf_counter() - w0
        cpu += time.process_time() - c0
        samples += episode.n_samples
        records += len(out)
    episode = synthetic_day(robot, duration_s=hour_s, seed=99).build()
    tracemalloc.start()
    segment_episode(episode, robot, kitchen)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    data_mb = (episode.joint_positions.nbytes + episode.base_poses.nbytes + episode.t.nbytes) / 1e6
    return {
        "samples": float(samples),
        "records": float(records),
        "segment_samples_per_s_wall": samples / wall,
        "segment_samples_per_s_cpu": samples / cpu,
        "segment_day_s_wall": wall,
        "budget_segment_samples_per_s": 1e6,
        "peak_memory_mb_per_hour_episode": peak / 1e6,
        "episode_arrays_mb_per_hour": data_mb,
        "note": f"{hours} episode(s) of {hour_s:.0f} s at 100 Hz; 2-core shared machine, wall time varies with load",
    }
