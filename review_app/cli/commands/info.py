"""``review-app info FILE.mcap``: what an episode file holds."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

from review_app.cli.summary import format_summary
from review_app.errors import ReviewAppError

if TYPE_CHECKING:
    from review_app.episode import Episode

__all__ = ["episode_checks", "register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "info",
        description="Show what an episode file (MCAP) holds: robot, map, scene, task, start time, "
        "duration, sample rate, joints, channels with message counts, plan steps and any warnings "
        "(e.g. a recording cut off by a crash, NaN samples filled, joints the robot's URDF lacks or the "
        "log lacks, and what `review-app ingest` would refuse).",
    )
    p.add_argument("file", type=Path, help="episode file (.mcap)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON instead of text")
    p.set_defaults(func=run)


def episode_checks(episode: Episode, path: Path) -> list[str]:
    """What ingest would warn about or refuse, against the robot and map the metadata names."""
    from review_app.memory import check_episode, kitchen_for, robot_for

    meta = episode.meta
    try:
        robot = robot_for(meta, path)
    except ReviewAppError as exc:
        return [f"ingest refuses it: the robot {meta.robot or 'pr2'!r} cannot be loaded: {exc}"]
    out = []
    try:
        kitchen = kitchen_for(meta, path)
    except ReviewAppError as exc:
        out.append(
            f"ingest refuses it unless --map names another: the map {meta.map!r} cannot be loaded: {exc}"
        )
        kitchen = None
    from review_app.robot import visual_geometry

    out.extend(visual_geometry(robot).warnings)  # meshes the viewer draws from collision shapes or boxes
    check = check_episode(episode, robot, kitchen)
    messages = check.messages()
    if out:  # the map is missing: its own checks did not run
        messages = [m for m in messages if not m.startswith("no map:")]
    return out + messages


def run(args: argparse.Namespace) -> int:
    from review_app.episode import read_episode_summary

    episode, info = read_episode_summary(args.file)
    info["warnings"].extend(w for w in episode_checks(episode, args.file) if w not in info["warnings"])
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        print(format_summary(info))
    return 0
