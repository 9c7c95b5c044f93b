"""The robot's motion as a run records it: joint keyframes and base moves, tick by tick.

:class:`_Motion` is what the actions move the robot with: all joints to a new
configuration with a minimum-jerk profile, an arm with the head looking at
what it works on, a gripper, IK for a hand, and the base turning and driving
along straight-line targets (each one logged as a base target), braking early
for an aborted move. :mod:`review_app.simulate.profiles` samples what it records.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from review_app.robot import Robot, UnreachableError

from .body import GRIPPER_MAX_OPENING_M, _arm_angles, _Shared
from .profiles import _DT, _BaseMove, _Key, _trapezoid, _trapezoid_s, _wrap

__all__: list[str] = []

# Motion limits (SI). Seeds scale them a little so runs differ.
_BASE_SPEED = 0.5
_BASE_ACCEL = 0.5
_DOCK_SPEED = 0.2
_TURN_SPEED = 1.0
_TURN_ACCEL = 1.5
_JOINT_SPEED = 1.0  # rad/s peak of a minimum-jerk joint move
_GRIPPER_S = 0.25


def _left(theta: float) -> np.ndarray:
    """The unit vector pointing left of heading ``theta`` (radians)."""
    return np.array([-math.sin(theta), math.cos(theta)])


class _Motion:
    """Joint keyframes and base moves recorded so far, up to :attr:`tick`, and the robot's pose there."""

    def __init__(self, robot: Robot, shared: _Shared, pose: np.ndarray) -> None:
        self.robot = robot
        self.shared = shared
        self.names = robot.required_joints
        self.tick = 0
        self.q = shared.rest.copy()
        self.keys: list[_Key] = [_Key(0, self.q.copy())]
        self.pose = pose
        self.start_pose = tuple(float(v) for v in pose)
        self.base_moves: list[_BaseMove] = []
        self.targets: list[tuple[int, float, float, float]] = []
        #: This step's speed factor (the seed varies it) and what the head looks at meanwhile.
        self.speed = 1.0
        self.gaze: np.ndarray | None = None
        #: Wrist pitch of the last IK solution, kept through the keyframes of one motion.
        self.last_pitch = 0.0

    def heading(self) -> np.ndarray:
        """The unit vector the base faces."""
        return np.array([math.cos(self.pose[2]), math.sin(self.pose[2])])

    def config(self, q: np.ndarray | None = None) -> np.ndarray:
        """The Pinocchio configuration of joints ``q`` (default: now) at the current base pose."""
        values = self.q if q is None else q
        return self.robot.configuration(dict(zip(self.names, values, strict=True)), tuple(self.pose))

    def hold(self) -> None:
        """Hold the joints still until now: a keyframe at this tick, if there is none."""
        if self.keys[-1].tick < self.tick:
            self.keys.append(_Key(self.tick, self.q.copy()))

    def joint_move(
        self, q_new: np.ndarray, *, min_s: float = 0.5, through: bool = False, speed: float = 1.0
    ) -> None:
        """Move all joints to ``q_new`` with a minimum-jerk profile."""
        self.hold()
        change = np.abs(q_new - self.q)
        change[[c for c in self.shared.head_columns if c >= 0]] = 0.0  # the head keeps up with the arm
        delta = float(change.max())
        duration = max(min_s, 1.875 * delta / (_JOINT_SPEED * speed * self.speed))
        n = max(1, int(round(duration / _DT)))
        self.tick += n
        self.q = np.array(q_new, dtype=float)
        self.keys.append(_Key(self.tick, self.q.copy(), through))

    def arm_to(self, hand: str, angles: np.ndarray, *, look: bool = True, **kw: Any) -> None:
        """Move ``hand``'s arm to ``angles``, the head looking at :attr:`gaze` (or ahead)."""
        q_new = self.q.copy()
        q_new[self.shared.arm_columns[hand]] = angles
        pan, tilt = self.shared.head_columns
        if pan >= 0 and tilt >= 0:
            if look and self.gaze is not None:
                q_new[pan], q_new[tilt] = self.look_at(self.gaze)
            else:
                q_new[pan], q_new[tilt] = self.shared.rest[pan], self.shared.rest[tilt]
        self.joint_move(q_new, **kw)

    def rest(self, hand: str) -> None:
        """Fold ``hand``'s arm back to its carry pose, the head looking ahead."""
        self.arm_to(hand, self.shared.rest[self.shared.arm_columns[hand]], min_s=0.8, look=False)

    def look_at(self, point: np.ndarray) -> tuple[float, float]:
        """Head pan and tilt (within limits) that point the head at world ``point``."""
        x, y, theta = self.pose
        c, s = math.cos(theta), math.sin(theta)
        dx, dy = point[0] - x, point[1] - y
        bx, by = c * dx + s * dy, -s * dx + c * dy
        ox, oy, oz = self.shared.head_origin
        pan = math.atan2(by - oy, bx - ox)
        tilt = math.atan2(oz - point[2], math.hypot(bx - ox, by - oy))
        names = self.names
        pan_col, tilt_col = self.shared.head_columns
        lo, hi = self.robot.joint_limits(names[pan_col])
        pan = float(np.clip(pan, lo, hi))
        lo, hi = self.robot.joint_limits(names[tilt_col])
        return pan, float(np.clip(tilt, lo, hi))

    def gripper(self, hand: str, value: float) -> None:
        """Open or close ``hand``'s gripper to joint value ``value``."""
        col = self.shared.gripper_column[hand]
        if abs(self.q[col] - value) < 1e-9:
            return
        q_new = self.q.copy()
        q_new[col] = value
        self.joint_move(q_new, min_s=_GRIPPER_S * self.speed, speed=4.0)

    def gripper_limits(self, hand: str) -> tuple[float, float]:
        """``hand``'s gripper joint limits: closed, open."""
        return self.robot.joint_limits(self.robot.hand(hand).gripper_joint)

    def gripper_for_width(self, hand: str, width_m: float) -> float:
        """The gripper joint value that closes ``hand`` on an object ``width_m`` wide."""
        lo, hi = self.gripper_limits(hand)
        return lo + (hi - lo) * float(np.clip(width_m / GRIPPER_MAX_OPENING_M, 0.05, 1.0))

    def wait(self, seconds: float) -> None:
        """Let ``seconds`` pass without moving."""
        self.hold()
        self.tick += max(0, int(round(seconds / _DT)))

    def ik(
        self,
        hand: str,
        position: np.ndarray,
        approach: np.ndarray,
        what: str,
        pitches: tuple[float, ...] | None = None,
        seed: np.ndarray | None = None,
    ) -> np.ndarray:
        """Arm angles putting ``hand``'s TCP at ``position``, seeded from ``seed`` (default: now).

        Tries the wanted wrist ``pitches`` first, then any pitch; raises the
        first :class:`~review_app.robot.UnreachableError` where nothing reaches.
        """
        solver = self.shared.ik[hand]
        kw: dict[str, Any] = {"what": what}
        if pitches is not None:
            kw["pitches_rad"] = pitches
        q_seed = self.q.copy()
        if seed is not None:
            q_seed[self.shared.arm_columns[hand]] = seed
        config = self.config(q_seed)
        try:
            result = solver.reach(config, np.asarray(position, dtype=float), approach, **kw)
        except UnreachableError as exc:
            if pitches is None:
                raise
            try:  # the wanted pitch does not work here: any pitch will do
                result = solver.reach(config, np.asarray(position, dtype=float), approach, what=what)
            except UnreachableError:
                raise exc from None
        self.last_pitch = result.pitch_rad
        return _arm_angles(self.robot, solver, result.q, q_seed[self.shared.arm_columns[hand]])

    def target(self, x: float, y: float, theta: float) -> None:
        """Log a new straight-line base target (the segmenter's ground truth)."""
        self.targets.append((self.tick, float(x), float(y), float(_wrap(theta))))

    def turn(self, theta: float) -> None:
        """Turn the base in place to heading ``theta`` (trapezoidal profile)."""
        start = tuple(self.pose)
        delta = float(_wrap(theta - self.pose[2]))
        if abs(delta) < 1e-4:
            self.pose[2] = float(_wrap(theta))
            return
        speed = _TURN_SPEED * self.speed
        duration, peak = _trapezoid(abs(delta), speed, _TURN_ACCEL)
        n = max(1, int(math.ceil(duration / _DT)))
        end = (start[0], start[1], start[2] + delta)
        self.base_moves.append(_BaseMove(self.tick, n, "turn", start, end, abs(delta), peak, _TURN_ACCEL))
        self.tick += n
        self.pose = np.array([end[0], end[1], float(_wrap(end[2]))])

    def drive(self, x: float, y: float, *, speed: float = _BASE_SPEED) -> None:
        """Drive the base straight to ``(x, y)`` keeping its heading (trapezoidal profile)."""
        start = tuple(self.pose)
        dist = math.dist(start[:2], (x, y))
        if dist < 1e-4:
            return
        duration, peak = _trapezoid(dist, speed * self.speed, _BASE_ACCEL)
        n = max(1, int(math.ceil(duration / _DT)))
        end = (x, y, start[2])
        self.base_moves.append(_BaseMove(self.tick, n, "drive", start, end, dist, peak, _BASE_ACCEL))
        self.tick += n
        self.pose = np.array([x, y, self.pose[2]])

    def segment(
        self,
        x: float,
        y: float,
        theta_end: float | None = None,
        *,
        speed: float = _BASE_SPEED,
        reverse: bool = False,
    ) -> None:
        """One straight-line target: turn towards it (unless reversing), drive, then turn to ``theta_end``."""
        if math.dist(self.pose[:2], (x, y)) < 1e-3 and (
            theta_end is None or abs(_wrap(theta_end - self.pose[2])) < 1e-3
        ):
            return
        heading = math.atan2(y - self.pose[1], x - self.pose[0])
        if reverse:
            heading = float(self.pose[2])
        self.hold()
        self.target(x, y, heading if theta_end is None else theta_end)
        if math.dist(self.pose[:2], (x, y)) >= 1e-3 and not reverse:
            self.turn(heading)
        self.drive(x, y, speed=speed)
        if theta_end is not None:
            self.turn(theta_end)

    def brake(self, t_abort: int, n_moves: int) -> None:
        """Cut the base moves from ``n_moves`` on at ``t_abort``: brake to a stop, drop the rest.

        A drive in its speed-up or cruise phase brakes at the same deceleration
        (the profile up to ``t_abort`` is unchanged); a turn, or a drive already
        braking, completes. Joint keyframes after the stop go; the stop is a base target.
        """
        kept = [m for m in self.base_moves[n_moves:] if m.t0 <= t_abort]
        if kept and kept[-1].t0 + kept[-1].n > t_abort and kept[-1].kind == "drive":
            m = kept[-1]
            t_rel = (t_abort - m.t0) * _DT
            total = _trapezoid(m.distance, m.peak, m.accel)[0]
            t_acc = m.peak / m.accel
            if t_rel < total - t_acc:
                v_now = min(m.accel * t_rel, m.peak)
                s_now = float(_trapezoid_s(np.array([t_rel]), m.distance, m.peak, m.accel)[0])
                stop = min(m.distance, s_now + v_now * v_now / (2 * m.accel))
                frac = stop / m.distance
                end = (
                    m.start[0] + frac * (m.end[0] - m.start[0]),
                    m.start[1] + frac * (m.end[1] - m.start[1]),
                    m.start[2],
                )
                duration, peak = _trapezoid(stop, m.peak, m.accel)
                kept[-1] = _BaseMove(
                    m.t0, max(1, int(math.ceil(duration / _DT))), "drive", m.start, end, stop, peak, m.accel
                )
        del self.base_moves[n_moves:]
        self.base_moves.extend(kept)
        if kept:
            last = kept[-1]
            self.pose = np.array([last.end[0], last.end[1], float(_wrap(last.end[2]))])
            self.tick = max(t_abort, last.t0 + last.n)
        else:
            self.tick = t_abort
        self.targets = [t for t in self.targets if t[0] <= t_abort]
        self.keys = [k for k in self.keys if k.tick <= self.tick]
        self.targets.append((t_abort, float(self.pose[0]), float(self.pose[1]), float(self.pose[2])))
