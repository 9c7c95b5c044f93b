"""A window in which the robot was logged but did nothing: one sentence that says so.

An episode overlapping the queried window without a record in it is told as a
stay: where the base stood (the nearest facility to the stop of the episode's
last platform move before the window, or none when the base never moved or the
kitchen has no map), for how long, and that the arms did not move.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from review_app.clock import day_bounds
from review_app.memory import MemoryReader, PlatformRecord
from review_app.world import Kitchen, nearest_facility

from .content import _Item
from .levels import NarrationQuery

__all__: list[str] = []

#: The base stood "at" a facility nearer than this (as a platform move's places, FusionConfig).
NEAR_M = 1.0
#: Slots the ``idle/stay.j2`` templates may use.
IDLE_SLOTS = frozenset({"semantic", "abstraction", "specificity", "duration_s", "place", "near"})


def _span(query: NarrationQuery, t_start: float, t_stop: float, timezone: str) -> tuple[float, float] | None:
    lo, hi = t_start, t_stop
    if query.day is not None:
        d0, d1 = day_bounds(query.day, timezone)
        lo, hi = max(lo, d0), min(hi, d1)
    if query.t_from is not None:
        lo = max(lo, query.t_from)
    if query.t_to is not None:
        hi = min(hi, query.t_to)
    return (lo, hi) if hi >= lo else None


def idle_items(
    memory: MemoryReader, query: NarrationQuery, kitchen_of: Callable[[str], Kitchen]
) -> list[tuple[Kitchen, _Item]]:
    """One stay item per episode that overlaps the window with no record in it ([] if none does)."""
    out: list[tuple[Kitchen, _Item]] = []
    levels = query.levels
    for info in memory.episodes():
        if query.episode_id and info.episode_id != query.episode_id:
            continue
        span = _span(query, info.t_start, info.t_stop, info.timezone)
        if span is None:
            continue
        kitchen = kitchen_of(info.map)
        before = memory.query(episode_id=info.episode_id, t_to=span[0], types=("platform",))
        moves = [r for r in before if isinstance(r, PlatformRecord) and r.t_stop <= span[0] + 1e-6]
        place, near = "", False
        if moves and kitchen.facilities:
            (landmark,) = nearest_facility(kitchen, np.array([moves[-1].pose_stop[:2]]), threshold_m=NEAR_M)
            place, near = landmark.name, landmark.near
        values = {
            "semantic": levels.semantic,
            "abstraction": levels.abstraction,
            "specificity": levels.specificity,
            "duration_s": span[1] - span[0],
            "place": place,
            "near": near,
        }
        out.append((kitchen, _Item("idle", "idle/stay.j2", values, span[0], span[1], [], slots=IDLE_SLOTS)))
    return out
