"""``review-app serve`` and ``demo`` without a browser: inputs, errors, ports."""

from __future__ import annotations

import shutil
import socket
import subprocess
import sys

import pytest

from review_app.app import check_port
from review_app.commands.demo import demo_episode_path
from review_app.commands.serve import load_review
from review_app.episode_io import read_episode, write_episode
from review_app.errors import ReviewAppError, UnknownNameError
from review_app.simulate import simulate


def test_bundled_demo_is_what_the_simulator_makes_today():
    """The demo episode must not go stale: re-simulating gives the same samples and plan."""
    bundled = read_episode(demo_episode_path())
    fresh = simulate("pick_and_place", seed=0)
    assert bundled.meta.scene == "pick_and_place"
    assert bundled.plan == fresh.plan
    assert bundled.n_samples == fresh.n_samples
    assert abs(bundled.joint_positions - fresh.joint_positions).max() < 1e-9
    assert abs(bundled.base_poses[:, :2] - fresh.base_poses[:, :2]).max() < 1e-9


def test_load_review_of_the_demo_ingests_it_into_a_scratch_memory():
    inputs = load_review(episode_file=demo_episode_path(), memory_path=None, episode_id=None)
    assert inputs.episode_id == inputs.episode.meta.episode_id
    assert [e.episode_id for e in inputs.memory.episodes()] == [inputs.episode_id]
    assert "pick_and_place" in inputs.title


def test_missing_urdf_is_a_clear_error(tmp_path):
    episode = read_episode(demo_episode_path())
    moved = type(episode.meta)(**{**episode.meta.__dict__, "robot": str(tmp_path / "gone" / "robot.urdf")})
    path = tmp_path / "ep.mcap"
    write_episode(type(episode)(**{**episode.__dict__, "meta": moved}), path)
    with pytest.raises(ReviewAppError, match="robot.urdf"):
        load_review(episode_file=path, memory_path=None, episode_id=None)


def test_missing_map_is_a_clear_error_listing_known_kitchens(tmp_path):
    episode = read_episode(demo_episode_path())
    moved = type(episode.meta)(**{**episode.meta.__dict__, "map": "atlantis"})
    path = tmp_path / "ep.mcap"
    write_episode(type(episode)(**{**episode.__dict__, "meta": moved}), path)
    with pytest.raises(UnknownNameError, match="atlantis.*armar3"):
        load_review(episode_file=path, memory_path=None, episode_id=None)


def test_memory_without_the_episode_lists_the_known_ones(tmp_path):
    inputs = load_review(episode_file=demo_episode_path(), memory_path=None, episode_id=None)
    memory_file = tmp_path / "m.sqlite"
    shutil.copy(inputs.memory.path, memory_file)
    with pytest.raises(UnknownNameError, match=inputs.episode_id):
        load_review(episode_file=None, memory_path=memory_file, episode_id="nope")


def test_serve_needs_a_file_or_a_memory_and_episode():
    with pytest.raises(ReviewAppError, match="--memory"):
        load_review(episode_file=None, memory_path=None, episode_id=None)


def test_port_in_use_says_so_and_suggests_a_free_one():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(
            ReviewAppError, match=rf"port {port} on 127.0.0.1 is already in use; try --port \d+"
        ):
            check_port("127.0.0.1", port)


def test_serve_cli_on_a_non_episode_says_why_in_the_terminal(tmp_path):
    bogus = tmp_path / "notes.mcap"
    bogus.write_text("not an episode")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen(
        [sys.executable, "-m", "review_app.cli", "serve", str(bogus), "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stderr.readline()
        assert "review-app serve: error:" in line and "notes.mcap" in line
        assert "Traceback" not in line
    finally:
        proc.terminate()
        proc.communicate(timeout=30)
