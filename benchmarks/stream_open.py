"""Opening a day-long episode through its chunk index (issue 19, item 1): first frame and memory, seeks.

A synthetic PR2 day at 100 Hz (24 hours: 8.6 M samples; a quarter hour in quick
mode) is written once with the episode writer, with its overview, and cached in
the temporary folder. A fresh child process then opens it as the viewer does
(:func:`~review_app.episode.open_episode_stream`, the stored overview,
:meth:`Replay.streamed`) and computes the first frame (the robot's link poses
at the episode's start, what the server sends a tab first):

- ``first_frame_s``: from opening the file to that frame (robot model loaded before).
- ``peak_rss_mb``: the child's peak resident memory, imports and robot model included.
- ``seek_ms_p50`` / ``seek_ms_p95`` / ``seek_ms_max``: a frame at a random time
  anywhere in the day (a cold chunk each time, almost always).
- ``chunks_decoded``: chunks decoded over the open and all the seeks, of ``chunks``.
"""

from __future__ import annotations

import hashlib
import multiprocessing
import resource
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["day_file", "run"]

HOURS = 24.0
SEEKS = 60


def _generate(path: str, overview: str, n: int) -> None:
    from benchmarks.mcap_read import synthetic_episode
    from review_app.episode import episode_overview, write_episode, write_overview

    episode = synthetic_episode(n, seed=19)
    write_overview(episode_overview(episode), overview)
    if not Path(path).exists():
        write_episode(episode, path)


def day_file(hours: float) -> tuple[Path, Path]:
    """The cached synthetic day of ``hours`` and its overview (generated in a child process once).

    The file is keyed by the writer and the synthetic episode's code; its overview by those
    and the overview's format version, so a new overview format does not rewrite the 2 GB file.
    """
    from review_app.episode.mcap import format as fmt
    from review_app.episode.mcap import writer
    from review_app.episode.overview import OVERVIEW_VERSION

    digest = hashlib.sha256(Path(writer.__file__).read_bytes() + Path(fmt.__file__).read_bytes())
    root = Path(tempfile.gettempdir()) / "review_app_bench"
    root.mkdir(exist_ok=True)
    digest.update(Path(__file__).with_name("mcap_read.py").read_bytes())
    stem = f"stream-day-{hours:g}h-{digest.hexdigest()[:12]}"
    path, overview = root / f"{stem}.mcap", root / f"{stem}.overview-v{OVERVIEW_VERSION}.npz"
    if not (path.exists() and overview.exists()):
        ctx = multiprocessing.get_context("spawn")
        child = ctx.Process(target=_generate, args=(str(path), str(overview), int(hours * 3600 * 100)))
        child.start()
        child.join()
        if child.exitcode != 0:
            raise RuntimeError(f"generating the {hours:g} h day failed (exit code {child.exitcode})")
    return path, overview


def _measure(path: str, overview_file: str, seeks: int, out: Any) -> None:
    from review_app.episode import open_episode_stream, read_overview
    from review_app.robot import load_robot
    from review_app.viewer.replay import Replay

    robot = load_robot()
    t0 = time.perf_counter()
    stream = open_episode_stream(path)
    replay = Replay.streamed(stream, read_overview(overview_file), robot)
    replay.link_poses(replay.t_start)
    first = time.perf_counter() - t0
    rng = np.random.default_rng(0)
    times = []
    for t in rng.uniform(replay.t_start, replay.t_stop, seeks):
        s0 = time.perf_counter()
        replay.link_poses(float(t))
        times.append(time.perf_counter() - s0)
    ms = np.array(times) * 1e3
    out.put(
        {
            "first_frame_s": first,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "seek_ms_p50": float(np.percentile(ms, 50)),
            "seek_ms_p95": float(np.percentile(ms, 95)),
            "seek_ms_max": float(ms.max()),
            "chunks_decoded": float(stream.chunks_decoded),
            "chunks": float(stream.n_chunks),
        }
    )


def run(*, quick: bool = False) -> dict[str, float | str]:
    hours = 0.25 if quick else HOURS
    path, overview = day_file(hours)
    ctx = multiprocessing.get_context("spawn")
    queue = ctx.Queue()
    child = ctx.Process(target=_measure, args=(str(path), str(overview), 10 if quick else SEEKS, queue))
    child.start()
    figures = queue.get(timeout=600)
    child.join()
    out: dict[str, float | str] = {
        "day_hours": hours,
        "file_mb": path.stat().st_size / 1e6,
        **figures,
        "budget_first_frame_s": 2.0,
        "budget_peak_rss_mb": 500.0,
    }
    return out


if __name__ == "__main__":
    for key, value in run().items():
        print(f"{key}: {value}")
