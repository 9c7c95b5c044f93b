"""Reviewers' bookmarks in the episodic memory: a named span of an episode, in both backends."""

from __future__ import annotations

import json
import sqlite3
import time
from pathlib import Path

import pytest

from review_app.episode.model import EpisodeMeta
from review_app.errors import QueryError, UnknownNameError
from review_app.memory import Memory, UnknownBookmarkError, copy_memory, ingest_records
from review_app.memory.records import ActionRecord
from review_app.memory.schema import SCHEMA_VERSION

T0 = 1490757888.0  # 2017-03-28 23:24:48 in New York


def _store(memory: Memory, episode_id: str = "ep1", t0: float = T0, length_s: float = 30.0, **kw) -> None:
    """An episode of ``length_s`` seconds with one plan step."""
    meta = EpisodeMeta(episode_id, "pr2", "armar3", "kitchen", "pick", t0, "America/New_York", "synthetic")
    step = ActionRecord(
        "pick", ("vitaliscereal", "right"), ("object", "hand"), t0 + 1, t0 + 5, "success", episode_id
    )
    ingest_records(memory, meta, [step], t_start=t0, t_stop=t0 + length_s, **kw)


def test_add_list_update_remove(memory_url: str) -> None:
    with Memory.open(memory_url) as mem:
        _store(mem)
        _store(mem, "ep2", T0 + 3600)
        before = time.time()
        grasp = mem.add_bookmark(
            "ep1", t_from=T0 + 4, t_to=T0 + 6.5, name="  the grasp  ", note="slips?\nsee the hand", by="ada"
        )
        drive = mem.add_bookmark("ep1", t_from=T0 + 1, t_to=T0 + 2, name="drive")
        other = mem.add_bookmark("ep2", t_from=T0 + 3600, t_to=T0 + 3630, name="all of ep2", by="bo")
        assert (grasp.name, grasp.note, grasp.by, grasp.episode_id) == (
            "the grasp",
            "slips?\nsee the hand",
            "ada",
            "ep1",
        )
        assert grasp.duration_s == pytest.approx(2.5) and before <= grasp.made_at <= time.time()
        assert drive.by  # the OS user, or "reviewer" where there is none
        assert [b.name for b in mem.bookmarks(episode_id="ep1")] == ["drive", "the grasp"]  # time order
        assert [b.id for b in mem.bookmarks()] == [drive.id, grasp.id, other.id]
        assert mem.bookmark(grasp.id) == grasp

        version = mem.bookmarks_version()
        renamed = mem.update_bookmark(grasp.id, name="grasp slips")
        assert (renamed.name, renamed.note, renamed.t_from) == ("grasp slips", grasp.note, grasp.t_from)
        assert renamed.updated_at > grasp.updated_at and renamed.made_at == grasp.made_at
        assert mem.bookmarks_version() != version
        moved = mem.update_bookmark(grasp.id, note="", t_from=T0 + 3)
        assert (moved.note, moved.t_from, moved.t_to, moved.name) == ("", T0 + 3, T0 + 6.5, "grasp slips")

        version = mem.bookmarks_version()
        assert mem.remove_bookmark(drive.id).name == "drive"
        assert [b.id for b in mem.bookmarks()] == [grasp.id, other.id]
        assert mem.bookmarks_version() != version
        with pytest.raises(UnknownBookmarkError, match=rf"no bookmark {drive.id} in the memory .*"):
            mem.remove_bookmark(drive.id)
    with Memory.open(memory_url, create=False) as again:  # kept
        assert [b.name for b in again.bookmarks()] == ["grasp slips", "all of ep2"]


