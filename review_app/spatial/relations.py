"""Spatial relations between entities: memberships of every direction, gaps, frames.

The paper's world state: how each entity lies relative to each other one (on,
in, left of, right of, in front of, behind, next to, near, between, the sides
of a support), each a membership in [0, 1], plus the gap between footprints.
Left and right come from a viewpoint (the listener's or the robot's); in front
of and behind use the reference's functional front when it has one.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from review_app.errors import QueryError

from .environment import Environment, _point_polygon
from .templates import _D, PAIR_DIRECTIONS, PART_MIN_EXTENT_M, PARTS, PROJECTIVE, Viewpoint

__all__ = [
    "Relation",
    "relations",
]

#: Height tolerance for "on" (object bottom vs support top), metres.
ON_TOLERANCE_M = 0.06
#: Projective relations fade from this gap (metres) ...
PROJECTIVE_FULL_M = 0.6
#: ... to nothing at this one.
PROJECTIVE_ZERO_M = 2.0
NEXT_TO_FULL_M, NEXT_TO_ZERO_M = 0.10, 0.40
#: "Next to" means adjacent: a movable object in between scales it by this.
NEXT_TO_BLOCKED = 0.6
NEAR_FULL_M, NEAR_ZERO_M = 0.5, 1.2


@dataclass(frozen=True)
class Relation:
    """How entity ``target`` lies relative to entity ``reference``."""

    target: str
    reference: str
    #: Membership in [0, 1] of each pairwise direction (keys: PAIR_DIRECTIONS).
    directions: Mapping[str, float]
    #: Frame of each projective direction and side: "listener"/"robot" or "intrinsic".
    frames: Mapping[str, str]
    #: Smallest floor distance between the two footprints (0 when they overlap), metres.
    distance_m: float
    #: Distance between the footprints' centroids, metres.
    center_distance_m: float

    def best(self) -> tuple[str, float]:
        """The direction with the largest membership."""
        d = max(self.directions, key=lambda k: self.directions[k])
        return d, self.directions[d]


@dataclass(frozen=True)
class _View:
    name: str
    xy: tuple[float, float]
    theta: float


def _ramp(x: np.ndarray, full: float, zero: float) -> np.ndarray:
    return np.clip((zero - x) / (zero - full), 0.0, 1.0)


def _frame_axes(env: Environment, view: _View) -> tuple[np.ndarray, np.ndarray]:
    """Per reference: heading of the line of sight, and the angle of 'front' (N,)."""
    d = env.centroids - np.asarray(view.xy)
    los = np.arctan2(d[:, 1], d[:, 0])
    los = np.where(np.hypot(d[:, 0], d[:, 1]) < 0.3, view.theta, los)
    viewer_front = los + np.pi
    front = np.where(np.isnan(env.fronts), viewer_front, env.fronts)
    return los, front


def _memberships(env: Environment, rows: Sequence[int], view: _View) -> tuple[np.ndarray, np.ndarray]:
    """Membership (M, N, D) of each row entity in each direction of each entity, and gaps (M, N)."""
    cache = env._world_states.setdefault((view.name, view.xy[0], view.xy[1], view.theta), {})
    missing = sorted({int(r) for r in rows} - set(cache))
    if missing:
        mem, gap = _world_state_rows(env, missing, view)
        for i, r in enumerate(missing):
            cache[r] = (mem[i], gap[i])
    if not len(rows):
        n = len(env.entities)
        return np.zeros((0, n, len(PAIR_DIRECTIONS))), np.zeros((0, n))
    return np.stack([cache[int(r)][0] for r in rows]), np.stack([cache[int(r)][1] for r in rows])


def _world_state_rows(env: Environment, rows: Sequence[int], view: _View) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the paper's world state: membership (M, N, D) of entities ``rows`` in every direction of each entity."""
    rows_a = np.asarray(rows, dtype=int)
    polys = env.polygons
    k = polys.shape[1]
    # Vertices and centroid of each polygon, as points (the centroid last).
    pts = np.concatenate([polys, env.centroids[:, None, :]], axis=1)  # (N, K+1, 2)
    # Gaps between footprints: vertex-to-polygon both ways.
    d_ab, closest_all, in_ab = _point_polygon(pts[rows_a, :, 0], pts[rows_a, :, 1], polys, closest=True)
    d_ba, _, in_ba = _point_polygon(pts[:, :, 0], pts[:, :, 1], polys[rows_a])  # (N, M, K+1)
    gap = np.minimum(d_ab[..., :k].min(-1), d_ba[..., :k].min(-1).T)
    c = env.centroids[rows_a]
    assert closest_all is not None
    closest = closest_all[:, :, k]
    c_in = in_ab[:, :, k]
    # Does b's centroid lie inside a (b stands on a)?
    b_in_a = in_ba[:, :, k].T
    overlap = c_in | b_in_a | in_ab[..., :k].any(-1)
    gap = np.where(overlap, 0.0, gap)

    n = len(env.entities)
    same = rows_a[:, None] == np.arange(n)[None, :]
    listed = env.support[rows_a][:, None] == np.arange(n)[None, :]
    level = np.abs(env.z_bottom[rows_a][:, None] - env.z_top[None, :]) < ON_TOLERANCE_M
    under_top = (env.z_bottom[rows_a][:, None] < env.z_top[None, :]) & (
        env.z_top[rows_a][:, None] > env.z_bottom[None, :]
    )
    container = env.container[None, :]
    on = ~container & (listed | (c_in & level))
    in_ = container & (listed | (c_in & under_top))
    supported = on | in_
    # The reverse: a carries b.
    carries = (env.support[None, :] == rows_a[:, None]) | (
        b_in_a & (np.abs(env.z_top[rows_a][:, None] - env.z_bottom[None, :]) < ON_TOLERANCE_M)
    )
    detached = ~(same | overlap | supported | carries)

    v1 = c[:, None, :] - env.centroids[None, :, :]
    v2 = c[:, None, :] - closest
    n1 = np.linalg.norm(v1, axis=-1, keepdims=True)
    n2 = np.linalg.norm(v2, axis=-1, keepdims=True)
    v = v1 / np.maximum(n1, 1e-9) + v2 / np.maximum(n2, 1e-9)
    angle = np.arctan2(v[..., 1], v[..., 0])  # (M, N)
    los, front = _frame_axes(env, view)
    axes = {
        "left": los + np.pi / 2,
        "right": los - np.pi / 2,
        "front": front,
        "behind": front + np.pi,
    }
    reach = _ramp(gap, PROJECTIVE_FULL_M, PROJECTIVE_ZERO_M) * detached
    out = np.zeros((len(rows_a), n, len(PAIR_DIRECTIONS)))
    out[..., _D["on"]] = on & ~same
    out[..., _D["in"]] = in_ & ~same
    for name, axis in axes.items():
        cos = np.cos(angle - axis[None, :])
        out[..., _D[name]] = np.maximum(cos, 0.0) ** 2 * reach
    close = _ramp(gap, NEXT_TO_FULL_M, NEXT_TO_ZERO_M) * detached
    blocked = np.where(_blocked(env, rows_a, close > 0), NEXT_TO_BLOCKED, 1.0)
    out[..., _D["next_to"]] = close * blocked
    out[..., _D["near"]] = _ramp(gap, NEAR_FULL_M, NEAR_ZERO_M) * detached
    # Sides of the support: the offset from its centre along an axis, over its half extent.
    offset = c[:, None, :] - env.centroids[None, :, :]  # (M, N, 2)
    for name, axis in zip(PARTS, (axes["left"], axes["right"], axes["front"], axes["behind"]), strict=True):
        ux, uy = np.cos(axis), np.sin(axis)  # (N,)
        proj = env.polygons[..., 0] * ux[:, None] + env.polygons[..., 1] * uy[:, None]  # (N, K)
        half = (proj.max(axis=1) - proj.min(axis=1)) / 2
        t = (offset[..., 0] * ux[None, :] + offset[..., 1] * uy[None, :]) / np.maximum(half[None, :], 1e-9)
        big = (2 * half >= PART_MIN_EXTENT_M)[None, :]
        out[..., _D[name]] = np.clip(t / 0.6, 0.0, 1.0) * supported * big * ~same
    return out, gap


