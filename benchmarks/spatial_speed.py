"""One spatial description in a scene of 50 entities (budget: under 10 ms).

The scene is the armar3 kitchen's facilities plus movable objects of a few
kinds at random free spots on them, so many objects share a kind and the
descriptions need more than the support to tell them apart. Each timed call
builds the environment model from the object states and describes one object.
"""

from __future__ import annotations

import random
import time

from review_app.episode import ObjectState
from review_app.spatial import describe_location
from review_app.world import Kitchen, load_kitchen

KINDS = ("cup", "plate", "bowl", "milk", "cereal", "sponge", "spoon", "knife", "apple", "glass")


def scene(kitchen: Kitchen, n_entities: int, seed: int = 0) -> dict[str, ObjectState]:
    """Object states filling ``kitchen`` up to ``n_entities`` entities (facilities included)."""
    rng = random.Random(seed)
    tops = [f for f in kitchen.facilities.values() if not f.container]
    states: dict[str, ObjectState] = {}
    n_objects = n_entities - len(kitchen.facilities)
    tries = 0
    while len(states) < n_objects:
        tries += 1
        if tries > 100_000:
            raise RuntimeError(f"cannot fit {n_objects} objects in kitchen {kitchen.name!r}")
        f = rng.choice(tops)
        x = f.center[0] + rng.uniform(-f.size[0] / 2 + 0.06, f.size[0] / 2 - 0.06)
        y = f.center[1] + rng.uniform(-f.size[1] / 2 + 0.06, f.size[1] / 2 - 0.06)
        if any(abs(x - s.position[0]) < 0.11 and abs(y - s.position[1]) < 0.11 for s in states.values()):
            continue
        kind = rng.choice(KINDS)
        name = f"{kind}{len(states)}"
        states[name] = ObjectState(0.0, name, (x, y, f.height + 0.05), f.name, "", "", kind)
    return states


def run(*, quick: bool = False) -> dict[str, float | str]:
    kitchen = load_kitchen("armar3")
    states = scene(kitchen, 50)
    names = sorted(states)
    describe_location(kitchen, states, names[0])  # templates loaded, caches warm
    repeats = 1 if quick else 5
    times = []
    unambiguous = 0
    nodes = 0
    for _ in range(repeats):
        for name in names:
            t0 = time.perf_counter()
            d = describe_location(kitchen, states, name)
            times.append(time.perf_counter() - t0)
            unambiguous += d.unambiguous
            nodes += len(d.chain)
    times.sort()
    count = len(times)
    return {
        "entities": 50.0,
        "describe_ms_per_description": sum(times) / count * 1e3,
        "describe_ms_median": times[count // 2] * 1e3,
        "describe_ms_p95": times[int(0.95 * (count - 1))] * 1e3,
        "budget_describe_ms_per_description": 10.0,
        "unambiguous_fraction": unambiguous / count,
        "nodes_per_description": nodes / count,
        "descriptions": float(count),
    }
