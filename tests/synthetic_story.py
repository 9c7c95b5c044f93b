"""Pick-and-place cycles in a kitchen as memory records and object states, for the narration tests.

About 22 records and 20 s a cycle: moves, reaches, grasps, carries, releases, with their
plan steps and object states. The narration benchmark keeps its own copy
(``benchmarks/narrate_speed.py``).
"""

from __future__ import annotations

import math

import numpy as np

from review_app.episode import ObjectState
from review_app.memory import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record
from review_app.world import Kitchen

__all__ = ["synthetic_story"]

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
                    tuple(a),  # type: ignore[arg-type]
                    in_base(a),
                    tuple(b),  # type: ignore[arg-type]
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
        where[obj], pos[obj] = dst, tuple(place)  # type: ignore[assignment]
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
