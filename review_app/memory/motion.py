"""Finding motion in a sample stream: the segmentation's thresholds and the run finder.

Motion is found with numpy, coarse to fine: displacements over
``velocity_window_s`` windows every half window find the moving stretches
(sensor noise averages out, and the rest level rises above the noise it
estimates), then one-step rates near their ends find the exact first and last
moving sample. The platform, hand and gripper state machines all use it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["SegmentParams"]


@dataclass(frozen=True)
class SegmentParams:
    """Thresholds of the segmentation state machines (SI units)."""

    #: Span over which joint, gripper and base speeds are averaged.
    velocity_window_s: float = 0.1
    #: Rest thresholds rise to this many times the estimated sensor-noise level
    #: (0 for noise-free logs; the estimate assumes each part is still 10% of the time).
    noise_margin: float = 1.5
    # --- TCP motion, found in joint space
    #: Arm joint velocity (norm over the hand's chain, torso included) above this, smoothed: the TCP moves.
    arm_speed_start_rad_s: float = 0.05
    #: A motion extends to where the arm's joint velocity is below this.
    arm_speed_rest_rad_s: float = 0.002
    #: Pauses shorter than this do not end a TCP motion.
    arm_merge_gap_s: float = 0.05
    #: Motions whose TCP point stays within this distance of its start (noise, or a wrist
    #: turning in place as in pouring) make no endEffector record: records are TCP positions.
    tcp_min_travel_m: float = 0.01
    #: A new endEffector segment after the TCP travelled about this far.
    tcp_segment_distance_m: float = 0.10
    #: ... or after its direction turned by more than this.
    tcp_turn_angle_rad: float = math.radians(45.0)
    #: Rate of TCP positions (forward kinematics) inside a motion.
    tcp_sample_rate_hz: float = 20.0
    #: ``range`` is the facility nearest the platform, if nearer than this; else "".
    range_max_distance_m: float = 2.0
    # --- grasp / release, from the gripper opening (0 closed .. 1 open)
    #: A closing (opening) change larger than this is a grasp (release).
    gripper_change_threshold: float = 0.05
    #: The fingers move while the smoothed opening changes faster than this, per second.
    gripper_rate_threshold_per_s: float = 0.05
    #: Pauses of the fingers shorter than this do not end a closing or opening.
    gripper_merge_gap_s: float = 0.1
    #: A closing that ends below this opening met no object (an empty grasp): no record.
    gripper_empty_below: float = 0.03
    #: The grasped object is the nearest one to the TCP, if nearer than this.
    object_max_distance_m: float = 0.20
    # --- platform
    #: Base faster than this (smoothed): the platform moves.
    base_speed_start_m_s: float = 0.02
    #: A move extends to where the base is slower than this.
    base_speed_rest_m_s: float = 0.002
    #: Turning faster than this: the platform moves.
    base_turn_start_rad_s: float = 0.05
    #: A move extends to where the base turns slower than this.
    base_turn_rest_rad_s: float = 0.005
    #: Without targets: a stop must last this long to end a move.
    base_stop_min_s: float = 0.5
    #: Without targets: a straight run stays within this distance of its chord.
    base_straight_tolerance_m: float = 0.05
    #: Without targets: a heading change counts as this lever arm times the angle.
    base_turn_radius_m: float = 0.3
    #: Without targets: moves shorter than this and turning less than ``base_min_turn_rad`` are noise.
    base_min_travel_m: float = 0.02
    base_min_turn_rad: float = 0.05
    #: Without targets: base poses are examined at this rate.
    base_sample_rate_hz: float = 10.0
    #: The base drives (for its driving time, speed and direction) while faster than this between samples.
    base_driving_m_s: float = 0.01


def true_runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and stop (exclusive) indices of the True runs of a boolean array."""
    padded = np.concatenate(([False], mask, [False])).astype(np.int8)
    edges = np.diff(padded)
    return np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)


#: 99.9th over 10th percentile of the norm of d Gaussian noise components (chi
#: distribution with d degrees of freedom), d = 1 .. 16 (scipy.stats.chi.ppf).
_CHI_RATIO = (
    26.186,
    8.097,
    5.276,
    4.167,
    3.569,
    3.192,
    2.93,
    2.736,
    2.586,
    2.466,
    2.368,
    2.285,
    2.214,
    2.153,
    2.1,
    2.053,
)


def _chi_ratio(dims: int) -> float:
    return _CHI_RATIO[min(max(dims, 1), len(_CHI_RATIO)) - 1]


