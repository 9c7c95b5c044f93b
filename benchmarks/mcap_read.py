"""MCAP episode read speed (samples per second), and write speed.

A synthetic PR2 episode at 100 Hz (one hour for the figures) is written with
:func:`review_app.episode.mcap.write_episode` and read back with
:func:`read_episode`; both are timed (best of a few runs, wall clock and CPU
time: the CPU figure is the one to trust on a shared machine). For
comparison, decoding the same joint states and transforms message by message
with the standard ``mcap`` reader and ``mcap_ros2`` decoder is timed on a
slice of the file.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from review_app.episode import Episode, EpisodeMeta, ObjectState, PlanStep, read_episode, write_episode
from review_app.robot import load_robot


def synthetic_episode(n: int, *, seed: int = 0, t0: float = 1_490_757_888.0) -> Episode:
    """A smooth random PR2 episode of ``n`` samples at 100 Hz with plan steps and object states."""
    names = load_robot().required_joints
    rng = np.random.default_rng(seed)
    t = t0 + np.arange(n) * 0.01
    positions = np.cumsum(rng.normal(scale=2e-3, size=(n, len(names))), axis=0)
    heading = np.cumsum(rng.normal(scale=5e-3, size=n))
    speed = 0.3 * (1 + np.sin(np.arange(n) / 3000.0))
    x = np.cumsum(speed * np.cos(heading) * 0.01)
    y = np.cumsum(speed * np.sin(heading) * 0.01)
    base = np.column_stack([x, y, heading])
    step = 1000  # a plan step every 10 s; a carried object's state every 1/3 s, as the simulator logs
    plan = tuple(
        PlanStep("move", (f"place{i}",), float(t[i]), float(t[min(i + step - 1, n - 1)]))
        for i in range(0, n, step)
    )
    objects = tuple(
        ObjectState(float(t[i]), "cup", (float(x[i]), float(y[i]), 0.9), "", "green", "right", "cup")
        for i in range(0, n, 33)
    )
    meta = EpisodeMeta("bench", "pr2", "armar3", "bench", "synthetic", float(t[0]))
    return Episode(meta, t, names, positions, base, plan=plan, objects=objects)


def _standard_decode(path: Path, limit: int) -> tuple[int, float]:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    done = 0
    t0 = time.perf_counter()
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, channel, _, msg in reader.iter_decoded_messages(topics=["/joint_states", "/tf"]):
            if channel.topic == "/joint_states":
                np.asarray(msg.position)
                done += 1
                if done >= limit:
                    break
    return done, time.perf_counter() - t0


def run(*, quick: bool = False) -> dict[str, float | str]:
    n = 20_000 if quick else 360_000  # quick: 200 s; full: one hour at 100 Hz
    repeats = 1 if quick else 3
    episode = synthetic_episode(n)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.mcap"
        write_s = read_s = write_cpu = read_cpu = float("inf")
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            write_episode(episode, path)
            write_s = min(write_s, time.perf_counter() - t0)
            write_cpu = min(write_cpu, time.process_time() - c0)
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            back = read_episode(path)
            read_s = min(read_s, time.perf_counter() - t0)
            read_cpu = min(read_cpu, time.process_time() - c0)
        if not np.array_equal(back.joint_positions, episode.joint_positions):
            raise RuntimeError("benchmark round trip lost data")
        size = os.path.getsize(path)
        std_n, std_s = _standard_decode(path, 2_000 if quick else 20_000)
    read_rate = n / read_s
    return {
        "samples": float(n),
        "joints": float(len(episode.joint_names)),
        "read_samples_per_s": read_rate,
        "read_samples_per_s_cpu": n / read_cpu,
        "write_samples_per_s": n / write_s,
        "write_samples_per_s_cpu": n / write_cpu,
        "standard_decoder_samples_per_s": std_n / std_s,
        "file_bytes_per_sample": size / n,
        "read_day_at_100hz_s_estimate": 8_640_000 / read_rate,
        "read_day_at_100hz_s_estimate_cpu": 8_640_000 * read_cpu / n,
        "note": "one sample = one JointState + one TFMessage (CDR, zstd chunks); object states at 3 Hz",
    }
