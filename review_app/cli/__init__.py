"""The ``review-app`` command line: one module per subcommand in ``commands/``."""

from __future__ import annotations

from .program import COMMANDS as COMMANDS
from .program import build_parser as build_parser
from .program import main as main

__all__ = [
    "COMMANDS",
    "build_parser",
    "main",
]
