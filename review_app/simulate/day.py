"""The ``day`` scenario: hours of random but valid kitchen tasks, in any kitchen.

:func:`generate_day` draws tasks (pick-and-place, fetch-and-pour, wipe, stir,
shift, patrol) with the weights of ``scenes/scenarios/day.toml`` against a
symbolic world state, so every step it writes is one the simulator can do.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from review_app.robot import Robot
from review_app.world import Kitchen, load_kitchen, nearest_facility, read_toml

from .body import GRIPPER_MAX_OPENING_M, _default_robot
from .places import _place_slots
from .scenario import Scenario, ScenarioError, StepSpec, _epoch, scenario_dir
from .start import WorldStart

__all__ = ["generate_day"]

_DEFAULT_DAY = {
    "pourable_kinds": ["milk", "juice", "teapot", "jug"],
    "receptacle_kinds": ["bowl", "cup", "mug", "glass"],
    "wiper_kinds": ["sponge", "cloth"],
    "stirrer_kinds": ["spoon"],
    "weights": {"pick_and_place": 5.0, "pour": 2.0, "wipe": 1.5, "stir": 1.0, "shift": 1.0, "patrol": 1.0},
    "idle_s": [5.0, 90.0],
}


def generate_day(
    hours: float,
    seed: int,
    kitchen: str | Kitchen = "armar3",
    *,
    config: dict[str, Any] | None = None,
    path: Path | None = None,
    robot: Robot | None = None,
    start: WorldStart | None = None,
) -> Scenario:
    """A random but valid scenario of about ``hours`` of varied kitchen tasks.

    Tasks (pick-and-place, fetch-and-pour, wipe, stir, shift, patrol) are drawn
    with the weights of ``scenes/scenarios/day.toml``; the generator tracks
    where every object is, which hand holds what and which doors are open, so
    every step is valid. The simulator stops starting tasks once ``hours``
    have passed and idles to the full length. With ``start`` the day begins in
    that world: objects where it left them, the robot at the facility it stood
    at (open doors are closed first).
    """
    if not hours > 0 or not math.isfinite(hours):
        raise ScenarioError(f"hours must be a positive number, got {hours!r}")
    if config is None:
        day_path = scenario_dir() / "day.toml"
        config = read_toml(day_path) if day_path.is_file() else {}
        path = path or (day_path if day_path.is_file() else None)
    cfg = {**_DEFAULT_DAY, **{k: v for k, v in config.items() if k in _DEFAULT_DAY}}
    k = kitchen if isinstance(kitchen, Kitchen) else load_kitchen(kitchen)
    rng = np.random.default_rng([seed, 7919])
    gen = _DayGenerator(k, rng, cfg, _place_slots(k, robot or _default_robot()))
    if start is not None:
        gen.continue_from(start)
    target_s = hours * 3600.0
    # Over-generate: the executor stops at the first task boundary past target_s.
    while gen.estimate_s < target_s * 1.6 + 120:
        gen.task()
    begin = gen.start if start is not None else config.get("start") or gen.start
    start_time = _epoch(config.get("start_time", 1490767200), str(path or "day"))
    return Scenario(
        name="day",
        description=str(config.get("description", "a generated day of kitchen tasks")),
        kitchen=k.name,
        task=f"a day of kitchen work ({hours:g} h)",
        start_time=start_time,
        timezone=str(config.get("timezone", "UTC")),
        start=str(begin) if begin in k.facilities else gen.start,
        steps=tuple(gen.steps),
        duration_s=target_s,
        path=path,
    )


class _DayGenerator:
    """Draws tasks against a symbolic world state so every step is valid."""

    def __init__(
        self, kitchen: Kitchen, rng: np.random.Generator, cfg: dict[str, Any], slots: dict[str, int]
    ) -> None:
        self.k = kitchen
        #: Objects each facility takes where both hands reach them (see _place_slots).
        self.slots = slots
        self.rng = rng
        self.cfg = cfg
        self.where = {o.name: o.facility for o in kitchen.objects.values()}
        #: Where each object starts: the only container it is ever put back into.
        self.home = dict(self.where)
        self.counts = {f: 0 for f in kitchen.facilities}
        for f in self.where.values():
            self.counts[f] += 1
        # Start where there is something to do.
        self.start = sorted(kitchen.facilities)[0]
        self.at = self.start
        self.steps: list[StepSpec] = []
        self.group = 0
        self.estimate_s = 0.0
        kinds = {o.name: o.kind for o in kitchen.objects.values()}
        self.kinds = kinds
        width_ok = {
            o.name for o in kitchen.objects.values() if min(o.size[:2]) <= GRIPPER_MAX_OPENING_M * 0.95
        }
        self.graspable = sorted(width_ok)
        self.surfaces = sorted(f.name for f in kitchen.facilities.values() if not f.container)

    def continue_from(self, start: WorldStart) -> None:
        """Begin where ``start`` left the world: objects' facilities, the robot's place, doors closed."""
        for name, (facility, _) in start.objects.items():
            if name in self.where:
                self.counts[self.where[name]] -= 1
                self.where[name] = facility
                self.counts[facility] += 1
        if start.base_pose is not None:
            x, y, _ = start.base_pose
            self.start = self.at = nearest_facility(self.k, (x, y), threshold_m=math.inf)[0].name
        for door in sorted(start.doors_open):
            self._move(door)
            self._add("close", 8.0, hand=self._hand(), location=door)

    def _add(self, action: str, seconds: float, **fields: str) -> None:
        self.steps.append(StepSpec(action, dict(fields), 0.0, self.group))
        self.estimate_s += seconds

    def _move(self, to: str) -> None:
        if to != self.at:
            self._add("move", 12.0, to=to)
            self.at = to

    def _open_if(self, facility: str, hand: str) -> bool:
        if self.k.facilities[facility].container:
            self._add("open", 8.0, hand=hand, location=facility)
            return True
        return False

    def _hand(self) -> str:
        return str(self.rng.choice(["right", "left"]))

    def _of_kinds(self, kinds: Iterable[str]) -> list[str]:
        wanted = set(kinds)
        return [o for o in self.graspable if self.kinds[o] in wanted]

    def _footprint(self, name: str) -> float:
        size = self.k.objects[name].size
        return (math.hypot(size[0], size[1]) + 0.02) ** 2

    def _room(self, facility: str, name: str | None = None) -> bool:
        """Whether ``facility`` has clearly enough free top for one more object."""
        f = self.k.facilities[facility]
        along_x = abs(math.cos(f.front - f.yaw)) > 0.5
        depth, width = (f.size[0], f.size[1]) if along_x else (f.size[1], f.size[0])
        usable = width * min(depth, 0.45)
        here = [o for o, where in self.where.items() if where == facility]
        taken = sum(self._footprint(o) for o in here)
        extra = self._footprint(name) if name else 0.06
        # Conservative: the simulator places at random and keeps places both hands can reach.
        return taken + extra <= 0.3 * usable and len(here) < self.slots.get(facility, 0) // 2

    def _fits(self, facility: str, name: str) -> bool:
        """Room on ``facility`` for ``name``; containers take back only their own things."""
        if self.k.facilities[facility].container and self.home[name] != facility:
            return False  # no cloth in the fridge: and fridges and larders are cramped
        return self._room(facility, name)

    def _home(self, name: str, preferred: str) -> str:
        """Where to put ``name`` back: ``preferred`` if there is room, else the nearest facility with room.

        Nearest by box centre, to the box centre of the facility the robot is at.
        """
        if self._fits(preferred, name):
            return preferred
        here = self.k.facilities[self.at].center
        roomy = {f.name: f.center for f in self.k.facilities.values() if self._fits(f.name, name)}
        return nearest_facility(roomy, here, threshold_m=math.inf)[0].name if roomy else preferred

    def _fetch(self, name: str, hand: str) -> None:
        src = self.where[name]
        other = "left" if hand == "right" else "right"
        self._move(src)
        opened = self._open_if(src, other)
        self._add("grasp", 9.0, hand=hand, location=src, object=name)
        if opened:
            self._add("close", 8.0, hand=other, location=src)
        self.counts[src] -= 1
        self.where[name] = ""

    def _put(self, name: str, hand: str, dest: str) -> None:
        other = "left" if hand == "right" else "right"
        self._move(dest)
        opened = self._open_if(dest, other)
        self._add("put-down", 7.0, hand=hand, location=dest, object=name)
        if opened:
            self._add("close", 8.0, hand=other, location=dest)
        self.where[name] = dest
        self.counts[dest] += 1

    def task(self) -> None:
        self.group += 1
        weights = self.cfg["weights"]
        names = [
            n for n in ("pick_and_place", "pour", "wipe", "stir", "shift", "patrol") if weights.get(n, 0) > 0
        ]
        p = np.array([float(weights[n]) for n in names])
        choice = str(self.rng.choice(names, p=p / p.sum()))
        done = getattr(self, "_task_" + choice)()
        if not done:
            self._task_patrol()
        lo, hi = self.cfg["idle_s"]
        idle = float(self.rng.uniform(lo, hi))
        self.steps.append(StepSpec("wait", {}, idle, self.group))
        self.estimate_s += idle

    def _task_pick_and_place(self) -> bool:
        if not self.graspable:
            return False
        name = str(self.rng.choice(self.graspable))
        dests = [f for f in self.k.facilities if f != self.where[name] and self._fits(f, name)]
        if not dests:
            return False
        dest = str(self.rng.choice(dests))
        hand = self._hand()
        self._fetch(name, hand)
        self._put(name, hand, dest)
        return True

    def _task_pour(self) -> bool:
        pourables = self._of_kinds(self.cfg["pourable_kinds"])
        receptacles = [
            o
            for o in self.k.objects
            if self.kinds[o] in set(self.cfg["receptacle_kinds"]) and self.where[o] in self.surfaces
        ]
        if not pourables or not receptacles:
            return False
        name = str(self.rng.choice(pourables))
        target = str(self.rng.choice([r for r in receptacles if r != name] or receptacles))
        if target == name:
            return False
        hand = self._hand()
        src = self.where[name]
        self._fetch(name, hand)
        self._move(self.where[target])
        self._add("pour", 10.0, hand=hand, location=self.at, object=name, target=target)
        self._put(name, hand, self._home(name, src))
        return True

    def _task_wipe(self) -> bool:
        wipers = self._of_kinds(self.cfg["wiper_kinds"])
        if not wipers or not self.surfaces:
            return False
        name = str(self.rng.choice(wipers))
        hand = self._hand()
        src = self.where[name]
        self._fetch(name, hand)
        surface = str(self.rng.choice(self.surfaces))
        self._move(surface)
        self._add("wipe", 12.0, hand=hand, location=surface, object=name)
        self._put(name, hand, self._home(name, src))
        return True

    def _task_stir(self) -> bool:
        stirrers = self._of_kinds(self.cfg["stirrer_kinds"])
        receptacles = [
            o
            for o in self.k.objects
            if self.kinds[o] in set(self.cfg["receptacle_kinds"]) and self.where[o] in self.surfaces
        ]
        if not stirrers or not receptacles:
            return False
        name = str(self.rng.choice(stirrers))
        target = str(self.rng.choice(receptacles))
        hand = self._hand()
        self._fetch(name, hand)
        self._move(self.where[target])
        self._add("stir", 10.0, hand=hand, location=self.at, object=name, target=target)
        self._put(name, hand, self._home(name, self.at))
        return True

    def _task_shift(self) -> bool:
        candidates = [o for o in self.graspable if self.where[o] in self.surfaces]
        if not candidates:
            return False
        name = str(self.rng.choice(candidates))
        self._move(self.where[name])
        action = str(self.rng.choice(["shift-left", "shift-right"]))
        self._add(action, 8.0, hand=self._hand(), location=self.at, object=name)
        return True

    def _task_patrol(self) -> bool:
        choices = [f for f in self.k.facilities if f != self.at]
        if choices:
            self._move(str(self.rng.choice(choices)))
        return True
