"""Why-questions: causal log, plan-derived links, raw explanation, fact guard, provenance, CLI."""

from __future__ import annotations

import json
from pathlib import Path

import ask_days
import pytest

from review_app.ask import (
    ask,
    check_rephrasing,
    explain_event,
    explain_step,
    load_semantic_memory,
    plan_links,
    steps_from_records,
)
from review_app.cli.program import main
from review_app.domain import load_domain
from review_app.episode.model import CausalEvent, PlanStep
from review_app.errors import DataFileError, QueryError
from review_app.memory import Memory, ingest_episode
from review_app.simulate.run import simulate


@pytest.fixture(scope="module")
def cortex(tmp_path_factory: pytest.TempPathFactory) -> tuple[Memory, float, Path]:
    episode = simulate("cortex_follow", seed=0)
    path = tmp_path_factory.mktemp("cortex") / "memory.sqlite"
    memory = Memory.open(path)
    ingest_episode(memory, episode)
    return memory, episode.t_stop + 60.0, path


@pytest.fixture(scope="module")
def days(tmp_path_factory: pytest.TempPathFactory) -> Memory:
    memory, _ = ask_days.build(tmp_path_factory.mktemp("days") / "memory.sqlite")
    return memory


# ----------------------------------------------------------------- the paper's three questions


PAPER = [
    (
        "Why did you stop following me?",
        "Robot.task_abort = following",
        {"Robot.path = unsafe", "Robot.battery = low"},
    ),
    ("Why did you start following me?", "Robot.task = following", {"Speech.command = follow"}),
    ("Why was the path unsafe?", "Robot.path = unsafe", {"Persons_in_view = 3"}),
]


@pytest.mark.parametrize(("question", "event", "causes"), PAPER)
def test_paper_questions_give_the_paper_causes(cortex, question: str, event: str, causes: set[str]) -> None:
    memory, at, _ = cortex
    a = ask(memory, question, at=at)
    assert a.kind == "why" and a.event == event
    assert a.role == "therapist"  # as in all of the paper's examples
    log = {e.id: e for e in memory.causal_events()}
    effect = log[a.provenance[0].id]
    assert effect.event == event
    assert causes <= set(effect.causes)
    assert a.raw.startswith("Cause: ") and " Effect: " in a.raw
    assert a.refined_by == "template"


def test_paper_raw_answers_say_what_the_paper_says(cortex) -> None:
    memory, at, _ = cortex
    stop = ask(memory, "Why did you stop following me?", at=at)
    assert "path was unsafe" in stop.raw and "battery is running low" in stop.raw
    assert stop.raw.endswith("Effect: The robot stopped following mode.")
    start = ask(memory, "Why did you start following me?", at=at)
    assert "The therapist commanded me to start following." in start.raw
    assert "The therapist was detected by the robot's camera." in start.raw
    path = ask(memory, "Why was the path unsafe?", at=at)
    assert "There were three persons in the robot field of view." in path.raw
    assert "battery" in stop.text and "unsafe" in stop.text and stop.text.startswith("I stopped following")


@pytest.mark.parametrize(
    ("question", "event"),
    [
        ("How come you quit following me?", "Robot.task_abort = following"),
        ("What made you give up following the therapist?", "Robot.task_abort = following"),
        ("What made you begin following me?", "Robot.task = following"),
        ("Why did you think the way was dangerous?", "Robot.path = unsafe"),
    ],
)
def test_paraphrases_reach_the_same_event(cortex, question: str, event: str) -> None:
    memory, at, _ = cortex
    assert ask(memory, question, at=at).event == event


def test_provenance_points_at_stored_events_and_times(cortex) -> None:
    memory, at, _ = cortex
    a = ask(memory, "Why did you stop following me?", at=at)
    log = {e.id: e for e in memory.causal_events()}
    assert len(a.provenance) == 3  # the effect and its two causes
    for p in a.provenance:
        assert p.kind == "causal" and log[p.id].t == p.t_start == p.t_stop and log[p.id].event == p.label
        assert p.t_start <= at


