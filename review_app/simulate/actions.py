"""The symbolic actions, one function each, dispatched by name (:data:`_ACTIONS`).

Each takes the run (:class:`~review_app.simulate.state._Run`), the step's
index and the step: it checks the step against the world (refusing it with a
message that names the scenario file and step), moves the robot (stand pose,
IK keyframes, gripper), changes the world (what a hand holds, where things
stand, which doors are open) and logs its plan step. Where a step stands and
what the head looks at meanwhile are worked out here too.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from review_app.errors import ReviewAppError

from .log import _log_step
from .motion import _left
from .places import _STANDOFF_DOOR, _STANDOFF_REACH, _door_angles, _door_point, _width
from .planner import StandPose
from .profiles import _DT
from .scenario import ScenarioError, StepSpec
from .state import _Contact, _Run

__all__: list[str] = []


def _gaze_for(run: _Run, index: int, step: StepSpec) -> np.ndarray | None:
    """What the head looks at during step ``index``: the object, place, handle or surface."""
    f = step.fields
    try:
        if step.action in ("grasp", "shift-left", "shift-right"):
            return run.object_named(f["object"]).position.copy()
        if step.action in ("pour", "stir"):
            return run.object_named(f["target"]).position.copy()
        if step.action == "put-down":
            return run.place_point(index, f["location"], f["object"]).copy()
        if step.action in ("open", "close"):
            return _door_point(run.kitchen, f["location"], 0.0)[0]
        if step.action == "wipe":
            fac = run.kitchen.facility(f["location"])
            return np.array([fac.center[0], fac.center[1], fac.height])
    except ReviewAppError:
        return None  # the step itself reports what is wrong
    return None


def _stand_for(run: _Run, index: int) -> StandPose | None:
    """The stand pose step ``index`` works from (chosen once per step)."""
    if index in run.stands:
        return run.stands[index]
    step = run.scenario.steps[index]
    fields = step.fields
    if step.action in ("move", "wait"):
        return None
    location = fields["location"]
    hand = fields["hand"]
    run.check_hand(hand)
    target: np.ndarray | None
    standoff = _STANDOFF_REACH
    if step.action in ("grasp", "shift-left", "shift-right"):
        target = run.object_named(fields["object"]).position
    elif step.action == "put-down":
        target = run.place_point(index, location, fields["object"])
    elif step.action in ("pour", "stir"):
        target = run.object_named(fields["target"]).position
    elif step.action in ("open", "close"):
        target, _ = _door_point(run.kitchen, location, _door_angles(run.kitchen, location)[2] / 2)
        standoff = _STANDOFF_DOOR
    else:  # wipe: the middle of the front
        f = run.kitchen.facility(location)
        target = np.array([*f.center, 0.0])
        hand = None  # type: ignore[assignment]
    stand = run.stand_pose(location, target, hand, standoff)
    run.stands[index] = stand
    return stand


def _stand_after_move(run: _Run, index: int, to: str) -> StandPose:
    """Where a move to ``to`` should end: lined up for the next step that works there."""
    for k in range(index + 1, len(run.scenario.steps)):
        step = run.scenario.steps[k]
        if step.action == "wait":
            continue
        if step.action == "move":
            break
        if step.fields.get("location") == to:
            stand = _stand_for(run, k)
            if stand is not None:
                return stand
        break
    return run.stand_pose(to, None, None, run.idle_standoff(to))


def _ensure_stand(run: _Run, index: int) -> None:
    """Go to step ``index``'s stand pose if the robot stands elsewhere at the facility."""
    stand = _stand_for(run, index)
    if stand is not None and run.stand is not None and stand.pose != run.stand.pose:
        run.go(stand)


def _wait(run: _Run, index: int, step: StepSpec) -> None:
    """``wait``: let ``duration_s`` pass without a plan step."""
    run.motion.wait(step.duration_s)


