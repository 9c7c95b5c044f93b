"""Narration speed: query + narrate a 10-minute window of a 100,000-record memory (budget 50 ms),
and a whole day at E = 2 (budget 500 ms); plus the narrator alone on synthetic records.

The records come from :func:`synthetic_story`: pick-and-place cycles in the
paper's kitchen (moves, reaches, grasps, carries, releases, with their plan
steps and object states), about 22 records and 20 s a cycle.
"""

from __future__ import annotations

import datetime as dt
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from review_app.episode import EpisodeMeta, ObjectState
from review_app.memory import (
    ActionRecord,
    EndEffectorRecord,
    GraspRecord,
    Memory,
    PlatformRecord,
    Record,
    ingest_records,
)
from review_app.world import Kitchen, load_kitchen

__all__ = ["run", "synthetic_story"]

_GRASP_ROLES = ("agent", "hand", "location", "object")


def _stand(kitchen: Kitchen, facility: str) -> tuple[float, float, float]:
    """Where the base stands at ``facility``: its map point, facing the box."""
    f = kitchen.facilities[facility]
    x, y = f.position
    theta = math.atan2(f.center[1] - y, f.center[0] - x)
    return (x, y, theta)


def synthetic_story(
    kitchen: Kitchen,
    *,
    n_cycles: int,
    t0: float = 1490757888.0,
    episode_id: str = "synthetic",
    seed: int = 0,
) -> tuple[list[Record], list[ObjectState]]:
    """Pick-and-place cycles: records (time-ordered, ids 1..N) and the object states they cause."""
    rng = np.random.default_rng(seed)
    facilities = [n for n in kitchen.facilities if kitchen.facilities[n].kind != "appliance"] or list(
        kitchen.facilities
    )
    where = {name: spec.facility for name, spec in kitchen.objects.items()}
    pos = {name: spec.position for name, spec in kitchen.objects.items()}
    names = sorted(kitchen.objects)
    records: list[Record] = []
    states: list[ObjectState] = []
    t = t0
    base = _stand(kitchen, facilities[0])
    at = facilities[0]

    def add(r: Record) -> None:
        records.append(r)

    def drive(to: str) -> None:
        nonlocal t, base, at
        goal = _stand(kitchen, to)
        t_a = t
        n = 2 + int(rng.integers(0, 2))
        prev = base
        for k in range(1, n + 1):
            f = k / n
            mid = (
                base[0] + (goal[0] - base[0]) * f + (0 if k == n else float(rng.normal(0, 0.1))),
                base[1] + (goal[1] - base[1]) * f + (0 if k == n else float(rng.normal(0, 0.1))),
                goal[2] if k == n else math.atan2(goal[1] - base[1], goal[0] - base[0]),
            )
            dur = 1.0 + math.hypot(mid[0] - prev[0], mid[1] - prev[1]) / 0.5
            add(PlatformRecord(prev, mid, t, t + dur, episode_id=episode_id))
            t += dur
            prev = mid
        add(ActionRecord("move", ("robot", at, to), ("agent", "from", "to"), t_a, t, episode_id=episode_id))
        base, at = goal, to

    def hand_moves(start: np.ndarray, stop: np.ndarray, n: int) -> np.ndarray:
        nonlocal t
        c, s = math.cos(base[2]), math.sin(base[2])
        pts = [start + (stop - start) * k / n for k in range(n + 1)]
        for a, b in zip(pts[:-1], pts[1:], strict=True):
            dur = 0.6 + float(rng.random()) * 0.6

            def in_base(p: np.ndarray) -> tuple[float, float, float]:
                dx, dy = p[0] - base[0], p[1] - base[1]
                return (c * dx + s * dy, -s * dx + c * dy, p[2])

            add(
                EndEffectorRecord(
                    at,
                    "right",
                    tuple(a),
                    in_base(a),
                    tuple(b),
                    in_base(b),
                    t,
                    t + dur,
                    episode_id=episode_id,
                )
            )
            t += dur
        return stop

    rest_offset = np.array([0.3, -0.2, 0.9])

    def rest() -> np.ndarray:
        c, s = math.cos(base[2]), math.sin(base[2])
        o = rest_offset
        return np.array([base[0] + c * o[0] - s * o[1], base[1] + s * o[0] + c * o[1], o[2]])

    for _ in range(n_cycles):
        obj = names[int(rng.integers(0, len(names)))]
        src = where[obj]
        dst = facilities[int(rng.integers(0, len(facilities)))]
        if dst == src:
            dst = (
                facilities[(facilities.index(dst) + 1) % len(facilities)]
                if dst in facilities
                else facilities[0]
            )
        drive(src)
        t_g = t
        target = np.array(pos[obj], dtype=float)
        hand = hand_moves(rest(), target, 4)
        t += 0.5
        add(GraspRecord("grasp", obj, t, "right", episode_id=episode_id))
        states.append(ObjectState(t, obj, tuple(hand), "", kitchen.objects[obj].characteristic, "right"))
        add(ActionRecord("grasp", ("robot", "right", src, obj), _GRASP_ROLES, t_g, t, episode_id=episode_id))
        t += 0.2
        hand = hand_moves(hand, rest(), 2)
        drive(dst)
        t_p = t
        f = kitchen.facilities[dst]
        place = np.array(
            [
                f.center[0] * 0.5 + f.position[0] * 0.5 + float(rng.uniform(-0.15, 0.15)),
                f.center[1] * 0.5 + f.position[1] * 0.5 + float(rng.uniform(-0.15, 0.15)),
                f.height + 0.05,
            ]
        )
        hand = hand_moves(rest(), place, 2)
        t += 0.5
        add(GraspRecord("release", obj, t, "right", episode_id=episode_id))
        states.append(ObjectState(t, obj, tuple(place), dst, kitchen.objects[obj].characteristic, ""))
        where[obj], pos[obj] = dst, tuple(place)
        add(
            ActionRecord(
                "put-down", ("robot", "right", dst, obj), _GRASP_ROLES, t_p, t, episode_id=episode_id
            )
        )
        t += 0.2
        hand = hand_moves(hand, rest(), 2)
        t += float(rng.random()) * 2.0
    records.sort(key=lambda r: (r.t_start, r.t_stop))
    out: list[Record] = []
    for i, r in enumerate(records, start=1):
        out.append(type(r)(**{**_fields(r), "id": i}))  # type: ignore[arg-type]
    return out, states


