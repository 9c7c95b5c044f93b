"""Information fusion: memory records plus the kitchen's maps give places and facts.

The narration paper, section IV.A: a position in a record is annotated with the
nearest facility (platform) or the nearest static mark or kitchen accessory
(TCP) by Euclidean distance, when under a threshold; a TCP move is annotated
with the mark it heads for by angular distance (equations 1 to 3); the moving
tendency (leftwards, upwards, towards X), the base's rough region of the
kitchen and its facing direction are derived; and distance, duration, speed,
rotation angle and rotation speed are mined from the start and stop poses.

The rotation of a platform move is the shortest turn between its start and
stop headings (the record holds no more): the paper's example
(-1.56999 -> 2.3293 rad) prints 223.4 degrees, the plain difference; that is
136.6 degrees the other way, which is what a base turns and what we tell.

Everything is vectorised over records with numpy; results are plain frozen
dataclasses in SI units (metres, seconds, radians). Words are keys
("leftwards", "north-east") that the templates' language file translates.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from review_app.memory import EndEffectorRecord, GraspRecord, PlatformRecord
from review_app.world import Kitchen

__all__ = [
    "COMPASS",
    "REGIONS",
    "Facing",
    "FusionConfig",
    "GraspFacts",
    "Landmark",
    "ObjectInstance",
    "ObjectMap",
    "PlatformFacts",
    "TcpFacts",
    "angular_distance",
    "base_tendency",
    "compass",
    "fuse_grasps",
    "fuse_platforms",
    "fuse_tcp",
    "heading_target",
    "nearest_facility",
    "nearest_mark",
    "region",
    "tcp_tendency",
    "wrap_angle",
]

#: Compass keys for a heading, counter-clockwise from +x (east); +y is north.
COMPASS = ("east", "north-east", "north", "north-west", "west", "south-west", "south", "south-east")
#: Rough-region keys of the floor's 3 x 3 grid, row by row from the south (small y).
REGIONS = (
    ("south-west", "south", "south-east"),
    ("west", "centre", "east"),
    ("north-west", "north", "north-east"),
)


@dataclass(frozen=True)
class FusionConfig:
    """Thresholds of the fusion, named so a user can tune them."""

    #: A base position is "near" a facility's map point closer than this.
    platform_threshold_m: float = 1.0
    #: A TCP position is "near" a mark or accessory closer than this.
    tcp_threshold_m: float = 0.5
    #: A TCP move "heads for" a mark whose angular distance (eq. 3) is under this.
    heading_max_angle_rad: float = math.radians(30.0)
    #: ... and that lies within this distance of the move's start (in x, y).
    tcp_heading_range_m: float = 1.5
    #: The base "moves towards" a facility within this angle of its direction of travel.
    base_heading_max_angle_rad: float = math.radians(20.0)
    #: The base "faces" a facility whose box centre lies within this angle of its heading ...
    facing_max_angle_rad: float = math.radians(30.0)
    #: ... and within this distance.
    facing_range_m: float = 3.0
    #: Moves shorter than this have no tendency (the TCP stayed put).
    tendency_min_m: float = 0.005
    #: A tendency component counts when at least this share of the largest one.
    tendency_share: float = 0.5


@dataclass(frozen=True)
class Landmark:
    """The nearest landmark to a point: its name, distance and whether under the threshold."""

    name: str
    distance_m: float
    near: bool


@dataclass(frozen=True)
class Facing:
    """Where the base looks: the facility it faces (or "") and the compass key."""

    facility: str
    compass: str


@dataclass(frozen=True)
class PlatformFacts:
    """What the narrator knows about one platform record after fusion."""

    start: tuple[float, float, float]
    stop: tuple[float, float, float]
    duration_s: float
    distance_m: float
    speed_m_s: float
    #: Signed shortest turn stop - start, radians (positive = counter-clockwise = left).
    rotation_rad: float
    rotation_speed_rad_s: float
    start_place: Landmark
    stop_place: Landmark
    start_region: str
    stop_region: str
    #: Direction of travel relative to the start heading: forwards|backwards|leftwards|rightwards|"" (no move).
    tendency: str
    #: Facility the base moved towards (angular distance), or "".
    toward: str
    facing_start: Facing
    facing_stop: Facing


@dataclass(frozen=True)
class TcpFacts:
    """What the narrator knows about one endEffector record after fusion."""

    hand: str
    start_world: tuple[float, float, float]
    stop_world: tuple[float, float, float]
    duration_s: float
    distance_m: float
    speed_m_s: float
    start_place: Landmark
    stop_place: Landmark
    #: Tendency keys in the arm-base frame, largest first ("upwards", "leftwards").
    tendency: tuple[str, ...]
    #: Mark or accessory the move heads for (eq. 1-3), or "".
    toward: str
    #: Object in this hand during the move, or "".
    holding: str


@dataclass(frozen=True)
class GraspFacts:
    """What the narrator knows about one grasp/release record after fusion."""

    object: str
    hand: str
    #: Where it happened (object or TCP position), or None when nothing tells.
    position: tuple[float, float, float] | None
    #: Nearest mark/accessory-free landmark: the facility the object was on, or the nearest one.
    place: Landmark | None
    region: str
    characteristic: str
    kind: str


class _ObjectStateLike(Protocol):
    t: float
    name: str
    position: tuple[float, float, float]
    facility: str
    characteristic: str
    held_by: str


@dataclass(frozen=True)
class ObjectInstance:
    """One object as the dynamic objects map has it at some time."""

    name: str
    position: tuple[float, float, float]
    facility: str
    characteristic: str
    held_by: str
    kind: str


class ObjectMap:
    """The dynamic objects map over time: the first instance plus later states."""

    def __init__(self, kitchen: Kitchen, states: Iterable[_ObjectStateLike] | None = None) -> None:
        self._initial = {
            name: ObjectInstance(name, spec.position, spec.facility, spec.characteristic, "", spec.kind)
            for name, spec in kitchen.objects.items()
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


def wrap_angle(a: np.ndarray | float) -> Any:
    """Wrap angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2 * np.pi)