def test_latest_occurrence_before_the_time_of_asking(cortex) -> None:
    memory, _, _ = cortex
    interactions = [e for e in memory.causal_events() if e.event == "Robot.task = interaction"]
    assert len(interactions) == 2
    first, second = interactions
    a = ask(memory, "Why did you start interacting with me?", at=(first.t + second.t) / 2)
    assert a.provenance[0].id == first.id and "therapist was detected" in a.raw
    b = ask(memory, "Why did you start interacting with me?", at=second.t + 1)
    assert b.provenance[0].id == second.id and "close to" in b.raw
    before = ask(memory, "Why did you stop following me?", at=first.t)
    assert before.kind == "unknown" and before.text.startswith("I don't know")


def test_technician_register_names_events(cortex) -> None:
    memory, at, _ = cortex
    a = ask(memory, "Why did you stop following me?", at=at, role="technician")
    assert a.role == "technician" and "Robot.task_abort = following" in a.text


def test_outside_knowledge_is_an_honest_dont_know_with_examples(cortex) -> None:
    memory, at, _ = cortex
    a = ask(memory, "What is the capital of France?", at=at)
    assert a.kind == "unknown" and a.text.startswith("I don't know")
    assert "Why did you stop following me?" in a.text and a.provenance == ()
    with pytest.raises(QueryError, match="empty"):
        ask(memory, "   ", at=at)


# ----------------------------------------------------------------- causal log on plain inputs


def test_explain_event_on_plain_log_splits_conjunctions() -> None:
    log = [
        CausalEvent(10.0, "Person_detected(therapist)", ("Is_in_front_of_robot ∧ Lights_on",)),
        CausalEvent(12.0, "Robot.task = interaction", ("Person_detected(therapist)",)),
    ]
    raw = explain_event(log, "Person_detected({person})", at=20.0)
    assert raw is not None
    assert [c.event for c in raw.causes] == ["Is_in_front_of_robot", "Lights_on"]
    assert raw.text == (
        "Cause: A person was standing in front of the robot. The lights were on. "
        "Effect: The therapist was detected by the robot's camera."
    )
    assert explain_event(log, "Robot.task = alarm", at=20.0) is None
    assert explain_event(log, "Robot.task = interaction", at=11.0) is None
    # An event no pattern describes is still explained, plainly.
    raw = explain_event(
        [CausalEvent(1.0, "Gripper.fault = true", ("Motor_current_high",))], "Gripper.fault = true", at=2
    )
    assert raw is not None and "Motor current high" in raw.text


# ----------------------------------------------------------------- plan-derived links


FRIDGE = [
    ("move", ("pr2", "sideboard", "fridge")),
    ("open", ("pr2", "left", "fridge")),
    ("grasp", ("pr2", "right", "fridge", "milk")),
    ("close", ("pr2", "left", "fridge")),
    ("move", ("pr2", "fridge", "controltable")),
    ("pour", ("pr2", "right", "controltable", "milk", "bowl")),
    ("put-down", ("pr2", "right", "controltable", "milk")),
]


def fridge_steps(outcomes: dict[int, str] | None = None):
    outcomes = outcomes or {}
    return steps_from_records(
        [
            PlanStep(n, p, 10.0 * i, 10.0 * i + 5, outcomes.get(i, "success"))
            for i, (n, p) in enumerate(FRIDGE)
        ]
    )


def test_plan_links_enable_and_demand() -> None:
    steps = fridge_steps()
    links = {(lk.producer, lk.consumer, lk.condition, lk.kind) for lk in plan_links(steps)}
    assert (1, 2, "accessible(fridge)", "enable") in links  # opening made the milk reachable
    assert (1, 3, "closed(fridge)", "demand") in links  # an open fridge demands closing
    assert (2, 5, "holding(right, milk)", "enable") in links
    assert (4, 6, "at(controltable)", "enable") in links
    # Every enabling link goes forward in time and its condition is the consumer's precondition.
    for p, c, _, _ in links:
        assert p < c


