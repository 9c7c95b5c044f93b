"""The TCP's forward kinematics at every sample of a motion (the hand's path) against Pinocchio's."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from review_app.memory.hand_moves import Kinematics, _tcp_chain
from review_app.robot import load_robot


def _random_log(robot, names: list[str], n: int, seed: int) -> SimpleNamespace:
    """``n`` samples of ``names`` within their limits and of base poses: what Kinematics reads of an episode."""
    rng = np.random.default_rng(seed)
    columns = []
    for name in names:
        low, high = robot.joint_limits(name)
        low, high = max(low, -np.pi), min(high, np.pi)  # continuous joints: one turn
        columns.append(rng.uniform(low, high, n))
    base = np.column_stack((rng.uniform(-3, 3, n), rng.uniform(-3, 3, n), rng.uniform(-np.pi, np.pi, n)))
    return SimpleNamespace(
        joint_names=tuple(names), joint_positions=np.column_stack(columns), base_poses=base
    )


@pytest.mark.parametrize(("robot_name", "hand"), [("pr2", "right"), ("pr2", "left"), ("panda", "right")])
def test_tcp_at_every_sample_is_pinocchios(robot_name, hand):
    robot = load_robot(robot_name)
    steps, _ = _tcp_chain(robot.model, robot.hand(hand).tcp_frame)
    assert steps, "the chain is composed with numpy, not left to Pinocchio"
    # every actuated joint logged but the chain's second one (held at its neutral value, as in
    # Robot.configurations); mimics derived from their sources
    chain = [name for name, *_ in steps]
    names = [n for n in robot.required_joints if n != chain[1]]
    log = _random_log(robot, names, 400, seed=len(hand))
    kin = Kinematics(robot, log)
    idx = np.arange(400)
    expected = kin.tcp_world(idx, hand)  # one Pinocchio FK per sample
    assert np.abs(kin.tcp_world_every(idx, hand) - expected).max() < 1e-12
    picked = np.array([3, 3, 7, 399])  # any samples, repeated ones too
    assert np.abs(kin.tcp_world_every(picked, hand) - expected[picked]).max() < 1e-12
