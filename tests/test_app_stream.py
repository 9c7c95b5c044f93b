"""End-to-end: a memory's long episode served through its chunk index, in a real browser.

Ten minutes at 100 Hz (about 50 chunks) ingested into a memory the test owns, served
with ``load_review`` / ``serve`` as ``review-app serve --memory M --episode ID`` does:
the page shows the robot, and scrubbing moves it, with only the chunks around the
playhead decoded. The fixtures and helpers are tests/test_app.py's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from app_clients import free_port
from synthetic_episodes import synthetic_episode
from test_app import _open, _robot_shot, _set_number, _wait_for, browser  # noqa: F401 - browser: a fixture

from review_app.episode import overview_path, write_episode
from review_app.memory import Memory, ingest_episode
from review_app.viewer import load_review, serve

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def long_memory(tmp_path_factory) -> tuple[Path, str]:
    folder = tmp_path_factory.mktemp("app_stream")
    episode = synthetic_episode(60_000, seed=3)
    write_episode(episode, folder / "long.mcap")
    with Memory.open(folder / "memory.sqlite") as memory:
        ingest_episode(memory, episode, source_path=str(folder / "long.mcap"))
    return folder / "memory.sqlite", episode.meta.episode_id


@pytest.fixture(scope="module")
def app(long_memory):
    memory_path, episode_id = long_memory
    assert overview_path(memory_path, episode_id).is_file()  # ingest stored it
    running = serve(
        load_review(episode_file=None, memory_path=memory_path, episode_id=episode_id),
        host="127.0.0.1",
        port=free_port(),
    )
    yield running
    running.stop()


def test_a_long_episode_of_a_memory_is_served_through_its_chunks_and_shows_the_robot(browser, app):  # noqa: F811
    stream = app.replay.stream
    assert stream is not None, "the memory's episode is replayed through its chunk index"
    assert stream.n_chunks >= 40
    page, session = _open(browser, app)
    start = _robot_shot(page, "stream_00_t0")
    assert stream.chunks_decoded <= 6, (
        f"{stream.chunks_decoded} of {stream.n_chunks} chunks decoded for the page"
    )
    _set_number(page, "time (s)", 420.0)
    _wait_for(lambda: abs(session.t - session.replay.t_start - 420.0) < 0.02, "the playhead at 420 s")
    later = _robot_shot(page, "stream_01_t420")
    changed = np.mean(np.abs(start - later) > 25)
    assert changed > 0.002, f"only {changed:.4%} of the scene's pixels changed: the robot did not move"
    # the frame at 420 s, and the base path the highlight draws over the segment under the playhead
    lit = session.segments[session.current] if session.current is not None else None
    spanned = stream.chunks_covering(lit.t_start, lit.t_stop) if lit is not None else 0
    assert stream.chunks_decoded <= 12 + spanned, (
        f"{stream.chunks_decoded} of {stream.n_chunks} chunks decoded ({spanned} under the lit segment)"
    )
    assert stream.chunks_decoded < stream.n_chunks / 2, "the page never reads the file whole"
    page.close()
