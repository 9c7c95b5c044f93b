"""A kinematic kitchen-task simulator: runs a symbolic plan with the real robot model.

A *scenario* (:mod:`review_app.simulate.scenario`) names a kitchen, a start,
a fixed start time and plan steps in the narration paper's action domain,
optionally with failures to inject and a schedule of causal events.
:func:`simulate` executes it and returns an
:class:`~review_app.episode.model.Episode` logged the way a robot logs:

- joints at 100 Hz (``robot.required_joints``; mimic joints are left to readers),
- the base pose at 100 Hz, moving along collision-free straight segments found
  by :class:`~review_app.simulate.planner.BasePlanner`, rotate-then-drive with
  trapezoidal velocity profiles; every change of the current straight-line
  target is a :class:`~review_app.episode.model.BaseTarget` (the segmenter's ground truth),
- arm motions solved by inverse kinematics at keyframes (approach, pre-grasp,
  grasp, lift, carry, place, retreat) and interpolated in joint space with
  quintic (minimum-jerk) profiles, so joint limits hold between keyframes too,
- the gripper opening before an approach, closing to the object's width on a
  grasp (fully, on nothing, when a grasp fails) and opening on release; the
  head looks at what the hands work on; the torso stays at a fixed height,
- object states: one instance per object at the start, one at every grasp and
  release, and 10 Hz while held (``held_by`` = the hand; the object sits at the TCP),
- plan steps with their real start, stop and outcome, and the causal events.

Grasp and release ground truth: the times where an object's ``held_by``
changes. A grasp happens when the gripper finishes closing; a release when it
starts opening.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from review_app.domain import load_domain
from review_app.episode import BaseTarget, CausalEvent, Episode, EpisodeMeta, ObjectState, PlanStep
from review_app.errors import ReviewAppError, UnknownNameError
from review_app.robot import Robot, UnreachableError, default_robot_path
from review_app.world import Kitchen, load_kitchen, read_toml

from .body import GRIPPER_MAX_OPENING_M, _arm_angles, _default_robot, _planner_for, _shared
from .day import generate_day
from .places import (
    _REACH_M,
    _STANDOFF_DOOR,
    _STANDOFF_REACH,
    _door_angles,
    _door_point,
    _free_place,
    _width,
)
from .planner import NoPathError, StandPose
from .profiles import (
    _DT,
    SAMPLE_RATE_HZ,
    _BaseMove,
    _Key,
    _sample_base,
    _sample_joints,
    _trapezoid,
    _trapezoid_s,
    _wrap,
)
from .scenario import (
    Scenario,
    ScenarioError,
    StepSpec,
    _scenario_path,
    parse_scenario,
)

__all__ = [
    "simulate",
    "simulate_scenario",
]

OBJECT_RATE_HZ = 10
_OBJ_EVERY = SAMPLE_RATE_HZ // OBJECT_RATE_HZ

# Motion limits (SI). Seeds scale them a little so runs differ.
_BASE_SPEED = 0.5
_BASE_ACCEL = 0.5
_DOCK_SPEED = 0.2
_TURN_SPEED = 1.0
_TURN_ACCEL = 1.5
_JOINT_SPEED = 1.0  # rad/s peak of a minimum-jerk joint move
_GRIPPER_S = 0.25


# ============================================================== the executor
@dataclass
class _Obj:
    name: str
    position: np.ndarray
    facility: str
    held_by: str = ""


@dataclass
class _Contact:
    """An interval where an object moves with a TCP: ``held`` or ``pushed``."""

    obj: str
    hand: str
    mode: str
    t0: int
    t1: int | None
    offset: np.ndarray
    facility: str = ""


class _Run:
    """Executes one scenario, accumulating keyframes and events; :meth:`episode` samples them."""

    def __init__(self, scenario: Scenario, robot: Robot, kitchen: Kitchen, seed: int) -> None:
        self.scenario = scenario
        self.robot = robot
        self.kitchen = kitchen
        self.rng = np.random.default_rng(seed)
        self.shared = _shared(robot)
        self.names = robot.required_joints
        self.col = {n: i for i, n in enumerate(self.names)}
        try:
            self.planner = _planner_for(kitchen, self.shared)
        except NoPathError as exc:
            raise ScenarioError(str(exc)) from None
        self.agent = robot.name
        self.tick = 0
        self.q = self.shared.rest.copy()
        self.keys: list[_Key] = [_Key(0, self.q.copy())]
        self.base_moves: list[_BaseMove] = []
        self.targets: list[tuple[int, float, float, float]] = []
        self.plan: list[tuple[str, tuple[str, ...], int, int, str]] = []
        self.contacts: list[_Contact] = []
        self.step_spans: dict[int, tuple[int, int]] = {}
        self.doors_open: set[str] = set()
        self.objects = {
            name: _Obj(name, np.array(spec.position, dtype=float), spec.facility)
            for name, spec in kitchen.objects.items()
        }
        self.failures = {f.step: f for f in scenario.failures}
        self._stands: dict[int, StandPose] = {}
        self._places: dict[int, np.ndarray] = {}
        self._tried_places: dict[int, list[np.ndarray]] = {}
        self.step_index = -1
        self.speed = 1.0
        self.gaze: np.ndarray | None = None
        # Where the run starts.
        self.stand: StandPose | None = None
        if scenario.start_pose is not None:
            x, y, theta = scenario.start_pose
            if not self.planner.is_free(x, y):
                raise ScenarioError(
                    f"{self._where()}: start_pose ({x:.2f}, {y:.2f}) m is too close to a facility or wall "
                    f"(keep {self.planner.radius} m clear)"
                )
            self.pose = np.array([x, y, float(_wrap(theta))])
            self.location = self._nearest_facility(x, y)
        else:
            assert scenario.start is not None
            self.stand = self._stand(scenario.start, None, None, self._idle_standoff(scenario.start))
            self.pose = np.array(self.stand.pose)
            self.location = scenario.start
        self.docked = scenario.start_pose is None
        self._start_pose = tuple(float(v) for v in self.pose)

    # ------------------------------------------------------------ helpers
    def _where(self) -> str:
        src = str(self.scenario.path) if self.scenario.path else f"scenario {self.scenario.name!r}"
        if self.step_index >= 0:
            step = self.scenario.steps[self.step_index]
            return f"{src}: step {self.step_index + 1} ({step.action})"
        return src

    def _fail(self, message: str) -> ScenarioError:
        return ScenarioError(f"{self._where()}: {message}")

    def _nearest_facility(self, x: float, y: float) -> str:
        return min(self.kitchen.facilities.values(), key=lambda f: math.dist(f.center, (x, y))).name

    def _heading(self) -> np.ndarray:
        return np.array([math.cos(self.pose[2]), math.sin(self.pose[2])])

    def _left(self, theta: float) -> np.ndarray:
        return np.array([-math.sin(theta), math.cos(theta)])

    def _stand(
        self, facility: str, target: np.ndarray | None, hand: str | None, standoff: float
    ) -> StandPose:
        """A stand pose at ``facility`` lining the ``hand``'s shoulder up with ``target``."""
        f = self.kitchen.facility(facility)
        theta = f.front + math.pi
        align = None
        if target is not None and standoff == _STANDOFF_REACH:
            # Stand back from things near the front edge: the arm needs room to fold.
            normal = np.array([math.cos(f.front), math.sin(f.front)])
            corners = np.array(f.footprint())
            face = float(((corners - np.array(f.center)) @ normal).max())
            depth = face - float((np.asarray(target[:2]) - np.array(f.center)) @ normal)
            standoff = max(standoff, _REACH_M - depth)
        if target is not None:
            align = np.asarray(target[:2], dtype=float)
            if hand is not None:
                align = align - self._left(theta) * self.shared.shoulder_y[hand]
            jitter = float(self.rng.uniform(-0.02, 0.02))
            align = align + self._left(theta) * jitter
        try:
            return self.planner.stand_pose(
                facility, None if align is None else (float(align[0]), float(align[1])), standoff=standoff
            )
        except NoPathError as exc:
            raise self._fail(str(exc)) from None

    def _config(self, q: np.ndarray | None = None) -> np.ndarray:
        values = self.q if q is None else q
        return self.robot.configuration(dict(zip(self.names, values, strict=True)), tuple(self.pose))  # type: ignore[arg-type]

    # ------------------------------------------------------------ joint track
    def _hold(self) -> None:
        if self.keys[-1].tick < self.tick:
            self.keys.append(_Key(self.tick, self.q.copy()))

    def _joint_move(
        self, q_new: np.ndarray, *, min_s: float = 0.5, through: bool = False, speed: float = 1.0
    ) -> None:
        """Move all joints to ``q_new`` with a minimum-jerk profile."""
        self._hold()
        change = np.abs(q_new - self.q)
        change[[c for c in self.shared.head_columns if c >= 0]] = 0.0  # the head keeps up with the arm
        delta = float(change.max())
        duration = max(min_s, 1.875 * delta / (_JOINT_SPEED * speed * self.speed))
        n = max(1, int(round(duration / _DT)))
        self.tick += n
        self.q = np.array(q_new, dtype=float)
        self.keys.append(_Key(self.tick, self.q.copy(), through))

    def _arm_to(self, hand: str, angles: np.ndarray, *, look: bool = True, **kw: Any) -> None:
        q_new = self.q.copy()
        q_new[self.shared.arm_columns[hand]] = angles
        pan, tilt = self.shared.head_columns
        if pan >= 0 and tilt >= 0:
            if look and self.gaze is not None:
                q_new[pan], q_new[tilt] = self._look_at(self.gaze)
            else:
                q_new[pan], q_new[tilt] = self.shared.rest[pan], self.shared.rest[tilt]
        self._joint_move(q_new, **kw)

    def _rest(self, hand: str) -> None:
        self._arm_to(hand, self.shared.rest[self.shared.arm_columns[hand]], min_s=0.8, look=False)

    def _look_at(self, point: np.ndarray) -> tuple[float, float]:
        """Head pan and tilt (within limits) that point the head at world ``point``."""
        x, y, theta = self.pose
        c, s = math.cos(theta), math.sin(theta)
        dx, dy = point[0] - x, point[1] - y
        bx, by = c * dx + s * dy, -s * dx + c * dy
        ox, oy, oz = self.shared.head_origin
        pan = math.atan2(by - oy, bx - ox)
        tilt = math.atan2(oz - point[2], math.hypot(bx - ox, by - oy))
        names = self.names
        pan_col, tilt_col = self.shared.head_columns
        lo, hi = self.robot.joint_limits(names[pan_col])
        pan = float(np.clip(pan, lo, hi))
        lo, hi = self.robot.joint_limits(names[tilt_col])
        return pan, float(np.clip(tilt, lo, hi))

    def _gaze_for(self, index: int, step: StepSpec) -> np.ndarray | None:
        """What the head looks at during step ``index``: the object, place, handle or surface."""
        f = step.fields
        try:
            if step.action in ("grasp", "shift-left", "shift-right"):
                return self._object(f["object"]).position.copy()
            if step.action in ("pour", "stir"):
                return self._object(f["target"]).position.copy()
            if step.action == "put-down":
                return self._place_point(index, f["location"], f["object"]).copy()
            if step.action in ("open", "close"):
                return _door_point(self.kitchen, f["location"], 0.0)[0]
            if step.action == "wipe":
                fac = self.kitchen.facility(f["location"])
                return np.array([fac.center[0], fac.center[1], fac.height])
        except ReviewAppError:
            return None  # the step itself reports what is wrong
        return None

    def _gripper(self, hand: str, value: float) -> None:
        col = self.shared.gripper_column[hand]
        if abs(self.q[col] - value) < 1e-9:
            return
        q_new = self.q.copy()
        q_new[col] = value
        self._joint_move(q_new, min_s=_GRIPPER_S * self.speed, speed=4.0)

    def _gripper_limits(self, hand: str) -> tuple[float, float]:
        return self.robot.joint_limits(self.robot.hand(hand).gripper_joint)

    def _gripper_for_width(self, hand: str, width_m: float) -> float:
        lo, hi = self._gripper_limits(hand)
        return lo + (hi - lo) * float(np.clip(width_m / GRIPPER_MAX_OPENING_M, 0.05, 1.0))

    def _wait(self, seconds: float) -> None:
        self._hold()
        self.tick += max(0, int(round(seconds / _DT)))

    def _ik(
        self,
        hand: str,
        position: np.ndarray,
        approach: np.ndarray,
        what: str,
        pitches: tuple[float, ...] | None = None,
        seed: np.ndarray | None = None,
    ) -> np.ndarray:
        """Arm angles putting ``hand``'s TCP at ``position``, seeded from ``seed`` (default: now)."""
        solver = self.shared.ik[hand]
        kw: dict[str, Any] = {"what": what}
        if pitches is not None:
            kw["pitches_rad"] = pitches
        q_seed = self.q.copy()
        if seed is not None:
            q_seed[self.shared.arm_columns[hand]] = seed
        config = self._config(q_seed)
        try:
            result = solver.reach(config, np.asarray(position, dtype=float), approach, **kw)
        except UnreachableError as exc:
            if pitches is None:
                raise self._fail(f"{exc} from {self.location}") from None
            try:  # the wanted pitch does not work here: any pitch will do
                result = solver.reach(config, np.asarray(position, dtype=float), approach, what=what)
            except UnreachableError:
                raise self._fail(f"{exc} from {self.location}") from None
        self._last_pitch = result.pitch_rad
        return _arm_angles(self.robot, solver, result.q, q_seed[self.shared.arm_columns[hand]])

    # ------------------------------------------------------------- base track
    def _target(self, x: float, y: float, theta: float) -> None:
        self.targets.append((self.tick, float(x), float(y), float(_wrap(theta))))

    def _turn(self, theta: float) -> None:
        start = tuple(self.pose)
        delta = float(_wrap(theta - self.pose[2]))
        if abs(delta) < 1e-4:
            self.pose[2] = float(_wrap(theta))
            return
        speed = _TURN_SPEED * self.speed
        duration, peak = _trapezoid(abs(delta), speed, _TURN_ACCEL)
        n = max(1, int(math.ceil(duration / _DT)))
        end = (start[0], start[1], start[2] + delta)
        self.base_moves.append(_BaseMove(self.tick, n, "turn", start, end, abs(delta), peak, _TURN_ACCEL))  # type: ignore[arg-type]
        self.tick += n
        self.pose = np.array([end[0], end[1], float(_wrap(end[2]))])

    def _drive(self, x: float, y: float, *, speed: float = _BASE_SPEED) -> None:
        start = tuple(self.pose)
        dist = math.dist(start[:2], (x, y))
        if dist < 1e-4:
            return
        duration, peak = _trapezoid(dist, speed * self.speed, _BASE_ACCEL)
        n = max(1, int(math.ceil(duration / _DT)))
        end = (x, y, start[2])
        self.base_moves.append(_BaseMove(self.tick, n, "drive", start, end, dist, peak, _BASE_ACCEL))  # type: ignore[arg-type]
        self.tick += n
        self.pose = np.array([x, y, self.pose[2]])

    def _segment(
        self,
        x: float,
        y: float,
        theta_end: float | None = None,
        *,
        speed: float = _BASE_SPEED,
        reverse: bool = False,
    ) -> None:
        """One straight-line target: turn towards it (unless reversing), drive, then turn to ``theta_end``."""
        if math.dist(self.pose[:2], (x, y)) < 1e-3 and (
            theta_end is None or abs(_wrap(theta_end - self.pose[2])) < 1e-3
        ):
            return
        heading = math.atan2(y - self.pose[1], x - self.pose[0])
        if reverse:
            heading = float(self.pose[2])
        self._hold()
        self._target(x, y, heading if theta_end is None else theta_end)
        if math.dist(self.pose[:2], (x, y)) >= 1e-3 and not reverse:
            self._turn(heading)
        self._drive(x, y, speed=speed)
        if theta_end is not None:
            self._turn(theta_end)

    def _undock(self) -> None:
        if self.docked and self.stand is not None:
            ax, ay = self.stand.approach
            self._segment(ax, ay, speed=_DOCK_SPEED, reverse=True)
        self.docked = False
        self.stand = None

    def _go(self, stand: StandPose) -> None:
        """Drive from wherever the base is to ``stand`` (undock, plan, dock)."""
        if self.docked and self.stand is not None and self.stand.facility == stand.facility:
            if self._reposition(stand):
                return
        self._undock()
        try:
            path = self.planner.plan(tuple(self.pose[:2]), stand.approach)  # type: ignore[arg-type]
        except NoPathError as exc:
            raise self._fail(str(exc)) from None
        for x, y in path[1:]:
            self._segment(x, y, speed=_BASE_SPEED)
        px, py, pth = stand.pose
        self._segment(px, py, pth, speed=_DOCK_SPEED)
        self.docked = True
        self.stand = stand
        self.location = stand.facility

    def _reposition(self, stand: StandPose) -> bool:
        """Slide along a facility to a new stand pose in one straight line, if that is clear."""
        px, py, pth = stand.pose
        if math.dist(self.pose[:2], (px, py)) < 0.02 and abs(_wrap(pth - self.pose[2])) < 0.02:
            self.stand = stand
            return True
        if abs(_wrap(pth - self.pose[2])) > 1e-3:
            return False
        n = max(2, int(math.dist(self.pose[:2], (px, py)) / 0.02) + 1)
        for s in np.linspace(0.0, 1.0, n):
            p = self.pose + s * (np.array(stand.pose) - self.pose)
            if (
                self.planner.base_overlaps(p)
                or not self.planner.base_in_floor(p)
                or self.planner.arms_inside(p, skip=stand.facility)
            ):
                return False
        self._hold()
        self._target(px, py, pth)
        self._drive(px, py, speed=_DOCK_SPEED)
        self.stand = stand
        return True

    # ---------------------------------------------------------- world state
    def _object(self, name: str) -> _Obj:
        if name not in self.objects:
            raise UnknownNameError("object", name, list(self.objects))
        return self.objects[name]

    def _check_hand(self, hand: str) -> None:
        if hand not in self.robot.hands:
            raise UnknownNameError("hand", hand, list(self.robot.hands))

    def _held(self, hand: str) -> str | None:
        for c in self.contacts:
            if c.hand == hand and c.mode == "held" and c.t1 is None:
                return c.obj
        return None

    def _check_at(self, location: str) -> None:
        self.kitchen.facility(location)
        if self.location != location or not self.docked:
            where = f"at {self.location}" if self.docked else "not standing at a facility"
            raise self._fail(
                f"works at {location!r} but the robot is {where}; add a move step to {location!r}"
            )

    def _check_reachable_inside(self, location: str) -> None:
        f = self.kitchen.facility(location)
        if f.container and location not in self.doors_open:
            raise self._fail(f"{location!r} is closed; add an open step first")

    def _place_point(
        self, index: int, facility: str, obj: str, *, near: np.ndarray | None = None, redo: bool = False
    ) -> np.ndarray:
        """Where ``obj`` goes on ``facility`` for step ``index`` (chosen once, free of other objects).

        With ``near`` (a floor point), a fresh free point as close to it as
        possible, for when the first choice turned out out of reach.
        """
        if index in self._places and not redo:
            return self._places[index]
        others = [
            (o.name, o.position)
            for o in self.objects.values()
            if o.facility == facility and o.name != obj and not o.held_by
        ]
        point = _free_place(
            self.kitchen,
            self.planner,
            self.shared,
            self.robot.hands,
            self.rng,
            facility,
            obj,
            others,
            near=near,
            tried=self._tried_places.setdefault(index, []),
        )
        if point is None:
            raise self._fail(f"no free room on {facility!r} to put {obj!r} down")
        self._places[index] = point
        return point

    # ---------------------------------------------------------- stand lookup
    def _stand_for(self, index: int) -> StandPose | None:
        """The stand pose step ``index`` works from (chosen once per step)."""
        if index in self._stands:
            return self._stands[index]
        step = self.scenario.steps[index]
        fields = step.fields
        if step.action in ("move", "wait"):
            return None
        location = fields["location"]
        hand = fields["hand"]
        self._check_hand(hand)
        target: np.ndarray | None
        standoff = _STANDOFF_REACH
        if step.action in ("grasp", "shift-left", "shift-right"):
            target = self._object(fields["object"]).position
        elif step.action == "put-down":
            target = self._place_point(index, location, fields["object"])
        elif step.action in ("pour", "stir"):
            target = self._object(fields["target"]).position
        elif step.action in ("open", "close"):
            target, _ = _door_point(self.kitchen, location, _door_angles(self.kitchen, location)[2] / 2)
            standoff = _STANDOFF_DOOR
        else:  # wipe: the middle of the front
            f = self.kitchen.facility(location)
            target = np.array([*f.center, 0.0])
            hand = None  # type: ignore[assignment]
        stand = self._stand(location, target, hand, standoff)
        self._stands[index] = stand
        return stand

    def _stand_after_move(self, index: int, to: str) -> StandPose:
        """Where a move to ``to`` should end: lined up for the next step that works there."""
        for k in range(index + 1, len(self.scenario.steps)):
            step = self.scenario.steps[k]
            if step.action == "wait":
                continue
            if step.action == "move":
                break
            if step.fields.get("location") == to:
                stand = self._stand_for(k)
                if stand is not None:
                    return stand
            break
        return self._stand(to, None, None, self._idle_standoff(to))

    def _idle_standoff(self, facility: str) -> float:
        """Standoff with nothing to do there: back from closed doors, so the carried hand stays outside."""
        return _STANDOFF_DOOR if self.kitchen.facility(facility).container else _STANDOFF_REACH

    def _ensure_stand(self, index: int) -> None:
        stand = self._stand_for(index)
        if stand is not None and self.stand is not None and stand.pose != self.stand.pose:
            self._go(stand)

    # -------------------------------------------------------------- actions
    def run(self, progress: Callable[[float], None] | None = None) -> None:
        """Execute every step; ``progress`` gets the episode seconds simulated so far."""
        for index, step in enumerate(self.scenario.steps):
            if (
                self.scenario.duration_s is not None
                and self.tick * _DT >= self.scenario.duration_s
                and (index == 0 or step.group != self.scenario.steps[index - 1].group)
            ):
                break
            self.step_index = index
            self.speed = float(self.rng.uniform(0.9, 1.1))
            self._hold()
            t0 = self.tick
            self.gaze = self._gaze_for(index, step)
            getattr(self, "_do_" + step.action.replace("-", "_"))(index, step)
            self.gaze = None
            self._hold()
            self.step_spans[index] = (t0, self.tick)
            if progress is not None:
                progress(self.tick * _DT)
        self.step_index = -1
        if self.scenario.duration_s is not None and self.tick * _DT < self.scenario.duration_s:
            self._wait(self.scenario.duration_s - self.tick * _DT)
        self._wait(1.0)

    def _params(self, step: StepSpec, **extra: str) -> tuple[str, ...]:
        values = {"agent": self.agent, **step.fields, **extra}
        return tuple(values[r] for r in load_domain().schema(step.action).parameters)

    def _log(self, step: StepSpec, t0: int, outcome: str = "success", **extra: str) -> None:
        self._hold()
        t1 = max(self.tick, t0 + 1)
        self.tick = t1
        self.plan.append((step.action, self._params(step, **extra), t0, t1, outcome))

    def _do_wait(self, index: int, step: StepSpec) -> None:
        self._wait(step.duration_s)

    def _do_move(self, index: int, step: StepSpec) -> None:
        to = step.fields["to"]
        self.kitchen.facility(to)
        given_from = step.fields.get("from")
        if given_from is not None and given_from != self.location:
            raise self._fail(f"'from' is {given_from!r} but the robot is at {self.location!r}")
        origin = self.location
        stand = self._stand_after_move(index, to)
        t0 = self.tick
        n_moves = len(self.base_moves)
        self._go(stand)
        failure = self.failures.get(index)
        outcome = "success"
        if failure is not None and failure.kind == "abort":
            t_abort = t0 + int(round(failure.after_s / _DT))
            if t_abort < self.tick:
                self._abort_base(t_abort, n_moves)
                outcome = "aborted"
        self._log(step, t0, outcome, **{"from": origin})

    def _abort_base(self, t_abort: int, n_moves: int) -> None:
        """Cut the current move's base motion at ``t_abort``: brake to a stop, drop the rest.

        A drive in its speed-up or cruise phase brakes at the same deceleration
        (the profile up to ``t_abort`` is unchanged); a turn, or a drive already
        braking, completes.
        """
        kept = [m for m in self.base_moves[n_moves:] if m.t0 <= t_abort]
        if kept and kept[-1].t0 + kept[-1].n > t_abort and kept[-1].kind == "drive":
            m = kept[-1]
            t_rel = (t_abort - m.t0) * _DT
            total = _trapezoid(m.distance, m.peak, m.accel)[0]
            t_acc = m.peak / m.accel
            if t_rel < total - t_acc:
                v_now = min(m.accel * t_rel, m.peak)
                s_now = float(_trapezoid_s(np.array([t_rel]), m.distance, m.peak, m.accel)[0])
                stop = min(m.distance, s_now + v_now * v_now / (2 * m.accel))
                frac = stop / m.distance
                end = (
                    m.start[0] + frac * (m.end[0] - m.start[0]),
                    m.start[1] + frac * (m.end[1] - m.start[1]),
                    m.start[2],
                )
                duration, peak = _trapezoid(stop, m.peak, m.accel)
                kept[-1] = _BaseMove(
                    m.t0, max(1, int(math.ceil(duration / _DT))), "drive", m.start, end, stop, peak, m.accel
                )
        del self.base_moves[n_moves:]
        self.base_moves.extend(kept)
        if kept:
            last = kept[-1]
            self.pose = np.array([last.end[0], last.end[1], float(_wrap(last.end[2]))])
            self.tick = max(t_abort, last.t0 + last.n)
        else:
            self.tick = t_abort
        self.targets = [t for t in self.targets if t[0] <= t_abort]
        self.keys = [k for k in self.keys if k.tick <= self.tick]
        self.targets.append((t_abort, float(self.pose[0]), float(self.pose[1]), float(self.pose[2])))
        self.docked = False
        self.stand = None
        self.location = self._nearest_facility(*self.pose[:2])

    def _do_grasp(self, index: int, step: StepSpec) -> None:
        hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
        self._check_hand(hand)
        obj = self._object(name)
        if obj.held_by:
            raise self._fail(f"{name!r} is already in the {obj.held_by} hand")
        if obj.facility != location:
            raise self._fail(f"{name!r} is on {obj.facility!r}, not {location!r}")
        if self._held(hand):
            raise self._fail(f"the {hand} hand already holds {self._held(hand)!r}")
        self._check_at(location)
        self._check_reachable_inside(location)
        t_first = self.tick
        self._ensure_stand(index)
        failure = self.failures.get(index)
        misses = failure.attempts if failure is not None and failure.kind == "miss" else 0
        approach = self._heading()
        lo, hi = self._gripper_limits(hand)
        spec = self.kitchen.objects[name]
        for attempt in range(misses + 1):
            t0 = t_first if attempt == 0 else self.tick
            miss = attempt < misses
            p = obj.position.copy()
            if miss:  # the object was perceived a little off to one side
                side = self._left(float(self.pose[2])) * float(self.rng.choice([-1.0, 1.0]))
                p[:2] += side * (_width(spec.size) / 2 + 0.03)
            q_grasp = self._ik(hand, p, approach, f"{name} on {location}")
            pitch = (self._last_pitch,)
            q_pre = self._ik(
                hand, p - np.r_[approach * 0.08, 0.0], approach, f"the pre-grasp of {name}", pitch, q_grasp
            )
            q_app = self._ik(
                hand, p - np.r_[approach * 0.15, -0.05], approach, f"the approach to {name}", pitch, q_pre
            )
            self._gripper(hand, hi)
            self._arm_to(hand, q_app, min_s=1.0)
            self._arm_to(hand, q_pre, min_s=0.8)
            self._arm_to(hand, q_grasp, min_s=1.0, speed=0.5)
            if miss:
                self._gripper(hand, lo)
                self._wait(0.3)
                self._gripper(hand, hi)
                self._arm_to(hand, q_pre, min_s=0.8)
                self._rest(hand)
                self._log(step, t0, "failure")
                self._wait(float(self.rng.uniform(0.5, 1.5)))
                continue
            self._gripper(hand, self._gripper_for_width(hand, _width(spec.size)))
            self.contacts.append(_Contact(name, hand, "held", self.tick, None, np.zeros(3)))
            obj.held_by, obj.facility = hand, ""
            q_lift = self._ik(
                hand, p + np.array([0.0, 0.0, 0.10]), approach, f"lifting {name}", pitch, q_grasp
            )
            self._arm_to(hand, q_lift, min_s=0.8, speed=0.6)
            self._rest(hand)
            self._log(step, t0)

    def _release(self, hand: str, name: str, facility: str, position: np.ndarray) -> None:
        for c in self.contacts:
            if c.hand == hand and c.obj == name and c.t1 is None:
                c.t1 = self.tick
                c.facility = facility
        obj = self.objects[name]
        obj.held_by, obj.facility, obj.position = "", facility, np.array(position, dtype=float)

    def _check_holding(self, hand: str, name: str) -> None:
        self._check_hand(hand)
        self._object(name)
        if self._held(hand) != name:
            held = self._held(hand)
            raise self._fail(
                f"the {hand} hand holds {held!r}, not {name!r}" if held else f"the {hand} hand holds nothing"
            )

    def _do_put_down(self, index: int, step: StepSpec) -> None:
        hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
        self._check_holding(hand, name)
        self._check_at(location)
        self._check_reachable_inside(location)
        t0 = self.tick
        self._ensure_stand(index)
        p = self._place_point(index, location, name)
        approach = self._heading()
        shoulder = self.pose[:2] + self._left(float(self.pose[2])) * self.shared.shoulder_y[hand]
        comfortable = shoulder + approach * 0.6
        for attempt in range(8):
            try:
                q_place = self._ik(hand, p, approach, f"the place for {name} on {location}")
                break
            except ScenarioError:
                if attempt == 7:
                    raise
                p = self._place_point(index, location, name, near=comfortable, redo=True)
        pitch = (self._last_pitch,)
        q_above = self._ik(
            hand, p + np.array([0.0, 0.0, 0.10]), approach, f"above the place on {location}", pitch, q_place
        )
        q_back = self._ik(
            hand, p - np.r_[approach * 0.04, -0.10], approach, f"the retreat from {location}", pitch, q_place
        )
        self._arm_to(hand, q_above, min_s=1.0)
        self._arm_to(hand, q_place, min_s=1.0, speed=0.5)
        self._release(hand, name, location, p)
        self._gripper(hand, self._gripper_limits(hand)[1])
        self._arm_to(hand, q_back, min_s=0.8)
        self._rest(hand)
        self._log(step, t0)

    def _do_open(self, index: int, step: StepSpec, *, closing: bool = False) -> None:
        hand, location = step.fields["hand"], step.fields["location"]
        self._check_hand(hand)
        f = self.kitchen.facility(location)
        if not f.container:
            raise self._fail(f"{location!r} has no door to {step.action} (it is not a container)")
        if self._held(hand):
            raise self._fail(f"the {hand} hand holds {self._held(hand)!r}; {step.action} needs a free hand")
        if closing != (location in self.doors_open):
            raise self._fail(f"{location!r} is already {'closed' if closing else 'open'}")
        self._check_at(location)
        t0 = self.tick
        self._ensure_stand(index)
        angles = _door_angles(self.kitchen, location)
        if closing:
            angles.reverse()
        points = [_door_point(self.kitchen, location, a) for a in angles]
        qs: list[np.ndarray] = []
        for k, (p, inward) in enumerate(points):
            qs.append(
                self._ik(
                    hand,
                    p,
                    inward,
                    f"the {location} handle",
                    None if k == 0 else (self._last_pitch,),
                    qs[-1] if qs else None,
                )
            )
        first_p, first_in = points[0]
        q_pre = self._ik(
            hand,
            first_p - np.r_[first_in * (0.04 if closing else 0.10), -0.04],
            first_in,
            f"in front of the {location} handle",
            None,
            qs[0],
        )
        last_p, last_in = points[-1]
        q_back = self._ik(
            hand,
            last_p - np.r_[last_in * (0.12 if closing else 0.05), -0.05],
            last_in,
            f"back from the {location} handle",
            None,
            qs[-1],
        )
        self._gripper(hand, self._gripper_limits(hand)[1])
        self._arm_to(hand, q_pre, min_s=1.0)
        self._arm_to(hand, qs[0], min_s=0.8, speed=0.5)
        for k, q in enumerate(qs[1:], start=1):
            self._arm_to(hand, q, min_s=0.6, speed=0.5, through=k < len(qs) - 1)
        self._arm_to(hand, q_back, min_s=0.8)
        self._rest(hand)
        if closing:
            self.doors_open.discard(location)
        else:
            self.doors_open.add(location)
        self._log(step, t0)

    def _do_close(self, index: int, step: StepSpec) -> None:
        self._do_open(index, step, closing=True)

    def _over_target(self, hand: str, name: str, target: str, location: str) -> tuple[np.ndarray, np.ndarray]:
        self._check_holding(hand, name)
        tgt = self._object(target)
        if tgt.facility != location:
            raise self._fail(f"{target!r} is on {tgt.facility or 'a hand'!r}, not {location!r}")
        self._check_at(location)
        tspec, ospec = self.kitchen.objects[target], self.kitchen.objects[name]
        above = tgt.position + np.array([0.0, 0.0, tspec.size[2] / 2 + ospec.size[2] / 2 + 0.06])
        return above, tgt.position

    def _do_pour(self, index: int, step: StepSpec) -> None:
        hand, location = step.fields["hand"], step.fields["location"]
        name, target = step.fields["object"], step.fields["target"]
        above, _ = self._over_target(hand, name, target, location)
        t0 = self.tick
        self._ensure_stand(index)
        approach = self._heading()
        q_above = self._ik(hand, above, approach, f"above {target}", (0.0, 0.2, -0.2))
        self._arm_to(hand, q_above, min_s=1.2)
        roll = self.shared.wrist_roll_column[hand]
        side = 1.0 if self.shared.shoulder_y[hand] < 0 else -1.0
        q_tilt = self.q.copy()
        q_tilt[roll] += side * 1.9
        self._joint_move(q_tilt, min_s=1.2, speed=0.5)
        self._wait(float(self.rng.uniform(1.5, 3.0)))
        q_back = self.q.copy()
        q_back[roll] -= side * 1.9
        self._joint_move(q_back, min_s=1.2, speed=0.5)
        self._rest(hand)
        self._log(step, t0)

    def _do_stir(self, index: int, step: StepSpec) -> None:
        hand, location = step.fields["hand"], step.fields["location"]
        name, target = step.fields["object"], step.fields["target"]
        above, center = self._over_target(hand, name, target, location)
        t0 = self.tick
        self._ensure_stand(index)
        approach = self._heading()
        q_above = self._ik(hand, above, approach, f"above {target}", (0.4, 0.6, 0.2, 0.8))
        pitch = (self._last_pitch,)
        tspec = self.kitchen.objects[target]
        dip = center + np.array([0.0, 0.0, tspec.size[2] / 2 + 0.02])
        ring: list[np.ndarray] = []
        for k in range(8):
            a = 2 * math.pi * k / 8
            ring.append(
                self._ik(
                    hand,
                    dip + 0.03 * np.array([math.cos(a), math.sin(a), 0.0]),
                    approach,
                    f"stirring {target}",
                    pitch,
                    ring[-1] if ring else q_above,
                )
            )
        self._arm_to(hand, q_above, min_s=1.2)
        self._arm_to(hand, ring[0], min_s=0.8, speed=0.5)
        rounds = int(self.rng.integers(3, 6))
        for r in range(rounds):
            for k in range(1, 9):
                last = r == rounds - 1 and k == 8
                self._arm_to(hand, ring[k % 8], min_s=0.18, speed=3.0, through=not last)
        self._arm_to(hand, q_above, min_s=0.8)
        self._rest(hand)
        self._log(step, t0)

    def _do_wipe(self, index: int, step: StepSpec) -> None:
        hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
        self._check_holding(hand, name)
        self._check_at(location)
        f = self.kitchen.facility(location)
        if f.container:
            raise self._fail(f"cannot wipe inside {location!r}")
        t0 = self.tick
        self._ensure_stand(index)
        approach = self._heading()
        theta = float(self.pose[2])
        left = self._left(theta)
        z = f.height + self.kitchen.objects[name].size[2] / 2
        center = np.array(f.center)
        normal = -approach
        corners = np.array(f.footprint())
        face = float(((corners - center) @ normal).max())
        half_face = float(np.abs((corners - center) @ left).max())
        shoulder = self.pose[:2] + left * self.shared.shoulder_y[hand]
        lat0 = float((shoulder - center) @ left)
        span = min(0.12, max(0.05, half_face - 0.08))
        lat0 = (
            float(np.clip(lat0, -half_face + span + 0.05, half_face - span - 0.05))
            if half_face > span + 0.05
            else 0.0
        )
        points = []
        for k, depth in enumerate((0.12, 0.17, 0.22, 0.27)):
            for side in (-1, 1) if k % 2 == 0 else (1, -1):
                xy = center + normal * (face - depth) + left * (lat0 + side * span)
                points.append(np.array([xy[0], xy[1], z]))
        qs = [self._ik(hand, points[0], approach, f"the top of {location}")]
        pitch = (self._last_pitch,)
        for p in points[1:]:
            qs.append(self._ik(hand, p, approach, f"the top of {location}", pitch, qs[-1]))
        q_above = self._ik(
            hand, points[0] + np.array([0.0, 0.0, 0.08]), approach, f"above {location}", pitch, qs[0]
        )
        self._arm_to(hand, q_above, min_s=1.0)
        self._arm_to(hand, qs[0], min_s=0.6, speed=0.5)
        for k, q in enumerate(qs[1:], start=1):
            self._arm_to(hand, q, min_s=0.5, speed=1.5, through=k < len(qs) - 1)
        self._arm_to(hand, q_above, min_s=0.6)
        self._rest(hand)
        self._log(step, t0)

    def _do_shift_left(self, index: int, step: StepSpec, *, direction: float = 1.0) -> None:
        hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
        self._check_hand(hand)
        obj = self._object(name)
        if obj.held_by or obj.facility != location:
            raise self._fail(f"{name!r} is not standing on {location!r}")
        if self._held(hand):
            raise self._fail(f"the {hand} hand holds {self._held(hand)!r}; shifting needs a free hand")
        self._check_at(location)
        self._check_reachable_inside(location)
        t0 = self.tick
        self._ensure_stand(index)
        approach = self._heading()
        along = self._left(float(self.pose[2])) * direction
        spec = self.kitchen.objects[name]
        f = self.kitchen.facility(location)
        center = np.array(f.center)
        corners = np.array(f.footprint())
        room = (
            float(((corners - center) @ along).max() - (obj.position[:2] - center) @ along)
            - spec.size[0] / 2
            - 0.03
        )
        shift = float(np.clip(self.rng.uniform(0.10, 0.18), 0.0, max(0.0, room)))
        contact = obj.position - np.r_[along * (_width(spec.size) / 2 + 0.015), 0.0]
        end = contact + np.r_[along * shift, 0.0]
        q_side = self._ik(hand, contact, approach, f"beside {name}")
        pitch = (self._last_pitch,)
        up = np.array([0.0, 0.0, 0.10])
        q_above = self._ik(hand, contact + up, approach, f"above {name}", pitch, q_side)
        q_mid = self._ik(hand, (contact + end) / 2, approach, f"shifting {name}", pitch, q_side)
        q_end = self._ik(hand, end, approach, f"shifting {name}", pitch, q_mid)
        q_up = self._ik(hand, end + up, approach, f"above {name}", pitch, q_end)
        self._gripper(hand, self._gripper_limits(hand)[1])
        self._arm_to(hand, q_above, min_s=1.0)
        self._arm_to(hand, q_side, min_s=0.8, speed=0.5)
        offset = obj.position - contact
        push = _Contact(name, hand, "pushed", self.tick, None, offset, location)
        self.contacts.append(push)
        self._arm_to(hand, q_mid, min_s=0.6, speed=0.4, through=True)
        self._arm_to(hand, q_end, min_s=0.6, speed=0.4)
        push.t1 = self.tick
        obj.position = end + offset
        self._arm_to(hand, q_up, min_s=0.6)
        self._rest(hand)
        self._log(step, t0)

    def _do_shift_right(self, index: int, step: StepSpec) -> None:
        self._do_shift_left(index, step, direction=-1.0)

    # -------------------------------------------------------------- sampling
    def episode(self, start_time: float, *, episode_id: str, robot_ref: str) -> Episode:
        n = self.tick + 1
        ticks = np.arange(n)
        t = start_time + ticks * _DT
        joints = _sample_joints(self.keys, n, self.robot, self.names)
        base = _sample_base(self.base_moves, self._start_pose, n)
        objects = self._object_states(t, joints, base)
        plan = tuple(
            PlanStep(name, params, float(t[t0]), float(t[min(t1, n - 1)]), outcome)
            for name, params, t0, t1, outcome in self.plan
        )
        targets = tuple(BaseTarget(float(t[k]), x, y, th) for k, x, y, th in self.targets)
        causal = self._causal(t)
        meta = EpisodeMeta(
            episode_id=episode_id,
            robot=robot_ref,
            map=self.kitchen.name,
            scene=self.scenario.name,
            task=self.scenario.task,
            start_time=float(t[0]),
            timezone=self.scenario.timezone,
            source="simulate",
        )
        return Episode(
            meta=meta,
            t=t,
            joint_names=self.names,
            joint_positions=joints,
            base_poses=base,
            plan=plan,
            objects=objects,
            causal=causal,
            base_targets=targets,
        )

    def _object_states(self, t: np.ndarray, joints: np.ndarray, base: np.ndarray) -> tuple[ObjectState, ...]:
        states: list[ObjectState] = []
        specs = self.kitchen.objects
        for name, spec in specs.items():
            states.append(
                ObjectState(
                    float(t[0]), name, spec.position, spec.facility, spec.characteristic, "", spec.kind
                )
            )
        n = t.size
        for c in self.contacts:
            t1 = n - 1 if c.t1 is None else c.t1
            ticks = np.arange(c.t0, t1 + 1)
            ticks = ticks[(ticks == c.t0) | (ticks == t1) | (ticks % _OBJ_EVERY == 0)]
            q = self.robot.configurations(self.names, joints[ticks], base[ticks])
            tcp = self.robot.tcp_positions(q, c.hand) + c.offset
            spec = specs[c.obj]
            for k, tick in enumerate(ticks):
                released = c.t1 is not None and tick == c.t1
                if c.mode == "held" and not released:
                    holder, facility = c.hand, ""
                else:
                    holder, facility = "", c.facility
                states.append(
                    ObjectState(
                        float(t[tick]),
                        c.obj,
                        (float(tcp[k, 0]), float(tcp[k, 1]), float(tcp[k, 2])),
                        facility,
                        spec.characteristic,
                        holder,
                        spec.kind,
                    )  # type: ignore[arg-type]
                )
        states.sort(key=lambda s: (s.t, s.name))
        return tuple(states)

    def _causal(self, t: np.ndarray) -> tuple[CausalEvent, ...]:
        events = []
        last = t.size - 1
        for order, spec in enumerate(self.scenario.causal):
            if spec.t_s is not None:
                tick = int(round(spec.t_s / _DT))
            else:
                assert spec.step is not None
                if spec.step not in self.step_spans:
                    continue  # the step never ran (a day cut short)
                t0, t1 = self.step_spans[spec.step]
                tick = (t0 if spec.anchor == "start" else t1) + int(round(spec.offset_s / _DT))
            tick = int(np.clip(tick, 0, last))
            events.append((tick, order, CausalEvent(float(t[tick]), spec.event, spec.causes)))
        events.sort(key=lambda e: (e[0], e[1]))
        return tuple(e[2] for e in events)


