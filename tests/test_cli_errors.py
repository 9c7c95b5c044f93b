"""Broken inputs on the command line: bad times, damaged memory files, removing an episode.

Every case runs the real CLI (``review_app.cli.program.main``) on a memory built from a
bundled scenario, and checks what the user reads: the option or file named, what
is valid or what can be done, a non-zero exit, no traceback.
"""

from __future__ import annotations

import datetime as dt
import json
import random
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path
from zoneinfo import ZoneInfo

import pytest

from review_app.cli.program import main
from review_app.episode.model import EpisodeMeta
from review_app.errors import MemoryDamagedError
from review_app.memory import SCHEMA_VERSION, Memory, ingest_records
from review_app.memory.records import ActionRecord
from review_app.viewer import load_review


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Two bundled scenarios, simulated and ingested into one memory through the CLI."""
    folder = tmp_path_factory.mktemp("cli_errors")
    files = {name: folder / f"{name}.mcap" for name in ("green_cup", "failed_grasp")}
    for name, path in files.items():
        assert main(["simulate", name, "--out", str(path)]) == 0
    memory = folder / "memory.sqlite"
    assert main(["ingest", *map(str, files.values()), "--memory", str(memory), "--quiet"]) == 0
    return {"memory": memory, **files}


def _copy(built: dict[str, Path], tmp_path: Path, name: str = "copy.sqlite") -> Path:
    path = tmp_path / name
    shutil.copy(built["memory"], path)
    return path


def _episodes(path: Path) -> list[dict]:
    with Memory.open(path, create=False) as memory:
        return [vars(e) for e in memory.episodes()]


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# ------------------------------------------------------------------------ times
VALID_TIMES = "give epoch seconds from -62135510400 (0001-01-02T00:00Z) to 253402214400 (9999-12-31T00:00Z)"


@pytest.mark.parametrize(
    ("value", "why"),
    [
        ("nan", "is not a number"),
        ("NaN", "is not a number"),
        ("inf", "is infinite"),
        ("-inf", "is infinite"),
        ("1e400", "is infinite"),
        ("1e20", "is out of range"),
        ("0001-01-01T00:00", "is out of range"),
        ("garbage", "is neither epoch seconds nor an ISO date-time"),
    ],
)
def test_a_bad_ask_at_names_the_option_and_what_is_valid(
    built: dict[str, Path], capsys: pytest.CaptureFixture[str], value: str, why: str
) -> None:
    code, out, err = _run(
        capsys, "ask", "what did you do?", "--memory", str(built["memory"]), f"--at={value}"
    )
    assert code == 2 and out == ""
    assert f"review-app ask: error: --at {value!r} {why}: {VALID_TIMES} or an ISO date-time" in err


@pytest.mark.parametrize("command", ["records", "narrate"])
@pytest.mark.parametrize(
    ("option", "value", "why"), [("--from", "nan", "is not a number"), ("--to", "inf", "is infinite")]
)
def test_a_non_finite_window_is_refused_not_answered_empty(
    built: dict[str, Path],
    capsys: pytest.CaptureFixture[str],
    command: str,
    option: str,
    value: str,
    why: str,
) -> None:
    code, out, err = _run(capsys, command, "--memory", str(built["memory"]), option, value)
    assert code == 2 and out == ""
    assert f"review-app {command}: error: {option} {value!r} {why}: {VALID_TIMES}" in err


def test_where_before_the_first_episode_says_it_has_no_memory_then(
    built: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    memory = str(built["memory"])
    first = min(_episodes(built["memory"]), key=lambda e: e["t_start"])
    start = dt.datetime.fromtimestamp(first["t_start"], ZoneInfo(first["timezone"]))
    said = f"I have no memory before {start:%Y-%m-%d %H:%M:%S} {first['timezone']}"
    for at in ("0", str(first["t_start"] - 60)):
        code, out, err = _run(capsys, "where", "greencup", "--memory", memory, "--at", at)
        assert code == 0 and out.startswith(said) and first["episode_id"] in out, (at, out, err)
        assert "sink" not in out  # no place from the kitchen map passed off as a memory
    code, out, _ = _run(capsys, "where", "greencup", "--memory", memory, "--at", "0", "--json")
    assert code == 0 and json.loads(out)["text"].startswith(said) and json.loads(out)["location"] is None
    # during the episode: a place again
    code, out, _ = _run(capsys, "where", "greencup", "--memory", memory, "--at", str(first["t_start"] + 1))
    assert code == 0 and out.startswith("The green cup is")
    code, _, err = _run(capsys, "where", "greencup", "--memory", memory, "--at", "nan")
    assert code == 2 and "--at 'nan' is not a number" in err


def test_where_in_an_empty_memory_says_it_holds_no_episodes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "new.sqlite"
    Memory.open(path).close()
    code, out, err = _run(capsys, "where", "greencup", "--memory", str(path))
    assert code == 2 and out == ""
    assert f"the memory {path} holds no episodes" in err and "review-app ingest FILE.mcap" in err


# -------------------------------------------------------------- damaged memory
def _root_page(path: Path, table: str) -> int:
    with sqlite3.connect(path) as conn:
        return int(conn.execute("SELECT rootpage FROM sqlite_master WHERE name = ?", (table,)).fetchone()[0])


def _overwrite_page(path: Path, page: int, *, seed: int = 0) -> None:
    """Random bytes over one whole page (1-based), as a bad disk sector or a stray write would leave."""
    with sqlite3.connect(path) as conn:
        page_size = int(conn.execute("PRAGMA page_size").fetchone()[0])
    with path.open("r+b") as f:
        f.seek((page - 1) * page_size)
        f.write(random.Random(seed).randbytes(page_size))


def _commands(memory: Path, built: dict[str, Path], episode_id: str) -> dict[str, list[str]]:
    m = str(memory)
    return {
        "episodes": ["episodes", "--memory", m],
        "records": ["records", "--memory", m],
        "narrate": ["narrate", "--memory", m],
        "ask": ["ask", "what did you do?", "--memory", m],
        "where": ["where", "greencup", "--memory", m],
        "ingest": ["ingest", str(built["green_cup"]), "--memory", m, "--replace", "--quiet"],
        "remove": ["episodes", "--memory", m, "--remove", episode_id],
    }


def _assert_damaged(message: str, memory: Path) -> None:
    assert f"the memory file {memory} is damaged: " in message
    assert (
        "What can be done: restore it from a backup; or re-ingest its episodes into a new memory" in message
    )
    assert "--memory NEW.sqlite" in message and "Traceback" not in message


def test_corrupt_pages_of_the_episode_list_every_command_says_the_memory_is_damaged(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = _copy(built, tmp_path)
    episode_id = _episodes(memory)[0]["episode_id"]
    _overwrite_page(memory, _root_page(memory, "episodes"))
    before = memory.read_bytes()
    for name, argv in _commands(memory, built, episode_id).items():
        code, out, err = _run(capsys, *argv)
        assert code == 2, (name, out, err)
        _assert_damaged(err, memory)
        assert "SQLite reports 'database disk image is malformed'" in err, name
        assert f"sqlite3 {memory} .recover | sqlite3 NEW.sqlite" in err, name
    with pytest.raises(
        MemoryDamagedError, match="is damaged: SQLite reports 'database disk image is malformed'"
    ):
        load_review(episode_file=None, memory_path=memory, episode_id=episode_id)  # serve --memory --episode
    assert memory.read_bytes() == before  # nothing wrote into it


def test_corrupt_pages_read_only_by_a_query_are_named_when_the_query_reads_them(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = _copy(built, tmp_path)
    _overwrite_page(memory, _root_page(memory, "object_states"))
    # the episode list is intact: listing works, and the message names the files to re-ingest
    code, out, _ = _run(capsys, "episodes", "--memory", str(memory))
    assert code == 0 and "green_cup" in out
    code, out, err = _run(capsys, "where", "greencup", "--memory", str(memory))
    assert code == 2 and out == ""
    _assert_damaged(err, memory)
    assert f"review-app ingest {built['green_cup']} {built['failed_grasp']} --memory NEW.sqlite" in err


def test_bytes_overwritten_in_the_middle_of_the_file_never_give_a_traceback(
    built: dict[str, Path], tmp_path: Path
) -> None:
    memory = _copy(built, tmp_path)
    episode_id = _episodes(memory)[0]["episode_id"]
    n_pages = memory.stat().st_size // 4096
    for page in range(n_pages // 3, 2 * n_pages // 3):
        _overwrite_page(memory, page + 1, seed=page)
    damaged = 0
    for name, argv in _commands(memory, built, episode_id).items():
        if name == "remove":
            continue
        run = subprocess.run(
            [sys.executable, "-m", "review_app.cli", *argv], capture_output=True, text=True, timeout=120
        )
        assert "Traceback" not in run.stderr, (name, run.stderr)
        if run.returncode != 0:
            assert run.returncode == 2, (name, run.stderr)
            _assert_damaged(run.stderr, memory)
            damaged += 1
    assert damaged >= 3  # records, narrate and where read every part of the memory


def test_a_truncated_memory(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = _copy(built, tmp_path)
    whole = memory.stat().st_size
    with memory.open("r+b") as f:
        f.truncate(whole // 2)
    for argv in (
        ["records", "--memory", str(memory)],
        ["ingest", str(built["green_cup"]), "--memory", str(memory)],
    ):
        code, _, err = _run(capsys, *argv)
        assert code == 2
        _assert_damaged(err, memory)
        assert (
            f"it is truncated: its header says {whole // 4096} pages of 4096 bytes ({whole:,} bytes), " in err
        )
        assert f"the file has {whole // 2:,} bytes" in err
    assert memory.stat().st_size == whole // 2


def test_an_empty_memory_file_is_refused_and_left_empty(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = tmp_path / "empty.sqlite"
    memory.write_bytes(b"")
    for argv in (
        ["narrate", "--memory", str(memory)],
        ["ingest", str(built["green_cup"]), "--memory", str(memory), "--quiet"],
    ):
        code, _, err = _run(capsys, *argv)
        assert code == 2
        _assert_damaged(err, memory)
        assert "it is empty (0 bytes)" in err and "to start a new memory there, delete it first" in err
        assert ".recover" not in err
    assert memory.read_bytes() == b""


def test_a_file_that_is_not_sqlite(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = tmp_path / "notes.sqlite"
    memory.write_text("milk, cereal, green cup\n" * 200)
    code, _, err = _run(capsys, "episodes", "--memory", str(memory))
    assert code == 2
    _assert_damaged(err, memory)
    assert "it is not an SQLite database: its first bytes are not SQLite's header" in err


@pytest.mark.parametrize(
    ("damage", "said"),
    [
        (
            "PRAGMA user_version = 0",
            "its header is overwritten: it holds tables, but its schema version is 0",
        ),
        ("PRAGMA application_id = 7", "it holds a memory's tables, but its application id is 0x7"),
        (
            "DROP TABLE object_states",
            f"its schema (version {SCHEMA_VERSION}) lacks the table(s) object_states",
        ),
    ],
)
def test_an_overwritten_header_or_schema(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str], damage: str, said: str
) -> None:
    memory = _copy(built, tmp_path)
    with sqlite3.connect(memory) as conn:
        conn.execute(damage)
    code, _, err = _run(capsys, "records", "--memory", str(memory))
    assert code == 2
    _assert_damaged(err, memory)
    assert said in err
    assert f"review-app ingest {built['green_cup']} {built['failed_grasp']} --memory NEW.sqlite" in err


def test_newer_and_older_schemas(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    newer = _copy(built, tmp_path, "newer.sqlite")
    with sqlite3.connect(newer) as conn:
        conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
    code, _, err = _run(capsys, "records", "--memory", str(newer))
    assert code == 2 and "is damaged" not in err
    assert (
        f"written by a newer review-app (memory schema {SCHEMA_VERSION + 1})" in err
        and "upgrade review-app" in err
    )
    code, current, _ = _run(capsys, "records", "--memory", str(built["memory"]), "--object", "greencup")
    older = _copy(built, tmp_path, "older.sqlite")
    with sqlite3.connect(older) as conn:  # a version 1 memory: no record-object links yet
        conn.execute("DROP TABLE record_objects")
        conn.execute("PRAGMA user_version = 1")
    code, out, err = _run(capsys, "records", "--memory", str(older), "--object", "greencup")
    assert code == 0 and out == current and current, err


# ------------------------------------------------------------- episodes --remove
def _tables(path: Path) -> dict[str, list[tuple]]:
    with sqlite3.connect(path) as conn:
        names = [
            r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")
        ]
        return {n: sorted(conn.execute(f"SELECT * FROM {n}").fetchall(), key=repr) for n in names}


def _add_broken_episode(memory: Path) -> str:
    """An episode whose plan step has an outcome outside the enum: every memory-wide narration fails on it."""
    t0 = max(e["t_stop"] for e in _episodes(memory)) + 3600
    meta = EpisodeMeta("broken", "pr2", "armar3", "green_cup", "bring the cup", t0, "Europe/Berlin", "sim")
    step = ActionRecord(
        "grasp",
        ("robot", "right", "sink", "greencup"),
        ("agent", "hand", "location", "object"),
        t0,
        t0 + 2,
        "exploded",
    )
    with Memory.open(memory, create=False) as m:
        ingest_records(m, meta, [step])
    return "broken"


def test_remove_takes_out_an_episode_that_breaks_narration(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = _copy(built, tmp_path)
    code, good, _ = _run(capsys, "narrate", "--memory", str(memory), "--semantic", "1")
    assert code == 0 and "green cup" in good
    before = _tables(memory)
    eid = _add_broken_episode(memory)
    code, _, err = _run(capsys, "narrate", "--memory", str(memory), "--semantic", "1")
    assert code == 2 and "no word for 'exploded'" in err
    code, out, err = _run(capsys, "episodes", "--memory", str(memory), "--remove", eid)
    assert code == 0, err
    assert (
        out
        == f"removed episode {eid} from {memory}: 1 record, 0 causal events, 0 object states; 2 episodes left\n"
    )
    code, out, err = _run(capsys, "narrate", "--memory", str(memory), "--semantic", "1")
    assert code == 0 and out == good, err
    after = _tables(memory)
    # every table is as before the broken episode came (ids of removed rows are not reused: AUTOINCREMENT)
    assert {t: rows for t, rows in after.items() if t != "sqlite_sequence"} == {
        t: rows for t, rows in before.items() if t != "sqlite_sequence"
    }


def test_remove_a_real_episode_leaves_the_others_whole(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = _copy(built, tmp_path)
    (first, n_records), (second, _) = (
        (e["episode_id"], sum(e["record_counts"].values())) for e in _episodes(memory)
    )
    code, kept, _ = _run(capsys, "records", "--memory", str(memory), "--episode", second, "--format", "json")
    code, out, err = _run(capsys, "episodes", "--memory", str(memory), "--remove", first)
    assert code == 0 and out.startswith(
        f"removed episode {first} from {memory}: {n_records} records, 0 causal events, "
    )
    assert out.endswith("object states; 1 episode left\n")
    assert [e["episode_id"] for e in _episodes(memory)] == [second]
    code, out, _ = _run(capsys, "records", "--memory", str(memory), "--format", "json")
    assert code == 0 and out == kept
    with sqlite3.connect(memory) as conn:
        for table in ("records", "causal_events", "object_states"):
            assert conn.execute(
                f"SELECT count(*) FROM {table} WHERE episode_id = ?", (first,)
            ).fetchone() == (0,)
        orphans = "SELECT count(*) FROM record_objects WHERE record_id NOT IN (SELECT id FROM records)"
        assert conn.execute(orphans).fetchone() == (0,)
    code, _, err = _run(capsys, "records", "--memory", str(memory), "--episode", first)
    assert code == 2 and f"unknown episode {first!r}; known episodes: {second}" in err


def test_remove_an_unknown_episode_lists_the_known_ones(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = _copy(built, tmp_path)
    before = _tables(memory)
    ids = sorted(e["episode_id"] for e in _episodes(memory))
    code, out, err = _run(capsys, "episodes", "--memory", str(memory), "--remove", "green_cup")
    assert code == 2 and out == ""
    assert f"review-app episodes: error: unknown episode 'green_cup'; known episodes: {', '.join(ids)}" in err
    assert _tables(memory) == before


def test_remove_is_one_transaction(
    built: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    memory = _copy(built, tmp_path)
    eid = _episodes(memory)[0]["episode_id"]
    with sqlite3.connect(
        memory
    ) as conn:  # a late delete fails, after the record links and causal events went
        conn.execute(
            "CREATE TRIGGER keep BEFORE DELETE ON object_states BEGIN SELECT RAISE(ABORT, 'kept by a trigger'); END"
        )
    before = _tables(memory)
    code, out, err = _run(capsys, "episodes", "--memory", str(memory), "--remove", eid)
    assert code == 2 and out == ""
    assert f"removing episode {eid!r} from {memory} failed, memory unchanged: kept by a trigger" in err
    assert _tables(memory) == before
