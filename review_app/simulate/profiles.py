"""Motion profiles, sampled at :data:`SAMPLE_RATE_HZ`: trapezoidal base moves, minimum-jerk joint moves.

A run is recorded as joint keyframes (:class:`_Key`) and base primitives
(:class:`_BaseMove`, a turn in place or a straight drive);
:func:`_sample_joints` and :func:`_sample_base` turn them into the episode's
joint and base tracks, one row per tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from review_app.robot import Robot

__all__ = ["SAMPLE_RATE_HZ"]

SAMPLE_RATE_HZ = 100
_DT = 1.0 / SAMPLE_RATE_HZ


def _trapezoid(distance: float, speed: float, accel: float) -> tuple[float, float]:
    """Duration and peak speed of a rest-to-rest trapezoidal profile."""
    if distance <= 0:
        return 0.0, 0.0
    if distance <= speed * speed / accel:  # triangular
        peak = math.sqrt(distance * accel)
        return 2.0 * peak / accel, peak
    return distance / speed + speed / accel, speed


def _trapezoid_s(t: np.ndarray, distance: float, peak: float, accel: float) -> np.ndarray:
    """Distance covered at times ``t`` (0..duration) of a trapezoidal profile."""
    if distance <= 0:
        return np.zeros_like(t)
    t_acc = peak / accel
    d_acc = 0.5 * peak * t_acc
    t_cruise = (distance - 2 * d_acc) / peak if peak > 0 else 0.0
    t_total = 2 * t_acc + t_cruise
    t = np.clip(t, 0.0, t_total)
    s = np.where(
        t < t_acc,
        0.5 * accel * t * t,
        np.where(
            t < t_acc + t_cruise,
            d_acc + peak * (t - t_acc),
            distance - 0.5 * accel * (t_total - t) ** 2,
        ),
    )
    return np.asarray(s)


def _wrap(angle: float | np.ndarray) -> Any:
    """``angle`` (radians) wrapped into [-pi, pi)."""
    return (np.asarray(angle) + math.pi) % (2 * math.pi) - math.pi


@dataclass
class _BaseMove:
    """One base primitive: a turn in place or a straight drive, from tick ``t0``."""

    t0: int
    n: int
    kind: str  # "turn" or "drive"
    start: tuple[float, float, float]
    end: tuple[float, float, float]
    distance: float  # metres or radians (absolute)
    peak: float
    accel: float

    def sample(self, ticks: np.ndarray) -> np.ndarray:
        duration = _trapezoid(self.distance, self.peak if self.peak > 0 else 1.0, self.accel)[0]
        scale = duration / (self.n * _DT) if self.n else 0.0
        s = _trapezoid_s((ticks - self.t0) * _DT * scale, self.distance, self.peak, self.accel)
        frac = s / self.distance if self.distance > 0 else np.ones_like(s)
        out = np.empty((ticks.size, 3))
        sx, sy, st = self.start
        ex, ey, et = self.end
        out[:, 0] = sx + frac * (ex - sx)
        out[:, 1] = sy + frac * (ey - sy)
        out[:, 2] = st + frac * (et - st)
        return out


@dataclass
class _Key:
    """A joint keyframe: all joints at ``q`` on ``tick``; ``through`` keeps moving (no stop there)."""

    tick: int
    q: np.ndarray
    through: bool = False


def _sample_joints(keys: list[_Key], n: int, robot: Robot, names: tuple[str, ...]) -> np.ndarray:
    """Joint positions at ticks ``0..n-1``: quintic (minimum-jerk) moves between keyframes, within limits."""
    if keys[-1].tick < n - 1:
        keys = keys + [_Key(n - 1, keys[-1].q.copy())]
    out = np.empty((n, len(names)))
    ticks = np.array([k.tick for k in keys])
    qs = np.array([k.q for k in keys])
    vel = np.zeros_like(qs)
    for i, k in enumerate(keys):
        if k.through and 0 < i < len(keys) - 1:
            vel[i] = (qs[i + 1] - qs[i - 1]) / ((ticks[i + 1] - ticks[i - 1]) * _DT)
    for i in range(len(keys) - 1):
        a, b = ticks[i], ticks[i + 1]
        if b <= a:
            continue
        if not vel[i].any() and not vel[i + 1].any() and np.array_equal(qs[i], qs[i + 1]):
            out[a:b] = qs[i]
            continue
        span = (b - a) * _DT
        tau = (np.arange(a, b) - a) / (b - a)
        t3, t4, t5 = tau**3, tau**4, tau**5
        h01 = 10 * t3 - 15 * t4 + 6 * t5
        h10 = tau - 6 * t3 + 8 * t4 - 3 * t5
        h11 = -4 * t3 + 7 * t4 - 3 * t5
        out[a:b] = (
            qs[i]
            + np.outer(h01, qs[i + 1] - qs[i])
            + np.outer(h10 * span, vel[i])
            + np.outer(h11 * span, vel[i + 1])
        )
    out[ticks[-1] :] = qs[-1]
    # Pass-through keyframes may overshoot a hair: keep every joint inside its limits.
    for j, name in enumerate(names):
        lo, hi = robot.joint_limits(name)
        if math.isfinite(lo) or math.isfinite(hi):
            np.clip(out[:, j], lo, hi, out=out[:, j])
    return out


def _sample_base(moves: list[_BaseMove], start_pose: tuple[float, ...], n: int) -> np.ndarray:
    """Base poses ``(x, y, theta)`` at ticks ``0..n-1``: at rest between moves, theta wrapped."""
    out = np.empty((n, 3))
    pose = np.array(start_pose, dtype=float)
    cursor = 0
    for m in moves:
        out[cursor : m.t0] = pose
        end = min(m.t0 + m.n, n)
        ticks = np.arange(m.t0, end)
        out[m.t0 : end] = m.sample(ticks)
        pose = np.array(m.end, dtype=float)
        cursor = end
    out[cursor:] = pose
    out[:, 2] = _wrap(out[:, 2])
    return out
