"""The ask question set (tests/ask_truth): its truth from the episode files, and the accuracy thresholds."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from tests.ask_truth.blind import build_blind
from tests.ask_truth.build import AT, TZ, build
from tests.ask_truth.fresh import build_fresh
from tests.ask_truth.heldout import build_heldout
from tests.ask_truth.questions import Expect, Question, build_questions, grade
from tests.ask_truth.run import KITCHENS, evaluate, report
from tests.ask_truth.truth import Truth

KINDS = {
    "describe", "at_time", "first", "last", "where_object", "where_robot", "count", "rank",
    "duration", "before", "after", "failure", "why", "yesno", "narrate",
}  # fmt: skip


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[Path], Truth]:
    memory, files = build(tmp_path_factory.mktemp("ask_truth"))
    return memory, files, Truth(files, zone=TZ)


def test_the_set_has_250_questions_of_every_kind(built) -> None:
    _, _, truth = built
    questions = build_questions(truth, AT, KITCHENS)
    assert len(questions) >= 250
    assert {q.kind for q in questions} == KINDS
    assert len({q.text for q in questions}) >= 0.9 * len(questions), "phrasings repeat too often"
    assert all("{" not in q.text for q in questions), "an unfilled slot"


def test_truth_counts_tasks_and_visits_not_steps(built) -> None:
    _, _, truth = built
    monday = truth.days()[0]
    window = truth.window(monday)
    steps = truth.in_window(window)
    tasks = truth.tasks(window)
    # A task is several steps; a visit is one arrival, far fewer than the steps at a place.
    assert 5 <= tasks < len(steps) / 2
    visits = truth.visits(window)
    touching = Counter(s.place for s in steps)
    assert all(visits[p] < touching[p] for p in visits)
    assert truth.days()[-1] == truth.day_of(AT)
    kitchens = {s.kitchen for s in truth.steps}
    assert kitchens == set(KITCHENS)


def test_truth_finds_the_missed_grasp_and_the_aborted_following(built) -> None:
    _, _, truth = built
    monday = truth.days()[0]
    failed = truth.failures(truth.window(monday))
    assert [(s.action, s.obj, s.outcome) for s in failed] == [("grasp", "redcup", "failure")]
    tuesday = truth.days()[1]
    assert [s.outcome for s in truth.failures(truth.window(tuesday))] == ["aborted"]
    assert truth.failures(truth.window(truth.days()[-1])) == []


def test_grading_tells_correct_refused_and_wrong_apart() -> None:
    q = Question("count", "How many tasks did you do on Monday?", AT, Expect(number=7))
    assert grade(q, "I did seven tasks on Monday.") == "correct"
    assert grade(q, "I did 7 tasks on Monday.") == "correct"
    assert grade(q, "I did 31 actions on Monday.") == "wrong"
    assert grade(q, "I don't know which day you mean by Monday.") == "refused"
    d = Question("duration", "How long?", AT, Expect(duration_s=3900.0))
    assert grade(d, "It took 1 h 5 min.") == "correct"
    assert grade(d, "It took 65 minutes.") == "correct"
    assert grade(d, "It took 5 min.") == "wrong"
    y = Question("yesno", "Did a grasp fail?", AT, Expect(yes=False))
    assert grade(y, "No: I searched Thursday and no grasp failed.") == "correct"
    assert grade(y, "Yes, one thing went wrong.") == "wrong"
    w = Question("where_object", "Where is the milk?", AT, Expect(things=(("fridge",),)))
    assert grade(w, "The milk is in the fridge.") == "correct"


@pytest.mark.slow
def test_ask_meets_the_accuracy_thresholds(tmp_path: Path) -> None:
    summary, _ = evaluate(tmp_path)
    assert summary["correct"] >= 0.95
    assert summary["confidently_wrong"] < 0.02
    assert min(summary["per_kind"].values()) >= 0.90, summary["per_kind"]


# -- the held-out set (heldout.toml): wording written without seeing the parser or the tuned set --------
#: Measured on 2026-12-20 (0.5 h per day). First, blind: 62.2% correct, 19.6% confidently wrong,
#: 18.2% refused. After the day/clock phrase fixes (dateparser, short and misspelt weekdays, ordinals):
#: 80.4% / 9.8% / 9.8%. After the wording fixes (data/questions/wording.toml: synonyms, contractions,
#: typing slips of question words; a leading day phrase or polite opener skipped; level words
#: negated; a missed grasp as a before/after anchor): 100.0% correct, 0.0% confidently wrong, 0.0%
#: refused. All general mechanisms, but made after reading this set's failures: no longer a blind
#: figure (the blind set is blind.toml).


def test_the_heldout_set_has_80_questions_of_every_kind_none_from_the_tuned_set(built) -> None:
    _, _, truth = built
    heldout = build_heldout(truth, AT, KITCHENS)
    tuned = {q.text.lower() for q in build_questions(truth, AT, KITCHENS)}
    assert len(heldout) >= 80
    assert {q.kind for q in heldout} == KINDS
    assert all("{" not in q.text for q in heldout), "an unfilled slot"
    assert len({q.text for q in heldout}) == len(heldout), "a held-out question repeats"
    same = [q.text for q in heldout if q.text.lower() in tuned]
    assert not same, f"held-out questions that the tuned set also asks: {same}"


def test_evaluate_names_the_question_sets_for_an_unknown_one(tmp_path: Path) -> None:
    with pytest.raises(
        ValueError, match="unknown question set 'held-out'; choose one of tuned, heldout, blind, fresh"
    ):
        evaluate(tmp_path, question_set="held-out")


@pytest.fixture(scope="module")
def heldout_result(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, list]:
    return evaluate(tmp_path_factory.mktemp("ask_heldout"), question_set="heldout")


@pytest.mark.slow
def test_heldout_figures_are_reported(heldout_result) -> None:
    summary, rows = heldout_result
    print("held-out set:\n" + report(summary, rows, show_failures=15))
    assert summary["n"] == len(rows) >= 80
    assert set(summary["per_kind"]) == KINDS
    assert summary["correct"] + summary["confidently_wrong"] + summary["refused"] == pytest.approx(1.0)


@pytest.mark.slow
def test_ask_generalises_to_the_heldout_wording(heldout_result) -> None:
    summary, _ = heldout_result
    assert summary["correct"] >= 0.95, summary
    assert summary["confidently_wrong"] < 0.02, summary
    assert min(summary["per_kind"].values()) >= 0.90, summary["per_kind"]


# -- the blind set (blind.toml): written apart from the parser; the benchmark asks it, not this test ------
#: Measured once on 2026-12-20 (0.5 h per day, `python -m benchmarks.ask_accuracy --set blind`), before any
#: change to ask for it: 75.0% correct, 13.0% confidently wrong, 12.0% refused of 316. The grader then
#: took "commanded" as naming the spoken command (two correct why answers it had marked wrong): 75.6%,
#: 12.3%, 12.0%. The phrasings were not changed after seeing the answers.
BLIND_MEASURED = "75.6% correct, 12.3% confidently wrong, 12.0% refused of 316 (needs >= 95% and < 2%)"


def test_the_blind_set_has_250_questions_of_every_kind_none_from_the_other_sets(built) -> None:
    _, _, truth = built
    blind = build_blind(truth, AT, KITCHENS)
    others = {
        q.text.lower() for q in build_questions(truth, AT, KITCHENS) + build_heldout(truth, AT, KITCHENS)
    }
    assert len(blind) >= 250
    kinds = Counter(q.kind for q in blind)
    assert set(kinds) == KINDS | {"when"}, kinds
    assert min(kinds.values()) >= 8, kinds
    assert all("{" not in q.text and "}" not in q.text for q in blind), "an unfilled slot"
    assert len({q.text for q in blind}) == len(blind), "a blind question repeats"
    # Written apart, a plain question ("How long did you follow the therapist?") may coincide; few do.
    same = [q.text for q in blind if q.text.lower() in others]
    assert len(same) <= 0.05 * len(blind), same
    # Yes/no truths both ways; "when" answers are clock spans inside the day; counts are counts.
    assert {q.expect.yes for q in blind if q.kind == "yesno"} == {True, False}
    spans = [q.expect.clock_s for q in blind if q.kind == "when"]
    assert all(s is not None and 0 <= s[0] <= s[1] < 86400 for s in spans)
    assert all(q.expect.number is not None for q in blind if q.kind == "count")


# -- the fresh set (fresh.toml): written apart from the parser and the other three sets, after the blind set --
# had been used to tune the parser. Its figure is measured once, by the benchmark (--set fresh), not here.
def test_the_fresh_set_has_250_questions_of_every_kind_few_from_the_other_sets(built) -> None:
    _, _, truth = built
    fresh = build_fresh(truth, AT, KITCHENS)
    assert len(fresh) >= 250
    kinds = Counter(q.kind for q in fresh)
    assert set(kinds) == KINDS | {"when"}, kinds
    assert min(kinds.values()) >= 8, kinds
    assert all("{" not in q.text and "}" not in q.text for q in fresh), "an unfilled slot"
    assert len({q.text for q in fresh}) == len(fresh), "a fresh question repeats"
    for name, other in (
        ("tuned", build_questions(truth, AT, KITCHENS)),
        ("held-out", build_heldout(truth, AT, KITCHENS)),
        ("blind", build_blind(truth, AT, KITCHENS)),
    ):
        texts = {q.text.lower() for q in other}
        same = [q.text for q in fresh if q.text.lower() in texts]
        assert len(same) <= 0.05 * len(fresh), f"{len(same)} fresh questions the {name} set also asks"
    # Truths both ways, strict expectations: yes/no answers, clock spans inside the day, numbers.
    assert {q.expect.yes for q in fresh if q.kind == "yesno"} == {True, False}
    spans = [q.expect.clock_s for q in fresh if q.kind == "when"]
    assert all(s is not None and 0 <= s[0] <= s[1] < 86400 for s in spans)
    assert all(q.expect.number is not None for q in fresh if q.kind == "count")
    assert all(q.expect.things for q in fresh if q.kind in ("before", "after", "where_object", "rank"))
    # Wording of many people: relative days, dates, typed slips; every narration names its three levels.
    texts = " ".join(q.text.lower() for q in fresh)
    for phrase in ("yesterday", "the day before yesterday", "2017-04-0", "of april", "wensday", "u "):
        assert phrase in texts, phrase
    assert all(len(q.expect.levels) == 3 for q in fresh if q.kind == "narrate")


def test_a_when_answer_must_state_a_clock_time_inside_the_action() -> None:
    poured = Question("when", "When did you pour the milk on Monday?", AT, Expect(clock_s=(29212.7, 29216.5)))
    assert grade(poured, "I poured the milk into the red cup at 8:07 on Monday.") == "correct"
    assert grade(poured, "At 08:06:52 on 3 April.") == "correct"
    assert grade(poured, "I poured it at 8:12 am.") == "wrong"
    assert grade(poured, "I poured the milk on Monday.") == "wrong"
    assert grade(poured, "I poured it at 8:07 pm.") == "wrong"
    assert grade(poured, "I don't know when you mean.") == "refused"
    late = Question("when", "When?", AT, Expect(clock_s=(60000.0, 60010.0)))  # 16:40
    assert grade(late, "At 4:40 p.m.") == "correct"
    assert grade(late, "At 16:40.") == "correct"
    assert grade(late, "At 4:40.") == "wrong"
