"""``review-app where``: where is (or was) an object, said the way a person would."""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "where",
        help="say where an object is (or was at a time), as reference-direction-target phrases",
        description="Describe where OBJECT is, from the object states of the episodic memory: its support "
        "(on the sink, in the fridge) and, when another object of its kind could be meant, as few more "
        "relations as tell them apart (to the left of the stove). Left and right are the listener's "
        "(standing in the middle of the kitchen) or the robot's (from its base pose at that time).",
    )
    p.add_argument("--memory", type=Path, required=True, help="episodic memory file (SQLite)")
    p.add_argument("object", metavar="OBJECT", help="object name, as the memory knows it (e.g. greencup)")
    p.add_argument(
        "--at",
        default=None,
        metavar="TIME",
        help="epoch seconds or an ISO date-time (naive: the memory's timezone); default: the latest state",
    )
    p.add_argument("--episode", default=None, help="only this episode's object states")
    p.add_argument(
        "--viewpoint",
        choices=("listener", "robot"),
        default="listener",
        help="whose left and right (default: listener)",
    )
    p.add_argument(
        "--landmark",
        action="store_true",
        help="also name a nearby object when the support alone would do (as people often do)",
    )
    p.add_argument("--json", action="store_true", help="print the sentence with its RDT chain as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from review_app.commands.records import parse_time
    from review_app.memory import Memory
    from review_app.spatial import where

    with Memory.open(args.memory, create=False) as memory:
        zones = memory.timezones()
        at = parse_time(args.at, zones[0] if len(zones) == 1 else "UTC", "--at")
        description = where(
            memory,
            args.object,
            at=at,
            viewpoint=args.viewpoint,
            episode_id=args.episode,
            landmark=args.landmark,
        )
    if args.json:
        out = {
            "text": description.text,
            "location": description.location,
            "target": description.target,
            "unambiguous": description.unambiguous,
            "viewpoint": description.viewpoint,
            "at": at,
            "chain": [dataclasses.asdict(node) for node in description.chain],
        }
        print(json.dumps(out, indent=2))
    else:
        print(description.text)
    return 0
