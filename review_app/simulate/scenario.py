"""Scenario files: what to simulate, parsed and checked before anything moves.

A *scenario* (a TOML data file in ``scenes/scenarios/``) names a kitchen, a
start, a fixed start time and plan steps in the narration paper's action
domain (move, grasp, put-down, open, close, pour, shift-left, shift-right,
stir, wipe), optionally with failures to inject and a schedule of causal
events (CORTEX Table 2)::

    name = "green_cup"
    description = "one line for `review-app scenarios`"
    kitchen = "armar3"
    task = "bring the green cup to placesetting1"
    start_time = 2017-03-29T10:15:00Z     # the clock the episode starts on
    timezone = "Europe/Berlin"
    start = "sideboard2"                  # stand at a facility, or
    # start_pose = [1.5, 7.6, 180.0]      # x m, y m, theta deg (a free floor point)

    [[steps]]
    action = "move"
    to = "sink"
    [[steps]]
    action = "grasp"
    hand = "right"
    location = "sink"
    object = "greencup"

    [[failures]]          # optional: the 2nd step misses once, then succeeds
    step = 2
    kind = "miss"         # or "abort" with after_s = 12.0 (a move stops early)

    [[causal]]            # optional causal events
    event = "Robot.task = following"
    causes = ["Speech.command = follow"]
    step = 3              # anchored to step 3 (1-based) ...
    anchor = "start"      # ... its start (or "stop", the default)
    offset_s = 0.0        # or: t_s = 12.0 seconds after the episode starts

A ``wait`` step (``duration_s``) lets time pass without a plan step. The
``day`` scenario is a generator (:func:`~review_app.simulate.day.generate_day`):
hours of random but valid tasks in any kitchen.
"""

from __future__ import annotations

import datetime as _dt
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from review_app.domain import load_domain
from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir
from review_app.world import read_toml

__all__ = [
    "SIMULATED_ACTIONS",
    "CausalSpec",
    "FailureSpec",
    "Scenario",
    "ScenarioError",
    "StepSpec",
    "available_scenarios",
    "load_scenario",
    "scenario_dir",
]

#: The actions of the domain (``data/domain.toml``) whose motions the simulator can perform.
#: A step's fields are its action's parameter roles there; the agent is the robot, and a
#: move starts where the robot stands.
SIMULATED_ACTIONS = (
    "move",
    "grasp",
    "put-down",
    "open",
    "close",
    "pour",
    "stir",
    "wipe",
    "shift-left",
    "shift-right",
)
_PSEUDO_ACTIONS = ("wait",)
_FAILURE_KINDS = ("miss", "abort")


class ScenarioError(DataFileError):
    """A scenario file is malformed or asks for something the kitchen cannot do."""


@dataclass(frozen=True)
class StepSpec:
    """One plan step as the scenario states it."""

    action: str
    #: hand, location, object, to, from, target, as given.
    fields: dict[str, str] = field(default_factory=dict)
    #: Only for ``wait``: how long.
    duration_s: float = 0.0
    #: Steps of one task share a group (the day generator stops between groups).
    group: int = 0


@dataclass(frozen=True)
class FailureSpec:
    """A failure to inject: ``miss`` (a grasp misses, then a retry) or ``abort``."""

    step: int  # 0-based index into Scenario.steps
    kind: str
    attempts: int = 1
    after_s: float = 0.0


