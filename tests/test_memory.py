"""The episodic memory store: ingestion as one transaction, queries, schema versions."""

from __future__ import annotations

import dataclasses
import datetime as dt
import json
import sqlite3
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from synthetic_episodes import EpisodeBuilder

import review_app.memory.schema as schema_module
from review_app.cli.program import main
from review_app.episode.model import CausalEvent, Episode, EpisodeMeta
from review_app.errors import MemoryDamagedError, MemoryStoreError, QueryError, UnknownNameError
from review_app.memory.ingest import ingest_episode, ingest_records
from review_app.memory.links import object_links
from review_app.memory.records import (
    ActionRecord,
    EndEffectorRecord,
    GraspRecord,
    PlatformRecord,
    record_from_dict,
    record_to_dict,
)
from review_app.memory.schema import SCHEMA_VERSION
from review_app.memory.segment import segment_episode
from review_app.memory.store import Memory
from review_app.robot.model import Robot, load_robot
from review_app.world.kitchen import Kitchen, load_kitchen

T0 = 1490757888.0  # 2017-03-28 23:24:48 in New York, 2017-03-29 03:24:48 UTC


@cache
def robot() -> Robot:
    return load_robot()


@cache
def kitchen() -> Kitchen:
    return load_kitchen("armar3")


@cache
def episode(
    episode_id: str = "ep1", t0: float = T0, hand: str = "right", obj: str = "vitaliscereal"
) -> Episode:
    """Drive, reach, grasp, lift, drive, place, retreat: a pick-and-place."""
    b = EpisodeBuilder(robot(), t0=t0, episode_id=episode_id)
    side = hand[0]
    b.wait(0.5)
    t = b.t
    b.drive(3.0, 6.3, 0.5, 3.0)
    b.drive(3.4, 6.5, 0.0, 2.0)
    b.step("move", ("robot", "controltable", "sideboard"), t)
    t = b.t
    b.move_arm(
        hand,
        {f"{side}_shoulder_pan_joint": -0.4 if side == "r" else 0.4, f"{side}_elbow_flex_joint": -0.5},
        2.0,
    )
    b.put_object(obj, b.tcp_now(hand))
    b.grasp(hand, obj)
    b.move_arm(hand, {f"{side}_shoulder_lift_joint": -0.2, f"{side}_elbow_flex_joint": -1.2}, 2.0)
    b.step("grasp", ("robot", hand, "sideboard", obj), t)
    t = b.t
    b.drive(2.9, 6.1, -1.5, 3.0)
    b.step("move", ("robot", "sideboard", "controltable"), t)
    t = b.t
    b.move_arm(hand, {f"{side}_shoulder_lift_joint": 0.3, f"{side}_elbow_flex_joint": -0.6}, 2.0)
    b.release(hand)
    b.move_arm(hand, {f"{side}_shoulder_lift_joint": 0.3, f"{side}_elbow_flex_joint": -1.4}, 2.0)
    b.step("put-down", ("robot", hand, "controltable", obj), t)
    b.wait(0.5)
    b.causal.append(CausalEvent(b.t - 0.2, "task finished", ("put-down",)))
    return b.build()


def _ingest(mem: Memory, ep: Episode, **kw):
    return ingest_episode(mem, ep, robot=robot(), kitchen=kitchen(), **kw)


#: The memory's tables, in both backends.
TABLES = ("causal_events", "episodes", "object_states", "record_objects", "records")


def _rows(mem: Memory) -> list:
    """Every row of every table, through the memory's own connection (SQLite or PostgreSQL)."""
    return [(t, sorted(mem._conn.execute(f"SELECT * FROM {t}").fetchall())) for t in TABLES]


def _snapshot(path: Path) -> list:
    with sqlite3.connect(path) as conn:
        tables = [
            r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")
        ]
        return [(t, sorted(conn.execute(f"SELECT * FROM {t}").fetchall())) for t in tables]


