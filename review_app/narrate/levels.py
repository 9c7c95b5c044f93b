"""The narration's contract: the levels (E, A, S), a user's query, the segments it yields.

The verbalization space of the narration paper (section IV.B): semantic level
E picks what is told (1 the task, 2 the executed plan, 3 the primitive
actions), abstraction A how places are told (1 world coordinates, 2 nearest
landmarks, 3 moving tendency and rough region) and specificity S how much.
A :class:`NarrationQuery` is Algorithm 1's input; each :class:`Segment` is a
narrated sentence with its time span, the ids of the records it came from and
what the app highlights.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from datetime import date

from review_app.errors import QueryError

__all__ = [
    "LEVEL_RANGE",
    "PRIMITIVE_TYPES",
    "Highlight",
    "Levels",
    "NarrationQuery",
    "Segment",
]

LEVEL_RANGE = (1, 3)
PRIMITIVE_TYPES = ("platform", "endEffector", "grasp", "release")
#: Consecutive primitives further apart than this are not aggregated or merged.
MERGE_GAP_S = 2.0


@dataclass(frozen=True)
class Levels:
    """A point of the verbalization space: semantic E, abstraction A, specificity S (1..3)."""

    semantic: int
    abstraction: int
    specificity: int

    def __post_init__(self) -> None:
        lo, hi = LEVEL_RANGE
        for name in ("semantic", "abstraction", "specificity"):
            value = getattr(self, name)
            whole = isinstance(value, numbers.Integral) or (isinstance(value, float) and value.is_integer())
            if isinstance(value, bool) or not whole or not lo <= value <= hi:
                raise QueryError(f"{name} level must be an integer from {lo} to {hi}, got {value!r}")
            object.__setattr__(self, name, int(value))  # a slider's 2.0 or a numpy int is 2


@dataclass(frozen=True)
class NarrationQuery:
    """A user query (Algorithm 1): levels, time of interest and objects of interest."""

    levels: Levels
    episode_id: str | None = None
    day: date | None = None
    t_from: float | None = None
    t_to: float | None = None
    objects: tuple[str, ...] = ()


@dataclass(frozen=True)
class Highlight:
    """What the app lights up for a segment (times in the episode clock)."""

    base_span: tuple[float, float] | None
    hand: str | None
    tcp_span: tuple[float, float] | None
    objects: tuple[str, ...]


@dataclass(frozen=True)
class Segment:
    """One narrated sentence (or a few) with its provenance."""

    text: str
    t_start: float
    t_stop: float
    record_ids: tuple[int, ...]
    highlight: Highlight
