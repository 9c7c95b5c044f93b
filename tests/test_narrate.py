"""The narrator: the paper's examples, the verbalization space's properties, templates, queries."""

from __future__ import annotations

import math
import re
import shutil
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from narration_examples import EXAMPLE1_TEXT, EXAMPLE2_TEXT, T0, example1, example2
from synthetic_story import synthetic_story

from review_app.episode.model import EpisodeMeta, ObjectState
from review_app.errors import DataFileError, QueryError, TemplateError, UnknownNameError
from review_app.memory import Memory, ingest_episode, ingest_records, object_links
from review_app.memory.records import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record
from review_app.narrate import (
    Levels,
    NarrationQuery,
    Segment,
    available_languages,
    format_number,
    load_task_rules,
    narrate_query,
    narrate_records,
)
from review_app.paths import data_dir
from review_app.world import Kitchen, ObjectMap, load_kitchen, nearest_facility, nearest_mark, words_of

ALL_LEVELS = [Levels(e, a, s) for e in (1, 2, 3) for a in (1, 2, 3) for s in (1, 2, 3)]
NUMBER = r"(-?[\d,]+(?:\.\d+)?)"


@cache
def kitchen() -> Kitchen:
    return load_kitchen("armar3")


@cache
def story() -> tuple[list[Record], list[ObjectState]]:
    return synthetic_story(kitchen(), n_cycles=12, seed=3)


def narrate(records: list[Record], levels: Levels, **kw: object) -> list[Segment]:
    return narrate_records(records, kitchen(), levels, object_states=story()[1], **kw)  # type: ignore[arg-type]


def words(segments: list[Segment]) -> int:
    return sum(len(s.text.split()) for s in segments)


def num(text: str) -> float:
    return float(text.replace(",", ""))


def close(shown: str, value: float) -> bool:
    """Whether ``shown`` is ``value`` rounded the way format_number rounds it."""
    return shown == format_number(value) or abs(num(shown) - value) <= 0.006 * max(1.0, abs(value))


# ------------------------------------------------------------------ the paper's examples


def test_levels_are_validated_with_the_valid_range() -> None:
    with pytest.raises(QueryError, match=r"abstraction level must be an integer from 1 to 3, got 4"):
        Levels(2, 4, 1)
    with pytest.raises(QueryError, match="semantic level"):
        Levels(0, 1, 1)
    with pytest.raises(QueryError, match="specificity level"):
        Levels(1, 1, True)  # type: ignore[arg-type]
    with pytest.raises(QueryError, match="got 2.5"):
        Levels(2.5, 1, 1)  # type: ignore[arg-type]
    # a slider's 2.0 or a numpy integer is a level
    assert Levels(2.0, np.int64(3), 1) == Levels(2, 3, 1)  # type: ignore[arg-type]


def test_example_1_natural_and_detailed() -> None:
    records, states = example1()
    segs = narrate_records(records, kitchen(), Levels(3, 2, 2), object_states=states)
    assert [s.text for s in segs] == EXAMPLE1_TEXT
    assert [s.record_ids for s in segs] == [(r.id,) for r in records]


def test_example_2_concise_with_right_plurals() -> None:
    segs = narrate_records(example2(), kitchen(), Levels(2, 2, 2))
    assert [s.text for s in segs] == EXAMPLE2_TEXT
    assert not any("1 seconds" in s.text for s in segs)
    # the highlights say what the app lights up
    move, grasp = segs[0].highlight, segs[1].highlight
    assert move.base_span == (T0, T0 + 1) and move.hand is None
    assert grasp.hand == "right" and grasp.tcp_span == (T0 + 1, T0 + 5) and grasp.objects == ("greencup",)


def test_e1_infers_the_task_from_the_actions() -> None:
    (seg,) = narrate_records(example2(), kitchen(), Levels(1, 2, 2))
    assert seg.text == "I brought the green cup from the sink to placesetting1."
    assert seg.record_ids == (11, 12, 13, 14)
    assert seg.highlight.objects == ("greencup",)
    roles = ("agent", "hand", "location", "object")
    cereal = [
        ActionRecord("move", ("r", "controltable", "sideboard"), ("agent", "from", "to"), T0, T0 + 2, id=1),
        ActionRecord("grasp", ("r", "right", "sideboard", "vitaliscereal"), roles, T0 + 2, T0 + 5, id=2),
        ActionRecord(
            "move", ("r", "sideboard", "controltable"), ("agent", "from", "to"), T0 + 5, T0 + 7, id=3
        ),
        ActionRecord(
            "put-down", ("r", "right", "controltable", "vitaliscereal"), roles, T0 + 7, T0 + 9, id=4
        ),
        ActionRecord("move", ("r", "controltable", "sink"), ("agent", "from", "to"), T0 + 9, T0 + 12, id=5),
        ActionRecord("open", ("r", "left", "fridge"), ("agent", "hand", "location"), T0 + 12, T0 + 14, id=6),
    ]
    texts = [s.text for s in narrate_records(cereal, kitchen(), Levels(1, 1, 1))]
    assert texts == [
        "I brought the cereal from the sideboard to the control table.",
        "I opened the fridge.",
    ]