# ------------------------------------------------------------------ ingestion
def test_ingest_stores_every_record_with_ids_in_time_order(memory_url: str) -> None:
    ep = episode()
    expected = segment_episode(ep, robot(), kitchen())
    with Memory.open(memory_url) as mem:
        report = _ingest(mem, ep, source_path="x.mcap")
        stored = mem.query()
        assert report.n_records == len(expected) == len(stored)
        assert [dataclasses.replace(r, id=0) for r in stored] == expected
        assert len({r.id for r in stored}) == len(stored) and all(r.id > 0 for r in stored)
        assert mem.record(stored[3].id) == stored[3]
        info = mem.episodes()[0]
        assert (info.episode_id, info.robot, info.map, info.timezone, info.source_path) == (
            "ep1",
            "pr2",
            "armar3",
            "America/New_York",
            "x.mcap",
        )
        assert info.record_counts == report.record_counts and info.n_samples == ep.n_samples
        assert mem.episode_meta("ep1") == ep.meta
        assert [c.event for c in mem.causal_events()] == ["task finished"]
        assert mem.causal_events()[0].causes == ("put-down",) and mem.causal_events()[0].id > 0


def test_same_episode_twice_is_refused_unless_replace(memory_url: str) -> None:
    with Memory.open(memory_url) as mem:
        _ingest(mem, episode())
        before = _rows(mem)
        with pytest.raises(MemoryStoreError, match=r"episode 'ep1' is already in the memory .*--replace"):
            _ingest(mem, episode())
        assert _rows(mem) == before
        old_ids = {r.id for r in mem.query()}
        report = _ingest(mem, episode(), replace=True)
        assert report.replaced
        new = mem.query()
        assert len(new) == len(old_ids) and not old_ids & {r.id for r in new}  # ids are never reused
        assert len(mem.episodes()) == 1


@pytest.mark.parametrize("interrupt", [KeyboardInterrupt, RuntimeError])
def test_a_crash_mid_ingest_leaves_the_memory_as_it_was(
    memory_url: str, interrupt: type[BaseException]
) -> None:
    with Memory.open(memory_url) as mem:
        _ingest(mem, episode())
        before = _rows(mem)
        calls = []

        def crash(stage: str, done: int, total: int) -> None:
            calls.append(stage)
            if stage == "write":  # records are being inserted now
                raise interrupt("boom")

        with pytest.raises(interrupt):
            _ingest(mem, episode("ep2", T0 + 3600), progress=crash)
        assert "write" in calls
        assert _rows(mem) == before
        with pytest.raises(interrupt):  # a replace that crashes keeps the old episode
            _ingest(mem, episode(), replace=True, progress=crash)
        assert _rows(mem) == before
        _ingest(mem, episode("ep2", T0 + 3600))  # and the memory still works
        assert [e.episode_id for e in mem.episodes()] == ["ep1", "ep2"]


def test_a_bad_episode_file_leaves_the_memory_as_it_was(tmp_path: Path) -> None:
    path = tmp_path / "m.sqlite"
    with Memory.open(path) as mem:
        _ingest(mem, episode())
    before = _snapshot(path)
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file at all")
    assert main(["ingest", str(bad), "--memory", str(path), "--quiet"]) == 2
    assert _snapshot(path) == before


# -------------------------------------------------------------------- queries
@cache
def three_episodes(folder: str) -> Path:
    path = Path(folder) / "m.sqlite"
    with Memory.open(path) as mem:
        _ingest(mem, episode("ep1", T0))  # 23:24 on Mar 28 in New York
        _ingest(mem, episode("ep2", T0 + 3 * 3600, hand="left", obj="greencup"))  # 02:24 on Mar 29
        _ingest(mem, episode("ep3", T0 + 86400 + 60, obj="greencup"))  # Mar 29, 23:25
    return path


_PG_THREE_EPISODES: dict[int, str] = {}


