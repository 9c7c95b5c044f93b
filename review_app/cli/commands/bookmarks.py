"""``review-app bookmarks``: list, add, edit and remove reviewers' bookmarks in an episodic memory."""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING

from review_app.memory import memory_location

if TYPE_CHECKING:
    from review_app.memory import Bookmark, EpisodeInfo, Memory

__all__ = ["register", "run"]

_TIMES = (
    "Times T are seconds from the episode's start (12.5, 1:02.5, 1:00:00) or ISO date-times on the "
    "episode's clock (2017-03-28T23:24:48; naive ones in the episode's timezone)."
)


def _memory_option(p: argparse.ArgumentParser, *, main: bool) -> None:
    p.add_argument(
        "--memory",
        type=memory_location,
        # (an action's own --memory must not overwrite one given before the action)
        default=None if main else argparse.SUPPRESS,
        help="episodic memory: an SQLite file or a postgresql:// URL",
    )


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bookmarks",
        description="Reviewers' bookmarks: named time spans of an episode with a note, kept in the "
        "episodic memory, so every reviewer of the memory (and the review page) sees them. Without an "
        "action, list them (--episode: one episode's); `add` makes one, `edit` and `rename` change one, "
        f"`remove` forgets one. {_TIMES}",
    )
    _memory_option(p, main=True)
    p.add_argument("--episode", default=None, help="one episode's bookmarks only")
    p.add_argument(
        "--format", choices=("table", "json"), default="table", help="output format (default: table)"
    )
    p.set_defaults(func=run, action=None)
    actions = p.add_subparsers(dest="action", metavar="ACTION")

    add = actions.add_parser("add", help="bookmark a time span of an episode", description=_TIMES)
    _memory_option(add, main=False)
    add.add_argument(
        "--episode",
        default=argparse.SUPPRESS,
        help="the episode (default: the memory's only episode, if it holds one)",
    )
    add.add_argument("--from", dest="t_from", required=True, metavar="T", help="span start")
    add.add_argument("--to", dest="t_to", required=True, metavar="T", help="span end")
    add.add_argument("--name", required=True, help="a few words: what happens in the span")
    add.add_argument("--note", default="", help="a longer note (default: none)")
    add.add_argument("--by", default=None, help="who makes it (default: the operating system's user)")

    edit = actions.add_parser(
        "edit", help="change a bookmark's name, note or span", description=f"Give what changes. {_TIMES}"
    )
    _memory_option(edit, main=False)
    edit.add_argument("id", metavar="ID", help="the bookmark (ids: review-app bookmarks --memory M)")
    edit.add_argument("--name", default=None, help="new name")
    edit.add_argument("--note", default=None, help="new note ('' clears it)")
    edit.add_argument("--from", dest="t_from", default=None, metavar="T", help="new span start")
    edit.add_argument("--to", dest="t_to", default=None, metavar="T", help="new span end")

    rename = actions.add_parser("rename", help="give a bookmark a new name")
    _memory_option(rename, main=False)
    rename.add_argument("id", metavar="ID", help="the bookmark")
    rename.add_argument("name", metavar="NAME", help="its new name")

    remove = actions.add_parser("remove", help="forget a bookmark")
    _memory_option(remove, main=False)
    remove.add_argument("id", metavar="ID", help="the bookmark")

    listing = actions.add_parser("list", help="list them (as with no action)")
    _memory_option(listing, main=False)


def _time(text: str | None, episode: EpisodeInfo, what: str) -> float | None:
    from review_app.cli.commands.clip import clip_time

    if text is None:
        return None
    return clip_time(text, episode_start=episode.t_start, timezone=episode.timezone or "UTC", what=what)


def _episode(memory: Memory, wanted: str | None) -> EpisodeInfo:
    from review_app.errors import QueryError, UnknownNameError

    infos = {e.episode_id: e for e in memory.episodes()}
    if wanted is None:
        if len(infos) == 1:
            return next(iter(infos.values()))
        raise QueryError(
            f"the memory {memory.path} holds {len(infos)} episodes: say which with --episode "
            f"({', '.join(infos) or 'ingest one first'})"
        )
    if wanted not in infos:
        raise UnknownNameError("episode", wanted, list(infos))
    return infos[wanted]


