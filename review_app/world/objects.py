"""The dynamic objects map over time: the kitchen's first instance plus the logged object states.

The paper's third map. Its first instance comes from the kitchen's
``dynamic_objects.toml``; an episode's object states (an
:class:`review_app.episode.ObjectState` each) say where each object is later.
At a time ``t`` an object is where its latest state at or before ``t`` puts
it; before its first state it is where the first instance puts it, and an
object the first instance lacks is where its first state puts it.

The segmenter (which object a hand closes on), the fusion (marks and
accessories near a TCP) and the spatial describer (the things at a time) all
read this one map.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol, TypeVar

import numpy as np

from .kitchen import Kitchen

__all__ = [
    "ObjectInstance",
    "ObjectMap",
    "ObjectStateLike",
    "latest_states",
]


class ObjectStateLike(Protocol):
    """What the map reads of a logged object state (``kind`` is read when it has one)."""

    @property
    def t(self) -> float: ...
    @property
    def name(self) -> str: ...
    @property
    def position(self) -> tuple[float, float, float]: ...
    @property
    def facility(self) -> str: ...
    @property
    def characteristic(self) -> str: ...
    @property
    def held_by(self) -> str: ...


_State = TypeVar("_State", bound=ObjectStateLike)


@dataclass(frozen=True)
class ObjectInstance:
    """One object as the dynamic objects map has it at some time."""

    name: str
    #: Object centre in the map frame, metres.
    position: tuple[float, float, float]
    #: Facility it is on or in; "" while held.
    facility: str
    characteristic: str
    #: Hand holding it, "" when not held.
    held_by: str
    #: Class of the object ("cup"); its name when nobody says.
    kind: str


def latest_states(states: Iterable[_State]) -> dict[str, _State]:
    """The latest state of each object name (of states at one time, the one listed last)."""
    latest: dict[str, _State] = {}
    for s in states:
        if s.name not in latest or s.t >= latest[s.name].t:
            latest[s.name] = s
    return latest


class ObjectMap:
    """The dynamic objects map over time: the first instance (the kitchen's) plus later states.

    Args:
        kitchen: the kitchen whose ``dynamic_objects.toml`` is the first
            instance; None when there is none (only the states count).
        states: logged object states, in any order (None: none).
    """

    def __init__(self, kitchen: Kitchen | None, states: Iterable[ObjectStateLike] | None = None) -> None:
        specs = kitchen.objects if kitchen is not None else {}
        self._initial: dict[str, ObjectInstance] = {
            name: ObjectInstance(name, spec.position, spec.facility, spec.characteristic, "", spec.kind)
            for name, spec in specs.items()
        }
        per_name: dict[str, list[tuple[float, ObjectInstance]]] = {}
        for s in states or ():
            init = self._initial.get(s.name)
            kind = str(getattr(s, "kind", "") or (init.kind if init else ""))
            inst = ObjectInstance(
                s.name,
                tuple(float(v) for v in s.position),  # type: ignore[arg-type]
                s.facility,
                s.characteristic or (init.characteristic if init else ""),
                s.held_by,
                kind or s.name,
            )
            per_name.setdefault(s.name, []).append((float(s.t), inst))
        self._times: dict[str, list[float]] = {}
        self._states: dict[str, list[ObjectInstance]] = {}
        for name, items in per_name.items():
            items.sort(key=lambda it: it[0])
            self._times[name] = [t for t, _ in items]
            self._states[name] = [i for _, i in items]
        changes = sorted({t for ts in self._times.values() for t in ts})
        self._changes = np.asarray(changes, dtype=float)

    @property
    def names(self) -> list[str]:
        """Every object the map knows, sorted."""
        return sorted(set(self._initial) | set(self._states))

    def at(self, t: float) -> dict[str, ObjectInstance]:
        """Every object's latest instance at or before ``t`` (the first instance before any state)."""
        out = dict(self._initial)
        for name, times in self._times.items():
            i = bisect.bisect_right(times, t) - 1
            if i >= 0:
                out[name] = self._states[name][i]
            elif name not in out:
                out[name] = self._states[name][0]
        return out

    def initial(self, name: str) -> ObjectInstance | None:
        """The object's first instance in the dynamic objects map, if it has one."""
        return self._initial.get(name)

    def state_at(self, name: str, t: float) -> ObjectInstance | None:
        """The latest logged state of ``name`` at or before ``t`` (None before any state)."""
        times = self._times.get(name)
        if not times:
            return None
        i = bisect.bisect_right(times, t) - 1
        return self._states[name][i] if i >= 0 else None

    def version(self, t: np.ndarray) -> np.ndarray:
        """Index of the map instance in force at each time (changes only at object state times)."""
        return np.searchsorted(self._changes, t, side="right")

    def version_time(self, version: int) -> float:
        """A time at which instance ``version`` is in force."""
        return -math.inf if version == 0 else float(self._changes[version - 1])

    def nearest(
        self, point: Iterable[float], t: float, *, hand: str = "", max_distance_m: float = math.inf
    ) -> str:
        """The object nearest ``point`` (x, y, z) at ``t`` within ``max_distance_m``, or "".

        Objects in a hand other than ``hand`` are out of reach; one in ``hand``
        itself counts (a hand tightening its grip closes on what it holds).
        """
        p = np.asarray(tuple(point), dtype=float)
        best, best_d = "", max_distance_m
        for name, inst in self.at(t).items():
            if inst.held_by and inst.held_by != hand:
                continue
            d = float(np.linalg.norm(np.asarray(inst.position) - p))
            if d <= best_d:
                best, best_d = name, d
        return best