def test_bad_bookmarks_are_refused_with_what_is_valid(memory_url: str) -> None:
    with Memory.open(memory_url) as mem:
        _store(mem)
        with pytest.raises(UnknownNameError, match=r"unknown episode 'ep9'; known episodes: ep1"):
            mem.add_bookmark("ep9", t_from=T0, t_to=T0 + 1, name="x")
        with pytest.raises(UnknownNameError, match=r"unknown episode 'ep9'; known episodes: ep1"):
            mem.bookmarks(episode_id="ep9")
        with pytest.raises(
            QueryError,
            match=r"end \(2\.000 s from the start of episode 'ep1'\) must be after its start \(5\.000 s\)",
        ):
            mem.add_bookmark("ep1", t_from=T0 + 5, t_to=T0 + 2, name="x")
        with pytest.raises(QueryError, match=r"must be after its start"):
            mem.add_bookmark("ep1", t_from=T0 + 5, t_to=T0 + 5, name="x")
        with pytest.raises(
            QueryError,
            match=r"bookmark 25\.000 s to 40\.000 s is outside episode 'ep1', which lasts 30\.000 s: give a span between 0 and 30\.000 s",
        ):
            mem.add_bookmark("ep1", t_from=T0 + 25, t_to=T0 + 40, name="x")
        with pytest.raises(QueryError, match=r"outside episode"):
            mem.add_bookmark("ep1", t_from=T0 - 1, t_to=T0 + 4, name="x")
        with pytest.raises(QueryError, match=r"start nan is not a finite time"):
            mem.add_bookmark("ep1", t_from=float("nan"), t_to=T0 + 4, name="x")
        with pytest.raises(QueryError, match=r"name is empty: give it a few words"):
            mem.add_bookmark("ep1", t_from=T0, t_to=T0 + 4, name="   ")
        with pytest.raises(QueryError, match=r"name .* must be one line"):
            mem.add_bookmark("ep1", t_from=T0, t_to=T0 + 4, name="two\nlines")
        with pytest.raises(QueryError, match=r"note is 4001 characters long: give at most 4000"):
            mem.add_bookmark("ep1", t_from=T0, t_to=T0 + 4, name="x", note="n" * 4001)
        with pytest.raises(QueryError, match=r"reviewer name \(by\) is empty"):
            mem.add_bookmark("ep1", t_from=T0, t_to=T0 + 4, name="x", by="")
        assert mem.bookmarks() == []  # nothing half-made

        a = mem.add_bookmark("ep1", t_from=T0, t_to=T0 + 30, name="whole episode")  # its very ends are inside
        b = mem.add_bookmark("ep1", t_from=T0 + 1, t_to=T0 + 2, name="step")
        with pytest.raises(
            UnknownBookmarkError,
            match=rf"no bookmark 99 in the memory .*; its bookmarks: {a.id} 'whole episode', {b.id} 'step'",
        ):
            mem.bookmark(99)
        with pytest.raises(UnknownBookmarkError, match=r"no bookmark abc"):
            mem.update_bookmark("abc", name="y")  # type: ignore[arg-type]
        with pytest.raises(QueryError, match=r"nothing to change"):
            mem.update_bookmark(a.id)
        with pytest.raises(QueryError, match=r"outside episode 'ep1'"):
            mem.update_bookmark(b.id, t_to=T0 + 31)
        with pytest.raises(QueryError, match=r"name is empty"):
            mem.update_bookmark(b.id, name="")
        assert mem.bookmark(b.id) == b  # unchanged


def test_bookmarks_outlive_a_replace_and_go_with_their_episode(memory_url: str) -> None:
    with Memory.open(memory_url) as mem:
        _store(mem)
        _store(mem, "ep2", T0 + 3600)
        kept = mem.add_bookmark("ep1", t_from=T0 + 1, t_to=T0 + 2, name="keep me")
        mem.add_bookmark("ep2", t_from=T0 + 3601, t_to=T0 + 3602, name="goes")
        _store(mem, replace=True)  # re-ingesting ep1 keeps the reviewers' work
        assert mem.bookmarks(episode_id="ep1") == [kept]
        removed = mem.remove("ep2")
        assert removed["bookmarks"] == 1
        assert [b.name for b in mem.bookmarks()] == ["keep me"]


def test_a_memory_of_the_previous_schema_gains_the_bookmarks_table(tmp_path: Path) -> None:
    path = tmp_path / "old.sqlite"
    with Memory.open(path, target_version=SCHEMA_VERSION - 1) as old:
        _store(old)
        assert old.schema_version == 4
        records = old.query()
    with sqlite3.connect(path) as conn:
        assert conn.execute("SELECT count(*) FROM sqlite_master WHERE name = 'bookmarks'").fetchone()[0] == 0
    with Memory.open(path, create=False) as mem:
        assert mem.schema_version == SCHEMA_VERSION == 5
        assert mem.query() == records and mem.bookmarks() == []
        made = mem.add_bookmark("ep1", t_from=T0 + 1, t_to=T0 + 3, name="after the upgrade")
    with Memory.open(path, create=False) as mem:
        assert mem.bookmarks() == [made]


def test_a_postgresql_memory_of_the_previous_schema_gains_the_table(pg_server) -> None:
    url = pg_server.new_database("bm_old")
    with Memory.open(url, target_version=SCHEMA_VERSION - 1) as old:
        _store(old)
        assert old.schema_version == 4
    with Memory.open(url, create=False) as mem:
        assert mem.schema_version == SCHEMA_VERSION
        made = mem.add_bookmark("ep1", t_from=T0 + 1, t_to=T0 + 3, name="on the server", by="ada")
        assert mem.bookmarks(episode_id="ep1") == [made]