def test_why_open_is_answered_by_what_came_next() -> None:
    steps = fridge_steps()
    raw = explain_step(steps, 1)
    assert raw.effect == "I opened the fridge"
    assert [c.description for c in raw.causes] == ["the fridge had to be open to grasp the milk"]
    # Closing was demanded by opening, not a purpose of it (Lindner and Olz).
    close = explain_step(steps, 3)
    assert close.causes[0].event.startswith("demanded by open")
    assert "an open fridge must be closed again" in close.text


def test_failed_step_enables_nothing() -> None:
    steps = fridge_steps({1: "failure"})
    links = plan_links(steps)
    assert not [lk for lk in links if lk.producer == 1]
    raw = explain_step(steps, 1, task="serve_milk")
    assert "failure" in raw.effect and "serve milk" in raw.text


def test_why_action_from_memory(days) -> None:
    a = ask(days, "Why did you open the fridge?", at=ask_days.AT)
    assert a.kind == "why" and a.event == "action open"
    assert "to grasp the milk" in a.text
    ids = {r.id for r in days.query(types=["action"])}
    assert all(p.id in ids for p in a.provenance if p.kind == "record")
    assert ask(days, "Why did you close the fridge?", at=ask_days.AT).raw.startswith(
        "Cause: I had opened the fridge"
    )
    none = ask(days, "Why did you wipe the stove?", at=ask_days.AT)
    assert none.kind == "unknown" and "no step" in none.text


def test_bad_domain_file_is_named(tmp_path: Path) -> None:
    bad = tmp_path / "domain.toml"
    bad.write_text(
        '[roles]\nagent = { kind = "agent" }\n'
        '[actions.grasp]\nparameters = ["agent"]\npreconditions = ["at(?location)"]\n'
    )
    with pytest.raises(DataFileError, match=r"uses \?location; the parameters are agent"):
        load_domain(bad)
    assert set(load_domain().actions) >= {
        "move",
        "grasp",
        "put-down",
        "open",
        "close",
        "pour",
        "wipe",
        "stir",
    }
    assert load_semantic_memory().match("Person_detected(therapist)") is not None


# ----------------------------------------------------------------- the fact guard


def paper_raw():
    log = [
        CausalEvent(1.0, "Robot.battery = low", ()),
        CausalEvent(2.0, "Robot.path = unsafe", ("Persons_in_view = 3",)),
        CausalEvent(3.0, "Robot.task_abort = following", ("Robot.path = unsafe", "Robot.battery = low")),
    ]
    raw = explain_event(log, "Robot.task_abort = following", at=10.0)
    assert raw is not None
    return raw


def test_guard_accepts_the_papers_refined_answer() -> None:
    paper = (
        "I stopped following you because there were too many people in the path ahead, making it unsafe for me "
        "to continue. Additionally, my battery level is low, so I had to stop to prevent any potential risks."
    )
    assert check_rephrasing(paper, paper_raw(), question="Why did you stop following me?").ok


@pytest.mark.parametrize(
    ("rephrasing", "problem"),
    [
        ("I stopped following you because my battery was low.", "drops the cause 'The path was unsafe"),
        ("I stopped because the path was unsafe.", "drops the cause \"The robot's battery"),
        ("I stopped: 5 people made the path unsafe and my battery was low.", "adds the number(s) 5"),
        (
            "I stopped in the kitchen because the path was unsafe and my battery was low.",
            "adds the name(s) kitchen",
        ),
        ("At 10:30 I stopped; the path was unsafe and my battery was low.", "adds the time(s) 10:30"),
        ("Yesterday the path was unsafe and my battery was low, so I stopped.", "adds the time(s) yesterday"),
        ("", "empty"),
    ],
)
def test_guard_catches_wrong_rephrasings(rephrasing: str, problem: str) -> None:
    verdict = check_rephrasing(rephrasing, paper_raw(), question="Why did you stop following me?")
    assert not verdict.ok
    assert any(problem in p for p in verdict.problems), verdict.problems


