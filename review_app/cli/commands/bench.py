"""``review-app bench``: run the benchmarks, print figures, write them as JSON."""

from __future__ import annotations

import argparse
import importlib
import json
import platform
import sys
import time
from pathlib import Path

from review_app.errors import ReviewAppError, UnknownNameError
from review_app.paths import checkout_dir


def _bench_modules() -> tuple[str, ...]:
    """The benchmark modules, from ``benchmarks/`` beside the package (a source checkout only)."""
    root = checkout_dir()
    if root is None or not (root / "benchmarks" / "__init__.py").is_file():
        raise ReviewAppError(
            "the benchmarks ship with the source checkout, not the installed package: "
            "run `review-app bench` (or `make bench`) from a clone of the repository"
        )
    if str(root) not in sys.path:
        sys.path.insert(0, str(root))
    return tuple(importlib.import_module("benchmarks").BENCH_MODULES)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench")
    p.add_argument(
        "names", nargs="*", help="benchmarks to run (default: all, as listed in benchmarks/__init__.py)"
    )
    p.add_argument("--out", type=Path, default=Path("bench-results/bench.json"), help="JSON file to write")
    p.add_argument("--quick", action="store_true", help="small workloads (a smoke test, not figures)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    bench_modules = _bench_modules()
    names = args.names or list(bench_modules)
    for name in names:
        if name not in bench_modules:
            raise UnknownNameError("benchmark", name, bench_modules)
    results: dict[str, object] = {
        "machine": {"python": platform.python_version(), "cpu": platform.processor() or platform.machine()},
        "quick": bool(args.quick),
        "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    for name in names:
        print(f"== {name}", flush=True)
        module = importlib.import_module(f"benchmarks.{name}")
        figures = module.run(quick=args.quick)
        for key, value in figures.items():
            shown = f"{value:,.3f}" if isinstance(value, float) else str(value)
            print(f"   {key:48s} {shown}")
        results[name] = figures
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0
