"""Broken inputs on the command line: bad times, damaged memory files, removing an episode.

Every case runs the real CLI (``review_app.cli.main``) on a memory built from a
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

from review_app.cli import main
from review_app.commands.serve import load_review
from review_app.episode import EpisodeMeta
from review_app.errors import MemoryDamagedError
from review_app.memory import SCHEMA_VERSION, Memory
from review_app.records import ActionRecord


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
