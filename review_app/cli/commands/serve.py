"""``review-app serve``: open an episode in the browser (the viser review app)."""

from __future__ import annotations

import argparse
import atexit
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from review_app.errors import ReviewAppError

if TYPE_CHECKING:
    from review_app.episode import Episode
    from review_app.memory import Memory
    from review_app.robot import Robot
    from review_app.world import Kitchen

__all__ = [
    "ReviewInputs",
    "add_server_arguments",
    "load_review",
    "register",
    "serve",
    "serve_until_interrupted",
    "url",
]

#: Ports a server can bind; 0 asks the system for a free one.
PORT_RANGE = (0, 65535)


def port_number(text: str) -> int:
    """``--port``'s value as a port number; argparse shows the message of a bad one."""
    lo, hi = PORT_RANGE
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not lo <= port <= hi:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a port: give a whole number from {lo} to {hi} (0 picks a free port)"
        )
    return port


def url(host: str, port: int) -> str:
    """The address people open: ``http://host:port`` (IPv6 hosts in brackets)."""
    return f"http://[{host}]:{port}" if ":" in host else f"http://{host}:{port}"


def add_server_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--host", default="127.0.0.1", help="address to serve on (default: 127.0.0.1, this machine only)"
    )
    p.add_argument(
        "--port",
        type=port_number,
        default=8080,
        help="port to serve on, 0 for any free one (default: 8080)",
    )
    p.add_argument(
        "--robot", type=Path, help="robot description (.toml or .urdf); default: the episode's own"
    )
    p.add_argument("--maps", type=Path, help="folder of kitchen maps (default: the bundled maps/)")
    p.add_argument("--scenes", type=Path, help="folder of scene geometry (default: the bundled scenes/)")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "serve",
        help="replay an episode in the browser with narration, highlights and export",
        description="Open an episode in the 3D review app. Give an episode file, or a memory and an "
        "episode id from `review-app episodes`. Prints the URL and serves until Ctrl-C.",
    )
    p.add_argument("episode_file", nargs="?", type=Path, help="episode file (.mcap)")
    p.add_argument("--memory", type=Path, help="episodic memory (.sqlite) holding the episode")
    p.add_argument("--episode", help="episode id in --memory")
    add_server_arguments(p)
    p.set_defaults(func=run)


@dataclass
class ReviewInputs:
    """What the app needs, loaded and checked before any server starts."""

    episode: Episode
    robot: Robot
    kitchen: Kitchen
    memory: Memory
    episode_id: str
    title: str
    timezone: str


def load_review(
    *,
    episode_file: Path | None,
    memory_path: Path | None,
    episode_id: str | None,
    robot_path: Path | None = None,
    maps_dir: Path | None = None,
    scenes_dir: Path | None = None,
) -> ReviewInputs:
    """Load episode, robot, kitchen and memory; raise ReviewAppError on bad input."""
    from review_app.episode import read_episode
    from review_app.memory import Memory, ingest_episode
    from review_app.robot import load_robot
    from review_app.world import load_kitchen

    if episode_file is None and (memory_path is None or episode_id is None):
        raise ReviewAppError("give an episode file, or --memory MEM.sqlite with --episode ID")
    if episode_file is not None and episode_id is not None and memory_path is None:
        raise ReviewAppError("--episode needs --memory")
    memory = None
    if episode_file is None:
        assert memory_path is not None and episode_id is not None
        if not memory_path.exists():
            raise ReviewAppError(f"memory not found: {memory_path}")
        memory = Memory.open(memory_path, create=False)
        info = {e.episode_id: e for e in memory.episodes()}
        if episode_id not in info:
            from review_app.errors import UnknownNameError

            raise UnknownNameError("episode", episode_id, list(info))
        source = info[episode_id].source_path
        if not source or not Path(source).exists():
            raise ReviewAppError(
                f"episode {episode_id!r} is in {memory_path}, but its episode file {source!r} is not found; "
                "the app needs the file to replay the robot"
            )
        episode_file = Path(source)
    episode = read_episode(episode_file)
    for warning in episode.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    robot = load_robot(robot_path or _robot_of(episode.meta.robot, episode_file))
    kitchen = load_kitchen(_map_of(episode.meta.map, episode_file), maps_dir=maps_dir, scenes_dir=scenes_dir)
    if memory is None:
        scratch_dir = tempfile.mkdtemp(prefix="review-app-")
        atexit.register(shutil.rmtree, scratch_dir, ignore_errors=True)  # a scratch memory, not the user's
        memory = Memory.open(Path(scratch_dir) / "memory.sqlite")
        ingest_episode(memory, episode, robot=robot, kitchen=kitchen, source_path=str(episode_file))
    meta = episode.meta
    title = f"{meta.scene or meta.task or episode_file.name} · {meta.episode_id}"
    return ReviewInputs(episode, robot, kitchen, memory, meta.episode_id, title, meta.timezone)


def _robot_of(name: str, episode_file: Path) -> Path | None:
    if name in ("", "pr2"):
        return None
    path = Path(name)
    return path if path.is_absolute() else (episode_file.parent / path)


def _map_of(name: str, episode_file: Path) -> str:
    path = Path(name)
    if not path.is_absolute() and (episode_file.parent / path).is_dir():
        return str(episode_file.parent / path)
    return name


def serve(inputs: ReviewInputs, *, host: str, port: int):
    """Start the app for ``inputs``; returns the running ReviewApp."""
    from review_app.viewer import Replay, narration_source, start_app

    return start_app(
        Replay(inputs.episode, inputs.robot),
        inputs.kitchen,
        narration=narration_source(inputs.memory, inputs.episode_id),
        title=inputs.title,
        timezone=inputs.timezone,
        host=host,
        port=port,
    )


def run(args: argparse.Namespace) -> int:
    from review_app.viewer import check_port, start_error_page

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
        _wait()
        return 2
    return serve_until_interrupted(inputs, host=args.host, port=args.port, what=inputs.title)


def serve_until_interrupted(inputs: ReviewInputs, *, host: str, port: int, what: str) -> int:
    """Serve ``inputs``, print the URL, and stop cleanly on Ctrl-C."""
    app = serve(inputs, host=host, port=port)
    print(f"Review app for {what}: {url(host, app.server.get_port())}  (Ctrl-C to stop)", flush=True)
    try:
        _wait()
    finally:
        app.stop()
    return 0


def _wait() -> None:
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