def _noise_floor(rate: np.ndarray, dims: int, factor: float, jitter: np.ndarray | None = None) -> float:
    """Rate below which ``rate`` is likely sensor noise, 0 for clean logs.

    Assumes the part is still at least 10% of the time: the 10th percentile
    of the rate is then noise, and noise stays below ``_chi_ratio`` times it
    99.9% of the time; ``factor`` adds margin. ``jitter`` (the same rate from
    second differences, over sqrt(3)) checks the assumption: white noise gives
    both the same percentiles, a smooth motion almost no jitter. So a part
    that moves all the time (a short log of one arm move, a base driving at a
    constant speed) is not taken for noise: the 10th percentile counts at most
    twice that of the jitter.
    """
    if rate.shape[0] < 20:
        return 0.0
    stride = max(1, rate.shape[0] // 50_000)
    sample = rate[::stride]
    k = sample.shape[0] // 10
    p10 = float(np.partition(sample, k)[k])
    if jitter is not None and p10 > 0:
        shaky = jitter[::stride]
        p10 = min(p10, 2.0 * float(np.partition(shaky, k)[k]))
    return factor * _chi_ratio(dims) * p10 if p10 > 0 else 0.0


def merge_runs(
    t: np.ndarray, a: np.ndarray, b: np.ndarray, merge_gap_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sort sample intervals [a, b], join overlapping ones and those closer than ``merge_gap_s``."""
    if a.size == 0:
        return a.astype(np.int64), b.astype(np.int64)
    order = np.argsort(a, kind="stable")
    a, b = a[order], b[order]
    reach = np.maximum.accumulate(b)
    split = np.concatenate(([True], t[a[1:]] - t[reach[:-1]] >= max(merge_gap_s, 1e-12)))
    split[1:] &= a[1:] > reach[:-1]
    starts = a[split]
    stops = np.maximum.reduceat(b, np.flatnonzero(split))
    return starts.astype(np.int64), stops.astype(np.int64)


def find_motion(
    t: np.ndarray,
    values: np.ndarray,
    cols: list[int],
    *,
    start: float,
    rest: float,
    width: int,
    noise_margin: float,
    merge_gap_s: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Sample intervals [a, b] where the columns ``cols`` of ``values`` move, coarse to fine.

    Coarse: the displacement over windows of ``width`` steps, every ``width // 2``
    steps (noise averages out, and only a fraction of the samples is touched):
    runs of windows faster than the rest level that somewhere exceed the
    start level. Fine: near each run's ends, the one-step rates find the first
    and last step faster than the rest level. Both levels rise above the
    estimated sensor noise. Runs closer than ``merge_gap_s`` merge.
    """
    empty = np.zeros(0, dtype=np.int64)
    n = t.shape[0]
    if n < 2 or not cols:
        return empty, empty
    w = max(1, min(width, n - 1))
    hop = max(1, w // 2)
    # windows [k, k + w] every hop steps, and one ending at the last sample
    lo_idx = np.arange(0, n - w, hop)
    m_regular = lo_idx.size
    tail = m_regular == 0 or lo_idx[-1] != n - 1 - w

    def rows(offset: int) -> np.ndarray:
        """values[lo_idx + offset][:, cols], copying only every hop-th row (strided view first)."""
        regular = values[offset : offset + m_regular * hop : hop][:, cols]
        return np.concatenate((regular, values[n - 1 - w + offset, cols][None, :])) if tail else regular

    if tail:
        lo_idx = np.append(lo_idx, n - 1 - w)
    hi_idx = lo_idx + w
    at_lo, at_hi, at_next = rows(0), rows(w), rows(1)
    span = at_hi - at_lo
    coarse = np.sqrt(np.einsum("ij,ij->i", span, span)) / np.maximum(t[hi_idx] - t[lo_idx], 1e-12)
    step = at_next - at_lo
    one = np.sqrt(np.einsum("ij,ij->i", step, step)) / np.maximum(t[lo_idx + 1] - t[lo_idx], 1e-12)
    dims = len(cols)
    # second differences at the same windows: sqrt(3) times the one-step noise, ~0 for a smooth motion
    bend = values[np.minimum(lo_idx + 2, n - 1)[:, None], cols] - 2.0 * at_next + at_lo
    shake = np.sqrt(np.einsum("ij,ij->i", bend, bend)) / math.sqrt(3.0)
    jitter_one = shake / np.maximum(t[lo_idx + 1] - t[lo_idx], 1e-12)
    jitter_coarse = shake / np.maximum(t[hi_idx] - t[lo_idx], 1e-12)
    rest_fine = max(rest, _noise_floor(one, dims, noise_margin, jitter_one))
    rest_coarse = max(rest, _noise_floor(coarse, dims, noise_margin, jitter_coarse))
    start = max(start, 1.5 * rest_coarse)
    ra, rb = true_runs(coarse > rest_coarse)
    if ra.size == 0:
        return empty, empty
    keep = np.maximum.reduceat(coarse, ra) > start
    ra, rb = ra[keep], rb[keep]
    if ra.size == 0:
        return empty, empty
    # step ranges the runs cover, padded by a hop, not reaching into the neighbours
    first_step = np.maximum(lo_idx[ra] - hop, 0)
    last_step = np.minimum(hi_idx[rb - 1] + hop, n - 1)  # exclusive
    prev_end = np.concatenate(([0], last_step[:-1]))
    next_start = np.concatenate((first_step[1:], [n - 1]))
    first_step = np.maximum(first_step, prev_end)
    last_step = np.minimum(last_step, next_start)
    out_a, out_b = [], []
    for s0, s1 in zip(first_step.tolist(), last_step.tolist(), strict=True):
        if s1 <= s0:
            continue
        part = values[s0 : s1 + 1, cols]
        d = part[1:] - part[:-1]
        rate = np.sqrt(np.einsum("ij,ij->i", d, d)) / np.maximum(t[s0 + 1 : s1 + 1] - t[s0:s1], 1e-12)
        moving = np.flatnonzero(rate > rest_fine)
        if moving.size:
            out_a.append(s0 + int(moving[0]))
            out_b.append(s0 + int(moving[-1]) + 1)
    return merge_runs(t, np.array(out_a, dtype=np.int64), np.array(out_b, dtype=np.int64), merge_gap_s)


def median_dt(t: np.ndarray) -> float:
    """Typical sample spacing (median over at most 10,000 steps), 0 with under two samples."""
    if t.shape[0] < 2:
        return 0.0
    step = max(1, (t.shape[0] - 1) // 10_000)
    return float(np.median(np.diff(t[::step]))) / step if step > 1 else float(np.median(np.diff(t)))


def window_steps(dt: float, window_s: float) -> int:
    return max(1, int(round(window_s / dt))) if dt > 0 else 1


def sample_stride(dt: float, rate_hz: float) -> int:
    return max(1, int(round(1.0 / (rate_hz * dt)))) if dt > 0 and rate_hz > 0 else 1