def test_wrong_rephraser_falls_back_to_the_raw_explanation(cortex) -> None:
    memory, at, _ = cortex
    calls: list[str] = []

    def wrong(system: str, prompt: str) -> str:
        calls.append(system + "\n" + prompt)
        return "I stopped following you after 12 minutes because my battery was low."

    a = ask(memory, "Why did you stop following me?", at=at, refiner=wrong, refiner_name="wrong")
    assert len(calls) == 2  # one retry
    assert a.refined_by.startswith("raw (fact guard rejected: ")
    assert "drops the cause" in a.refined_by and "adds the number(s) 12" in a.refined_by
    assert a.text.startswith(a.raw) and "could not rephrase" in a.text
    # The prompt carries the paper's ingredients: role, question, raw explanation.
    assert "therapist" in calls[0] and "Why did you stop following me?" in calls[0] and a.raw in calls[0]


def test_retry_then_accept(cortex) -> None:
    memory, at, _ = cortex
    answers = iter(["I stopped.", "I stopped following you: the path was unsafe and my battery is low."])
    a = ask(
        memory,
        "Why did you stop following me?",
        at=at,
        refiner=lambda s, p: next(answers),
        refiner_name="toy",
    )
    assert a.refined_by == "llm:toy" and a.text.startswith("I stopped following you: the path")


# ----------------------------------------------------------------- the fact guard's structure


def cortex_raw(event: str):
    """The raw explanation the app gives for ``event`` in the paper's follow scenario."""
    log = simulate("cortex_follow", seed=0).causal
    raw = explain_event(log, event, at=float("inf"))
    assert raw is not None
    return raw


def test_the_guard_against_a_compliant_model(capsys: pytest.CaptureFixture[str]) -> None:
    """Distortions of the real raw explanations, each returned by a model that complies, through ask()."""
    from benchmarks import fact_guard
    from benchmarks.guard_cases import BLIND, GROUPS, HELD_OUT

    outcome = fact_guard.evaluate(GROUPS + HELD_OUT + BLIND)
    with capsys.disabled():
        print("\n" + outcome.report())
    assert outcome.drifted == []  # the set still rephrases what the app says
    assert len(outcome.distorted) >= 100 and len(outcome.faithful) >= 30
    assert outcome.catch_rate >= 0.95, outcome.report()
    # Faithful rephrasings (synonyms, passive for active, "you" for the asker) pass at least 90%.
    assert outcome.faithful_pass_rate >= 0.90, outcome.report()
    for kind, (caught, total) in outcome.by_kind().items():
        assert caught / total >= 0.9, (kind, outcome.report())


def test_fact_guard_benchmark_smoke() -> None:
    from benchmarks import BENCH_MODULES, fact_guard

    assert "fact_guard" in BENCH_MODULES
    figures = fact_guard.run(quick=True)
    assert figures["fact_guard_catch_rate"] >= 0.95 and figures["budget_fact_guard_catch_rate"] == 0.95
    assert figures["fact_guard_distortions"] > 0 and "fact_guard_drifted_groups" not in figures


def test_question_words_are_never_facts(cortex) -> None:
    memory, at, _ = cortex
    question = "Why did you stop following me? Did your battery explode and catch fire?"
    fire = "I stopped following you because my battery exploded and caught fire, and the path was unsafe."
    a = ask(memory, question, at=at, refiner=lambda s, p: fire, refiner_name="compliant")
    assert (
        a.refined_by.startswith("raw (fact guard rejected: ") and "adds the word(s) exploded" in a.refined_by
    )
    assert "fire" in a.refined_by and a.text.startswith(a.raw) and "fire" not in a.text
    # The same words are no more a fact when the question names a place or a number.
    raw = paper_raw()
    verdict = check_rephrasing(
        "I stopped in the kitchen after 5 people came, the path was unsafe and my battery was low.",
        raw,
        question="Did you stop in the kitchen because 5 people came?",
    )
    assert "adds the name(s) kitchen" in verdict.problems and "adds the number(s) 5" in verdict.problems


