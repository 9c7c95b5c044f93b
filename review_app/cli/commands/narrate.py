"""``review-app narrate``: the robot tells what it did, at the levels you ask for."""

from __future__ import annotations

import argparse
import datetime as dt
import sys
from pathlib import Path

from review_app.cli.voice_options import add_speak_argument
from review_app.errors import QueryError
from review_app.memory import memory_location

_FORMATS = ("txt", "md", "json", "srt", "vtt", "mcap")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "narrate",
        description="Narrate what the robot did (the narration paper's Algorithm 1): choose the time of "
        "interest (--episode, --day, --from/--to), the objects of interest (--object) and the verbalization "
        "levels. --semantic: 1 the task, 2 the executed plan, 3 the primitive actions. At semantic 3, "
        "--abstraction: 1 world coordinates, 2 nearest landmarks, 3 moving tendency and region; "
        "--specificity: 1 execution time only, 2 adds distance, speed, hand and base turn, 3 adds the base's "
        "facing direction and object characteristics. Times T are epoch seconds or ISO date-times (naive ones "
        "are in the memory's timezone, UTC when its episodes use several). srt and vtt cue times count from "
        "the episode's start; mcap holds foxglove.Log messages on the episode's clock.",
    )
    p.add_argument(
        "--memory",
        type=memory_location,
        required=True,
        help="episodic memory: an SQLite file or a postgresql:// URL",
    )
    p.add_argument("--episode", default=None, help="one episode id only")
    p.add_argument("--day", default=None, help="a date YYYY-MM-DD, in each episode's own timezone")
    p.add_argument("--from", dest="t_from", default=None, metavar="T", help="window start")
    p.add_argument("--to", dest="t_to", default=None, metavar="T", help="window end")
    p.add_argument(
        "--object", dest="objects", action="append", default=[], metavar="NAME", help="object (repeatable)"
    )
    for flag, what in (("semantic", "E"), ("abstraction", "A"), ("specificity", "S")):
        p.add_argument(f"--{flag}", type=int, default=2, metavar=what, help=f"{flag} level 1..3 (default 2)")
    p.add_argument("--lang", default="en", help="template language (a folder of templates/, default en)")
    p.add_argument("--format", choices=_FORMATS, default="txt", help="transcript format (default txt)")
    p.add_argument("--out", type=Path, default=None, help="file to write (default: standard output)")
    p.add_argument("--templates", type=Path, default=None, help="templates folder (default: the bundled one)")
    p.add_argument("--maps", type=Path, default=None, help="maps folder (default: the bundled one)")
    add_speak_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from review_app.clock import memory_zone, parse_time_option
    from review_app.memory import Memory, is_memory_url
    from review_app.narrate import Levels, NarrationQuery, query_transcript

    levels = Levels(args.semantic, args.abstraction, args.specificity)
    day = None
    if args.day is not None:
        try:
            day = dt.date.fromisoformat(args.day)
        except ValueError:
            raise QueryError(f"--day {args.day!r} is not a date YYYY-MM-DD") from None
    if args.memory is not None and not is_memory_url(args.memory) and not Path(args.memory).is_file():
        raise QueryError(f"memory file not found: {args.memory}")
    with Memory.open(args.memory, create=False) as memory:
        tz = memory_zone(memory.episodes())
        query = NarrationQuery(
            levels=levels,
            episode_id=args.episode,
            day=day,
            t_from=parse_time_option(args.t_from, tz, "--from"),
            t_to=parse_time_option(args.t_to, tz, "--to"),
            objects=tuple(args.objects),
        )
        data = query_transcript(
            memory, query, args.format, lang=args.lang, templates_dir=args.templates, maps_dir=args.maps
        )
        speech = None
        if args.speak or args.speak_out is not None:
            from review_app.narrate import narrate_query

            segments = narrate_query(
                memory, query, lang=args.lang, templates_dir=args.templates, maps_dir=args.maps
            )
            speech = " ".join(seg.text for seg in segments)
    if args.out is None:
        sys.stdout.buffer.write(data)
        sys.stdout.flush()
    else:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_bytes(data)
        print(f"wrote {args.out} ({len(data)} bytes)", file=sys.stderr)
    if speech:
        from review_app.cli.voice_options import speak_from_args

        speak_from_args(args, speech)
    return 0
