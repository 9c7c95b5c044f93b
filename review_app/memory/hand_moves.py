"""``endEffector`` records: each hand's TCP motions, cut into segments.

While the TCP moves (found in joint space), a new point is sampled each time
the TCP has travelled about ``tcp_segment_distance_m`` or turned by
``tcp_turn_angle_rad``, so the sampling rate follows the TCP velocity.
``range`` is the facility nearest the platform while the hand moved. Forward
kinematics (:class:`Kinematics`) runs only where a TCP position is needed.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from review_app.episode import Episode
from review_app.robot import Robot
from review_app.world import Kitchen, nearest_facility

from .motion import SegmentParams, find_motion, median_dt, sample_stride, true_runs, window_steps
from .records import EndEffectorRecord

__all__: list[str] = []


class Kinematics:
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


def _ranges(kitchen: Kitchen | None, xy: np.ndarray, max_distance: float) -> list[str]:
    """The facility nearest each base position (N, 2) within ``max_distance``, else ""."""
    if kitchen is None:
        return [""] * xy.shape[0]
    return [p.name if p.near else "" for p in nearest_facility(kitchen, xy, threshold_m=max_distance)]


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
        rs, re = true_runs(sharp)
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


def _path_lengths(
    kin: Kinematics, hand: str, motions: list[tuple[int, int]], starts: np.ndarray, stops: np.ndarray
) -> list[float]:
    """The world path the TCP travelled over each segment [start, stop], at every sample (FK)."""
    idx = np.concatenate([np.arange(a, b + 1) for a, b in motions])
    world = kin.tcp_world(idx, hand)
    step = np.linalg.norm(np.diff(world, axis=0), axis=1)
    step[np.diff(idx) != 1] = 0.0  # no path between one motion and the next
    arc = np.concatenate(([0.0], np.cumsum(step)))
    where = {
        int(i): k for k, i in enumerate(idx.tolist())
    }  # (a motion's last sample may be the next one's first)
    return [float(arc[where[int(b)]] - arc[where[int(a)]]) for a, b in zip(starts, stops, strict=True)]


def end_effector_records(
    episode: Episode,
    kin: Kinematics,
    hand: str,
    kitchen: Kitchen | None,
    params: SegmentParams,
) -> list[EndEffectorRecord]:
    t = episode.t
    cols = kin.arm_columns(hand)
    if not cols or t.shape[0] < 2:
        return []
    a, b = find_motion(
        t,
        episode.joint_positions,
        cols,
        start=params.arm_speed_start_rad_s,
        rest=params.arm_speed_rest_rad_s,
        width=window_steps(median_dt(t), params.velocity_window_s),
        noise_margin=params.noise_margin,
        merge_gap_s=params.arm_merge_gap_s,
    )
    if a.size == 0:
        return []
    stride = sample_stride(median_dt(t), params.tcp_sample_rate_hz)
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
    kept: list[tuple[int, int]] = []
    for m, piece in enumerate(pieces):
        foot = foot_all[bounds[m] : bounds[m + 1]]
        if float(np.max(np.linalg.norm(foot - foot[0], axis=1))) < params.tcp_min_travel_m:
            continue
        cuts = piece[_cut_motion(foot, params, lookahead)]
        seg_start.extend(cuts[:-1].tolist())
        seg_stop.extend(cuts[1:].tolist())
        kept.append((int(piece[0]), int(piece[-1])))
    if not seg_start:
        return []
    starts, stops = np.array(seg_start), np.array(seg_stop)
    paths = _path_lengths(kin, hand, kept, starts, stops)
    # exact positions at the segment ends, world and arm base
    ends = np.unique(np.concatenate((starts, stops)))
    world, in_base = kin.tcp(ends, hand)
    i0, i1 = np.searchsorted(ends, starts), np.searchsorted(ends, stops)
    ranges = _ranges(kitchen, episode.base_poses[starts, :2], params.range_max_distance_m)
    w0, w1, b0, b1 = world[i0].tolist(), world[i1].tolist(), in_base[i0].tolist(), in_base[i1].tolist()
    t0, t1 = t[starts].tolist(), t[stops].tolist()
    eid = episode.meta.episode_id
    return [
        EndEffectorRecord(
            range=ranges[k],
            hand=hand,
            position_start_world=tuple(w0[k]),
            position_start_base=tuple(b0[k]),
            position_stop_world=tuple(w1[k]),
            position_stop_base=tuple(b1[k]),
            t_start=t0[k],
            t_stop=t1[k],
            episode_id=eid,
            path_m=paths[k],
        )
        for k in range(starts.size)
    ]
