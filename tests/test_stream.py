"""The chunk-wise episode stream: same samples as the full reader, in any window, without reading the file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from synthetic_episodes import synthetic_episode

from review_app.episode import read_episode, write_episode
from review_app.episode.mcap.stream import open_episode_stream
from review_app.episode.overview import episode_overview
from review_app.errors import EpisodeFileError
from review_app.simulate import simulate


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("stream") / "pick.mcap"
    write_episode(simulate("pick_and_place"), path)
    return path


@pytest.fixture(scope="module")
def long_file(tmp_path_factory) -> Path:
    """Ten minutes at 100 Hz with a random-walk heading (continuous yaw, whole turns): many chunks."""
    path = tmp_path_factory.mktemp("stream") / "long.mcap"
    write_episode(synthetic_episode(60_000, seed=3), path)
    return path


def _expected(full, t0, t1):
    keep = (full.t >= t0) & (full.t <= t1)
    return full.t[keep], full.joint_positions[keep], full.base_poses[keep]


def _check_windows(path: Path, windows, *, exact_yaw: bool = True) -> None:
    full = read_episode(path)
    stream = open_episode_stream(path, cache_chunks=3)
    if exact_yaw:
        ov = episode_overview(full)
        stream.set_yaw_turns(ov.yaw_turn_ns, ov.yaw_turns)
    assert stream.meta == full.meta
    assert stream.joint_names == full.joint_names
    assert (stream.t_start, stream.t_stop) == (full.t_start, full.t_stop)
    for t0, t1 in windows:
        t, q, base = _expected(full, t0, t1)
        w = stream.window(t0, t1)
        np.testing.assert_array_equal(w.t, t)
        np.testing.assert_array_equal(w.joint_positions, q)
        if exact_yaw:
            np.testing.assert_array_equal(w.base_poses, base)
        else:
            np.testing.assert_array_equal(w.base_poses[:, :2], base[:, :2])
            wrapped = np.angle(np.exp(1j * (w.base_poses[:, 2] - base[:, 2])))
            assert np.abs(wrapped).max(initial=0.0) < 1e-9
    return None


def test_scenario_windows_equal_the_full_reader(scenario_file):
    full = read_episode(scenario_file)
    a, b = full.t_start, full.t_stop
    windows = [(a - 5, b + 5), (a, a), (b, b), (a + 3.333, a + 7.1), (b - 0.5, b + 100), (b + 1, b + 2)]
    _check_windows(scenario_file, windows)


def test_long_windows_across_chunk_boundaries(long_file):
    full = read_episode(long_file)
    stream = open_episode_stream(long_file)
    assert stream.n_chunks > 20
    rng = np.random.default_rng(1)
    starts = rng.uniform(full.t_start - 1, full.t_stop, 25)
    windows = [(s, s + d) for s, d in zip(starts, rng.uniform(0, 40, 25), strict=True)]
    # Windows that start and end exactly on chunk boundaries, and span several chunks.
    bounds = stream._starts / 1e9
    windows += [(float(bounds[5]), float(bounds[7])), (float(bounds[3]) - 0.005, float(bounds[3]) + 0.005)]
    _check_windows(long_file, windows)
    # Without the overview's turns, the heading is the same, whole turns aside.
    _check_windows(long_file, windows[:6], exact_yaw=False)


def test_frame_at_is_the_last_sample_at_or_before(long_file):
    full = read_episode(long_file)
    stream = open_episode_stream(long_file)
    ov = episode_overview(full)
    stream.set_yaw_turns(ov.yaw_turn_ns, ov.yaw_turns)
    rng = np.random.default_rng(2)
    for t in [
        *rng.uniform(full.t_start, full.t_stop, 30),
        full.t_start - 10,
        full.t_stop + 10,
        float(full.t[777]),
    ]:
        i = min(max(int(np.searchsorted(full.t, t, side="right")) - 1, 0), full.n_samples - 1)
        frame = stream.frame_at(t)
        assert frame.t == full.t[i]
        np.testing.assert_array_equal(frame.joint_positions, full.joint_positions[i])
        np.testing.assert_array_equal(frame.base_pose, full.base_poses[i])


def test_only_the_covering_chunks_are_decoded_and_the_cache_is_bounded(long_file):
    stream = open_episode_stream(long_file, cache_chunks=4)
    opened = stream.chunks_decoded
    assert opened <= 2  # the first and the last chunk, for the episode's span
    mid = (stream.t_start + stream.t_stop) / 2
    stream.window(mid, mid + 1.0)
    assert stream.chunks_decoded - opened <= 2
    stream.frame_at(mid + 0.5)  # cached: no decode
    assert stream.chunks_decoded - opened <= 2
    for k in range(12):
        stream.frame_at(stream.t_start + k * 47.0)
    assert stream.chunks_cached <= 4
    assert stream.chunks_decoded < stream.n_chunks


def test_truncated_file_streams_what_the_full_reader_recovers(long_file, tmp_path):
    data = long_file.read_bytes()
    for fraction in (0.37, 0.81):
        cut = tmp_path / f"cut{fraction}.mcap"
        cut.write_bytes(data[: int(len(data) * fraction)])
        full = read_episode(cut)
        stream = open_episode_stream(cut)
        assert stream.t_stop == full.t_stop
        assert any("truncated" in w for w in stream.warnings)
        a, b = full.t_start, full.t_stop
        _check_windows(cut, [(a, b), (b - 3, b + 3), (a + 11, a + 19)])


def test_bad_files_give_clear_messages(tmp_path):
    empty = tmp_path / "empty.mcap"
    empty.write_bytes(b"")
    with pytest.raises(EpisodeFileError, match="empty.mcap is empty"):
        open_episode_stream(empty)
    text = tmp_path / "notes.mcap"
    text.write_text("hello")
    with pytest.raises(EpisodeFileError, match="not an MCAP file"):
        open_episode_stream(text)
    with pytest.raises(EpisodeFileError, match="cannot open episode file"):
        open_episode_stream(tmp_path / "missing.mcap")


def test_streamed_replay_draws_what_the_in_memory_replay_draws(long_file):
    from review_app.robot.model import load_robot
    from review_app.viewer.replay import Replay

    robot = load_robot()
    full = read_episode(long_file)
    in_memory = Replay(full, robot)
    stream = open_episode_stream(long_file, cache_chunks=2)
    streamed = Replay.streamed(stream, episode_overview(full), robot)
    assert (streamed.t_start, streamed.t_stop) == (in_memory.t_start, in_memory.t_stop)
    np.testing.assert_array_equal(streamed.base_path, in_memory.base_path)
    assert streamed.timeline_marks() == in_memory.timeline_marks()
    for t in np.random.default_rng(4).uniform(full.t_start, full.t_stop, 12):
        a, b = streamed.link_poses(float(t)), in_memory.link_poses(float(t))
        np.testing.assert_array_equal(a.positions, b.positions)
        np.testing.assert_array_equal(a.base_position, b.base_position)
        np.testing.assert_allclose(a.base_wxyz, b.base_wxyz, atol=1e-12)
    t = full.t_start + 30.0
    np.testing.assert_array_equal(streamed.base_span(t, t + 5), in_memory.base_span(t, t + 5))
    assert stream.chunks_cached <= 2


def test_overview_round_trips_and_names_a_bad_file(long_file, tmp_path):
    from review_app.episode.overview import overview_path, read_overview, write_overview

    ov = episode_overview(read_episode(long_file))
    path = overview_path(tmp_path / "mem.sqlite", "day/1")
    assert path.parent.name == "mem.sqlite.overview"
    write_overview(ov, path)
    back = read_overview(path)
    np.testing.assert_array_equal(back.path_base, ov.path_base)
    assert back.objects == ov.objects and back.plan == ov.plan and back.joint_names == ov.joint_names
    bad = tmp_path / "bad.npz"
    bad.write_text("nope")
    with pytest.raises(EpisodeFileError, match="bad.npz is not an episode overview"):
        read_overview(bad)
    with pytest.raises(EpisodeFileError, match="episode overview not found"):
        read_overview(tmp_path / "none.npz")


def test_a_postgresql_memory_keeps_its_overviews_in_the_cache_keyed_by_database(tmp_path, monkeypatch):
    from review_app.episode.overview import overview_path

    monkeypatch.delenv("REVIEW_APP_OVERVIEW_DIR", raising=False)  # conftest points it at a temporary folder
    monkeypatch.setenv("REVIEW_APP_CACHE", str(tmp_path))
    with_password = overview_path("postgresql://ann:secret@db.lab:5433/fleet", "day/1")
    assert with_password.parent.parent == tmp_path / "overviews"
    assert with_password.name == "day%2F1.npz"
    assert "secret" not in str(with_password) and "ann" not in str(with_password)
    # The memory's shown URL (password hidden) and another user of the same database: the same folder.
    assert overview_path("postgresql://ann:***@db.lab:5433/fleet", "day/1") == with_password
    assert overview_path("postgres://bob@db.lab:5433/fleet", "day/1") == with_password
    assert overview_path("postgresql://db.lab:5433/other", "day/1").parent != with_password.parent
    assert overview_path(tmp_path / "m.sqlite", "e") == tmp_path / "m.sqlite.overview" / "e.npz"
    monkeypatch.setenv("REVIEW_APP_OVERVIEW_DIR", str(tmp_path / "ov"))
    assert overview_path("postgresql://db.lab:5433/fleet", "e").parent.parent == tmp_path / "ov"


def test_an_overview_with_object_columns_of_unequal_lengths_is_refused(long_file, tmp_path):
    from review_app.episode.overview import read_overview, write_overview

    ov = episode_overview(read_episode(long_file))
    assert len(ov.object_columns) > 0
    path = tmp_path / "ov.npz"
    write_overview(ov, path)
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["object_held_by"] = arrays["object_held_by"][:-1]
    np.savez(path, **arrays)
    with pytest.raises(
        EpisodeFileError, match=r"ov.npz: the overview's contents are malformed: object state columns"
    ):
        read_overview(path)


def test_ingest_stores_the_overview_beside_the_memory_and_remove_takes_it_away(
    scenario_file, tmp_path, capsys
):
    from review_app.cli import main
    from review_app.episode.overview import overview_path, read_overview

    memory = tmp_path / "mem.sqlite"
    assert main(["ingest", str(scenario_file), "--memory", str(memory), "--quiet"]) == 0
    episode = read_episode(scenario_file)
    eid = episode.meta.episode_id
    stored = overview_path(memory, eid)
    assert stored == tmp_path / "mem.sqlite.overview" / f"{eid}.npz"
    back, expected = read_overview(stored), episode_overview(episode)
    assert (back.episode_id, back.n_samples, back.t_stop) == (eid, episode.n_samples, episode.t_stop)
    np.testing.assert_array_equal(back.path_base, expected.path_base)
    assert back.objects == episode.objects and back.plan == episode.plan
    capsys.readouterr()
    assert main(["episodes", "--memory", str(memory), "--remove", eid]) == 0
    assert capsys.readouterr().out.startswith(f"removed episode {eid} from {memory}:")
    assert not stored.exists()


def test_an_overview_that_cannot_be_written_is_a_warning_not_a_failed_ingest(scenario_file, tmp_path):
    from review_app.episode.overview import overview_path
    from review_app.memory import Memory, ingest_episode

    memory_file = tmp_path / "mem.sqlite"
    episode = read_episode(scenario_file)
    overview_path(memory_file, "x").parent.parent.joinpath("mem.sqlite.overview").write_text(
        "a file, not a folder"
    )
    with Memory.open(memory_file) as memory:
        report = ingest_episode(memory, episode)
        assert [e.episode_id for e in memory.episodes()] == [episode.meta.episode_id]
    assert any(
        w.startswith("cannot write the episode overview ")
        and w.endswith("the viewer will read the whole episode file to show it")
        for w in report.warnings
    ), report.warnings