@pytest.fixture(params=["sqlite", "postgresql"])
def mem(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    """The three episodes' memory, in each backend (made once per session)."""
    if request.param == "sqlite":
        where: str | Path = three_episodes(str(tmp_path_factory.getbasetemp()))
    else:
        server = request.getfixturevalue("pg_server")
        if server.port not in _PG_THREE_EPISODES:
            url = server.new_database("three")
            with Memory.open(url) as m:
                _ingest(m, episode("ep1", T0))
                _ingest(m, episode("ep2", T0 + 3 * 3600, hand="left", obj="greencup"))
                _ingest(m, episode("ep3", T0 + 86400 + 60, obj="greencup"))
            _PG_THREE_EPISODES[server.port] = url
        where = _PG_THREE_EPISODES[server.port]
    with Memory.open(where, create=False) as m:
        yield m


def test_query_by_day_uses_the_episode_timezone(mem: Memory) -> None:
    on_28 = mem.query(day=dt.date(2017, 3, 28))
    on_29 = mem.query(day=dt.date(2017, 3, 29))
    assert {r.episode_id for r in on_28} == {"ep1"}
    assert {r.episode_id for r in on_29} == {"ep2", "ep3"}
    assert mem.query(day=dt.date(2017, 3, 27)) == []


def test_query_by_episode_type_and_window(mem: Memory) -> None:
    ep2 = mem.query(episode_id="ep2")
    assert ep2 and {r.episode_id for r in ep2} == {"ep2"}
    grasps = mem.query(types=["grasp", "release"])
    assert [(g.type, g.object, g.hand) for g in grasps if g.episode_id == "ep2"] == [
        ("grasp", "greencup", "left"),
        ("release", "greencup", "left"),
    ]
    assert all(isinstance(r, PlatformRecord) for r in mem.query(types=["platform"]))
    first = ep2[5]
    window = mem.query(t_from=first.t_start, t_to=first.t_start)
    assert first in window
    assert all(r.t_start <= first.t_start <= r.t_stop for r in window)


def test_object_query_gives_the_grasp_the_carry_and_the_moves_around_it(mem: Memory) -> None:
    recs = mem.query(objects=["vitaliscereal"])
    assert {r.episode_id for r in recs} == {"ep1"}
    grasp = next(r for r in recs if r.type == "grasp")
    release = next(r for r in recs if r.type == "release")
    actions = [r for r in recs if isinstance(r, ActionRecord)]
    assert {a.name for a in actions} == {"grasp", "put-down"}  # the moves are not about the cereal
    hand = [r for r in recs if isinstance(r, EndEffectorRecord)]
    assert all(h.hand == "right" for h in hand)
    assert any(h.t_stop <= grasp.t_happen for h in hand)  # approach
    assert any(h.t_start >= release.t_happen for h in hand)  # retreat
    assert any(grasp.t_happen <= h.t_start and h.t_stop <= release.t_happen for h in hand)  # carry
    platform = [r for r in recs if isinstance(r, PlatformRecord)]
    assert any(p.t_stop <= grasp.t_happen for p in platform)  # the drive there
    assert any(grasp.t_happen <= p.t_start < release.t_happen for p in platform)  # the carry
    everything = mem.query(episode_id="ep1")
    assert len(recs) < len(everything)
    assert mem.query(objects=["vitaliscereal"], types=["grasp"]) == [grasp]
    both = mem.query(objects=["vitaliscereal", "greencup"])
    assert {r.episode_id for r in both} == {"ep1", "ep2", "ep3"}


def test_unknown_object_type_or_episode_lists_the_known_ones(mem: Memory) -> None:
    with pytest.raises(
        UnknownNameError, match=r"unknown object 'bluecup'; known objects: greencup, vitaliscereal"
    ):
        mem.query(objects=["bluecup"])
    with pytest.raises(UnknownNameError, match=r"unknown record type 'grab'; .*endEffector.*platform"):
        mem.query(types=["grab"])
    with pytest.raises(UnknownNameError, match=r"unknown episode 'ep9'; known episodes: ep1, ep2, ep3"):
        mem.query(episode_id="ep9")
    with pytest.raises(QueryError, match="empty time window"):
        mem.query(t_from=T0 + 10, t_to=T0)


def test_object_states_and_names(mem: Memory) -> None:
    assert mem.object_names() == ["greencup", "vitaliscereal"]
    states = mem.object_states(name="greencup")
    assert states and all(s.name == "greencup" for s in states)
    assert [s.t for s in states] == sorted(s.t for s in states)
    held = [s for s in states if s.held_by]
    assert {s.held_by for s in held} == {"left", "right"}
    # the instance in force at t_from is included
    later = mem.object_states(name="vitaliscereal", t_from=T0 + 1000, episode_id="ep1")
    assert len(later) == 1 and later[0].facility == "controltable"
    steps = mem.plan_steps(episode_id="ep1")
    assert [s.name for s in steps] == ["move", "grasp", "move", "put-down"]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.floats(-30.0, 90.0), st.floats(0.0, 40.0))
