"""AI2-THOR's world in the map frame: coordinates, object ids, and the facilities and objects met along the plan.

AI2-THOR is y-up; the map frame is x = THOR x, y = THOR z, z = THOR y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from review_app.errors import EpisodeFileError
from review_app.world import nearest_facility

from .config import AlfredConfig

__all__: list[str] = []


def _thor_to_map(x: float, y: float, z: float) -> tuple[float, float, float]:
    return (float(x), float(z), float(y))


def _object_id_position(object_id: str) -> tuple[str, tuple[float, float, float]]:
    """Type and map position from an AI2-THOR object id ``Type|x|y|z[|...]``."""
    parts = object_id.split("|")
    if len(parts) < 4:
        raise EpisodeFileError(f"object id {object_id!r} is not of the form Type|x|y|z")
    try:
        x, y, z = (float(v) for v in parts[1:4])
    except ValueError:
        raise EpisodeFileError(f"object id {object_id!r} is not of the form Type|x|y|z") from None
    thor_type = parts[0]
    if len(parts) > 4:  # a slice: "Apple|...|AppleSliced_0"
        thor_type = parts[4].split("_")[0]
    return thor_type, _thor_to_map(x, y, z)


def _coordinate_position(entry: list[Any]) -> tuple[str, tuple[float, float, float]]:
    """Type and map position from ALFRED's ``coordinate*ObjectId`` [Type, [x,x,z,z,y,y] * 4]."""
    thor_type, c = entry[0], entry[1]
    return str(thor_type), _thor_to_map(c[0] / 4.0, c[4] / 4.0, c[2] / 4.0)


@dataclass
class _Facility:
    name: str
    thor_type: str
    position: tuple[float, float, float]
    stand: tuple[float, float, float] | None = None
    points: list[tuple[float, float, float]] = field(default_factory=list)


@dataclass
class _Thing:
    name: str
    kind: str
    position: tuple[float, float, float]
    #: Where it is now (changes when it is put down).
    facility: str
    #: Where it was at the start: the dynamic objects map's first instance.
    start_facility: str = ""
    #: Its AI2-THOR type ("LettuceSliced"): its display name.
    thor_type: str = ""


class _World:
    """Facilities and objects met along the plan, named by type with a counter."""

    def __init__(self, config: AlfredConfig) -> None:
        self.config = config
        self.facilities: list[_Facility] = []
        self.objects: dict[str, _Thing] = {}  # by object id
        self._names: set[str] = set()

    def _unique(self, base: str) -> str:
        name, k = base, 2
        while name in self._names:
            name, k = f"{base}{k}", k + 1
        self._names.add(name)
        return name

    def facility(self, thor_type: str, position: tuple[float, float, float]) -> _Facility:
        for f in self.facilities:
            if f.thor_type == thor_type and math.dist(f.position, position) < 0.15:
                return f
        f = _Facility(self._unique(self.config.type_info(thor_type)["name"]), thor_type, position)
        self.facilities.append(f)
        return f

    def thing(self, object_id: str, facility: str) -> _Thing:
        if object_id not in self.objects:
            thor_type, pos = _object_id_position(object_id)
            kind = thor_type.lower()
            self.objects[object_id] = _Thing(self._unique(kind), kind, pos, facility, facility, thor_type)
        return self.objects[object_id]

    def nearest_facility(self, position: tuple[float, float, float]) -> _Facility | None:
        """The facility met so far nearest to ``position`` on the floor (None before any)."""
        if not self.facilities:
            return None
        points = {f.name: f.position[:2] for f in self.facilities}
        name = nearest_facility(points, position[:2], threshold_m=math.inf)[0].name
        return next(f for f in self.facilities if f.name == name)
