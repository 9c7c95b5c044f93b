"""The environment model: one entity per facility and per object at the time asked.

The paper's first step: each :class:`Entity` has an id, a name, a floor
footprint polygon, a functional front and heights; the :class:`Environment`
holds them with the arrays relations are computed from (padded polygons,
centroids, supports, salience). Also where a listener stands unless told.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from review_app.episode import ObjectState
from review_app.errors import DataFileError, UnknownNameError
from review_app.world import Kitchen, ObjectInstance, latest_states, words_of

from .templates import SpatialTemplates, load_spatial_templates

__all__ = [
    "Entity",
    "Environment",
    "default_listener_pose",
    "environment_model",
]

#: Default footprint of an object whose size nobody gives, metres.
DEFAULT_OBJECT_SIZE = (0.08, 0.08, 0.10)


@dataclass(frozen=True)
class Entity:
    """One thing in the environment model (the paper's e = {id, name, rho, theta})."""

    id: int
    #: Unique name (facility or object name in the maps).
    name: str
    #: Category: a facility's kind ("table") or an object's kind ("cup").
    kind: str
    #: What a listener matches to find it: "the cup", "the sink". Two entities
    #: with the same noun can only be told apart by where they are.
    noun: str
    #: Phrase when it is the thing being located: "the green cup".
    label: str
    #: (K, 2) floor polygon, counter-clockwise, metres (read-only).
    footprint: np.ndarray
    #: Functional front, radians in the map frame; None when it has none.
    front: float | None
    z_bottom: float
    z_top: float
    fixed: bool
    container: bool = False
    #: Facility it stands on or in ("" when none is known).
    support: str = ""
    #: Hand holding it, "" when not held.
    held_by: str = ""

    @property
    def centroid(self) -> tuple[float, float]:
        c = self.footprint.mean(axis=0)
        return float(c[0]), float(c[1])

    @property
    def area_m2(self) -> float:
        x, y = self.footprint[:, 0], self.footprint[:, 1]
        return float(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@dataclass(frozen=True)
class Environment:
    """The environment model: entities plus the arrays relations are computed from."""

    entities: tuple[Entity, ...]
    index: Mapping[str, int]
    #: (N, K, 2) footprints padded to one vertex count.
    polygons: np.ndarray
    #: (N, 2) centroids.
    centroids: np.ndarray
    #: (N,) functional front, NaN where none.
    fronts: np.ndarray
    z_bottom: np.ndarray
    z_top: np.ndarray
    fixed: np.ndarray
    container: np.ndarray
    #: (N,) index of the support entity, -1 where none.
    support: np.ndarray
    #: (N,) salience in (0, 1]: large fixed things are better references.
    salience: np.ndarray
    #: (N,) whether its noun is shared with another entity.
    noun_shared: np.ndarray
    #: (N,) footprint areas, square metres.
    areas: np.ndarray
    #: Floor rectangle of the kitchen (x_min, y_min, x_max, y_max).
    floor: tuple[float, float, float, float]
    #: Where the listener stands unless told: see :func:`default_listener_pose`.
    listener_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: Rows of the world state already computed, by viewpoint, then by entity index.
    _world_states: dict[tuple[str, float, float, float], dict[int, tuple[np.ndarray, np.ndarray]]] = field(
        default_factory=dict, compare=False, repr=False
    )

    def entity(self, name: str) -> Entity:
        if name not in self.index:
            raise UnknownNameError("object", name, [e.name for e in self.entities])
        return self.entities[self.index[name]]

    def same_noun(self, i: int) -> list[int]:
        """Indices of the other entities a listener could take for entity ``i``."""
        noun = self.entities[i].noun
        return [j for j, e in enumerate(self.entities) if j != i and e.noun == noun]


def _rectangle(cx: float, cy: float, dx: float, dy: float) -> np.ndarray:
    hx, hy = dx / 2, dy / 2
    return np.array([[cx - hx, cy - hy], [cx + hx, cy - hy], [cx + hx, cy + hy], [cx - hx, cy + hy]])


#: The objects at one time: by name (states or the dynamic objects map's instances), or a list of
#: states of which each name's latest counts.
ObjectsAtT = Mapping[str, ObjectState | ObjectInstance] | Iterable[ObjectState]


def _by_name(objects: ObjectsAtT) -> dict[str, ObjectState | ObjectInstance]:
    if isinstance(objects, Mapping):
        return dict(objects)
    return dict(latest_states(objects))


def environment_model(
    kitchen: Kitchen,
    object_states: ObjectsAtT,
    *,
    templates: SpatialTemplates | None = None,
) -> Environment:
    """Build the environment model: the kitchen's facilities, then the objects.

    Args:
        kitchen: facilities (boxes, fronts) and object shapes.
        object_states: the objects at one time, by name or as a list (the
            latest state of each name is used).
        templates: where nouns come from (default: English).
    """
    tpl = templates or load_spatial_templates()
    entities: list[Entity] = []
    for f in kitchen.facilities.values():
        poly = np.asarray(f.footprint(), dtype=float)
        poly.setflags(write=False)
        # the kitchen's own name (its names.toml), else the templates', else its id's words
        noun = kitchen.names.shown(f.name, "en") or tpl.names.get(f.name) or f"the {words_of(f.name)}"
        entities.append(
            Entity(
                id=len(entities),
                name=f.name,
                kind=f.kind,
                noun=noun,
                label=noun,
                footprint=poly,
                front=f.front,
                z_bottom=0.0,
                z_top=f.height,
                fixed=True,
                container=f.container,
            )
        )
    facility_names = set(kitchen.facilities)
    size_by_kind = {o.kind: o.size for o in kitchen.objects.values()}
    for s in _by_name(object_states).values():
        if s.name in facility_names:
            raise DataFileError(
                f"object state {s.name!r} has the name of a facility of kitchen {kitchen.name!r}"
            )
        spec = kitchen.objects.get(s.name)
        kind = s.kind or (spec.kind if spec else s.name)
        size = spec.size if spec else size_by_kind.get(kind, DEFAULT_OBJECT_SIZE)
        x, y, z = (float(v) for v in s.position)
        poly = _rectangle(x, y, size[0], size[1])
        poly.setflags(write=False)
        noun = tpl.kinds.get(kind, f"the {kind}")
        characteristic = s.characteristic or (spec.characteristic if spec else "")
        own = kitchen.names.shown(s.name, "en")
        if own is not None:
            label = own
        elif s.name in tpl.names:
            label = tpl.names[s.name]
        elif characteristic and len(characteristic.split()) <= 2:
            label = f"the {characteristic} {kind}"
        else:
            label = noun
        entities.append(
            Entity(
                id=len(entities),
                name=s.name,
                kind=kind,
                noun=noun,
                label=label,
                footprint=poly,
                front=None,
                z_bottom=z - size[2] / 2,
                z_top=z + size[2] / 2,
                fixed=False,
                support=s.facility if s.facility in facility_names else "",
                held_by=s.held_by,
            )
        )
    return _environment(tuple(entities), kitchen.floor, default_listener_pose(kitchen))


_LISTENER_POSES: dict[tuple[Any, ...], tuple[float, float, float]] = {}
#: The default listener keeps this far from every facility, metres.
LISTENER_CLEARANCE_M = 0.5


def default_listener_pose(kitchen: Kitchen) -> tuple[float, float, float]:
    """Where a listener stands unless told: the free floor point nearest the floor's centre.

    Free means at least :data:`LISTENER_CLEARANCE_M` from every facility's box
    (the centre of a kitchen may be an island). The heading faces the middle
    of the facilities.
    """
    boxes = tuple((f.center, f.size, f.yaw) for f in kitchen.facilities.values())
    key = (kitchen.floor, boxes)
    if key not in _LISTENER_POSES:
        x0, y0, x1, y1 = kitchen.floor
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        gx, gy = np.meshgrid(np.arange(x0 + 0.3, x1 - 0.29, 0.1), np.arange(y0 + 0.3, y1 - 0.29, 0.1))
        px, py = gx.ravel(), gy.ravel()
        if kitchen.facilities:
            polys = np.array([f.footprint() for f in kitchen.facilities.values()], dtype=float)
            dist, _, _ = _point_polygon(px[None, :], py[None, :], polys)
            clearance = dist[0].min(axis=0)
            free = clearance >= LISTENER_CLEARANCE_M
            if not free.any():
                free = clearance >= clearance.max()
            centre = polys.reshape(-1, 2).mean(axis=0)
        else:
            free = np.ones(px.shape, dtype=bool)
            centre = np.array([cx, cy + 1.0])
        d2 = np.where(free, (px - cx) ** 2 + (py - cy) ** 2, np.inf)
        i = int(np.argmin(d2)) if len(px) else 0
        x, y = (float(px[i]), float(py[i])) if len(px) else (cx, cy)
        _LISTENER_POSES[key] = (x, y, math.atan2(centre[1] - y, centre[0] - x))
    return _LISTENER_POSES[key]


def _environment(
    entities: tuple[Entity, ...],
    floor: tuple[float, float, float, float],
    listener_pose: tuple[float, float, float],
) -> Environment:
    index = {e.name: i for i, e in enumerate(entities)}
    k = max(len(e.footprint) for e in entities) if entities else 4
    polygons = np.zeros((len(entities), k, 2))
    for i, e in enumerate(entities):
        n = len(e.footprint)
        polygons[i, :n] = e.footprint
        polygons[i, n:] = e.footprint[-1]
    if entities:
        counts = np.array([len(e.footprint) for e in entities])
        stacked = np.concatenate([e.footprint for e in entities])
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        centroids = np.add.reduceat(stacked, starts, axis=0) / counts[:, None]
    else:
        centroids = np.zeros((0, 2))
    x, y = polygons[..., 0], polygons[..., 1]
    areas = 0.5 * np.abs((x * np.roll(y, -1, axis=1)).sum(1) - (y * np.roll(x, -1, axis=1)).sum(1))
    fixed = np.array([e.fixed for e in entities], dtype=bool)
    nouns = [e.noun for e in entities]
    arrays = {
        "polygons": polygons,
        "centroids": centroids,
        "fronts": np.array([np.nan if e.front is None else e.front for e in entities], dtype=float),
        "z_bottom": np.array([e.z_bottom for e in entities], dtype=float),
        "z_top": np.array([e.z_top for e in entities], dtype=float),
        "fixed": fixed,
        "container": np.array([e.container for e in entities], dtype=bool),
        "support": np.array([index.get(e.support, -1) if e.support else -1 for e in entities], dtype=int),
        "salience": 0.4 + 0.35 * fixed + 0.25 * np.minimum(1.0, areas / 0.6),
        "noun_shared": np.array([nouns.count(n) > 1 for n in nouns], dtype=bool),
        "areas": areas,
    }
    for a in arrays.values():
        a.setflags(write=False)
    return Environment(entities=entities, index=index, floor=floor, listener_pose=listener_pose, **arrays)


def _point_polygon(
    px: np.ndarray, py: np.ndarray, polygons: np.ndarray, *, closest: bool = False
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    """Distance, closest point and inside flag of points (M, P) to convex polygons (N, K, 2).

    Returns (M, N, P) distances (0 inside), (M, N, P, 2) closest points when
    asked for, and (M, N, P) inside flags.
    """
    ax, ay = polygons[None, :, None, :, 0], polygons[None, :, None, :, 1]  # (1, N, 1, K)
    ex = np.roll(polygons[..., 0], -1, axis=1)[None, :, None, :] - ax
    ey = np.roll(polygons[..., 1], -1, axis=1)[None, :, None, :] - ay
    dx = px[:, None, :, None] - ax  # (M, N, P, K)
    dy = py[:, None, :, None] - ay
    u = np.clip((dx * ex + dy * ey) / np.maximum(ex * ex + ey * ey, 1e-12), 0.0, 1.0)
    qx = dx - u * ex
    qy = dy - u * ey
    d2 = qx * qx + qy * qy
    inside = ((ex * dy - ey * dx) >= -1e-9).all(-1)
    dist = np.where(inside, 0.0, np.sqrt(d2.min(-1)))
    if not closest:
        return dist, None, inside
    k = d2.argmin(-1)[..., None]
    cx = px[:, None, :] - np.take_along_axis(qx, k, -1)[..., 0]
    cy = py[:, None, :] - np.take_along_axis(qy, k, -1)[..., 0]
    return dist, np.stack([cx, cy], axis=-1), inside
