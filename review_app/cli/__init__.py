"""The ``review-app`` command line: one module per subcommand in ``commands/``."""

from __future__ import annotations

from .program import COMMAND_MODULES, build_parser, main

__all__ = [
    "COMMAND_MODULES",
    "build_parser",
    "main",
]
