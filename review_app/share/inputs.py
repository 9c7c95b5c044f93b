"""What an export or a clip starts from: an episode, its robot and kitchen, and a memory to narrate from.

Like the review app: an episode file alone is ingested into a scratch memory
(removed at exit); with a memory, the episode is one of its episodes, named by id
or by its file.
"""

from __future__ import annotations

import atexit
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from review_app.episode import Episode, read_episode, read_episode_summary
from review_app.errors import ReviewAppError, UnknownNameError
from review_app.memory import Memory, ingest_episode
from review_app.robot import Robot, load_robot
from review_app.world import Kitchen, load_kitchen

__all__ = ["ShareInputs", "load_share_inputs"]


@dataclass(frozen=True)
class ShareInputs:
    """An episode ready to export or film, with the memory that narrates it."""

    episode: Episode
    robot: Robot
    kitchen: Kitchen
    memory: Memory
    episode_id: str
    title: str
    timezone: str


def load_share_inputs(
    episode: str | Path,
    *,
    memory_path: Path | None = None,
    robot_path: Path | None = None,
    maps_dir: Path | None = None,
    scenes_dir: Path | None = None,
) -> ShareInputs:
    """Load ``episode`` (a file, or with ``memory_path`` an episode id or file in that memory).

    Raises:
        ReviewAppError: the file or memory is missing, or the memory's episode file is gone.
        UnknownNameError: the memory holds no such episode (the message lists the ones it holds).
    """
    path = Path(episode)
    memory = None
    if memory_path is None:
        if not path.is_file():
            raise ReviewAppError(
                f"episode file not found: {episode} (give an episode file, or an episode id with --memory M)"
            )
        episode_file = path
    else:
        if not memory_path.is_file():
            raise ReviewAppError(f"memory not found: {memory_path}")
        episode_id = read_episode_summary(path)[0].meta.episode_id if path.is_file() else str(episode)
        memory = Memory.open(memory_path, create=False)
        known = {e.episode_id: e for e in memory.episodes()}
        if episode_id not in known:
            memory.close()
            raise UnknownNameError("episode", episode_id, list(known))
        if path.is_file():
            episode_file = path
        else:
            source = known[episode_id].source_path
            if not source or not Path(source).is_file():
                memory.close()
                raise ReviewAppError(
                    f"episode {episode_id!r} is in {memory_path}, but its episode file {source!r} is not found; "
                    "give the episode file instead of its id"
                )
            episode_file = Path(source)
    loaded = read_episode(episode_file)
    for warning in loaded.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    robot = load_robot(robot_path or _beside(loaded.meta.robot, episode_file, default=("", "pr2")))
    kitchen = load_kitchen(_map_of(loaded.meta.map, episode_file), maps_dir=maps_dir, scenes_dir=scenes_dir)
    if memory is None:
        scratch = tempfile.mkdtemp(prefix="review-app-share-")
        atexit.register(shutil.rmtree, scratch, ignore_errors=True)  # a scratch memory, not the user's
        memory = Memory.open(Path(scratch) / "memory.sqlite")
        ingest_episode(memory, loaded, robot=robot, kitchen=kitchen, source_path=str(episode_file))
    meta = loaded.meta
    title = f"{meta.scene or meta.task or episode_file.name} · {meta.episode_id}"
    return ShareInputs(loaded, robot, kitchen, memory, meta.episode_id, title, meta.timezone)


def _beside(name: str, episode_file: Path, *, default: tuple[str, ...]) -> Path | None:
    """The robot description an episode names: None (the bundled one) for a default name."""
    if name in default:
        return None
    path = Path(name)
    return path if path.is_absolute() else episode_file.parent / path


def _map_of(name: str, episode_file: Path) -> str:
    """A map folder beside the episode file, else the bundled map's name."""
    path = Path(name)
    if not path.is_absolute() and (episode_file.parent / path).is_dir():
        return str(episode_file.parent / path)
    return name
