"""How the robot and the objects move through an episode, as the exporters need it.

:class:`LinkTree` is the robot's TF tree read from its Pinocchio model: one edge per
URDF joint, parent link to child link, moving (a joint the model actuates) or fixed.
:class:`EpisodeMotion` samples an episode at a rate, builds each sample's
configuration, and gives the moving edges' transforms (forward kinematics), the
joint values, the base pose in the map and the objects' positions at any time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from review_app.episode import Episode
from review_app.robot import Robot

__all__ = ["EpisodeMotion", "LinkEdge", "LinkTree", "link_tree", "quaternions_xyzw", "yaw_quaternion_xyzw"]


@dataclass(frozen=True)
class LinkEdge:
    """One edge of the TF tree: where ``child_link`` is in ``parent_link``'s frame."""

    #: The URDF joint between them.
    joint: str
    parent_link: str
    child_link: str
    #: Pinocchio joint id of a moving edge; None for a fixed one.
    joint_id: int | None
    #: Parent link frame in its Pinocchio joint's frame, child link frame in its own.
    M_parent: pin.SE3
    M_child: pin.SE3

    @property
    def moving(self) -> bool:
        return self.joint_id is not None

    def fixed_transform(self) -> np.ndarray:
        """4x4 ``T_parent_child`` of a fixed edge."""
        return np.array((self.M_parent.inverse() * self.M_child).homogeneous)


@dataclass(frozen=True)
class LinkTree:
    """The robot's links as a tree rooted at the link the planar base moves."""

    root_link: str
    #: Root link frame in the base joint's frame (usually the identity).
    M_root: pin.SE3
    edges: tuple[LinkEdge, ...]

    @property
    def moving(self) -> tuple[LinkEdge, ...]:
        return tuple(e for e in self.edges if e.moving)

    @property
    def fixed(self) -> tuple[LinkEdge, ...]:
        return tuple(e for e in self.edges if not e.moving)

    @property
    def links(self) -> tuple[str, ...]:
        return (self.root_link, *(e.child_link for e in self.edges))


def link_tree(robot: Robot) -> LinkTree:
    """The TF tree of ``robot``'s model: every body frame below the root, with its joint."""
    model = robot.model
    frames = model.frames
    root_link = ""
    M_root = pin.SE3.Identity()
    edges = []
    for frame in frames:
        if frame.type != pin.FrameType.BODY:
            continue
        joint_frame = frames[frame.parentFrame]
        if joint_frame.type == pin.FrameType.JOINT and joint_frame.parentJoint == 1:
            root_link, M_root = frame.name, frame.placement  # the planar base joint's body
            continue
        parent = frames[joint_frame.parentFrame]
        while parent.type != pin.FrameType.BODY and parent.parentFrame != 0:
            parent = frames[parent.parentFrame]  # an operational frame between: skip up to the body
        if parent.type != pin.FrameType.BODY:
            continue
        moving = joint_frame.type == pin.FrameType.JOINT
        edges.append(
            LinkEdge(
                joint=joint_frame.name,
                parent_link=parent.name,
                child_link=frame.name,
                joint_id=int(joint_frame.parentJoint) if moving else None,
                M_parent=parent.placement,
                M_child=frame.placement,
            )
        )
    return LinkTree(root_link or frames[2].name, M_root, tuple(edges))