@pytest.mark.parametrize(
    ("event", "rephrasing", "role"),
    [
        (
            "Robot.task = explain",
            "I started explaining what happened because I asked you to explain.",
            "therapist",
        ),
        (
            "Robot.task = alarm",
            "I raised an alarm and the therapist asked me to come back because I stopped following.",
            "resident",
        ),
        (
            "Robot.task = alarm",
            "I was asked to come back, so I raised an alarm because I stopped following.",
            "resident",
        ),
        (
            "Robot.task = following",
            "I started following you because I commanded you to, and my camera detected you.",
            "therapist",
        ),
        (
            "Robot.task = following",
            "You started following me because you commanded me and my camera detected you.",
            "therapist",
        ),
        (
            "Robot.task = following",
            "I started following you because you commanded me to, and you detected my camera.",
            "therapist",
        ),
    ],
)
def test_guard_catches_swapped_roles(event: str, rephrasing: str, role: str) -> None:
    verdict = check_rephrasing(rephrasing, cortex_raw(event), role=role)
    assert not verdict.ok and any(p.startswith("swaps who did what in ") for p in verdict.problems), verdict


def test_guard_catches_the_rephrasing_that_reversed_who_asked_whom() -> None:
    """Issue 15: passed the old guard; it reverses who asked whom and drops the alarm."""
    raw = cortex_raw("Robot.task = alarm")
    verdict = check_rephrasing(
        "The robot, which was programmed to stop following, was asked to come back.", raw, role="therapist"
    )
    assert not verdict.ok
    assert any(p.startswith("swaps who did what in 'was asked to come back'") for p in verdict.problems)
    assert (
        "drops the effect 'The robot raised an alarm and asked the therapist to come back'"
        in verdict.problems
    )
    assert "adds the word(s) programmed" in verdict.problems


def test_you_is_the_asker() -> None:
    raw = cortex_raw("Robot.task = following")  # the therapist commanded me
    said = "I started following you because you commanded me to start following, and my camera detected you."
    assert check_rephrasing(said, raw, role="therapist").ok
    verdict = check_rephrasing(said, raw, role="technician")  # the technician gave no command
    assert not verdict.ok and any(p.startswith("changes who or what in ") for p in verdict.problems)
    # "you, the therapist": the asker named, no new person.
    assert check_rephrasing(
        "Because you, the therapist, instructed me to start following, and I detected you with my camera, "
        "I started following you.",
        raw,
        role="therapist",
    ).ok


@pytest.mark.parametrize(
    ("rephrasing", "where"),
    [
        (
            "I stopped following you because the path was safe and my battery is running low.",
            "the path was safe",
        ),
        (
            "I did not stop following you; the path was unsafe and my battery is running low.",
            "i did not stop following you",
        ),
        (
            "I stopped following you because the path was unsafe, though my battery is not low.",
            "my battery is not low",
        ),
        (
            "I kept following you although the path was unsafe and my battery is running low.",
            "i kept following you",
        ),
    ],
)
def test_guard_catches_flipped_negations(rephrasing: str, where: str) -> None:
    verdict = check_rephrasing(rephrasing, paper_raw(), role="therapist")
    assert f"flips a negation in {where!r}" in verdict.problems, verdict.problems


def test_guard_catches_a_dropped_effect_and_a_dropped_outcome() -> None:
    steps = fridge_steps()
    opened = explain_step(steps, 1)  # Cause: the fridge had to be open to grasp the milk
    verdict = check_rephrasing("The fridge had to be open to grasp the milk.", opened)
    assert verdict.problems == ("drops the effect 'I opened the fridge'",)
    assert check_rephrasing("I opened the fridge because it had to be open to grasp the milk.", opened).ok
    failed = explain_step(fridge_steps({2: "failure"}), 2, task="serve_milk")
    assert failed.effect.endswith("and it ended in failure")
    assert (
        "drops the outcome (failure)"
        in check_rephrasing(
            "I grasped the milk at the fridge because it was a step of my task to serve milk.", failed
        ).problems
    )
    assert (
        "changes the outcome (failure) to a success"
        in check_rephrasing(
            "I successfully grasped the milk at the fridge; it was a step of my task to serve milk.", failed
        ).problems
    )
    assert check_rephrasing(
        "I tried to grasp the milk at the fridge but failed; it was a step of my task to serve milk.", failed
    ).ok


