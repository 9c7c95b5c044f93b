"""The ``review-app`` command line: one subcommand per module in ``commands/``.

Each module in :mod:`review_app.cli.commands` has ``register(subparsers)`` that adds
its subcommand and sets ``func`` (taking the parsed args, returning an exit code).
Only the module of the subcommand being run is imported: ``review-app --help`` lists
:data:`COMMANDS` without importing any, so it answers at once.
Errors the user can fix (:class:`ReviewAppError`) print one clear line, no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from review_app.errors import ReviewAppError

__all__ = ["COMMANDS", "build_parser", "main"]

#: Subcommands in the order ``--help`` lists them: name -> (module in ``commands/``, the line ``--help`` shows).
COMMANDS: dict[str, tuple[str, str]] = {
    "demo": (
        "demo",
        "open the review app on the bundled demo episode (pick-and-place in the paper's kitchen)",
    ),
    "serve": ("serve", "replay an episode in the browser with narration, highlights and export"),
    "scenarios": ("scenarios", "list the bundled task scenarios for `review-app simulate`"),
    "simulate": ("simulate", "run a task scenario with the kinematic simulator and write the episode (MCAP)"),
    "import": (
        "import_cmd",
        "import a ROS 1 bag, ROS 2 bag, MCAP file or ALFRED traj_data.json as an episode file",
    ),
    "info": ("info", "show an episode file: robot, map, times, joints, channels, plan steps, warnings"),
    "ingest": ("ingest", "segment episode files into memory records and store them in an episodic memory"),
    "episodes": ("episodes", "list the episodes stored in an episodic memory, or remove one"),
    "bookmarks": (
        "bookmarks",
        "list, add, edit or remove reviewers' bookmarks: named time spans of an episode, kept in the memory",
    ),
    "records": ("records", "print the memory records of a day, a time window, an episode, objects or types"),
    "narrate": ("narrate", "narrate the robot's experience from the episodic memory at levels E, A, S"),
    "ask": ("ask", "ask the robot a question about its memory and print the answer with its provenance"),
    "where": ("where", "say where an object is (or was at a time), as reference-direction-target phrases"),
    "say": ("say", "speak text aloud with the robot's voice (Piper), or write it to a WAV file"),
    "export": ("export", "write an episode and its narration for Foxglove (.mcap) or Rerun (.rrd)"),
    "clip": ("clip", "render an MP4 of the 3D replay of a time range with the narration as subtitles"),
    "memory": ("memory", "copy a whole memory between an SQLite file and PostgreSQL (memory copy SRC DST)"),
    "bench": ("bench", "run the speed benchmarks and write their figures as JSON"),
}


def _chosen(argv: Sequence[str]) -> str | None:
    """The subcommand ``argv`` runs (its first word, the top level having no options but --help)."""
    for arg in argv:
        if arg in ("-h", "--help"):
            return None
        if not arg.startswith("-"):
            return arg if arg in COMMANDS else None
    return None


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser for ``argv`` (default: ``sys.argv[1:]``): the subcommand it names in full, the rest as names."""
    chosen = _chosen(sys.argv[1:] if argv is None else argv)
    parser = argparse.ArgumentParser(
        prog="review-app",
        description="Review what a robot did: simulate or import episodes, build its episodic "
        "memory, narrate it at any level of detail, replay it in 3D in the browser, ask it why.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name, (module_name, summary) in COMMANDS.items():
        if name == chosen:
            module = importlib.import_module(f"review_app.cli.commands.{module_name}")
            module.register(sub)
        else:
            sub.add_parser(name, help=summary)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser(argv)
    args = parser.parse_args(None if argv is None else list(argv))
    try:
        return int(args.func(args) or 0)
    except ReviewAppError as exc:
        print(f"review-app {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"review-app {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`, which stopped reading
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
