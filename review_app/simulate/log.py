"""What a run writes to the episode: plan steps, object states, causal events, joint and base tracks."""

from __future__ import annotations

import numpy as np

from review_app.domain import load_domain
from review_app.episode import BaseTarget, CausalEvent, Episode, EpisodeMeta, ObjectState, PlanStep

from .profiles import _DT, SAMPLE_RATE_HZ, _sample_base, _sample_joints
from .scenario import StepSpec
from .state import _Run

__all__: list[str] = []

#: How often an object moving with a hand is logged.
OBJECT_RATE_HZ = 10
_OBJ_EVERY = SAMPLE_RATE_HZ // OBJECT_RATE_HZ


def _params(run: _Run, step: StepSpec, **extra: str) -> tuple[str, ...]:
    """A step's parameters in its action's order: the robot is the agent."""
    values = {"agent": run.agent, **step.fields, **extra}
    return tuple(values[r] for r in load_domain().schema(step.action).parameters)


def _log_step(run: _Run, step: StepSpec, t0: int, outcome: str = "success", **extra: str) -> None:
    """Log ``step`` as a plan step from tick ``t0`` to now (at least one tick long)."""
    m = run.motion
    m.hold()
    t1 = max(m.tick, t0 + 1)
    m.tick = t1
    run.plan.append((step.action, _params(run, step, **extra), t0, t1, outcome))


def _episode(run: _Run, start_time: float, *, episode_id: str, robot_ref: str) -> Episode:
    """The episode the run logged, its clock starting at ``start_time`` (epoch seconds)."""
    m = run.motion
    n = m.tick + 1
    ticks = np.arange(n)
    t = start_time + ticks * _DT
    joints = _sample_joints(m.keys, n, run.robot, m.names)
    base = _sample_base(m.base_moves, m.start_pose, n)
    objects = _object_states(run, t, joints, base)
    plan = tuple(
        PlanStep(name, params, float(t[t0]), float(t[min(t1, n - 1)]), outcome)
        for name, params, t0, t1, outcome in run.plan
    )
    targets = tuple(BaseTarget(float(t[k]), x, y, th) for k, x, y, th in m.targets)
    causal = _causal(run, t)
    meta = EpisodeMeta(
        episode_id=episode_id,
        robot=robot_ref,
        map=run.kitchen.name,
        scene=run.scenario.name,
        task=run.scenario.task,
        start_time=float(t[0]),
        timezone=run.scenario.timezone,
        source="simulate",
    )
    return Episode(
        meta=meta,
        t=t,
        joint_names=m.names,
        joint_positions=joints,
        base_poses=base,
        plan=plan,
        objects=objects,
        causal=causal,
        base_targets=targets,
    )


def _object_states(run: _Run, t: np.ndarray, joints: np.ndarray, base: np.ndarray) -> tuple[ObjectState, ...]:
    """Each object's state at the start, then at every grasp and release and 10 Hz while a hand moves it."""
    m = run.motion
    states: list[ObjectState] = []
    specs = run.kitchen.objects
    for name, spec in specs.items():
        facility, position = run.start_objects[name]
        states.append(ObjectState(float(t[0]), name, position, facility, spec.characteristic, "", spec.kind))
    n = t.size
    for c in run.contacts:
        t1 = n - 1 if c.t1 is None else c.t1
        ticks = np.arange(c.t0, t1 + 1)
        ticks = ticks[(ticks == c.t0) | (ticks == t1) | (ticks % _OBJ_EVERY == 0)]
        q = run.robot.configurations(m.names, joints[ticks], base[ticks])
        tcp = run.robot.tcp_positions(q, c.hand) + c.offset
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
                )
            )
    states.sort(key=lambda s: (s.t, s.name))
    return tuple(states)


def _causal(run: _Run, t: np.ndarray) -> tuple[CausalEvent, ...]:
    """The scenario's causal events at their ticks (events of steps that never ran are left out)."""
    events = []
    last = t.size - 1
    for order, spec in enumerate(run.scenario.causal):
        if spec.t_s is not None:
            tick = int(round(spec.t_s / _DT))
        else:
            assert spec.step is not None
            if spec.step not in run.step_spans:
                continue  # the step never ran (a day cut short)
            t0, t1 = run.step_spans[spec.step]
            tick = (t0 if spec.anchor == "start" else t1) + int(round(spec.offset_s / _DT))
        tick = int(np.clip(tick, 0, last))
        events.append((tick, order, CausalEvent(float(t[tick]), spec.event, spec.causes)))
    events.sort(key=lambda e: (e[0], e[1]))
    return tuple(e[2] for e in events)