@dataclass(frozen=True)
class CausalSpec:
    """A causal event and when it happens (relative to a step or to the start)."""

    event: str
    causes: tuple[str, ...] = ()
    step: int | None = None  # 0-based
    anchor: str = "stop"
    offset_s: float = 0.0
    t_s: float | None = None


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario. Build with :func:`load_scenario` or :func:`generate_day`."""

    name: str
    description: str
    kitchen: str
    task: str
    start_time: float
    steps: tuple[StepSpec, ...]
    timezone: str = "UTC"
    start: str | None = None
    start_pose: tuple[float, float, float] | None = None
    failures: tuple[FailureSpec, ...] = ()
    causal: tuple[CausalSpec, ...] = ()
    #: Stop starting new task groups once this much time has passed (day generator).
    duration_s: float | None = None
    path: Path | None = None


def scenario_dir() -> Path:
    """The bundled scenario folder, ``scenes/scenarios/``."""
    return data_dir("scenes") / "scenarios"


def available_scenarios(folder: Path | None = None) -> dict[str, str]:
    """Scenario names and their one-line descriptions, sorted by name."""
    root = folder or scenario_dir()
    out = {}
    for p in sorted(root.glob("*.toml")):
        doc = read_toml(p)
        out[p.stem] = str(doc.get("description", "")).strip()
    return out


def _epoch(value: Any, where: str) -> float:
    if isinstance(value, _dt.datetime):
        if value.tzinfo is None:
            value = value.replace(tzinfo=_dt.UTC)
        return value.timestamp()
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    raise ScenarioError(f"{where}: 'start_time' must be a TOML date-time or epoch seconds, got {value!r}")


def _str_field(table: dict[str, Any], key: str, where: str, default: str | None = None) -> str:
    if key not in table:
        if default is not None:
            return default
        raise ScenarioError(f"{where}: missing field {key!r}")
    value = table[key]
    if not isinstance(value, str):
        raise ScenarioError(f"{where}: field {key!r} must be a string, got {value!r}")
    return value


def _number(table: dict[str, Any], key: str, where: str, default: float | None = None) -> float:
    if key not in table:
        if default is not None:
            return default
        raise ScenarioError(f"{where}: missing field {key!r}")
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ScenarioError(f"{where}: field {key!r} must be a number, got {value!r}")
    return float(value)


def _step_index(table: dict[str, Any], n_steps: int, where: str) -> int:
    value = table.get("step")
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= n_steps:
        raise ScenarioError(f"{where}: 'step' must be a step number 1..{n_steps}, got {value!r}")
    return value - 1


def parse_scenario(doc: dict[str, Any], *, name: str, path: Path | None = None) -> Scenario:
    """Build a :class:`Scenario` from a parsed TOML document (see the module docs)."""
    where = str(path) if path else f"scenario {name!r}"
    if doc.get("generator") is not None:
        raise ScenarioError(f"{where}: is a generator ({doc['generator']!r}); use generate_day()")
    raw_steps = doc.get("steps")
    if not isinstance(raw_steps, list) or not raw_steps:
        raise ScenarioError(f"{where}: needs at least one [[steps]] table")
    domain = load_domain()
    robot_roles = set(domain.roles_of_kind("agent"))
    steps = []
    for k, table in enumerate(raw_steps, start=1):
        swhere = f"{where}: step {k}"
        if not isinstance(table, dict):
            raise ScenarioError(f"{swhere}: must be a table")
        action = _str_field(table, "action", swhere)
        if action not in domain.actions and action not in _PSEUDO_ACTIONS:
            raise UnknownNameError("action", action, [*domain.names, *_PSEUDO_ACTIONS])
        if action not in SIMULATED_ACTIONS and action not in _PSEUDO_ACTIONS:
            raise ScenarioError(
                f"{swhere}: the simulator cannot perform {action!r} ({domain.path} has it); "
                f"it performs {', '.join((*SIMULATED_ACTIONS, *_PSEUDO_ACTIONS))}"
            )
        if action == "wait":
            duration = _number(table, "duration_s", swhere)
            if duration < 0:
                raise ScenarioError(f"{swhere}: 'duration_s' must not be negative")
            steps.append(StepSpec(action, {}, duration, int(table.get("group", k))))
            continue
        roles = domain.schema(action).parameters
        fields = {}
        for role in roles:
            if role in robot_roles or (action == "move" and role == "from"):
                if role in table:
                    fields[role] = _str_field(table, role, swhere)
                continue
            fields[role] = _str_field(table, role, swhere)
        unknown = sorted(set(table) - set(roles) - {"action", "group"})
        if unknown:
            raise ScenarioError(
                f"{swhere} ({action}): unknown field(s) {', '.join(unknown)}; "
                f"{action} takes {', '.join(r for r in roles if r not in robot_roles)}"
            )
        steps.append(StepSpec(action, fields, 0.0, int(table.get("group", k))))
    failures = []
    for table in doc.get("failures", []):
        fwhere = f"{where}: [[failures]]"
        idx = _step_index(table, len(steps), fwhere)
        kind = _str_field(table, "kind", fwhere, "miss")
        if kind not in _FAILURE_KINDS:
            raise UnknownNameError("failure kind", kind, _FAILURE_KINDS)
        wanted = {"miss": "grasp", "abort": "move"}[kind]
        if steps[idx].action != wanted:
            raise ScenarioError(
                f"{fwhere}: a {kind!r} failure needs a {wanted} step, step {idx + 1} is {steps[idx].action}"
            )
        attempts = int(_number(table, "attempts", fwhere, 1))
        after = _number(table, "after_s", fwhere, 0.0 if kind == "miss" else None)
        failures.append(FailureSpec(idx, kind, max(1, attempts), after))
    causal = []
    for table in doc.get("causal", []):
        cwhere = f"{where}: [[causal]]"
        event = _str_field(table, "event", cwhere)
        causes = table.get("causes", [])
        if not isinstance(causes, list) or not all(isinstance(c, str) for c in causes):
            raise ScenarioError(f"{cwhere} {event!r}: 'causes' must be a list of strings")
        if "t_s" in table:
            causal.append(CausalSpec(event, tuple(causes), t_s=_number(table, "t_s", cwhere)))
            continue
        idx = _step_index(table, len(steps), f"{cwhere} {event!r}")
        anchor = _str_field(table, "anchor", cwhere, "stop")
        if anchor not in ("start", "stop"):
            raise ScenarioError(f"{cwhere} {event!r}: 'anchor' must be 'start' or 'stop', got {anchor!r}")
        causal.append(CausalSpec(event, tuple(causes), idx, anchor, _number(table, "offset_s", cwhere, 0.0)))
    start = doc.get("start")
    start_pose = None
    if "start_pose" in doc:
        sp = doc["start_pose"]
        if not isinstance(sp, list) or len(sp) != 3 or not all(isinstance(v, int | float) for v in sp):
            raise ScenarioError(f"{where}: 'start_pose' must be [x_m, y_m, theta_deg], got {sp!r}")
        start_pose = (float(sp[0]), float(sp[1]), math.radians(float(sp[2])))
    if start is None and start_pose is None:
        raise ScenarioError(f"{where}: needs 'start' (a facility) or 'start_pose' ([x_m, y_m, theta_deg])")
    return Scenario(
        name=str(doc.get("name", name)),
        description=str(doc.get("description", "")).strip(),
        kitchen=_str_field(doc, "kitchen", where),
        task=str(doc.get("task", "")),
        start_time=_epoch(doc.get("start_time", 0.0), where),
        timezone=str(doc.get("timezone", "UTC")),
        start=str(start) if start is not None else None,
        start_pose=start_pose,
        steps=tuple(steps),
        failures=tuple(failures),
        causal=tuple(causal),
        path=path,
    )


def _scenario_path(scenario: str | Path) -> Path:
    path = Path(scenario)
    if path.suffix == ".toml" or path.is_file():
        if not path.is_file():
            raise ScenarioError(f"scenario file not found: {path}")
        return path
    candidate = scenario_dir() / f"{scenario}.toml"
    if not candidate.is_file():
        raise UnknownNameError("scenario", str(scenario), list(available_scenarios()))
    return candidate


def load_scenario(scenario: str | Path) -> Scenario:
    """Load a bundled scenario by name, or a scenario file by path."""
    path = _scenario_path(scenario)
    return parse_scenario(read_toml(path), name=path.stem, path=path)
