"""Episode files named by URL (fsspec): the in-memory and local stores, read by range requests.

No S3-compatible server is installable offline here, so object storage is stood in for by
fsspec's ``memory://`` filesystem (the same file-object interface s3fs gives).
"""

from __future__ import annotations

from pathlib import Path

import fsspec
import numpy as np
import pytest
from synthetic_episodes import synthetic_episode

from review_app.cli import main
from review_app.episode import read_episode, write_episode
from review_app.episode.mcap import stream as stream_module
from review_app.episode.mcap.stream import open_episode_stream
from review_app.errors import EpisodeFileError
from review_app.memory import Memory
from review_app.simulate import simulate


@pytest.fixture(scope="module")
def local_pp(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("storage") / "pp.mcap"
    write_episode(simulate("pick_and_place"), path)
    return path


@pytest.fixture(scope="module")
def local_long(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("storage") / "long.mcap"
    write_episode(synthetic_episode(60_000, seed=3), path)
    return path


@pytest.fixture
def in_memory_store():
    fs = fsspec.filesystem("memory")
    yield fs
    fs.rm("/eps", recursive=True) if fs.exists("/eps") else None


def _put(fs, local: Path, url: str) -> None:
    with fs.open(url.split("://", 1)[1], "wb") as f:
        f.write(local.read_bytes())


def _assert_same(a, b) -> None:
    assert a.meta == b.meta
    assert a.joint_names == b.joint_names
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.joint_positions, b.joint_positions)
    np.testing.assert_array_equal(a.base_poses, b.base_poses)
    assert a.plan == b.plan


def test_a_scenario_in_memory_storage_is_ingested_and_read_back_as_the_local_file(
    local_pp, in_memory_store, tmp_path, capsys
):
    _put(in_memory_store, local_pp, "memory://eps/pp.mcap")
    _assert_same(read_episode("memory://eps/pp.mcap"), read_episode(local_pp))

    remote_db, local_db = tmp_path / "remote.sqlite", tmp_path / "local.sqlite"
    assert main(["ingest", "memory://eps/pp.mcap", "--memory", str(remote_db), "--quiet"]) == 0
    assert "memory://eps/pp.mcap: stored episode" in capsys.readouterr().out
    assert main(["ingest", str(local_pp), "--memory", str(local_db), "--quiet"]) == 0
    with Memory.open(remote_db) as remote, Memory.open(local_db) as local:
        (r,), (lo,) = remote.episodes(), local.episodes()
        assert r.source_path == "memory://eps/pp.mcap"
        assert (r.episode_id, r.n_samples, r.t_start, r.t_stop) == (
            lo.episode_id,
            lo.n_samples,
            lo.t_start,
            lo.t_stop,
        )
        assert remote.query() == local.query()
        assert len(remote.query()) == 28


def test_a_file_url_reads_as_its_path(local_pp):
    _assert_same(read_episode(local_pp.as_uri()), read_episode(local_pp))
    with open_episode_stream(local_pp.as_uri()) as s, open_episode_stream(local_pp) as p:
        assert (s.t_start, s.t_stop, s.joint_names) == (p.t_start, p.t_stop, p.joint_names)


class _Counting:
    """A file object that counts the bytes read through it."""

    def __init__(self, f) -> None:
        self.f, self.bytes_read = f, 0

    def seek(self, offset: int, whence: int = 0) -> int:
        return self.f.seek(offset, whence)

    def read(self, n: int = -1) -> bytes:
        data = self.f.read(n)
        self.bytes_read += len(data)
        return data

    def close(self) -> None:
        self.f.close()


def test_the_stream_reads_only_the_chunks_a_window_needs(local_long, in_memory_store, monkeypatch):
    _put(in_memory_store, local_long, "memory://eps/long.mcap")
    counted: list[_Counting] = []
    real = stream_module.open_binary

    def counting_open(location):
        f, name, size = real(location)
        counted.append(_Counting(f))
        return counted[-1], name, size

    monkeypatch.setattr(stream_module, "open_binary", counting_open)
    size = local_long.stat().st_size
    full = read_episode(local_long)
    with open_episode_stream("memory://eps/long.mcap", cache_chunks=2) as s:
        assert s.n_chunks > 10
        t0 = s.t_start + 300.0
        w = s.window(t0, t0 + 5.0)
    keep = (full.t >= t0) & (full.t <= t0 + 5.0)
    np.testing.assert_array_equal(w.t, full.t[keep])
    np.testing.assert_array_equal(w.joint_positions, full.joint_positions[keep])
    (f,) = counted
    assert 0 < f.bytes_read < size / 4, (f.bytes_read, size)
    print(f"read {f.bytes_read} of {size} bytes")


def test_a_missing_url_names_it(in_memory_store, tmp_path, capsys):
    with pytest.raises(
        EpisodeFileError, match=r"cannot open episode file memory://eps/none\.mcap: no such file"
    ):
        read_episode("memory://eps/none.mcap")
    with pytest.raises(
        EpisodeFileError, match=r"cannot open episode file memory://eps/none\.mcap: no such file"
    ):
        open_episode_stream("memory://eps/none.mcap")
    assert main(["ingest", "memory://eps/none.mcap", "--memory", str(tmp_path / "m.sqlite"), "--quiet"]) != 0
    assert "episode file not found: memory://eps/none.mcap" in capsys.readouterr().err


def test_a_log_file_by_url_is_refused_with_a_message(tmp_path, capsys):
    assert main(["ingest", "memory://eps/day.log", "--memory", str(tmp_path / "m.sqlite"), "--quiet"]) != 0
    assert (
        "a .log record file is read from a folder, not a URL: memory://eps/day.log" in capsys.readouterr().err
    )


def test_serve_loads_an_episode_by_url_and_streams_it(local_pp, in_memory_store, tmp_path):
    from review_app.episode.mcap.storage import EpisodeURL
    from review_app.viewer import load_review

    _put(in_memory_store, local_pp, "memory://eps/pp.mcap")
    inputs = load_review(episode_file=EpisodeURL("memory://eps/pp.mcap"), memory_path=None, episode_id=None)
    assert inputs.episode is None and inputs.replay is not None  # streamed through the URL
    assert [e.source_path for e in inputs.memory.episodes()] == ["memory://eps/pp.mcap"]
    again = load_review(episode_file=None, memory_path=str(inputs.memory.path), episode_id=inputs.episode_id)
    assert again.replay is not None and again.episode_id == inputs.episode_id
