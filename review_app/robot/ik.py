"""Arm inverse kinematics: damped least squares on the TCP frame Jacobian.

Only the joints between a hand's arm base frame and its TCP move (for the PR2:
the seven arm joints; torso, head and base stay where the seed has them).
Each step solves ``dq = J^T (J J^T + lambda^2 I)^-1 e`` for the 6-D pose error
``e`` of the TCP (local frame, orientation weighted down), integrates on the
configuration manifold and clips bounded joints into their limits, so every
solution respects the URDF's limits. Continuous joints are unbounded.

The simulator solves only at keyframes (approach, grasp, lift, ...) and
interpolates in joint space between them, so IK speed matters little.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from review_app.errors import ReviewAppError
from review_app.robot.model import Robot

__all__ = ["ArmIK", "IKResult", "UnreachableError", "grasp_rotation"]


class UnreachableError(ReviewAppError):
    """A hand cannot reach a wanted pose from where the base stands."""


@dataclass(frozen=True)
class IKResult:
    """One IK solve: the configuration and how close it got."""

    q: np.ndarray
    converged: bool
    position_error_m: float
    rotation_error_rad: float
    iterations: int
    #: Downward pitch of the gripper the solution uses (for :meth:`ArmIK.reach`).
    pitch_rad: float = 0.0


def grasp_rotation(approach_xy: tuple[float, float] | np.ndarray, pitch_rad: float = 0.0) -> np.ndarray:
    """3x3 TCP orientation pointing along a horizontal direction, tilted down by ``pitch_rad``.

    The TCP's x axis (out of the fingers) points along ``approach_xy`` tilted
    down, its z axis stays as close to world up as it can, so the fingers close
    sideways (along the TCP's y axis).
    """
    a = np.array([approach_xy[0], approach_xy[1], 0.0], dtype=float)
    a /= np.linalg.norm(a)
    x = a * math.cos(pitch_rad) + np.array([0.0, 0.0, -math.sin(pitch_rad)])
    y = np.cross(np.array([0.0, 0.0, 1.0]), x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    return np.column_stack([x, y, z])


class ArmIK:
    """IK for one hand of a robot.

    Args:
        robot: the loaded robot.
        hand: hand name (``left``/``right``).
    """

    def __init__(self, robot: Robot, hand: str) -> None:
        self.robot = robot
        spec = robot.hand(hand)
        self.hand = hand
        model = robot.model
        self._model = model
        self._data = model.createData()
        self._tcp = int(model.getFrameId(spec.tcp_frame))
        base_joint = int(model.frames[model.getFrameId(spec.arm_base_frame)].parentJoint)
        chain = []
        j = int(model.frames[self._tcp].parentJoint)
        while j > 0 and j != base_joint:
            chain.append(j)
            j = int(model.parents[j])
        if j != base_joint:
            raise UnreachableError(f"hand {hand!r}: {spec.arm_base_frame} is not above {spec.tcp_frame}")
        chain.reverse()
        #: Names of the joints this IK moves, from the arm base outwards.
        self.joints = tuple(model.names[j] for j in chain)
        self._v_idx = np.array(
            [model.idx_vs[j] + k for j in chain for k in range(model.nvs[j])],
            dtype=int,
        )
        bounded = [j for j in chain if model.nqs[j] == 1]
        self._bounded_q = np.array([model.idx_qs[j] for j in bounded], dtype=int)
        self._lower = model.lowerPositionLimit[self._bounded_q].copy()
        self._upper = model.upperPositionLimit[self._bounded_q].copy()

    def random_configuration(self, q: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """``q`` with this arm's joints drawn uniformly within their limits (continuous: within +-pi)."""
        model = self._model
        out = np.array(q, dtype=float)
        for name in self.joints:
            jid = model.getJointId(name)
            iq = model.idx_qs[jid]
            if model.nqs[jid] == 1:
                out[iq] = rng.uniform(model.lowerPositionLimit[iq], model.upperPositionLimit[iq])
            else:
                angle = rng.uniform(-math.pi, math.pi)
                out[iq], out[iq + 1] = math.cos(angle), math.sin(angle)
        return out

    def tcp_pose(self, q: np.ndarray) -> pin.SE3:
        """The TCP pose in the world for configuration ``q``."""
        pin.forwardKinematics(self._model, self._data, q)
        return pin.updateFramePlacement(self._model, self._data, self._tcp).copy()

    def solve(
        self,
        q_seed: np.ndarray,
        target: pin.SE3,
        *,
        rotation_weight: float = 0.4,
        tolerance_m: float = 5e-4,
        tolerance_rad: float = 5e-3,
        max_iterations: int = 200,
    ) -> IKResult:
        """Move the arm joints of ``q_seed`` so the TCP reaches ``target`` (world frame)."""
        model, data = self._model, self._data
        q = np.array(q_seed, dtype=float)
        weights = np.array([1.0, 1.0, 1.0, rotation_weight, rotation_weight, rotation_weight])
        damping = 1e-2
        err_norm_prev = math.inf
        best_norm, best_it = math.inf, 0
        pos_err = rot_err = math.inf
        eye = np.eye(6)
        dv = np.zeros(model.nv)
        v_idx = self._v_idx
        for it in range(max_iterations):
            pin.forwardKinematics(model, data, q)
            current = pin.updateFramePlacement(model, data, self._tcp)
            error_se3 = current.actInv(target)
            err = pin.log6(error_se3).vector
            # Report errors in the world: position distance and rotation angle.
            d = target.translation - current.translation
            pos_err = math.sqrt(float(d @ d))
            rot_err = math.sqrt(float(err[3:] @ err[3:]))
            if pos_err < tolerance_m and rot_err < tolerance_rad:
                return IKResult(q, True, pos_err, rot_err, it)
            we = weights * err
            err_norm = math.sqrt(float(we @ we))
            if err_norm < best_norm * 0.995:
                best_norm, best_it = err_norm, it
            elif it - best_it > 25:
                break  # stuck (a limit or out of reach): let the caller try another seed
            jac = pin.computeFrameJacobian(model, data, q, self._tcp, pin.LOCAL)[:, v_idx]
            wj = weights[:, None] * (pin.Jlog6(error_se3) @ jac)
            damping = max(damping * 0.5, 1e-4) if err_norm < err_norm_prev else min(damping * 3.0, 1.0)
            err_norm_prev = err_norm
            dv[v_idx] = wj.T @ np.linalg.solve(wj @ wj.T + damping * damping * eye, we)
            q = pin.integrate(model, q, dv)
            q[self._bounded_q] = np.clip(q[self._bounded_q], self._lower, self._upper)
        return IKResult(q, False, pos_err, rot_err, it + 1)

    def _walk(self, q_seed: np.ndarray, target: pin.SE3, steps: int = 5) -> IKResult:
        """Solve for ``target`` by following a straight TCP path from the seed's pose."""
        start = self.tcp_pose(q_seed)
        q = np.array(q_seed, dtype=float)
        for k in range(1, steps):
            q = self.solve(q, pin.SE3.Interpolate(start, target, k / steps), max_iterations=60).q
        return self.solve(q, target)

    def reach(
        self,
        q_seed: np.ndarray,
        position: np.ndarray | tuple[float, float, float],
        approach_xy: np.ndarray | tuple[float, float],
        *,
        pitches_rad: tuple[float, ...] = (0.0, 0.25, 0.5, -0.25, 0.8, 1.1),
        what: str = "target",
        restarts: int = 12,
        accept_m: float = 0.004,
        accept_rad: float = 0.08,
    ) -> IKResult:
        """Reach ``position`` with the gripper pointing along ``approach_xy``.

        Tries a few downward pitches from the seed, then from random seeds
        (a fixed random sequence, so answers are reproducible), and keeps the
        first that converges; failing that, the best one if it is within
        ``accept_m`` and ``accept_rad`` of the target.

        Raises:
            UnreachableError: when none does.
        """
        best: IKResult | None = None
        seeds = [np.asarray(q_seed, dtype=float)]
        rng = np.random.default_rng(0)  # fixed: the same question gets the same answer
        for attempt in range(restarts + 1):
            if attempt > 0:
                seeds.append(self.random_configuration(q_seed, rng))
            for pitch in pitches_rad:
                target = pin.SE3(grasp_rotation(approach_xy, pitch), np.asarray(position, dtype=float))
                result = self.solve(seeds[-1], target)
                if not result.converged and attempt == 0:
                    # Walk there from the seed in small steps: stays on the seed's arm branch.
                    result = self._walk(seeds[-1], target)
                if result.converged:
                    return IKResult(
                        result.q,
                        True,
                        result.position_error_m,
                        result.rotation_error_rad,
                        result.iterations,
                        pitch,
                    )
                if best is None or result.position_error_m < best.position_error_m:
                    best = IKResult(
                        result.q,
                        False,
                        result.position_error_m,
                        result.rotation_error_rad,
                        result.iterations,
                        pitch,
                    )
        assert best is not None
        if best.position_error_m <= accept_m and best.rotation_error_rad <= accept_rad:
            return best  # close enough: a keyframe, not a measurement
        p = np.asarray(position, dtype=float)
        raise UnreachableError(
            f"the {self.hand} hand cannot reach {what} at ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m "
            f"(closest {best.position_error_m * 1000:.0f} mm away)"
        )
