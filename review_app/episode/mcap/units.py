"""How the file stores numbers: times as integer nanoseconds, the base yaw on a grid of ``2*pi / 2**34`` rad.

Times are float epoch seconds in an :class:`~review_app.episode.Episode` and
integer nanoseconds in the file (each time rounded to the nearest ns). Yaw is
stored as a quaternion and read back on the grid; the metadata says whether
the episode kept it wrapped into [-pi, pi] or continuous, with the whole
turns that unwrapping cannot recover (:func:`_yaw_mode`). Messages show a
time in the episode's zone (:func:`_iso`).
"""

from __future__ import annotations

import math
from datetime import UTC, datetime
from typing import Any

import numpy as np

from review_app.clock import zone
from review_app.errors import TimezoneError

from .format import _NS, _YAW_TURN, YAW_STEP_RAD

__all__ = ["ns_to_seconds", "seconds_to_ns"]


def seconds_to_ns(t: np.ndarray | float) -> np.ndarray:
    """Epoch seconds (float64) to integer nanoseconds, rounded to the nearest ns.

    Exact: the fraction ``t - floor(t)`` is exact in float64, so only the
    final rounding to an integer ns happens.
    """
    t = np.asarray(t, dtype=np.float64)
    whole = np.floor(t)
    frac_ns = np.rint((t - whole) * 1e9).astype(np.int64)
    return whole.astype(np.int64) * _NS + frac_ns


def ns_to_seconds(ns: np.ndarray | int) -> np.ndarray:
    """Integer nanoseconds to float64 epoch seconds (the nearest float, ~always)."""
    ns = np.asarray(ns, dtype=np.int64)
    whole = np.floor_divide(ns, _NS)
    return whole.astype(np.float64) + (ns - whole * _NS).astype(np.float64) / 1e9


def _ns(t: float) -> int:
    """:func:`seconds_to_ns` for one number (the same operations, no numpy overhead)."""
    t = float(t)
    if not math.isfinite(t):
        raise ValueError(f"time {t} is not finite")
    whole = math.floor(t)
    return whole * _NS + round((t - whole) * 1e9)


def _sec(ns: int) -> float:
    """:func:`ns_to_seconds` for one number."""
    whole, rest = divmod(int(ns), _NS)
    return float(whole) + rest / 1e9


def _yaw_steps(theta: np.ndarray) -> np.ndarray:
    """Yaw (radians) to integer steps of :data:`YAW_STEP_RAD`."""
    return np.rint(np.asarray(theta, dtype=np.float64) / YAW_STEP_RAD).astype(np.int64)


def _wrap_steps(steps: np.ndarray) -> np.ndarray:
    """Steps wrapped into [-turn/2, turn/2), exactly (integer arithmetic)."""
    half = _YAW_TURN // 2
    return np.mod(steps + half, _YAW_TURN) - half


def _unwrap_steps(wrapped: np.ndarray) -> np.ndarray:
    """Unwrap wrapped yaw steps into a continuous integer sequence."""
    if wrapped.size < 2:
        return wrapped.astype(np.int64)
    jumps = np.diff(wrapped)
    turns = -np.rint(jumps / _YAW_TURN).astype(np.int64)
    return wrapped + _YAW_TURN * np.concatenate([[0], np.cumsum(turns)])


def _yaw_from_quaternion(
    qx: np.ndarray, qy: np.ndarray, qz: np.ndarray, qw: np.ndarray, *, turns: dict[int, int] | None = None
) -> np.ndarray:
    """Continuous yaw (radians) from quaternions, on the file's yaw grid.

    Unwrapped from a first sample in [-pi, pi); ``turns`` (sample index ->
    whole turns added from there on) restores what unwrapping cannot know.
    """
    with np.errstate(over="ignore", invalid="ignore"):
        yaw = np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    if not np.all(np.isfinite(yaw)):
        i = int(np.flatnonzero(~np.isfinite(yaw))[0])
        raise ValueError(
            f"transform {i} has no valid rotation (quaternion {qx[i]}, {qy[i]}, {qz[i]}, {qw[i]})"
        )
    steps = _unwrap_steps(_wrap_steps(_yaw_steps(yaw)))
    if turns:
        extra = np.zeros(steps.shape[0], dtype=np.int64)
        for i, k in turns.items():
            if 0 <= i < extra.shape[0]:
                extra[i] += k
        steps = steps + np.cumsum(extra) * _YAW_TURN
    return steps.astype(np.float64) * YAW_STEP_RAD


def _parse_turns(text: str) -> dict[int, int]:
    out = {}
    for item in filter(None, text.split(",")):
        i, k = item.split(":")
        out[int(i)] = int(k)
    return out


def _yaw_mode(theta: np.ndarray) -> dict[str, str]:
    """How the episode keeps its yaw, so that reading gives the same numbers back.

    ``wrapped``: every sample in [-pi, pi] (read back in [-pi, pi)).
    ``continuous``: unwrapped; ``base_yaw_turns`` lists the samples
    (``index:turns``) where unwrapping from [-pi, pi) would not give the
    episode's own numbers: the first sample's whole turns, jumps over pi.
    """
    steps = _yaw_steps(theta)
    if steps.size == 0 or np.all(np.abs(steps) <= _YAW_TURN // 2):
        return {"base_yaw": "wrapped"}
    unwrapped = _unwrap_steps(_wrap_steps(steps))
    turns = np.diff(np.concatenate([[0], (steps - unwrapped) // _YAW_TURN]))
    where = np.flatnonzero(turns)
    mode = {"base_yaw": "continuous"}
    if where.size:
        mode["base_yaw_turns"] = ",".join(f"{i}:{turns[i]}" for i in where)
    return mode


def _iso(t: float, tz: str = "UTC") -> str:
    """``t`` as ISO text on the clock of ``tz`` (review_app.clock); in UTC when ``tz`` is unknown.

    A file's description still shows its times then: ``info`` and ``ingest`` say that the
    episode's timezone is unknown (memory.validation refuses to store it).
    """
    try:
        clock: Any = zone(tz)
    except TimezoneError:
        clock = UTC
    return datetime.fromtimestamp(t, clock).isoformat(timespec="milliseconds")
