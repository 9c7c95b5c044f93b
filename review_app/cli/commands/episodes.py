"""``review-app episodes``: list the episodes in an episodic memory, or remove one."""

from __future__ import annotations

import argparse
import json
import sys

from review_app.clock import has_wall_clock, local_time
from review_app.memory import memory_location


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "episodes",
        description="List the episodes of a memory: start, duration, record counts, robot, map and the "
        "file each came from. --remove ID forgets one episode with all its records, causal events and "
        "object states, in one transaction (e.g. one whose stored data breaks narration).",
    )
    p.add_argument(
        "--memory",
        type=memory_location,
        required=True,
        help="episodic memory: an SQLite file or a postgresql:// URL",
    )
    p.add_argument(
        "--remove",
        default=None,
        metavar="ID",
        help="remove this episode and everything stored with it (ids: review-app episodes --memory M)",
    )
    p.add_argument(
        "--format", choices=("table", "json"), default="table", help="output format (default: table)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from review_app.memory import Memory

    with Memory.open(args.memory, create=False) as memory:
        if args.remove is not None:
            removed = memory.remove(args.remove)
            left = len(memory.episodes())
            _remove_overview(args.memory, args.remove)
            shown = ", ".join(
                _count(removed.get(table, 0), noun)
                for table, noun in (
                    ("records", "record"),
                    ("causal_events", "causal event"),
                    ("object_states", "object state"),
                )
            )
            print(
                f"removed episode {args.remove} from {args.memory}: {shown}; {_count(left, 'episode')} left"
            )
            return 0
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
        start = (
            local_time(i.t_start, i.timezone).isoformat(timespec="seconds")
            if has_wall_clock(i.t_start)
            else f"{i.t_start:.3f} s (sim time)"
        )
        counts = ", ".join(f"{n} {t}" for t, n in sorted(i.record_counts.items()))
        print(
            f"{i.episode_id:{width}s}  {start:25s} {i.duration_s:8.1f}s {i.n_records:8d}  "
            f"{i.timezone}, {i.robot}, {i.map}, {i.scene or '-'}: {i.task or '-'}"
        )
        print(f"{'':{width}s}  {counts or 'no records'}; from {i.source_path or i.source}")
    return 0


def _remove_overview(memory: object, episode_id: str) -> None:
    """The removed episode's overview goes too (it would show a later episode of that id wrongly)."""
    from review_app.episode import overview_path

    path = overview_path(str(memory), episode_id)
    try:
        path.unlink(missing_ok=True)
    except OSError as exc:
        print(
            f"warning: the episode's overview {path} could not be removed: {exc.strerror or exc}",
            file=sys.stderr,
        )


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"
