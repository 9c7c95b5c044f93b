"""The log-file generator: episodic-memory records from an episode's sample stream.

Narration paper, sections III.B and III.C. Finite-state machines watch the
stream and emit the four record types:

* ``platform``: one record each time the navigation's straight-line target
  changes (``episode.base_targets``). Logs without targets (a real robot's) are
  split where the base stops and into straight runs of its pose path.
* ``endEffector``: for each hand, while the TCP moves, a new point is sampled
  each time the TCP has travelled about ``tcp_segment_distance_m`` or turned by
  ``tcp_turn_angle_rad``, so the sampling rate follows the TCP velocity.
  ``range`` is the facility nearest the platform while the hand moved.
* ``grasp`` / ``release``: the gripper opening closing (or opening) by more
  than ``gripper_change_threshold``; the object is the one nearest the TCP in
  the dynamic objects state at that time.
* ``action``: one per executed plan step, its parameters named by the look-up
  table ``data/action_parameters.toml``.

Motion is found in joint space with numpy, coarse to fine: displacements
over ``velocity_window_s`` windows every half window find the moving
stretches (sensor noise averages out, and the rest level rises above the
noise it estimates), then one-step rates near their ends find the exact first
and last moving sample. Forward kinematics runs only where a TCP position is
needed (at ``tcp_sample_rate_hz`` inside motions and at event times).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from review_app.episode import BaseTarget, Episode
from review_app.errors import DataFileError
from review_app.memory.records import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record
from review_app.paths import data_dir
from review_app.robot import Robot
from review_app.world import Kitchen, read_toml

__all__ = [
    "UNKNOWN_OBJECT",
    "ActionTable",
    "SegmentParams",
    "load_action_table",
    "segment_episode",
    "sort_records",
]

#: Object name of a grasp or release with no known object near the TCP.
UNKNOWN_OBJECT = "unknown object"

_TYPE_ORDER = {"action": 0, "platform": 1, "endEffector": 2, "grasp": 3, "release": 4}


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


# ----------------------------------------------------------------- look-up table
@dataclass(frozen=True)
class ActionTable:
    """The look-up table: meaning of each action's parameters, in plan order."""

    roles_by_action: dict[str, tuple[str, ...]]
    path: Path | None = None

    def roles(self, name: str, n_parameters: int) -> tuple[str, ...]:
        """Meanings of the ``n_parameters`` parameters of action ``name``.

        Unknown actions, and parameters beyond the table's list, get
        ``parameter1``, ``parameter2``, ... (by position).
        """
        known = self.roles_by_action.get(name, ())
        return tuple(known[k] if k < len(known) else f"parameter{k + 1}" for k in range(n_parameters))

    @property
    def actions(self) -> tuple[str, ...]:
        return tuple(self.roles_by_action)


def load_action_table(path: str | Path | None = None) -> ActionTable:
    """Read the look-up table (default: the bundled ``data/action_parameters.toml``)."""
    file = Path(path) if path is not None else data_dir("data") / "action_parameters.toml"
    doc = read_toml(file)
    actions = doc.get("actions")
    if not isinstance(actions, dict) or not actions:
        raise DataFileError(f"{file}: needs an [actions.NAME] table per action")
    out: dict[str, tuple[str, ...]] = {}
    for name, table in actions.items():
        roles = table.get("parameters") if isinstance(table, dict) else None
        if not isinstance(roles, list) or not all(isinstance(r, str) and r for r in roles):
            raise DataFileError(f"{file}: [actions.{name}] needs 'parameters', a list of names")
        out[name] = tuple(roles)
    return ActionTable(out, file)