def _move(run: _Run, index: int, step: StepSpec) -> None:
    """``move``: drive to ``to``, lined up for the next step there; an ``abort`` failure brakes early."""
    m = run.motion
    to = step.fields["to"]
    run.kitchen.facility(to)
    given_from = step.fields.get("from")
    if given_from is not None and given_from != run.location:
        raise run.fail(f"'from' is {given_from!r} but the robot is at {run.location!r}")
    origin = run.location
    stand = _stand_after_move(run, index, to)
    t0 = m.tick
    n_moves = len(m.base_moves)
    run.go(stand)
    failure = run.failures.get(index)
    outcome = "success"
    if failure is not None and failure.kind == "abort":
        t_abort = t0 + int(round(failure.after_s / _DT))
        if t_abort < m.tick:
            m.brake(t_abort, n_moves)
            run.docked = False
            run.stand = None
            run.location = run.nearest_facility(*m.pose[:2])
            outcome = "aborted"
    _log_step(run, step, t0, outcome, **{"from": origin})


def _grasp(run: _Run, index: int, step: StepSpec) -> None:
    """``grasp``: approach, close the gripper on the object, lift it; a ``miss`` closes beside it first."""
    m = run.motion
    hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
    run.check_hand(hand)
    obj = run.object_named(name)
    if obj.held_by:
        raise run.fail(f"{name!r} is already in the {obj.held_by} hand")
    if obj.facility != location:
        raise run.fail(f"{name!r} is on {obj.facility!r}, not {location!r}")
    if run.held(hand):
        raise run.fail(f"the {hand} hand already holds {run.held(hand)!r}")
    run.check_at(location)
    run.check_reachable_inside(location)
    t_first = m.tick
    _ensure_stand(run, index)
    failure = run.failures.get(index)
    misses = failure.attempts if failure is not None and failure.kind == "miss" else 0
    approach = m.heading()
    lo, hi = m.gripper_limits(hand)
    spec = run.kitchen.objects[name]
    for attempt in range(misses + 1):
        t0 = t_first if attempt == 0 else m.tick
        miss = attempt < misses
        p = obj.position.copy()
        if miss:  # the object was perceived a little off to one side
            side = _left(float(m.pose[2])) * float(run.rng.choice([-1.0, 1.0]))
            p[:2] += side * (_width(spec.size) / 2 + 0.03)
        q_grasp = run.ik(hand, p, approach, f"{name} on {location}")
        pitch = (m.last_pitch,)
        q_pre = run.ik(
            hand, p - np.r_[approach * 0.08, 0.0], approach, f"the pre-grasp of {name}", pitch, q_grasp
        )
        q_app = run.ik(
            hand, p - np.r_[approach * 0.15, -0.05], approach, f"the approach to {name}", pitch, q_pre
        )
        m.gripper(hand, hi)
        m.arm_to(hand, q_app, min_s=1.0)
        m.arm_to(hand, q_pre, min_s=0.8)
        m.arm_to(hand, q_grasp, min_s=1.0, speed=0.5)
        if miss:
            m.gripper(hand, lo)
            m.wait(0.3)
            m.gripper(hand, hi)
            m.arm_to(hand, q_pre, min_s=0.8)
            m.rest(hand)
            _log_step(run, step, t0, "failure")
            m.wait(float(run.rng.uniform(0.5, 1.5)))
            continue
        m.gripper(hand, m.gripper_for_width(hand, _width(spec.size)))
        run.contacts.append(_Contact(name, hand, "held", m.tick, None, np.zeros(3)))
        obj.held_by, obj.facility = hand, ""
        q_lift = run.ik(hand, p + np.array([0.0, 0.0, 0.10]), approach, f"lifting {name}", pitch, q_grasp)
        m.arm_to(hand, q_lift, min_s=0.8, speed=0.6)
        m.rest(hand)
        _log_step(run, step, t0)


