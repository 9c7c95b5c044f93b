"""Places in the kitchen: the nearest facility or mark, rough regions, headings and tendencies.

The geometry every stage shares (the narration paper, section IV.A): a base
position is annotated with the nearest facility, a TCP position with the
nearest static mark or kitchen accessory, by Euclidean distance, and "near"
when under a threshold; a move heads for the candidate with the smallest
angular distance (equations 1 to 3); the floor splits into a 3 x 3 grid of
rough regions; headings have compass keys; moves have tendencies
("leftwards", "upwards"). Results are keys that a language file translates.

Everything is vectorised over points with numpy, in metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .kitchen import Kitchen
from .objects import ObjectInstance

__all__ = [
    "COMPASS",
    "REGIONS",
    "Facing",
    "Landmark",
    "angular_distance",
    "base_tendency",
    "compass",
    "facing",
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


def nearest_facility(
    kitchen: Kitchen | Mapping[str, Sequence[float]], xy: Any, *, threshold_m: float = 1.0
) -> list[Landmark]:
    """The facility nearest each floor point (N, 2), "near" within ``threshold_m``.

    The distance is Euclidean, to the facility's point in the static kitchen
    map (where the robot stands to use it), for every stage: the segmenter's
    ``range``, the narration's places, the importers' and the simulator's
    "where the robot is".

    Args:
        kitchen: the kitchen, or facility name -> its (x, y) point (an
            importer's facilities before their kitchen exists).
        xy: one point (x, y) or N of them, metres.
        threshold_m: a point is near its facility within this distance.

    Ties go to the facility listed first. Without facilities every point gets
    ``Landmark("", inf, False)``.
    """
    if isinstance(kitchen, Kitchen):
        names = list(kitchen.facilities)
        points: list[Sequence[float]] = [kitchen.facilities[n].position for n in names]
    else:
        names = list(kitchen)
        points = [tuple(kitchen[n])[:2] for n in names]
    array = np.array(points, dtype=float).reshape(-1, 2)
    return _nearest(array, names, np.atleast_2d(np.asarray(xy, dtype=float)), threshold_m)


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


def facing(kitchen: Kitchen, poses: np.ndarray, *, max_angle_rad: float, range_m: float) -> list[Facing]:
    """Where each base pose (N, 3: x, y, heading) looks, and its compass key.

    The facility looked at is the one whose box centre lies within
    ``max_angle_rad`` of the heading and ``range_m`` of the base ("" if none).
    """
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    names = list(kitchen.facilities)
    keys = compass(poses[:, 2])
    if not names:
        return [Facing("", k) for k in keys]
    centers = np.array([kitchen.facilities[n].center for n in names], dtype=float)
    rel = centers[None, :, :] - poses[:, None, :2]
    ang = np.abs(wrap_angle(np.arctan2(rel[..., 1], rel[..., 0]) - poses[:, None, 2]))
    dist = np.linalg.norm(rel, axis=2)
    ang = np.where(dist <= range_m, ang, np.inf)
    idx = np.argmin(ang, axis=1)
    best = ang[np.arange(len(poses)), idx]
    return [
        Facing(names[i] if b <= max_angle_rad else "", k) for i, b, k in zip(idx, best, keys, strict=True)
    ]
