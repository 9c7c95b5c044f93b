"""Two days in a memory, with their ground truth, for the ask tests (the ask benchmark keeps its own copy).

Day 1 (2026-12-11, Europe/Berlin): breakfast in the morning (cereal from the
sideboard to the control table; milk from the fridge, poured into the bowl).
Day 2: a failed grasp of the green cup and a retry in the morning; a CORTEX
follow run (paper Table 2 plus the section 6.2 abort: battery low, three
persons, path unsafe) in the afternoon. Records are made from the plan the way
the log-file generator makes them (action, platform, grasp/release) so every
answer can be checked against this plan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from zoneinfo import ZoneInfo

from review_app.episode import CausalEvent, EpisodeMeta, ObjectState
from review_app.memory import ActionRecord, GraspRecord, PlatformRecord, ingest_records
from review_app.world import load_kitchen

TZ = "Europe/Berlin"
ROLES = {
    "move": ("agent", "from", "to"),
    "grasp": ("agent", "hand", "location", "object"),
    "put-down": ("agent", "hand", "location", "object"),
    "open": ("agent", "hand", "location"),
    "close": ("agent", "hand", "location"),
    "pour": ("agent", "hand", "location", "object", "target"),
}


def t_of(day: int, hh: int, mm: int, ss: float = 0.0) -> float:
    return datetime(2026, 12, 10 + day, hh, mm, tzinfo=ZoneInfo(TZ)).timestamp() + ss


#: The time of asking: day 2, 18:00 local.
AT = t_of(2, 18, 0)


@dataclass(frozen=True)
class Truth:
    actions: list[ActionRecord]
    grasps: list[GraspRecord]
    platforms: list[PlatformRecord]
    causal: list[CausalEvent]


def _episode(
    eid: str,
    task: str,
    t0: float,
    plan: list[tuple[str, tuple[str, ...], float, str]],
    where: dict[str, str],
    pos: dict,
):
    """One episode's records and object states; ``where``/``pos`` carry objects over to the next one."""
    kitchen = load_kitchen("armar3")
    records: list = []
    objects = [
        ObjectState(t0, n, pos[n], where[n], o.characteristic, "", o.kind) for n, o in kitchen.objects.items()
    ]
    t = t0
    for name, params, duration, outcome in plan:
        a = ActionRecord(name, params, ROLES[name], t, t + duration, outcome)
        records.append(a)
        if name == "move":
            p0 = kitchen.facilities[params[1]].position
            p1 = kitchen.facilities[params[2]].position
            records.append(PlatformRecord((p0[0], p0[1], 0.0), (p1[0], p1[1], 0.0), t, t + duration))
        if name == "grasp" and outcome == "success":
            records.append(GraspRecord("grasp", params[3], t + duration * 0.6, params[1]))
            o = kitchen.objects[params[3]]
            objects.append(
                ObjectState(
                    t + duration * 0.6, params[3], pos[params[3]], "", o.characteristic, params[1], o.kind
                )
            )
        if name == "put-down" and outcome == "success":
            records.append(GraspRecord("release", params[3], t + duration * 0.6, params[1]))
            o = kitchen.objects[params[3]]
            f = kitchen.facilities[params[2]]
            pos[params[3]] = (f.position[0], f.position[1], 0.9)
            where[params[3]] = params[2]
            objects.append(
                ObjectState(
                    t + duration * 0.6, params[3], pos[params[3]], params[2], o.characteristic, "", o.kind
                )
            )
        t += duration + 2.0
    meta = EpisodeMeta(eid, "pr2", "armar3", "ask_days", task, t0, TZ, "simulate")
    return meta, records, objects, t


