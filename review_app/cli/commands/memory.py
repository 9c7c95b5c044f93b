"""``review-app memory copy SRC DST``: move a memory between an SQLite file and PostgreSQL."""

from __future__ import annotations

import argparse
import sys

from review_app.memory import memory_location


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "memory",
        description="Manage whole memories. `memory copy SRC DST` copies every episode, record, link, causal "
        "event and object state of SRC into DST, ids kept, in one transaction on DST (an error leaves it "
        "empty). Either may be an SQLite file or a postgresql:// URL; DST must be new or empty.",
    )
    actions = p.add_subparsers(dest="action", metavar="ACTION")
    actions.required = True
    copy = actions.add_parser("copy", help="copy a memory between SQLite and PostgreSQL (or file to file)")
    copy.add_argument("source", type=memory_location, metavar="SRC", help="memory to copy from")
    copy.add_argument("target", type=memory_location, metavar="DST", help="new or empty memory to copy into")
    copy.add_argument("--quiet", action="store_true", help="no progress bar")
    copy.set_defaults(func=run_copy)


def run_copy(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from review_app.memory import Memory, copy_memory

    with Memory.open(args.source, create=False) as source, Memory.open(args.target) as target:
        bar = tqdm(total=0, desc="copy", unit="row", file=sys.stderr, disable=args.quiet, leave=False)

        def progress(table: str, done: int, total: int) -> None:
            bar.set_description_str(f"copy {table}", refresh=False)
            bar.total, bar.n = total, done
            bar.refresh()

        try:
            copied = copy_memory(source, target, progress=progress)
        finally:
            bar.close()
    shown = ", ".join(f"{n} {table.replace('_', ' ')}" for table, n in copied.items())
    print(f"copied {source.path} to {target.path}: {shown}")
    return 0
