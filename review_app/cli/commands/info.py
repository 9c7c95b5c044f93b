"""``review-app info FILE.mcap``: what an episode file holds."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from review_app.episode import Episode, read_episode_summary
from review_app.errors import ReviewAppError

__all__ = ["episode_checks", "format_summary", "register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "info",
        help="show an episode file: robot, map, times, joints, channels, plan steps, warnings",
        description="Show what an episode file (MCAP) holds: robot, map, scene, task, start time, "
        "duration, sample rate, joints, channels with message counts, plan steps and any warnings "
        "(e.g. a recording cut off by a crash, NaN samples filled, joints the robot's URDF lacks or the "
        "log lacks, and what `review-app ingest` would refuse).",
    )
    p.add_argument("file", type=Path, help="episode file (.mcap)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON instead of text")
    p.set_defaults(func=run)


def _duration(seconds: float) -> str:
    whole = int(seconds)
    h, rest = divmod(whole, 3600)
    m, s = divmod(rest, 60)
    frac = seconds - whole
    if h:
        return f"{h}:{m:02d}:{s + frac:06.3f} ({seconds:,.3f} s)"
    if m:
        return f"{m}:{s + frac:06.3f} ({seconds:,.3f} s)"
    return f"{seconds:.3f} s"


def format_summary(info: dict[str, Any]) -> str:
    """The text ``review-app info`` prints for an :func:`episode_summary` dict."""
    lines = [
        f"file        {info['path']}",
        f"episode     {info['episode_id']}  (source {info['source'] or '?'}, format {info['format_version'] or '-'})",
        f"robot       {info['robot'] or '(not named)'}",
        f"map         {info['map'] or '(not named)'}",
        f"scene       {info['scene'] or '-'}",
        f"task        {info['task'] or '-'}",
        f"start       {info['start_time_iso']}  ({info['timezone']})",
        f"duration    {_duration(info['duration_s'])}",
        f"samples     {info['samples']:,} at {info['rate_hz']:.1f} Hz",
        f"joints      {len(info['joints'])}: {', '.join(info['joints'])}",
        "channels",
    ]
    width = max((len(c["topic"]) for c in info["channels"]), default=0)
    for c in info["channels"]:
        lines.append(
            f"  {c['topic']:<{width}}  {c['messages']:>10,}  {c['schema'] or '(no schema)'} [{c['message_encoding']}]"
        )
    lines.append(f"plan steps  {len(info['plan'])}")
    for i, s in enumerate(info["plan"], 1):
        params = ", ".join(s["parameters"])
        lines.append(
            f"  {i:3d}. {s['name']}({params})  {s['t_start_s']:9.3f} s .. {s['t_stop_s']:9.3f} s  {s['outcome']}"
        )
    if info["objects"]:
        lines.append(f"objects     {', '.join(info['objects'])}")
    if info["causal_events"]:
        lines.append(f"causal      {info['causal_events']} events")
    if info["warnings"]:
        lines.append("warnings")
        lines.extend(f"  ! {w}" for w in info["warnings"])
    return "\n".join(lines)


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
    check = check_episode(episode, robot, kitchen)
    messages = check.messages()
    if out:  # the map is missing: its own checks did not run
        messages = [m for m in messages if not m.startswith("no map:")]
    return out + messages


def run(args: argparse.Namespace) -> int:
    episode, info = read_episode_summary(args.file)
    info["warnings"].extend(w for w in episode_checks(episode, args.file) if w not in info["warnings"])
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        print(format_summary(info))
    return 0
