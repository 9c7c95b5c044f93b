"""Transcripts: every format parses with a standard parser, is deterministic, matches the CLI."""

from __future__ import annotations

import dataclasses
import io
import json
from functools import cache
from pathlib import Path

import pytest
import srt
import webvtt
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from narration_examples import T0, example1, example2

from review_app.cli.program import main
from review_app.episode.model import EpisodeMeta
from review_app.errors import QueryError
from review_app.memory import Memory, ingest_records
from review_app.memory.records import Record
from review_app.narrate import Highlight, Levels, NarrationQuery, Segment, narrate_records
from review_app.narrate.transcripts import (
    FORMATS,
    MIN_CUE_S,
    NARRATION_TOPIC,
    query_transcript,
    render_transcript,
)
from review_app.world.kitchen import Kitchen, load_kitchen

START = T0 - 20.0


@cache
def kitchen() -> Kitchen:
    return load_kitchen("armar3")


@cache
def segments() -> list[Segment]:
    records, states = example1()
    return narrate_records(records, kitchen(), Levels(3, 2, 2), object_states=states)


def test_every_format_is_deterministic() -> None:
    for fmt in FORMATS:
        a = render_transcript(segments(), fmt, episode_start=START, title="ex1")
        b = render_transcript(list(segments()), fmt, episode_start=START, title="ex1")
        assert a == b and a, fmt


def test_unknown_format_lists_the_valid_ones() -> None:
    with pytest.raises(QueryError, match="valid formats: txt, md, json, srt, vtt, mcap"):
        render_transcript(segments(), "docx", episode_start=START)


def test_srt_parses_and_is_relative_to_the_episode_start() -> None:
    subs = list(srt.parse(render_transcript(segments(), "srt", episode_start=START).decode()))
    assert [s.content for s in subs] == [seg.text for seg in segments()]
    for sub, seg in zip(subs, segments(), strict=True):
        assert sub.start.total_seconds() == pytest.approx(seg.t_start - START, abs=1e-3)
        assert sub.end.total_seconds() == pytest.approx(
            max(seg.t_stop - START, seg.t_start - START + MIN_CUE_S), abs=1e-3
        )
        assert sub.end > sub.start


def test_vtt_parses_and_is_relative_to_the_episode_start() -> None:
    data = render_transcript(segments(), "vtt", episode_start=START, title="Example 1")
    cues = list(webvtt.from_buffer(io.BytesIO(data)))
    assert [c.text for c in cues] == [seg.text for seg in segments()]
    for cue, seg in zip(cues, segments(), strict=True):
        assert cue.start_in_seconds == pytest.approx(seg.t_start - START, abs=1e-3)
        assert cue.end_in_seconds > cue.start_in_seconds


def test_mcap_holds_foxglove_log_messages_on_the_episode_clock() -> None:
    data = render_transcript(segments(), "mcap", episode_start=START, title="ex1")
    reader = make_reader(io.BytesIO(data))
    messages = list(reader.iter_messages())
    assert len(messages) == len(segments())
    for (schema, channel, message), seg in zip(messages, segments(), strict=True):
        assert schema is not None and schema.name == "foxglove.Log" and schema.encoding == "jsonschema"
        assert channel.topic == NARRATION_TOPIC and channel.message_encoding == "json"
        assert message.log_time == round(seg.t_start * 1e9)
        body = json.loads(message.data)
        assert body["message"] == seg.text and body["level"] == 2
        assert body["timestamp"]["sec"] * 1_000_000_000 + body["timestamp"]["nsec"] == message.log_time
    (meta,) = list(reader.iter_metadata())
    assert meta.name == "narration" and meta.metadata["title"] == "ex1"


def test_json_keeps_the_provenance() -> None:
    doc = json.loads(render_transcript(segments(), "json", episode_start=START, title="ex1"))
    assert doc["title"] == "ex1" and doc["episode_start"] == START
    for item, seg in zip(doc["segments"], segments(), strict=True):
        assert item["text"] == seg.text
        assert item["record_ids"] == list(seg.record_ids)
        assert item["t_start_rel_s"] == pytest.approx(seg.t_start - START)
        assert item["highlight"]["hand"] == seg.highlight.hand
        assert item["highlight"]["objects"] == list(seg.highlight.objects)


def test_txt_and_md_have_every_sentence_with_its_time() -> None:
    txt = render_transcript(segments(), "txt", episode_start=START, title="ex1").decode()
    md = render_transcript(segments(), "md", episode_start=START, title="ex1").decode()
    assert md.startswith("# ex1\n")
    for seg in segments():
        assert seg.text in txt and seg.text in md
    assert "[00:00:04.000] I moved my right hand from the table center" in txt


