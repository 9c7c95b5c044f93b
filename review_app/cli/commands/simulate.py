"""``review-app simulate SCENARIO --out FILE.mcap``: run a scenario, write the episode."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from tqdm import tqdm

from review_app.errors import QueryError
from review_app.memory import memory_location
from review_app.simulate import WorldStart, scenario_kitchen, simulate

if TYPE_CHECKING:
    from review_app.memory import Memory

__all__ = ["register", "run", "world_from_memory"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        description="Execute a scenario (a bundled name from `review-app scenarios`, or a scenario "
        ".toml file) with the PR2 model in its kitchen and write the episode it logs at 100 Hz: "
        "joint states, base pose, plan steps, object states, causal events. The same seed gives "
        "the same episode. `day` generates hours of random but valid tasks.",
    )
    p.add_argument("scenario", help="scenario name or path to a scenario .toml")
    p.add_argument("--out", type=Path, required=True, help="episode file to write (.mcap)")
    p.add_argument("--seed", type=int, default=0, help="random seed: speeds, pauses, placements (default 0)")
    p.add_argument(
        "--hours", type=float, default=None, help="length of a generated day (day only; default 1)"
    )
    p.add_argument("--kitchen", default=None, help="kitchen of a generated day (day only; default armar3)")
    p.add_argument(
        "--start-time",
        type=float,
        default=None,
        help="absolute start in epoch seconds (default: the scenario's fixed date; with --continue, "
        "a minute after the continued episode ends)",
    )
    p.add_argument(
        "--continue",
        dest="continue_memory",
        metavar="MEMORY",
        type=memory_location,
        default=None,
        help="start from the world this memory ends in for the scenario's kitchen: every object where it "
        "was last seen, doors left open, the base where it stood, the clock after the last episode "
        "(an SQLite file or a postgresql:// URL; ingest the new episode into it to continue again)",
    )
    p.set_defaults(func=run)


def world_from_memory(memory: Memory, kitchen: str, *, where: str = "the memory") -> WorldStart:
    """The world ``memory`` ends in for ``kitchen``: the start of a continued episode.

    Each object's last state in the kitchen's episodes, the doors its last episode
    left open, the base pose of its last base move and the end of that episode.

    Raises:
        QueryError: the memory has no episode in ``kitchen`` (names those it has), or
            its world ends with an object in a hand.
    """
    from review_app.clock import clock_text
    from review_app.memory import PlatformRecord
    from review_app.world import load_kitchen

    names: dict[str, str] = {}
    episodes = []
    for info in memory.episodes():
        if info.map not in names:
            try:
                names[info.map] = load_kitchen(info.map).name
            except Exception:  # a map that no longer loads is not this kitchen
                names[info.map] = info.map
        if names[info.map] == kitchen:
            episodes.append(info)
    if not episodes:
        kitchens = sorted(set(names.values())) or ["none: the memory is empty"]
        raise QueryError(
            f"--continue {where}: no episode in kitchen {kitchen!r} to continue; its episodes are in "
            + ", ".join(kitchens)
        )
    last = max(episodes, key=lambda e: e.t_stop)
    source = (
        f"{where}, episode {last.episode_id} (ended {clock_text(last.t_stop, last.timezone)} {last.timezone})"
    )
    seen: dict[str, tuple[float, str, tuple[float, float, float], str]] = {}
    for info in episodes:
        for state in memory.object_states(episode_id=info.episode_id):
            if state.name not in seen or state.t >= seen[state.name][0]:
                seen[state.name] = (state.t, state.facility, state.position, state.held_by)
    held = sorted(f"the {name} in the {hand} hand" for name, (_, _, _, hand) in seen.items() if hand)
    if held:
        raise QueryError(
            f"--continue: {source} ends with {', '.join(held)}; continue from a memory whose "
            "last episode put everything down"
        )
    doors: set[str] = set()
    for step in memory.plan_steps(episode_id=last.episode_id):
        location = step.parameter("location") or ""
        if step.outcome == "success" and step.name in ("open", "close"):
            (doors.add if step.name == "open" else doors.discard)(location)
    moves = [
        r
        for r in memory.query(episode_id=last.episode_id, types=("platform",))
        if isinstance(r, PlatformRecord)
    ]
    return WorldStart(
        kitchen=kitchen,
        objects={name: (facility, position) for name, (_, facility, position, _) in seen.items()},
        doors_open=frozenset(doors),
        base_pose=moves[-1].pose_stop if moves else None,
        t_end=last.t_stop,
        source=source,
    )


def run(args: argparse.Namespace) -> int:
    from review_app.episode import write_episode

    t0 = time.perf_counter()
    bar = None

    def progress(done_s: float, total_s: float | None) -> None:
        nonlocal bar
        if total_s is None:
            return
        if bar is None:
            bar = tqdm(total=round(total_s), unit="s", desc=f"simulating {args.scenario}", file=sys.stderr)
        bar.update(min(round(done_s), bar.total) - bar.n)

    start = None
    if args.continue_memory is not None:
        from review_app.memory import Memory

        with Memory.open(args.continue_memory, create=False) as memory:
            kitchen = scenario_kitchen(args.scenario, kitchen=args.kitchen)
            start = world_from_memory(memory, kitchen, where=f"memory {args.continue_memory}")
        print(f"continuing from {start.source}", file=sys.stderr)
    try:
        episode = simulate(
            args.scenario,
            seed=args.seed,
            hours=args.hours,
            kitchen=args.kitchen,
            start_time=args.start_time,
            progress=progress,
            start=start,
        )
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - t0
    write_episode(episode, args.out)
    failed = sum(1 for s in episode.plan if s.outcome != "success")
    print(
        f"wrote {args.out}: {episode.meta.scene} in {episode.meta.map}, {episode.duration_s:,.1f} s, "
        f"{episode.n_samples:,} samples, {len(episode.plan)} plan steps ({failed} not successful), "
        f"{len(episode.objects):,} object states, {len(episode.causal)} causal events; "
        f"simulated in {wall:.2f} s ({episode.duration_s / max(wall, 1e-9):,.0f}x real time)"
    )
    return 0
