"""Where a run starts when it continues an earlier one: one world across a memory's episodes.

Each scenario starts from its map's initial objects, so two episodes simulated one
after the other disagree about where things are. A :class:`WorldStart` carries the
world an earlier episode ended in (each object's place, the doors left open, the
base pose, the time it ended) into the next run (``review-app simulate --continue
MEMORY``; the command reads it from the memory), so "where is the milk now" has one
true answer.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from .scenario import ScenarioError

__all__ = ["CONTINUE_GAP_S", "WorldStart"]

#: How long after the continued episode's end the next one starts by default, seconds.
CONTINUE_GAP_S = 60.0


@dataclass(frozen=True)
class WorldStart:
    """The world a run continues from.

    Attributes:
        kitchen: the kitchen it is in (a continued run must be in the same one).
        objects: each object's facility and centre (map frame, metres) when last seen.
        doors_open: containers whose doors were left open.
        base_pose: where the base stood last: x m, y m, heading rad (None: the scenario's start).
        t_end: when that world was last seen (epoch seconds); the run starts after it.
        source: what it continues, for messages ("memory m.sqlite, episode day-armar3-seed0-...").
    """

    kitchen: str
    objects: Mapping[str, tuple[str, tuple[float, float, float]]] = field(default_factory=dict)
    doors_open: frozenset[str] = frozenset()
    base_pose: tuple[float, float, float] | None = None
    t_end: float | None = None
    source: str = ""

    def start_time(self, wanted: float | None) -> float | None:
        """The run's start: ``wanted``, or :data:`CONTINUE_GAP_S` after :attr:`t_end`.

        Raises:
            ScenarioError: ``wanted`` is not after the continued world's end.
        """
        if self.t_end is None:
            return wanted
        if wanted is None:
            return float(math.ceil(self.t_end + CONTINUE_GAP_S))
        if wanted <= self.t_end:
            raise ScenarioError(
                f"--start-time {wanted:.3f} is not after the end of {self.source or 'the continued episode'} "
                f"({self.t_end:.3f}); a continued episode starts after the world it continues"
            )
        return float(wanted)
