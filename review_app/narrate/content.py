"""Content selection: what is told of the records at each level, as items before rendering.

At E = 3 each primitive record (platform move, TCP move, grasp, release) is
fused with the kitchen's maps (:mod:`.fusion`) and becomes an item: a template,
its slot values and its provenance, with an aggregation key at A >= 2. At
E <= 2 the executed plan's steps become items, one per action; a log without
plan steps (a real robot's) is told from plan-level steps derived from its
primitives (a run of base moves is a move from the nearest facility to the
next, a hand's reach and grasp is a grasp at the facility).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from review_app.domain import load_domain
from review_app.memory import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record
from review_app.world import Kitchen, ObjectMap, nearest_facility

from .fusion import (
    FusionConfig,
    GraspFacts,
    PlatformFacts,
    TcpFacts,
    fuse_grasps,
    fuse_platforms,
    fuse_tcp,
)
from .language import _ACTION_SLOTS, _Language
from .levels import MERGE_GAP_S, Highlight, Levels

__all__: list[str] = []


@dataclass
class _Item:
    """One unit of content before rendering: a template, its slot values, provenance."""

    folder: str
    template: str
    values: dict[str, Any]
    t_start: float
    t_stop: float
    ids: list[int]
    base_span: tuple[float, float] | None = None
    hand: str | None = None
    tcp_span: tuple[float, float] | None = None
    objects: tuple[str, ...] = ()
    agg_key: Any = None
    #: Slots the template may use (default: those of its record type).
    slots: frozenset[str] = frozenset()

    def highlight(self) -> Highlight:
        return Highlight(self.base_span, self.hand, self.tcp_span, self.objects)


@dataclass
class _Step:
    """An executed action (recorded, or derived from primitives when no plan was logged)."""

    name: str
    params: dict[str, str]
    t_start: float
    t_stop: float
    ids: list[int]
    outcome: str = "success"
    has_base: bool = False


def _span(a: tuple[float, float] | None, b: tuple[float, float] | None) -> tuple[float, float] | None:
    if a is None:
        return b
    if b is None:
        return a
    return (min(a[0], b[0]), max(a[1], b[1]))


def _levels_slots(levels: Levels) -> dict[str, Any]:
    return {"semantic": levels.semantic, "abstraction": levels.abstraction, "specificity": levels.specificity}


def _platform_items(
    records: Sequence[PlatformRecord], facts: Sequence[PlatformFacts], levels: Levels
) -> list[_Item]:
    items = []
    a = levels.abstraction
    for r, f in zip(records, facts, strict=True):
        values = {
            **_levels_slots(levels),
            "count": 1,
            "duration_s": f.duration_s,
            "distance_m": f.distance_m,
            "speed_m_s": f.speed_m_s,
            "moving_s": f.moving_s,
            "rotation_signed_deg": math.degrees(f.rotation_rad),
            "rotation_deg": abs(math.degrees(f.rotation_rad)),
            "rotation_speed_deg_s": math.degrees(f.rotation_speed_rad_s),
            "turn": "left" if f.rotation_rad > 1e-9 else "right" if f.rotation_rad < -1e-9 else "",
            "start_x_m": f.start[0],
            "start_y_m": f.start[1],
            "start_theta_deg": math.degrees(f.start[2]),
            "stop_x_m": f.stop[0],
            "stop_y_m": f.stop[1],
            "stop_theta_deg": math.degrees(f.stop[2]),
            "start_place": f.start_place.name,
            "stop_place": f.stop_place.name,
            "start_near": f.start_place.near,
            "stop_near": f.stop_place.near,
            "start_region": f.start_region,
            "stop_region": f.stop_region,
            "tendency": f.tendency,
            "toward": f.toward,
            "facing_start": f.facing_start.facility,
            "facing_stop": f.facing_stop.facility,
            "facing_start_compass": f.facing_start.compass,
            "facing_stop_compass": f.facing_stop.compass,
        }
        key: Any = None
        if a == 2:
            key = ("platform", f.start_place.name, f.stop_place.name)
        elif a == 3:
            key = ("platform", f.start_region, f.stop_region, f.tendency, f.toward)
        items.append(
            _Item(
                "platform",
                f"platform/a{a}.j2",
                values,
                r.t_start,
                r.t_stop,
                [r.id],
                base_span=(r.t_start, r.t_stop),
                agg_key=key,
            )
        )
    return items


def _tcp_items(
    records: Sequence[EndEffectorRecord], facts: Sequence[TcpFacts], objects: ObjectMap, levels: Levels
) -> list[_Item]:
    items = []
    a = levels.abstraction
    for r, f in zip(records, facts, strict=True):
        holding_char = ""
        if f.holding:
            inst = objects.state_at(f.holding, r.t_start) or objects.initial(f.holding)
            holding_char = inst.characteristic if inst else ""
        values = {
            **_levels_slots(levels),
            "count": 1,
            "duration_s": f.duration_s,
            "hand": f.hand,
            "range": r.range,
            "distance_mm": f.distance_m * 1000.0,
            "speed_mm_s": f.speed_m_s * 1000.0,
            "start_x_mm": f.start_world[0] * 1000.0,
            "start_y_mm": f.start_world[1] * 1000.0,
            "start_z_mm": f.start_world[2] * 1000.0,
            "stop_x_mm": f.stop_world[0] * 1000.0,
            "stop_y_mm": f.stop_world[1] * 1000.0,
            "stop_z_mm": f.stop_world[2] * 1000.0,
            "start_place": f.start_place.name,
            "stop_place": f.stop_place.name,
            "start_near": f.start_place.near,
            "stop_near": f.stop_place.near,
            "tendency": list(f.tendency),
            "toward": f.toward,
            "holding": f.holding,
            "holding_characteristic": holding_char,
        }
        key: Any = None
        if a == 2:
            key = (
                "tcp",
                f.hand,
                f.start_place.name,
                f.stop_place.name,
                f.start_place.near,
                f.stop_place.near,
            )
        elif a == 3:
            key = ("tcp", f.hand, f.tendency, f.toward)
        items.append(
            _Item(
                "endEffector",
                f"endEffector/a{a}.j2",
                values,
                r.t_start,
                r.t_stop,
                [r.id],
                hand=f.hand or None,
                tcp_span=(r.t_start, r.t_stop),
                objects=(f.holding,) if f.holding else (),
                agg_key=key,
            )
        )
    return items


def _grasp_items(records: Sequence[GraspRecord], facts: Sequence[GraspFacts], levels: Levels) -> list[_Item]:
    items = []
    a = levels.abstraction
    for r, f in zip(records, facts, strict=True):
        pos = f.position
        values = {
            **_levels_slots(levels),
            "count": 1,
            "duration_s": 0.0,
            "kind": r.kind,
            "object": r.object,
            "hand": r.hand,
            "characteristic": f.characteristic,
            "object_kind": f.kind,
            "has_position": pos is not None,
            "x_mm": pos[0] * 1000.0 if pos else 0.0,
            "y_mm": pos[1] * 1000.0 if pos else 0.0,
            "z_mm": pos[2] * 1000.0 if pos else 0.0,
            "place": f.place.name if f.place else "",
            "region": f.region,
        }
        folder = "release" if r.kind == "release" else "grasp"
        items.append(
            _Item(
                folder,
                f"{folder}/a{a}.j2",
                values,
                r.t_happen,
                r.t_happen,
                [r.id],
                hand=r.hand or None,
                tcp_span=(r.t_happen, r.t_happen) if r.hand else None,
                objects=(r.object,),
            )
        )
    return items


def _primitive_items(
    records: Sequence[Record], kitchen: Kitchen, levels: Levels, objects: ObjectMap, cfg: FusionConfig
) -> list[_Item]:
    platforms = [r for r in records if isinstance(r, PlatformRecord)]
    tcps = [r for r in records if isinstance(r, EndEffectorRecord)]
    grasps = [r for r in records if isinstance(r, GraspRecord)]
    items = _platform_items(platforms, fuse_platforms(kitchen, platforms, cfg), levels)
    items += _tcp_items(tcps, fuse_tcp(kitchen, tcps, objects, cfg), objects, levels)
    items += _grasp_items(grasps, fuse_grasps(kitchen, grasps, objects, tcps, cfg, platforms), levels)
    items.sort(key=lambda it: (it.t_start, it.t_stop, it.ids[0]))
    return items


def _action_steps(actions: Sequence[ActionRecord]) -> list[_Step]:
    domain = load_domain()  # parameter meanings for records that lack them
    steps = []
    for a in actions:
        roles = a.parameter_roles or (domain.actions[a.name].parameters if a.name in domain.actions else ())
        params = {r: v for r, v in zip(roles, a.parameters, strict=False)}
        steps.append(_Step(a.name, params, a.t_start, a.t_stop, [a.id], a.outcome, has_base=a.name == "move"))
    return steps


def _ground_moves(steps: Sequence[_Step], records: Sequence[Record], kitchen: Kitchen) -> None:
    """Name a plan's move by where the base was, not the plan's place (in place).

    A plan's "move to the dishwasher" may end at the sink beside it: where the platform
    records show the base at the step's start and (if it succeeded) its end, the nearest
    facility to it there is the place said. A failed move keeps the place it was going to.
    """
    plats = sorted((r for r in records if isinstance(r, PlatformRecord)), key=lambda r: (r.t_start, r.id))
    if not plats:
        return
    starts = [r.t_start for r in plats]
    moves: list[tuple[_Step, int, int]] = []
    xy: list[tuple[float, float]] = []
    for s in steps:
        if s.name != "move" or not ({"from", "to"} & s.params.keys()):
            continue
        i = bisect.bisect_left(starts, s.t_start - 1e-6)
        j = bisect.bisect_right(starts, s.t_stop + 1e-6) - 1
        if i > j or i >= len(plats):
            continue
        moves.append((s, i, j))
        xy += [plats[i].pose_start[:2], plats[j].pose_stop[:2]]
    if not moves:
        return
    places = nearest_facility(kitchen, np.array(xy, dtype=float), threshold_m=math.inf)
    for k, (s, _, _) in enumerate(moves):
        if "from" in s.params:
            s.params["from"] = places[2 * k].name
        if "to" in s.params and s.outcome == "success":
            s.params["to"] = places[2 * k + 1].name


def _derived_steps(
    records: Sequence[Record], kitchen: Kitchen, objects: ObjectMap, cfg: FusionConfig
) -> list[_Step]:
    """Plan-level steps from primitives, for logs without plan steps (a real robot's log)."""
    prims = sorted(
        (r for r in records if not isinstance(r, ActionRecord)), key=lambda r: (r.t_start, r.t_stop, r.id)
    )
    grasp_records = [r for r in prims if isinstance(r, GraspRecord)]
    gfacts = {
        id(r): f
        for r, f in zip(
            grasp_records,
            fuse_grasps(
                kitchen,
                grasp_records,
                objects,
                [r for r in prims if isinstance(r, EndEffectorRecord)],
                cfg,
                [r for r in prims if isinstance(r, PlatformRecord)],
            ),
            strict=True,
        )
    }
    steps: list[_Step] = []
    run_base: list[PlatformRecord] = []
    run_hand: dict[str, list[EndEffectorRecord]] = {}

    def flush_base() -> None:
        if not run_base:
            return
        a, b = run_base[0], run_base[-1]
        places = nearest_facility(
            kitchen, np.array([a.pose_start[:2], b.pose_stop[:2]]), threshold_m=math.inf
        )
        steps.append(
            _Step(
                "move",
                {"from": places[0].name, "to": places[1].name},
                a.t_start,
                b.t_stop,
                [r.id for r in run_base],
                has_base=True,
            )
        )
        run_base.clear()

    def flush_hand(hand: str) -> None:
        run = run_hand.pop(hand, [])
        if not run:
            return
        xy = np.array([run[-1].position_stop_world[:2]])
        place = nearest_facility(kitchen, xy, threshold_m=math.inf)[0].name
        steps.append(
            _Step(
                "move-hand",
                {"hand": hand, "location": place},
                run[0].t_start,
                run[-1].t_stop,
                [r.id for r in run],
            )
        )

    for r in prims:
        if isinstance(r, PlatformRecord):
            for other in sorted(run_hand):
                flush_hand(other)
            if run_base and r.t_start - run_base[-1].t_stop > MERGE_GAP_S:
                flush_base()
            run_base.append(r)
        elif isinstance(r, EndEffectorRecord):
            flush_base()
            run = run_hand.setdefault(r.hand, [])
            if run and r.t_start - run[-1].t_stop > MERGE_GAP_S:
                flush_hand(r.hand)
                run = run_hand.setdefault(r.hand, [])
            run.append(r)
        elif isinstance(r, GraspRecord):
            flush_base()
            reach = run_hand.pop(r.hand, [])
            for other in sorted(run_hand):
                flush_hand(other)
            f = gfacts[id(r)]
            t0 = reach[0].t_start if reach else r.t_happen
            steps.append(
                _Step(
                    "grasp" if r.kind == "grasp" else "put-down",
                    {"hand": r.hand, "object": r.object, "location": f.place.name if f.place else ""},
                    t0,
                    r.t_happen,
                    [x.id for x in reach] + [r.id],
                )
            )
    flush_base()
    for hand in sorted(run_hand):
        flush_hand(hand)
    steps.sort(key=lambda s: (s.t_start, s.t_stop))
    return steps


def _step_highlight(step: _Step, objects: set[str]) -> tuple[Any, Any, Any, tuple[str, ...]]:
    params = step.params
    hand = params.get("hand") or None
    if "object" in params or "target" in params:
        objs = tuple(v for k, v in params.items() if (k == "object" or k == "target") and v in objects)
    else:
        objs = ()
    return (
        (step.t_start, step.t_stop) if step.has_base else None,
        hand,
        (step.t_start, step.t_stop) if hand else None,
        objs,
    )


class _Holding:
    """The objects a hand holds at a time, as the objects map says (``ObjectMap.at(t)``, those with
    ``held_by``), in the map's order: one bisect per object ever held, not a copy of the whole map.

    Args:
        kitchen: the kitchen (its dynamic objects are the map's first instance, held by nothing).
        states: the logged object states the map was made from.
    """

    def __init__(self, kitchen: Kitchen, states: Sequence[Any]) -> None:
        per_name: dict[str, list[tuple[float, bool]]] = {}
        for st in states:
            per_name.setdefault(st.name, []).append((float(st.t), bool(st.held_by)))
        first = kitchen.objects
        self._held: list[tuple[str, list[float], list[bool], bool]] = []
        for name in [*(n for n in first if n in per_name), *(n for n in per_name if n not in first)]:
            timeline = sorted(per_name[name], key=lambda it: it[0])  # stable, as the map sorts
            if any(held for _, held in timeline):
                before = False if name in first else timeline[0][1]  # before any state: the first instance
                self._held.append((name, [t for t, _ in timeline], [h for _, h in timeline], before))

    def at(self, t: float) -> list[str]:
        out = []
        for name, times, held, before in self._held:
            i = bisect.bisect_right(times, t) - 1
            if held[i] if i >= 0 else before:
                out.append(name)
        return out


def _action_items(
    steps: Sequence[_Step],
    levels: Levels,
    objects: ObjectMap,
    lang: _Language,
    kitchen: Kitchen,
    holding: _Holding,
) -> list[_Item]:
    known = set(objects.names)
    containers = {name: f.container for name, f in kitchen.facilities.items()}
    level_slots = _levels_slots(levels)
    slots = _ACTION_SLOTS | {"carrying"}
    rels: dict[str, str] = {}
    items = []
    held: dict[str, str] = {}  # hand -> object, from the grasps and put-downs told so far
    for s in steps:
        carrying: tuple[str, ...] = ()
        if s.name == "move":  # what a hand held on the way: the grasps told, and the objects map
            carrying = tuple(dict.fromkeys([*held.values(), *holding.at((s.t_start + s.t_stop) / 2)]))
        elif s.name == "grasp" and s.outcome == "success" and s.params.get("object"):
            held[s.params.get("hand", "")] = s.params["object"]
        elif s.name == "put-down" and s.outcome == "success":
            held.pop(s.params.get("hand", ""), None)
        param = s.params.get
        obj = param("object", "")
        location = param("location", "")
        inst = (objects.state_at(obj, s.t_start) or objects.initial(obj)) if obj else None
        values = {
            **level_slots,
            "count": 1,
            "duration_s": s.t_stop - s.t_start,
            "action": s.name,
            "params": dict(s.params),
            "agent": param("agent", ""),
            "hand": param("hand", ""),
            "object": obj,
            "location": location,
            "target": param("target", ""),
            "from_place": param("from", ""),
            "to_place": param("to", ""),
            "outcome": s.outcome,
            "carrying": carrying,
            "characteristic": inst.characteristic if inst else "",
            "location_container": bool(containers.get(location, False)),
        }
        rel = rels.get(s.name)
        if rel is None:
            rel = f"action/{s.name}.j2"
            if not lang.has(rel):
                rel = "action/default.j2"
            rels[s.name] = rel
        base, hand, tcp, objs = _step_highlight(s, known)
        it = _Item("action", rel, values, s.t_start, s.t_stop, list(s.ids), base, hand, tcp, objs)
        it.slots = slots
        items.append(it)
    return items
