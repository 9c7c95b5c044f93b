"""The paper's one-line log format: written and read back."""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from review_app.domain import load_domain
from review_app.errors import DataFileError, UnknownNameError
from review_app.memory.logline import format_record, format_time, parse_record, read_log, write_log
from review_app.memory.records import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record

NY = "America/New_York"
TABLE = load_domain()


def test_the_papers_grasp_line() -> None:
    line = "grasp vitaliscereal 1490757888 03/28/17 23:24:48.011"
    record = parse_record(line, tz=NY)
    assert record == GraspRecord("grasp", "vitaliscereal", 1490757888.011)
    assert format_record(record, tz=NY) == line


def test_one_line_per_record_type() -> None:
    t = 1490757888.5
    lines = [
        format_record(
            ActionRecord(
                "grasp", ("robot", "right", "sideboard", "vitaliscereal"), TABLE.roles("grasp", 4), t, t + 9
            ),
            tz=NY,
        ),
        format_record(
            PlatformRecord((3.40955, 7.10015, -1.56999), (2.93231, 5.61854, 2.3293), t, t + 4), tz=NY
        ),
        format_record(
            EndEffectorRecord(
                "sideboard",
                "right",
                (4.3, 7.1, 1.05),
                (0.6, -0.2, 0.1),
                (4.2, 7.0, 1.1),
                (0.5, -0.2, 0.15),
                t,
                t + 1,
            ),
            tz=NY,
        ),
        format_record(GraspRecord("release", "unknown object", t, "left"), tz=NY),
    ]
    assert lines[0] == (
        "action grasp robot right sideboard vitaliscereal -- success "
        "1490757888 03/28/17 23:24:48.500 1490757897 03/28/17 23:24:57.500"
    )
    assert lines[1].startswith("platform 3409.55 7100.15 -1.56999 2932.31 5618.54 2.32930 1490757888 ")
    assert lines[2].startswith("endEffector sideboard right 4300.00 7100.00 1050.00 600.00 -200.00 100.00 ")
    assert lines[3] == "release 'unknown object' left 1490757888 03/28/17 23:24:48.500"
    assert [r.type for r in (parse_record(x, tz=NY) for x in lines)] == [
        "action",
        "platform",
        "endEffector",
        "release",
    ]


def _close(a: Record, b: Record) -> None:
    assert a.type == b.type
    # half a millisecond, plus the float64 resolution of epoch seconds (~2e-7 s)
    assert abs(a.t_start - b.t_start) <= 0.0005 + 1e-6 and abs(a.t_stop - b.t_stop) <= 0.0005 + 1e-6
    for key, value in vars(a).items():
        if key in ("t_start", "t_stop", "t_happen", "id"):
            continue
        other = getattr(b, key)
        if isinstance(value, tuple) and value and isinstance(value[0], float):
            assert all(abs(x - y) <= 1e-5 + 1e-9 for x, y in zip(value, other, strict=True)), key
        else:
            assert value == other, key


names = st.text(
    st.characters(codec="utf-8", exclude_categories=("C", "Z")), min_size=1, max_size=12
) | st.sampled_from(["unknown object", "green cup", "it's", 'say "hi"', "a  b"])
times = st.floats(1.0e9, 2.0e9)
coords = st.floats(-50.0, 50.0)
point = st.tuples(coords, coords, coords)


@st.composite
def records(draw: st.DrawFn) -> Record:
    kind = draw(st.sampled_from(["action", "platform", "endEffector", "grasp", "release"]))
    t0 = draw(times)
    t1 = t0 + draw(st.floats(0.0, 3600.0))
    if kind == "action":
        name = draw(st.sampled_from(["grasp", "move", "pour", "juggle"]))
        params = tuple(draw(st.lists(names.filter(lambda s: s != "--"), max_size=5)))
        return ActionRecord(
            name,
            params,
            TABLE.roles(name, len(params)),
            t0,
            t1,
            draw(st.sampled_from(["success", "failure"])),
        )
    if kind == "platform":
        angle = st.floats(-3.14159, 3.14159)
        return PlatformRecord(
            (draw(coords), draw(coords), draw(angle)), (draw(coords), draw(coords), draw(angle)), t0, t1
        )
    if kind == "endEffector":
        return EndEffectorRecord(
            draw(names | st.just("")),
            draw(st.sampled_from(["left", "right"])),
            draw(point),
            draw(point),
            draw(point),
            draw(point),
            t0,
            t1,
        )
    return GraspRecord(kind, draw(names), t0, draw(st.sampled_from(["", "left", "right"])))


@given(records(), st.sampled_from(["UTC", NY, "Europe/Berlin", "Asia/Kolkata"]))
def test_any_record_round_trips(record: Record, tz: str) -> None:
    line = format_record(record, tz=tz)
    assert "\n" not in line
    _close(record, parse_record(line, tz=tz))


def test_times_across_the_clock_change_round_trip() -> None:
    # 2017-11-05 01:30 happens twice in New York
    for t in (1509859800.25, 1509863400.25):
        line = format_time(t, NY)
        assert "11/05/17 01:30:00.250" in line
        record = parse_record(f"grasp cup {line}", tz=NY)
        assert record.t_start == t


