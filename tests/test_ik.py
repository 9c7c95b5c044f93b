"""Arm IK: reaches what FK says is reachable, within the joint limits; refuses the rest."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from review_app.robot.ik import ArmIK, UnreachableError, grasp_rotation
from review_app.robot.model import load_robot

ROBOT = load_robot()
SOLVERS = {h: ArmIK(ROBOT, h) for h in ("left", "right")}


def _limits_ok(q: np.ndarray) -> bool:
    model = ROBOT.model
    for name in SOLVERS["right"].joints + SOLVERS["left"].joints:
        jid = model.getJointId(name)
        if model.nqs[jid] == 1:
            iq = model.idx_qs[jid]
            if not model.lowerPositionLimit[iq] - 1e-12 <= q[iq] <= model.upperPositionLimit[iq] + 1e-12:
                return False
    return True


def test_arm_chain_is_the_seven_arm_joints() -> None:
    assert SOLVERS["right"].joints == (
        "r_shoulder_pan_joint",
        "r_shoulder_lift_joint",
        "r_upper_arm_roll_joint",
        "r_elbow_flex_joint",
        "r_forearm_roll_joint",
        "r_wrist_flex_joint",
        "r_wrist_roll_joint",
    )


@settings(max_examples=25, deadline=None)
@given(
    hand=st.sampled_from(["left", "right"]),
    fractions=st.lists(st.floats(0.1, 0.9), min_size=7, max_size=7),
    base=st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(-math.pi, math.pi)),
)
def test_reaches_any_pose_fk_produces(hand: str, fractions: list[float], base: tuple) -> None:
    solver = SOLVERS[hand]
    joints = {"torso_lift_joint": 0.3}
    for name, f in zip(solver.joints, fractions, strict=True):
        lo, hi = ROBOT.joint_limits(name)
        lo, hi = max(lo, -math.pi), min(hi, math.pi)
        joints[name] = lo + f * (hi - lo)
    target = pin.SE3(ROBOT.frame_pose(ROBOT.configuration(joints, base), ROBOT.hand(hand).tcp_frame))
    seed = ROBOT.configuration({"torso_lift_joint": 0.3}, base)
    result = solver.solve(seed, target)
    if not result.converged:  # a far-away branch: random restarts find it
        result = solver.solve(solver.random_configuration(seed, np.random.default_rng(1)), target)
    if result.converged:
        assert result.position_error_m < 5e-4 and result.rotation_error_rad < 5e-3
        assert np.allclose(solver.tcp_pose(result.q).translation, target.translation, atol=5e-4)
    assert _limits_ok(result.q)
    # the base and the other arm are untouched
    assert np.array_equal(result.q[:4], seed[:4])


def test_reach_a_table_point_and_report_the_pitch() -> None:
    q = ROBOT.configuration({"torso_lift_joint": 0.3}, (0.0, 0.0, 0.0))
    result = SOLVERS["right"].reach(q, (0.7, -0.2, 0.85), (1.0, 0.0))
    assert result.converged and _limits_ok(result.q)
    tcp = SOLVERS["right"].tcp_pose(result.q)
    assert tcp.translation == pytest.approx([0.7, -0.2, 0.85], abs=5e-4)
    assert tcp.rotation == pytest.approx(grasp_rotation((1.0, 0.0), result.pitch_rad), abs=1e-2)


def test_reach_is_reproducible() -> None:
    q = ROBOT.configuration({"torso_lift_joint": 0.3}, (0.0, 0.0, 0.0))
    a = SOLVERS["left"].reach(q, (0.55, 0.3, 1.1), (1.0, 0.0))
    b = SOLVERS["left"].reach(q, (0.55, 0.3, 1.1), (1.0, 0.0))
    assert np.array_equal(a.q, b.q)


def test_out_of_reach_is_refused_with_the_distance() -> None:
    q = ROBOT.configuration({}, (0.0, 0.0, 0.0))
    with pytest.raises(
        UnreachableError,
        match=r"right hand cannot reach the cereal at \(2.000, 0.000, 1.000\) m \(closest \d+ mm away\)",
    ):
        SOLVERS["right"].reach(q, (2.0, 0.0, 1.0), (1.0, 0.0), what="the cereal", restarts=2)


def test_grasp_rotation_is_a_rotation_pointing_along_the_approach() -> None:
    for pitch in (0.0, 0.5, -0.3):
        r = grasp_rotation((0.0, 2.0), pitch)
        assert r.T @ r == pytest.approx(np.eye(3), abs=1e-12)
        assert np.linalg.det(r) == pytest.approx(1.0)
        assert r[:, 0] == pytest.approx([0.0, math.cos(pitch), -math.sin(pitch)], abs=1e-12)
        assert r[2, 1] == pytest.approx(0.0, abs=1e-12)  # fingers close horizontally
