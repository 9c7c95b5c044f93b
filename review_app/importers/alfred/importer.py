"""``review-app import`` of an ALFRED trajectory: the plan into arm and base motion, plan steps and object states."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from review_app.episode import Episode, EpisodeMeta, ObjectState, PlanStep
from review_app.errors import DataFileError, EpisodeFileError
from review_app.importers.report import ImportReport, ImportResult
from review_app.robot import Robot, load_robot

from .config import AlfredConfig, load_alfred_config
from .kitchen_map import _map_name, _room_of, _write_map
from .motion import _Motion, _navigate
from .thor import _coordinate_position, _Facility, _object_id_position, _Thing, _thor_to_map, _World
from .trajectory import ALFRED_INTERACTIONS, ALFRED_NAVIGATION, _start_time, read_traj_data

__all__ = ["import_alfred"]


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
    map_dir = _write_map(
        Path(map_root).resolve(), name, world, objects_initial, bases, cfg, room=_room_of(doc)
    )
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
