"""``review-app episodes``: list the episodes in an episodic memory."""

from __future__ import annotations

import argparse
import datetime as dt
import json
import sys
from pathlib import Path

from review_app.memory import _zone


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("episodes", help="list the episodes stored in an episodic memory")
    p.add_argument("--memory", type=Path, required=True, help="episodic memory file (SQLite)")
    p.add_argument(
        "--format", choices=("table", "json"), default="table", help="output format (default: table)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from review_app.memory import Memory

    with Memory.open(args.memory, create=False) as memory:
        infos = memory.episodes()
    if args.format == "json":
        print(json.dumps([vars(i) for i in infos], indent=2))
        return 0
    if not infos:
        print(f"the memory {args.memory} holds no episodes", file=sys.stderr)
        return 0
    width = max(len("episode"), *(len(i.episode_id) for i in infos))
    print(
        f"{'episode':{width}s}  {'start':25s} {'duration':>9s} {'records':>8s}  timezone, robot, map, scene: task"
    )
    for i in infos:
        start = dt.datetime.fromtimestamp(i.t_start, _zone(i.timezone)).isoformat(timespec="seconds")
        counts = ", ".join(f"{n} {t}" for t, n in sorted(i.record_counts.items()))
        print(
            f"{i.episode_id:{width}s}  {start:25s} {i.duration_s:8.1f}s {i.n_records:8d}  "
            f"{i.timezone}, {i.robot}, {i.map}, {i.scene or '-'}: {i.task or '-'}"
        )
        print(f"{'':{width}s}  {counts or 'no records'}; from {i.source_path or i.source}")
    return 0
