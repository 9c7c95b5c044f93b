"""What ``serve`` and ``demo`` open: an episode, its robot, kitchen and memory, loaded and
checked before any server starts, and the review app started on them."""

from __future__ import annotations

import atexit
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from review_app.episode import (
    Episode,
    EpisodeOverview,
    EpisodeStream,
    EpisodeURL,
    episode_location,
    episode_overview,
    open_episode_stream,
    overview_path,
    read_episode,
    read_overview,
    write_overview,
)
from review_app.errors import EpisodeFileError, ReviewAppError, UnknownNameError
from review_app.memory import Memory, ingest_episode, is_memory_url
from review_app.robot import Robot, load_robot
from review_app.viewer.app import ReviewApp, start_app
from review_app.viewer.bookmarks import BookmarkHub
from review_app.viewer.narration_bridge import narration_source
from review_app.viewer.replay import Replay
from review_app.viewer.robot_drawing import robot_meshes
from review_app.viewer.scene import open_floor
from review_app.world import Kitchen, load_kitchen

__all__ = ["ReviewInputs", "load_review", "serve"]


@dataclass
class ReviewInputs:
    """What the app needs, loaded and checked before any server starts."""

    #: The episode read whole; None when it is replayed through its chunk index
    #: (:attr:`replay` is then :meth:`Replay.streamed`, from the stored overview).
    episode: Episode | None
    robot: Robot
    #: The episode's map; when it names none, an open floor sized to where the robot went
    #: (:func:`~review_app.viewer.scene.open_floor`, named :data:`~review_app.viewer.scene.NO_MAP`).
    kitchen: Kitchen
    memory: Memory
    episode_id: str
    title: str
    timezone: str
    #: What the page says: meshes stood in for, no map, hands not computed.
    warnings: tuple[str, ...] = ()
    #: What the app replays: through the stream when an overview is stored, else the episode read whole.
    replay: Replay | None = None