def _fields(r: Record) -> dict[str, object]:
    from dataclasses import fields

    return {f.name: getattr(r, f.name) for f in fields(r) if f.init}


def _timed(fn, repeats: int) -> tuple[float, float]:
    """Best wall-clock and best CPU seconds of ``repeats`` calls (the machine is shared)."""
    wall = cpu = math.inf
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu


def _put(out: dict[str, float | str], key: str, timed: tuple[float, float]) -> None:
    out[f"{key}_ms"] = timed[0] * 1000
    out[f"{key}_cpu_ms"] = timed[1] * 1000


def synthetic_memory(
    memory: Memory, kitchen: Kitchen, *, days: int, episodes_per_day: int, cycles_per_episode: int, t0: float
) -> list[tuple[str, float, float]]:
    """Fill ``memory`` with ``days`` working days (from 08:00 UTC), each of several back-to-back
    episodes of pick-and-place; returns (episode id, start, stop) of each."""
    out = []
    for d in range(days):
        t = t0 + d * 86_400 + 8 * 3600
        for e in range(episodes_per_day):
            eid = f"synthetic-d{d}-e{e}"
            records, states = synthetic_story(
                kitchen, n_cycles=cycles_per_episode, t0=t, episode_id=eid, seed=d * 100 + e
            )
            meta = EpisodeMeta(eid, "pr2", "armar3", "", "pick and place", t, "UTC", "synthetic")
            ingest_records(memory, meta, records, objects=states)
            out.append((eid, t, records[-1].t_stop))
            t = records[-1].t_stop + 5.0
    return out