def test_task_rules_file_is_valid_and_every_task_has_templates() -> None:
    rules = load_task_rules()
    assert {"bring", "fetch", "go", "pour"} <= {r.task for r in rules}
    for lang in available_languages():
        for task in {r.task for r in rules} | {"default"}:
            assert (data_dir("templates") / lang / "task" / f"{task}.j2").is_file(), (lang, task)


def test_a_failed_step_is_told_as_failed() -> None:
    failed = ActionRecord(
        "grasp",
        ("r", "right", "sink", "greencup"),
        ("agent", "hand", "location", "object"),
        T0,
        T0 + 3,
        "failure",
    )
    (seg,) = narrate_records([failed], kitchen(), Levels(2, 1, 1))
    assert seg.text.startswith("I tried to pick up the green cup") and "failed" in seg.text


# ------------------------------------------------------------------ numbers and landmarks


def test_numbers_in_sentences_agree_with_the_records() -> None:
    records, _ = story()
    by_id = {r.id: r for r in records}
    checked = 0
    for seg in narrate(records, Levels(3, 1, 3)):
        (rid,) = seg.record_ids  # S=3: no aggregation
        r = by_id[rid]
        if isinstance(r, PlatformRecord):
            # the path driven, the speed over the time driving, the net turn; a record without them
            # (this story's are made by hand, as stored before schema 4): straight distance, shortest turn
            straight = math.dist(r.pose_start[:2], r.pose_stop[:2])
            dist = straight if r.path_m is None else r.path_m
            dur = r.t_stop - r.t_start
            moving = dur if r.moving_s is None else r.moving_s
            shortest = (r.pose_stop[2] - r.pose_start[2] + math.pi) % (2 * math.pi) - math.pi
            m = re.search(rf"a total of {NUMBER} (metres?|mm) with a speed of {NUMBER} (m/s|mm/s)", seg.text)
            if m is None:  # a turn on the spot
                assert "on the spot" in seg.text and dist < 0.005, seg.text
            else:
                # under 0.1 m (m/s) said in millimetres (mm/s)
                assert (m.group(2) == "mm") == (dist < 0.1) and (m.group(4) == "mm/s") == (
                    dist / moving < 0.1
                )
                in_mm = [1000 if "mm" in m.group(k) else 1 for k in (2, 4)]
                assert close(m.group(1), dist * in_mm[0]) and close(m.group(3), dist / moving * in_mm[1]), (
                    seg.text
                )
            turn = abs(math.degrees(shortest if r.turn_rad is None else r.turn_rad))
            rm = re.search(
                rf"(?:rotated|turned) {NUMBER} degrees? to the (left|right) (?:on the spot )?with a speed of {NUMBER} degrees?/s",
                seg.text,
            )
            if rm:
                assert close(rm.group(1), turn) and close(rm.group(3), turn / dur), seg.text
            else:
                assert "without turning" in seg.text and turn < 1e-6
            assert close(re.search(rf"which took {NUMBER} seconds?", seg.text).group(1), dur)  # type: ignore[union-attr]
            coords = re.findall(rf"\({NUMBER} m, {NUMBER} m\)", seg.text)
            shown = [num(v) for c in coords for v in c]
            assert shown == pytest.approx([*r.pose_start[:2], *r.pose_stop[:2]], abs=0.006), seg.text
            checked += 1
        elif isinstance(r, EndEffectorRecord):
            m = re.search(rf"for a total of {NUMBER} mm with a speed of {NUMBER} mm/s", seg.text)
            assert m, seg.text
            straight = 1000 * math.dist(r.position_start_world, r.position_stop_world)
            dist = straight if r.path_m is None else 1000 * r.path_m  # the path, where the record has it
            dur = r.t_stop - r.t_start
            assert close(m.group(1), dist) and close(m.group(2), dist / dur), seg.text
            assert close(re.search(rf"It took {NUMBER} seconds?", seg.text).group(1), dur)  # type: ignore[union-attr]
            checked += 1
    assert checked > 50


def test_aggregated_numbers_are_sums_of_the_records() -> None:
    records, _ = story()
    by_id = {r.id: r for r in records}
    merged = [s for s in narrate(records, Levels(3, 2, 2)) if len(s.record_ids) > 1]
    assert merged, "the story has runs of similar hand moves"
    for seg in merged:
        recs = [by_id[i] for i in seg.record_ids]
        assert len({r.type for r in recs}) == 1
        # what the robot did: records with no pause between them are one move, not several
        moves = 1 + sum(int(b.t_start - a.t_stop > 0.3) for a, b in zip(recs, recs[1:], strict=False))
        if moves == 1:
            assert not re.search(r"twice|times", seg.text), seg.text
        else:
            count_word = {2: "twice", 3: "three times", 4: "four times", 5: "five times"}[moves]
            assert count_word in seg.text, seg.text
        if isinstance(recs[0], EndEffectorRecord):
            total = sum(
                1000
                * (math.dist(r.position_start_world, r.position_stop_world) if r.path_m is None else r.path_m)  # type: ignore[union-attr]
                for r in recs
            )
            dur = recs[-1].t_stop - recs[0].t_start
            m = re.search(
                rf"(?:{NUMBER} mm in all|for a total of {NUMBER} mm) with a speed of {NUMBER} mm/s", seg.text
            )
            assert m and close(m.group(1) or m.group(2), total) and close(m.group(3), total / dur), seg.text
        assert seg.t_start == recs[0].t_start and seg.t_stop == max(r.t_stop for r in recs)


