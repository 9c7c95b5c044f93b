"""``review-app serve`` and ``demo`` without a browser: inputs, errors, ports."""

from __future__ import annotations

import shutil
import socket
import subprocess
import sys

import pytest

from review_app.episode import overview_path
from review_app.episode.mcap import read_episode, write_episode
from review_app.errors import ReviewAppError, UnknownNameError
from review_app.paths import demo_episode_path
from review_app.simulate.run import simulate
from review_app.viewer import load_review
from review_app.viewer.app import check_port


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
    # Ingest stored the overview beside the scratch memory, so the replay streams the file.
    assert inputs.episode is None and inputs.replay is not None
    assert inputs.episode_id == inputs.replay.overview.episode_id
    assert overview_path(inputs.memory.path, inputs.episode_id).is_file()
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


@pytest.mark.parametrize("port", ["70000", "65536", "-1", "eighty", "8.5", ""])
def test_a_port_out_of_range_or_not_a_number_is_a_clear_error(port, capsys):
    from review_app.cli.program import main

    for command in ("serve", "demo"):
        with pytest.raises(SystemExit) as exited:
            main([command, f"--port={port}"])
        assert exited.value.code == 2
        err = capsys.readouterr().err
        assert (
            f"review-app {command}: error: argument --port: '{port}' is not a port: "
            "give a whole number from 0 to 65535 (0 picks a free port)"
        ) in err
        assert "Traceback" not in err


def _serve_port_zero(*args: str) -> tuple[subprocess.Popen, str]:
    """Start `review-app serve ... --port 0`; returns the process and the line that gives the URL."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "review_app.cli", "serve", *args, "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    seen = []
    for line in proc.stdout:  # viser's own banner comes first
        seen.append(line)
        if "Ctrl-C to stop" in line:
            return proc, line
    return proc, "".join(seen)


def _http_status(url: str) -> int:
    import urllib.request

    with urllib.request.urlopen(url, timeout=30) as response:
        return response.status


def test_serve_port_0_picks_a_free_port_and_prints_its_real_url():
    import re

    proc, line = _serve_port_zero(str(demo_episode_path()))
    try:
        found = re.search(r"Review app for .*: http://127\.0\.0\.1:(\d+)  \(Ctrl-C to stop\)", line)
        assert found, line
        port = int(found.group(1))
        assert port != 0
        assert _http_status(f"http://127.0.0.1:{port}") == 200
    finally:
        proc.terminate()
        proc.communicate(timeout=30)


def test_the_error_page_on_port_0_prints_its_real_url(tmp_path):
    import re

    bogus = tmp_path / "notes.mcap"
    bogus.write_text("not an episode")
    proc, line = _serve_port_zero(str(bogus))
    try:
        found = re.search(r"The page at http://127\.0\.0\.1:(\d+) shows this error", line)
        assert found, line
        assert int(found.group(1)) != 0
        assert _http_status(f"http://127.0.0.1:{found.group(1)}") == 200
    finally:
        proc.terminate()
        proc.communicate(timeout=30)


def _ingested_demo(tmp_path):
    from review_app.memory import Memory, ingest_episode

    episode_file = tmp_path / "demo.mcap"
    shutil.copy(demo_episode_path(), episode_file)
    memory_file = tmp_path / "m.sqlite"
    episode = read_episode(episode_file)
    with Memory.open(memory_file) as memory:
        ingest_episode(memory, episode, source_path=str(episode_file))
    return episode, memory_file


def test_serving_a_memorys_episode_streams_it_through_the_stored_overview(tmp_path, monkeypatch):
    from review_app.viewer import launch

    episode, memory_file = _ingested_demo(tmp_path)
    eid = episode.meta.episode_id
    monkeypatch.setattr(launch, "read_episode", _never_read_whole)
    inputs = load_review(episode_file=None, memory_path=memory_file, episode_id=eid)
    assert inputs.episode is None and inputs.replay is not None
    assert inputs.title == f"pick_and_place · {eid}"
    poses = inputs.replay.link_poses(episode.t_start + 3.0)
    i = int((episode.t <= episode.t_start + 3.0).sum()) - 1
    assert tuple(poses.base_position[:2]) == tuple(episode.base_poses[i, :2])


def _never_read_whole(path):
    raise AssertionError(f"{path} was read whole")


def test_a_memory_ingested_without_an_overview_gets_one_the_first_time_it_is_served(tmp_path, capsys):
    episode, memory_file = _ingested_demo(tmp_path)
    eid = episode.meta.episode_id
    stored = overview_path(memory_file, eid)
    stored.unlink()
    inputs = load_review(episode_file=None, memory_path=memory_file, episode_id=eid)
    assert stored.is_file() and inputs.episode is None  # built once, then streamed


def test_an_overview_of_another_recording_is_said_and_the_file_read_whole(tmp_path, capsys):
    from review_app.episode import episode_overview, read_overview, write_overview

    episode, memory_file = _ingested_demo(tmp_path)
    eid = episode.meta.episode_id
    other = simulate("pick_and_place", seed=3)
    write_overview(episode_overview(other), overview_path(memory_file, eid))
    inputs = load_review(episode_file=None, memory_path=memory_file, episode_id=eid)
    err = capsys.readouterr().err
    assert f"the stored overview {overview_path(memory_file, eid)} is of another recording than " in err
    assert "then ingest it again with --replace); reading the whole episode file instead" in err
    assert inputs.replay is not None and inputs.replay.t_stop == episode.t_stop
    # The overview is built again from the file, so the next serve streams with no warning.
    assert read_overview(overview_path(memory_file, eid)).t_stop == episode.t_stop
    load_review(episode_file=None, memory_path=memory_file, episode_id=eid)
    assert "warning" not in capsys.readouterr().err
