"""Replay data for the viewer, computed once per episode (no viser here).

The app asks this module for everything it draws: the robot's link poses at a
time (relative to the base, so a base move is one update), the base path, TCP
paths, speed series for the plots, object positions at a time, timeline
marks, and the polylines a narration segment's provenance highlights. Keeping
it here lets tests and benchmarks call it without a browser.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pinocchio as pin

from review_app.episode import Episode, EpisodeOverview, EpisodeStream, episode_overview
from review_app.robot import Robot

__all__ = [
    "LinkPoses",
    "Replay",
    "TimelineMark",
    "wxyz_from_rotation",
]

#: The most points kept for the drawn base and TCP paths.
PATH_POINTS = 4000
#: Spans longer than this (s) are drawn from the overview's points in a streamed replay.
LONG_SPAN_S = 600.0


def wxyz_from_rotation(rotation: np.ndarray) -> np.ndarray:
    """Quaternion ``wxyz`` (viser's order) of a 3x3 rotation; Pinocchio gives ``xyzw``."""
    return np.asarray(pin.Quaternion(rotation).coeffs())[[3, 0, 1, 2]]


@dataclass(frozen=True)
class TimelineMark:
    """An event shown on the timeline: time (epoch s), kind and a short label."""

    t: float
    kind: str  # "action", "grasp", "release", "causal"
    label: str


@dataclass(frozen=True)
class LinkPoses:
    """Poses of the moving joints' frames relative to the base at one time."""

    #: (K, 3) positions, base frame.
    positions: np.ndarray
    #: (K, 4) quaternions wxyz, base frame.
    wxyzs: np.ndarray
    #: Base pose in the map: position (3,) and wxyz (4,).
    base_position: np.ndarray
    base_wxyz: np.ndarray


class Replay:
    """Everything the viewer needs from one episode, precomputed where cheap.

    One Replay serves every browser tab at once: what it precomputes (paths,
    speeds, timeline marks) is computed once and handed out read-only, and
    :meth:`link_poses` computes one frame on demand, safe from many threads.

    Args:
        episode: the episode to replay.
        robot: its robot model.
        path_points: the most points kept for the drawn base and TCP paths.
    """

    def __init__(self, episode: Episode, robot: Robot, *, path_points: int = PATH_POINTS) -> None:
        if episode.n_samples == 0:
            raise ValueError("cannot replay an episode with no samples")
        self.episode: Episode | None = episode
        self.t = episode.t
        self._stream: EpisodeStream | None = None
        self._setup(episode_overview(episode, points=path_points), robot)

    @classmethod
    def streamed(cls, stream: EpisodeStream, overview: EpisodeOverview, robot: Robot) -> Replay:
        """A replay that reads the samples through ``stream`` (the chunks around the playhead only).

        The paths, speeds, objects and timeline come from ``overview`` (computed once at
        ingest), so opening a day-long episode reads no more than a few chunks.
        """
        if overview.joint_names != stream.joint_names:
            raise ValueError(
                f"the overview of {overview.episode_id!r} is of other joints than {stream.name}: "
                "it belongs to another episode file (ingest the file again)"
            )
        self = cls.__new__(cls)
        self.episode = None
        self._stream = stream
        stream.set_yaw_turns(overview.yaw_turn_ns, overview.yaw_turns)
        self._setup(overview, robot)
        return self

    def _setup(self, overview: EpisodeOverview, robot: Robot) -> None:
        self.overview = overview
        self.robot = robot
        self._build = robot.configuration_builder(overview.joint_names)
        self._data = robot.model.createData()
        #: One Pinocchio data buffer is shared by every tab's seeks; FK on it is serialized.
        self._fk_lock = threading.Lock()
        #: Model joints drawn as moving frames: every joint after the planar base.
        self.joint_ids = tuple(range(2, robot.model.njoints))
        self.joint_names = tuple(robot.model.names[j] for j in self.joint_ids)
        self.path_t = overview.path_t
        self.base_path = np.column_stack([overview.path_base[:, :2], np.full(self.path_t.size, 0.02)])
        self.tcp_paths: dict[str, np.ndarray] = {}
        if robot.hands:
            qs = robot.configurations(overview.joint_names, overview.path_joints, overview.path_base)
            for hand in robot.hands:
                self.tcp_paths[hand] = robot.tcp_positions(qs, hand)
        for array in (self.base_path, *self.tcp_paths.values()):
            array.setflags(write=False)
        self._objects = self._index_objects()

    @property
    def stream(self) -> EpisodeStream | None:
        """What a streamed replay reads the samples through (None for an episode in memory)."""
        return self._stream

    # ------------------------------------------------------------------ time
    @property
    def t_start(self) -> float:
        return self.overview.t_start

    @property
    def t_stop(self) -> float:
        return self.overview.t_stop

    def index_at(self, t: float) -> int:
        """Index of the last sample at or before ``t`` (clamped; an in-memory episode's)."""
        if self.episode is None:
            raise ValueError("a streamed replay has no sample index; use frame_at")
        i = int(np.searchsorted(self.t, t, side="right")) - 1
        return min(max(i, 0), self.episode.n_samples - 1)

    def frame_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions and base pose (x, y, theta) of the last sample at or before ``t``."""
        if self._stream is not None:
            frame = self._stream.frame_at(t)
            return frame.joint_positions, frame.base_pose
        assert self.episode is not None
        i = self.index_at(t)
        return self.episode.joint_positions[i], self.episode.base_poses[i]

    def _span(self, t_from: float, t_to: float, points: int) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions and base poses from the sample at ``t_from`` to the one at ``t_to``, at most ``points``."""
        if self._stream is None:
            assert self.episode is not None
            i0, i1 = self.index_at(t_from), self.index_at(t_to) + 1
            idx = np.arange(i0, i1, max(1, (i1 - i0) // points))
            return self.episode.joint_positions[idx], self.episode.base_poses[idx]
        if t_to - t_from > LONG_SPAN_S:  # a long span: the overview's points, not hours of chunks
            ov = self.overview
            keep = (ov.path_t >= t_from) & (ov.path_t <= t_to)
            return ov.path_joints[keep], ov.path_base[keep]
        start = self._stream.frame_at(t_from).t
        w = self._stream.window(start, t_to)
        idx = np.arange(0, w.t.size, max(1, w.t.size // points))
        return w.joint_positions[idx], w.base_poses[idx]

    # ----------------------------------------------------------------- robot
    def link_poses(self, t: float) -> LinkPoses:
        """Joint frame poses relative to the base, and the base pose, at ``t``."""
        joints, base_pose = self.frame_at(t)
        q = self._build(joints)  # base at the origin
        positions = np.empty((len(self.joint_ids), 3))
        rotations = np.empty((len(self.joint_ids), 3, 3))
        with self._fk_lock:
            pin.forwardKinematics(self.robot.model, self._data, q)
            omi = self._data.oMi
            for k, j in enumerate(self.joint_ids):
                placement = omi[j]
                positions[k] = placement.translation
                rotations[k] = placement.rotation
        x, y, theta = base_pose
        return LinkPoses(
            positions=positions,
            wxyzs=_wxyz_batch(rotations),
            base_position=np.array([x, y, 0.0]),
            base_wxyz=np.array([np.cos(theta / 2), 0.0, 0.0, np.sin(theta / 2)]),
        )

    # ----------------------------------------------------------------- paths
    def base_span(self, t_from: float, t_to: float) -> np.ndarray:
        """(M, 3) base path points between two times (full resolution, capped)."""
        _, base = self._span(t_from, t_to, 2000)
        return np.column_stack([base[:, :2], np.full(len(base), 0.03)])

    def tcp_span(self, hand: str, t_from: float, t_to: float) -> np.ndarray:
        """(M, 3) TCP path points of ``hand`` between two times."""
        joints, base = self._span(t_from, t_to, 400)
        if len(joints) == 0:
            return np.zeros((0, 3))
        qs = self.robot.configurations(self.overview.joint_names, joints, base)
        return self.robot.tcp_positions(qs, hand)

    # ---------------------------------------------------------------- speeds
    def speed_series(self) -> dict[str, np.ndarray]:
        """Base and TCP speeds (m/s) on the path time grid, for the plots (computed once, read-only)."""
        return dict(self._speed_series)

    @cached_property
    def _speed_series(self) -> dict[str, np.ndarray]:
        t = self.path_t
        out = {"t": t - self.t_start, "base": _speed(t, self.base_path[:, :2])}
        for hand, path in self.tcp_paths.items():
            out[f"tcp_{hand}"] = _speed(t, path)
        for array in out.values():
            array.setflags(write=False)
        return out

    # --------------------------------------------------------------- objects
    def _index_objects(self) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Each object's states: times (sorted), positions and whether held, from the overview's columns."""
        columns = self.overview.object_columns
        if not len(columns):
            return {}
        names, codes = np.unique(columns.name, return_inverse=True)
        order = np.lexsort((columns.t, codes))  # by name, then time; stable
        bounds = np.searchsorted(codes[order], np.arange(names.size + 1))
        held = columns.held_by != ""
        out = {}
        for k, name in enumerate(names.tolist()):
            rows = order[bounds[k] : bounds[k + 1]]
            out[name] = (columns.t[rows], columns.position[rows], held[rows])
        return out

    @property
    def object_names(self) -> list[str]:
        return sorted(self._objects)

    def object_positions(self, t: float) -> dict[str, np.ndarray]:
        """Position of every object at ``t``: interpolated while held, else its last state."""
        out = {}
        for name, (times, positions, held) in self._objects.items():
            k = int(np.searchsorted(times, t, side="right")) - 1
            if k < 0:
                out[name] = positions[0]
            elif k + 1 < len(times) and held[k] and held[k + 1]:
                w = (t - times[k]) / max(times[k + 1] - times[k], 1e-9)
                out[name] = positions[k] + w * (positions[k + 1] - positions[k])
            else:
                out[name] = positions[k]
        return out

    # -------------------------------------------------------------- timeline
    def timeline_marks(self) -> list[TimelineMark]:
        """Plan steps, grasps and releases (held_by changes) and causal events."""
        return list(self._timeline_marks)

    @cached_property
    def _timeline_marks(self) -> tuple[TimelineMark, ...]:
        marks = [TimelineMark(s.t_start, "action", s.name) for s in self.overview.plan]
        for name, (times, _, held) in self._objects.items():
            change = np.flatnonzero(held[1:] != held[:-1]) + 1
            for k, t in zip(change.tolist(), times[change].tolist(), strict=True):
                kind = "grasp" if held[k] else "release"
                marks.append(TimelineMark(float(t), kind, f"{kind} {name}"))
        marks += [TimelineMark(c.t, "causal", c.event) for c in self.overview.causal]
        return tuple(sorted(marks, key=lambda m: m.t))


def _speed(t: np.ndarray, points: np.ndarray) -> np.ndarray:
    if len(t) < 2:
        return np.zeros(len(t))
    step = np.linalg.norm(np.diff(points, axis=0), axis=1) / np.maximum(np.diff(t), 1e-9)
    return np.concatenate([[step[0]], step])


def _wxyz_batch(rotations: np.ndarray) -> np.ndarray:
    """Quaternions wxyz for (K, 3, 3) rotation matrices, vectorised (copysign form)."""
    r = rotations
    r00, r11, r22 = r[:, 0, 0], r[:, 1, 1], r[:, 2, 2]
    w = 0.5 * np.sqrt(np.maximum(0.0, 1.0 + r00 + r11 + r22))
    x = 0.5 * np.sqrt(np.maximum(0.0, 1.0 + r00 - r11 - r22))
    y = 0.5 * np.sqrt(np.maximum(0.0, 1.0 - r00 + r11 - r22))
    z = 0.5 * np.sqrt(np.maximum(0.0, 1.0 - r00 - r11 + r22))
    x = np.copysign(x, r[:, 2, 1] - r[:, 1, 2])
    y = np.copysign(y, r[:, 0, 2] - r[:, 2, 0])
    z = np.copysign(z, r[:, 1, 0] - r[:, 0, 1])
    q = np.column_stack([w, x, y, z])
    return q / np.linalg.norm(q, axis=1, keepdims=True)