def test_landmarks_named_are_the_nearest() -> None:
    records, states = story()
    by_id = {r.id: r for r in records}
    objmap = ObjectMap(kitchen(), states)
    checked = 0
    for seg in narrate(records, Levels(3, 2, 3)):
        r = by_id[seg.record_ids[0]]
        if isinstance(r, PlatformRecord):
            a, b = nearest_facility(kitchen(), np.array([r.pose_start[:2], r.pose_stop[:2]]))
            said = re.findall(
                r"(?:vicinity of|nearest to|moved around) ((?:the )?[a-z0-9 ]+?)(?= and|,|\.)", seg.text
            )
            said = [s.removeprefix("the ").replace("control table", "controltable") for s in said]
            if len(said) == 1:  # "I moved around X": one place, near
                assert a.name == b.name == said[0] and a.near, seg.text
            else:
                assert said == [a.name, b.name], seg.text
                assert ("nearest to" in seg.text) == (not (a.near and b.near)), seg.text
            checked += 1
        elif isinstance(r, EndEffectorRecord):
            inst = objmap.at(objmap.version_time(int(objmap.version(np.array([r.t_start]))[0])))
            a, b = nearest_mark(
                kitchen(), np.array([r.position_start_world, r.position_stop_world]), objects=inst
            )
            # an object by its kind, a mark as its words (templates/en/lang.toml [unlisted_names])
            unlisted = r"[a-z]+(?:[A-Z][a-z]*)*[0-9]*"
            display = {
                n: f"the {kitchen().objects[n].kind}"
                if n in kitchen().objects
                else f"the {words_of(n)}"
                if re.fullmatch(unlisted, n)
                else n
                for n in (a.name, b.name)
            }
            display = {
                n: {"vitaliscereal": "the cereal", "greencup": "the green cup", "redcup": "the red cup"}.get(
                    n, d
                )
                for n, d in display.items()
            }
            for lm in (a, b):
                if lm.near:
                    assert display[lm.name] in seg.text, (seg.text, lm)
            checked += 1
    assert checked > 50


# ------------------------------------------------------------------ the verbalization space


def test_higher_specificity_gives_more_words() -> None:
    records, _ = story()
    for a in (1, 2, 3):
        counts = [words(narrate(records, Levels(3, a, s))) for s in (1, 2, 3)]
        assert counts[0] < counts[1] < counts[2], (a, counts)


def test_higher_semantic_level_gives_more_detail() -> None:
    records, _ = story()
    e1, e2, e3 = (narrate(records, Levels(e, 2, 2)) for e in (1, 2, 3))
    assert len(e1) < len(e2) < len(e3)
    assert words(e1) < words(e2) < words(e3)


def test_abstraction_1_has_coordinates_and_3_has_none() -> None:
    records, _ = story()
    coords = re.compile(r"\(-?\d[\d.,]*(?: m)?[,;] -?\d")
    for s in (1, 2, 3):
        a1 = narrate(records, Levels(3, 1, s))
        a3 = narrate(records, Levels(3, 3, s))
        moves = [seg for seg in a1 if "moved" in seg.text]
        assert moves and all(coords.search(seg.text) for seg in moves)
        assert not any(coords.search(seg.text) or re.search(r"\d+ mm\)", seg.text) for seg in a3)
        assert any(w in " ".join(seg.text for seg in a3) for w in ("leftwards", "upwards", "forwards"))


@pytest.mark.parametrize("rtype", ["platform", "endEffector", "grasp", "release", "action"])
def test_every_level_narrates_every_record_type(rtype: str) -> None:
    records, _ = story()
    only = [r for r in records if r.type == rtype]
    for lang in ("en", "de"):
        for levels in ALL_LEVELS:
            segs = narrate(only, levels, lang=lang)
            assert segs and all(s.text for s in segs), (rtype, levels, lang)


def test_every_segment_lies_around_its_records_and_segments_are_ordered() -> None:
    records, _ = story()
    by_id = {r.id: r for r in records}
    for levels in ALL_LEVELS:
        segs = narrate(records, levels)
        assert [s.t_start for s in segs] == sorted(s.t_start for s in segs)
        for seg in segs:
            assert seg.record_ids
            for rid in seg.record_ids:
                r = by_id[rid]
                assert seg.t_start <= r.t_start <= r.t_stop <= seg.t_stop
            h = seg.highlight
            for span in (h.base_span, h.tcp_span):
                if span is not None:
                    assert seg.t_start <= span[0] <= span[1] <= seg.t_stop


