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
from typing import Any

from review_app.errors import QueryError, UnknownNameError

__all__ = [
    "RECORD_TYPES",
    "ActionRecord",
    "EndEffectorRecord",
    "GraspRecord",
    "PlatformRecord",
    "Record",
    "record_from_dict",
    "record_to_dict",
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
    #: Length of the path the base drove (metres); None in records stored before schema 4.
    path_m: float | None = None
    #: Time the base spent driving (translating), seconds; None if unknown.
    moving_s: float | None = None
    #: Direction of the drive relative to the base's own heading while it drove
    #: (radians, 0 forwards, +pi/2 leftwards); None if it did not drive or is unknown.
    drive_direction_rad: float | None = None
    #: Net turn, signed (positive = left), unwrapped over the move; None if unknown.
    turn_rad: float | None = None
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
    #: Length of the path the TCP travelled in the world (metres); None in records stored before schema 4.
    path_m: float | None = None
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
    #: The TCP's world position when it happened (metres); None in records stored before schema 4.
    position_world: Point3D | None = None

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


def record_to_dict(r: Record) -> dict[str, Any]:
    """A record as a JSON-ready dict (``type`` first, tuples as lists)."""
    out: dict[str, Any] = {"type": r.type, "id": r.id, "episode_id": r.episode_id}
    if isinstance(r, GraspRecord):
        out.update(object=r.object, hand=r.hand, t_happen=r.t_happen)
        if r.position_world is not None:
            out["position_world"] = list(r.position_world)
        return out
    for key, value in vars(r).items():
        if key in out:
            continue
        out[key] = list(value) if isinstance(value, tuple) else value
    return out


def _optional(value: Any) -> float | None:
    return None if value is None else float(value)


def record_from_dict(d: dict[str, Any]) -> Record:
    """Inverse of :func:`record_to_dict`."""
    try:
        rtype = d["type"]
        common = {"episode_id": d.get("episode_id", ""), "id": int(d.get("id", 0))}
        if rtype == "action":
            return ActionRecord(
                name=d["name"],
                parameters=tuple(d["parameters"]),
                parameter_roles=tuple(d["parameter_roles"]),
                t_start=float(d["t_start"]),
                t_stop=float(d["t_stop"]),
                outcome=d.get("outcome", "success"),
                **common,
            )
        if rtype == "platform":
            return PlatformRecord(
                tuple(d["pose_start"]),
                tuple(d["pose_stop"]),
                float(d["t_start"]),
                float(d["t_stop"]),
                path_m=_optional(d.get("path_m")),
                moving_s=_optional(d.get("moving_s")),
                drive_direction_rad=_optional(d.get("drive_direction_rad")),
                turn_rad=_optional(d.get("turn_rad")),
                **common,
            )
        if rtype == "endEffector":
            return EndEffectorRecord(
                range=d["range"],
                hand=d["hand"],
                position_start_world=tuple(d["position_start_world"]),
                position_start_base=tuple(d["position_start_base"]),
                position_stop_world=tuple(d["position_stop_world"]),
                position_stop_base=tuple(d["position_stop_base"]),
                t_start=float(d["t_start"]),
                t_stop=float(d["t_stop"]),
                path_m=_optional(d.get("path_m")),
                **common,
            )
        if rtype in ("grasp", "release"):
            at = d.get("position_world")
            position = None if at is None else (float(at[0]), float(at[1]), float(at[2]))
            return GraspRecord(
                rtype, d["object"], float(d["t_happen"]), d.get("hand", ""), position_world=position, **common
            )
    except (KeyError, TypeError, ValueError) as exc:
        raise QueryError(f"not a record: {d!r} ({exc})") from None
    raise UnknownNameError("record type", str(d.get("type")), RECORD_TYPES)
