"""The in-memory episode: what a robot logged during one run, as numpy columns.

One clock everywhere: **absolute epoch seconds** (float64, UTC). Sample times,
plan steps, object states, causal events, memory records and narration
segments all use it, so any of them maps onto the app's timeline and back.
Positions are metres in the map frame; angles radians.

File IO (the native MCAP format) lives in :mod:`review_app.episode_io`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "BaseTarget",
    "CausalEvent",
    "Episode",
    "EpisodeMeta",
    "ObjectState",
    "PlanStep",
    "readonly",
]

OUTCOMES = ("success", "failure", "aborted")


def readonly(array: np.ndarray) -> np.ndarray:
    """Return ``array`` (as float64 when numeric) with its write flag cleared."""
    out = np.ascontiguousarray(array)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class EpisodeMeta:
    """What the episode file's metadata record says."""

    episode_id: str
    #: Robot description: a bundled name ("pr2") or a path to a .toml/.urdf.
    robot: str
    #: Kitchen map: a bundled name ("armar3") or a path to a map folder.
    map: str
    #: Scenario the episode came from ("" for real logs).
    scene: str
    task: str
    #: Absolute start, epoch seconds UTC.
    start_time: float
    #: IANA timezone name used when times are shown to people.
    timezone: str = "UTC"
    #: Where the episode came from: "simulate", "rosbag1", "rosbag2", "alfred", ...
    source: str = "simulate"


@dataclass(frozen=True)
class PlanStep:
    """One executed step of the symbolic plan (the paper's action level)."""

    name: str
    #: The action's parameter list, in the order the domain's look-up table names.
    parameters: tuple[str, ...]
    t_start: float
    t_stop: float
    #: One of "success", "failure", "aborted".
    outcome: str = "success"


@dataclass(frozen=True)
class ObjectState:
    """One instance of an object in the dynamic objects map at time ``t``."""

    t: float
    name: str
    #: Object centre in the map frame, metres.
    position: tuple[float, float, float]
    #: Facility it is on or in; "" while held.
    facility: str
    characteristic: str
    #: Hand holding it ("left"/"right"), or "" when not held.
    held_by: str = ""
    #: Class of the object ("cup", "cereal"), so two cups can be told apart.
    kind: str = ""


@dataclass(frozen=True)
class CausalEvent:
    """A causal-log entry (CORTEX Table 2): an event, what caused it, when."""

    t: float
    event: str
    causes: tuple[str, ...] = ()


@dataclass(frozen=True)
class BaseTarget:
    """The navigation's current straight-line target, set at time ``t``."""

    t: float
    x: float
    y: float
    theta: float


@dataclass(frozen=True)
class Episode:
    """One episode. Arrays are read-only; build new episodes instead of editing."""

    meta: EpisodeMeta
    #: (N,) sample times, absolute epoch seconds, strictly increasing.
    t: np.ndarray
    joint_names: tuple[str, ...]
    #: (N, J) joint positions (radians or metres), columns as ``joint_names``.
    joint_positions: np.ndarray
    #: (N, 3) base pose x, y, theta in the map frame.
    base_poses: np.ndarray
    plan: tuple[PlanStep, ...] = ()
    objects: tuple[ObjectState, ...] = ()
    causal: tuple[CausalEvent, ...] = ()
    #: Empty for logs that do not name the navigation's targets.
    base_targets: tuple[BaseTarget, ...] = ()
    #: Warnings from reading (e.g. recovered from a truncated file).
    warnings: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        n = self.t.shape[0]
        if self.joint_positions.shape != (n, len(self.joint_names)):
            raise ValueError(
                f"joint_positions must be ({n}, {len(self.joint_names)}), got {self.joint_positions.shape}"
            )
        if self.base_poses.shape != (n, 3):
            raise ValueError(f"base_poses must be ({n}, 3), got {self.base_poses.shape}")
        for name in ("t", "joint_positions", "base_poses"):
            object.__setattr__(self, name, readonly(np.asarray(getattr(self, name), dtype=np.float64)))

    @property
    def n_samples(self) -> int:
        return int(self.t.shape[0])

    @property
    def t_start(self) -> float:
        return float(self.t[0]) if self.n_samples else self.meta.start_time

    @property
    def t_stop(self) -> float:
        return float(self.t[-1]) if self.n_samples else self.meta.start_time

    @property
    def duration_s(self) -> float:
        return self.t_stop - self.t_start

    def joint(self, name: str) -> np.ndarray:
        """The (N,) column of one joint."""
        from .errors import UnknownNameError

        if name not in self.joint_names:
            raise UnknownNameError("joint", name, self.joint_names)
        return self.joint_positions[:, self.joint_names.index(name)]

    def object_names(self) -> list[str]:
        """Names of the objects that occur in the episode, sorted."""
        return sorted({s.name for s in self.objects})
