"""Import an ALFRED trajectory (``traj_data.json``, AI2-THOR) as an Episode.

The PR2 stands in for ALFRED's agent: the base follows the grid actions
(``MoveAhead`` 0.25 m, ``RotateLeft``/``RotateRight`` 90 deg), the head the
``LookUp``/``LookDown`` actions, and each interaction becomes an arm motion:
a reach (inverse kinematics where the PR2 can reach, a fixed joint-space reach
where it cannot), the gripper closing for ``PickupObject`` and opening for
``PutObject`` (so the segmenter finds grasp and release), and a reach and
retract for open, close, toggle and slice. ALFRED gives no times; the
durations come from ``data/alfred.toml`` and the clock starts at the time in
the trial id.

Plan steps: one ``move`` per ``GotoLocation`` and one step per interaction
(``grasp``, ``put-down``, ``open``, ``close``, ``switch-on``, ``switch-off``,
``slice``), named as in the domain. A kitchen map is generated from the
receptacles the plan visits (``maps/<name>/`` and ``scenes/<name>.toml``):
each facility's map point is where the robot stood to use it.

Coordinates: AI2-THOR is y-up; the map frame is x = THOR x, y = THOR z,
z = THOR y, and the heading theta = 90 deg - THOR rotation.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from review_app.episode import Episode, EpisodeMeta, ObjectState, PlanStep
from review_app.errors import DataFileError, EpisodeFileError
from review_app.importers.report import ImportReport, ImportResult
from review_app.paths import data_dir
from review_app.robot import Robot, load_robot
from review_app.world import read_toml

__all__ = [
    "ALFRED_INTERACTIONS",
    "ALFRED_NAVIGATION",
    "AlfredConfig",
    "import_alfred",
    "load_alfred_config",
    "read_traj_data",
]

#: Low-level ALFRED actions that move the agent or its view.
ALFRED_NAVIGATION = (
    "MoveAhead",
    "MoveBack",
    "MoveLeft",
    "MoveRight",
    "RotateLeft",
    "RotateRight",
    "LookUp",
    "LookDown",
)
#: Low-level ALFRED actions that act on an object.
ALFRED_INTERACTIONS = (
    "PickupObject",
    "PutObject",
    "OpenObject",
    "CloseObject",
    "ToggleObjectOn",
    "ToggleObjectOff",
    "SliceObject",
)
_GRID_M = 0.25


@dataclass(frozen=True)
class AlfredConfig:
    """Timing, poses and type table of the ALFRED import (``data/alfred.toml``)."""

    doc: dict[str, Any]

    def __getattr__(self, name: str) -> Any:
        try:
            return self.doc[name]
        except KeyError:
            raise AttributeError(name) from None

    def type_info(self, thor_type: str) -> dict[str, Any]:
        types = self.doc.get("types", {})
        info = dict(types.get("default", {}))
        info.update(types.get(thor_type, {}))
        if not info.get("name"):
            info["name"] = thor_type.lower()
        return info

    def action_name(self, alfred_action: str) -> str:
        return str(self.doc.get("actions", {}).get(alfred_action, alfred_action.lower()))


_REQUIRED = (
    "rate_hz",
    "move_speed_m_s",
    "turn_speed_deg_s",
    "look_speed_deg_s",
    "reach_s",
    "retract_s",
    "gripper_s",
    "interact_hold_s",
    "pause_s",
    "gripper_open_rad",
    "gripper_holding_rad",
    "max_reach_m",
    "main_hand",
    "poses",
)


def load_alfred_config(path: str | Path | None = None) -> AlfredConfig:
    """Read ``data/alfred.toml`` (or another file of that shape)."""
    cfg_path = Path(path) if path is not None else data_dir("data") / "alfred.toml"
    doc = read_toml(cfg_path)
    missing = [k for k in _REQUIRED if k not in doc]
    if missing:
        raise DataFileError(f"{cfg_path}: missing fields {', '.join(missing)}")
    for pose in ("tucked", "carry", "reach"):
        if pose not in doc["poses"]:
            raise DataFileError(f"{cfg_path}: missing [poses.{pose}]")
    return AlfredConfig(doc)


def read_traj_data(path: str | Path) -> dict[str, Any]:
    """Load and check an ALFRED ``traj_data.json``."""
    p = Path(path)
    if not p.is_file():
        raise EpisodeFileError(f"{p}: no such file")
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise EpisodeFileError(f"{p}: not valid JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise EpisodeFileError(f"{p}: not an ALFRED traj_data.json (top level is not an object)")
    for key, sub in (("plan", "high_pddl"), ("plan", "low_actions"), ("scene", "init_action")):
        if not isinstance(doc.get(key), dict) or sub not in doc[key]:
            raise EpisodeFileError(f"{p}: not an ALFRED traj_data.json (missing {key}.{sub})")
    return doc


# ------------------------------------------------------------------ geometry
def _thor_to_map(x: float, y: float, z: float) -> tuple[float, float, float]:
    return (float(x), float(z), float(y))


def _object_id_position(object_id: str) -> tuple[str, tuple[float, float, float]]:
    """Type and map position from an AI2-THOR object id ``Type|x|y|z[|...]``."""
    parts = object_id.split("|")
    if len(parts) < 4:
        raise EpisodeFileError(f"object id {object_id!r} is not of the form Type|x|y|z")
    try:
        x, y, z = (float(v) for v in parts[1:4])
    except ValueError:
        raise EpisodeFileError(f"object id {object_id!r} is not of the form Type|x|y|z") from None
    thor_type = parts[0]
    if len(parts) > 4:  # a slice: "Apple|...|AppleSliced_0"
        thor_type = parts[4].split("_")[0]
    return thor_type, _thor_to_map(x, y, z)


def _coordinate_position(entry: list[Any]) -> tuple[str, tuple[float, float, float]]:
    """Type and map position from ALFRED's ``coordinate*ObjectId`` [Type, [x,x,z,z,y,y] * 4]."""
    thor_type, c = entry[0], entry[1]
    return str(thor_type), _thor_to_map(c[0] / 4.0, c[4] / 4.0, c[2] / 4.0)