def test_guard_catches_reversed_and_invented_causal_links() -> None:
    raw = paper_raw()
    reversed_ = check_rephrasing(
        "Because I stopped following you, the path became unsafe and my battery ran low.", raw
    )
    assert any(p.startswith("gives the effect as a cause (") for p in reversed_.problems), reversed_.problems
    linked = check_rephrasing(
        "My battery ran low because the path was unsafe, so I stopped following you.", raw
    )
    assert any(p.startswith("links causes the facts do not link (") for p in linked.problems), linked.problems
    added = check_rephrasing(
        "I grasped the milk at the fridge because I had to hold it to pour it into the bowl, and because it was "
        "in the way.",
        explain_step(fridge_steps(), 2),
    )
    assert any(p.startswith("gives a cause the facts do not have (") for p in added.problems), added.problems


def test_guard_catches_changed_numbers_and_comparisons() -> None:
    path = cortex_raw("Robot.path = unsafe")  # three persons in my field of view
    verdict = check_rephrasing(
        "The path was unsafe because there were four persons in my field of view.", path
    )
    assert {"adds the number(s) 4", "drops the number(s) 3"} <= set(verdict.problems)
    battery = cortex_raw("Robot.battery = low")  # the battery level was below 20 percent
    assert check_rephrasing("My battery is running low: the level was below 20 percent.", battery).ok
    verdict = check_rephrasing("My battery is running low because the level was above 20 percent.", battery)
    assert "turns a comparison around (20)" in verdict.problems
    assert "drops the number(s) 20" in check_rephrasing("My battery is running low.", battery).problems


def test_guard_accepts_names_as_people_say_them() -> None:
    """'red cup' for redcup, 'the cup' for it (the lexicon's kind), a synonym for a verb."""
    from review_app.ask import Lexicon

    plan = [
        PlanStep("grasp", ("pr2", "right", "stove", "redcup"), 0.0, 2.0),
        PlanStep("put-down", ("pr2", "right", "sideboard", "redcup"), 5.0, 7.0),
    ]
    lexicon = Lexicon.build({"redcup": ("cup", "red")}, ["stove", "sideboard"], load_domain().verbs)
    raw = explain_step(steps_from_records(plan), 0, lexicon=lexicon)
    for said in (
        "I grasped the red cup at the stove because I had to hold it to put it down on the sideboard.",
        "I picked up the cup at the stove, since I needed to hold it to put it down on the sideboard.",
    ):
        assert check_rephrasing(said, raw, lexicon=lexicon).ok, check_rephrasing(said, raw, lexicon=lexicon)
    verdict = check_rephrasing(
        "I grasped the red cup at the sideboard because I had to hold it to put it down on the stove.", raw
    )
    assert any(
        p.startswith("swaps who did what in ") or p.startswith("changes who or what in ")
        for p in verdict.problems
    )
    verdict = check_rephrasing(
        "I grasped the red cup at the stove because I had to hold it to put it down on the sideboard, but I dropped it.",
        raw,
    )
    assert "adds the word(s) dropped" in verdict.problems


def test_guard_words_file_errors_name_the_file_and_the_choices(tmp_path: Path) -> None:
    from review_app.ask import load_guard_words
    from review_app.paths import data_dir

    text = (data_dir("data") / "fact_guard.toml").read_text()
    bad = tmp_path / "guard.toml"
    bad.write_text(text.replace('kind = "event"', 'kind = "verb"', 1))
    with pytest.raises(
        DataFileError,
        match=r"guard.toml: groups\[0\] \(request\): kind 'verb'; valid kinds are event, state, thing",
    ):
        load_guard_words(bad)
    bad.write_text("[words]\nneutral = []\n")
    with pytest.raises(DataFileError, match=r"guard.toml: \[words\] needs 'negations'"):
        load_guard_words(bad)
    bad.write_text(text.replace('at = "where"', 'at = "place"', 1))
    with pytest.raises(
        DataFileError, match=r"\[prepositions\] at = 'place'; valid roles are where, instrument"
    ):
        load_guard_words(bad)
    bad.write_text("[words\n")
    with pytest.raises(DataFileError, match="not valid TOML"):
        load_guard_words(bad)


