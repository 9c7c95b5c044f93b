"""Question understanding: classifiers trained from data, time expressions, names, levels."""

from __future__ import annotations

from datetime import datetime
from pathlib import Path
from zoneinfo import ZoneInfo

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from review_app.ask import (
    ROLES,
    Lexicon,
    evaluate,
    event_classifier,
    load_examples,
    narration_levels,
    parse_question,
    resolve_time,
    role_classifier,
)
from review_app.errors import DataFileError, TimezoneError, UnknownNameError
from review_app.world import load_kitchen

TZ = "Europe/Madrid"
#: Asked on Monday 2024-09-30 at 09:15 local time.
AT = datetime(2024, 9, 30, 9, 15, tzinfo=ZoneInfo(TZ)).timestamp()


def local(y: int, mo: int, d: int, h: int = 0, mi: int = 0) -> float:
    return datetime(y, mo, d, h, mi, tzinfo=ZoneInfo(TZ)).timestamp()


def test_data_files_have_enough_examples_and_held_out_sets() -> None:
    events = load_examples("events")
    roles = load_examples("roles")
    for examples, minimum in ((events, 20), (roles, 40)):
        for label in examples.labels:
            n_train = sum(1 for _, lab in examples.train if lab == label)
            n_eval = sum(1 for _, lab in examples.eval if lab == label)
            assert n_train >= minimum, (label, n_train)
            assert n_eval >= 5, (label, n_eval)
    assert set(roles.labels) == set(ROLES)
    train = {q.lower() for q, _ in events.train}
    assert not train & {q.lower() for q, _ in events.eval}


def test_held_out_accuracy_floor() -> None:
    events = evaluate("events")
    roles = evaluate("roles")
    # Measured 0.96 (events, 96 held-out questions) and 0.975 (roles, 40); floors leave room.
    assert events.accuracy >= 0.88, events.misses
    assert roles.accuracy >= 0.88, roles.misses
    assert events.n_eval >= 90 and roles.n_eval >= 40


def test_direct_prediction_equals_sklearn() -> None:
    clf = event_classifier()
    for q, _ in load_examples("events").eval[::7]:
        np.testing.assert_allclose(clf.probabilities(q), clf.predict_proba_reference(q), atol=1e-12)


@pytest.mark.parametrize(
    ("question", "event"),
    [
        ("Why did you stop following me?", "Robot.task_abort = following"),
        ("what made you stop following me", "Robot.task_abort = following"),
        ("why did you stop coming behind me", "Robot.task_abort = following"),
        ("Why didn't you continue following the therapist?", "Robot.task_abort = following"),
        ("Why did you start following me?", "Robot.task = following"),
        ("how come you started to follow me", "Robot.task = following"),
        ("Why was the path unsafe?", "Robot.path = unsafe"),
        ("what made the way dangerous", "Robot.path = unsafe"),
        ("Why did you open the fridge?", "action"),
        ("When did you last grasp the green cup?", "fact.when"),
        ("How far did you move yesterday?", "fact.how_far"),
        ("Did anything go wrong yesterday?", "fact.went_wrong"),
        ("Where did you put the cereal?", "where"),
        ("Summarize today.", "narrate"),
    ],
)
def test_event_recognition_of_paper_questions_and_paraphrases(question: str, event: str) -> None:
    assert event_classifier().predict(question)[0] == event


@pytest.mark.parametrize(
    ("question", "role"),
    [
        ("Why did you stop following me when I was bringing the medicine to my patient?", "therapist"),
        ("Which node reported the low battery voltage?", "technician"),
        ("Why did you take my bowl away from my table?", "resident"),
        ("Why was the robot interacting with my mother?", "familiar"),
    ],
)
def test_role_recognition_on_unseen_questions(question: str, role: str) -> None:
    assert role_classifier().predict(question)[0] == role


def test_outside_knowledge_is_unknown() -> None:
    for q in ("What is the capital of Italy?", "Can you play chess with me?"):
        assert parse_question(q, at=AT).kind == "unknown"


def test_role_given_and_unknown_role() -> None:
    p = parse_question("Why did you stop following me?", at=AT, role="technician")
    assert p.role == "technician" and p.role_given
    with pytest.raises(UnknownNameError, match="therapist"):
        parse_question("Why?", at=AT, role="nurse")


