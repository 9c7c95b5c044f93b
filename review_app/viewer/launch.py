"""What ``serve`` and ``demo`` open: an episode, its robot, kitchen and memory, loaded and
checked before any server starts, and the review app started on them."""

from __future__ import annotations

import atexit
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from review_app.episode import Episode, read_episode
from review_app.errors import ReviewAppError, UnknownNameError
from review_app.memory import Memory, ingest_episode, is_memory_url
from review_app.robot import Robot, load_robot
from review_app.viewer.app import ReviewApp, start_app
from review_app.viewer.narration_bridge import narration_source
from review_app.viewer.replay import Replay
from review_app.world import Kitchen, load_kitchen

__all__ = ["ReviewInputs", "load_review", "serve"]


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
    memory_path: Path | str | None,
    episode_id: str | None,
    robot_path: Path | None = None,
    maps_dir: Path | None = None,
    scenes_dir: Path | None = None,
) -> ReviewInputs:
    """Load episode, robot, kitchen and memory; raise ReviewAppError on bad input.

    Give an episode file, or a memory and the id of an episode in it (whose file the
    memory names). An episode file alone is ingested into a scratch memory, removed at exit.
    The episode's warnings (e.g. a recording cut off) are printed to stderr.
    """
    if episode_file is None and (memory_path is None or episode_id is None):
        raise ReviewAppError("give an episode file, or --memory MEM.sqlite with --episode ID")
    if episode_file is not None and episode_id is not None and memory_path is None:
        raise ReviewAppError("--episode needs --memory")
    memory = None
    if episode_file is None:
        assert memory_path is not None and episode_id is not None
        if not is_memory_url(memory_path) and not Path(memory_path).exists():
            raise ReviewAppError(f"memory not found: {memory_path}")
        memory = Memory.open(memory_path, create=False)
        info = {e.episode_id: e for e in memory.episodes()}
        if episode_id not in info:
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


def serve(inputs: ReviewInputs, *, host: str, port: int) -> ReviewApp:
    """Start the app for ``inputs`` on ``host:port`` (0: a free port); returns the running app."""
    return start_app(
        Replay(inputs.episode, inputs.robot),
        inputs.kitchen,
        narration=narration_source(inputs.memory, inputs.episode_id),
        title=inputs.title,
        timezone=inputs.timezone,
        host=host,
        port=port,
    )