def _blocked(env: Environment, rows_a: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """(M, N): whether a movable object stands between row entity a and entity b.

    "Next to" means adjacent: nothing in between. Only the pairs flagged in
    ``pairs`` (M, N) are looked at.
    """
    out = np.zeros(pairs.shape, dtype=bool)
    movers = np.nonzero(~env.fixed)[0]
    ia, ib = np.nonzero(pairs)
    if len(movers) == 0 or len(ia) == 0:
        return out
    a_idx = rows_a[ia]
    cx, cy = env.centroids[:, 0], env.centroids[:, 1]
    ax, ay = cx[a_idx][:, None], cy[a_idx][:, None]  # (P, 1)
    sx, sy = cx[ib][:, None] - ax, cy[ib][:, None] - ay
    wx, wy = cx[movers][None, :] - ax, cy[movers][None, :] - ay  # (P, O)
    length2 = np.maximum(sx * sx + sy * sy, 1e-12)
    u = (wx * sx + wy * sy) / length2
    h = np.abs(sx * wy - sy * wx) / np.sqrt(length2)
    radius = np.sqrt(env.areas[movers]) / 2
    inner = (u > 0.05) & (u < 0.95) & (h < radius[None, :] + 0.02)
    inner &= (movers[None, :] != a_idx[:, None]) & (movers[None, :] != ib[:, None])
    out[ia, ib] = inner.any(-1)
    return out


def _between(
    env: Environment, rows: Sequence[int], pairs: np.ndarray, *, lenient: bool = False
) -> np.ndarray:
    """Membership (M, P) of each row entity in 'between' for reference pairs (P, 2).

    ``lenient`` widens the region: a distractor is only ruled out when it is
    clearly not between.
    """
    if len(pairs) == 0:
        return np.zeros((len(rows), 0))
    c = env.centroids[np.asarray(rows, dtype=int)][:, None, :]
    p1 = env.centroids[pairs[:, 0]][None]
    p2 = env.centroids[pairs[:, 1]][None]
    seg = p2 - p1
    length = np.linalg.norm(seg, axis=-1)
    u = ((c - p1) * seg).sum(-1) / np.maximum(length**2, 1e-12)
    h = np.abs(seg[..., 0] * (c[..., 1] - p1[..., 1]) - seg[..., 1] * (c[..., 0] - p1[..., 0])) / np.maximum(
        length, 1e-9
    )
    if lenient:
        along = np.clip(np.minimum(u, 1 - u) / 0.03, 0.0, 1.0)
        across = np.clip(1.0 - h / (0.5 * length + 0.2), 0.0, 1.0)
    else:
        along = np.clip(np.minimum(u, 1 - u) / 0.15, 0.0, 1.0)
        across = np.clip(1.0 - h / (0.25 * length + 0.1), 0.0, 1.0)
    span = (length > 0.3) & (length < 3.0)
    return along * across * span


def _view(env: Environment, viewpoint: str, robot_pose: Any, listener_pose: Any) -> _View:
    if viewpoint not in ("listener", "robot"):
        raise QueryError(f"viewpoint must be 'listener' or 'robot', got {viewpoint!r}")
    if viewpoint == "robot":
        if robot_pose is None:
            raise QueryError(
                "the robot's viewpoint needs the robot's base pose (x, y, theta); none was given"
            )
        x, y, th = (float(v) for v in robot_pose)
        return _View("robot", (x, y), th)
    if listener_pose is None:
        x, y, th = env.listener_pose
        return _View("listener", (x, y), th)
    values = [float(v) for v in listener_pose]
    if len(values) not in (2, 3):
        raise QueryError(f"listener_pose must be (x, y) or (x, y, theta), got {listener_pose!r}")
    return _View("listener", (values[0], values[1]), values[2] if len(values) == 3 else math.pi / 2)


def _frame_of(env: Environment, ref: int, direction: str, view: _View) -> str:
    if direction in ("front", "behind", "front_side", "back_side") and not np.isnan(env.fronts[ref]):
        return "intrinsic"
    if direction in PROJECTIVE or direction in PARTS:
        return view.name
    return ""


def relations(
    env: Environment,
    *,
    viewpoint: Viewpoint = "listener",
    robot_pose: tuple[float, float, float] | None = None,
    listener_pose: tuple[float, ...] | None = None,
) -> list[Relation]:
    """The world state: the relation of every ordered pair of entities."""
    view = _view(env, viewpoint, robot_pose, listener_pose)
    n = len(env.entities)
    if n == 0:
        return []
    mem, gap = _memberships(env, range(n), view)
    centre = np.linalg.norm(env.centroids[:, None] - env.centroids[None], axis=-1)
    out = []
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            out.append(
                Relation(
                    target=env.entities[a].name,
                    reference=env.entities[b].name,
                    directions={d: float(mem[a, b, i]) for i, d in enumerate(PAIR_DIRECTIONS)},
                    frames={d: _frame_of(env, b, d, view) for d in (*PROJECTIVE, *PARTS)},
                    distance_m=float(gap[a, b]),
                    center_distance_m=float(centre[a, b]),
                )
            )
    return out