@settings(max_examples=25, deadline=None)
@given(st.floats(0, 200), st.floats(1, 120), st.sampled_from(ALL_LEVELS))
def test_any_window_gives_ordered_traceable_segments(offset: float, length: float, levels: Levels) -> None:
    records, _ = story()
    t0 = records[0].t_start + offset
    window = [r for r in records if r.t_stop >= t0 and r.t_start <= t0 + length]
    segs = narrate(window, levels)
    ids = {r.id for r in window}
    assert all(set(s.record_ids) <= ids for s in segs)
    assert [s.t_start for s in segs] == sorted(s.t_start for s in segs)
    if levels.semantic == 3:  # every primitive is told, once
        told = [i for s in segs for i in s.record_ids]
        assert sorted(told) == sorted(r.id for r in window if r.type != "action")


def test_object_filter_keeps_only_that_objects_story() -> None:
    records, _ = story()
    by_id = {r.id: r for r in records}
    for name in ("milk", "plate", "sponge"):
        story_ids = {records[k].id for k, obj, _ in object_links(records) if obj == name}
        for levels in (Levels(3, 2, 2), Levels(3, 3, 3), Levels(2, 2, 2), Levels(1, 2, 2)):
            segs = narrate(records, levels, objects=(name,))
            if not story_ids:
                continue
            assert segs, (name, levels)
            for seg in segs:
                assert set(seg.record_ids) <= story_ids, (name, seg.text)
                for rid in seg.record_ids:
                    r = by_id[rid]
                    if isinstance(r, GraspRecord):
                        assert r.object == name
                    if isinstance(r, ActionRecord):
                        assert name in r.parameters
            if levels.semantic <= 2:
                others = [o for o in kitchen().objects if o != name]
                assert not any(f" {o}" in s.text for s in segs for o in others)


def test_unknown_object_lists_the_known_ones() -> None:
    records, _ = story()
    with pytest.raises(UnknownNameError, match=r"unknown object 'teapot'; known objects: .*milk"):
        narrate(records, Levels(3, 2, 2), objects=("teapot",))


# ------------------------------------------------------------------ templates and languages


def test_german_needs_no_code() -> None:
    texts = [s.text for s in narrate_records(example2(), kitchen(), Levels(2, 2, 2), lang="de")]
    assert texts[0] == "Ich fuhr von der Anrichte 2 zur Spüle. Das dauerte 1 Sekunde."  # zu der -> zur
    assert (
        texts[1]
        == "Ich hob die grüne Tasse mit meiner rechten Hand von der Spüle auf. Das dauerte 4 Sekunden."
    )
    records, states = example1()
    de = [
        s.text for s in narrate_records(records, kitchen(), Levels(3, 2, 2), object_states=states, lang="de")
    ]
    assert "insgesamt 44,3 mm mit 8,87 mm/s" in de[0]
    assert "1,56 Meter" in de[4] and "137 Grad nach rechts" in de[4]
    (task,) = narrate_records(example2(), kitchen(), Levels(1, 1, 1), lang="de")
    assert task.text == "Ich brachte die grüne Tasse von der Spüle zum Gedeck 1."


def test_unknown_language_lists_the_known_ones() -> None:
    assert {"en", "de"} <= set(available_languages())
    with pytest.raises(UnknownNameError, match=r"unknown language 'xx'; known languages: de, en"):
        narrate_records(example2(), kitchen(), Levels(2, 1, 1), lang="xx")


@pytest.fixture(autouse=True)
def _reload_at_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """Tests edit template files: let the narrator notice at once."""
    import review_app.narrate.language as language_module

    monkeypatch.setattr(language_module, "RELOAD_CHECK_S", 0.0)


def _copy_templates(tmp_path: Path) -> Path:
    root = tmp_path / "templates"
    shutil.copytree(data_dir("templates") / "en", root / "en")
    return root


def test_unknown_slot_is_an_error_naming_template_and_slot(tmp_path: Path) -> None:
    root = _copy_templates(tmp_path)
    path = root / "en" / "action" / "move.j2"
    path.write_text(path.read_text() + " {{ speed_of_light }}")
    with pytest.raises(
        TemplateError, match=r"move\.j2: unknown slot 'speed_of_light'; slots of this template: .*to_place"
    ):
        narrate_records(example2(), kitchen(), Levels(2, 1, 1), templates_dir=root)


def test_unknown_slot_in_an_included_template_names_that_file(tmp_path: Path) -> None:
    root = _copy_templates(tmp_path)
    path = root / "en" / "platform" / "_specificity.j2"
    path.write_text(path.read_text().replace("distance_m", "distance_km", 1))
    records, states = example1()
    with pytest.raises(TemplateError, match=r"_specificity\.j2: unknown slot 'distance_km'"):
        narrate_records(records, kitchen(), Levels(3, 2, 2), templates_dir=root)


