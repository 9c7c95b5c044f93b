"""``review-app serve``: open an episode in the browser (the viser review app)."""

from __future__ import annotations

import argparse
import sys

from review_app.cli.serving import add_server_arguments, serve_until_interrupted, url, wait
from review_app.episode import episode_location
from review_app.errors import ReviewAppError
from review_app.memory import memory_location

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "serve",
        description="Open an episode in the 3D review app. Give an episode file, or a memory and an "
        "episode id from `review-app episodes`. Prints the URL and serves until Ctrl-C.",
    )
    p.add_argument(
        "episode_file",
        nargs="?",
        type=episode_location,
        help="episode file (.mcap), or its URL (s3://, memory://, file://)",
    )
    p.add_argument(
        "--memory",
        type=memory_location,
        help="episodic memory (an SQLite file or a postgresql:// URL) holding the episode",
    )
    p.add_argument("--episode", help="episode id in --memory")
    add_server_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from review_app.viewer import check_port, load_review, start_error_page

    try:
        inputs = load_review(
            episode_file=args.episode_file,
            memory_path=args.memory,
            episode_id=args.episode,
            robot_path=args.robot,
            maps_dir=args.maps,
            scenes_dir=args.scenes,
        )
    except ReviewAppError as exc:
        check_port(args.host, args.port)
        print(f"review-app serve: error: {exc}", file=sys.stderr)
        page = start_error_page(args.host, args.port, str(args.episode_file or args.episode), str(exc))
        print(f"The page at {url(args.host, page.get_port())} shows this error. Ctrl-C to stop.", flush=True)
        wait()
        return 2
    return serve_until_interrupted(inputs, host=args.host, port=args.port, what=inputs.title)
