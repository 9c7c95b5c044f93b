"""The robot's body as the simulator drives it, worked out once per robot.

IK solvers for each hand, the rest (carry) posture, the joint columns of each
arm, gripper, wrist roll and the head, how far the carried arms stick out (so
the base planner keeps them clear of tall furniture) and the default robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from review_app.robot import ArmIK, Robot, UnreachableError, load_robot
from review_app.world import Kitchen

from .planner import BASE_RADIUS_M, BasePlanner
from .profiles import _wrap

__all__: list[str] = []

#: Gripper opening (m) at the joint's upper limit; widths map linearly onto the joint.
GRIPPER_MAX_OPENING_M = 0.09
# Posture held fixed during a run (joints a robot lacks are ignored).
_POSTURE = {"torso_lift_joint": 0.30, "head_tilt_joint": 0.55}
#: Head pan and tilt joints: the head looks at what the hands work on.
_HEAD_JOINTS = ("head_pan_joint", "head_tilt_joint")
# The hand's carry/rest TCP in the base frame: forward, sideways (outwards), up.
_CARRY_TCP = (0.55, 0.30, 1.10)


@dataclass(frozen=True)
class _Shared:
    """Per-robot things worth computing once: IK solvers, rest postures."""

    ik: dict[str, ArmIK]
    rest: np.ndarray  # (J,) rest/carry joint vector
    shoulder_y: dict[str, float]  # lateral offset of each arm's first joint in the base frame
    arm_columns: dict[str, np.ndarray]
    gripper_column: dict[str, int]
    wrist_roll_column: dict[str, int]
    #: Horizontal reach of the carried arms from the base centre, metres (plus a margin).
    arm_reach_m: float = 0.0
    #: Facilities at least this tall are kept ``arm_reach_m`` from the base centre.
    arm_low_z_m: float = math.inf
    #: (K, 3) joint and TCP points of both arms at rest, base frame.
    arm_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    #: Columns of the head pan and tilt joints (-1 where the robot has none) and
    #: the tilt axis position in the base frame, for looking at what the hands do.
    head_columns: tuple[int, int] = (-1, -1)
    head_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)


_SHARED_CACHE: dict[int, tuple[Robot, _Shared]] = {}


def _shared(robot: Robot) -> _Shared:
    """What :class:`_Shared` holds for ``robot``, computed once per robot object."""
    cached = _SHARED_CACHE.get(id(robot))
    if cached is not None and cached[0] is robot:
        return cached[1]
    names = robot.required_joints
    col = {n: i for i, n in enumerate(names)}
    neutral = robot.neutral_joints()
    rest = np.array([neutral[n] for n in names])
    for n, v in _POSTURE.items():
        if n in col:
            lo, hi = robot.joint_limits(n)
            rest[col[n]] = float(np.clip(v, lo, hi))
    ik, shoulder_y, arm_cols, grip_col, roll_col = {}, {}, {}, {}, {}
    for hand in sorted(robot.hands):
        spec = robot.hand(hand)
        solver = ArmIK(robot, hand)
        ik[hand] = solver
        arm_cols[hand] = np.array([col[j] for j in solver.joints])
        grip_col[hand] = col[spec.gripper_joint]
        roll_col[hand] = col[solver.joints[-1]]
        rest[grip_col[hand]] = robot.joint_limits(spec.gripper_joint)[1]  # open at rest
    q0 = robot.configuration(dict(zip(names, rest, strict=True)), (0.0, 0.0, 0.0))
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, q0)
    for hand, solver in ik.items():
        first = robot.model.getJointId(solver.joints[0])
        y = float(data.oMi[first].translation[1])
        shoulder_y[hand] = y
        side = 1.0 if y >= 0 else -1.0
        target = np.array([_CARRY_TCP[0], side * _CARRY_TCP[1], _CARRY_TCP[2]])
        try:
            result = solver.reach(q0, target, (1.0, 0.0), what="its carry pose")
            rest[arm_cols[hand]] = _arm_angles(robot, solver, result.q, rest[arm_cols[hand]])
        except UnreachableError:
            pass  # keep the neutral arm: a robot we do not know well
    # How far the carried arms stick out, and from what height: furniture taller
    # than that is kept further from the base, so a turning base does not sweep
    # a hand or an elbow through it.
    q_rest = robot.configuration(dict(zip(names, rest, strict=True)), (0.0, 0.0, 0.0))
    pin.forwardKinematics(robot.model, data, q_rest)
    points = []
    for solver in ik.values():
        points += [data.oMi[robot.model.getJointId(j)].translation.copy() for j in solver.joints]
        points.append(solver.tcp_pose(q_rest).translation.copy())
    arm_points = np.array(points)
    reach = float(np.hypot(arm_points[:, 0], arm_points[:, 1]).max())
    out = np.hypot(arm_points[:, 0], arm_points[:, 1]) > BASE_RADIUS_M + 0.02
    low = float(arm_points[out, 2].min(initial=np.inf))
    pan, tilt = col.get(_HEAD_JOINTS[0], -1), col.get(_HEAD_JOINTS[1], -1)
    origin = (0.0, 0.0, 0.0)
    if tilt >= 0:
        t = data.oMi[robot.model.getJointId(_HEAD_JOINTS[1])].translation
        origin = (float(t[0]), float(t[1]), float(t[2]))
    shared = _Shared(
        ik,
        rest,
        shoulder_y,
        arm_cols,
        grip_col,
        roll_col,
        reach + 0.03,
        low - 0.05,
        arm_points,
        (pan, tilt),
        origin,
    )
    _SHARED_CACHE[id(robot)] = (robot, shared)
    return shared


def _arm_angles(robot: Robot, solver: ArmIK, q: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Joint angles of ``solver``'s arm in configuration ``q``; continuous joints unwrapped near ``previous``."""
    model = robot.model
    out = np.empty(len(solver.joints))
    for k, name in enumerate(solver.joints):
        jid = model.getJointId(name)
        iq = model.idx_qs[jid]
        if model.nqs[jid] == 1:
            out[k] = q[iq]
        else:
            angle = math.atan2(q[iq + 1], q[iq])
            out[k] = previous[k] + float(_wrap(angle - previous[k]))
    return out


def _planner_for(kitchen: Kitchen, shared: _Shared) -> BasePlanner:
    """The base planner for this body in ``kitchen``: it keeps the carried arms clear too."""
    return BasePlanner(
        kitchen,
        reach_radius=shared.arm_reach_m,
        reach_height=shared.arm_low_z_m,
        arm_points=shared.arm_points,
    )


_DEFAULT_ROBOT: Robot | None = None


def _default_robot() -> Robot:
    """The bundled PR2, loaded once."""
    global _DEFAULT_ROBOT
    if _DEFAULT_ROBOT is None:
        _DEFAULT_ROBOT = load_robot()
    return _DEFAULT_ROBOT