def test_bad_question_file_is_named(tmp_path: Path) -> None:
    bad = tmp_path / "events.toml"
    bad.write_text("[labels.x]\nquestions = []\n")
    with pytest.raises(DataFileError, match="needs a list 'train'"):
        load_examples("events", path=bad)
    with pytest.raises(UnknownNameError, match="events, roles"):
        load_examples("answers")


def test_time_expressions_relative_to_the_time_of_asking() -> None:
    w = resolve_time("What did you do yesterday before noon?", at=AT, tz=TZ)
    assert w is not None and (w.t_from, w.t_to) == (local(2024, 9, 29), local(2024, 9, 29, 12))
    w = resolve_time("What did you do two days ago at 11:24?", at=AT, tz=TZ)
    assert w is not None and w.point == local(2024, 9, 28, 11, 24)
    w = resolve_time("What did you do this morning?", at=AT, tz=TZ)
    assert w is not None and (w.t_from, w.t_to) == (local(2024, 9, 30, 6), AT)  # not past the asking
    w = resolve_time("in the last 2 hours", at=AT, tz=TZ)
    assert w is not None and (w.t_from, w.t_to) == (AT - 7200, AT)
    w = resolve_time("what happened last night", at=AT, tz=TZ)
    assert w is not None and (w.t_from, w.t_to) == (local(2024, 9, 29, 18), local(2024, 9, 30, 6))
    w = resolve_time("on saturday", at=AT, tz=TZ)
    assert w is not None and w.t_from == local(2024, 9, 28)
    w = resolve_time("at 14:05", at=AT, tz=TZ)  # later than now today: yesterday's
    assert w is not None and w.point == local(2024, 9, 29, 14, 5)
    w = resolve_time("What did you do on September 28?", at=AT, tz=TZ)
    assert w is not None and (w.t_from, w.t_to) == (local(2024, 9, 28), local(2024, 9, 29))
    w = resolve_time("on the 31st of december", at=AT, tz=TZ)  # the latest one before now
    assert w is not None and w.t_from == local(2023, 12, 31)
    w = resolve_time("on 2024-09-27", at=AT, tz=TZ)
    assert w is not None and w.t_from == local(2024, 9, 27)
    assert resolve_time("Why did you stop following me?", at=AT, tz=TZ) is None
    with pytest.raises(TimezoneError, match=r"^unknown timezone 'Mars/Olympus' \(use an IANA name"):
        resolve_time("today", at=AT, tz="Mars/Olympus")
    w = resolve_time("in the last twenty minutes", at=AT, tz=TZ)  # number words from templates/en/lang.toml
    assert w is not None and w.t_from == AT - 20 * 60
    w = resolve_time("what did you do a day ago", at=AT, tz=TZ)
    assert w is not None and w.t_from == local(2024, 9, 29)


EXPRESSIONS = [
    "today",
    "yesterday",
    "this morning",
    "this afternoon",
    "yesterday before noon",
    "yesterday after noon",
    "three days ago",
    "two days ago at 11:24",
    "at 9 am",
    "last night",
    "since yesterday",
    "on monday",
    "in the last hour",
    "this week",
    "tonight",
    "on march 3rd",
    "on 2020-02-29",
]


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(EXPRESSIONS), st.floats(1.5e9, 1.9e9), st.sampled_from(["UTC", TZ, "America/New_York"])
)
def test_windows_are_ordered_and_never_in_the_future(expr: str, at: float, tz: str) -> None:
    w = resolve_time(f"what did you do {expr}?", at=at, tz=tz)
    assert w is not None
    assert w.t_to <= at
    assert w.t_from <= w.t_to or w.t_from > at  # "this afternoon" asked at 8:00 is yesterday's, else ordered
    assert w.label


def test_lexicon_names() -> None:
    lex = Lexicon.build(
        {
            "greencup": ("cup", "green"),
            "redcup": ("cup", "red"),
            "vitaliscereal": ("cereal", "chocolate flavour"),
        },
        {
            "controltable": ("control table",),
            "placesetting1": ("place setting 1", "place setting"),
            "fridge": (),
        },
        {"grasp": ["grasp", "grasped", "pick"], "put-down": ["put"], "open": ["open", "opened"]},
    )
    assert lex.objects_in("Where is the green cup?") == (("greencup",),)
    assert set(lex.objects_in("where is my cup")[0]) == {"greencup", "redcup"}
    assert lex.objects_in("the cereal and the red cup") == (("vitaliscereal",), ("redcup",))
    assert lex.places_in("on the control table") == ("controltable",)
    assert lex.places_in("at place setting 1") == ("placesetting1",)
    assert lex.places_in("at the place setting") == ("placesetting1",)
    assert lex.places_in("on the controltable") == ("controltable",)
    assert lex.actions_in("Why did you pick up the milk?") == ("grasp",)
    assert lex.actions_in("how often did grasping fail") == ("grasp",)
    assert lex.actions_in("Why did you put the cup down?") == ("put-down",)
    assert lex.actions_in("what did my left hand do") == ()


