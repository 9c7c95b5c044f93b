"""The episode's small values: metadata, plan steps, object states, causal events, base targets.

Plain frozen dataclasses, no numpy, so code that reads only these (the memory's store,
the ask command) does not pay for the arrays of :mod:`review_app.episode.model`. Times
are absolute epoch seconds (UTC); positions metres in the map frame.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["OUTCOMES", "BaseTarget", "CausalEvent", "EpisodeMeta", "ObjectState", "PlanStep"]

OUTCOMES = ("success", "failure", "aborted")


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
