"""A fleet's memory: parallel ingest (--jobs), robot ids, concurrent writers on PostgreSQL, memory copy."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from test_memory import T0, _ingest, episode

from review_app.cli.program import main
from review_app.episode import write_episode
from review_app.memory import Memory

ROOT = Path(__file__).resolve().parent.parent


def _episode_files(folder: Path, n: int) -> list[Path]:
    """``n`` pick-and-place episodes as MCAP files, an hour apart."""
    files = []
    for k in range(n):
        path = folder / f"ep{k}.mcap"
        write_episode(episode(f"ep{k}", T0 + 3600 * k), path)
        files.append(path)
    return files


def _rows_of(mem: Memory, episode_id: str) -> dict[str, int]:
    """How many rows each table holds for ``episode_id`` (records, links, causal events, object states)."""
    one = "SELECT count(*) FROM {} WHERE episode_id = ?"
    return {
        "episodes": mem._conn.execute(one.format("episodes"), (episode_id,)).fetchone()[0],
        "records": mem._conn.execute(one.format("records"), (episode_id,)).fetchone()[0],
        "causal_events": mem._conn.execute(one.format("causal_events"), (episode_id,)).fetchone()[0],
        "object_states": mem._conn.execute(one.format("object_states"), (episode_id,)).fetchone()[0],
        "record_objects": mem._conn.execute(
            "SELECT count(*) FROM record_objects WHERE record_id IN "
            "(SELECT id FROM records WHERE episode_id = ?)",
            (episode_id,),
        ).fetchone()[0],
    }


def test_parallel_ingest_stores_every_file_with_its_robot_id(
    memory_url: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = _episode_files(tmp_path, 4)
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file")
    args = ["ingest", *map(str, files), str(bad), "--memory", memory_url, "--map", "armar3"]
    assert main([*args, "--jobs", "3", "--robot-id", "pr2-lab", "--quiet"]) == 2
    out, err = capsys.readouterr()
    assert sorted(line.split(":")[0] for line in out.splitlines()) == sorted(map(str, files))
    assert f"review-app ingest: {bad}:" in err  # the bad file fails alone
    serial = str(tmp_path / "serial.sqlite")
    assert main(["ingest", *map(str, files), "--memory", serial, "--map", "armar3", "--quiet"]) == 0
    capsys.readouterr()
    with Memory.open(memory_url, create=False) as mem, Memory.open(serial, create=False) as one:
        infos = mem.episodes()
        assert [e.episode_id for e in infos] == ["ep0", "ep1", "ep2", "ep3"]
        assert {e.robot_id for e in infos} == {"pr2-lab"}
        assert [e.robot_id for e in one.episodes()] == ["", "", "", ""]
        strip = [(r.type, r.episode_id, r.t_start, r.t_stop) for r in one.query()]
        assert [(r.type, r.episode_id, r.t_start, r.t_stop) for r in mem.query()] == strip
        assert mem.query(objects=["vitaliscereal"], types=["grasp"]) == [
            r for r in mem.query(types=["grasp"]) if r.object == "vitaliscereal"
        ]


def test_jobs_must_be_a_positive_number(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["ingest", "x.mcap", "--memory", str(tmp_path / "m.sqlite"), "--jobs", "0"])
    assert "--jobs takes a whole number of processes, 1 or more, not '0'" in capsys.readouterr().err


_HANGS_MID_WRITE = textwrap.dedent(
    """
    import sys, time
    from review_app.episode import read_episode
    from review_app.memory import Memory, ingest_episode
    from review_app.world import load_kitchen

    def progress(stage, done, total):
        if stage == "write":  # inside the ingest's transaction, rows sent
            print("writing", flush=True)
            time.sleep(600)

    with Memory.open(sys.argv[1]) as memory:
        ingest_episode(memory, read_episode(sys.argv[2]), kitchen=load_kitchen("armar3"), progress=progress)
    """
)


def test_four_ingests_at_once_one_killed_mid_way(pg_server, tmp_path: Path) -> None:
    url = pg_server.new_database("fleet")
    Memory.open(url).close()  # the schema exists: the four race on rows only
    files = _episode_files(tmp_path, 4)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    victim = subprocess.Popen(
        [sys.executable, "-c", _HANGS_MID_WRITE, url, str(files[3])],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    others = [
        subprocess.Popen(
            [sys.executable, "-m", "review_app.cli", "ingest", str(path), "--memory", url, "--map", "armar3"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
        )
        for path in files[:3]
    ]
    try:
        assert victim.stdout is not None
        assert victim.stdout.readline().strip() == "writing", victim.stderr.read() if victim.stderr else ""
        with Memory.open(url) as mem:  # its transaction is open and its rows are sent, unseen
            assert _rows_of(mem, "ep3")["episodes"] == 0
        for proc in others:
            out, err = proc.communicate(timeout=300)
            assert proc.returncode == 0, err
            assert "stored episode" in out
        os.kill(victim.pid, signal.SIGKILL)
        victim.wait(timeout=30)
        assert victim.returncode == -signal.SIGKILL
    finally:
        for proc in (victim, *others):
            if proc.poll() is None:
                proc.kill()
            proc.communicate()  # reaps it and closes its pipes
    with Memory.open(url) as mem:
        assert [e.episode_id for e in mem.episodes()] == ["ep0", "ep1", "ep2"]
        complete = _rows_of(mem, "ep0")
        assert all(n > 0 for n in complete.values())
        assert _rows_of(mem, "ep1") == _rows_of(mem, "ep2") == complete
        deadline = time.monotonic() + 30  # the server notices the dead client and rolls its transaction back
        while _rows_of(mem, "ep3") != dict.fromkeys(complete, 0) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert _rows_of(mem, "ep3") == dict.fromkeys(complete, 0)
    rerun = subprocess.run(
        [sys.executable, "-m", "review_app.cli", "ingest", str(files[3]), "--memory", url, "--map", "armar3"],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )
    assert rerun.returncode == 0, rerun.stderr
    with Memory.open(url) as mem:
        assert [e.episode_id for e in mem.episodes()] == ["ep0", "ep1", "ep2", "ep3"]
        assert _rows_of(mem, "ep3") == complete
        ids = [r.id for r in mem.query()]
        assert len(ids) == len(set(ids))


@pytest.mark.parametrize("direction", ["sqlite-to-postgresql", "postgresql-to-sqlite"])
def test_memory_copy_moves_a_memory_between_backends(
    direction: str,
    pg_server,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    url, path = pg_server.new_database("copy"), str(tmp_path / "m.sqlite")
    source, target = (path, url) if direction == "sqlite-to-postgresql" else (url, path)
    with Memory.open(source) as mem:
        for k in range(2):
            _ingest(mem, episode(f"ep{k}", T0 + 3600 * k), robot_id="pr2-lab")
        before = mem.query()
        objects = mem.query(objects=["vitaliscereal"])
        causal = mem.causal_events()
        states = mem.object_states()
    assert main(["memory", "copy", source, target, "--quiet"]) == 0
    out = capsys.readouterr().out
    assert f"copied {source} to {target}: 2 episodes, {len(before)} records" in out
    with Memory.open(target, create=False) as copy:
        assert copy.query() == before  # ids kept
        assert copy.query(objects=["vitaliscereal"]) == objects
        assert copy.causal_events() == causal and copy.object_states() == states
        assert [e.robot_id for e in copy.episodes()] == ["pr2-lab", "pr2-lab"]
        _ingest(copy, episode("ep9", T0 + 86400))  # new ids follow the copied ones
        assert min(r.id for r in copy.query(episode_id="ep9")) > max(r.id for r in before)
    assert main(["memory", "copy", source, target, "--quiet"]) == 2
    assert "already holds 3 episode(s); copy into a new, empty memory" in capsys.readouterr().err


def test_fleet_benchmark_smoke(pg_server, monkeypatch: pytest.MonkeyPatch) -> None:
    from benchmarks import BENCH_MODULES, fleet_memory

    assert "fleet_memory" in BENCH_MODULES
    monkeypatch.setenv("REVIEW_APP_PG_URL", pg_server.new_database("bench"))
    monkeypatch.setenv("REVIEW_APP_FLEET_RECORDS", "20000")
    figures = fleet_memory.run(quick=True)
    for backend in ("sqlite", "postgresql"):
        assert figures[f"{backend}_window_ms_median"] > 0 and figures[f"{backend}_build_s"] >= 0
    assert all(figures[f"ingest_postgresql_{p}proc_records_s"] > 0 for p in (1, 2, 4))
    assert figures["ingest_sqlite_1proc_records_s"] > 0
