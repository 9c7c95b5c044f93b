"""Factual questions answered by memory queries, checked against the days' ground truth."""

from __future__ import annotations

import statistics
from datetime import datetime
from zoneinfo import ZoneInfo

import ask_days
import pytest
from ask_days import AT, TZ, t_of

from review_app.ask import ask
from review_app.memory import Memory, ingest_episode
from review_app.simulate.run import simulate


@pytest.fixture(scope="module")
def days(tmp_path_factory: pytest.TempPathFactory):
    return ask_days.build(tmp_path_factory.mktemp("facts") / "memory.sqlite")


def clock(t: float) -> str:
    return datetime.fromtimestamp(t, ZoneInfo(TZ)).strftime("%H:%M:%S")


def day_of(t: float) -> int:
    return datetime.fromtimestamp(t, ZoneInfo(TZ)).day - 10


def test_what_did_you_do_yesterday_morning(days) -> None:
    memory, truth = days
    a = ask(memory, "What did you do yesterday morning?", at=AT)
    assert a.kind == "fact" and a.event == "fact.what" and a.refined_by == "template"
    want = [r for r in truth.actions if day_of(r.t_start) == 1]
    assert f"I did {len(want)} actions yesterday morning" in a.text
    stored = {r.id for r in memory.query(types=["action"], t_to=t_of(1, 12, 0))}
    assert {p.id for p in a.provenance} == stored
    assert "I opened the fridge" in a.text and "I poured the milk into the bowl" in a.text
    nothing = ask(
        memory, "What did you do yesterday before noon?", at=t_of(1, 8, 0)
    )  # asked before breakfast
    assert nothing.text.startswith("I did nothing")


def test_what_after_and_at_a_time(days) -> None:
    memory, truth = days
    a = ask(memory, "What did you do yesterday after you grasped the cereal?", at=AT)
    grasp = next(r for r in truth.actions if r.name == "grasp" and "vitaliscereal" in r.parameters)
    assert a.text.startswith(f"After that step (at {clock(grasp.t_stop)} yesterday)")
    assert a.text.index("I moved to the controltable") < a.text.index("I put the vitaliscereal down")
    empty = ask(memory, "What did you do two days ago at 11:24?", at=AT)
    assert "two days ago at 11:24" in empty.text and "no actions" in empty.text
    open_fridge = next(r for r in truth.actions if r.name == "open")
    hhmm = datetime.fromtimestamp(open_fridge.t_start, ZoneInfo(TZ)).strftime("%H:%M")
    at_time = ask(memory, f"What were you doing yesterday at {hhmm}?", at=AT)
    assert "I opened the fridge" in at_time.text


def test_when_first_and_last(days) -> None:
    memory, truth = days
    cups = [g for g in truth.grasps if g.kind == "grasp" and g.object == "greencup"]
    a = ask(memory, "When did you last grasp the green cup?", at=AT)
    assert a.text == f"I last grasped the greencup with my left hand at {clock(cups[-1].t_happen)} today."
    assert a.provenance[0].t_start == pytest.approx(cups[-1].t_happen)
    milk = min(s.t for s in memory.object_states(name="milk"))
    seen = ask(memory, "When did you first see the milk?", at=AT)
    assert seen.text == f"I first saw the milk on the fridge at {clock(milk)} yesterday."
    fridge = ask(memory, "When did you close the fridge?", at=AT)
    close = next(r for r in truth.actions if r.name == "close")
    assert "I closed the fridge" in fridge.text and clock(close.t_start) in fridge.text


def test_how_often_success_and_failure(days) -> None:
    memory, truth = days
    today = [r for r in truth.actions if r.name == "grasp" and day_of(r.t_start) == 2]
    failed = sum(r.outcome == "failure" for r in today)
    a = ask(memory, "How often did grasping fail today?", at=AT)
    assert a.text.startswith(f"{failed} of my {len(today)} grasps failed today")
    cup = ask(memory, "How many times did you grasp the green cup?", at=AT)
    # a grasp counts when it held the cup; the missed attempt is said beside it (issue 15: units)
    assert cup.text.startswith("I picked up the greencup 1 time (1 more attempt missed)")
    assert ask(memory, "How many times did you pour yesterday?", at=AT).text.startswith("I poured 1 time")


