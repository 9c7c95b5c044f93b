"""``endEffector`` records: each hand's TCP motions, cut into segments.

While the TCP moves (found in joint space), a new point is sampled each time
the TCP has travelled about ``tcp_segment_distance_m`` or turned by
``tcp_turn_angle_rad``, so the sampling rate follows the TCP velocity.
``range`` is the facility nearest the platform while the hand moved. Forward
kinematics (:class:`Kinematics`) runs at every sample of a motion, with numpy for
all samples at once (the samples and the path), and by Pinocchio at the segment ends.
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
        self._chains: dict[str, tuple[list[_ChainStep], np.ndarray]] = {}
        #: episode column of each logged joint the robot knows (the last, as ``configurations`` reads them)
        self._named_columns = {episode.joint_names[k]: k for k in self.columns}
        self._neutral = pin.neutral(robot.model)
        self._continuous = {
            robot.model.names[j] for j in range(1, robot.model.njoints) if robot.model.joints[j].nq == 2
        }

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

    def tcp_world_every(self, idx: np.ndarray, hand: str) -> np.ndarray:
        """(n, 3) TCP positions in the world at samples ``idx``, for many samples at once.

        The forward kinematics of :meth:`tcp_world` (equal to rounding, about 1e-15 m) with
        numpy for all samples together, from the TCP inwards along its chain of joints,
        instead of one Pinocchio call per sample; the joint values are those
        ``Robot.configurations`` gives (a logged joint, a mimic of one, else neutral). A
        chain with a joint type it does not compose (a free flyer, an unaligned axis) is
        left to :meth:`tcp_world`.
        """
        chain = self._chains.get(hand)
        if chain is None:
            chain = self._chains[hand] = _tcp_chain(self.robot.model, self.robot.hand(hand).tcp_frame)
        steps, tcp_offset = chain
        if not steps:
            return self.tcp_world(idx, hand)
        idx = np.asarray(idx, dtype=np.int64)
        point = np.tile(tcp_offset, (idx.size, 1))  # the TCP in the frame of the joint it hangs on
        for name, kind, axis, q_at, rotation, translation in reversed(steps):
            if kind == "planar":  # the base: x, y and heading from the base poses, as the configurations
                base = self.episode.base_poses[idx]
                _turn(point, 2, np.cos(base[:, 2]), np.sin(base[:, 2]))
                point[:, 0] += base[:, 0]
                point[:, 1] += base[:, 1]
            else:
                value = self._joint_values(name, idx, q_at)
                if kind == "prismatic":
                    point[:, axis] += value
                else:  # revolute, continuous (Pinocchio's cos and sin of the same angle)
                    _turn(point, axis, np.cos(value), np.sin(value))
            point = point @ rotation.T + translation  # into the parent joint's frame
        return point

    def _joint_values(self, name: str, idx: np.ndarray, q_at: int) -> np.ndarray | float:
        """The values of joint ``name`` at samples ``idx``, as ``Robot.configurations`` sets them."""
        columns = self._named_columns
        if name in columns:
            return self.episode.joint_positions[idx, columns[name]]
        mimic = self.robot.mimics.get(name)
        if mimic is not None and mimic.source in columns:
            return mimic.multiplier * self.episode.joint_positions[idx, columns[mimic.source]] + mimic.offset
        neutral = self._neutral[q_at : q_at + 2]  # (value,) or, continuous, (cos, sin)
        return float(np.arctan2(neutral[1], neutral[0])) if name in self._continuous else float(neutral[0])

    def arm_columns(self, hand: str) -> list[int]:
        """Episode columns of the joints that move this hand's TCP relative to the base."""
        model = self.robot.model
        joint = model.frames[model.getFrameId(self.robot.hand(hand).tcp_frame)].parentJoint
        chain = set()
        while joint > 1:  # 1 is the planar base joint
            chain.add(model.names[joint])
            joint = model.parents[joint]
        return [k for k, n in enumerate(self.episode.joint_names) if n in chain]


