"""Synthetic PR2 episodes with known ground truth, for the tests.

The benchmarks keep their own copy of the workloads they time (``benchmarks/``), so a
change to a test's data never moves a benchmark's figures.

Not a simulator (that is :mod:`review_app.simulate.run`): a scripted builder of
smooth (minimum-jerk) joint, gripper and base trajectories at a fixed rate,
which remembers what it did (base targets, arm motion intervals, grasps and
releases) so the segmenter's output can be checked against it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from review_app.episode import BaseTarget, CausalEvent, Episode, EpisodeMeta, ObjectState, PlanStep
from review_app.robot import Robot, load_robot

__all__ = ["EpisodeBuilder", "GroundTruthEvent", "synthetic_day", "synthetic_episode"]


def _min_jerk(n: int) -> np.ndarray:
    tau = np.arange(1, n + 1) / n
    return 10 * tau**3 - 15 * tau**4 + 6 * tau**5


@dataclass(frozen=True)
class GroundTruthEvent:
    kind: str  # "grasp" | "release"
    t: float
    hand: str
    object: str


@dataclass
class EpisodeBuilder:
    """Script an episode phase by phase; :meth:`build` returns it."""

    robot: Robot
    rate_hz: float = 100.0
    t0: float = 1490757888.0
    episode_id: str = "synthetic"
    timezone: str = "America/New_York"
    base_pose: tuple[float, float, float] = (3.4, 6.5, 0.0)
    joints: dict[str, float] = field(default_factory=dict)
    # recorded ground truth
    base_targets: list[BaseTarget] = field(default_factory=list)
    arm_motions: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    events: list[GroundTruthEvent] = field(default_factory=list)
    objects: list[ObjectState] = field(default_factory=list)
    plan: list[PlanStep] = field(default_factory=list)
    causal: list[CausalEvent] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.names = self.robot.required_joints
        if not self.joints:
            self.joints = dict(self.robot.neutral_joints())
            for hand in self.robot.hands:
                g = self.robot.hand(hand).gripper_joint
                self.joints[g] = self.robot.joint_limits(g)[1]  # open
            self.joints["torso_lift_joint"] = 0.1
            for side in ("l", "r"):
                self.joints[f"{side}_elbow_flex_joint"] = -1.0
                self.joints[f"{side}_shoulder_lift_joint"] = 0.3
        self._col = {n: k for k, n in enumerate(self.names)}
        self._rows = [np.array([[self.joints[n] for n in self.names]])]
        self._bases = [np.array([self.base_pose])]
        self._times = [np.array([self.t0])]
        self.t = self.t0
        self.held: dict[str, str] = {}

    # ------------------------------------------------------------------ phases
    def _phase(
        self, duration_s: float, joint_goals: dict[str, float], base_goal: tuple[float, float, float] | None
    ) -> None:
        n = max(1, int(round(duration_s * self.rate_hz)))
        s = _min_jerk(n)[:, None]
        row0 = np.array([self.joints[name] for name in self.names])
        row1 = row0.copy()
        for name, value in joint_goals.items():
            row1[self._col[name]] = value
        self._rows.append(row0 + (row1 - row0) * s)
        b0 = np.array(self.base_pose)
        b1 = np.array(base_goal) if base_goal is not None else b0
        self._bases.append(b0 + (b1 - b0) * s)
        self._times.append(self.t + np.arange(1, n + 1) / self.rate_hz)
        self.t = float(self._times[-1][-1])
        for name, value in joint_goals.items():
            self.joints[name] = float(value)
        self.base_pose = tuple(float(v) for v in b1)  # type: ignore[assignment]

    def wait(self, duration_s: float) -> None:
        self._phase(duration_s, {}, None)

    def drive(self, x: float, y: float, theta: float, duration_s: float) -> None:
        """One straight base move to (x, y, theta), announced as a new base target."""
        self.base_targets.append(BaseTarget(self.t, x, y, theta))
        self._phase(duration_s, {}, (x, y, theta))

    def move_arm(self, hand: str, goals: dict[str, float], duration_s: float) -> None:
        t0 = self.t
        self._phase(duration_s, goals, None)
        self.arm_motions.setdefault(hand, []).append((t0, self.t))

    def gripper(self, hand: str, opening: float, duration_s: float) -> None:
        joint = self.robot.hand(hand).gripper_joint
        lo, hi = self.robot.joint_limits(joint)
        self._phase(duration_s, {joint: lo + opening * (hi - lo)}, None)

    def tcp_now(self, hand: str) -> tuple[float, float, float]:
        q = self.robot.configuration(self.joints, self.base_pose)
        p = self.robot.tcp_positions(q[None, :], hand)[0]
        return (float(p[0]), float(p[1]), float(p[2]))

    def put_object(
        self, name: str, position: tuple[float, float, float], facility: str = "sideboard"
    ) -> None:
        self.objects.append(ObjectState(self.t, name, position, facility, "", "", name))

    def grasp(self, hand: str, name: str, *, close_to: float = 0.4, duration_s: float = 0.5) -> None:
        """Close the gripper on ``name``; it counts as held once the fingers rest."""
        self.gripper(hand, close_to, duration_s)
        if name:
            self.held[hand] = name
            self.objects.append(ObjectState(self.t, name, self.tcp_now(hand), "", "", hand, name))
        self.events.append(GroundTruthEvent("grasp", self.t, hand, name))

    def release(self, hand: str, *, facility: str = "controltable", duration_s: float = 0.5) -> None:
        """Open the gripper; the object is released as the fingers start to open."""
        name = self.held.pop(hand, "")
        self.events.append(GroundTruthEvent("release", self.t, hand, name))
        if name:
            self.objects.append(ObjectState(self.t, name, self.tcp_now(hand), facility, "", "", name))
        self.gripper(hand, 1.0, duration_s)

    def step(self, name: str, parameters: tuple[str, ...], t_start: float, outcome: str = "success") -> None:
        self.plan.append(PlanStep(name, parameters, t_start, self.t, outcome))

    # ------------------------------------------------------------------- build
    def build(self, *, with_targets: bool = True) -> Episode:
        meta = EpisodeMeta(
            episode_id=self.episode_id,
            robot="pr2",
            map="armar3",
            scene="synthetic",
            task="synthetic",
            start_time=self.t0,
            timezone=self.timezone,
            source="synthetic",
        )
        return Episode(
            meta=meta,
            t=np.concatenate(self._times),
            joint_names=self.names,
            joint_positions=np.concatenate(self._rows),
            base_poses=np.concatenate(self._bases),
            plan=tuple(self.plan),
            objects=tuple(self.objects),
            causal=tuple(self.causal),
            base_targets=tuple(self.base_targets) if with_targets else (),
        )


_ARM = ("shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex", "forearm_roll", "wrist_flex")


def _arm_goal(rng: np.random.Generator, builder: EpisodeBuilder, side: str) -> dict[str, float]:
    """A reachable goal near the arm's current joints (a calm reach, not a flail)."""
    out = {}
    for j in _ARM:
        name = f"{side}_{j}_joint"
        lo, hi = builder.robot.joint_limits(name)
        lo, hi = max(lo, -1.5) + 0.05, min(hi, 1.5) - 0.05
        out[name] = float(np.clip(builder.joints[name] + rng.uniform(-0.6, 0.6), lo, hi))
    return out


