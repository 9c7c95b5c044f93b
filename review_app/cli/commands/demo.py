"""``review-app demo``: the review app on the bundled demo episode (the paper's pick-and-place)."""

from __future__ import annotations

import argparse
from pathlib import Path

from review_app.cli.commands.serve import add_server_arguments, load_review, serve_until_interrupted
from review_app.paths import data_dir

__all__ = ["DEMO_EPISODE", "demo_episode_path", "register"]

#: The bundled demo episode, made by ``review-app simulate pick_and_place --seed 0``.
DEMO_EPISODE = "demo/pick_and_place.mcap"


def demo_episode_path() -> Path:
    return data_dir("scenes") / DEMO_EPISODE


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        help="open the review app on the bundled demo episode (pick-and-place in the paper's kitchen)",
        description="Print the demo episode's summary and serve it in the review app until Ctrl-C.",
    )
    add_server_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from review_app.cli.commands.info import format_summary
    from review_app.episode import episode_summary

    path = demo_episode_path()
    print(format_summary(episode_summary(path)), flush=True)
    inputs = load_review(
        episode_file=path,
        memory_path=None,
        episode_id=None,
        robot_path=args.robot,
        maps_dir=args.maps,
        scenes_dir=args.scenes,
    )
    print(flush=True)
    return serve_until_interrupted(inputs, host=args.host, port=args.port, what="the demo episode")