#: One joint of a TCP's chain: name, kind, axis (0 x, 1 y, 2 z), its first configuration entry,
#: and its placement in its parent joint (rotation, translation).
_ChainStep = tuple[str, str, int, int, np.ndarray, np.ndarray]

#: Pinocchio's joint types the numpy FK composes: (kind, axis).
_JOINT_KINDS = {
    "JointModelRX": ("revolute", 0),
    "JointModelRY": ("revolute", 1),
    "JointModelRZ": ("revolute", 2),
    "JointModelRUBX": ("continuous", 0),
    "JointModelRUBY": ("continuous", 1),
    "JointModelRUBZ": ("continuous", 2),
    "JointModelPX": ("prismatic", 0),
    "JointModelPY": ("prismatic", 1),
    "JointModelPZ": ("prismatic", 2),
    "JointModelPlanar": ("planar", 2),
}


def _tcp_chain(model: pin.Model, tcp_frame: str) -> tuple[list[_ChainStep], np.ndarray]:
    """The joints from the world to ``tcp_frame``, root first, and the frame's offset in its joint;
    no steps when a joint of the chain is of a type :data:`_JOINT_KINDS` lacks (or a planar joint
    is not the root, whose pose the base poses give)."""
    frame = model.frames[model.getFrameId(tcp_frame)]
    joint = frame.parentJoint
    steps: list[_ChainStep] = []
    while joint > 0:
        kind = _JOINT_KINDS.get(model.joints[joint].shortname())
        if kind is None or (kind[0] == "planar" and model.joints[joint].idx_q != 0):
            return [], np.zeros(3)
        placement = model.jointPlacements[joint]
        steps.append(
            (
                model.names[joint],
                kind[0],
                kind[1],
                model.joints[joint].idx_q,
                placement.rotation.copy(),
                placement.translation.copy(),
            )
        )
        joint = model.parents[joint]
    return steps[::-1], frame.placement.translation.copy()


def _turn(points: np.ndarray, axis: int, c: np.ndarray, s: np.ndarray) -> None:
    """Rotate (n, 3) ``points`` in place about ``axis`` by the angles of cosines ``c``, sines ``s``."""
    a, b = _TURNED[axis]
    pa = points[:, a].copy()
    points[:, a] = c * pa - s * points[:, b]
    points[:, b] = s * pa + c * points[:, b]


#: The coordinates a rotation about x, y or z turns, in the order (a, b) of a positive turn a -> b.
_TURNED = ((1, 2), (2, 0), (0, 1))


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


def _path_lengths(idx: np.ndarray, world: np.ndarray, starts: np.ndarray, stops: np.ndarray) -> list[float]:
    """The world path the TCP travelled over each segment [start, stop]: over every sample of the
    motions (``idx``, non-decreasing, and the TCP's ``world`` positions there)."""
    step = np.linalg.norm(np.diff(world, axis=0), axis=1)
    step[np.diff(idx) != 1] = 0.0  # no path between one motion and the next
    arc = np.concatenate(([0.0], np.cumsum(step)))
    # each end's last place in idx (a motion's last sample may be the next one's first: same arc there)
    at_start = np.searchsorted(idx, starts, side="right") - 1
    at_stop = np.searchsorted(idx, stops, side="right") - 1
    return (arc[at_stop] - arc[at_start]).tolist()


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
    # the TCP at every sample of the motions (for the paths), and so at the sampled ones
    every = np.concatenate([np.arange(s, e + 1) for s, e in zip(a.tolist(), b.tolist(), strict=True)])
    world_every = kin.tcp_world_every(every, hand)
    world_all = world_every[np.searchsorted(every, idx_all, side="right") - 1]
    foot_all = _in_footprint(world_all, episode.base_poses[idx_all])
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
    paths = _path_lengths(every, world_every, starts, stops)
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
