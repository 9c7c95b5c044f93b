"""Segmentation throughput on a generated day of 100 Hz logs (budget: >= 1 M samples/s).

The day is 24 one-hour episodes of the simulator's day generator
(``simulate("day")``: pick-and-place, pour, wipe, stir, shift, patrol), or of
the scripted synthetic builder when the simulator is missing, generated one at
a time so only one hour is in memory; only
:func:`review_app.memory.segment.segment_episode` is timed. Peak memory of segmenting
one hour is measured separately with tracemalloc (numpy allocations included).
"""

from __future__ import annotations

import time
import tracemalloc
from collections import Counter

from benchmarks.synthetic import synthetic_day
from review_app.episode import Episode
from review_app.memory import segment_episode
from review_app.robot import Robot, load_robot
from review_app.world import load_kitchen

T0 = 1490688000.0  # 2017-03-28 08:00 UTC


def generated_hour(robot: Robot, index: int, *, hour_s: float = 3600.0) -> tuple[Episode, str]:
    """Hour ``index`` of a generated day, and what generated it.

    The simulator's day generator, with another seed when one seed's plan
    fails; the scripted builder when the simulator is missing or keeps failing.
    """
    start = T0 + index * hour_s
    try:
        from review_app.simulate import simulate
    except ImportError:
        simulate = None  # type: ignore[assignment]
    if simulate is not None:
        for attempt in range(3):
            try:
                episode = simulate(
                    "day", hours=hour_s / 3600.0, seed=index + 1000 * attempt, start_time=start, robot=robot
                )
            except Exception:  # a seed whose generated plan fails: try another
                continue
            return (
                episode,
                "simulate(day)" if attempt == 0 else f"simulate(day) (seed {index + 1000 * attempt})",
            )
    builder = synthetic_day(robot, duration_s=hour_s, seed=index, t0=start, episode_id=f"hour-{index}")
    return builder.build(), "synthetic builder"


def run(*, quick: bool = False) -> dict[str, float | str]:
    robot = load_robot()
    kitchen = load_kitchen("armar3")
    hours, hour_s = (1, 120.0) if quick else (24, 3600.0)
    segment_episode(synthetic_day(robot, duration_s=10.0).build(), robot, kitchen)  # warm up
    wall = cpu = 0.0
    samples = records = 0
    sources: Counter[str] = Counter()
    for h in range(hours):
        episode, source = generated_hour(robot, h, hour_s=hour_s)
        sources[source.split(" (")[0]] += 1
        w0, c0 = time.perf_counter(), time.process_time()
        out = segment_episode(episode, robot, kitchen)
        wall += time.perf_counter() - w0
        cpu += time.process_time() - c0
        samples += episode.n_samples
        records += len(out)
    episode, _ = generated_hour(robot, 99, hour_s=hour_s)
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
        "note": f"{hours} episode(s) of {hour_s:.0f} s at 100 Hz ({dict(sources)}); shared 2-core machine: "
        "wall time varies with load, cpu time is the process's own",
    }
