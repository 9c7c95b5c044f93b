"""``review-app records``: query the episodic memory by day, time, object and type."""

from __future__ import annotations

import argparse
import datetime as dt
import json
import sys

from review_app.clock import ELAPSED_NOTE, has_wall_clock, memory_zone, parse_time_option, shown_time
from review_app.errors import QueryError
from review_app.memory import RECORD_TYPES, Record, memory_location


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "records",
        description="Query the episodic memory. Every filter narrows the result; records that intersect the "
        "window count. --object keeps the records that involve the object and the moves that lead to and "
        "away from it. Times T are epoch seconds or ISO date-times (naive ones are in the memory's timezone: "
        "that of its latest episode).",
    )
    p.add_argument(
        "--memory",
        type=memory_location,
        required=True,
        help="episodic memory: an SQLite file or a postgresql:// URL",
    )
    p.add_argument("--day", default=None, help="a date YYYY-MM-DD, in each episode's own timezone")
    p.add_argument("--from", dest="t_from", default=None, metavar="T", help="window start")
    p.add_argument("--to", dest="t_to", default=None, metavar="T", help="window end")
    p.add_argument("--episode", default=None, help="one episode id only")
    p.add_argument(
        "--object", dest="objects", action="append", default=[], metavar="NAME", help="object (repeatable)"
    )
    p.add_argument(
        "--type",
        dest="types",
        action="append",
        default=[],
        metavar="TYPE",
        help=f"record type (repeatable): {', '.join(RECORD_TYPES)}",
    )
    p.add_argument(
        "--format",
        choices=("log", "json", "table"),
        default="log",
        help="log: the paper's one-line format; json: with ids; table: for reading (default: log)",
    )
    p.set_defaults(func=run)


def _summary(r: Record) -> str:
    d = vars(r) if r.type != "grasp" and r.type != "release" else {}
    if r.type == "action":
        return f"{d['name']}({', '.join(d['parameters'])}) {d['outcome']}"
    if r.type == "platform":
        (x0, y0, a0), (x1, y1, a1) = d["pose_start"], d["pose_stop"]
        return f"({x0:.2f}, {y0:.2f}, {a0:.2f}) -> ({x1:.2f}, {y1:.2f}, {a1:.2f})"
    if r.type == "endEffector":
        p0, p1 = d["position_start_world"], d["position_stop_world"]
        return f"{d['hand']} at {d['range'] or '?'}: ({p0[0]:.2f}, {p0[1]:.2f}, {p0[2]:.2f}) -> ({p1[0]:.2f}, {p1[1]:.2f}, {p1[2]:.2f})"
    return f"{getattr(r, 'object', '')} {getattr(r, 'hand', '')}".strip()


def run(args: argparse.Namespace) -> int:
    from review_app.memory import Memory, format_record, record_to_dict

    with Memory.open(args.memory, create=False) as memory:
        tz = memory_zone(memory.episodes())
        day = None
        if args.day is not None:
            try:
                day = dt.date.fromisoformat(args.day)
            except ValueError:
                raise QueryError(f"--day {args.day!r} is not a date YYYY-MM-DD") from None
        records = memory.query(
            day=day,
            t_from=parse_time_option(args.t_from, tz, "--from"),
            t_to=parse_time_option(args.t_to, tz, "--to"),
            episode_id=args.episode,
            objects=args.objects,
            types=args.types,
        )
        episodes = {e.episode_id: e for e in memory.episodes()}
        zone_of = {eid: e.timezone for eid, e in episodes.items()}
    if args.format == "json":
        print(json.dumps([record_to_dict(r) for r in records], indent=2))
    elif args.format == "log":
        said: set[str] = set()
        for r in records:
            e = episodes.get(r.episode_id)
            start = e.t_start if e else None
            if start is not None and not has_wall_clock(start) and r.episode_id not in said:
                said.add(r.episode_id)  # a comment line: read_log skips it
                print(f"# episode {r.episode_id}: {ELAPSED_NOTE} (at {start:.3f} s on the log's clock)")
            print(format_record(r, tz=zone_of.get(r.episode_id, "UTC"), t_start=start))
    else:
        print(f"{'id':>7s} {'type':11s} {'start':23s} {'duration':>9s}  what")
        for r in records:
            e = episodes.get(r.episode_id)
            shown = shown_time(
                r.t_start,
                zone_of.get(r.episode_id, "UTC"),
                t_start=e.t_start if e else r.t_start,
                milliseconds=True,
            )
            print(f"{r.id:7d} {r.type:11s} {shown:23s} {r.t_stop - r.t_start:8.2f}s  {_summary(r)}")
    if not records:
        print("no records match these filters", file=sys.stderr)
    return 0