def compass(theta: np.ndarray | float) -> list[str]:
    """Compass key of each heading (0 = east = +x, counter-clockwise)."""
    idx = np.mod(np.round(np.asarray(theta, dtype=float) / (np.pi / 4)).astype(int), 8)
    return [COMPASS[i] for i in np.atleast_1d(idx)]


def region(kitchen: Kitchen, xy: np.ndarray) -> list[str]:
    """Rough region key (3 x 3 grid over the floor) of each point (N, 2)."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    x0, y0, x1, y1 = kitchen.floor
    col = np.clip(((xy[:, 0] - x0) / max(x1 - x0, 1e-9) * 3).astype(int), 0, 2)
    row = np.clip(((xy[:, 1] - y0) / max(y1 - y0, 1e-9) * 3).astype(int), 0, 2)
    return [REGIONS[r][c] for r, c in zip(row, col, strict=True)]


def _nearest(
    points: np.ndarray, names: Sequence[str], query: np.ndarray, threshold_m: float
) -> list[Landmark]:
    if len(names) == 0:
        return [Landmark("", math.inf, False) for _ in range(len(query))]
    d = np.linalg.norm(query[:, None, :] - points[None, :, :], axis=2)
    idx = np.argmin(d, axis=1)
    best = d[np.arange(len(query)), idx]
    return [Landmark(names[i], float(b), bool(b <= threshold_m)) for i, b in zip(idx, best, strict=True)]


def nearest_facility(kitchen: Kitchen, xy: np.ndarray, *, threshold_m: float = 1.0) -> list[Landmark]:
    """Nearest static-kitchen-map point to each base position (N, 2), by Euclidean distance."""
    names = list(kitchen.facilities)
    points = np.array([kitchen.facilities[n].position for n in names], dtype=float).reshape(-1, 2)
    return _nearest(points, names, np.atleast_2d(np.asarray(xy, dtype=float)), threshold_m)


def _mark_candidates(
    kitchen: Kitchen, objects: Mapping[str, ObjectInstance] | None
) -> tuple[list[str], np.ndarray]:
    names = list(kitchen.marks)
    points = [kitchen.marks[n].position for n in names]
    for name, inst in (objects or {}).items():
        if not inst.held_by:
            names.append(name)
            points.append(inst.position)
    return names, np.array(points, dtype=float).reshape(-1, 3)


def nearest_mark(
    kitchen: Kitchen,
    xyz: np.ndarray,
    *,
    threshold_m: float = 0.5,
    objects: Mapping[str, ObjectInstance] | None = None,
) -> list[Landmark]:
    """Nearest static mark or (not held) kitchen accessory to each TCP position (N, 3)."""
    names, points = _mark_candidates(kitchen, objects)
    return _nearest(points, names, np.atleast_2d(np.asarray(xyz, dtype=float)), threshold_m)


def angular_distance(start_xy: np.ndarray, stop_xy: np.ndarray, target_xy: np.ndarray) -> np.ndarray:
    """Equations 1 to 3: the angle between the move and the start-to-target vector, radians.

    Broadcasts: ``start_xy``/``stop_xy`` (N, 2), ``target_xy`` (M, 2) -> (N, M).
    A zero-length vector gives pi (it heads for nothing).
    """
    r_tcp = np.atleast_2d(stop_xy) - np.atleast_2d(start_xy)  # (1)
    r_obj = np.atleast_2d(target_xy)[None, :, :] - np.atleast_2d(start_xy)[:, None, :]  # (2)
    dot = np.einsum("nk,nmk->nm", r_tcp, r_obj)
    norm = np.linalg.norm(r_tcp, axis=1)[:, None] * np.linalg.norm(r_obj, axis=2)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.where(norm > 1e-12, dot / np.where(norm > 1e-12, norm, 1.0), -1.0)
    return np.arccos(np.clip(cos, -1.0, 1.0))  # (3)


def heading_target(
    start_xy: np.ndarray,
    stop_xy: np.ndarray,
    names: Sequence[str],
    targets_xy: np.ndarray,
    *,
    max_angle_rad: float,
    max_range_m: float = math.inf,
) -> list[str]:
    """For each move, the candidate with the smallest angular distance under ``max_angle_rad``, or ""."""
    start_xy = np.atleast_2d(np.asarray(start_xy, dtype=float))
    stop_xy = np.atleast_2d(np.asarray(stop_xy, dtype=float))
    if len(names) == 0:
        return [""] * len(start_xy)
    ang = angular_distance(start_xy, stop_xy, np.asarray(targets_xy, dtype=float))
    rng = np.linalg.norm(np.asarray(targets_xy)[None, :, :] - start_xy[:, None, :], axis=2)
    ang = np.where(rng <= max_range_m, ang, np.inf)
    idx = np.argmin(ang, axis=1)
    best = ang[np.arange(len(start_xy)), idx]
    return [names[i] if b <= max_angle_rad else "" for i, b in zip(idx, best, strict=True)]


def tcp_tendency(
    start_base: np.ndarray, stop_base: np.ndarray, *, min_m: float = 0.005, share: float = 0.5
) -> list[tuple[str, ...]]:
    """Tendency keys of TCP moves in the arm-base frame (x forwards, y left, z up), largest first."""
    d = np.atleast_2d(np.asarray(stop_base, dtype=float)) - np.atleast_2d(np.asarray(start_base, dtype=float))
    words = (("forwards", "backwards"), ("leftwards", "rightwards"), ("upwards", "downwards"))
    mag = np.abs(d)
    keep = (mag >= share * mag.max(axis=1, keepdims=True)).tolist()
    order = np.argsort(-mag, axis=1, kind="stable").tolist()
    positive = (d > 0).tolist()
    moved = (np.linalg.norm(d, axis=1) >= min_m).tolist()
    return [
        tuple(words[a][0 if pos[a] else 1] for a in o if k[a]) if m else ()
        for o, k, pos, m in zip(order, keep, positive, moved, strict=True)
    ]


def base_tendency(start: np.ndarray, stop: np.ndarray, *, min_m: float = 0.005) -> list[str]:
    """Direction of travel relative to the start heading: forwards|leftwards|backwards|rightwards|""."""
    start = np.atleast_2d(np.asarray(start, dtype=float))
    stop = np.atleast_2d(np.asarray(stop, dtype=float))
    d = stop[:, :2] - start[:, :2]
    rel = wrap_angle(np.arctan2(d[:, 1], d[:, 0]) - start[:, 2])
    idx = np.mod(np.round(rel / (np.pi / 2)).astype(int), 4)
    keys = ("forwards", "leftwards", "backwards", "rightwards")
    moved = np.linalg.norm(d, axis=1) >= min_m
    return [keys[i] if m else "" for i, m in zip(idx, moved, strict=True)]


def _facing(kitchen: Kitchen, poses: np.ndarray, config: FusionConfig) -> list[Facing]:
    names = list(kitchen.facilities)
    keys = compass(poses[:, 2])
    if not names:
        return [Facing("", k) for k in keys]
    centers = np.array([kitchen.facilities[n].center for n in names], dtype=float)
    rel = centers[None, :, :] - poses[:, None, :2]
    ang = np.abs(wrap_angle(np.arctan2(rel[..., 1], rel[..., 0]) - poses[:, None, 2]))
    dist = np.linalg.norm(rel, axis=2)
    ang = np.where(dist <= config.facing_range_m, ang, np.inf)
    idx = np.argmin(ang, axis=1)
    best = ang[np.arange(len(poses)), idx]
    return [
        Facing(names[i] if b <= config.facing_max_angle_rad else "", k)
        for i, b, k in zip(idx, best, keys, strict=True)
    ]


def fuse_platforms(
    kitchen: Kitchen, records: Sequence[PlatformRecord], config: FusionConfig | None = None
) -> list[PlatformFacts]:
    """Fuse platform records with the static kitchen map (vectorised over records)."""
    cfg = config or FusionConfig()
    if not records:
        return []
    start = np.array([r.pose_start for r in records], dtype=float)
    stop = np.array([r.pose_stop for r in records], dtype=float)
    dur = np.array([r.t_stop - r.t_start for r in records], dtype=float)
    dist = np.linalg.norm(stop[:, :2] - start[:, :2], axis=1)
    rot = wrap_angle(stop[:, 2] - start[:, 2])
    safe = np.where(dur > 0, dur, np.inf)
    speed, rot_speed = dist / safe, np.abs(rot) / safe
    sp = nearest_facility(kitchen, start[:, :2], threshold_m=cfg.platform_threshold_m)
    ep = nearest_facility(kitchen, stop[:, :2], threshold_m=cfg.platform_threshold_m)
    sr, er = region(kitchen, start[:, :2]), region(kitchen, stop[:, :2])
    tend = base_tendency(start, stop, min_m=cfg.tendency_min_m)
    names = list(kitchen.facilities)
    points = np.array([kitchen.facilities[n].position for n in names], dtype=float).reshape(-1, 2)
    toward = heading_target(
        start[:, :2], stop[:, :2], names, points, max_angle_rad=cfg.base_heading_max_angle_rad
    )
    fs, fe = _facing(kitchen, start, cfg), _facing(kitchen, stop, cfg)
    return [
        PlatformFacts(
            start=tuple(start[i]),  # type: ignore[arg-type]
            stop=tuple(stop[i]),  # type: ignore[arg-type]
            duration_s=float(dur[i]),
            distance_m=float(dist[i]),
            speed_m_s=float(speed[i]),
            rotation_rad=float(rot[i]),
            rotation_speed_rad_s=float(rot_speed[i]),
            start_place=sp[i],
            stop_place=ep[i],
            start_region=sr[i],
            stop_region=er[i],
            tendency=tend[i],
            toward=toward[i],
            facing_start=fs[i],
            facing_stop=fe[i],
        )
        for i in range(len(records))
    ]


def fuse_tcp(
    kitchen: Kitchen,
    records: Sequence[EndEffectorRecord],
    objects: ObjectMap,
    config: FusionConfig | None = None,
) -> list[TcpFacts]:
    """Fuse endEffector records with the static marks and dynamic objects maps (vectorised).

    Candidates are the static marks plus the kitchen accessories not held at
    the record's start, as the dynamic objects map had them then.
    """
    cfg = config or FusionConfig()
    n = len(records)
    if n == 0:
        return []
    s_w = np.array([r.position_start_world for r in records], dtype=float)
    e_w = np.array([r.position_stop_world for r in records], dtype=float)
    s_b = np.array([r.position_start_base for r in records], dtype=float)
    e_b = np.array([r.position_stop_base for r in records], dtype=float)
    t0 = np.array([r.t_start for r in records], dtype=float)
    dur = np.array([r.t_stop - r.t_start for r in records], dtype=float)
    dist = np.linalg.norm(e_w - s_w, axis=1)
    speed = dist / np.where(dur > 0, dur, np.inf)
    tend = tcp_tendency(s_b, e_b, min_m=cfg.tendency_min_m, share=cfg.tendency_share)
    # candidates per record: marks (fixed) + objects (as the map instance in force at its start)
    mark_names = list(kitchen.marks)
    obj_names = objects.names
    names = mark_names + obj_names
    marks = np.array([kitchen.marks[m].position for m in mark_names], dtype=float).reshape(-1, 3)
    versions, inverse = np.unique(objects.version(t0), return_inverse=True)
    obj_pos = np.zeros((len(versions), len(obj_names), 3))
    obj_free = np.zeros((len(versions), len(obj_names)), dtype=bool)
    held_by: list[dict[str, str]] = []
    for v, version in enumerate(versions.tolist()):
        inst = objects.at(objects.version_time(version))
        for j, name in enumerate(obj_names):
            o = inst.get(name)
            if o is not None:
                obj_pos[v, j] = o.position
                obj_free[v, j] = not o.held_by
        held_by.append({o.held_by: o.name for o in inst.values() if o.held_by})
    cand = np.concatenate([np.broadcast_to(marks, (n, len(mark_names), 3)), obj_pos[inverse]], axis=1)
    valid = np.concatenate([np.ones((n, len(mark_names)), dtype=bool), obj_free[inverse]], axis=1)
    rows = np.arange(n)

    def nearest(p: np.ndarray) -> list[Landmark]:
        d = np.where(valid, np.linalg.norm(cand - p[:, None, :], axis=2), np.inf)
        idx = np.argmin(d, axis=1)
        best = d[rows, idx].tolist()
        return [
            Landmark(names[i], b, b <= cfg.tcp_threshold_m)
            if math.isfinite(b)
            else Landmark("", math.inf, False)
            for i, b in zip(idx.tolist(), best, strict=True)
        ]

    start_place, stop_place = nearest(s_w), nearest(e_w)
    # eq. 1-3 in the x, y plane
    r_tcp = e_w[:, :2] - s_w[:, :2]
    r_obj = cand[:, :, :2] - s_w[:, None, :2]
    dot = np.einsum("nk,nmk->nm", r_tcp, r_obj)
    norm = np.linalg.norm(r_tcp, axis=1)[:, None] * np.linalg.norm(r_obj, axis=2)
    ok = norm > 1e-12
    cos = np.divide(dot, norm, out=np.full_like(dot, -1.0), where=ok)
    ang = np.arccos(np.clip(cos, -1.0, 1.0))
    ang = np.where(valid & ok & (np.linalg.norm(r_obj, axis=2) <= cfg.tcp_heading_range_m), ang, np.inf)
    h_idx = np.argmin(ang, axis=1)
    h_best = ang[rows, h_idx].tolist()
    toward = [
        names[i] if b <= cfg.heading_max_angle_rad else ""
        for i, b in zip(h_idx.tolist(), h_best, strict=True)
    ]
    inv = inverse.tolist()
    sw, ew, dl, du, sp = s_w.tolist(), e_w.tolist(), dist.tolist(), dur.tolist(), speed.tolist()
    return [
        TcpFacts(
            hand=r.hand,
            start_world=tuple(sw[i]),  # type: ignore[arg-type]
            stop_world=tuple(ew[i]),  # type: ignore[arg-type]
            duration_s=du[i],
            distance_m=dl[i],
            speed_m_s=sp[i],
            start_place=start_place[i],
            stop_place=stop_place[i],
            tendency=tend[i],
            toward=toward[i] if tend[i] else "",
            holding=held_by[inv[i]].get(r.hand, ""),
        )
        for i, r in enumerate(records)
    ]


def fuse_grasps(
    kitchen: Kitchen,
    records: Sequence[GraspRecord],
    objects: ObjectMap,
    tcp_records: Sequence[EndEffectorRecord] = (),
    config: FusionConfig | None = None,
    platform_records: Sequence[PlatformRecord] = (),
) -> list[GraspFacts]:
    """Fuse grasp/release records: where it happened, at which facility, the object's characteristic.

    The position is the hand's (the stop of the latest endEffector record of
    that hand, unless the base moved since), else the object's logged state.
    The place is the facility whose box holds that position, else the one the
    base stood at (the paper infers a hand's range from the platform), else
    the object's facility.
    """
    cfg = config or FusionConfig()
    by_hand: dict[str, tuple[list[float], list[tuple[float, float, float]]]] = {}
    for tr in sorted(tcp_records, key=lambda tr: tr.t_stop):
        times, pos = by_hand.setdefault(tr.hand, ([], []))
        times.append(tr.t_stop)
        pos.append(tr.position_stop_world)
    base = sorted(platform_records, key=lambda p: p.t_stop)
    base_stops = [p.t_stop for p in base]
    out = []
    for r in records:
        t = r.t_happen
        state = objects.state_at(r.object, t - 1e-9 if r.kind == "grasp" else t + 1e-9)
        inst = state or objects.at(t).get(r.object)
        position: tuple[float, float, float] | None = None
        times, pos = by_hand.get(r.hand, ([], []))
        i = bisect.bisect_right(times, t + 1e-6) - 1
        j = bisect.bisect_right(base_stops, t + 1e-6) - 1
        if i >= 0 and t - times[i] < 10.0 and not (j >= 0 and base[j].t_stop > times[i] + 1e-6):
            position = pos[i]
        elif state is not None:
            position = state.position
        place: Landmark | None = None
        if position is not None:
            x, y = position[0], position[1]
            boxes = [
                (math.hypot(x - f.center[0], y - f.center[1]), f.name)
                for f in kitchen.facilities.values()
                if f.contains(x, y, margin=0.15)
            ]
            if boxes:
                d, name = min(boxes)
                place = Landmark(name, d, True)
        if place is None and j >= 0:
            place = nearest_facility(
                kitchen, np.array(base[j].pose_stop[:2]), threshold_m=cfg.platform_threshold_m
            )[0]
        if place is None and inst is not None and inst.facility in kitchen.facilities:
            place = Landmark(inst.facility, 0.0, True)
        out.append(
            GraspFacts(
                object=r.object,
                hand=r.hand,
                position=position,
                place=place,
                region=region(kitchen, np.array(position[:2]))[0] if position is not None else "",
                characteristic=inst.characteristic if inst else "",
                kind=inst.kind if inst else "",
            )
        )
    return out