def test_memory_copy_keeps_bookmarks_and_their_ids(pg_server, tmp_path: Path) -> None:
    url, path = pg_server.new_database("bm_copy"), tmp_path / "m.sqlite"
    with Memory.open(path) as mem:
        _store(mem)
        marks = [mem.add_bookmark("ep1", t_from=T0 + k, t_to=T0 + k + 1, name=f"mark {k}") for k in range(3)]
        mem.remove_bookmark(marks[0].id)
    with Memory.open(path, create=False) as source, Memory.open(url) as target:
        assert copy_memory(source, target)["bookmarks"] == 2
        assert target.bookmarks() == marks[1:]
        new = target.add_bookmark("ep1", t_from=T0, t_to=T0 + 1, name="after the copy")
        assert new.id > marks[2].id  # the id sequence moved past the copied ones


# ------------------------------------------------------------------ command line
def test_the_command_line_adds_lists_edits_and_removes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from review_app.cli import main

    path = tmp_path / "m.sqlite"
    with Memory.open(path) as mem:
        _store(mem)
    m = str(path)
    assert main(["bookmarks", "--memory", m]) == 0
    assert capsys.readouterr().err == f"no bookmarks in the memory {m}\n"
    # seconds from the episode's start, m:ss, or ISO on the episode's clock (New York); the only episode
    assert (
        main(
            [
                "bookmarks",
                "add",
                "--memory",
                m,
                "--from",
                "4",
                "--to",
                "0:06.5",
                "--name",
                "grasp",
                "--by",
                "ada",
            ]
        )
        == 0
    )
    assert (
        capsys.readouterr().out == "bookmark 1 'grasp': episode ep1, 4.000 s to 6.500 s (2.500 s), by ada\n"
    )
    assert (
        main(
            [
                "bookmarks",
                "--memory",
                m,
                "add",
                "--episode",
                "ep1",
                "--from",
                "2017-03-28T23:24:58",
                "--to",
                "2017-03-28T23:25:00",
                "--name",
                "late",
                "--note",
                "look <here>",
                "--by",
                "bo",
            ]
        )  # fmt: skip
        == 0
    )
    assert "bookmark 2 'late': episode ep1, 10.000 s to 12.000 s (2.000 s), by bo" in capsys.readouterr().out
    assert main(["bookmarks", "--memory", m]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "  id  episode  start                      from s      to s  by   name: note",
        "   1  ep1      2017-03-28 23:24:52.000     4.000     6.500  ada  grasp",
        "   2  ep1      2017-03-28 23:24:58.000    10.000    12.000  bo   late: look <here>",
    ]
    assert main(["bookmarks", "edit", "1", "--memory", m, "--note", "slips", "--to", "7"]) == 0
    assert main(["bookmarks", "rename", "2", "later", "--memory", m]) == 0
    capsys.readouterr()
    assert main(["bookmarks", "--memory", m, "--episode", "ep1", "--format", "json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert [(b["id"], b["name"], b["note"], b["from_s"], b["to_s"], b["by"]) for b in shown] == [
        (1, "grasp", "slips", 4.0, 7.0, "ada"),
        (2, "later", "look <here>", 10.0, 12.0, "bo"),
    ]
    assert main(["bookmarks", "remove", "1", "--memory", m]) == 0
    assert (
        capsys.readouterr().out == "removed bookmark 1 'grasp' (episode ep1, 4.000 s to 7.000 s (3.000 s))\n"
    )
    with Memory.open(path, create=False) as mem:
        assert [b.name for b in mem.bookmarks()] == ["later"]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["remove", "9"], "error: no bookmark 9 in the memory <m>; its bookmarks: 1 'one'"),
        (
            ["add", "--from", "20", "--to", "40", "--name", "x"],
            "is outside episode 'ep1', which lasts 30.000 s",
        ),
        (["add", "--from", "soon", "--to", "4", "--name", "x"], "--from 'soon' is not a time: give seconds"),
        (["add", "--from", "1", "--to", "4", "--name", " "], "the bookmark's name is empty"),
        (
            ["add", "--episode", "ep7", "--from", "1", "--to", "4", "--name", "x"],
            "unknown episode 'ep7'; known episodes: ep1, ep2",
        ),
        (
            ["add", "--from", "1", "--to", "4", "--name", "x"],
            "holds 2 episodes: say which with --episode (ep1, ep2)",
        ),
        (["edit", "1"], "nothing to change: give a new name, note or span"),
        (["--episode", "ep7"], "unknown episode 'ep7'; known episodes: ep1, ep2"),
    ],
)
def test_the_command_line_refuses_with_a_message(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from review_app.cli import main

    path = tmp_path / "m.sqlite"
    with Memory.open(path) as mem:
        _store(mem)
        mem.add_bookmark("ep1", t_from=T0 + 1, t_to=T0 + 2, name="one")
        if "holds 2 episodes" in message or "ep2" in message:
            _store(mem, "ep2", T0 + 3600)
    assert main(["bookmarks", *argv, "--memory", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("review-app bookmarks: error: ") and message.replace("<m>", str(path)) in err
    assert "Traceback" not in err