def test_how_long_on_average(days) -> None:
    memory, truth = days
    grasps = [r.t_stop - r.t_start for r in truth.actions if r.name == "grasp"]
    a = ask(memory, "How long did grasping take on average?", at=AT)
    assert a.text.startswith(
        f"On average a grasp took {statistics.mean(grasps):.1f} s over {len(grasps)} times"
    )
    one = ask(memory, "How long did it take to open the fridge?", at=AT)
    dur = next(r.t_stop - r.t_start for r in truth.actions if r.name == "open")
    assert one.text == f"Opening the fridge took {dur:.1f} s."


def test_how_far(days) -> None:
    memory, truth = days
    yesterday = [p for p in truth.platforms if day_of(p.t_start) == 1]
    a = ask(memory, "How far did you move yesterday?", at=AT)
    assert a.text.startswith(f"I moved {ask_days.distance(yesterday):.1f} m yesterday")
    assert f"in {len(yesterday)} straight platform moves" in a.text
    assert len(a.provenance) == len(yesterday)


def test_did_anything_go_wrong(days) -> None:
    memory, _ = days
    a = ask(memory, "Did anything go wrong today?", at=AT)
    assert a.text.startswith("Yes, 4 things went wrong today")
    assert "I grasped the greencup at the sink (failure)" in a.text and "stopped following" in a.text
    kinds = {p.kind for p in a.provenance}
    assert kinds == {"record", "causal"}
    fine = ask(memory, "Did anything go wrong yesterday?", at=AT)
    assert (
        fine.text.startswith("No, nothing went wrong yesterday")
        and "all 11 of my steps succeeded" in fine.text
    )


def test_where_did_you_put(days) -> None:
    memory, truth = days
    release = [g for g in truth.grasps if g.kind == "release" and g.object == "greencup"][-1]
    a = ask(memory, "Where did you put the green cup?", at=AT)
    assert a.kind == "where"
    assert (
        "greencup is on the placesetting1" in a.text
        and f"I put it there at {clock(release.t_happen)} today" in a.text
    )
    before = ask(memory, "Where is the green cup?", at=t_of(2, 9, 0))
    assert "greencup is on the sink" in before.text


def test_narration_request_chooses_levels(days) -> None:
    memory, _ = days
    a = ask(memory, "Briefly, what did you do with the cereal yesterday morning?", at=AT)
    assert a.kind == "narrate" and a.levels is not None
    assert (a.levels.semantic, a.levels.abstraction, a.levels.specificity) == (2, 2, 1)
    assert "'briefly' -> specificity 1" in a.text and "cereal" in a.text and "milk" not in a.raw
    detail = ask(memory, "Tell me in detail how you moved your right hand yesterday.", at=AT)
    assert detail.levels is not None and (detail.levels.semantic, detail.levels.specificity) == (3, 3)
    assert detail.provenance


def test_on_a_simulated_episode(tmp_path) -> None:
    episode = simulate("failed_grasp", seed=0)
    memory = Memory.open(tmp_path / "m.sqlite")
    ingest_episode(memory, episode)
    at = episode.t_stop + 10
    failed = [s for s in episode.plan if s.outcome != "success"]
    grasps = [s for s in episode.plan if s.name == "grasp"]
    a = ask(memory, "How often did grasping fail?", at=at)
    assert a.text.startswith(
        f"{sum(s.outcome != 'success' for s in grasps)} of my {len(grasps)} grasps failed"
    )
    wrong = ask(memory, "Did anything go wrong?", at=at)
    assert wrong.text.startswith(f"Yes, {len(failed)} thing")


def test_empty_memory_answers_honestly(tmp_path) -> None:
    memory = Memory.open(tmp_path / "empty.sqlite")
    for question, start in (
        ("Why did you stop following me?", "I don't know: my causal log has no event"),
        ("Why did you open the fridge?", "I don't know: I find no step"),
        ("What did you do yesterday?", "I did nothing yesterday"),
        ("How far did you move today?", "I did not move my base today"),
        ("Did anything go wrong?", "I don't know: my memory has no actions"),
        ("Where is the green cup?", "I have not seen the greencup myself; by the kitchen map:"),
        ("How long did grasping take?", "I don't know: I find no such action"),
    ):
        assert ask(memory, question, at=AT).text.startswith(start), question