# ------------------------------------------------------------------ run helpers
def _runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def _noise_floor(rate: np.ndarray, dims: int, factor: float) -> float:
    """Rate below which ``rate`` is likely sensor noise, 0 for clean logs.

    Assumes the part is still at least 10% of the time: the 10th percentile
    of the rate is then noise, and noise stays below ``_chi_ratio`` times it
    99.9% of the time; ``factor`` adds margin.
    """
    if rate.shape[0] < 20:
        return 0.0
    sample = rate[:: max(1, rate.shape[0] // 50_000)]
    k = sample.shape[0] // 10
    p10 = float(np.partition(sample, k)[k])
    return factor * _chi_ratio(dims) * p10 if p10 > 0 else 0.0


def _merge_runs(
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


def _find_motion(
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
    rest_fine = max(rest, _noise_floor(one, dims, noise_margin))
    rest_coarse = max(rest, _noise_floor(coarse, dims, noise_margin))
    start = max(start, 1.5 * rest_coarse)
    ra, rb = _runs(coarse > rest_coarse)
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
    return _merge_runs(t, np.array(out_a, dtype=np.int64), np.array(out_b, dtype=np.int64), merge_gap_s)


def _median_dt(t: np.ndarray) -> float:
    """Typical sample spacing (median over at most 10,000 steps), 0 with under two samples."""
    if t.shape[0] < 2:
        return 0.0
    step = max(1, (t.shape[0] - 1) // 10_000)
    return float(np.median(np.diff(t[::step]))) / step if step > 1 else float(np.median(np.diff(t)))


def _window_steps(dt: float, window_s: float) -> int:
    return max(1, int(round(window_s / dt))) if dt > 0 else 1


def _stride(dt: float, rate_hz: float) -> int:
    return max(1, int(round(1.0 / (rate_hz * dt)))) if dt > 0 and rate_hz > 0 else 1


# ------------------------------------------------------------------- kinematics
class _Kinematics:
    """FK of the TCP (world and arm base) for chosen samples only."""

    def __init__(self, robot: Robot, episode: Episode) -> None:
        self.robot = robot
        self.episode = episode
        known = set(robot.joint_names)
        self.columns = [k for k, n in enumerate(episode.joint_names) if n in known]
        self.names = tuple(episode.joint_names[k] for k in self.columns)
        self.data = robot.model.createData()

    def _configurations(self, idx: np.ndarray) -> np.ndarray:
        joints = self.episode.joint_positions[idx][:, self.columns]
        return self.robot.configurations(self.names, joints, self.episode.base_poses[idx])

    def tcp_world(self, idx: np.ndarray, hand: str) -> np.ndarray:
        """(n, 3) TCP positions in the world at samples ``idx``."""
        model, data = self.robot.model, self.data
        tcp_id = model.getFrameId(self.robot.hand(hand).tcp_frame)
        idx = np.asarray(idx, dtype=np.int64)
        qs = self._configurations(idx)
        world = np.empty((idx.size, 3))
        for k in range(idx.size):
            pin.forwardKinematics(model, data, qs[k])
            world[k] = pin.updateFramePlacement(model, data, tcp_id).translation
        return world

    def tcp(self, idx: np.ndarray, hand: str) -> tuple[np.ndarray, np.ndarray]:
        """(n, 3) TCP positions in the world and in the arm base frame at samples ``idx``."""
        spec = self.robot.hand(hand)
        model, data = self.robot.model, self.data
        tcp_id = model.getFrameId(spec.tcp_frame)
        base_id = model.getFrameId(spec.arm_base_frame)
        idx = np.asarray(idx, dtype=np.int64)
        qs = self._configurations(idx)
        world = np.empty((idx.size, 3))
        in_base = np.empty((idx.size, 3))
        for k in range(idx.size):
            pin.forwardKinematics(model, data, qs[k])
            t_world_tcp = pin.updateFramePlacement(model, data, tcp_id)
            t_world_base = pin.updateFramePlacement(model, data, base_id)
            world[k] = t_world_tcp.translation
            in_base[k] = t_world_base.actInv(t_world_tcp).translation
        return world, in_base

    def arm_columns(self, hand: str) -> list[int]:
        """Episode columns of the joints that move this hand's TCP relative to the base."""
        model = self.robot.model
        joint = model.frames[model.getFrameId(self.robot.hand(hand).tcp_frame)].parentJoint
        chain = set()
        while joint > 1:  # 1 is the planar base joint
            chain.add(model.names[joint])
            joint = model.parents[joint]
        return [k for k, n in enumerate(self.episode.joint_names) if n in chain]


def _in_footprint(world: np.ndarray, base: np.ndarray) -> np.ndarray:
    """World points expressed in the base footprint frame (x forward, z up)."""
    dx = world[:, 0] - base[:, 0]
    dy = world[:, 1] - base[:, 1]
    c, s = np.cos(base[:, 2]), np.sin(base[:, 2])
    return np.column_stack((c * dx + s * dy, -s * dx + c * dy, world[:, 2]))


def _nearest_facility(kitchen: Kitchen | None, xy: np.ndarray, max_distance: float) -> list[str]:
    if kitchen is None or not kitchen.facilities or xy.shape[0] == 0:
        return [""] * xy.shape[0]
    names = list(kitchen.facilities)
    points = np.array([kitchen.facilities[n].position for n in names])
    d = np.linalg.norm(xy[:, None, :2] - points[None, :, :], axis=2)
    best = np.argmin(d, axis=1)
    return [names[b] if d[k, b] <= max_distance else "" for k, b in enumerate(best)]


# --------------------------------------------------------------------- actions
def _action_records(episode: Episode, table: ActionTable) -> list[ActionRecord]:
    out = []
    for step in episode.plan:
        out.append(
            ActionRecord(
                name=step.name,
                parameters=tuple(step.parameters),
                parameter_roles=table.roles(step.name, len(step.parameters)),
                t_start=float(step.t_start),
                t_stop=float(step.t_stop),
                outcome=step.outcome,
                episode_id=episode.meta.episode_id,
            )
        )
    return out


# -------------------------------------------------------------------- platform
def _base_motion(
    episode: Episode, params: SegmentParams, merge_gap_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sample intervals [a, b] where the base translates or turns (either counts)."""
    t, base = episode.t, episode.base_poses
    width = _window_steps(_median_dt(t), params.velocity_window_s)
    m = params.noise_margin
    la, lb = _find_motion(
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
    aa, ab = _find_motion(
        t,
        theta,
        [0],
        start=params.base_turn_start_rad_s,
        rest=params.base_turn_rest_rad_s,
        width=width,
        noise_margin=m,
        merge_gap_s=0.0,
    )
    return _merge_runs(t, np.concatenate((la, aa)), np.concatenate((lb, ab)), merge_gap_s)


def _platform_record(episode: Episode, i0: int, i1: int) -> PlatformRecord:
    """The platform record of the base move from sample ``i0`` to sample ``i1``."""
    return PlatformRecord(
        pose_start=_pose(episode, i0),
        pose_stop=_pose(episode, i1),
        t_start=float(episode.t[i0]),
        t_stop=float(episode.t[i1]),
        episode_id=episode.meta.episode_id,
    )


def _pose(episode: Episode, k: int) -> tuple[float, float, float]:
    x, y, th = episode.base_poses[k]
    return (float(x), float(y), float(th))


def _platform_from_targets(episode: Episode, params: SegmentParams) -> list[PlatformRecord]:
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
        out.append(_platform_record(episode, s, stop))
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


def _platform_from_poses(episode: Episode, params: SegmentParams) -> list[PlatformRecord]:
    t, base = episode.t, episode.base_poses
    a, b = _base_motion(episode, params, merge_gap_s=params.base_stop_min_s)
    stride = _stride(_median_dt(t), params.base_sample_rate_hz)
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
            out.append(_platform_record(episode, v0, v1))
    return out


# ------------------------------------------------------------------ endEffector
def _cut_motion(points: np.ndarray, params: SegmentParams, lookahead: int) -> list[int]:
    """Positions (indices into ``points``) where a TCP motion is cut into segments."""
    n = points.shape[0]
    if n <= 2:
        return [0, n - 1]
    step = np.linalg.norm(np.diff(points, axis=0), axis=1)
    arc = np.concatenate(([0.0], np.cumsum(step)))
    cuts = {0, n - 1}
    # turns: angle between the chord in and the chord out of each point
    m = max(1, lookahead)
    if n > 2 * m:
        k = np.arange(m, n - m)
        d_in = points[k] - points[k - m]
        d_out = points[k + m] - points[k]
        l_in = np.linalg.norm(d_in, axis=1)
        l_out = np.linalg.norm(d_out, axis=1)
        min_chord = params.tcp_segment_distance_m / 4
        ok = (l_in > min_chord) & (l_out > min_chord)
        cos = np.einsum("ij,ij->i", d_in, d_out) / np.maximum(l_in * l_out, 1e-12)
        angle = np.arccos(np.clip(cos, -1.0, 1.0))
        sharp = ok & (angle > params.tcp_turn_angle_rad)
        rs, re = _runs(sharp)
        for r0, r1 in zip(rs.tolist(), re.tolist(), strict=True):
            cuts.add(int(k[r0 + int(np.argmax(angle[r0:r1]))]))
    # distance: split each piece into equal arc-length parts of about the segment distance
    ordered = sorted(cuts)
    for c0, c1 in zip(ordered[:-1], ordered[1:], strict=True):
        length = arc[c1] - arc[c0]
        parts = int(round(length / params.tcp_segment_distance_m))
        if parts > 1:
            targets = arc[c0] + length * np.arange(1, parts) / parts
            cuts.update(int(x) for x in np.searchsorted(arc, targets))
    return sorted(c for c in cuts if 0 <= c < n)


def _end_effector_records(
    episode: Episode,
    kin: _Kinematics,
    hand: str,
    kitchen: Kitchen | None,
    params: SegmentParams,
) -> list[EndEffectorRecord]:
    t = episode.t
    cols = kin.arm_columns(hand)
    if not cols or t.shape[0] < 2:
        return []
    a, b = _find_motion(
        t,
        episode.joint_positions,
        cols,
        start=params.arm_speed_start_rad_s,
        rest=params.arm_speed_rest_rad_s,
        width=_window_steps(_median_dt(t), params.velocity_window_s),
        noise_margin=params.noise_margin,
        merge_gap_s=params.arm_merge_gap_s,
    )
    if a.size == 0:
        return []
    stride = _stride(_median_dt(t), params.tcp_sample_rate_hz)
    # every FK sample of every motion in one batch
    pieces = [
        np.unique(np.append(np.arange(s, e, stride), e)) for s, e in zip(a.tolist(), b.tolist(), strict=True)
    ]
    idx_all = np.concatenate(pieces)
    foot_all = _in_footprint(kin.tcp_world(idx_all, hand), episode.base_poses[idx_all])
    lookahead = max(1, int(round(params.tcp_sample_rate_hz * 0.2)))
    bounds = np.cumsum([0] + [p.size for p in pieces])
    seg_start: list[int] = []
    seg_stop: list[int] = []
    for m, piece in enumerate(pieces):
        foot = foot_all[bounds[m] : bounds[m + 1]]
        if float(np.max(np.linalg.norm(foot - foot[0], axis=1))) < params.tcp_min_travel_m:
            continue
        cuts = piece[_cut_motion(foot, params, lookahead)]
        seg_start.extend(cuts[:-1].tolist())
        seg_stop.extend(cuts[1:].tolist())
    if not seg_start:
        return []
    starts, stops = np.array(seg_start), np.array(seg_stop)
    # exact positions at the segment ends, world and arm base
    ends = np.unique(np.concatenate((starts, stops)))
    world, in_base = kin.tcp(ends, hand)
    i0, i1 = np.searchsorted(ends, starts), np.searchsorted(ends, stops)
    ranges = _nearest_facility(kitchen, episode.base_poses[starts, :2], params.range_max_distance_m)
    w0, w1, b0, b1 = world[i0].tolist(), world[i1].tolist(), in_base[i0].tolist(), in_base[i1].tolist()
    t0, t1 = t[starts].tolist(), t[stops].tolist()
    eid = episode.meta.episode_id
    return [
        EndEffectorRecord(
            range=ranges[k],
            hand=hand,
            position_start_world=tuple(w0[k]),  # type: ignore[arg-type]
            position_start_base=tuple(b0[k]),  # type: ignore[arg-type]
            position_stop_world=tuple(w1[k]),  # type: ignore[arg-type]
            position_stop_base=tuple(b1[k]),  # type: ignore[arg-type]
            t_start=t0[k],
            t_stop=t1[k],
            episode_id=eid,
        )
        for k in range(starts.size)
    ]


# -------------------------------------------------------------- grasp / release
class _ObjectMap:
    """The dynamic objects map over time: each object's latest instance at t."""

    def __init__(self, episode: Episode, kitchen: Kitchen | None) -> None:
        by_name: dict[str, list] = {}
        for s in sorted(episode.objects, key=lambda s: s.t):
            by_name.setdefault(s.name, []).append(s)
        self.names = list(by_name)
        self.times = [np.array([s.t for s in by_name[n]]) for n in self.names]
        self.states = [by_name[n] for n in self.names]
        self.fixed: dict[str, tuple[float, float, float]] = {}
        if kitchen is not None:
            for name, spec in kitchen.objects.items():
                if name not in by_name:
                    self.fixed[name] = spec.position

    def nearest(self, point: np.ndarray, t: float, hand: str, max_distance: float) -> str:
        best, best_d = UNKNOWN_OBJECT, max_distance
        for name, times, states in zip(self.names, self.times, self.states, strict=True):
            k = int(np.searchsorted(times, t, side="right")) - 1
            state = states[max(k, 0)]
            if state.held_by and state.held_by != hand:
                continue  # in the other hand
            d = float(np.linalg.norm(np.asarray(state.position) - point))
            if d <= best_d:
                best, best_d = name, d
        for name, position in self.fixed.items():
            d = float(np.linalg.norm(np.asarray(position) - point))
            if d <= best_d:
                best, best_d = name, d
        return best


def _gripper_changes(
    t: np.ndarray,
    opening: Callable[[np.ndarray], np.ndarray],
    values: np.ndarray,
    col: int,
    span: float,
    params: SegmentParams,
) -> list[tuple[int, int, float]]:
    """(first sample, last sample, change of opening) of each closing or opening of the fingers.

    The fingers' motions are found on the gripper joint column (rates scaled
    from opening fractions to joint units by ``span``); each is a closing or
    an opening by the sign of its change.
    """
    threshold = params.gripper_rate_threshold_per_s * span
    a, b = _find_motion(
        t,
        values,
        [col],
        start=threshold,
        rest=threshold / 10,
        width=_window_steps(_median_dt(t), params.velocity_window_s),
        noise_margin=params.noise_margin,
        merge_gap_s=params.gripper_merge_gap_s,
    )
    if a.size == 0:
        return []
    change = opening(b) - opening(a)
    keep = np.abs(change) > params.gripper_change_threshold
    return list(zip(a[keep].tolist(), b[keep].tolist(), change[keep].tolist(), strict=True))


def _grasp_records(
    episode: Episode,
    kin: _Kinematics,
    robot: Robot,
    hand: str,
    objects: _ObjectMap,
    params: SegmentParams,
) -> list[GraspRecord]:
    t = episode.t
    joint = robot.hand(hand).gripper_joint
    if joint not in episode.joint_names or t.shape[0] < 2:
        return []
    col = episode.joint_names.index(joint)
    lo, hi = robot.joint_limits(joint)
    span = hi - lo

    def opening_at(idx: np.ndarray) -> np.ndarray:
        """Gripper opening (0 closed .. 1 open) at samples ``idx``, as Robot.gripper_opening."""
        return np.clip((episode.joint_positions[idx, col] - lo) / span, 0.0, 1.0)

    changes = _gripper_changes(t, opening_at, episode.joint_positions, col, span, params)
    if not changes:
        return []
    ends = np.array(sorted({k for s, e, _ in changes for k in (s, e)} | {0}))
    opening = dict(zip(ends.tolist(), opening_at(ends).tolist(), strict=True))
    # The hand's state machine: "free", "empty" (closed on nothing), "unknown"
    # (the log starts with the fingers partly closed) or holding a named object.
    state, held = "free", ""
    if opening[0] < params.gripper_empty_below:
        state = "empty"
    elif opening[0] < 1.0 - params.gripper_change_threshold:
        state = "unknown"
    out = []
    for s, e, change in changes:
        if change < 0:  # closing: the grasp happens when the fingers come to rest on the object
            if opening[e] < params.gripper_empty_below:  # the fingers met: nothing between them
                if state == "holding":  # the object slipped out
                    out.append(
                        GraspRecord("release", held, float(t[e]), hand, episode_id=episode.meta.episode_id)
                    )
                state, held = "empty", ""
                continue
            if state == "holding":
                continue  # tightening the grip on the object already held
            k, kind = e, "grasp"
        else:  # opening: the release happens as the fingers start to open
            k, kind = s, "release"
            if state in ("free", "empty"):
                state = "free"
                continue
        tk = float(t[k])
        if kind == "release" and state == "holding":
            name = held
        else:
            point = kin.tcp_world(np.array([k]), hand)[0]
            name = objects.nearest(point, tk, hand, params.object_max_distance_m)
            if kind == "release" and name == UNKNOWN_OBJECT:
                state = "free"  # started partly closed, nothing near: no evidence of a release
                continue
        state, held = ("holding", name) if kind == "grasp" else ("free", "")
        out.append(
            GraspRecord(kind=kind, object=name, t_happen=tk, hand=hand, episode_id=episode.meta.episode_id)
        )
    return out


# ------------------------------------------------------------------------ entry
def sort_records(records: Sequence[Record]) -> list[Record]:
    """Records in time order (start, then stop, then type: action, platform, ...)."""
    return sorted(records, key=lambda r: (r.t_start, r.t_stop, _TYPE_ORDER.get(r.type, 9)))


def segment_episode(
    episode: Episode,
    robot: Robot,
    kitchen: Kitchen | None = None,
    *,
    params: SegmentParams = SegmentParams(),  # noqa: B008 (frozen, immutable)
    action_table: ActionTable | None = None,
    progress: Callable[[str, int, int], None] | None = None,
) -> list[Record]:
    """All episodic-memory records of one episode, in time order.

    Args:
        episode: the episode to segment.
        robot: its robot model (FK for TCP positions, gripper joints).
        kitchen: the kitchen map: facilities for ``range``, the first instance
            of the dynamic objects map where the episode has no object states.
        params: thresholds of the state machines.
        action_table: the look-up table of action parameters (default: bundled).
        progress: called as ``progress("segment", done, total)`` after each stage.
    """
    table = action_table if action_table is not None else load_action_table()
    records: list[Record] = list(_action_records(episode, table))
    if episode.n_samples == 0:
        return sort_records(records)
    total = 1 + 2 * len(robot.hands)

    def done(k: int) -> None:
        if progress is not None:
            progress("segment", k, total)

    if episode.base_targets:
        records.extend(_platform_from_targets(episode, params))
    else:
        records.extend(_platform_from_poses(episode, params))
    done(1)
    kin = _Kinematics(robot, episode)
    objects = _ObjectMap(episode, kitchen)
    for k, hand in enumerate(robot.hands):
        records.extend(_end_effector_records(episode, kin, hand, kitchen, params))
        done(2 + 2 * k)
        records.extend(_grasp_records(episode, kin, robot, hand, objects, params))
        done(3 + 2 * k)
    return sort_records(records)