class EpisodeMotion:
    """An episode's motion: sample times, configurations, link transforms, objects.

    Args:
        episode: the episode.
        robot: its robot model.
    """

    def __init__(self, episode: Episode, robot: Robot) -> None:
        if episode.n_samples == 0:
            raise ValueError("an episode with no samples has no motion")
        self.episode = episode
        self.robot = robot
        self.tree = link_tree(robot)
        self._moving = self.tree.moving
        self._build = robot.configuration_builder(episode.joint_names)
        self._data = robot.model.createData()
        self._objects = _object_tracks(episode)

    @property
    def t(self) -> np.ndarray:
        return self.episode.t

    def index_at(self, t: float) -> int:
        """Index of the last sample at or before ``t`` (clamped to the episode)."""
        i = int(np.searchsorted(self.episode.t, t, side="right")) - 1
        return min(max(i, 0), self.episode.n_samples - 1)

    def sample_indices(
        self, *, rate_hz: float = 0.0, t_from: float | None = None, t_to: float | None = None
    ) -> np.ndarray:
        """Indices of the samples kept at most ``rate_hz`` a second (0: every one) in a window."""
        t = self.episode.t
        lo = 0 if t_from is None else int(np.searchsorted(t, t_from, side="left"))
        hi = t.size if t_to is None else int(np.searchsorted(t, t_to, side="right"))
        idx = np.arange(lo, hi)
        if rate_hz <= 0 or idx.size < 2:
            return idx
        step = 1.0 / rate_hz
        slot = np.floor((t[idx] - t[idx[0]]) / step + 1e-9)
        keep = np.concatenate([[True], slot[1:] != slot[:-1]])
        out = idx[keep]
        if out[-1] != idx[-1]:
            out = np.append(out, idx[-1])  # always the last sample, so the end pose is there
        return out

    def configuration(self, i: int) -> np.ndarray:
        """The Pinocchio configuration of sample ``i``, base included."""
        return self._build(self.episode.joint_positions[i], self.episode.base_poses[i])

    def configurations(self, idx: np.ndarray) -> np.ndarray:
        """(N, nq) configurations of the samples ``idx``."""
        e = self.episode
        return self.robot.configurations(e.joint_names, e.joint_positions[idx], e.base_poses[idx])

    def forward(self, q: np.ndarray) -> pin.Data:
        """Forward kinematics of ``q`` into this motion's own data (not shared across threads)."""
        pin.forwardKinematics(self.robot.model, self._data, q)
        return self._data

    def moving_transforms(self, q: np.ndarray) -> list[np.ndarray]:
        """4x4 ``T_parent_child`` of every moving edge (``tree.moving`` order) at ``q``."""
        data = self.forward(q)
        out = []
        for edge in self._moving:
            assert edge.joint_id is not None
            out.append(
                np.array((edge.M_parent.inverse() * data.liMi[edge.joint_id] * edge.M_child).homogeneous)
            )
        return out

    def root_in_map(self, i: int) -> np.ndarray:
        """4x4 pose of the root link in the map at sample ``i``."""
        x, y, theta = (float(v) for v in self.episode.base_poses[i])
        base = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, theta), np.array([x, y, 0.0]))
        return np.array((base * self.tree.M_root).homogeneous)

    def joint_values(self, qs: np.ndarray) -> dict[str, np.ndarray]:
        """Each moving joint's value (radians or metres) for the (N, nq) configurations ``qs``."""
        model = self.robot.model
        out = {}
        for edge in self._moving:
            assert edge.joint_id is not None
            iq, nq = int(model.idx_qs[edge.joint_id]), int(model.nqs[edge.joint_id])
            if nq == 1:
                out[edge.joint] = qs[:, iq].copy()
            elif nq == 2:  # a continuous joint: (cos, sin)
                out[edge.joint] = np.arctan2(qs[:, iq + 1], qs[:, iq])
        return out

    # --------------------------------------------------------------- objects
    @property
    def object_names(self) -> list[str]:
        return sorted(self._objects)

    def object_positions(self, t: float) -> dict[str, np.ndarray]:
        """Every object's position at ``t``: interpolated while held, else its last state (the app's rule)."""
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

    def object_change_times(self) -> np.ndarray:
        """Times at which some object's state changes (sorted, unique)."""
        times = [track[0] for track in self._objects.values()]
        return np.unique(np.concatenate(times)) if times else np.zeros(0)

    def object_held_spans(self) -> list[tuple[float, float]]:
        """Time spans during which some object is carried (and so moves between states)."""
        spans = []
        for times, _, held in self._objects.values():
            for k in range(len(times) - 1):
                if held[k] and held[k + 1]:
                    spans.append((float(times[k]), float(times[k + 1])))
        return spans


def _object_tracks(episode: Episode) -> dict[str, tuple[np.ndarray, np.ndarray, list[bool]]]:
    by_name: dict[str, list] = {}
    for state in episode.objects:
        by_name.setdefault(state.name, []).append(state)
    out = {}
    for name, states in by_name.items():
        states.sort(key=lambda s: s.t)
        out[name] = (
            np.array([s.t for s in states], dtype=float),
            np.array([s.position for s in states], dtype=float),
            [bool(s.held_by) for s in states],
        )
    return out


def quaternions_xyzw(rotations: np.ndarray) -> np.ndarray:
    """(N, 4) unit quaternions ``xyzw`` (ROS, Foxglove and Rerun order) of (N, 3, 3) rotations."""
    r = np.asarray(rotations, dtype=float).reshape(-1, 3, 3)
    w = 0.5 * np.sqrt(np.maximum(0.0, 1.0 + r[:, 0, 0] + r[:, 1, 1] + r[:, 2, 2]))
    x = 0.5 * np.sqrt(np.maximum(0.0, 1.0 + r[:, 0, 0] - r[:, 1, 1] - r[:, 2, 2]))
    y = 0.5 * np.sqrt(np.maximum(0.0, 1.0 - r[:, 0, 0] + r[:, 1, 1] - r[:, 2, 2]))
    z = 0.5 * np.sqrt(np.maximum(0.0, 1.0 - r[:, 0, 0] - r[:, 1, 1] + r[:, 2, 2]))
    x = np.copysign(x, r[:, 2, 1] - r[:, 1, 2])
    y = np.copysign(y, r[:, 0, 2] - r[:, 2, 0])
    z = np.copysign(z, r[:, 1, 0] - r[:, 0, 1])
    q = np.column_stack([x, y, z, w])
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def yaw_quaternion_xyzw(theta: float) -> tuple[float, float, float, float]:
    """Quaternion ``xyzw`` of a rotation about z by ``theta`` radians."""
    return (0.0, 0.0, math.sin(theta / 2), math.cos(theta / 2))