def _put_down(run: _Run, index: int, step: StepSpec) -> None:
    """``put-down``: lower the held object onto a free place on ``location``, let go and retreat."""
    m = run.motion
    hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
    run.check_holding(hand, name)
    run.check_at(location)
    run.check_reachable_inside(location)
    t0 = m.tick
    _ensure_stand(run, index)
    p = run.place_point(index, location, name)
    approach = m.heading()
    shoulder = m.pose[:2] + _left(float(m.pose[2])) * run.shared.shoulder_y[hand]
    comfortable = shoulder + approach * 0.6
    for attempt in range(8):
        try:
            q_place = run.ik(hand, p, approach, f"the place for {name} on {location}")
            break
        except ScenarioError:
            if attempt == 7:
                raise
            p = run.place_point(index, location, name, near=comfortable, redo=True)
    pitch = (m.last_pitch,)
    q_above = run.ik(
        hand, p + np.array([0.0, 0.0, 0.10]), approach, f"above the place on {location}", pitch, q_place
    )
    q_back = run.ik(
        hand, p - np.r_[approach * 0.04, -0.10], approach, f"the retreat from {location}", pitch, q_place
    )
    m.arm_to(hand, q_above, min_s=1.0)
    m.arm_to(hand, q_place, min_s=1.0, speed=0.5)
    run.release(hand, name, location, p)
    m.gripper(hand, m.gripper_limits(hand)[1])
    m.arm_to(hand, q_back, min_s=0.8)
    m.rest(hand)
    _log_step(run, step, t0)


def _open(run: _Run, index: int, step: StepSpec, *, closing: bool = False) -> None:
    """``open`` (``closing``: ``close``): take the container's handle and swing its door."""
    m = run.motion
    hand, location = step.fields["hand"], step.fields["location"]
    run.check_hand(hand)
    f = run.kitchen.facility(location)
    if not f.container:
        raise run.fail(f"{location!r} has no door to {step.action} (it is not a container)")
    if run.held(hand):
        raise run.fail(f"the {hand} hand holds {run.held(hand)!r}; {step.action} needs a free hand")
    if closing != (location in run.doors_open):
        raise run.fail(f"{location!r} is already {'closed' if closing else 'open'}")
    run.check_at(location)
    t0 = m.tick
    _ensure_stand(run, index)
    angles = _door_angles(run.kitchen, location)
    if closing:
        angles.reverse()
    points = [_door_point(run.kitchen, location, a) for a in angles]
    qs: list[np.ndarray] = []
    for k, (p, inward) in enumerate(points):
        qs.append(
            run.ik(
                hand,
                p,
                inward,
                f"the {location} handle",
                None if k == 0 else (m.last_pitch,),
                qs[-1] if qs else None,
            )
        )
    first_p, first_in = points[0]
    q_pre = run.ik(
        hand,
        first_p - np.r_[first_in * (0.04 if closing else 0.10), -0.04],
        first_in,
        f"in front of the {location} handle",
        None,
        qs[0],
    )
    last_p, last_in = points[-1]
    q_back = run.ik(
        hand,
        last_p - np.r_[last_in * (0.12 if closing else 0.05), -0.05],
        last_in,
        f"back from the {location} handle",
        None,
        qs[-1],
    )
    m.gripper(hand, m.gripper_limits(hand)[1])
    m.arm_to(hand, q_pre, min_s=1.0)
    m.arm_to(hand, qs[0], min_s=0.8, speed=0.5)
    for k, q in enumerate(qs[1:], start=1):
        m.arm_to(hand, q, min_s=0.6, speed=0.5, through=k < len(qs) - 1)
    m.arm_to(hand, q_back, min_s=0.8)
    m.rest(hand)
    if closing:
        run.doors_open.discard(location)
    else:
        run.doors_open.add(location)
    _log_step(run, step, t0)


def _close(run: _Run, index: int, step: StepSpec) -> None:
    """``close``: :func:`_open` the other way round."""
    _open(run, index, step, closing=True)


def _over_target(
    run: _Run, hand: str, name: str, target: str, location: str
) -> tuple[np.ndarray, np.ndarray]:
    """Check ``hand`` holds ``name`` and ``target`` stands on ``location``; where above it to go, and it."""
    run.check_holding(hand, name)
    tgt = run.object_named(target)
    if tgt.facility != location:
        raise run.fail(f"{target!r} is on {tgt.facility or 'a hand'!r}, not {location!r}")
    run.check_at(location)
    tspec, ospec = run.kitchen.objects[target], run.kitchen.objects[name]
    above = tgt.position + np.array([0.0, 0.0, tspec.size[2] / 2 + ospec.size[2] / 2 + 0.06])
    return above, tgt.position


