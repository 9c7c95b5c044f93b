"""``review-app export``: an episode with its narration for the other viewers (Foxglove, Rerun)."""

from __future__ import annotations

import argparse
import functools
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from review_app.cli.share_inputs import add_input_arguments, levels_of, load_inputs
from review_app.errors import ReviewAppError

if TYPE_CHECKING:
    from review_app.share import ExportReport

__all__ = ["EXPORT_FORMATS", "register", "run", "summary"]

#: Format -> the file suffix it writes.
EXPORT_FORMATS = {"foxglove": ".mcap", "rerun": ".rrd"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        description="Write an episode for the other robot log viewers, with the narration on the same clock. "
        "foxglove: an MCAP file with /joint_states (sensor_msgs/JointState), /tf and /tf_static "
        "(tf2_msgs/TFMessage, every link from forward kinematics), the robot's meshes, the kitchen and the "
        "objects as foxglove.SceneUpdate, the narration as foxglove.Log (/narration) and each narration "
        "segment as a foxglove.Event (/narration/segments), and with --memory each reviewer's bookmark of the episode "
        "as a foxglove.Event (/bookmarks; see review-app bookmarks). rerun: a recording with the URDF, each joint's "
        "transform over time, the base pose and path, the kitchen, the objects and the narration as text "
        "logs, on the timeline 'time'.",
    )
    add_input_arguments(p)
    p.add_argument(
        "--format",
        choices=sorted(EXPORT_FORMATS),
        default=None,
        help="what to write (default: from the --out suffix, .mcap foxglove, .rrd rerun)",
    )
    p.add_argument("--out", type=Path, required=True, help="file to write (.mcap or .rrd)")
    p.add_argument(
        "--rate",
        type=float,
        default=30.0,
        metavar="HZ",
        help="joint states and transforms at most this often, 0 for every sample (default 30)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from review_app.share import episode_segments, write_foxglove_mcap, write_rerun_recording

    fmt = args.format
    suffix = args.out.suffix.lower()
    if fmt is None:
        by_suffix = {s: f for f, s in EXPORT_FORMATS.items()}
        if suffix not in by_suffix:
            raise ReviewAppError(
                f"cannot tell the format from {args.out.name!r}: give --format foxglove or rerun, "
                "or an --out ending in .mcap or .rrd"
            )
        fmt = by_suffix[suffix]
    if suffix != EXPORT_FORMATS[fmt]:
        raise ReviewAppError(
            f"--format {fmt} writes a {EXPORT_FORMATS[fmt]} file; --out is {args.out.name!r}"
        )
    if not (args.rate == 0 or 0 < args.rate <= 1000):
        raise ReviewAppError(f"--rate must be from 0 (every sample) to 1000 Hz, got {args.rate}")
    levels = levels_of(args.levels)
    inputs = load_inputs(args)
    segments = episode_segments(
        inputs.memory,
        inputs.episode_id,
        levels,
        lang=args.lang,
        templates_dir=args.templates,
        maps_dir=args.maps,
    )
    if not segments:
        print(f"warning: the memory has no narration of {inputs.episode_id}", file=sys.stderr)
    bar = tqdm(total=0, unit="step", desc=f"export {fmt}", file=sys.stderr, leave=False)

    def progress(done: int, total: int) -> None:
        if bar.total != total:
            bar.reset(total=total)
        bar.update(done - bar.n)

    if fmt == "foxglove":
        marks = inputs.memory.bookmarks(episode_id=inputs.episode_id)
        write: Callable[..., ExportReport] = functools.partial(write_foxglove_mcap, bookmarks=marks)
    else:
        write = write_rerun_recording
    try:
        report = write(
            args.out,
            episode=inputs.episode,
            robot=inputs.robot,
            kitchen=inputs.kitchen,
            segments=segments,
            levels=levels,
            rate_hz=args.rate,
            title=inputs.title,
            progress=progress,
        )
    except OSError as exc:
        raise ReviewAppError(f"cannot write {args.out}: {exc.strerror or exc}") from None
    finally:
        bar.close()
    for reason in report.skipped:
        print(f"warning: robot geometry left out: {reason}", file=sys.stderr)
    print(f"wrote {args.out} ({report.n_bytes:,} bytes, {fmt}): {summary(report.counts)}")
    return 0


def summary(counts: dict[str, int]) -> str:
    """``/tf 1,003, /transforms/* 30 x 1,003, ...``: what an export holds, per topic or entity group."""
    groups: dict[str, list[int]] = {}
    for name, count in counts.items():
        parts = name.split("/")
        key = "/".join(parts[:2]) + "/*" if len(parts) > 2 and parts[1] in ("transforms", "objects") else name
        if name.startswith("/world/objects/"):
            key = "/world/objects/*"
        groups.setdefault(key, []).append(count)
    shown = []
    for key, values in groups.items():
        if len(values) == 1:
            shown.append(f"{key} {values[0]:,}")
        elif len(set(values)) == 1:
            shown.append(f"{key} {len(values)} x {values[0]:,}")
        else:
            shown.append(f"{key} {len(values)} entities, {sum(values):,} rows")
    return ", ".join(shown)