def synthetic_day(
    robot: Robot, *, duration_s: float, seed: int = 0, t0: float = 1490757888.0, episode_id: str = "day"
) -> EpisodeBuilder:
    """A long scripted run of pick-and-place tasks (drive, reach, grasp, carry, place)."""
    rng = np.random.default_rng(seed)
    b = EpisodeBuilder(robot, t0=t0, episode_id=episode_id)
    sites = [(3.4, 6.5), (2.9, 6.1), (2.6, 9.0), (1.9, 6.1), (4.05, 8.7), (1.6, 7.6)]
    k = 0
    while b.t - t0 < duration_s:
        hand = "right" if rng.random() < 0.6 else "left"
        side = hand[0]
        name = f"object{k}"
        k += 1
        # drive there in two straight segments
        x, y = sites[int(rng.integers(len(sites)))]
        mid = ((b.base_pose[0] + x) / 2 + rng.uniform(-0.3, 0.3), (b.base_pose[1] + y) / 2)
        t_move = b.t
        b.drive(mid[0], mid[1], float(rng.uniform(-3, 3)), float(rng.uniform(3, 6)))
        b.drive(x, y, float(rng.uniform(-3, 3)), float(rng.uniform(3, 6)))
        b.step("move", ("robot", "somewhere", f"site{k}"), t_move)
        b.wait(float(rng.uniform(0.5, 2)))
        t_grasp = b.t
        b.move_arm(hand, _arm_goal(rng, b, side), float(rng.uniform(2, 4)))
        b.wait(0.3)
        b.put_object(name, b.tcp_now(hand))
        b.grasp(hand, name)
        b.wait(0.3)
        b.move_arm(hand, _arm_goal(rng, b, side), float(rng.uniform(2, 4)))
        b.step("grasp", ("robot", hand, f"site{k}", name), t_grasp)
        t_put = b.t
        b.wait(float(rng.uniform(0.5, 5)))
        b.move_arm(hand, _arm_goal(rng, b, side), float(rng.uniform(2, 4)))
        b.wait(0.3)
        b.release(hand)
        b.wait(0.3)
        b.move_arm(hand, _arm_goal(rng, b, side), float(rng.uniform(2, 4)))
        b.step("put-down", ("robot", hand, f"site{k}", name), t_put)
        b.wait(float(rng.uniform(1, 20)))
    return b


def synthetic_episode(n: int, *, seed: int = 0, t0: float = 1_490_757_888.0) -> Episode:
    """A smooth random PR2 episode of ``n`` samples at 100 Hz with plan steps and object states."""
    names = load_robot().required_joints
    rng = np.random.default_rng(seed)
    t = t0 + np.arange(n) * 0.01
    positions = np.cumsum(rng.normal(scale=2e-3, size=(n, len(names))), axis=0)
    heading = np.cumsum(rng.normal(scale=5e-3, size=n))
    speed = 0.3 * (1 + np.sin(np.arange(n) / 3000.0))
    x = np.cumsum(speed * np.cos(heading) * 0.01)
    y = np.cumsum(speed * np.sin(heading) * 0.01)
    base = np.column_stack([x, y, heading])
    step = 1000  # a plan step every 10 s; a carried object's state every 1/3 s, as the simulator logs
    plan = tuple(
        PlanStep("move", (f"place{i}",), float(t[i]), float(t[min(i + step - 1, n - 1)]))
        for i in range(0, n, step)
    )
    objects = tuple(
        ObjectState(float(t[i]), "cup", (float(x[i]), float(y[i]), 0.9), "", "green", "right", "cup")
        for i in range(0, n, 33)
    )
    meta = EpisodeMeta("bench", "pr2", "armar3", "bench", "synthetic", float(t[0]))
    return Episode(meta, t, names, positions, base, plan=plan, objects=objects)