def test_missing_template_and_missing_word_are_errors(tmp_path: Path) -> None:
    root = _copy_templates(tmp_path)
    (root / "en" / "platform" / "a3.j2").unlink()
    records, _ = example1()
    with pytest.raises(TemplateError, match=r"platform/a3\.j2 is missing"):
        narrate_records(records, kitchen(), Levels(3, 3, 1), templates_dir=root)
    lang = root / "en" / "lang.toml"
    lang.write_text(lang.read_text().replace('upwards = "upwards"\n', ""))
    tcp = [r for r in records if isinstance(r, EndEffectorRecord)]
    up = EndEffectorRecord(
        "sideboard", "right", (4, 7, 1), (0.5, 0, 0.2), (4, 7, 1.2), (0.5, 0, 0.4), T0, T0 + 1, id=9
    )
    with pytest.raises(TemplateError, match=r"lang\.toml: no word for 'upwards'"):
        narrate_records([*tcp, up], kitchen(), Levels(3, 3, 2), templates_dir=root)


def test_unfilled_slot_is_an_error_naming_template_and_slot() -> None:
    from review_app.narrate.language import _PLATFORM_SLOTS, _language

    lang = _language("en", None)
    with pytest.raises(TemplateError, match=r"platform/a1\.j2: slot 'count' is not filled"):
        lang.render("platform/a1.j2", _PLATFORM_SLOTS, {"specificity": 1})


def test_templates_are_sandboxed(tmp_path: Path) -> None:
    root = _copy_templates(tmp_path)
    path = root / "en" / "action" / "move.j2"
    path.write_text("{{ params.__class__.__mro__ }}")
    with pytest.raises(TemplateError):
        narrate_records(example2(), kitchen(), Levels(2, 1, 1), templates_dir=root)


def test_number_formatting() -> None:
    assert [format_number(v) for v in (1.0, 0.999, 1.5, 12.34, 123.4, 44.345375, 0.0)] == [
        "1",
        "1",
        "1.5",
        "12.3",
        "123",
        "44.3",
        "0",
    ]
    assert format_number(1234.5, decimal_point=",", thousands_separator=".") == "1.234"
    assert format_number(1.56, decimal_point=",", thousands_separator=".") == "1,56"
    assert format_number(float("nan")) == "?"


# ------------------------------------------------------------------ Algorithm 1 over the memory


@pytest.fixture
def memory(tmp_path: Path):  # type: ignore[no-untyped-def]
    records, states = story()
    with Memory.open(tmp_path / "mem.sqlite") as mem:
        meta = EpisodeMeta(
            "story", "pr2", "armar3", "", "pick and place", records[0].t_start, "UTC", "synthetic"
        )
        ingest_records(mem, meta, [type(r)(**_init_fields(r)) for r in records], objects=states)
        yield mem


def _init_fields(r: Record) -> dict[str, object]:
    import dataclasses

    return {f.name: getattr(r, f.name) for f in dataclasses.fields(r) if f.init and f.name != "id"}


def test_narrate_query_matches_narrate_records(memory: Memory) -> None:
    records, states = story()
    t0 = records[0].t_start + 30
    for levels in (Levels(3, 2, 2), Levels(3, 1, 3), Levels(2, 2, 2), Levels(1, 3, 1)):
        q = NarrationQuery(levels, t_from=t0, t_to=t0 + 120)
        got = narrate_query(memory, q)
        stored = memory.query(t_from=t0, t_to=t0 + 120)
        want = narrate_records(
            [r for r in stored if (r.type == "action") == (levels.semantic <= 2)],
            kitchen(),
            levels,
            object_states=memory.object_states(episode_id="story"),
        )
        assert [s.text for s in got] == [s.text for s in want]
        assert all(set(s.record_ids) <= {r.id for r in stored} for s in got)


def test_narrate_query_leaves_the_garbage_collector_as_it_found_it(memory: Memory) -> None:
    # narrate_query pauses the cyclic collector while it runs (speed); afterwards it is as it was,
    # after a narration, after a refused query, and when the caller had it off
    import gc

    records, _ = story()
    q = NarrationQuery(Levels(2, 2, 2), t_from=records[0].t_start, t_to=records[0].t_start + 60)
    assert gc.isenabled()
    assert narrate_query(memory, q)
    assert gc.isenabled()
    with pytest.raises(UnknownNameError, match="unknown object 'unicorn'"):
        narrate_query(memory, NarrationQuery(Levels(2, 2, 2), objects=("unicorn",)))
    assert gc.isenabled()
    gc.disable()
    try:
        assert narrate_query(memory, q)
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_narrate_query_by_episode_day_and_object(memory: Memory) -> None:
    import datetime as dt

    day = dt.datetime.fromtimestamp(story()[0][0].t_start, dt.UTC).date()
    by_day = narrate_query(memory, NarrationQuery(Levels(2, 1, 1), day=day))
    by_episode = narrate_query(memory, NarrationQuery(Levels(2, 1, 1), episode_id="story"))
    assert [s.text for s in by_day] == [s.text for s in by_episode] and by_day
    milk = narrate_query(memory, NarrationQuery(Levels(3, 2, 2), episode_id="story", objects=("milk",)))
    assert milk and all(
        "milk" in s.highlight.objects or s.highlight.base_span or s.highlight.hand for s in milk
    )
    assert any("milk" in s.text for s in milk)


