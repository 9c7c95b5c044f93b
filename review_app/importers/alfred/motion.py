"""The stand-in PR2's motion: keyframes of the base, head, arms and grippers, sampled at the episode's rate.

The base follows the grid actions (``MoveAhead`` 0.25 m, ``RotateLeft``/
``RotateRight`` 90 deg), the head the ``LookUp``/``LookDown`` actions; an arm
reaches by inverse kinematics where the PR2 can reach, by a fixed joint-space
reach where it cannot. Heading theta = 90 deg - THOR rotation.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from review_app.robot import Robot

from .config import AlfredConfig

__all__: list[str] = []

_GRID_M = 0.25


class _Motion:
    """Keyframes of the stand-in PR2: time, base pose and every URDF joint."""

    def __init__(
        self,
        robot: Robot,
        config: AlfredConfig,
        t0: float,
        base: tuple[float, float, float],
        horizon_deg: float,
    ):
        self.robot = robot
        self.config = config
        self.names = robot.joint_names
        self.index = {n: k for k, n in enumerate(self.names)}
        neutral = robot.neutral_joints()
        self.joints = np.array([neutral[n] for n in self.names])
        self.base = np.array(base, dtype=float)
        self.t = t0
        for side in ("l", "r"):
            self.set_arm(side, config.poses["tucked"])
        self.set_gripper("l", config.gripper_open_rad)
        self.set_gripper("r", config.gripper_open_rad)
        self.set_joint("head_tilt_joint", math.radians(horizon_deg))
        self.set_joint("torso_lift_joint", float(config.doc.get("torso_lift_m", 0.2)))
        self.keys_t: list[float] = []
        self.keys_base: list[np.ndarray] = []
        self.keys_joints: list[np.ndarray] = []
        self.key(0.0)
        self._ik: dict[str, Any] = {}
        self.ik_reaches = 0
        self.fixed_reaches = 0

    # state
    def set_joint(self, name: str, value: float) -> None:
        if name in self.index:
            lo, hi = self.robot.joint_limits(name)
            self.joints[self.index[name]] = float(np.clip(value, lo, hi))

    def joint(self, name: str) -> float:
        return float(self.joints[self.index[name]])

    def set_arm(self, side: str, pose: dict[str, float]) -> None:
        for name, value in pose.items():
            self.set_joint(f"{side}_{name}", float(value))

    def set_gripper(self, side: str, value: float) -> None:
        source = f"{side}_gripper_l_finger_joint"
        self.set_joint(source, value)
        for name, mimic in self.robot.mimics.items():
            if mimic.source == source:
                self.set_joint(name, mimic.multiplier * value + mimic.offset)
        for name, mimic in self.robot.mimics.items():  # second level (tips follow fingers)
            if mimic.source in self.index and mimic.source != source and name.startswith(side):
                self.set_joint(name, mimic.multiplier * self.joint(mimic.source) + mimic.offset)

    def key(self, duration_s: float) -> float:
        self.t += max(duration_s, 0.0)
        if self.keys_t and self.t <= self.keys_t[-1]:
            self.t = self.keys_t[-1] + 1e-3
        self.keys_t.append(self.t)
        self.keys_base.append(self.base.copy())
        self.keys_joints.append(self.joints.copy())
        return self.t

    def configuration(self) -> np.ndarray:
        return self.robot.configurations(self.names, self.joints[None, :], self.base[None, :])[0]

    def tcp(self, hand: str) -> tuple[float, float, float]:
        p = self.robot.tcp_positions(self.configuration()[None, :], hand)[0]
        return (float(p[0]), float(p[1]), float(p[2]))

    # arm
    def reach(self, hand: str, target: tuple[float, float, float]) -> float:
        """Move ``hand`` toward ``target``; returns how far the TCP ends from it (m)."""
        side = hand[0]
        goal = np.asarray(target, dtype=float)
        q = self.configuration()
        shoulder = self.robot.frame_pose(q, f"{side}_shoulder_pan_link")[:3, 3]
        offset = goal - shoulder
        distance = float(np.linalg.norm(offset))
        limit = float(self.config.max_reach_m)
        aim = shoulder + offset * (limit / distance) if distance > limit else goal
        heading = (math.cos(self.base[2]), math.sin(self.base[2]))
        from review_app.robot import ArmIK, UnreachableError

        solved = False
        ik = self._ik.get(hand) or ArmIK(self.robot, hand)
        self._ik[hand] = ik
        try:
            result = ik.reach(q, aim, heading, what="the object")
            self._apply(result.q, ik.joints)
            solved = True
        except UnreachableError:
            solved = False
        if solved:
            self.ik_reaches += 1
        else:
            self.fixed_reaches += 1
            self.set_arm(side, self.config.poses["reach"])
        self.key(float(self.config.reach_s))
        return float(np.linalg.norm(np.asarray(self.tcp(hand)) - goal))

    def _apply(self, q: np.ndarray, names: tuple[str, ...]) -> None:
        model = self.robot.model
        for name in names:
            jid = model.getJointId(name)
            iq, nq = int(model.idx_qs[jid]), int(model.nqs[jid])
            value = float(q[iq]) if nq == 1 else math.atan2(float(q[iq + 1]), float(q[iq]))
            self.set_joint(name, value)

    def retract(self, hand: str, pose: str) -> float:
        self.set_arm(hand[0], self.config.poses[pose])
        return self.key(float(self.config.retract_s))

    def sample(self, rate_hz: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        keys_t = np.asarray(self.keys_t)
        t = np.arange(keys_t[0], keys_t[-1], 1.0 / rate_hz)
        if t[-1] < keys_t[-1]:
            t = np.append(t, keys_t[-1])
        bases = np.asarray(self.keys_base)
        joints = np.asarray(self.keys_joints)
        base = np.column_stack([np.interp(t, keys_t, bases[:, k]) for k in range(3)])
        pos = np.column_stack([np.interp(t, keys_t, joints[:, k]) for k in range(joints.shape[1])])
        return t, pos, base


def _navigate(motion: _Motion, cfg: AlfredConfig, name: str, api: dict[str, Any]) -> None:
    if name.startswith("Move"):
        magnitude = float(api.get("moveMagnitude", _GRID_M))
        heading = (
            float(motion.base[2])
            + {
                "MoveAhead": 0.0,
                "MoveBack": math.pi,
                "MoveLeft": math.pi / 2,
                "MoveRight": -math.pi / 2,
            }[name]
        )
        motion.base[0] += magnitude * math.cos(heading)
        motion.base[1] += magnitude * math.sin(heading)
        motion.key(magnitude / float(cfg.move_speed_m_s))
    elif name.startswith("Rotate"):
        degrees = float(api.get("degrees", 90.0))
        sign = 1.0 if name == "RotateLeft" else -1.0
        motion.base[2] += sign * math.radians(degrees)
        motion.key(degrees / float(cfg.turn_speed_deg_s))
    else:  # LookUp / LookDown: THOR horizon grows looking down, as the PR2 head tilt does
        degrees = float(api.get("degrees", 15.0))
        sign = 1.0 if name == "LookDown" else -1.0
        motion.set_joint("head_tilt_joint", motion.joint("head_tilt_joint") + sign * math.radians(degrees))
        motion.key(degrees / float(cfg.look_speed_deg_s))
