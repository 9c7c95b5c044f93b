"""Clip speed: a 30 s narrated clip of the bundled demo episode (848x480, 20 fps, E3 A2 S2), budget 60 s.

Everything ``review-app clip`` does after loading: the camera, the kitchen drawn
once, 600 frames of the robot rasterized in software, the subtitles burnt in,
H.264 encoding by ffmpeg (in its own process, beside the renderer). Also the
renderer alone per frame, and the Foxglove and Rerun exports of the whole episode.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from review_app.narrate import Levels
from review_app.paths import data_dir
from review_app.share import (
    ClipSettings,
    EpisodeMotion,
    ReplayRenderer,
    clip_camera,
    episode_segments,
    load_share_inputs,
    render_clip,
    write_foxglove_mcap,
    write_rerun_recording,
)

__all__ = ["run"]

#: The bundled demo episode (the paper's pick-and-place).
DEMO = data_dir("scenes") / "demo" / "pick_and_place.mcap"

CLIP_S = 30.0


def run(*, quick: bool) -> dict[str, float | str]:
    out: dict[str, float | str] = {}
    inputs = load_share_inputs(DEMO)
    episode = inputs.episode
    t0 = float(episode.t[0])
    length = 2.0 if quick else CLIP_S
    t_from, t_to = t0 + 1.0, t0 + 1.0 + length
    levels = Levels(3, 2, 2)
    settings = ClipSettings()
    segments = episode_segments(inputs.memory, inputs.episode_id, levels, t_from=t_from, t_to=t_to)
    with tempfile.TemporaryDirectory(prefix="clip-bench-") as tmp:
        folder = Path(tmp)
        started = time.perf_counter()
        report = render_clip(
            folder / "clip.mp4",
            episode=episode,
            robot=inputs.robot,
            kitchen=inputs.kitchen,
            segments=segments,
            t_from=t_from,
            t_to=t_to,
            settings=settings,
            title=inputs.title,
        )
        wall = time.perf_counter() - started
        out["clip_length_s"] = length
        out["clip_wall_s"] = wall
        out["clip_frames"] = float(report.n_frames)
        out["clip_ms_per_frame"] = 1000 * wall / report.n_frames
        out["clip_real_time_factor"] = length / wall
        out["clip_mb"] = (folder / "clip.mp4").stat().st_size / 1e6
        out["clip_subtitles"] = float(len(report.cues))
        out["clip_size"] = f"{settings.width}x{settings.height} at {settings.fps:g} fps"
        out["budget_clip_wall_s_for_30s"] = 60.0

        motion = EpisodeMotion(episode, inputs.robot)
        camera = clip_camera(
            motion, inputs.kitchen, t_from, t_to, width=settings.width, height=settings.height
        )
        renderer = ReplayRenderer(motion, inputs.kitchen, camera, path_span=(t_from, t_to))
        times = np.linspace(t_from, t_to, 10 if quick else 100)
        started = time.perf_counter()
        for t in times:
            renderer.render(float(t))
        out["render_only_ms_per_frame"] = 1000 * (time.perf_counter() - started) / times.size

        all_segments = episode_segments(inputs.memory, inputs.episode_id, levels)
        for name, write, suffix in (
            ("foxglove", write_foxglove_mcap, ".mcap"),
            ("rerun", write_rerun_recording, ".rrd"),
        ):
            started = time.perf_counter()
            written = write(
                folder / f"episode{suffix}",
                episode=episode,
                robot=inputs.robot,
                kitchen=inputs.kitchen,
                segments=all_segments,
                levels=levels,
            )
            out[f"export_{name}_{episode.duration_s:.0f}s_episode_s"] = time.perf_counter() - started
            out[f"export_{name}_mb"] = written.n_bytes / 1e6
    inputs.memory.close()
    return out