def test_empty_window_and_unknown_object_say_so(memory: Memory) -> None:
    with pytest.raises(QueryError, match="no records in the queried window"):
        narrate_query(memory, NarrationQuery(Levels(3, 2, 2), t_from=1.0, t_to=2.0))
    with pytest.raises(UnknownNameError, match=r"unknown object 'teapot'; known objects: .*milk"):
        narrate_query(memory, NarrationQuery(Levels(3, 2, 2), objects=("teapot",)))
    with pytest.raises(QueryError, match="before it starts"):
        narrate_query(memory, NarrationQuery(Levels(3, 2, 2), t_from=5.0, t_to=1.0))


def test_a_log_without_plan_is_told_at_every_level(tmp_path: Path) -> None:
    records, states = story()
    primitives = [r for r in records if r.type != "action"]
    e2 = narrate(primitives, Levels(2, 2, 2))
    assert any(s.text.startswith("I picked up") for s in e2)
    assert any(s.text.startswith("I moved from") for s in e2)
    e1 = narrate(primitives, Levels(1, 2, 2))
    assert any(s.text.startswith("I brought") for s in e1)


def test_editing_a_template_changes_the_narration(tmp_path: Path) -> None:
    root = _copy_templates(tmp_path)
    before = narrate_records(example2(), kitchen(), Levels(2, 1, 1), templates_dir=root)[0].text
    (root / "en" / "action" / "move.j2").write_text(
        'I drove to {{ name(to_place) }} in {{ qty(duration_s, "second") }}.'
    )
    after = narrate_records(example2(), kitchen(), Levels(2, 1, 1), templates_dir=root)[0].text
    assert before == EXAMPLE2_TEXT[0] and after == "I drove to the sink in 1 second."


def test_benchmark_smoke() -> None:
    from benchmarks import BENCH_MODULES
    from benchmarks.narrate_speed import run

    assert "narrate_speed" in BENCH_MODULES
    figures = run(quick=True)
    assert figures["segments_in_day_E2"] > 0 and figures["query_narrate_10min_E3A2S2_ms"] > 0
    assert figures["budget_query_narrate_10min_ms"] == 50.0


# ------------------------------------------------------------------ end to end: simulator -> memory -> narration


