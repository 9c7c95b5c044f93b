"""``review-app bench``: run the benchmarks, print figures, write them as JSON."""

from __future__ import annotations

import argparse
import importlib
import json
import platform
import time
from pathlib import Path

from review_app.benchmarks import BENCH_MODULES
from review_app.errors import UnknownNameError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="run the speed benchmarks and write their figures as JSON")
    p.add_argument("names", nargs="*", help=f"benchmarks to run (default: all of {', '.join(BENCH_MODULES)})")
    p.add_argument("--out", type=Path, default=Path("bench-results/bench.json"), help="JSON file to write")
    p.add_argument("--quick", action="store_true", help="small workloads (a smoke test, not figures)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    names = args.names or list(BENCH_MODULES)
    for name in names:
        if name not in BENCH_MODULES:
            raise UnknownNameError("benchmark", name, BENCH_MODULES)
    results: dict[str, object] = {
        "machine": {"python": platform.python_version(), "cpu": platform.processor() or platform.machine()},
        "quick": bool(args.quick),
        "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    for name in names:
        print(f"== {name}", flush=True)
        module = importlib.import_module(f"review_app.benchmarks.{name}")
        figures = module.run(quick=args.quick)
        for key, value in figures.items():
            shown = f"{value:,.3f}" if isinstance(value, float) else str(value)
            print(f"   {key:48s} {shown}")
        results[name] = figures
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0
