"""The one clock: zones, the memory's zone policy, time options, clock-time text."""

from __future__ import annotations

import datetime as dt
import json
from dataclasses import dataclass
from pathlib import Path
from zoneinfo import ZoneInfo

import pytest

from review_app.cli.program import main
from review_app.clock import (
    TIME_RANGE_S,
    clock_text,
    day_bounds,
    local_time,
    memory_zone,
    parse_time_option,
    zone,
)
from review_app.episode import EpisodeMeta
from review_app.errors import DataFileError, QueryError, TimezoneError
from review_app.memory import GraspRecord, Memory, ingest_records

# 2017-03-29 10:15:00 in Berlin (summer time, +02:00)
T = dt.datetime(2017, 3, 29, 8, 15, tzinfo=dt.UTC).timestamp()


@dataclass(frozen=True)
class _Episode:
    t_start: float
    timezone: str


def test_zone_knows_iana_names_and_says_one_thing_for_any_other() -> None:
    assert local_time(T, zone("Europe/Berlin")).hour == 10
    assert zone(dt.UTC) is dt.UTC
    for bad in ("Mars/Olympus", "", "../etc/passwd", "/etc/localtime", "Europe/"):
        with pytest.raises(TimezoneError) as caught:
            zone(bad)
        assert (
            str(caught.value) == f"unknown timezone {bad!r} (use an IANA name such as Europe/Berlin or UTC)"
        )
    assert issubclass(TimezoneError, DataFileError)


def test_memory_zone_is_the_latest_episodes() -> None:
    berlin, tokyo = _Episode(T, "Europe/Berlin"), _Episode(T + 86400, "Asia/Tokyo")
    assert memory_zone([berlin, tokyo]) == "Asia/Tokyo"
    assert memory_zone([tokyo, berlin]) == "Asia/Tokyo"  # by start time, not by order
    assert memory_zone([berlin]) == "Europe/Berlin"
    assert memory_zone([]) == "UTC"
    assert memory_zone([berlin, _Episode(T + 1, "")]) == "Europe/Berlin"  # no zone: passed over
    assert memory_zone([_Episode(T, "Asia/Tokyo"), _Episode(T, "Europe/Berlin")]) == "Europe/Berlin"


def test_time_options_take_epoch_seconds_and_iso_times_in_the_memory_zone() -> None:
    assert parse_time_option(None, "UTC", "--at") is None
    assert parse_time_option("1490775300", "Europe/Berlin", "--at") == 1490775300.0
    assert parse_time_option("2017-03-29T10:15:00", "Europe/Berlin", "--at") == T
    assert parse_time_option("2017-03-29T08:15:00+00:00", "Europe/Berlin", "--at") == T
    assert parse_time_option("2017-03-29T08:15:00", "UTC", "--from") == T


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("nan", "--to 'nan' is not a number"),
        ("inf", "--to 'inf' is infinite"),
        ("-inf", "--to '-inf' is infinite"),
        ("1e20", "--to '1e20' is out of range"),
        ("9999-12-31T23:00:00", "--to '9999-12-31T23:00:00' is out of range"),
        ("tomorrow", "--to 'tomorrow' is neither epoch seconds nor an ISO date-time"),
    ],
)
def test_bad_time_options_are_refused_naming_the_option(text: str, says: str) -> None:
    with pytest.raises(QueryError) as caught:
        parse_time_option(text, "Europe/Berlin", "--to")
    message = str(caught.value)
    assert message.startswith(says)
    assert f"from {TIME_RANGE_S[0]:.0f} (0001-01-02T00:00Z)" in message and "2017-03-28T23:24:48" in message


def test_a_naive_time_in_an_unknown_zone_names_the_zone() -> None:
    with pytest.raises(TimezoneError, match="unknown timezone 'Mars/Olympus'"):
        parse_time_option("2017-03-29T10:15:00", "Mars/Olympus", "--at")


def test_clock_text_and_day_bounds() -> None:
    assert clock_text(T + 0.2509, "Europe/Berlin") == "2017-03-29 10:15:00"
    assert clock_text(T + 0.2509, "Europe/Berlin", milliseconds=True) == "2017-03-29 10:15:00.250"
    assert clock_text(T, "UTC", date=False) == "08:15:00"
    start, stop = day_bounds(dt.date(2017, 3, 26), "Europe/Berlin")  # clocks go forward: 23 hours
    assert stop - start == 23 * 3600
    assert clock_text(start, "Europe/Berlin") == "2017-03-26 00:00:00"


# ------------------------------------------------- the one policy, through the command line
def _two_zone_memory(path: Path) -> None:
    """A Berlin episode, then a Tokyo one a day later: each holds one grasp at 10:00 local time."""
    berlin_10 = dt.datetime(2017, 3, 29, 10, tzinfo=ZoneInfo("Europe/Berlin")).timestamp()
    tokyo_10 = dt.datetime(2017, 3, 30, 10, tzinfo=ZoneInfo("Asia/Tokyo")).timestamp()
    with Memory.open(path) as memory:
        for eid, tz, t in (("berlin", "Europe/Berlin", berlin_10), ("tokyo", "Asia/Tokyo", tokyo_10)):
            meta = EpisodeMeta(eid, "pr2", "armar3", "", "", t, tz, "log")
            ingest_records(memory, meta, [GraspRecord("grasp", "greencup", t + 1.0, "right")])


def _cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 0, capsys.readouterr().err
    return capsys.readouterr().out


def test_every_command_reads_naive_times_on_the_latest_episodes_clock(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(tmp_path / "m.sqlite")
    _two_zone_memory(tmp_path / "m.sqlite")
    window = ["--from", "2017-03-30T10:00:00", "--to", "2017-03-30T10:00:05"]  # Tokyo's 10:00, not UTC's
    rows = json.loads(_cli(["records", "--memory", path, *window, "--format", "json"], capsys))
    assert [r["episode_id"] for r in rows] == ["tokyo"]
    table = _cli(["records", "--memory", path, "--format", "table"], capsys)
    assert "2017-03-29 10:00:01.000" in table and "2017-03-30 10:00:01.000" in table  # each in its own zone
    answer = json.loads(
        _cli(
            [
                "ask",
                "--memory",
                path,
                "--at",
                "2017-03-30T12:00:00",
                "--format",
                "json",
                "What did you do today?",
            ],
            capsys,
        )
    )
    assert "asked at 2017-03-30 12:00:00 Asia/Tokyo" in answer["notes"]
    # 12:00 in Tokyo is 05:00 in Berlin, before the first episode (12:00 UTC would be after it)
    before = _cli(["where", "--memory", path, "--at", "2017-03-29T12:00:00", "greencup"], capsys)
    assert (
        before.strip()
        == "I have no memory before 2017-03-29 10:00:01 Europe/Berlin, when my first episode (berlin) begins."
    )