@pytest.fixture(scope="module")
def simulated(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    from review_app.simulate.run import simulate

    episode = simulate("pick_and_place")
    path = tmp_path_factory.mktemp("sim") / "mem.sqlite"
    with Memory.open(path) as mem:
        ingest_episode(mem, episode)
        yield episode, mem


def test_simulated_pick_and_place_is_told_at_every_level(simulated) -> None:  # type: ignore[no-untyped-def]
    episode, mem = simulated
    eid = episode.meta.episode_id
    e1 = narrate_query(mem, NarrationQuery(Levels(1, 2, 2), episode_id=eid))
    assert e1[0].text == "I brought the cereal from the sideboard to the control table."
    e2 = [s.text for s in narrate_query(mem, NarrationQuery(Levels(2, 2, 2), episode_id=eid))]
    assert e2[0].startswith("I picked up the cereal from the sideboard with my right hand.")
    assert any(
        t.startswith("I moved from the sideboard to the control table carrying the cereal.") for t in e2
    )
    e3 = [s.text for s in narrate_query(mem, NarrationQuery(Levels(3, 2, 2), episode_id=eid))]
    assert any(t.startswith("I grasped the cereal at the sideboard") for t in e3)
    assert any(t.startswith("I released the cereal at the control table") for t in e3)


def test_simulated_numbers_agree_with_the_raw_trajectory(simulated) -> None:  # type: ignore[no-untyped-def]
    episode, mem = simulated
    eid = episode.meta.episode_id
    segs = narrate_query(mem, NarrationQuery(Levels(3, 1, 3), episode_id=eid))
    by_id = {r.id: r for r in mem.query(episode_id=eid)}
    t, poses = episode.t, episode.base_poses
    checked = 0
    for seg in segs:
        r = by_id[seg.record_ids[0]]
        if not isinstance(r, PlatformRecord):
            continue
        i0, i1 = (int(np.argmin(np.abs(t - x))) for x in (r.t_start, r.t_stop))
        step = np.hypot(*np.diff(poses[i0 : i1 + 1, :2], axis=0).T)
        dist = float(np.sum(step))  # the path driven
        turn = abs(math.degrees(math.remainder(poses[i1, 2] - poses[i0, 2], math.tau)))
        dt = np.diff(t[i0 : i1 + 1])
        driving = float(np.sum(dt[step > 0.01 * dt]))  # time spent driving, not turning on the spot
        m = re.search(rf"a total of {NUMBER} (metres?|mm) with a speed of {NUMBER} (m/s|mm/s)", seg.text)
        if m is None:  # a turn on the spot
            assert "on the spot" in seg.text and dist < 0.01, seg.text
        else:
            shown = [num(m.group(k)) / (1000 if "mm" in m.group(k + 1) else 1) for k in (1, 3)]
            assert shown[0] == pytest.approx(dist, abs=0.01), seg.text
            assert shown[1] == pytest.approx(dist / driving, abs=0.01), seg.text
        rm = re.search(rf"(?:rotated|turned) {NUMBER} degrees?", seg.text)
        assert (num(rm.group(1)) if rm else 0.0) == pytest.approx(turn, abs=0.6), seg.text
        checked += 1
    assert checked >= 3


def test_a_turn_on_the_spot_and_unlisted_names() -> None:
    turn = PlatformRecord((3.4, 7.0, 0.0), (3.4, 7.0, math.radians(90)), T0, T0 + 2, id=1)
    (seg,) = narrate_records([turn], kitchen(), Levels(3, 2, 2))
    assert seg.text == (
        "I moved around the sideboard. I turned 90 degrees to the left on the spot "
        "with a speed of 45 degrees/s, which took 2 seconds."
    )
    larder = ActionRecord("open", ("r", "left", "larder"), ("agent", "hand", "location"), T0, T0 + 1)
    marked = ActionRecord("open", ("r", "left", "sideboard2"), ("agent", "hand", "location"), T0 + 2, T0 + 3)
    texts = [s.text for s in narrate_records([larder, marked], kitchen(), Levels(2, 1, 1))]
    assert texts == [
        "I opened the larder with my left hand. It took 1 second.",
        "I opened sideboard2 with my left hand. It took 1 second.",
    ]


def test_sentences_are_separated_at_every_level_and_language():
    """No template joins two sentences without a space ("...m).I moved")."""
    import itertools
    import re

    from review_app.memory.segment import segment_episode
    from review_app.narrate import Levels, narrate_records
    from review_app.robot.model import load_robot
    from review_app.simulate.run import simulate
    from review_app.world.kitchen import load_kitchen

    robot, kitchen = load_robot(), load_kitchen("armar3")
    episode = simulate("pick_and_place", seed=0)
    records = segment_episode(episode, robot, kitchen)
    for lang, e, a, s in itertools.product(("en", "de"), (1, 2, 3), (1, 2, 3), (1, 2, 3)):
        for seg in narrate_records(
            records, kitchen, Levels(e, a, s), lang=lang, object_states=episode.objects
        ):
            assert not re.search(r"[.;!?][A-ZÄÖÜ]", seg.text), (lang, e, a, s, seg.text)


def test_a_short_move_is_said_in_millimetres() -> None:
    # 0.0455 m was "0.05 metres": under 0.1 m (or 0.1 m/s) the language's [smaller_units] says mm
    short = PlatformRecord(
        (3.4, 7.0, 0.0), (3.4455, 7.0, 0.0), T0, T0 + 1.0, id=1, path_m=0.0455, moving_s=0.7, turn_rad=0.0
    )
    (en,) = narrate_records([short], kitchen(), Levels(3, 1, 2))
    assert en.text.endswith(
        "I moved a total of 45.5 mm with a speed of 65 mm/s without turning, which took 1 second."
    ), en.text
    (de,) = narrate_records([short], kitchen(), Levels(3, 1, 2), lang="de")
    assert "45,5 mm" in de.text and "65 mm/s" in de.text, de.text
    longer = PlatformRecord((3.4, 7.0, 0.0), (3.6, 7.0, 0.0), T0, T0 + 1.0, id=2, path_m=0.2, moving_s=1.0)
    (seg,) = narrate_records([longer], kitchen(), Levels(3, 1, 2))
    assert "a total of 0.2 metres with a speed of 0.2 m/s" in seg.text, seg.text


def test_a_bad_smaller_units_table_is_refused_with_its_place(tmp_path: Path) -> None:
    shutil.copytree(data_dir("templates"), tmp_path / "templates")
    lang = tmp_path / "templates" / "en" / "lang.toml"
    lang.write_text(lang.read_text().replace('metre = { unit = "mm"', 'metre = { unit = "furlong"'))
    short = PlatformRecord((3.4, 7.0, 0.0), (3.4455, 7.0, 0.0), T0, T0 + 1.0, id=1)
    with pytest.raises(
        DataFileError, match=r"\[smaller_units\] metre: 'metre' and 'furlong' must both be in \[units\]"
    ):
        narrate_records([short], kitchen(), Levels(3, 1, 2), templates_dir=tmp_path / "templates")


# ------------------------------------------------------------------ a window where nothing happened


def test_an_idle_window_says_the_robot_stayed_where_it_was(tmp_path: Path) -> None:
    move = PlatformRecord(
        (0.5, 5.0, 0.0), (3.4, 7.0, 0.0), T0, T0 + 10.0, path_m=3.5, moving_s=9.0, turn_rad=0.0
    )
    with Memory.open(tmp_path / "mem.sqlite") as mem:
        meta = EpisodeMeta("idle", "armar3", "armar3", "", "wait", T0, "UTC", "synthetic")
        ingest_records(mem, meta, [move], t_start=T0, t_stop=T0 + 40.0)
        # after the drive to the sideboard, 16 s in which nothing was recorded: no error, a stay
        (en,) = narrate_query(mem, NarrationQuery(Levels(3, 2, 2), t_from=T0 + 20.0, t_to=T0 + 36.0))
        assert en.text == "I stayed at the sideboard for 16 seconds; I did not move my arms."
        assert (en.t_start, en.t_stop) == (T0 + 20.0, T0 + 36.0)
        (de,) = narrate_query(
            mem, NarrationQuery(Levels(2, 2, 2), t_from=T0 + 20.0, t_to=T0 + 36.0), lang="de"
        )
        assert de.text.startswith("Ich blieb bei ") and de.text.endswith(
            "16 Sekunden lang; meine Arme bewegte ich nicht."
        ), de.text
        # a window outside every episode still says there is nothing to narrate
        with pytest.raises(QueryError, match=r"no records in the queried window .*nothing to narrate"):
            narrate_query(mem, NarrationQuery(Levels(3, 2, 2), t_from=T0 + 100.0, t_to=T0 + 120.0))


def test_the_idle_real_pr2_bag_is_narrated_as_a_stay_with_exit_code_0(tmp_path: Path) -> None:
    # the real PR2's 13.4 s bag: the arms barely move and the base stands, so there is no record;
    # `narrate` said "no records in the queried window; nothing to narrate" and failed
    import subprocess
    import sys

    def cli(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "review_app.cli", *args], capture_output=True, text=True, timeout=300
        )

    data = Path(__file__).resolve().parent / "data"
    mcap, mem = tmp_path / "pr2.mcap", tmp_path / "mem.sqlite"
    robot = str(data / "pr1012_jsk.urdf")
    out = cli("import", str(data / "pr2_pr1012_sensors.bag"), "--out", str(mcap), "--quiet", "--robot", robot)
    assert out.returncode == 0, out.stderr
    assert cli("ingest", str(mcap), "--memory", str(mem)).returncode == 0
    told = cli("narrate", "--memory", str(mem))
    assert told.returncode == 0, told.stderr
    assert told.stdout.strip().endswith("I stayed where I was for 13.4 seconds; I did not move my arms.")
    german = cli("narrate", "--memory", str(mem), "--lang", "de")
    assert german.returncode == 0, german.stderr
    assert german.stdout.strip().endswith(
        "Ich blieb, wo ich war, 13,4 Sekunden lang; meine Arme bewegte ich nicht."
    )


