"""``review-app simulate SCENARIO --out FILE.mcap``: run a scenario, write the episode."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from tqdm import tqdm

from review_app.simulate import simulate

__all__ = ["register", "run"]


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
        help="absolute start in epoch seconds (default: the scenario's fixed date)",
    )
    p.set_defaults(func=run)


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

    try:
        episode = simulate(
            args.scenario,
            seed=args.seed,
            hours=args.hours,
            kitchen=args.kitchen,
            start_time=args.start_time,
            progress=progress,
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