# ================================================================ entry points
def _robot_ref(robot: Robot) -> str:
    default_urdf = (default_robot_path().parent / "urdf" / "pr2.urdf").resolve()
    return "pr2" if robot.urdf_path.resolve() == default_urdf else str(robot.urdf_path)


def simulate_scenario(
    scenario: Scenario,
    *,
    seed: int = 0,
    robot: Robot | None = None,
    start_time: float | None = None,
    kitchen: Kitchen | None = None,
    progress: Callable[[float], None] | None = None,
) -> Episode:
    """Execute a parsed :class:`Scenario`; see :func:`simulate`."""
    robot = robot or _default_robot()
    kitchen = kitchen or load_kitchen(scenario.kitchen)
    run = _Run(scenario, robot, kitchen, seed)
    run.run(progress)
    t0 = scenario.start_time if start_time is None else float(start_time)
    episode_id = f"{scenario.name}-{kitchen.name}-seed{seed}-{int(round(t0))}"
    return run.episode(t0, episode_id=episode_id, robot_ref=_robot_ref(robot))


def simulate(
    scenario: str | Path,
    *,
    seed: int = 0,
    robot: Robot | None = None,
    start_time: float | None = None,
    hours: float | None = None,
    kitchen: str | None = None,
    progress: Callable[[float, float | None], None] | None = None,
) -> Episode:
    """Simulate a scenario and return the episode it logs.

    Args:
        scenario: a bundled scenario name (see :func:`available_scenarios`), a
            scenario file path, or ``"day"`` for a generated day.
        seed: varies speeds, pauses, where things are put down; the same seed
            gives the same episode.
        robot: the robot model (default: the bundled PR2).
        start_time: absolute start, epoch seconds (default: the scenario's own
            fixed date, so runs are reproducible).
        hours: length of a generated day (``day`` only; default 1).
        kitchen: kitchen of a generated day (``day`` only; default the file's).
        progress: called after each step with the episode seconds simulated
            so far and the expected total (a generated day's length, else None).
    """
    path = _scenario_path(scenario)
    doc = read_toml(path)
    if doc.get("generator") == "day":
        day = generate_day(
            1.0 if hours is None else hours,
            seed,
            kitchen or str(doc.get("kitchen", "armar3")),
            config=doc,
            path=path,
        )
        total = day.duration_s
        report = None if progress is None else (lambda done: progress(done, total))
        return simulate_scenario(day, seed=seed, robot=robot, start_time=start_time, progress=report)
    if hours is not None or kitchen is not None:
        raise ScenarioError(f"{path}: --hours and --kitchen apply only to generated scenarios such as 'day'")
    report = None if progress is None else (lambda done: progress(done, None))
    return simulate_scenario(
        parse_scenario(doc, name=path.stem, path=path),
        seed=seed,
        robot=robot,
        start_time=start_time,
        progress=report,
    )