def _span(b: Bookmark, infos: dict[str, EpisodeInfo]) -> str:
    start = infos[b.episode_id].t_start if b.episode_id in infos else b.t_from
    return f"{b.t_from - start:.3f} s to {b.t_to - start:.3f} s ({b.duration_s:.3f} s)"


def run(args: argparse.Namespace) -> int:
    from review_app.errors import QueryError
    from review_app.memory import Memory

    if args.memory is None:
        raise QueryError("give the memory: review-app bookmarks --memory M ...")
    with Memory.open(args.memory, create=False) as memory:
        if args.action == "add":
            e = _episode(memory, getattr(args, "episode", None))
            t_from, t_to = _time(args.t_from, e, "--from"), _time(args.t_to, e, "--to")
            assert t_from is not None and t_to is not None
            b = memory.add_bookmark(
                e.episode_id, t_from=t_from, t_to=t_to, name=args.name, note=args.note, by=args.by
            )
            print(
                f"bookmark {b.id} {b.name!r}: episode {b.episode_id}, {_span(b, {e.episode_id: e})}, by {b.by}"
            )
            return 0
        if args.action in ("edit", "rename"):
            old = memory.bookmark(args.id)
            e = _episode(memory, old.episode_id)
            b = memory.update_bookmark(
                old.id,
                name=args.name,
                note=getattr(args, "note", None),
                t_from=_time(getattr(args, "t_from", None), e, "--from"),
                t_to=_time(getattr(args, "t_to", None), e, "--to"),
            )
            print(
                f"bookmark {b.id} {b.name!r}: episode {b.episode_id}, {_span(b, {e.episode_id: e})}, by {b.by}"
            )
            return 0
        infos = {e.episode_id: e for e in memory.episodes()}
        if args.action == "remove":
            b = memory.remove_bookmark(args.id)
            print(f"removed bookmark {b.id} {b.name!r} (episode {b.episode_id}, {_span(b, infos)})")
            return 0
        marks = memory.bookmarks(episode_id=args.episode)
    if args.format == "json":
        print(json.dumps([_as_json(b, infos) for b in marks], indent=2))
        return 0
    if not marks:
        which = f"episode {args.episode} of " if args.episode else ""
        print(f"no bookmarks in {which}the memory {args.memory}", file=sys.stderr)
        return 0
    _print_table(marks, infos)
    return 0


def _as_json(b: Bookmark, infos: dict[str, EpisodeInfo]) -> dict[str, object]:
    start = infos[b.episode_id].t_start if b.episode_id in infos else b.t_from
    return {**b.to_dict(), "from_s": round(b.t_from - start, 6), "to_s": round(b.t_to - start, 6)}


def _print_table(marks: list[Bookmark], infos: dict[str, EpisodeInfo]) -> None:
    from review_app.clock import shown_time

    width = max(len("episode"), *(len(b.episode_id) for b in marks))
    by_width = max(len("by"), *(len(b.by) for b in marks))
    print(
        f"{'id':>4s}  {'episode':{width}s}  {'start':23s} {'from s':>9s} {'to s':>9s}  {'by':{by_width}s}  name: note"
    )
    for b in marks:
        e = infos.get(b.episode_id)
        start = e.t_start if e else b.t_from
        clock = shown_time(b.t_from, e.timezone if e else "UTC", t_start=start, milliseconds=True)
        note = " ".join(b.note.split())
        note = note if len(note) <= 60 else note[:59] + "…"
        print(
            f"{b.id:4d}  {b.episode_id:{width}s}  {clock:23s} {b.t_from - start:9.3f} {b.t_to - start:9.3f}  "
            f"{b.by:{by_width}s}  {b.name}{': ' + note if note else ''}"
        )