# ------------------------------------------------------------------ the CLI


def fresh(records: list[Record]) -> list[Record]:
    """The records without ids (the memory gives them theirs)."""
    return [
        type(r)(**{f.name: getattr(r, f.name) for f in dataclasses.fields(r) if f.init and f.name != "id"})  # type: ignore[arg-type]
        for r in records
    ]


@pytest.fixture
def memory_path(tmp_path: Path) -> Path:
    path = tmp_path / "mem.sqlite"
    records, states = example1()
    with Memory.open(path) as mem:
        ingest_records(
            mem,
            EpisodeMeta("ex1", "pr2", "armar3", "", "", START, "UTC", "test"),
            fresh(records),
            objects=states,
        )
        ingest_records(
            mem, EpisodeMeta("ex2", "pr2", "armar3", "", "", T0 - 1, "UTC", "test"), fresh(example2())
        )
    return path


@pytest.mark.parametrize("fmt", FORMATS)
def test_cli_writes_the_same_bytes_as_query_transcript(memory_path: Path, tmp_path: Path, fmt: str) -> None:
    out = tmp_path / f"n.{fmt}"
    argv = [
        "narrate",
        "--memory",
        str(memory_path),
        "--episode",
        "ex1",
        "--semantic",
        "3",
        "--abstraction",
        "2",
    ]
    assert main([*argv, "--specificity", "2", "--format", fmt, "--out", str(out)]) == 0
    with Memory.open(memory_path, create=False) as mem:
        want = query_transcript(mem, NarrationQuery(Levels(3, 2, 2), episode_id="ex1"), fmt)
    assert out.read_bytes() == want
    if fmt == "txt":
        text = want.decode()
        assert "I moved my right hand from the table center to the table corner 1" in text


def test_cli_stdout_and_german(memory_path: Path, capsysbinary: pytest.CaptureFixture[bytes]) -> None:
    assert (
        main(["narrate", "--memory", str(memory_path), "--episode", "ex2", "--semantic", "2", "--lang", "de"])
        == 0
    )
    out = capsysbinary.readouterr().out.decode()
    assert "Ich fuhr von der Anrichte 2 zur Spüle. Das dauerte 1 Sekunde." in out
    assert "Erzählung zu Episode ex2 (semantisch 2, Abstraktion 2, Spezifität 2)" in out


def test_cli_says_so_for_an_empty_window_and_an_unknown_object(
    memory_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["narrate", "--memory", str(memory_path), "--from", "100", "--to", "200"]) == 2
    assert "no records in the queried window" in capsys.readouterr().err
    assert main(["narrate", "--memory", str(memory_path), "--object", "teapot"]) == 2
    err = capsys.readouterr().err
    assert "unknown object 'teapot'" in err and "vitaliscereal" in err
    assert main(["narrate", "--memory", str(memory_path), "--semantic", "5"]) == 2
    assert "semantic level must be an integer from 1 to 3" in capsys.readouterr().err


_TEXT = (
    st.text(
        alphabet=st.characters(
            whitelist_categories=("Lu", "Ll", "Nd", "Zs", "Po"), whitelist_characters="äöüß°/"
        ),
        min_size=1,
        max_size=60,
    )
    .map(lambda s: " ".join(s.split()))
    .filter(bool)
)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(_TEXT, st.floats(0, 3600), st.floats(0, 30)), min_size=1, max_size=8))
def test_any_segments_round_trip_through_every_parser(items: list[tuple[str, float, float]]) -> None:
    segs = sorted(
        (
            Segment(text, START + t0, START + t0 + dur, (i + 1,), Highlight(None, None, None, ()))
            for i, (text, t0, dur) in enumerate(items)
        ),
        key=lambda s: s.t_start,
    )
    texts = [s.text for s in segs]
    assert [
        s.content for s in srt.parse(render_transcript(segs, "srt", episode_start=START).decode())
    ] == texts
    vtt = webvtt.from_buffer(io.BytesIO(render_transcript(segs, "vtt", episode_start=START, title="t")))
    assert [c.text for c in vtt] == texts
    reader = make_reader(io.BytesIO(render_transcript(segs, "mcap", episode_start=START)))
    assert [json.loads(m.data)["message"] for _, _, m in reader.iter_messages()] == texts
    doc = json.loads(render_transcript(segs, "json", episode_start=START))
    assert [d["text"] for d in doc["segments"]] == texts
