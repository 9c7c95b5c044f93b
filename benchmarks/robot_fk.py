"""Forward kinematics of the whole PR2 per frame (budget: under 20 us)."""

from __future__ import annotations

import time

import numpy as np

from review_app.robot import load_robot


def run(*, quick: bool = False) -> dict[str, float | str]:
    robot = load_robot()
    rng = np.random.default_rng(0)
    n = 2_000 if quick else 50_000
    names = robot.required_joints
    lo = np.array([max(robot.joint_limits(j)[0], -3.0) for j in names])
    hi = np.array([min(robot.joint_limits(j)[1], 3.0) for j in names])
    values = lo + (hi - lo) * rng.random((n, len(names)))
    bases = rng.random((n, 3)) * [5.0, 5.0, 6.28]
    t0 = time.perf_counter()
    qs = robot.configurations(names, values, bases)
    t_config = time.perf_counter() - t0
    t0 = time.perf_counter()
    for q in qs:
        robot.forward_kinematics(q)
    t_fk = time.perf_counter() - t0
    return {
        "fk_all_frames_us_per_frame": t_fk / n * 1e6,
        "configurations_us_per_sample": t_config / n * 1e6,
        "budget_fk_all_frames_us_per_frame": 20.0,
        "frames": float(n),
    }
