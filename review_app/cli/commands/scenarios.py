"""``review-app scenarios``: list the bundled task scenarios."""

from __future__ import annotations

import argparse

from review_app.simulate import available_scenarios, scenario_dir
from review_app.world import read_toml

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "scenarios",
        description="List the scenarios bundled in scenes/scenarios/ with their kitchen and a "
        "one-line description. Copy one and edit it to make your own.",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    listed = available_scenarios()
    width = max((len(n) for n in listed), default=0)
    for name, description in listed.items():
        kitchen = str(read_toml(scenario_dir() / f"{name}.toml").get("kitchen", ""))
        print(f"{name:{width}s}  [{kitchen}]  {description}")
    print(f"({len(listed)} scenarios in {scenario_dir()})")
    return 0