def test_stems_join_word_forms() -> None:
    from review_app.ask import stem

    assert {stem(w) for w in ("detected", "detects", "detecting", "detect")} == {"detect"}
    assert stem("stopped") == stem("stop") and stem("running") == stem("ran") == "run"
    assert stem("was") == stem("is") == "be" and stem("people") == stem("persons") == "person"


# ----------------------------------------------------------------- CLI


def test_cli_ask_text_and_json(cortex, capsys: pytest.CaptureFixture[str]) -> None:
    memory, at, path = cortex
    assert main(["ask", "--memory", str(path), "Why did you stop following me?", "--at", str(at)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("I stopped following")
    for line in (
        "raw:        Cause:",
        "event:      Robot.task_abort = following",
        "role:       therapist",
        "provenance:",
    ):
        assert line in out
    assert (
        main(["ask", "--memory", str(path), "Why was the path unsafe?", "--at", str(at), "--format", "json"])
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    assert doc["event"] == "Robot.path = unsafe" and doc["kind"] == "why" and doc["provenance"]


def test_cli_bad_input_exits_2_with_a_message(cortex, capsys: pytest.CaptureFixture[str]) -> None:
    _, _, path = cortex
    assert main(["ask", "--memory", str(path), "Why?", "--at", "yesterday-ish"]) == 2
    assert "--at 'yesterday-ish'" in capsys.readouterr().err
    assert main(["ask", "--memory", str(path), "Why did you stop?", "--llm", "/no/such/model.gguf"]) == 2
    assert "no such model file" in capsys.readouterr().err


def test_tidy_cuts_repeats_framing_and_unfinished_sentences() -> None:
    from review_app.ask import tidy

    assert tidy("I stopped. I stopped.\nI stopped because") == "I stopped."
    assert tidy('" The robot responded: "The therapist commanded me. " The robot continued: "I saw you.') == (
        "The therapist commanded me. I saw you."
    )
    echo = "The resident asked: Why did you grasp the milk? The answer: I grasped it. The response: I grasped it."
    assert tidy(echo) == "I grasped it."
    assert tidy("The resident in your own words: I moved.") == "I moved."
    assert tidy("The resident: Why did you raise an alarm? The answer is: I stopped.") == "I stopped."


def test_guard_rejects_echoed_prompts() -> None:
    echo = 'The therapist asked: "Why did you stop?" Facts: Cause: the path was unsafe and my battery is low.'
    verdict = check_rephrasing(echo, paper_raw(), question="Why did you stop?")
    assert not verdict.ok and any("repeats the prompt" in p for p in verdict.problems)


def test_template_answers_always_pass_the_guard(cortex) -> None:
    """The robot's own template never breaks its own fact guard (every logged event, every plan step)."""
    from review_app.ask import template_answer

    memory, at, _ = cortex
    log = memory.causal_events()
    for event in {e.event for e in log}:
        raw = explain_event(log, event, at=at)  # a literal event is its own pattern
        assert raw is not None
        for role in ("therapist", "resident"):
            text = template_answer(raw, role=role)
            assert check_rephrasing(text, raw).ok, (event, text, check_rephrasing(text, raw).problems)
    steps = fridge_steps()
    for i in range(len(steps)):
        raw = explain_step(steps, i, task="serve_milk")
        assert check_rephrasing(template_answer(raw, role="resident"), raw).ok, raw.text


def test_why_move_to_a_place_picks_the_move_that_ended_there(days) -> None:
    a = ask(days, "Why did you move to the fridge?", at=ask_days.AT)
    assert a.text.startswith("I moved to the fridge because I had to be at the fridge to open the fridge")


def test_ask_speed_benchmark_smoke(monkeypatch: pytest.MonkeyPatch) -> None:
    from benchmarks import ask_speed

    monkeypatch.setattr(ask_speed, "llama_available", lambda: False)  # the real model has its own test
    figures = ask_speed.run(quick=True)
    assert figures["event_recognition_accuracy"] >= 0.88 and figures["role_recognition_accuracy"] >= 0.88
    assert figures["template_answer_ms_median"] > 0 and figures["budget_template_answer_ms"] == 20.0
    assert figures["llm"] == "skipped: llama_cpp is not importable"
