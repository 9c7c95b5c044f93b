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

The parts: :mod:`~review_app.simulate.scenario` (scenario files),
:mod:`~review_app.simulate.day` (the generated day), :mod:`~review_app.simulate.state`
(the run's world and navigation), :mod:`~review_app.simulate.actions` (one
function per action), :mod:`~review_app.simulate.motion` and
:mod:`~review_app.simulate.profiles` (how the robot moves and how that is
sampled), :mod:`~review_app.simulate.body` and :mod:`~review_app.simulate.places`
(the robot's and the kitchen's geometry), :mod:`~review_app.simulate.log` (what
the episode gets); this module runs the steps in order.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from review_app.episode import Episode
from review_app.robot import Robot, default_robot_path
from review_app.world import Kitchen, load_kitchen, read_toml

from .actions import _perform
from .body import _default_robot
from .day import generate_day
from .log import _episode
from .profiles import _DT
from .scenario import Scenario, ScenarioError, _scenario_path, parse_scenario
from .start import WorldStart
from .state import _Run

__all__ = ["scenario_kitchen", "simulate", "simulate_scenario"]


def _run_steps(run: _Run, progress: Callable[[float], None] | None) -> None:
    """Execute every step; ``progress`` gets the episode seconds simulated so far."""
    m = run.motion
    for index, step in enumerate(run.scenario.steps):
        if (
            run.scenario.duration_s is not None
            and m.tick * _DT >= run.scenario.duration_s
            and (index == 0 or step.group != run.scenario.steps[index - 1].group)
        ):
            break
        run.step_index = index
        m.speed = float(run.rng.uniform(0.9, 1.1))
        m.hold()
        t0 = m.tick
        _perform(run, index, step)
        m.hold()
        run.step_spans[index] = (t0, m.tick)
        if progress is not None:
            progress(m.tick * _DT)
    run.step_index = -1
    if run.scenario.duration_s is not None and m.tick * _DT < run.scenario.duration_s:
        m.wait(run.scenario.duration_s - m.tick * _DT)
    m.wait(1.0)


def _robot_ref(robot: Robot) -> str:
    """How the episode names the robot: ``pr2`` for the bundled one, else its URDF path."""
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
    start: WorldStart | None = None,
) -> Episode:
    """Execute a parsed :class:`Scenario`; see :func:`simulate`."""
    robot = robot or _default_robot()
    kitchen = kitchen or load_kitchen(scenario.kitchen)
    if start is not None:
        start_time = start.start_time(start_time)
    run = _Run(scenario, robot, kitchen, seed, start)
    _run_steps(run, progress)
    t0 = scenario.start_time if start_time is None else float(start_time)
    episode_id = f"{scenario.name}-{kitchen.name}-seed{seed}-{int(round(t0))}"
    return _episode(run, t0, episode_id=episode_id, robot_ref=_robot_ref(robot))


def scenario_kitchen(scenario: str | Path, *, kitchen: str | None = None) -> str:
    """The name of the kitchen ``scenario`` runs in (``kitchen`` chooses a generated day's)."""
    path = _scenario_path(scenario)
    doc = read_toml(path)
    if doc.get("generator") == "day":
        return load_kitchen(kitchen or str(doc.get("kitchen", "armar3"))).name
    return load_kitchen(parse_scenario(doc, name=path.stem, path=path).kitchen).name


def simulate(
    scenario: str | Path,
    *,
    seed: int = 0,
    robot: Robot | None = None,
    start_time: float | None = None,
    hours: float | None = None,
    kitchen: str | None = None,
    progress: Callable[[float, float | None], None] | None = None,
    start: WorldStart | None = None,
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
        start: the world to start from instead of the map's initial one (objects,
            open doors, base pose), and the end of the episode it continues: the
            run starts a minute after it unless ``start_time`` says when (after it).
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
            start=start,
        )
        total = day.duration_s
        report = None if progress is None else (lambda done: progress(done, total))
        return simulate_scenario(
            day, seed=seed, robot=robot, start_time=start_time, progress=report, start=start
        )
    if hours is not None or kitchen is not None:
        raise ScenarioError(f"{path}: --hours and --kitchen apply only to generated scenarios such as 'day'")
    report = None if progress is None else (lambda done: progress(done, None))
    return simulate_scenario(
        parse_scenario(doc, name=path.stem, path=path),
        seed=seed,
        robot=robot,
        start_time=start_time,
        progress=report,
        start=start,
    )
