"""The paper's episodic-memory records (narration paper, section III.B), plus an id.

Record types: ``action``, ``platform``, ``endEffector``, ``grasp``, ``release``.
Times are absolute epoch seconds; positions metres; angles radians. The
segmenter (:mod:`review_app.memory.segment`) makes them, the memory
(:mod:`review_app.memory.store`) stores them, the narrator reads them.

``id`` is 0 until the memory stores the record; afterwards it is the row id,
unique within one memory file.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = [
    "RECORD_TYPES",
    "ActionRecord",
    "EndEffectorRecord",
    "GraspRecord",
    "PlatformRecord",
    "Record",
]

RECORD_TYPES = ("action", "platform", "endEffector", "grasp", "release")

Pose2D = tuple[float, float, float]
Point3D = tuple[float, float, float]


@dataclass(frozen=True)
class ActionRecord:
    """``<action, name, parameters, t_start, t_stop>``: one executed plan step."""

    name: str
    #: Parameter list, in plan order.
    parameters: tuple[str, ...]
    #: The look-up table's meaning of each parameter ("agent", "hand", "location", "object", ...).
    parameter_roles: tuple[str, ...]
    t_start: float
    t_stop: float
    outcome: str = "success"
    episode_id: str = ""
    id: int = 0
    type: str = field(default="action", init=False)

    def parameter(self, role: str) -> str | None:
        """The parameter with meaning ``role`` ("object", "hand", ...), or None."""
        for r, v in zip(self.parameter_roles, self.parameters, strict=False):
            if r == role:
                return v
        return None


@dataclass(frozen=True)
class PlatformRecord:
    """``<platform, pose_start, pose_stop, t_start, t_stop>``: one straight base move."""

    pose_start: Pose2D
    pose_stop: Pose2D
    t_start: float
    t_stop: float
    episode_id: str = ""
    id: int = 0
    type: str = field(default="platform", init=False)


@dataclass(frozen=True)
class EndEffectorRecord:
    """``<endEffector, range, hand, start/stop in world and arm base, t_start, t_stop>``."""

    #: Where the platform stood while the hand moved (nearest facility), "" if unknown.
    range: str
    hand: str
    position_start_world: Point3D
    position_start_base: Point3D
    position_stop_world: Point3D
    position_stop_base: Point3D
    t_start: float
    t_stop: float
    episode_id: str = ""
    id: int = 0
    type: str = field(default="endEffector", init=False)


@dataclass(frozen=True)
class GraspRecord:
    """``<grasp|release, object, t_happen>``; ``hand`` is kept too (the paper infers it)."""

    kind: str  # "grasp" or "release"
    #: Object name, or "unknown object" when no object was near the TCP.
    object: str
    t_happen: float
    hand: str = ""
    episode_id: str = ""
    id: int = 0

    @property
    def type(self) -> str:
        return self.kind

    @property
    def t_start(self) -> float:
        return self.t_happen

    @property
    def t_stop(self) -> float:
        return self.t_happen


Record = ActionRecord | PlatformRecord | EndEffectorRecord | GraspRecord