def test_write_and_read_a_log_file(tmp_path: Path) -> None:
    recs: list[Record] = [
        GraspRecord("grasp", "vitaliscereal", 1490757888.011, "right", episode_id="e"),
        ActionRecord(
            "move",
            ("robot", "sink", "stove"),
            TABLE.roles("move", 3),
            1490757890.0,
            1490757895.0,
            episode_id="e",
        ),
    ]
    path = tmp_path / "log.txt"
    assert write_log(recs, path, tz=NY) == 2
    path.write_text("# the robot's log\n\n" + path.read_text())
    back = read_log(path, tz=NY, episode_id="e")
    assert back == recs
    assert back[1].parameter("to") == "stove"  # type: ignore[union-attr]


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("grasp vitaliscereal 1490757888 03/28/17", r"log:1: a grasp line is 'grasp OBJECT \[HAND\] TIME'"),
        (
            "grasp vitaliscereal 1490757888 03/28/17 22:24:48.011",
            r"disagrees with itself in timezone America/New_York",
        ),
        ("grasp vitaliscereal 1490757888 28/03/17 23:24:48.011", "bad time"),
        (
            "platform 1 2 3 4 5 1490757888 03/28/17 23:24:48.011 1490757888 03/28/17 23:24:48.011",
            "has 13 fields, this one 12",
        ),
        (
            "platform a 2 3 4 5 6 1490757888 03/28/17 23:24:48.011 1490757888 03/28/17 23:24:48.011",
            "expected numbers",
        ),
        (
            "action grasp robot 1490757888 03/28/17 23:24:48.011 1490757888 03/28/17 23:24:48.011",
            "an action line is",
        ),
        ("grasp 'unclosed 1490757888 03/28/17 23:24:48.011", "No closing quotation"),
    ],
)
def test_bad_lines_say_what_is_wrong(line: str, message: str) -> None:
    with pytest.raises(DataFileError, match=message):
        read_log(io.StringIO(line + "\n"), tz=NY)


def test_unknown_record_type_lists_the_types() -> None:
    with pytest.raises(
        UnknownNameError, match="unknown record type 'grab'; known record types: action, endEffector"
    ):
        parse_record("grab cup 1490757888 03/28/17 23:24:48.011", tz=NY)


def test_missing_log_file_and_bad_timezone(tmp_path: Path) -> None:
    with pytest.raises(DataFileError, match="log file not found"):
        read_log(tmp_path / "nope.log")
    with pytest.raises(DataFileError, match="unknown timezone 'Mars/Olympus'"):
        format_time(0.0, "Mars/Olympus")


# ------------------------------------------------------------------ logs without a wall clock
@given(records(), st.floats(0.0, 1.0e5), st.sampled_from(["UTC", NY]))
def test_a_simulation_time_record_is_elapsed_time_and_round_trips(
    record: Record, start: float, tz: str
) -> None:
    shift = start - 1.0e9  # the same record on a clock that started at 0 (Gazebo)
    times = {f.name for f in dataclasses.fields(record)} & {"t_start", "t_stop", "t_happen"}
    sim = dataclasses.replace(record, **{k: getattr(record, k) + shift for k in times})
    line = format_record(sim, tz=tz, t_start=start)
    assert "1970" not in line and "/70 " not in line and " elapsed +" in line
    _close(sim, parse_record(line, tz=tz, t_start=start))
    _close(sim, parse_record(line, tz=tz))  # the seconds alone give the time back


def test_elapsed_time_tokens() -> None:
    assert format_time(15.95, t_start=13.0) == "15.950 elapsed +0:00:02.950"
    assert format_time(3725.25) == "3725.250 elapsed +1:02:05.250"  # no start given: since the clock's zero
    assert format_time(1490757888.011, NY, t_start=1490757800.0) == "1490757888 03/28/17 23:24:48.011"
    record = GraspRecord("grasp", "cup", 15.95, "right")
    line = format_record(record, t_start=13.0)
    assert line == "grasp cup right 15.950 elapsed +0:00:02.950"
    assert parse_record(line, t_start=13.0) == record


def test_write_and_read_a_simulation_time_log(tmp_path: Path) -> None:
    recs: list[Record] = [
        PlatformRecord((1.0, 2.0, 0.0), (1.74, 2.0, 0.48), 13.0, 15.7, episode_id="sim"),
        GraspRecord("grasp", "cup", 15.95, "right", episode_id="sim"),
    ]
    path = tmp_path / "sim.log"
    assert write_log(recs, path, t_start=13.0) == 2
    text = path.read_text()
    assert "13.000 elapsed +0:00:00.000 15.700 elapsed +0:00:02.700" in text and "1970" not in text
    assert read_log(path, episode_id="sim", t_start=13.0) == recs


@pytest.mark.parametrize(
    ("line", "message"),
    [
        (
            "grasp cup 15.950 elapsed +0:00:03.950",
            "time 15.950 elapsed [+]0:00:03.950 disagrees with the episode's start at 13.000 s: "
            "15.950 is [+]0:00:02.950 after it",
        ),
        (
            "grasp cup 15.950 elapsed 0:00:02.950",
            "bad time 15.950 elapsed '0:00:02.950': expected SECONDS elapsed",
        ),
        ("grasp cup soon elapsed +0:00:02.950", "bad time soon elapsed"),
    ],
)
def test_bad_elapsed_times_say_what_is_wrong(line: str, message: str) -> None:
    with pytest.raises(DataFileError, match=message):
        read_log(io.StringIO(line + "\n"), t_start=13.0)
