"""Simulation speed: seconds of episode per second of wall time (issue 2, item 7).

Runs the paper's pick-and-place, the table-setting run (most IK keyframes per
minute) and a generated day in both kitchens. The first call pays for loading
the robot and solving its carry posture; it is warmed up before timing.
"""

from __future__ import annotations

import time

from review_app.simulate import simulate


def _time(name: str, **kw: object) -> tuple[float, float, int]:
    t0 = time.perf_counter()
    ep = simulate(name, **kw)  # type: ignore[arg-type]
    wall = time.perf_counter() - t0
    return ep.duration_s, wall, ep.n_samples


def run(*, quick: bool = False) -> dict[str, float | str]:
    simulate("pick_and_place")  # warm-up: robot model, IK solvers, carry pose
    out: dict[str, float | str] = {}
    for name in ("pick_and_place", "table_setting", "loft_breakfast"):
        episode_s, wall, _ = _time(name)
        out[f"{name}_episode_s_per_wall_s"] = episode_s / wall
    hours = 0.05 if quick else 1.0
    for kitchen in ("armar3", "loft"):
        episode_s, wall, samples = _time("day", hours=hours, seed=1, kitchen=kitchen)
        out[f"day_{kitchen}_episode_s_per_wall_s"] = episode_s / wall
        out[f"day_{kitchen}_samples_per_s"] = samples / wall
        out[f"day_{kitchen}_wall_s"] = wall
    out["day_hours"] = hours
    out["note"] = "x real time; IK only at keyframes, joint-space quintic interpolation between them"
    return out