def load_review(
    *,
    episode_file: Path | EpisodeURL | None,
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

    The replay reads the episode through its chunk index (only the chunks around the
    playhead) with the overview ingest stored (:func:`~review_app.episode.overview_path`),
    so a day-long episode opens without reading the file. An episode of a memory without
    one is read whole once and its overview stored for the next time.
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
        location = episode_location(source) if source else None
        if location is None or not location.is_file():
            raise ReviewAppError(
                f"episode {episode_id!r} is in {memory_path}, but its episode file {source!r} is not found; "
                "the app needs the file to replay the robot"
            )
        episode_file = location
    stored = None if memory is None else overview_path(memory_path or memory.path, str(episode_id))
    stream, overview = _streamed(episode_file, stored)
    episode: Episode | None = None
    if stream is not None:
        meta, read_warnings = stream.meta, stream.warnings
    else:
        episode = read_episode(episode_file)
        meta, read_warnings = episode.meta, episode.warnings
    for warning in read_warnings:
        print(f"warning: {warning}", file=sys.stderr)
    robot = load_robot(robot_path or _robot_of(meta.robot, episode_file))
    page_warnings = list(robot_meshes(robot).warnings)
    kitchen = None
    if meta.map:
        kitchen = load_kitchen(_map_of(meta.map, episode_file), maps_dir=maps_dir, scenes_dir=scenes_dir)
    else:
        page_warnings.append(
            "no map: the episode names none, so the robot is drawn on an open floor sized to where it went, "
            "and the narration speaks of coordinates and directions, not places"
        )
    if memory is None:
        assert episode is not None
        scratch_dir = tempfile.mkdtemp(prefix="review-app-")
        atexit.register(shutil.rmtree, scratch_dir, ignore_errors=True)  # a scratch memory, not the user's
        memory = Memory.open(Path(scratch_dir) / "memory.sqlite")
        # A log whose hands cannot be placed is still replayed: stored anyway, said on the page.
        # Ingest stores the overview beside the scratch memory: the replay then streams too.
        report = ingest_episode(
            memory, episode, robot=robot, kitchen=kitchen, source_path=str(episode_file), force=True
        )
        page_warnings.extend(w for w in report.warnings if w.startswith("stored anyway"))
        stream, overview = _streamed(episode_file, overview_path(memory.path, meta.episode_id))
    elif stream is None and stored is not None:
        assert episode is not None
        if _store_overview(episode, stored):
            stream, overview = _streamed(episode_file, stored)
    if stream is not None and overview is not None:
        episode = None  # the arrays read for ingest go; the stream reads what is shown
        replay = Replay.streamed(stream, overview, robot)
    else:
        assert episode is not None
        replay = Replay(episode, robot)
    if kitchen is None:
        kitchen = open_floor(replay)
    for warning in page_warnings:
        print(f"warning: {warning}", file=sys.stderr)
    title = f"{meta.scene or meta.task or episode_file.name} · {meta.episode_id}"
    return ReviewInputs(
        episode, robot, kitchen, memory, meta.episode_id, title, meta.timezone, tuple(page_warnings), replay
    )


def _streamed(
    episode_file: Path | EpisodeURL, stored: Path | None
) -> tuple[EpisodeStream, EpisodeOverview] | tuple[None, None]:
    """The episode's stream and its stored overview, or (None, None) when there is no usable overview.

    An overview of another recording (the file written again since ingest) or of an older
    format is said on stderr and not used (the caller builds a new one from the file read
    whole); a file the stream cannot index is read whole.
    """
    if stored is None or not stored.is_file():
        return None, None
    try:
        overview = read_overview(stored)
        stream = open_episode_stream(episode_file)
    except EpisodeFileError as exc:
        print(f"warning: {exc}; reading the whole episode file instead", file=sys.stderr)
        return None, None
    same = overview.joint_names == stream.joint_names and (overview.t_start, overview.t_stop) == (
        stream.t_start,
        stream.t_stop,
    )
    if not same:
        stream.close()
        print(
            f"warning: the stored overview {stored} is of another recording than {episode_file} "
            "(was the file written again? then ingest it again with --replace); "
            "reading the whole episode file instead",
            file=sys.stderr,
        )
        return None, None
    return stream, overview


def _store_overview(episode: Episode, stored: Path) -> bool:
    """Store the overview of an episode ingested before overviews were (it streams next time)."""
    try:
        write_overview(episode_overview(episode), stored)
    except EpisodeFileError as exc:
        print(f"warning: {exc}", file=sys.stderr)
        return False
    return True


def _robot_of(name: str, episode_file: Path | EpisodeURL) -> Path | None:
    if name in ("", "pr2"):
        return None
    path = Path(name)
    if path.is_absolute() or isinstance(episode_file, EpisodeURL):  # no folder beside a URL
        return path
    return episode_file.parent / path


def _map_of(name: str, episode_file: Path | EpisodeURL) -> str:
    path = Path(name)
    if isinstance(episode_file, EpisodeURL):  # no folder beside a URL: a map by name
        return name
    if not path.is_absolute() and (episode_file.parent / path).is_dir():
        return str(episode_file.parent / path)
    return name


def serve(inputs: ReviewInputs, *, host: str, port: int) -> ReviewApp:
    """Start the app for ``inputs`` on ``host:port`` (0: a free port); returns the running app."""
    replay = inputs.replay
    if replay is None:
        if inputs.episode is None:
            raise ValueError("ReviewInputs holds neither an episode nor a replay")
        replay = Replay(inputs.episode, inputs.robot)
    return start_app(
        replay,
        inputs.kitchen,
        narration=narration_source(inputs.memory, inputs.episode_id),
        title=inputs.title,
        timezone=inputs.timezone,
        host=host,
        port=port,
        warnings=inputs.warnings,
        bookmarks=BookmarkHub(inputs.memory, inputs.episode_id, load_episode=lambda: _whole_episode(inputs)),
    )


def _whole_episode(inputs: ReviewInputs) -> Episode:
    """The episode read whole (a clip draws from its samples): the one in memory, else its file again."""
    if inputs.episode is not None:
        return inputs.episode
    info = {e.episode_id: e for e in inputs.memory.episodes()}.get(inputs.episode_id)
    location = episode_location(info.source_path) if info is not None and info.source_path else None
    if location is None:
        raise ReviewAppError(f"the memory names no file of episode {inputs.episode_id!r} to clip from")
    return read_episode(location)