@dataclass
class _Facility:
    name: str
    thor_type: str
    position: tuple[float, float, float]
    stand: tuple[float, float, float] | None = None
    points: list[tuple[float, float, float]] = field(default_factory=list)


@dataclass
class _Thing:
    name: str
    kind: str
    position: tuple[float, float, float]
    #: Where it is now (changes when it is put down).
    facility: str
    #: Where it was at the start: the dynamic objects map's first instance.
    start_facility: str = ""


class _World:
    """Facilities and objects met along the plan, named by type with a counter."""

    def __init__(self, config: AlfredConfig) -> None:
        self.config = config
        self.facilities: list[_Facility] = []
        self.objects: dict[str, _Thing] = {}  # by object id
        self._names: set[str] = set()

    def _unique(self, base: str) -> str:
        name, k = base, 2
        while name in self._names:
            name, k = f"{base}{k}", k + 1
        self._names.add(name)
        return name

    def facility(self, thor_type: str, position: tuple[float, float, float]) -> _Facility:
        for f in self.facilities:
            if f.thor_type == thor_type and math.dist(f.position, position) < 0.15:
                return f
        f = _Facility(self._unique(self.config.type_info(thor_type)["name"]), thor_type, position)
        self.facilities.append(f)
        return f

    def thing(self, object_id: str, facility: str) -> _Thing:
        if object_id not in self.objects:
            thor_type, pos = _object_id_position(object_id)
            kind = thor_type.lower()
            self.objects[object_id] = _Thing(self._unique(kind), kind, pos, facility, facility)
        return self.objects[object_id]

    def nearest_facility(self, position: tuple[float, float, float]) -> _Facility | None:
        if not self.facilities:
            return None
        return min(self.facilities, key=lambda f: math.dist(f.position[:2], position[:2]))


# ------------------------------------------------------------------ motion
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


