"""Information fusion: memory records plus the kitchen's maps give places and facts.

The narration paper, section IV.A: a position in a record is annotated with the
nearest facility (platform) or the nearest static mark or kitchen accessory
(TCP) by Euclidean distance, when under a threshold; a TCP move is annotated
with the mark it heads for by angular distance (equations 1 to 3); the moving
tendency (leftwards, upwards, towards X), the base's rough region of the
kitchen and its facing direction are derived; and distance, duration, speed,
rotation angle and rotation speed are mined from the records.

A record of memory schema 4 keeps the path a move travelled, and a platform
record its driving time, the direction of its drive relative to the base's own
heading while driving, and its net signed turn: a move that turns on the spot
and then drives forwards is told forwards, its speed over the time it drove.
For older records the distance is the straight one between start and stop and
the rotation the shortest turn between the headings: the paper's example
(-1.56999 -> 2.3293 rad) prints 223.4 degrees, the plain difference; that is
136.6 degrees the other way, which is what a base turns and what we tell.

Everything is vectorised over records with numpy; results are plain frozen
dataclasses in SI units (metres, seconds, radians). Words are keys
("leftwards", "north-east") that the templates' language file translates.
The geometry (nearest facility or mark, regions, headings, tendencies) and the
dynamic objects map are :mod:`review_app.world`'s; this module applies them to records.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from review_app.memory import EndEffectorRecord, GraspRecord, PlatformRecord
from review_app.world import (
    Facing,
    Kitchen,
    Landmark,
    ObjectMap,
    base_tendency,
    facing,
    heading_target,
    nearest_facility,
    region,
    tcp_tendency,
    wrap_angle,
)

__all__ = [
    "FusionConfig",
    "GraspFacts",
    "PlatformFacts",
    "TcpFacts",
    "fuse_grasps",
    "fuse_platforms",
    "fuse_tcp",
]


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
class PlatformFacts:
    """What the narrator knows about one platform record after fusion."""

    start: tuple[float, float, float]
    stop: tuple[float, float, float]
    duration_s: float
    #: Path driven (the straight distance for records that lack it).
    distance_m: float
    #: Time spent driving, without the time turning on the spot.
    moving_s: float
    #: Over the time spent driving.
    speed_m_s: float
    #: Signed net turn stop - start, radians (positive = counter-clockwise = left).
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
    straight = np.linalg.norm(stop[:, :2] - start[:, :2], axis=1)
    shortest = wrap_angle(stop[:, 2] - start[:, 2])
    # records of schema 4 keep the path, driving time, drive direction and net turn; older ones
    # fall back to the straight distance, the whole duration, the start heading and the shortest turn
    dist = np.array([straight[i] if r.path_m is None else r.path_m for i, r in enumerate(records)])
    moving = np.array([dur[i] if r.moving_s is None else r.moving_s for i, r in enumerate(records)])
    rot = np.array([shortest[i] if r.turn_rad is None else r.turn_rad for i, r in enumerate(records)])
    safe = np.where(dur > 0, dur, np.inf)
    speed, rot_speed = dist / np.where(moving > 0, moving, np.inf), np.abs(rot) / safe
    sp = nearest_facility(kitchen, start[:, :2], threshold_m=cfg.platform_threshold_m)
    ep = nearest_facility(kitchen, stop[:, :2], threshold_m=cfg.platform_threshold_m)
    sr, er = region(kitchen, start[:, :2]), region(kitchen, stop[:, :2])
    tend = base_tendency(start, stop, min_m=cfg.tendency_min_m)
    keys = ("forwards", "leftwards", "backwards", "rightwards")
    for i, r in enumerate(records):
        if r.drive_direction_rad is not None and tend[i]:
            tend[i] = keys[int(round(r.drive_direction_rad / (math.pi / 2))) % 4]
    names = list(kitchen.facilities)
    points = np.array([kitchen.facilities[n].position for n in names], dtype=float).reshape(-1, 2)
    toward = heading_target(
        start[:, :2], stop[:, :2], names, points, max_angle_rad=cfg.base_heading_max_angle_rad
    )
    look = {"max_angle_rad": cfg.facing_max_angle_rad, "range_m": cfg.facing_range_m}
    fs, fe = facing(kitchen, start, **look), facing(kitchen, stop, **look)
    return [
        PlatformFacts(
            start=tuple(start[i]),
            stop=tuple(stop[i]),
            duration_s=float(dur[i]),
            distance_m=float(dist[i]),
            moving_s=float(moving[i]),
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

    Candidates are the static marks plus the kitchen accessories not held, as
    the dynamic objects map had them at the record's start (for its start and
    heading) and at its stop (for its stop).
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
    straight = np.linalg.norm(e_w - s_w, axis=1)
    # the path travelled where the record keeps it (schema 4), else the straight distance
    dist = np.array(
        [straight[i] if r.path_m is None else r.path_m for i, r in enumerate(records)], dtype=float
    )
    speed = dist / np.where(dur > 0, dur, np.inf)
    tend = tcp_tendency(s_b, e_b, min_m=cfg.tendency_min_m, share=cfg.tendency_share)
    # candidates per record: marks (fixed) + objects (as the map instance in force at its start)
    mark_names = list(kitchen.marks)
    obj_names = objects.names
    names = mark_names + obj_names
    marks = np.array([kitchen.marks[m].position for m in mark_names], dtype=float).reshape(-1, 3)
    t1 = np.array([r.t_stop for r in records], dtype=float)
    # the objects map as it was at each record's start and at its stop (one state per version)
    both = np.concatenate((objects.version(t0), objects.version(t1)))
    versions, inverse = np.unique(both, return_inverse=True)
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
    inverse, inverse_stop = inverse[:n], inverse[n:]
    mark_pos = np.broadcast_to(marks, (n, len(mark_names), 3))
    mark_ok = np.ones((n, len(mark_names)), dtype=bool)
    cand = np.concatenate([mark_pos, obj_pos[inverse]], axis=1)
    valid = np.concatenate([mark_ok, obj_free[inverse]], axis=1)
    cand_stop = np.concatenate([mark_pos, obj_pos[inverse_stop]], axis=1)
    valid_stop = np.concatenate([mark_ok, obj_free[inverse_stop]], axis=1)
    if not names:  # no map and no objects: one candidate nothing is near
        names, cand, valid = [""], np.zeros((n, 1, 3)), np.zeros((n, 1), dtype=bool)
        cand_stop, valid_stop = cand, valid
    rows = np.arange(n)

    def nearest(p: np.ndarray, cand: np.ndarray = cand, valid: np.ndarray = valid) -> list[Landmark]:
        d = np.where(valid, np.linalg.norm(cand - p[:, None, :], axis=2), np.inf)
        idx = np.argmin(d, axis=1)
        best = d[rows, idx].tolist()
        return [
            Landmark(names[i], b, b <= cfg.tcp_threshold_m)
            if math.isfinite(b)
            else Landmark("", math.inf, False)
            for i, b in zip(idx.tolist(), best, strict=True)
        ]

    # a move's stop is told by the objects as they were then: one just released is there again,
    # one just grasped is in the hand, not a place the hand went to
    start_place, stop_place = nearest(s_w), nearest(e_w, cand_stop, valid_stop)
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
            start_world=tuple(sw[i]),
            stop_world=tuple(ew[i]),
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

    The position is the TCP's when it happened (recorded since memory schema 4),
    else the hand's (the stop of the latest endEffector record of that hand,
    unless the base moved since), else the object's logged state.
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
        if r.position_world is not None:  # where the TCP was when it happened (schema 4)
            position = r.position_world
        elif i >= 0 and t - times[i] < 10.0 and not (j >= 0 and base[j].t_stop > times[i] + 1e-6):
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
