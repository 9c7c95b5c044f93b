"""``platform`` records: one per straight base move.

With the navigation's targets (``episode.base_targets``), one record each time
the straight-line target changes, ending where the base last comes to rest
before the next target. Logs without targets (a real robot's) are split where
the base stops and into straight runs of its pose path (Douglas-Peucker).
"""

from __future__ import annotations

import math

import numpy as np

from review_app.episode import BaseTarget, Episode

from .motion import SegmentParams, find_motion, median_dt, merge_runs, sample_stride, window_steps
from .records import PlatformRecord

__all__: list[str] = []


def _base_motion(
    episode: Episode, params: SegmentParams, merge_gap_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sample intervals [a, b] where the base translates or turns (either counts)."""
    t, base = episode.t, episode.base_poses
    width = window_steps(median_dt(t), params.velocity_window_s)
    m = params.noise_margin
    la, lb = find_motion(
        t,
        base,
        [0, 1],
        start=params.base_speed_start_m_s,
        rest=params.base_speed_rest_m_s,
        width=width,
        noise_margin=m,
        merge_gap_s=0.0,
    )
    theta = np.unwrap(base[:, 2])[:, None] if t.shape[0] else np.zeros((0, 1))
    aa, ab = find_motion(
        t,
        theta,
        [0],
        start=params.base_turn_start_rad_s,
        rest=params.base_turn_rest_rad_s,
        width=width,
        noise_margin=m,
        merge_gap_s=0.0,
    )
    return merge_runs(t, np.concatenate((la, aa)), np.concatenate((lb, ab)), merge_gap_s)


def _platform_record(episode: Episode, i0: int, i1: int, params: SegmentParams) -> PlatformRecord:
    """The platform record of the base move from sample ``i0`` to sample ``i1``.

    Besides the poses: the path the base drove, the time it spent driving, the direction of
    the drive relative to its own heading while it drove (a move that turns on the spot first
    then drives forwards says forwards), and the net turn, signed.
    """
    t, base = episode.t, episode.base_poses
    path_m = moving_s = 0.0
    direction: float | None = None
    if i1 > i0:
        dt = np.diff(t[i0 : i1 + 1])
        step = np.hypot(*np.diff(base[i0 : i1 + 1, :2], axis=0).T)
        driving = step > params.base_driving_m_s * np.where(dt > 0, dt, np.inf)
        path_m = float(np.sum(step))
        moving_s = float(np.sum(dt[driving]))
        moved = np.flatnonzero(driving)
        if moved.size:
            d = base[i0 + moved[-1] + 1, :2] - base[i0 + moved[0], :2]
            heading = float(base[i0 + int(moved[moved.size // 2]), 2])
            direction = math.remainder(math.atan2(float(d[1]), float(d[0])) - heading, 2 * math.pi)
    turn = float(np.sum(np.remainder(np.diff(base[i0 : i1 + 1, 2]) + math.pi, 2 * math.pi) - math.pi))
    return PlatformRecord(
        pose_start=_pose(episode, i0),
        pose_stop=_pose(episode, i1),
        t_start=float(t[i0]),
        t_stop=float(t[i1]),
        episode_id=episode.meta.episode_id,
        path_m=path_m,
        moving_s=moving_s,
        drive_direction_rad=direction,
        turn_rad=turn,
    )


def _pose(episode: Episode, k: int) -> tuple[float, float, float]:
    x, y, th = episode.base_poses[k]
    return (float(x), float(y), float(th))


def platform_from_targets(episode: Episode, params: SegmentParams) -> list[PlatformRecord]:
    t = episode.t
    n = t.shape[0]
    targets = sorted(episode.base_targets, key=lambda bt: bt.t)
    kept: list[BaseTarget] = []
    for bt in targets:
        if kept:
            prev = kept[-1]
            if (
                abs(bt.x - prev.x) < 1e-4
                and abs(bt.y - prev.y) < 1e-4
                and abs(math.remainder(bt.theta - prev.theta, 2 * math.pi)) < 1e-4
            ):
                continue
        kept.append(bt)
    if not kept or n == 0:
        return []
    a, b = _base_motion(episode, params, merge_gap_s=0.0)
    change = np.array([bt.t for bt in kept])
    start_idx = np.clip(np.searchsorted(t, change, side="left"), 0, n - 1)
    next_idx = np.append(start_idx[1:], n - 1)
    out = []
    for s, e in zip(start_idx.tolist(), next_idx.tolist(), strict=True):
        # the move toward this target ends where the base last comes to rest before the next target
        ends = b[: np.searchsorted(a, e, side="left")]
        ends = ends[ends > s]
        stop = int(min(ends.max(), e)) if ends.size else s
        out.append(_platform_record(episode, s, stop, params))
    return out


def _douglas_peucker(points: np.ndarray, tolerance: float) -> list[int]:
    """Indices of the vertices that keep a polyline within ``tolerance`` of its points."""
    n = points.shape[0]
    if n <= 2:
        return list(range(n))
    keep = np.zeros(n, dtype=bool)
    keep[0] = keep[-1] = True
    stack = [(0, n - 1)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        p, q = points[i], points[j]
        seg = points[i + 1 : j] - p
        d = q - p
        length2 = float(d @ d)
        if length2 > 0:
            u = np.clip(seg @ d / length2, 0.0, 1.0)
            dist = np.linalg.norm(seg - u[:, None] * d, axis=1)
        else:
            dist = np.linalg.norm(seg, axis=1)
        k = int(np.argmax(dist))
        if dist[k] > tolerance:
            m = i + 1 + k
            keep[m] = True
            stack.append((i, m))
            stack.append((m, j))
    return [int(k) for k in np.flatnonzero(keep)]


def platform_from_poses(episode: Episode, params: SegmentParams) -> list[PlatformRecord]:
    t, base = episode.t, episode.base_poses
    a, b = _base_motion(episode, params, merge_gap_s=params.base_stop_min_s)
    stride = sample_stride(median_dt(t), params.base_sample_rate_hz)
    theta = np.unwrap(base[:, 2]) if base.shape[0] else base[:, 2]
    out = []
    for s, e in zip(a.tolist(), b.tolist(), strict=True):
        idx = np.unique(np.append(np.arange(s, e, stride), e))
        pts = np.column_stack((base[idx, 0], base[idx, 1], params.base_turn_radius_m * theta[idx]))
        travel = float(np.max(np.hypot(pts[:, 0] - pts[0, 0], pts[:, 1] - pts[0, 1])))
        turn = float(np.max(np.abs(theta[idx] - theta[s])))
        if travel < params.base_min_travel_m and turn < params.base_min_turn_rad:
            continue
        vertices = idx[_douglas_peucker(pts, params.base_straight_tolerance_m)]
        for v0, v1 in zip(vertices[:-1].tolist(), vertices[1:].tolist(), strict=True):
            out.append(_platform_record(episode, v0, v1, params))
    return out
