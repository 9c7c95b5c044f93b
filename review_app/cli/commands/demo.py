"""``review-app demo``: the review app on the bundled demo episode (the paper's pick-and-place)."""

from __future__ import annotations

import argparse

from review_app.cli.serving import add_server_arguments, serve_until_interrupted
from review_app.paths import demo_episode_path

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        description="Print the demo episode's summary and serve it in the review app until Ctrl-C.",
    )
    add_server_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from review_app.cli.summary import format_summary
    from review_app.episode import episode_summary
    from review_app.viewer import load_review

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