def test_a_window_returns_exactly_the_records_that_intersect_it(
    mem: Memory, start: float, length: float
) -> None:
    t_from, t_to = T0 + start, T0 + start + length
    everything = mem.query()
    expected = [r for r in everything if r.t_start <= t_to and r.t_stop >= t_from]
    assert mem.query(t_from=t_from, t_to=t_to) == expected
    assert mem.query(t_from=t_from) == [r for r in everything if r.t_stop >= t_from]
    assert mem.query(t_to=t_to) == [r for r in everything if r.t_start <= t_to]
    keys = [(r.t_start, r.t_stop) for r in expected]
    assert keys == sorted(keys)


# --------------------------------------------------------------- file handling
def test_a_file_that_is_not_sqlite_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "notes.sqlite"
    path.write_text("shopping list: milk, cereal\n" * 50)
    with pytest.raises(
        MemoryDamagedError, match=r"notes\.sqlite is damaged: it is not an SQLite database"
    ) as refused:
        Memory.open(path)
    assert "restore it from a backup" in str(refused.value)
    assert ".recover" not in str(refused.value)  # SQLite cannot recover what has no SQLite header
    assert path.read_text().startswith("shopping list")


def test_another_programs_sqlite_file_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "other.sqlite"
    with sqlite3.connect(path) as conn:
        conn.execute("CREATE TABLE songs (title TEXT)")
    with pytest.raises(MemoryStoreError, match="SQLite database of another program"):
        Memory.open(path)


def test_missing_memory_without_create(tmp_path: Path) -> None:
    with pytest.raises(MemoryStoreError, match=r"no memory at .*nothing\.sqlite"):
        Memory.open(tmp_path / "nothing.sqlite", create=False)
    assert not (tmp_path / "nothing.sqlite").exists()


def test_a_memory_from_a_newer_version_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "m.sqlite"
    Memory.open(path).close()
    with sqlite3.connect(path) as conn:
        conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
    with pytest.raises(
        MemoryStoreError, match=rf"newer review-app \(memory schema {SCHEMA_VERSION + 1}\).*upgrade"
    ):
        Memory.open(path)


def test_an_older_schema_is_migrated_with_its_data(tmp_path: Path) -> None:
    path = tmp_path / "old.sqlite"
    with Memory.open(path) as mem:
        _ingest(mem, episode())
        current = mem.query(objects=["vitaliscereal"])
    # make it a version 1 memory: no record-object links table
    with sqlite3.connect(path) as conn:
        conn.execute("DROP TABLE record_objects")
        conn.execute("PRAGMA user_version = 1")
    with Memory.open(path) as mem:
        assert mem.schema_version == SCHEMA_VERSION
        assert mem.query(objects=["vitaliscereal"]) == current