def run(*, quick: bool = False) -> dict[str, float | str]:
    from review_app.memory import Memory
    from review_app.narrate import Levels, NarrationQuery, narrate_query, narrate_records

    kitchen = load_kitchen("armar3")
    out: dict[str, float | str] = {}
    repeats = 3 if quick else 7
    records, states = synthetic_story(kitchen, n_cycles=60)
    t_first = records[0].t_start
    window = [r for r in records if r.t_stop >= t_first + 300 and r.t_start <= t_first + 900]
    for lv in ((3, 2, 2), (3, 1, 3), (2, 2, 2)):
        levels = Levels(*lv)
        narrate_records(window, kitchen, levels, object_states=states)  # warm the template cache
        timed = _timed(
            lambda levels=levels: narrate_records(window, kitchen, levels, object_states=states), repeats
        )
        _put(out, f"narrate_records_10min_E{lv[0]}A{lv[1]}S{lv[2]}", timed)
    out["records_in_10min_window"] = float(len(window))

    days, per_day, cycles = (1, 2, 60) if quick else (8, 6, 95)
    t0 = 1490659200.0  # 2017-03-28 00:00 UTC
    with tempfile.TemporaryDirectory() as tmp:
        with Memory.open(Path(tmp) / "bench.sqlite") as memory:
            t_ingest = time.perf_counter()
            episodes = synthetic_memory(
                memory, kitchen, days=days, episodes_per_day=per_day, cycles_per_episode=cycles, t0=t0
            )
            out["ingest_s"] = time.perf_counter() - t_ingest
            out["memory_records"] = float(memory.count())
            # a 10-minute window in the middle of the last day, across an episode boundary
            _, start, stop = episodes[-per_day // 2 - 1]
            w0 = stop - 300.0
            out["records_in_queried_10min"] = float(len(memory.query(t_from=w0, t_to=w0 + 600)))
            for lv in ((3, 2, 2), (3, 1, 3), (3, 3, 1), (2, 2, 2), (1, 2, 2)):
                q = NarrationQuery(Levels(*lv), t_from=w0, t_to=w0 + 600)
                narrate_query(memory, q)
                _put(
                    out,
                    f"query_narrate_10min_E{lv[0]}A{lv[1]}S{lv[2]}",
                    _timed(lambda q=q: narrate_query(memory, q), repeats),
                )
            day = dt.datetime.fromtimestamp(episodes[-1][1], dt.UTC).date()
            day_q = NarrationQuery(Levels(2, 2, 2), day=day)
            out["segments_in_day_E2"] = float(len(narrate_query(memory, day_q)))
            out["records_in_day"] = float(len(memory.query(day=day)))
            _put(out, "query_narrate_day_E2", _timed(lambda: narrate_query(memory, day_q), repeats))
        if not quick:  # the worst case: all 100,000 records in one round-the-clock day
            with Memory.open(Path(tmp) / "busy.sqlite") as memory:
                episodes = synthetic_memory(
                    memory, kitchen, days=1, episodes_per_day=48, cycles_per_episode=cycles, t0=t0 - 8 * 3600
                )
                day = dt.datetime.fromtimestamp(episodes[0][1], dt.UTC).date()
                busy_q = NarrationQuery(Levels(2, 2, 2), day=day)
                out["busy_day_records"] = float(len(memory.query(day=day)))
                out["busy_day_segments_E2"] = float(len(narrate_query(memory, busy_q)))
                _put(out, "busy_day_query_narrate_E2", _timed(lambda: narrate_query(memory, busy_q), 3))
    out["budget_query_narrate_10min_ms"] = 50.0
    out["budget_query_narrate_day_E2_ms"] = 500.0
    out["note"] = (
        f"memory: {days} days x {per_day} episodes x {cycles} pick-and-place cycles (about 22 records "
        "and 20 s a cycle); a day is its working hours of back-to-back episodes"
    )
    return out