# ------------------------------------------------------------------ import
def _start_time(doc: dict[str, Any], warnings: list[str]) -> float:
    task_id = str(doc.get("task_id", ""))
    m = re.search(r"T(\d{8})_(\d{6})(?:_(\d+))?", task_id)
    if m:
        stamp = datetime.strptime(m.group(1) + m.group(2), "%Y%m%d%H%M%S").replace(tzinfo=UTC)
        frac = float("0." + m.group(3)) if m.group(3) else 0.0
        return stamp.timestamp() + frac
    warnings.append(
        f"task id {task_id!r} names no recording time; the episode starts at 2019-01-01 00:00 UTC"
    )
    return datetime(2019, 1, 1, tzinfo=UTC).timestamp()


def import_alfred(
    source: str | Path,
    *,
    map_root: str | Path,
    robot: Robot | None = None,
    robot_ref: str = "pr2",
    config: AlfredConfig | None = None,
) -> ImportResult:
    """Turn an ALFRED ``traj_data.json`` into an Episode and write its kitchen map.

    Args:
        source: the ``traj_data.json``.
        map_root: folder that gets ``maps/<name>/`` and ``scenes/<name>.toml``.
        robot: the stand-in robot (default: the bundled PR2).
        robot_ref: what the episode's metadata names as its robot.
        config: timing and poses (default ``data/alfred.toml``).

    Raises:
        EpisodeFileError: the file is not an ALFRED trajectory or names an
            action this import does not know.
    """
    path = Path(source)
    doc = read_traj_data(path)
    robot = robot or load_robot()
    cfg = config or load_alfred_config()
    main_hand = str(cfg.main_hand)
    other_hand = next((h for h in robot.hands if h != main_hand), main_hand)
    if main_hand not in robot.hands:
        raise DataFileError(
            f"alfred config: main_hand {main_hand!r} is not a hand of {robot.name}: {', '.join(robot.hands)}"
        )
    warnings: list[str] = []
    notes: list[str] = []
    agent = robot.name

    init = doc["scene"]["init_action"]
    start = _thor_to_map(init.get("x", 0.0), init.get("y", 0.0), init.get("z", 0.0))
    theta0 = math.radians(90.0 - float(init.get("rotation", 0.0)))
    t0 = _start_time(doc, warnings)
    motion = _Motion(robot, cfg, t0, (start[0], start[1], theta0), float(init.get("horizon", 0.0)))
    world = _World(cfg)

    high = [
        h for h in doc["plan"]["high_pddl"] if h.get("discrete_action", {}).get("action") not in ("NoOp",)
    ]
    high = [h for h in high if h.get("planner_action", {}).get("action") != "End"]
    lows = doc["plan"]["low_actions"]
    unknown = sorted(
        {a["api_action"]["action"] for a in lows} - set(ALFRED_NAVIGATION) - set(ALFRED_INTERACTIONS)
    )
    if unknown:
        raise EpisodeFileError(
            f"{path}: low-level actions this import does not know: {', '.join(unknown)}; "
            f"known: {', '.join(ALFRED_NAVIGATION + ALFRED_INTERACTIONS)}"
        )
    by_high: dict[int, list[dict[str, Any]]] = {}
    for a in lows:
        by_high.setdefault(int(a.get("high_idx", 0)), []).append(a)
    known_high = {int(h["high_idx"]) for h in high}
    stray = sorted(set(by_high) - known_high)
    if stray:
        n = sum(len(by_high[k]) for k in stray)
        warnings.append(
            f"{n} low-level actions belong to high-level steps {stray} the plan lacks: not executed"
        )

    # Resolve every interaction's facility first, so moves know where they go.
    receptacle_of_pickup: dict[int, tuple[str, tuple[float, float, float]]] = {}
    for h in high:
        pa = h.get("planner_action", {})
        if pa.get("action") == "PickupObject" and pa.get("coordinateReceptacleObjectId"):
            receptacle_of_pickup[int(h["high_idx"])] = _coordinate_position(
                pa["coordinateReceptacleObjectId"]
            )

    holding: dict[str, _Thing | None] = {h: None for h in robot.hands}
    object_states: list[ObjectState] = []
    plan: list[PlanStep] = []
    current_facility = ""
    pending_move: tuple[int, float] | None = None  # (plan index, t_start)
    objects_initial: list[_Thing] = []
    goto_args: dict[int, str] = {}
    sources: list[int] = []  # high-level step of each plan step

    def state(
        thing: _Thing,
        position: tuple[float, float, float],
        facility: str,
        held_by: str,
        characteristic: str = "",
    ) -> None:
        object_states.append(
            ObjectState(motion.t, thing.name, position, facility, characteristic, held_by, thing.kind)
        )

    def facility_for(api: dict[str, Any], high_idx: int, what: str) -> _Facility:
        if what == "pickup_from":
            if high_idx in receptacle_of_pickup:
                return world.facility(*receptacle_of_pickup[high_idx])
            thing = world.objects.get(api["objectId"])
            if thing is not None and thing.facility:
                return next(f for f in world.facilities if f.name == thing.facility)
            _, pos = _object_id_position(api["objectId"])
            near = world.nearest_facility(pos)
            return near if near is not None else world.facility("CounterTop", pos)
        if what == "receptacle":
            return world.facility(*_object_id_position(api["receptacleObjectId"]))
        return world.facility(*_object_id_position(api["objectId"]))

    for h in high:
        idx = int(h["high_idx"])
        action = h["discrete_action"]["action"]
        steps = by_high.get(idx, [])
        t_step_start = motion.t
        if action == "GotoLocation":
            plan.append(PlanStep("move", (agent, current_facility, ""), motion.t, motion.t))
            sources.append(idx)
            pending_move = (len(plan) - 1, motion.t)
            args = h["discrete_action"].get("args") or [""]
            goto_args[len(plan) - 1] = str(args[0])
        for low in steps:
            api = low["api_action"]
            name = api["action"]
            if name in ALFRED_NAVIGATION:
                _navigate(motion, cfg, name, api)
                continue
            # an interaction
            hand = main_hand
            if (
                name in ("OpenObject", "CloseObject", "ToggleObjectOn", "ToggleObjectOff")
                and holding[main_hand]
            ):
                hand = other_hand
            t_begin = motion.t
            if name == "PickupObject":
                fac = facility_for(api, idx, "pickup_from")
                thing = world.thing(api["objectId"], fac.name)
                if thing.name not in {o.name for o in objects_initial}:
                    objects_initial.append(thing)
                fac.points.append(thing.position)
                miss = motion.reach(hand, thing.position)
                if miss > 0.1:
                    warnings.append(
                        f"the {robot.name} stand-in cannot reach the {thing.name} ({miss:.2f} m short); "
                        "it is drawn where the hand got to"
                    )
                state(thing, motion.tcp(hand), fac.name, "")
                motion.set_gripper(hand[0], float(cfg.gripper_holding_rad))
                motion.key(float(cfg.gripper_s))
                state(thing, motion.tcp(hand), "", hand)
                holding[hand] = thing
                motion.retract(hand, "carry")
                state(thing, motion.tcp(hand), "", hand)
                params: tuple[str, ...] = (agent, hand, fac.name, thing.name)
            elif name == "PutObject":
                fac = facility_for(api, idx, "receptacle")
                thing_or_none = holding[hand] or world.objects.get(api.get("objectId", ""))
                if thing_or_none is None:
                    raise EpisodeFileError(f"{path}: PutObject at step {idx} but nothing was picked up")
                thing = thing_or_none
                _, recep_pos = _object_id_position(api["receptacleObjectId"])
                goal = (recep_pos[0], recep_pos[1], recep_pos[2] + 0.1)
                motion.reach(hand, goal)
                state(thing, motion.tcp(hand), "", hand)
                motion.set_gripper(hand[0], float(cfg.gripper_open_rad))
                motion.key(float(cfg.gripper_s))
                put_at = motion.tcp(hand)
                fac.points.append(put_at)
                thing.facility = fac.name
                state(thing, put_at, fac.name, "")
                holding[hand] = None
                motion.retract(hand, "tucked")
                params = (agent, hand, fac.name, thing.name)
            else:
                if name == "SliceObject":  # the object is cut where it lies
                    thing = world.thing(api["objectId"], "")
                    if not thing.facility:
                        near = world.nearest_facility(thing.position)
                        fac = near if near is not None else world.facility("CounterTop", thing.position)
                        thing.facility = thing.start_facility = fac.name
                    else:
                        fac = next(f for f in world.facilities if f.name == thing.facility)
                    if thing.name not in {o.name for o in objects_initial}:
                        objects_initial.append(thing)
                    target = thing.position
                else:
                    fac = facility_for(api, idx, "object")
                    target = fac.position
                motion.reach(hand, target)
                motion.key(float(cfg.interact_hold_s))
                if name == "SliceObject":
                    state(thing, thing.position, thing.facility, "", "sliced")
                pose = "carry" if holding[hand] else "tucked"
                motion.retract(hand, pose)
                params = (
                    (agent, hand, fac.name, thing.name) if name == "SliceObject" else (agent, hand, fac.name)
                )
            if fac.stand is None:
                fac.stand = (float(motion.base[0]), float(motion.base[1]), float(motion.base[2]))
            motion.key(float(cfg.pause_s))
            plan.append(PlanStep(cfg.action_name(name), params, t_begin, motion.t))
            sources.append(idx)
            if pending_move is not None:
                k, t_move = pending_move
                old = plan[k]
                plan[k] = PlanStep("move", (agent, old.parameters[1], fac.name), old.t_start, old.t_stop)
                pending_move = None
            current_facility = fac.name
        if action == "GotoLocation" and pending_move is not None:
            k, t_move = pending_move
            old = plan[k]
            plan[k] = PlanStep("move", old.parameters, t_move, motion.t)
            for held_hand, held in holding.items():
                if held is not None:  # the carried object arrives with the hand
                    state(held, motion.tcp(held_hand), "", held_hand)
        elif action != "GotoLocation" and not steps:
            warnings.append(f"high-level step {idx} ({action}) has no low-level actions")
            sources.append(idx)
            plan.append(
                PlanStep(
                    cfg.action_name(action),
                    tuple(str(a) for a in h["discrete_action"].get("args", [])),
                    t_step_start,
                    t_step_start,
                )
            )
    # A move whose destination no interaction followed: name the GotoLocation's target type.
    for k, goto_arg in goto_args.items():
        step = plan[k]
        if not step.parameters[2]:
            plan[k] = PlanStep("move", (agent, step.parameters[1], goto_arg), step.t_start, step.t_stop)
            warnings.append(
                f"plan step {k} (move) reaches no facility the plan uses; its target is named {goto_arg!r}"
            )

    t, positions, bases = motion.sample(float(cfg.rate_hz))
    notes.append(
        f"arm reaches: {motion.ik_reaches} by inverse kinematics, {motion.fixed_reaches} by the fixed reach pose"
    )
    for f in world.facilities:
        if f.stand is None:
            f.stand = (float(bases[-1, 0]), float(bases[-1, 1]), float(bases[-1, 2]))
    name = _map_name(doc, path)
    map_dir = _write_map(Path(map_root).resolve(), name, world, objects_initial, bases, cfg)
    notes.append(f"map: {map_dir} ({len(world.facilities)} facilities, {len(objects_initial)} objects)")

    initial_states = [
        ObjectState(float(t[0]), o.name, o.position, o.start_facility, "", "", o.kind)
        for o in objects_initial
    ]
    pddl = doc.get("pddl_params", {})
    task = f"{doc.get('task_type', 'alfred')}({', '.join(str(v) for v in pddl.values() if v not in ('', False, None))})"
    meta = EpisodeMeta(
        episode_id=str(doc.get("task_id") or path.stem),
        robot=robot_ref,
        map=str(map_dir),
        scene="",
        task=task,
        start_time=float(t[0]),
        timezone="UTC",
        source="alfred",
    )
    episode = Episode(
        meta=meta,
        t=t,
        joint_names=tuple(robot.joint_names),
        joint_positions=positions,
        base_poses=bases,
        plan=tuple(plan),
        objects=tuple(sorted(initial_states + object_states, key=lambda s: s.t)),
        warnings=tuple(warnings),
    )
    report = ImportReport(
        source=str(path),
        source_format="alfred",
        messages_read=len(lows),
        joints_imported=(),
        base_source="ALFRED grid actions from scene.init_action",
        notes=(
            f"{len(high)} high-level steps, {len(lows)} low-level actions -> {len(plan)} plan steps",
            *notes,
        ),
        warnings=tuple(warnings),
        plan_sources=tuple(sources),
    )
    return ImportResult(episode, report)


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