def test_a_failing_migration_leaves_the_old_schema(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "old.sqlite"
    Memory.open(path, target_version=1).close()

    def broken(conn: sqlite3.Connection) -> None:
        conn.execute("CREATE TABLE half_done (x)")
        raise sqlite3.OperationalError("disk full")

    monkeypatch.setitem(schema_module._MIGRATIONS, 2, broken)
    with pytest.raises(
        MemoryStoreError, match=rf"migrating memory schema 1 -> {SCHEMA_VERSION} failed: disk full"
    ):
        Memory.open(path)
    with sqlite3.connect(path) as conn:
        assert conn.execute("PRAGMA user_version").fetchone()[0] == 1
        assert conn.execute("SELECT count(*) FROM sqlite_master WHERE name = 'half_done'").fetchone()[0] == 0


# ------------------------------------------------------------------- helpers
def test_records_round_trip_through_dicts_and_json() -> None:
    for r in segment_episode(episode(), robot(), kitchen()):
        assert record_from_dict(json.loads(json.dumps(record_to_dict(r)))) == r


def test_links_of_an_object_held_until_the_end() -> None:
    recs = [
        PlatformRecord((0, 0, 0), (1, 0, 0), 0.0, 1.0),
        EndEffectorRecord("", "left", (0, 0, 0), (0, 0, 0), (1, 0, 0), (1, 0, 0), 1.0, 2.0),
        GraspRecord("grasp", "cup", 2.0, "left"),
        EndEffectorRecord("", "left", (0, 0, 0), (0, 0, 0), (1, 0, 0), (1, 0, 0), 2.5, 3.0),
        EndEffectorRecord("", "right", (0, 0, 0), (0, 0, 0), (1, 0, 0), (1, 0, 0), 2.5, 3.0),
    ]
    roles = {k: role for k, obj, role in object_links(recs, t_end=5.0)}
    assert roles == {0: "approach", 1: "approach", 2: "direct", 3: "carry"}


def test_ingest_records_from_a_log_without_samples(tmp_path: Path) -> None:
    meta = EpisodeMeta("paper", "pr2", "armar3", "", "", T0, "America/New_York", "log")
    with Memory.open(tmp_path / "m.sqlite") as mem:
        ingest_records(mem, meta, [GraspRecord("grasp", "vitaliscereal", T0 + 0.011)])
        (g,) = mem.query(day=dt.date(2017, 3, 28))
        assert (g.type, g.object, g.episode_id) == ("grasp", "vitaliscereal", "paper")


# ------------------------------------------------------------------------ CLI
def test_cli_records_and_episodes(mem: Memory, capsys: pytest.CaptureFixture[str]) -> None:
    path = str(mem.path)
    assert main(["episodes", "--memory", path]) == 0
    out = capsys.readouterr().out
    assert "ep1" in out and "ep3" in out and "America/New_York" in out
    assert main(["records", "--memory", path, "--day", "2017-03-28", "--type", "grasp"]) == 0
    line = capsys.readouterr().out.strip()
    assert line.startswith("grasp vitaliscereal right 14907578") and " 03/28/17 23:2" in line
    assert main(["records", "--memory", path, "--object", "greencup", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows and all(r["id"] > 0 for r in rows) and {r["episode_id"] for r in rows} == {"ep2", "ep3"}
    assert (
        main(
            [
                "records",
                "--memory",
                path,
                "--from",
                "2017-03-28T23:24:50",
                "--to",
                "2017-03-28T23:24:52",
                "--format",
                "table",
            ]
        )
        == 0
    )
    table = capsys.readouterr().out.splitlines()
    assert table[0].split()[:3] == ["id", "type", "start"] and len(table) > 1
    assert all("2017-03-28 23:24:" in row for row in table[1:])


def test_cli_errors_name_the_valid_choices(mem: Memory, capsys: pytest.CaptureFixture[str]) -> None:
    path = str(mem.path)
    assert main(["records", "--memory", path, "--object", "spoon"]) == 2
    assert "unknown object 'spoon'; known objects: greencup, vitaliscereal" in capsys.readouterr().err
    assert main(["records", "--memory", path, "--type", "walk"]) == 2
    assert "known record types: action, endEffector, grasp, platform, release" in capsys.readouterr().err
    assert main(["records", "--memory", path, "--from", "yesterday-ish"]) == 2
    assert "neither epoch seconds nor an ISO date-time" in capsys.readouterr().err
    assert main(["records", "--memory", path, "--day", "2017-03-01"]) == 0
    assert "no records match" in capsys.readouterr().err


def test_cli_ingest_reads_episode_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from review_app.episode import write_episode

    f = tmp_path / "ep1.mcap"
    write_episode(episode(), f)
    mem = tmp_path / "m.sqlite"
    assert main(["ingest", str(f), "--memory", str(mem), "--quiet"]) == 0
    assert "stored episode ep1" in capsys.readouterr().out
    assert main(["ingest", str(f), "--memory", str(mem), "--quiet"]) == 2
    assert "already in the memory" in capsys.readouterr().err
    assert main(["ingest", str(f), "--memory", str(mem), "--quiet", "--replace"]) == 0
    assert "replaced episode ep1" in capsys.readouterr().out


def test_memory_benchmark_smoke() -> None:
    from benchmarks import memory_query

    figures = memory_query.run(quick=True)
    assert figures["memory_records"] >= 5000
    assert figures["query_10min_window_records_median"] > 0
    assert np.isfinite(figures["query_10min_window_ms_median"])


def test_days_of_episodes_in_different_timezones(memory_url: str) -> None:
    with Memory.open(memory_url) as mem:
        for eid, tz in (("ny", "America/New_York"), ("tokyo", "Asia/Tokyo")):
            meta = EpisodeMeta(eid, "pr2", "armar3", "", "", T0, tz, "log")
            ingest_records(mem, meta, [GraspRecord("grasp", "cup", T0, "left")])
        # the same instant is the evening of March 28 in New York, midday of March 29 in Tokyo
        assert [r.episode_id for r in mem.query(day=dt.date(2017, 3, 28))] == ["ny"]
        assert [r.episode_id for r in mem.query(day=dt.date(2017, 3, 29))] == ["tokyo"]
        assert mem.timezones() == ["America/New_York", "Asia/Tokyo"]


def test_a_failed_grasp_links_the_hand_moves_of_its_plan_step() -> None:
    reach = EndEffectorRecord("sink", "right", (0, 0, 0), (0, 0, 0), (1, 0, 0), (1, 0, 0), 1.0, 2.0)
    other = EndEffectorRecord("sink", "left", (0, 0, 0), (0, 0, 0), (1, 0, 0), (1, 0, 0), 1.0, 2.0)
    step = ActionRecord(
        "grasp",
        ("pr2", "right", "sink", "redcup"),
        ("agent", "hand", "location", "object"),
        0.5,
        3.0,
        "failure",
    )
    links = object_links([step, reach, other])
    assert links == [(0, "redcup", "direct"), (1, "redcup", "during")]


def test_remove_forgets_an_episode_and_its_objects(memory_url: str) -> None:
    with Memory.open(memory_url) as mem:
        _ingest(mem, episode())
        _ingest(mem, episode("ep2", T0 + 3600, hand="left", obj="greencup"))
        mem.remove("ep1")
        assert [e.episode_id for e in mem.episodes()] == ["ep2"]
        assert {r.episode_id for r in mem.query()} == {"ep2"}
        assert mem.object_names() == ["greencup"]
        assert mem.causal_events() and all(c.episode_id == "ep2" for c in mem.causal_events())
        with pytest.raises(UnknownNameError, match="unknown episode 'ep1'; known episodes: ep2"):
            mem.remove("ep1")


def test_cli_round_trip_through_a_paper_format_log(
    mem: Memory, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["records", "--memory", str(mem.path), "--episode", "ep1"]) == 0
    log = tmp_path / "ep1-copy.log"
    log.write_text(capsys.readouterr().out)
    other = tmp_path / "other.sqlite"
    assert (
        main(["ingest", str(log), "--memory", str(other), "--timezone", "America/New_York", "--quiet"]) == 0
    )
    assert "stored record log as episode ep1-copy" in capsys.readouterr().out
    with Memory.open(other) as copy:
        back = copy.query()
        original = mem.query(episode_id="ep1")
        assert [r.type for r in back] == [r.type for r in original]
        assert all(abs(a.t_start - b.t_start) < 6e-4 for a, b in zip(back, original, strict=True))
        assert copy.query(objects=["vitaliscereal"], types=["grasp"])[0].hand == "right"
        assert copy.episodes()[0].timezone == "America/New_York"
    assert main(["ingest", str(log), "--memory", str(other), "--quiet"]) == 2
    assert (
        "disagrees with itself in timezone UTC" in capsys.readouterr().err
    )  # the human times are New York's
    assert (
        main(["ingest", str(log), "--memory", str(other), "--timezone", "America/New_York", "--quiet"]) == 2
    )
    assert "already in the memory" in capsys.readouterr().err


def test_remove_takes_the_rows_of_every_table_keyed_by_the_episode(tmp_path: Path) -> None:
    path = tmp_path / "m.sqlite"
    with Memory.open(path) as mem:
        _ingest(mem, episode())
        _ingest(mem, episode("ep2", T0 + 3600, hand="left", obj="greencup"))
        n_ep1 = len(mem.query(episode_id="ep1"))
    with sqlite3.connect(path) as conn:  # tables a later version might add, keyed by episode or by record
        conn.execute("CREATE TABLE notes (episode_id TEXT NOT NULL, text TEXT)")
        conn.execute("CREATE TABLE record_notes (record_id INTEGER REFERENCES records(id), text TEXT)")
        conn.executemany("INSERT INTO notes VALUES (?, 'seen')", [("ep1",), ("ep2",)])
        conn.execute("INSERT INTO record_notes SELECT id, 'checked' FROM records")
    with Memory.open(path) as mem:
        removed = mem.remove("ep1")
        assert removed["records"] == n_ep1 and removed["record_notes"] == n_ep1 and removed["notes"] == 1
        assert removed["object_states"] > 0 and removed["causal_events"] == 1
        assert [e.episode_id for e in mem.episodes()] == ["ep2"]
    with sqlite3.connect(path) as conn:
        assert conn.execute("SELECT episode_id FROM notes").fetchall() == [("ep2",)]
        left = "SELECT count(*) FROM record_notes WHERE record_id NOT IN (SELECT id FROM records)"
        assert conn.execute(left).fetchone() == (0,)


def test_a_page_damaged_after_opening_is_named_by_the_query_that_reads_it(tmp_path: Path) -> None:
    path = tmp_path / "m.sqlite"
    with Memory.open(path) as mem:
        _ingest(mem, episode())
    with sqlite3.connect(path) as conn:
        root = conn.execute("SELECT rootpage FROM sqlite_master WHERE name = 'records'").fetchone()[0]
    with Memory.open(path, create=False) as mem:
        with path.open("r+b") as f:  # another process, or the disk, spoils the records' first page
            f.seek((root - 1) * 4096)
            f.write(b"\xa5" * 4096)
        with pytest.raises(MemoryDamagedError, match=r"m\.sqlite is damaged: SQLite reports") as refused:
            mem.query()
        assert "restore it from a backup" in str(refused.value)
        assert isinstance(
            refused.value, MemoryStoreError
        )  # callers that catch the memory's errors get it too