BREAKFAST = [
    ("move", ("pr2", "sideboard2", "sideboard"), 8.0, "success"),
    ("grasp", ("pr2", "right", "sideboard", "vitaliscereal"), 6.0, "success"),
    ("move", ("pr2", "sideboard", "controltable"), 9.0, "success"),
    ("put-down", ("pr2", "right", "controltable", "vitaliscereal"), 5.0, "success"),
    ("move", ("pr2", "controltable", "fridge"), 10.0, "success"),
    ("open", ("pr2", "left", "fridge"), 4.0, "success"),
    ("grasp", ("pr2", "right", "fridge", "milk"), 6.0, "success"),
    ("close", ("pr2", "left", "fridge"), 3.0, "success"),
    ("move", ("pr2", "fridge", "controltable"), 10.0, "success"),
    ("pour", ("pr2", "right", "controltable", "milk", "bowl"), 7.0, "success"),
    ("put-down", ("pr2", "right", "controltable", "milk"), 5.0, "success"),
]
CUP = [
    ("move", ("pr2", "sideboard2", "sink"), 9.0, "success"),
    ("grasp", ("pr2", "left", "sink", "greencup"), 6.0, "failure"),
    ("grasp", ("pr2", "left", "sink", "greencup"), 8.0, "success"),
    ("move", ("pr2", "sink", "placesetting1"), 12.0, "success"),
    ("put-down", ("pr2", "left", "placesetting1", "greencup"), 5.0, "success"),
]

#: The CORTEX follow run's causal log (paper Table 2 and section 6.2), offsets in seconds.
CORTEX = [
    (0.0, "Robot.wake_up = true", ()),
    (1.0, "Robot.task = explore", ("Robot.wake_up = true",)),
    (1495.0, "Person_detected(therapist)", ("Is_in_front_of_robot ∧ Lights_on",)),
    (1496.0, "Robot.tray = medicine", ("Person_detected(therapist)",)),
    (1497.0, "Robot.task = interaction", ("Person_detected(therapist)",)),
    (1505.0, "Speech.command = follow", ("Speech_recognition = follow",)),
    (1508.0, "Robot.task = following", ("Speech.command = follow", "Person_detected(therapist)")),
    (1590.0, "Robot.battery = low", ("Battery_level < 20%",)),
    (1610.0, "Persons_in_view = 3", ()),
    (1615.0, "Robot.path = unsafe", ("Persons_in_view = 3",)),
    (1627.0, "Robot.task_abort = following", ("Robot.path = unsafe", "Robot.battery = low")),
    (1627.0, "Robot.task = alarm", ("Robot.task_abort = following",)),
    (1640.0, "Robot.task = interaction", ("Person_detected(therapist)",)),
]


def build(path: Path):
    """Write the two days into a new memory at ``path``; return (memory, truth)."""
    from review_app.memory import Memory

    memory = Memory.open(path)
    truth = Truth([], [], [], [])
    kitchen = load_kitchen("armar3")
    where = {n: o.facility for n, o in kitchen.objects.items()}
    pos = {n: tuple(o.position) for n, o in kitchen.objects.items()}
    for eid, task, t0, plan in (
        ("day1-breakfast", "breakfast", t_of(1, 8, 30), BREAKFAST),
        ("day2-cup", "set_table", t_of(2, 9, 15), CUP),
    ):
        meta, records, objects, t1 = _episode(eid, task, t0, plan, where, pos)
        ingest_records(memory, meta, records, objects=objects, t_start=t0, t_stop=t1)
        truth.actions.extend(r for r in records if isinstance(r, ActionRecord))
        truth.grasps.extend(r for r in records if isinstance(r, GraspRecord))
        truth.platforms.extend(r for r in records if isinstance(r, PlatformRecord))
    t0 = t_of(2, 15, 0)
    causal = [CausalEvent(t0 + dt, e, c) for dt, e, c in CORTEX]
    meta = EpisodeMeta("day2-follow", "pr2", "armar3", "cortex_follow", "following", t0, TZ, "simulate")
    ingest_records(memory, meta, [], causal=causal, t_start=t0, t_stop=t0 + 1700.0)
    truth.causal.extend(causal)
    return memory, truth


def distance(platforms: list[PlatformRecord]) -> float:
    return sum(
        math.hypot(p.pose_stop[0] - p.pose_start[0], p.pose_stop[1] - p.pose_start[1]) for p in platforms
    )