def _map_name(doc: dict[str, Any], path: Path) -> str:
    floor_plan = str(doc.get("scene", {}).get("floor_plan", "")).lower()
    trial = str(doc.get("task_id", path.stem)).lower()
    raw = f"alfred_{floor_plan}_{trial}" if floor_plan else f"alfred_{trial}"
    return re.sub(r"[^a-z0-9_]+", "_", raw).strip("_")


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(round(float(v), 4))
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return json.dumps(str(v))


def _write_map(
    root: Path, name: str, world: _World, objects: list[_Thing], bases: np.ndarray, cfg: AlfredConfig
) -> Path:
    map_dir = root / "maps" / name
    scene_dir = root / "scenes"
    map_dir.mkdir(parents=True, exist_ok=True)
    scene_dir.mkdir(parents=True, exist_ok=True)
    header = f'# Generated by review-app import from an ALFRED trajectory ({name}).\nunit = "m"\n'
    kitchen = [header, "\n[facilities]\n"]
    marks = [header, "\n[marks]\n"]
    scene = [header.replace('unit = "m"\n', ""), f'map = {json.dumps(name)}\nunit = "m"\n']
    xs = list(bases[:, 0])
    ys = list(bases[:, 1])
    shapes = []
    for f in world.facilities:
        info = cfg.type_info(f.thor_type)
        stand = f.stand or (f.position[0], f.position[1], 0.0)
        kitchen.append(f"{f.name} = {_toml_value(stand[:2])}\n")
        marks.append(
            f"\n[marks.{f.name}Center]\nposition = {_toml_value(f.position)}\nfacility = {json.dumps(f.name)}\n"
        )
        size = [float(v) for v in info.get("size", [0.6, 0.6, 0.9])]
        pts = np.array([f.position[:2]] + [p[:2] for p in f.points])
        lo = np.minimum(pts.min(axis=0) - 0.1, np.array(f.position[:2]) - np.array(size[:2]) / 2)
        hi = np.maximum(pts.max(axis=0) + 0.1, np.array(f.position[:2]) + np.array(size[:2]) / 2)
        center = (lo + hi) / 2
        dims = [float(hi[0] - lo[0]), float(hi[1] - lo[1]), size[2]]
        front = math.degrees(math.atan2(stand[1] - center[1], stand[0] - center[0]))
        xs += [float(lo[0]), float(hi[0])]
        ys += [float(lo[1]), float(hi[1])]
        shapes.append(
            f"\n[facilities.{f.name}]\ncenter = {_toml_value(list(center))}\nsize = {_toml_value(dims)}\n"
            f"yaw_deg = 0\nfront_deg = {_toml_value(round(front))}\ncolor = {json.dumps(info.get('color', '#999999'))}\n"
            f"kind = {json.dumps(info.get('kind', 'furniture'))}\ncontainer = {_toml_value(bool(info.get('container', False)))}\n"
        )
    floor = [min(xs) - 0.5, min(ys) - 0.5, max(xs) + 0.5, max(ys) + 0.5]
    scene.append(f"floor = {_toml_value(floor)}\n")
    scene.extend(shapes)
    objects_doc = [header]
    for o in objects:
        objects_doc.append(
            f"\n[objects.{o.name}]\nfacility = {json.dumps(o.start_facility)}\nposition = {_toml_value(o.position)}\n"
            f'characteristic = ""\nkind = {json.dumps(o.kind)}\n'
        )
        scene.append(f'\n[objects.{o.name}]\nsize = [0.15, 0.15, 0.15]\ncolor = "#cc8844"\n')
    (map_dir / "static_kitchen.toml").write_text("".join(kitchen))
    (map_dir / "static_marks.toml").write_text("".join(marks))
    (map_dir / "dynamic_objects.toml").write_text(
        "".join(objects_doc) if objects else header + "\n[objects]\n"
    )
    (scene_dir / f"{name}.toml").write_text("".join(scene))
    return map_dir