def test_place_names_come_from_the_kitchen_not_from_english_suffixes() -> None:
    """Ids are said as their words; a kitchen's names.toml adds phrases; a shared phrase goes to its own id."""
    verbs = {"move": ["move", "went", "go"]}
    lex = Lexicon.build({"espressoCup": ("cup", "white")}, ["coffeeMachine", "milkFridge2", "island"], verbs)
    assert lex.places_in("Why did you go to the coffee machine?") == ("coffeeMachine",)
    assert lex.places_in("the milk fridge and the island") == ("milkFridge2", "island")
    assert lex.objects_in("the espresso cup") == (("espressoCup",),)
    assert Lexicon.build({}, ["controltable"], verbs).places_in("the control table") == ()  # no suffix rules
    armar3 = load_kitchen("armar3")
    places = {f: armar3.names.spoken(f) for f in armar3.facilities}
    lex = Lexicon.build({}, places, verbs)
    assert lex.places_in("the control table") == ("controltable",)
    assert lex.places_in("the sideboard") == ("sideboard",)  # not sideboard2, whose words it also is
    assert lex.places_in("side board 2") == ("sideboard2",)


@pytest.mark.parametrize(
    ("request_text", "levels"),
    [
        ("Briefly, what did you do with the cereal this morning?", (2, 2, 1)),
        ("Tell me in detail how you moved your right hand.", (3, 2, 3)),
        ("Summarize today.", (1, 2, 1)),
        ("Tell me roughly where you went, in detail.", (3, 3, 3)),
        ("Give me the exact coordinates of your hand moves.", (3, 1, 3)),
    ],
)
def test_narration_levels_from_words(request_text: str, levels: tuple[int, int, int]) -> None:
    choice = narration_levels(request_text)
    assert (choice.semantic, choice.abstraction, choice.specificity) == levels
    assert len(choice.reasons) == 3


def test_parse_finds_order_outcome_anchor_and_hand() -> None:
    lex = Lexicon.build(
        {"vitaliscereal": ("cereal", "")}, ["fridge"], {"grasp": ["grasp", "grasped"], "open": ["open"]}
    )
    p = parse_question("When did you first grasp the cereal?", at=AT, lexicon=lex)
    assert p.order == "first" and p.actions == ("grasp",) and p.objects == (("vitaliscereal",),)
    p = parse_question("How often did grasping fail?", at=AT, lexicon=lex)
    assert p.outcome == "failure"
    p = parse_question("What did you do after you grasped the cereal?", at=AT, lexicon=lex)
    assert p.anchor is not None and p.anchor.relation == "after" and p.anchor.action == "grasp"
    assert parse_question("What did you do before noon?", at=AT, lexicon=lex).anchor is None
    assert parse_question("Tell me how you moved your right hand", at=AT).hands == ("right",)


def test_trained_classifier_is_cached_and_a_broken_cache_retrains(tmp_path: Path, monkeypatch) -> None:
    from review_app.ask.classifiers import _trained

    small = tmp_path / "roles.toml"
    lines = [
        "[roles.{}]\ntrain = [{}]\neval = [{}]\n".format(
            role,
            ", ".join(f'"{w} question {i}"' for i in range(3)),
            f'"{w} asks"',
        )
        for role, w in (("therapist", "patient"), ("technician", "sensor"))
    ]
    small.write_text("\n".join(lines))
    monkeypatch.setenv("REVIEW_APP_CACHE", str(tmp_path / "cache"))
    train = _trained.__wrapped__  # bypass the in-process cache
    first = train("roles", small)
    (entry,) = (tmp_path / "cache").iterdir()
    assert train("roles", small).labels == first.labels
    entry.write_bytes(b"not a pickle")
    again = train("roles", small)
    assert again.predict("a sensor asks")[0] == "technician"
    small.write_text(small.read_text().replace("sensor", "lidar"))
    train("roles", small)
    assert len(list((tmp_path / "cache").iterdir())) == 2  # edited questions: a new entry