def _pour(run: _Run, index: int, step: StepSpec) -> None:
    """``pour``: hold the object above ``target``, tilt the wrist, wait, tilt it back."""
    m = run.motion
    hand, location = step.fields["hand"], step.fields["location"]
    name, target = step.fields["object"], step.fields["target"]
    above, _ = _over_target(run, hand, name, target, location)
    t0 = m.tick
    _ensure_stand(run, index)
    approach = m.heading()
    q_above = run.ik(hand, above, approach, f"above {target}", (0.0, 0.2, -0.2))
    m.arm_to(hand, q_above, min_s=1.2)
    roll = run.shared.wrist_roll_column[hand]
    side = 1.0 if run.shared.shoulder_y[hand] < 0 else -1.0
    q_tilt = m.q.copy()
    q_tilt[roll] += side * 1.9
    m.joint_move(q_tilt, min_s=1.2, speed=0.5)
    m.wait(float(run.rng.uniform(1.5, 3.0)))
    q_back = m.q.copy()
    q_back[roll] -= side * 1.9
    m.joint_move(q_back, min_s=1.2, speed=0.5)
    m.rest(hand)
    _log_step(run, step, t0)


def _stir(run: _Run, index: int, step: StepSpec) -> None:
    """``stir``: dip into ``target`` and circle in it three to five times."""
    m = run.motion
    hand, location = step.fields["hand"], step.fields["location"]
    name, target = step.fields["object"], step.fields["target"]
    above, center = _over_target(run, hand, name, target, location)
    t0 = m.tick
    _ensure_stand(run, index)
    approach = m.heading()
    q_above = run.ik(hand, above, approach, f"above {target}", (0.4, 0.6, 0.2, 0.8))
    pitch = (m.last_pitch,)
    tspec = run.kitchen.objects[target]
    dip = center + np.array([0.0, 0.0, tspec.size[2] / 2 + 0.02])
    ring: list[np.ndarray] = []
    for k in range(8):
        a = 2 * math.pi * k / 8
        ring.append(
            run.ik(
                hand,
                dip + 0.03 * np.array([math.cos(a), math.sin(a), 0.0]),
                approach,
                f"stirring {target}",
                pitch,
                ring[-1] if ring else q_above,
            )
        )
    m.arm_to(hand, q_above, min_s=1.2)
    m.arm_to(hand, ring[0], min_s=0.8, speed=0.5)
    rounds = int(run.rng.integers(3, 6))
    for r in range(rounds):
        for k in range(1, 9):
            last = r == rounds - 1 and k == 8
            m.arm_to(hand, ring[k % 8], min_s=0.18, speed=3.0, through=not last)
    m.arm_to(hand, q_above, min_s=0.8)
    m.rest(hand)
    _log_step(run, step, t0)


def _wipe(run: _Run, index: int, step: StepSpec) -> None:
    """``wipe``: sweep the held object over the top of ``location`` in four rows."""
    m = run.motion
    hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
    run.check_holding(hand, name)
    run.check_at(location)
    f = run.kitchen.facility(location)
    if f.container:
        raise run.fail(f"cannot wipe inside {location!r}")
    t0 = m.tick
    _ensure_stand(run, index)
    approach = m.heading()
    theta = float(m.pose[2])
    left = _left(theta)
    z = f.height + run.kitchen.objects[name].size[2] / 2
    center = np.array(f.center)
    normal = -approach
    corners = np.array(f.footprint())
    face = float(((corners - center) @ normal).max())
    half_face = float(np.abs((corners - center) @ left).max())
    shoulder = m.pose[:2] + left * run.shared.shoulder_y[hand]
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
    qs = [run.ik(hand, points[0], approach, f"the top of {location}")]
    pitch = (m.last_pitch,)
    for p in points[1:]:
        qs.append(run.ik(hand, p, approach, f"the top of {location}", pitch, qs[-1]))
    q_above = run.ik(
        hand, points[0] + np.array([0.0, 0.0, 0.08]), approach, f"above {location}", pitch, qs[0]
    )
    m.arm_to(hand, q_above, min_s=1.0)
    m.arm_to(hand, qs[0], min_s=0.6, speed=0.5)
    for k, q in enumerate(qs[1:], start=1):
        m.arm_to(hand, q, min_s=0.5, speed=1.5, through=k < len(qs) - 1)
    m.arm_to(hand, q_above, min_s=0.6)
    m.rest(hand)
    _log_step(run, step, t0)


