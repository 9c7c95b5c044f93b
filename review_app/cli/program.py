"""The ``review-app`` command line: one subcommand per module in ``commands/``.

Each module in :mod:`review_app.cli.commands` has ``register(subparsers)`` that adds
its subcommand and sets ``func`` (taking the parsed args, returning an exit code).
Errors the user can fix (:class:`ReviewAppError`) print one clear line, no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from review_app.errors import ReviewAppError

__all__ = ["COMMAND_MODULES", "build_parser", "main"]

#: Subcommand modules, in the order ``--help`` lists them.
COMMAND_MODULES = (
    "demo",
    "serve",
    "scenarios",
    "simulate",
    "import_cmd",
    "info",
    "ingest",
    "episodes",
    "records",
    "narrate",
    "ask",
    "where",
    "say",
    "bench",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="review-app",
        description="Review what a robot did: simulate or import episodes, build its episodic "
        "memory, narrate it at any level of detail, replay it in 3D in the browser, ask it why.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMAND_MODULES:
        module = importlib.import_module(f"review_app.cli.commands.{name}")
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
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
