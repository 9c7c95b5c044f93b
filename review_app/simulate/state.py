"""One run's state: where every object is, what the hands hold, where the robot stands.

:class:`_Run` is what the actions (:mod:`review_app.simulate.actions`) work
on: the objects and their contacts with a hand, the open doors, the robot's
place (docked at a facility's stand pose or not) and navigation between stand
poses, the checks that refuse a step with a message naming the scenario file
and step, and the plan steps logged. Its :attr:`_Run.motion` records how the
robot moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from review_app.errors import UnknownNameError
from review_app.robot import Robot, UnreachableError
from review_app.world import Kitchen, nearest_facility

from .body import _planner_for, _shared
from .motion import _BASE_SPEED, _DOCK_SPEED, _left, _Motion
from .places import _REACH_M, _STANDOFF_DOOR, _STANDOFF_REACH, _free_place
from .planner import NoPathError, StandPose
from .profiles import _wrap
from .scenario import Scenario, ScenarioError
from .start import WorldStart

__all__: list[str] = []


@dataclass
class _Obj:
    """An object as the run moves it: where it is, on which facility, in which hand."""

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
    """The state of one scenario's run; the actions change it, :attr:`motion` records the robot."""

    def __init__(
        self, scenario: Scenario, robot: Robot, kitchen: Kitchen, seed: int, start: WorldStart | None = None
    ) -> None:
        self.scenario = scenario
        self.robot = robot
        self.kitchen = kitchen
        self.rng = np.random.default_rng(seed)
        self.shared = _shared(robot)
        try:
            self.planner = _planner_for(kitchen, self.shared)
        except NoPathError as exc:
            raise ScenarioError(str(exc)) from None
        self.agent = robot.name
        #: Plan steps logged so far: action, parameters, start and stop tick, outcome.
        self.plan: list[tuple[str, tuple[str, ...], int, int, str]] = []
        self.contacts: list[_Contact] = []
        #: Each step's start and stop tick (the causal events are anchored to them).
        self.step_spans: dict[int, tuple[int, int]] = {}
        self.doors_open: set[str] = set()
        self.objects = {
            name: _Obj(name, np.array(spec.position, dtype=float), spec.facility)
            for name, spec in kitchen.objects.items()
        }
        if start is not None:
            self._continue(start)
        #: Each object's facility and position when the run starts (its first object states).
        self.start_objects: dict[str, tuple[str, tuple[float, float, float]]] = {
            o.name: (o.facility, (float(o.position[0]), float(o.position[1]), float(o.position[2])))
            for o in self.objects.values()
        }
        self.failures = {f.step: f for f in scenario.failures}
        #: Each step's stand pose and put-down place, chosen once.
        self.stands: dict[int, StandPose] = {}
        self._places: dict[int, np.ndarray] = {}
        self._tried_places: dict[int, list[np.ndarray]] = {}
        self.step_index = -1
        # Where the run starts.
        self.stand: StandPose | None = None
        if start is not None and start.base_pose is not None:
            pose = np.array(start.base_pose, dtype=float)
            facility = self.nearest_facility(float(pose[0]), float(pose[1]))
            self.stand = self.planner.stand_at(facility, start.base_pose)
            if self.stand is None and not self.planner.is_free(float(pose[0]), float(pose[1])):
                raise ScenarioError(
                    f"{self.where()}: the base pose ({pose[0]:.2f}, {pose[1]:.2f}) m that {start.source} "
                    f"ends in is neither docked at {facility!r} nor clear of the facilities"
                )
            self.location = facility
        elif scenario.start_pose is not None:
            x, y, theta = scenario.start_pose
            if not self.planner.is_free(x, y):
                raise ScenarioError(
                    f"{self.where()}: start_pose ({x:.2f}, {y:.2f}) m is too close to a facility or wall "
                    f"(keep {self.planner.radius} m clear)"
                )
            pose = np.array([x, y, float(_wrap(theta))])
            self.location = self.nearest_facility(x, y)
        else:
            assert scenario.start is not None
            self.stand = self.stand_pose(scenario.start, None, None, self.idle_standoff(scenario.start))
            pose = np.array(self.stand.pose)
            self.location = scenario.start
        self.docked = self.stand is not None
        self.motion = _Motion(robot, self.shared, pose)

    def _continue(self, start: WorldStart) -> None:
        """Start from the world an earlier run left: objects where they were, its open doors."""
        if start.kitchen != self.kitchen.name:
            raise ScenarioError(
                f"{self.where()}: runs in kitchen {self.kitchen.name!r} but {start.source or 'the world it continues'} "
                f"is in {start.kitchen!r}; continue a memory of the same kitchen"
            )
        for name, (facility, position) in start.objects.items():
            obj = self.object_named(name)
            self.kitchen.facility(facility)
            obj.facility, obj.position = facility, np.array(position, dtype=float)
        for door in sorted(start.doors_open):
            if not self.kitchen.facility(door).container:
                raise ScenarioError(f"{self.where()}: {door!r} has no door to leave open")
            self.doors_open.add(door)

    def where(self) -> str:
        """The scenario file (or name) and the step under way, for messages."""
        src = str(self.scenario.path) if self.scenario.path else f"scenario {self.scenario.name!r}"
        if self.step_index >= 0:
            step = self.scenario.steps[self.step_index]
            return f"{src}: step {self.step_index + 1} ({step.action})"
        return src

    def fail(self, message: str) -> ScenarioError:
        """A :class:`ScenarioError` naming the scenario and the step."""
        return ScenarioError(f"{self.where()}: {message}")

    def nearest_facility(self, x: float, y: float) -> str:
        """The facility whose static-kitchen-map point is nearest to floor point ``(x, y)``."""
        return nearest_facility(self.kitchen, (x, y), threshold_m=math.inf)[0].name

    def ik(
        self,
        hand: str,
        position: np.ndarray,
        approach: np.ndarray,
        what: str,
        pitches: tuple[float, ...] | None = None,
        seed: np.ndarray | None = None,
    ) -> np.ndarray:
        """:meth:`_Motion.ik`, failing with the step and where the robot stands when nothing reaches."""
        try:
            return self.motion.ik(hand, position, approach, what, pitches, seed)
        except UnreachableError as exc:
            raise self.fail(f"{exc} from {self.location}") from None

    def object_named(self, name: str) -> _Obj:
        """The object called ``name``; an unknown name lists the kitchen's objects."""
        if name not in self.objects:
            raise UnknownNameError("object", name, list(self.objects))
        return self.objects[name]

    def check_hand(self, hand: str) -> None:
        """Refuse a hand the robot does not have, listing those it has."""
        if hand not in self.robot.hands:
            raise UnknownNameError("hand", hand, list(self.robot.hands))

    def held(self, hand: str) -> str | None:
        """What ``hand`` holds now, if anything."""
        for c in self.contacts:
            if c.hand == hand and c.mode == "held" and c.t1 is None:
                return c.obj
        return None

    def check_at(self, location: str) -> None:
        """Refuse a step at ``location`` unless the robot stands docked there."""
        self.kitchen.facility(location)
        if self.location != location or not self.docked:
            where = f"at {self.location}" if self.docked else "not standing at a facility"
            raise self.fail(
                f"works at {location!r} but the robot is {where}; add a move step to {location!r}"
            )

    def check_reachable_inside(self, location: str) -> None:
        """Refuse to reach into ``location`` while its door is closed."""
        f = self.kitchen.facility(location)
        if f.container and location not in self.doors_open:
            raise self.fail(f"{location!r} is closed; add an open step first")

    def check_holding(self, hand: str, name: str) -> None:
        """Refuse a step that needs ``hand`` to hold ``name`` when it does not."""
        self.check_hand(hand)
        self.object_named(name)
        if self.held(hand) != name:
            held = self.held(hand)
            raise self.fail(
                f"the {hand} hand holds {held!r}, not {name!r}" if held else f"the {hand} hand holds nothing"
            )

    def release(self, hand: str, name: str, facility: str, position: np.ndarray) -> None:
        """``hand`` lets go of ``name``: it stands on ``facility`` at ``position`` from now on."""
        for c in self.contacts:
            if c.hand == hand and c.obj == name and c.t1 is None:
                c.t1 = self.motion.tick
                c.facility = facility
        obj = self.objects[name]
        obj.held_by, obj.facility, obj.position = "", facility, np.array(position, dtype=float)

    def place_point(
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
            raise self.fail(f"no free room on {facility!r} to put {obj!r} down")
        self._places[index] = point
        return point

    def stand_pose(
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
                align = align - _left(theta) * self.shared.shoulder_y[hand]
            jitter = float(self.rng.uniform(-0.02, 0.02))
            align = align + _left(theta) * jitter
        try:
            return self.planner.stand_pose(
                facility, None if align is None else (float(align[0]), float(align[1])), standoff=standoff
            )
        except NoPathError as exc:
            raise self.fail(str(exc)) from None

    def idle_standoff(self, facility: str) -> float:
        """Standoff with nothing to do there: back from closed doors, so the carried hand stays outside."""
        return _STANDOFF_DOOR if self.kitchen.facility(facility).container else _STANDOFF_REACH

    def undock(self) -> None:
        """Back out of the stand pose to its approach point, if docked."""
        if self.docked and self.stand is not None:
            ax, ay = self.stand.approach
            self.motion.segment(ax, ay, speed=_DOCK_SPEED, reverse=True)
        self.docked = False
        self.stand = None

    def go(self, stand: StandPose) -> None:
        """Drive from wherever the base is to ``stand`` (undock, plan, dock)."""
        if self.docked and self.stand is not None and self.stand.facility == stand.facility:
            if self.reposition(stand):
                return
        self.undock()
        try:
            path = self.planner.plan(tuple(self.motion.pose[:2]), stand.approach)
        except NoPathError as exc:
            raise self.fail(str(exc)) from None
        for x, y in path[1:]:
            self.motion.segment(x, y, speed=_BASE_SPEED)
        px, py, pth = stand.pose
        self.motion.segment(px, py, pth, speed=_DOCK_SPEED)
        self.docked = True
        self.stand = stand
        self.location = stand.facility

    def reposition(self, stand: StandPose) -> bool:
        """Slide along a facility to a new stand pose in one straight line, if that is clear."""
        px, py, pth = stand.pose
        if math.dist(self.motion.pose[:2], (px, py)) < 0.02 and abs(_wrap(pth - self.motion.pose[2])) < 0.02:
            self.stand = stand
            return True
        if abs(_wrap(pth - self.motion.pose[2])) > 1e-3:
            return False
        n = max(2, int(math.dist(self.motion.pose[:2], (px, py)) / 0.02) + 1)
        for s in np.linspace(0.0, 1.0, n):
            p = self.motion.pose + s * (np.array(stand.pose) - self.motion.pose)
            if (
                self.planner.base_overlaps(p)
                or not self.planner.base_in_floor(p)
                or self.planner.arms_inside(p, skip=stand.facility)
            ):
                return False
        self.motion.hold()
        self.motion.target(px, py, pth)
        self.motion.drive(px, py, speed=_DOCK_SPEED)
        self.stand = stand
        return True
