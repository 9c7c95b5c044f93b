"""One root exception for everything the user can get wrong.

Each subclass names the problem (file, field, valid choices) in its message, so
the CLI prints it as-is and exits non-zero instead of showing a traceback.
"""

from __future__ import annotations

__all__ = [
    "ReviewAppError",
    "DataFileError",
    "TimezoneError",
    "EpisodeFileError",
    "RobotModelError",
    "UnknownNameError",
    "MemoryStoreError",
    "MemoryDamagedError",
    "QueryError",
    "TemplateError",
    "TemplateSandboxError",
]


class ReviewAppError(Exception):
    """Root of all errors raised for bad input; the CLI shows the message only."""


class DataFileError(ReviewAppError):
    """A data file (map, scene, scenario, template table) is missing or malformed."""


class TimezoneError(DataFileError):
    """A timezone name (of an episode, a log, a memory, a question) that is not an IANA zone."""


class EpisodeFileError(ReviewAppError):
    """A file cannot be read as an episode (not MCAP, missing channels, NaN, ...)."""


class RobotModelError(ReviewAppError):
    """A URDF cannot be loaded, or a joint, frame or hand it lacks was asked for."""


class UnknownNameError(ReviewAppError):
    """A name (object, scenario, facility, frame, ...) that is not known.

    The message lists the known names so the user can pick one.
    """

    def __init__(self, kind: str, name: str, known: list[str] | tuple[str, ...]) -> None:
        self.kind = kind
        self.name = name
        self.known = tuple(sorted(known))
        shown = ", ".join(self.known) if self.known else "(none)"
        super().__init__(f"unknown {kind} {name!r}; known {_plural(kind)}: {shown}")


def _plural(noun: str) -> str:
    """English plural of a kind name: facility -> facilities, hand -> hands."""
    if noun.endswith("y") and noun[-2:-1] not in ("a", "e", "i", "o", "u"):
        return noun[:-1] + "ies"
    if noun.endswith(("s", "x", "ch", "sh")):
        return noun + "es"
    return noun + "s"


class MemoryStoreError(ReviewAppError):
    """The episodic memory file is unusable, or an ingest was refused."""


class MemoryDamagedError(MemoryStoreError):
    """The memory file is damaged (corrupt pages, truncated, empty, overwritten header).

    The message names the file, what is wrong and what can be done.
    """


class QueryError(ReviewAppError):
    """A query (time range, record type, level) is malformed."""


class TemplateError(ReviewAppError):
    """A narration template is missing, has an unknown slot, or a slot is unfilled."""


class TemplateSandboxError(TemplateError):
    """A template did what the sandbox refuses.

    A path outside its templates folder, a binary file, output, loops, macro
    nesting or render time past the limits.
    """