def test_table_1_says_the_object_characteristic_at_a2_s2_only() -> None:
    """Table I: at A = 2, S = 2 the hand sentence adds the held object's characteristic; A = 1, S = 2 does not."""
    records, states = example1()
    a2s2 = [s.text for s in narrate_records(records, kitchen(), Levels(3, 2, 2), object_states=states)]
    assert a2s2[3].endswith("19.8 mm/s. I was holding the cereal (chocolate flavour).")
    assert "holding" not in a2s2[0]  # nothing in the hand before the grasp
    a1s2 = [s.text for s in narrate_records(records, kitchen(), Levels(3, 1, 2), object_states=states)]
    assert not any("chocolate" in t for t in a1s2)
    de = [
        s.text for s in narrate_records(records, kitchen(), Levels(3, 2, 2), object_states=states, lang="de")
    ]
    assert de[3].endswith("Ich hielt das Müsli (mit Schokoladengeschmack).")


def test_pour_wipe_and_stir_told_alone_name_what_and_with_what() -> None:
    """A window holding only the pour, wipe or stir (no grasp of the tool) is still one task sentence."""
    from review_app.narrate.content import _Step
    from review_app.narrate.language import _language
    from review_app.narrate.narrator import _render
    from review_app.narrate.tasks import _rules, _task_items
    from review_app.world import ObjectMap

    def step(name: str, **params: str) -> _Step:
        return _Step(name, {"agent": "armar3", "hand": "right", **params}, T0, T0 + 2, [1])

    lang = _language("en", None)
    objects = ObjectMap(kitchen(), None)
    cases = {
        "I poured the milk into the bowl.": step("pour", location="sideboard", object="milk", target="bowl"),
        "I wiped the sideboard with the sponge.": step("wipe", location="sideboard", object="sponge"),
        "I stirred the bowl with the spoon.": step(
            "stir", location="sideboard", object="spoon", target="bowl"
        ),
        "I put down the milk in the fridge.": step(
            "put-down", location="fridge", object="milk"
        ),  # a container
    }
    for sentence, s in cases.items():
        (segment,) = _render(_task_items([s], Levels(1, 2, 2), objects, lang, _rules()), lang, kitchen())
        assert segment.text == sentence
