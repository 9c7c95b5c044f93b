"""``review-app where``: where is (or was) an object, said the way a person would."""

from __future__ import annotations

import argparse
import dataclasses
import json
from typing import TYPE_CHECKING

from review_app.errors import QueryError
from review_app.memory import memory_location

if TYPE_CHECKING:
    from review_app.memory import Memory


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "where",
        description="Describe where OBJECT is, from the object states of the episodic memory: its support "
        "(on the sink, in the fridge) and, when another object of its kind could be meant, as few more "
        "relations as tell them apart (to the left of the stove). Left and right are the listener's "
        "(standing in the middle of the kitchen) or the robot's (from its base pose at that time).",
    )
    p.add_argument(
        "--memory",
        type=memory_location,
        required=True,
        help="episodic memory: an SQLite file or a postgresql:// URL",
    )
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
    from review_app.clock import memory_zone, parse_time_option
    from review_app.memory import Memory
    from review_app.spatial import where

    with Memory.open(args.memory, create=False) as memory:
        at = parse_time_option(args.at, memory_zone(memory.episodes()), "--at")
        before = _before_memory(memory, at, args.episode)
        if before is not None:
            if args.json:
                print(json.dumps({"text": before, "location": None, "at": at, "chain": []}, indent=2))
            else:
                print(before)
            return 0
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


def _before_memory(memory: Memory, at: float | None, episode_id: str | None) -> str | None:
    """The honest answer when ``at`` is before everything the memory (or the episode) holds, else None.

    Raises:
        QueryError: the memory holds no episodes at all.
    """
    from review_app.clock import clock_text

    episodes = memory.episodes()
    if not episodes:
        raise QueryError(
            f"the memory {memory.path} holds no episodes, so it knows nowhere any object was; "
            f"ingest one first: review-app ingest FILE.mcap --memory {memory.path}"
        )
    if at is None:
        return None
    if episode_id is not None:
        episodes = [e for e in episodes if e.episode_id == episode_id]
        if not episodes:
            return None  # where() names the unknown episode with the known ones
    first = min(episodes, key=lambda e: e.t_start)
    if at >= first.t_start:
        return None
    shown = f"{clock_text(first.t_start, first.timezone)} {first.timezone}"
    if episode_id is not None:
        return f"I have no memory of episode {episode_id} before {shown}, when it begins."
    return f"I have no memory before {shown}, when my first episode ({first.episode_id}) begins."