def _shift(run: _Run, index: int, step: StepSpec, *, direction: float) -> None:
    """Push the object along the facility's front: ``direction`` 1 to the robot's left, -1 to its right."""
    m = run.motion
    hand, location, name = step.fields["hand"], step.fields["location"], step.fields["object"]
    run.check_hand(hand)
    obj = run.object_named(name)
    if obj.held_by or obj.facility != location:
        raise run.fail(f"{name!r} is not standing on {location!r}")
    if run.held(hand):
        raise run.fail(f"the {hand} hand holds {run.held(hand)!r}; shifting needs a free hand")
    run.check_at(location)
    run.check_reachable_inside(location)
    t0 = m.tick
    _ensure_stand(run, index)
    approach = m.heading()
    along = _left(float(m.pose[2])) * direction
    spec = run.kitchen.objects[name]
    f = run.kitchen.facility(location)
    center = np.array(f.center)
    corners = np.array(f.footprint())
    room = (
        float(((corners - center) @ along).max() - (obj.position[:2] - center) @ along)
        - spec.size[0] / 2
        - 0.03
    )
    shift = float(np.clip(run.rng.uniform(0.10, 0.18), 0.0, max(0.0, room)))
    contact = obj.position - np.r_[along * (_width(spec.size) / 2 + 0.015), 0.0]
    end = contact + np.r_[along * shift, 0.0]
    q_side = run.ik(hand, contact, approach, f"beside {name}")
    pitch = (m.last_pitch,)
    up = np.array([0.0, 0.0, 0.10])
    q_above = run.ik(hand, contact + up, approach, f"above {name}", pitch, q_side)
    q_mid = run.ik(hand, (contact + end) / 2, approach, f"shifting {name}", pitch, q_side)
    q_end = run.ik(hand, end, approach, f"shifting {name}", pitch, q_mid)
    q_up = run.ik(hand, end + up, approach, f"above {name}", pitch, q_end)
    m.gripper(hand, m.gripper_limits(hand)[1])
    m.arm_to(hand, q_above, min_s=1.0)
    m.arm_to(hand, q_side, min_s=0.8, speed=0.5)
    offset = obj.position - contact
    push = _Contact(name, hand, "pushed", m.tick, None, offset, location)
    run.contacts.append(push)
    m.arm_to(hand, q_mid, min_s=0.6, speed=0.4, through=True)
    m.arm_to(hand, q_end, min_s=0.6, speed=0.4)
    push.t1 = m.tick
    obj.position = end + offset
    m.arm_to(hand, q_up, min_s=0.6)
    m.rest(hand)
    _log_step(run, step, t0)


def _shift_left(run: _Run, index: int, step: StepSpec) -> None:
    """``shift-left``: :func:`_shift` to the robot's left."""
    _shift(run, index, step, direction=1.0)


def _shift_right(run: _Run, index: int, step: StepSpec) -> None:
    """``shift-right``: :func:`_shift` to the robot's right."""
    _shift(run, index, step, direction=-1.0)


#: What the robot does for each action of a scenario step (``wait`` lets time pass).
_ACTIONS: dict[str, Callable[[_Run, int, StepSpec], None]] = {
    "wait": _wait,
    "move": _move,
    "grasp": _grasp,
    "put-down": _put_down,
    "open": _open,
    "close": _close,
    "pour": _pour,
    "stir": _stir,
    "wipe": _wipe,
    "shift-left": _shift_left,
    "shift-right": _shift_right,
}


def _perform(run: _Run, index: int, step: StepSpec) -> None:
    """Do step ``index`` of the scenario, the head looking at what it works on."""
    run.motion.gaze = _gaze_for(run, index, step)
    _ACTIONS[step.action](run, index, step)
    run.motion.gaze = None
