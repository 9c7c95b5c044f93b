"""Question understanding into a typed memory query, and answers computed from the memory (issue 15).

One test per failure the issue's "Why" lists, in wording of its own (not the question set's), on the
four-day memory of tests/ask_truth (Mon-Wed in armar3, Thu in the loft, failed grasps Mon and Wed, the
follow run Tue); the facts asserted come from the episode files through tests/ask_truth/truth.py.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import pytest

from review_app.ask import ask, memory_lexicon, resolve_time
from review_app.ask.intent import find_mentions, understand
from review_app.memory import Memory
from tests.ask_truth.build import AT, TZ, build
from tests.ask_truth.truth import Truth


@pytest.fixture(scope="module")
def world(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Memory, Truth]]:
    memory_path, files = build(tmp_path_factory.mktemp("understanding"), hours=0.5)
    memory = Memory.open(memory_path, create=False)
    yield memory, Truth(files, zone=TZ)
    memory.close()


def _ask(world: tuple[Memory, Truth], text: str) -> str:
    return ask(world[0], text, at=AT).text


def _numbers(text: str) -> list[int]:
    return [int(n) for n in re.findall(r"\b\d+\b", re.sub(r"\d{4}-\d\d-\d\d|\d\d:\d\d(:\d\d)?", " ", text))]


# --- time phrases -------------------------------------------------------------------------------


def test_a_clock_time_in_the_afternoon_is_after_noon() -> None:
    w = resolve_time("what happened monday at 3:15 in the afternoon", at=AT, tz=TZ)
    assert w is not None and "2017-04-03 15:15" in w.label
    w = resolve_time("tell me about 8 in the evening on tuesday", at=AT, tz=TZ)
    assert w is not None and "2017-04-04 20:00" in w.label


def test_before_noon_and_weekdays_keep_their_window(world) -> None:
    truth = world[1]
    tuesday = truth.days()[1]
    w = resolve_time("before noon on tuesday", at=AT, tz=TZ)
    assert w is not None and (w.t_from, w.t_to) == truth.window(tuesday, 0, 12)
    expected = truth.tasks(truth.window(tuesday, 0, 12))
    text = _ask(world, "Before noon on Tuesday, how many jobs did you get through?")
    assert expected in _numbers(text), text


def test_an_afternoon_time_is_not_answered_with_the_night(world) -> None:
    # Monday 16:40 is in the failed-grasp episode; 4:40 at night nothing happened.
    text = _ask(world, "Where were you at 4:40 in the afternoon on Monday?")
    assert "stove" in text or "sink" in text, text
    assert "nothing" not in text


# --- units --------------------------------------------------------------------------------------


def test_a_count_of_tasks_counts_tasks_not_plan_steps(world) -> None:
    memory, truth = world
    wednesday = truth.days()[2]
    tasks, steps = truth.tasks(truth.window(wednesday)), len(truth.in_window(truth.window(wednesday)))
    text = _ask(world, "On Wednesday, how many tasks did you complete?")
    assert _numbers(text)[0] == tasks and tasks < steps, text


def test_a_count_of_trips_counts_arrivals_not_every_step_there(world) -> None:
    _, truth = world
    monday = truth.days()[0]
    arrivals = truth.visits(truth.window(monday))["fridge"]
    touching = sum(1 for s in truth.in_window(truth.window(monday)) if s.place == "fridge")
    text = _ask(world, "Monday: how many times did you drive over to the fridge?")
    assert arrivals in _numbers(text) and touching not in _numbers(text), text


# --- rankings, sequence, last -------------------------------------------------------------------


def test_most_used_questions_get_a_ranking(world) -> None:
    _, truth = world
    thursday = truth.days()[3]
    top = truth.grasps(truth.window(thursday)).most_common(1)[0][0]
    text = _ask(world, "On Thursday, what object did you grab the most?")
    assert top in text.replace(" ", ""), text
    top_place = truth.visits(truth.window(thursday)).most_common(1)[0][0]
    text = _ask(world, "Which spot did you drive to most often on Thursday?")
    assert top_place in text.replace(" ", ""), text


def test_just_before_an_action_anchors_on_that_action(world) -> None:
    _, truth = world
    monday = truth.days()[0]
    failed_episode = [s for s in truth.failures(truth.window(monday))][0].episode
    put = [s for s in truth.steps if s.episode == failed_episode and s.action == "put-down"][0]
    before = truth.neighbour(put, -1)
    assert before is not None
    text = _ask(
        world, "On Monday afternoon, what came directly before you set the red cup down on the sideboard?"
    )
    assert before.place in text.replace(" ", ""), text


def test_last_on_a_day_is_the_days_last_step(world) -> None:
    _, truth = world
    tuesday = truth.days()[1]
    last = truth.in_window(truth.window(tuesday))[-1]
    text = _ask(world, "What was the very last thing you did on Tuesday?")
    assert (last.obj or last.place) in text.replace(" ", ""), text
    assert "sideboard" in text and "09:00" not in text


# --- failures -----------------------------------------------------------------------------------


def test_a_yes_no_about_failed_grasps_does_not_count_the_following(world) -> None:
    # Tuesday's only failure is the aborted following: no grasp failed.
    text = _ask(world, "Tuesday: did you fumble any grasp, did one fail?")
    assert text.startswith("No"), text
    assert "searched" in text
    text = _ask(world, "Were any of your grasps unsuccessful on Wednesday?")
    assert text.startswith("Yes"), text


def test_why_a_grasp_needed_another_attempt_names_the_missed_first_grasp(world) -> None:
    text = _ask(world, "How come you had to grab the red cup again on Wednesday?")
    assert "missed" in text or "empty" in text, text
    assert "because I had to hold" not in text


def test_how_long_following_answers_a_duration_not_why(world) -> None:
    _, truth = world
    t0 = truth.event_times("Robot.task = following")[0]
    t1 = truth.event_times("Robot.task_abort = following")[0]
    text = _ask(world, "For what length of time were you following the therapist? How long was it?")
    secs = float(re.search(r"(\d+(?:\.\d+)?) s\b", text).group(1))  # type: ignore[union-attr]
    assert abs(secs - (t1 - t0)) < 1.0, text


# --- descriptions, where ------------------------------------------------------------------------


def test_describing_every_day_is_bounded_with_day_boundaries(world) -> None:
    text = _ask(world, "Describe each of your days this week.")
    assert len(text) < 3000, len(text)
    for day in ("Monday", "Tuesday", "Wednesday", "Thursday"):
        assert f"On {day}" in text, text
    assert text.index("On Monday") < text.index("On Tuesday") < text.index("On Thursday")


def test_where_were_you_at_a_time_is_answered_not_refused(world) -> None:
    _, truth = world
    thursday = truth.days()[3]
    step = next(
        s
        for s in truth.in_window(truth.window(thursday))
        if s.action not in ("move", "wait") and s.t_stop - s.t_start > 5
    )
    from datetime import datetime

    t = datetime.fromtimestamp(step.t_start + 2, truth.zone)
    text = _ask(world, f"Thursday at {t.hour}:{t.minute:02d}, where were you standing?")
    assert "don't know" not in text
    assert step.place in text.replace(" ", "") or (t.second > 58), text


def test_a_narration_in_full_detail_with_coordinates_is_the_primitive_level(world) -> None:
    answer = ask(
        world[0],
        "Walk me through Wednesday with exact coordinates and in full detail: how did you move?",
        at=AT,
    )
    lv = answer.levels
    assert lv is not None and (lv.semantic, lv.abstraction, lv.specificity) == (3, 1, 3)


# --- names and refusals -------------------------------------------------------------------------


def test_names_match_with_or_without_spaces_and_misspelled(world) -> None:
    lexicon = memory_lexicon(world[0])
    found = find_mentions("did you open the cup board or the porridge bowl near the fridgee", lexicon)
    assert [(m.kind, m.names[0]) for m in found] == [
        ("place", "cupboard"), ("object", "porridgebowl"), ("place", "fridge")
    ]  # fmt: skip
    q = understand("How many times did you go to the dish washer yesterday?", lexicon=lexicon, at=AT, tz=TZ)
    assert q is not None and (q.kind, q.unit, q.places) == ("count", "visit", ("dishwasher",))


def test_an_unknown_name_is_refused_saying_what_was_not_understood(world) -> None:
    text = _ask(world, "Where did you leave the flux capacitor?")
    assert text.startswith("I don't know which object or place you mean by 'flux'"), text
    assert "the milk" in text and "fridge" in text
    text = _ask(world, "Did you pick up the toaster on Monday?")
    assert "'toaster'" in text and not text.startswith(("Yes", "No")), text


def test_a_yes_no_about_an_action_on_anything_and_a_total_working_time(world) -> None:
    _, truth = world
    wednesday = truth.days()[2]
    assert _ask(world, "Did you put anything down on Wednesday?").startswith("Yes")
    work = truth.in_window(truth.window(wednesday))
    span = work[-1].t_stop - work[0].t_start
    text = _ask(world, "What's the total time you spent working on Wednesday?")
    h, m = divmod(round(span) // 60, 60)
    assert f"{h} h {m} min" in text, text


# --- day and clock phrases through dateparser, abbreviations and typos (held-out findings) --------


@pytest.mark.parametrize(
    "phrase",
    ["what happened on the 5th", "tell me about the 5th of April", "jobs on Apr 5th", "on April 5, what"],
)
def test_ordinal_and_month_dates_name_their_day(phrase: str) -> None:
    w = resolve_time(phrase, at=AT, tz=TZ)
    assert w is not None and "2017-04-05 00:00-24:00" in w.label, (phrase, w)


@pytest.mark.parametrize(
    ("phrase", "day"),
    [
        ("what did you do on Tues", "2017-04-04"),
        ("summary for Weds please", "2017-04-05"),
        ("on Mon, anything?", "2017-04-03"),
        ("what about tusday", "2017-04-04"),
        ("busy on wednsday?", "2017-04-05"),
        ("what did you do thurday", "2017-04-06"),
    ],
)
def test_short_and_misspelt_weekdays_are_the_weekday(phrase: str, day: str) -> None:
    w = resolve_time(phrase, at=AT, tz=TZ)
    assert w is not None and f"{day} 00:00-" in w.label, (phrase, w)  # today ends at the asking


@pytest.mark.parametrize(
    ("phrase", "clock"),
    [
        ("where were you at 9.30 am on Tuesday", "2017-04-04 09:30"),
        ("at quarter past 10 on the 5th", "2017-04-05 10:15"),
        ("half past 2 in the afternoon on Monday", "2017-04-03 14:30"),
        ("a quarter to 9 in the morning on Weds", "2017-04-05 08:45"),
    ],
)
def test_clock_phrasings_name_their_minute(phrase: str, clock: str) -> None:
    w = resolve_time(phrase, at=AT, tz=TZ)
    assert w is not None and w.point is not None and clock in w.label, (phrase, w)


def test_the_beginning_of_the_week_and_days_back() -> None:
    w = resolve_time("what did you do at the beginning of the week", at=AT, tz=TZ)
    assert w is not None and "2017-04-03 00:00-24:00" in w.label, w
    w = resolve_time("three days back, what happened", at=AT, tz=TZ)
    assert w is not None and "2017-04-03 00:00-24:00" in w.label, w


def test_a_count_on_an_ordinal_day_counts_that_day_only(world) -> None:
    truth = world[1]
    wednesday = truth.days()[2]
    expected = truth.tasks(truth.window(wednesday))
    everything = truth.tasks((float("-inf"), AT))
    assert expected != everything
    text = _ask(world, "How many jobs did you finish on the 5th?")
    assert expected in _numbers(text) and everything not in _numbers(text), text


def test_a_short_weekday_count_is_that_days_count_not_the_whole_memory(world) -> None:
    truth = world[1]
    monday = truth.days()[0]
    on_monday = truth.visits(truth.window(monday), "fridge")["fridge"]
    in_all = truth.visits((float("-inf"), AT), "fridge")["fridge"]
    assert on_monday != in_all
    text = _ask(world, "How many trips to the fridge did you make on Mon?")
    assert on_monday in _numbers(text) and in_all not in _numbers(text), text


@pytest.mark.parametrize(
    ("question", "phrase"),
    [
        ("How many jobs did you do on the 40th?", "the 40th"),
        ("What did you get up to on blorpday?", "blorpday"),
        ("How often did you open the fridge on the 31st of Fooary?", "the 31st of fooary"),
    ],
)
def test_a_day_not_understood_is_refused_by_name_never_the_whole_memory(world, question, phrase) -> None:
    text = _ask(world, question)
    assert text.startswith("I don't know which day you mean by '"), text
    assert phrase in text, text
    assert not re.search(r"\bI (did|opened|went)\b", text), text


def test_after_a_step_on_a_day_anchors_inside_that_day_and_does_not_crash(world) -> None:
    text = _ask(world, "What did you do after you opened the fridge the day before yesterday?")
    assert "error" not in text.lower() and "QueryError" not in text, text
    assert "2017-04-04" in text, text
    assert not re.search(r"2017-04-0[3567]", text), text


# --- wording: leading day phrases, polite openers, synonyms from data, typing slips (issue 15) ----


@pytest.mark.parametrize(
    ("question", "kind"),
    [
        ("Wednesday, what happened immediately after you picked up the sponge?", "after"),
        ("On the 4th: why did picking the red cup need another go?", "why_failure"),
        ("Could you please tell me how Thursday went?", "describe"),
        ("Would you take me through Tuesday?", "describe"),
        ("Whcih place did you visit most on Monday?", "rank"),
        ("how mayn times did you wipe the island on Thursday?", "count"),
        ("hwo long did the stirring take on Thursday?", "duration"),
        ("Monday - what did you kick off with?", "first"),
        ("What did you wrap up with on Tuesday?", "last"),
        ("What item did you hold more than any other object on Wednesday?", "rank"),
        ("what's the tally of chores on Thursday?", "count"),
        ("Thursday around 10:05, where about in the loft were you?", "where_robot"),
        ("Recount Monday as precisely as you can", "narrate"),
    ],
)
def test_the_kind_survives_other_wordings(world, question: str, kind: str) -> None:
    q = understand(question, lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and q.kind == kind, (question, q)


def test_a_clause_ending_in_a_modal_is_no_yes_no_question(world) -> None:
    # "as you can", "you were in": the question is the request at its start, not a yes/no question
    lexicon = memory_lexicon(world[0])
    q = understand("Retell Tuesday with as many details as you can", lexicon=lexicon, at=AT, tz=TZ)
    assert q is not None and q.kind == "narrate", q
    q = understand("Recount Monday, only the rough region you were in", lexicon=lexicon, at=AT, tz=TZ)
    assert q is not None and q.kind == "narrate", q


def test_a_polite_request_to_go_through_a_day_gets_the_day_summary(world) -> None:
    text = _ask(world, "Can you tell me how the day before yesterday went?")
    assert text.startswith("On Tuesday"), text
    assert "Wednesday" not in text and len(text) < 1500, text
    text = _ask(world, "Would you fill me in on Monday?")
    assert text.startswith("On Monday"), text


def test_a_slip_in_a_question_word_is_read_as_that_word(world) -> None:
    _, truth = world
    monday = truth.days()[0]
    sink = truth.visits(truth.window(monday), "sink")["sink"]
    text = _ask(world, "hwo mayn times did you go to the sink on Monday?")
    assert sink in _numbers(text), text
    assert "don't" not in text


def test_just_before_a_missed_grasp_anchors_on_the_missed_one(world) -> None:
    _, truth = world
    wednesday = truth.days()[2]
    missed = truth.failures(truth.window(wednesday))[0]
    before = truth.neighbour(missed, -1)
    assert before is not None and missed.action == "grasp"
    text = _ask(world, "Wednesday - what came immediately before you missed the red cup?")
    assert before.place in text.replace(" ", ""), text
    assert "failure" in text or "07:" in text or missed.obj in text.replace(" ", ""), text


def test_the_step_before_without_just_is_one_step(world) -> None:
    _, truth = world
    thursday = truth.days()[3]
    wipes = [s for s in truth.actions(truth.window(thursday), "wipe") if s.place == "island"]
    before = truth.neighbour(wipes[-1], -1)
    assert before is not None
    text = _ask(world, "What was the action before you wiped the island on Thursday?")
    assert text.startswith("Just before that"), text
    assert (before.obj or before.place) in text.replace(" ", ""), text


def test_in_your_gripper_counts_grasps_of_that_object(world) -> None:
    _, truth = world
    wednesday = truth.days()[2]
    grasps = truth.grasps(truth.window(wednesday))["sponge"]
    text = _ask(world, "How many times was the sponge in your gripper on Wednesday?")
    assert grasps in _numbers(text), text


def test_fumbling_is_a_failed_grasp(world) -> None:
    assert _ask(world, "Did you fumble anything on Monday?").startswith("Yes")
    text = _ask(world, "Thursday: did you fumble something?")
    assert text.startswith("No") and "searched" in text, text


@pytest.mark.parametrize(
    ("request_", "levels"),
    [
        ("Give me the gist of Monday, briefly", {"semantic": 1, "specificity": 1}),
        ("Recount Tuesday loosely, no coordinates, just the rough areas", {"abstraction": 3}),
        ("Narrate Thursday, every single movement, in xyz", {"semantic": 3, "abstraction": 1}),
        ("Narrate Wednesday without details, in a nutshell", {"semantic": 1, "specificity": 1}),
    ],
)
def test_level_words_choose_the_levels_and_a_refused_word_is_no_cue(world, request_, levels) -> None:
    answer = ask(world[0], request_, at=AT)
    lv = answer.levels
    assert lv is not None and {k: getattr(lv, k) for k in levels} == levels, (request_, answer.text[-200:])


# --- clock times in words, "when", "did all go well", more ways to ask where and what next -------


@pytest.mark.parametrize(
    ("phrase", "clock"),
    [
        ("what was going on at ten past nine on Tuesday", "2017-04-04 09:10"),
        ("twenty to ten on Monday", "2017-04-03 09:40"),
        ("at nine thirty on Weds", "2017-04-05 09:30"),
        ("around twenty-five past eight on Thursday", "2017-04-06 08:25"),
        ("at nine o'clock on Tuesday", "2017-04-04 09:00"),
    ],
)
def test_clock_times_in_words_name_their_minute(phrase: str, clock: str) -> None:
    w = resolve_time(phrase, at=AT, tz=TZ)
    assert w is not None and w.point is not None and clock in w.label, (phrase, w)
    w = resolve_time("after midday on Tuesday", at=AT, tz=TZ)
    assert w is not None and "2017-04-04 12:00-24:00" in w.label, w


def test_a_clock_time_question_in_other_words_gives_the_step_then(world) -> None:
    _, truth = world
    t = truth.local(truth.days()[1], 9, 10)
    step = truth.step_at(t) or min(truth.steps, key=lambda s: abs(s.t_start - t))
    text = _ask(world, "Which action was in progress at ten past nine on Tuesday?")
    assert "09:1" in text or "09:0" in text, text
    assert (step.obj or step.place) in text.replace(" ", ""), text
    assert "went wrong" not in text


def test_when_questions_give_the_clock_times_of_the_matching_steps(world) -> None:
    from datetime import datetime

    _, truth = world
    tuesday = truth.days()[1]
    opens = [s for s in truth.actions(truth.window(tuesday), "open") if s.place == "fridge"]
    text = _ask(world, "At what time was the fridge opened on Tuesday?")
    first = datetime.fromtimestamp(opens[0].t_start, truth.zone).strftime("%H:%M:%S")
    assert f"{len(opens)} times" in text and first in text, text
    thursday = truth.days()[3]
    arrivals = [
        s for s in truth.in_window(truth.window(thursday)) if s.action == "move" and s.place == "cooker"
    ]
    last = datetime.fromtimestamp(arrivals[-1].t_start, truth.zone).strftime("%H:%M:%S")
    text = _ask(world, "When did you last head over to the cooker on Thursday?")
    assert text.startswith(f"At {last}"), text
    work = truth.in_window(truth.window(truth.days()[0]))
    text = _ask(world, "When did you begin working on Monday?")
    assert datetime.fromtimestamp(work[0].t_start, truth.zone).strftime("%H:%M:%S") in text, text


def test_asking_whether_all_went_well_turns_the_yes_round(world) -> None:
    # Monday has a missed grasp, Thursday nothing wrong.
    text = _ask(world, "Did it all go smoothly on Monday?")
    assert text.startswith("No") and "went wrong" in text, text
    text = _ask(world, "Was Thursday problem-free?")
    assert text.startswith("Yes, nothing went wrong"), text
    text = _ask(world, "Any glitches on Monday?")
    assert text.startswith("Yes, 1 thing went wrong"), text


@pytest.mark.parametrize(
    "question",
    [
        "At which spot were you at 10:10 on Thursday?",
        "Which facility was the robot near at 10:10 on Thursday?",
        "Where did the robot wait at 10:10 on Thursday?",
    ],
)
def test_where_the_robot_was_in_other_words(world, question: str) -> None:
    _, truth = world
    t = truth.local(truth.days()[3], 10, 10)
    step = truth.step_at(t)
    text = _ask(world, question)
    assert text.startswith("At 10:10 on Thursday"), text
    assert step is None or step.place in text.replace(" ", "") or "way from" in text, text


def test_an_event_named_by_a_noun_anchors_the_step_before_or_after(world) -> None:
    _, truth = world
    monday = truth.days()[0]
    missed = truth.failures(truth.window(monday))[0]
    before = truth.neighbour(missed, -1)
    assert before is not None
    text = _ask(world, "What preceded the unsuccessful grasp on Monday?")
    assert text.startswith("Just before that") and before.place in text.replace(" ", ""), text
    thursday = truth.days()[3]
    grasp = [s for s in truth.actions(truth.window(thursday), "grasp") if s.obj == "cloth"][0]
    after = truth.neighbour(grasp, 1)
    assert after is not None
    text = _ask(world, "On Thursday, which step came after your grasp of the cloth?")
    assert text.startswith("Right after that") and (after.obj or after.place) in text.replace(" ", ""), text


# --- time at a place or holding a thing, where the robot was when it did something, slips -------


def test_time_at_a_place_runs_from_each_arrival_to_the_next_move(world) -> None:
    _, truth = world
    tuesday = truth.days()[1]
    steps = truth.in_window(truth.window(tuesday))
    total = 0.0
    for i, s in enumerate(steps):
        if s.action == "move" and s.place == "sink":
            leave = next((x for x in steps[i + 1 :] if x.action == "move" and x.episode == s.episode), None)
            rest = [x for x in steps[i + 1 :] if x.episode == s.episode]
            end = leave.t_start if leave else max([s.t_stop, *(x.t_stop for x in rest)])
            total += end - s.t_stop
    text = _ask(world, "How long did you stay by the sink on Tuesday?")
    m, sec = divmod(round(total), 60)
    assert f"{m} min {sec} s" in text or f"{m} min" in text, (text, total)
    assert "visits" in text


def test_time_holding_a_thing_and_where_you_were_when_you_did_something(world) -> None:
    _, truth = world
    thursday = truth.days()[3]
    text = _ask(world, "For how long was the spoon held on Thursday?")
    assert text.startswith("I held the spoon for"), text
    grasps = [s for s in truth.actions(truth.window(thursday), "grasp") if s.obj == "teapot"]
    places = {s.place for s in grasps}
    text = _ask(world, "Where were you as you picked up the teapot on Thursday?")
    assert all(p in text.replace(" ", "") for p in places) and f"{len(grasps)} times" in text, text


@pytest.mark.parametrize(
    ("question", "kind"),
    [
        ("wat did u do on tuesday", "describe"),
        ("hw often did you go to the sink on Monday", "count"),
        ("how meny chores on Thursday", "count"),
        ("what happened rigth after you opened the fridge on Tuesday", "after"),
        ("Why did the first try at the red cup go wrong on Wednesday?", "why_failure"),
        ("Why didn't grabbing the red cup work on Monday?", "why_failure"),
        ("Explain the missed grasp on Monday", "why_failure"),
        ("pls summarise Thursday", "describe"),
    ],
)
def test_more_slips_and_ways_to_ask_keep_the_kind(world, question: str, kind: str) -> None:
    q = understand(question, lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and q.kind == kind, (question, q)


def test_a_place_after_the_first_is_a_noun_not_the_verb_place(world) -> None:
    q = understand(
        "Which was the first place you drove to on Wednesday?", lexicon=memory_lexicon(world[0]), at=AT, tz=TZ
    )
    assert q is not None and q.kind == "first" and q.action == "move", q
    _, truth = world
    first_move = next(s for s in truth.in_window(truth.window(truth.days()[2])) if s.action == "move")
    assert first_move.place in _ask(world, "Which was the first place you drove to on Wednesday?")


def test_why_a_grasp_failed_on_a_day_needs_no_object_name(world) -> None:
    text = _ask(world, "What caused the unsuccessful grasp on Wednesday?")
    assert "missed" in text and "Wednesday" in text, text


@pytest.mark.parametrize(
    ("phrase", "label"),
    [
        ("what did you do on the third of April", "2017-04-03 00:00-24:00"),
        ("tasks on April the fifth", "2017-04-05 00:00-24:00"),
        ("anything on the fourth?", "2017-04-04 00:00-24:00"),
        ("between 9 and 10 on Tuesday", "2017-04-04 09:00-10:00"),
        ("from 2 to 3 pm on Wednesday", "2017-04-05 14:00-15:00"),
        ("where were you at 9.15 on Tuesday", "2017-04-04 09:15"),
        ("at lunchtime on Monday", "2017-04-03 12:00"),
    ],
)
def test_days_in_ordinal_words_hour_ranges_and_dotted_clocks(phrase: str, label: str) -> None:
    w = resolve_time(phrase, at=AT, tz=TZ)
    assert w is not None and label in w.label, (phrase, w)
    # an ordinal that counts attempts is no day
    assert resolve_time("why did the second try at the cup work", at=AT, tz=TZ) is None


@pytest.mark.parametrize(
    ("question", "kind", "unit"),
    [
        ("How did things go on the 4th?", "describe", ""),
        ("What did you accomplish on Tuesday?", "describe", ""),
        ("On the third of April, how many jobs got done?", "count", "task"),
        ("How many journeys to the sink on Monday?", "count", "visit"),
        ("How many times did you navigate to the stove on Wednesday?", "count", "visit"),
        ("What was your most frequent destination on Thursday?", "rank", "place"),
        ("How much of Monday did you spend working?", "duration", ""),
        ("How did you close out Wednesday?", "last", ""),
        ("What is the current location of the jam?", "where_object", ""),
    ],
)
def test_further_wordings_keep_kind_and_unit(world, question: str, kind: str, unit: str) -> None:
    q = understand(question, lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and (q.kind, q.unit) == (kind, unit), (question, q)


def test_yes_no_about_following_searches_the_causal_log(world) -> None:
    _, truth = world
    from datetime import datetime

    t0 = truth.event_times("Robot.task = following")[0]
    text = _ask(world, "Were you following somebody on Tuesday?")
    assert text.startswith("Yes") and datetime.fromtimestamp(t0, truth.zone).strftime("%H:%M:%S") in text, (
        text
    )
    text = _ask(world, "Did you follow anyone on Thursday?")
    assert text.startswith("No: I searched"), text


@pytest.mark.parametrize(
    ("question", "kind"),
    [
        ("Why did the red cup slip out on Wednesday?", "why_failure"),
        ("How come it took you two attempts to get the red cup on Monday?", "why_failure"),
        ("Has something gone wrong today?", "failure"),
        ("Did anything not work on Tuesday?", "failure"),
        ("Do you recall where you left the sponge?", "where_object"),
    ],
)
def test_slips_attempts_and_remembering_where(world, question: str, kind: str) -> None:
    q = understand(question, lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and q.kind == kind, (question, q)


def test_an_ing_form_of_a_verb_ending_in_r_is_that_action(world) -> None:
    assert _ask(world, "Did you do any stirring on Monday?").startswith("No: I searched")
    assert _ask(world, "Did you do any stirring on Thursday?").startswith("Yes: I stirred")


def test_a_reason_asked_in_other_words_is_a_why_question(world) -> None:
    text = _ask(world, "For what reason did you wipe the island on Thursday?")
    assert text.startswith("I wiped the island"), text


@pytest.mark.parametrize(
    ("question", "action"),
    [
        ("how many times did you grabed the cloth on thursday", "grasp"),
        ("when did you opend the fridge on tuesday", "open"),
        ("did you wipped the island on thursday", "wipe"),
    ],
)
def test_a_slip_in_a_verb_is_read_as_that_verb(world, question: str, action: str) -> None:
    q = understand(question, lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and q.action == action, (question, q)
    q = understand("did you pick up teh red cup on monday", lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and q.object_names == ("redcup",), q


def test_a_busy_morning_is_summed_up_not_listed_step_by_step(world) -> None:
    text = _ask(world, "What did you get up to this morning?")
    assert text.startswith("On Thursday") and len(text) < 1500, text
    text = _ask(world, "What have you been up to?")
    assert "On Monday" in text and "On Thursday" in text and len(text) < 3000, text


def test_when_and_whether_an_alarm_went_off_come_from_the_causal_log(world) -> None:
    from datetime import datetime

    _, truth = world
    alarm = next(t for e in ("Robot.task = alarm",) for t in truth.event_times(e))
    said = datetime.fromtimestamp(alarm, truth.zone).strftime("%H:%M:%S")
    text = _ask(world, "At what time did the alarm sound?")
    assert text.startswith(f"At {said} on Tuesday"), text
    assert _ask(world, "Did the alarm go off on Tuesday?").startswith("Yes: I raised an alarm")
    assert _ask(world, "Was there an alarm on Thursday?").startswith("No: I searched")


def test_when_were_you_at_a_place_is_its_arrivals(world) -> None:
    _, truth = world
    thursday = truth.days()[3]
    arrivals = [
        s for s in truth.in_window(truth.window(thursday)) if s.action == "move" and s.place == "island"
    ]
    text = _ask(world, "When were you by the island on Thursday?")
    assert f"{len(arrivals)} times" in text, text


def test_the_robot_in_the_third_person_anchors_before_and_after(world) -> None:
    q = understand(
        "What did the robot do right after it picked up the cloth on Thursday?",
        lexicon=memory_lexicon(world[0]),
        at=AT,
        tz=TZ,
    )
    assert q is not None and (q.kind, q.event_action) == ("after", "grasp"), q


def test_first_and_last_at_a_place_or_of_a_kind_of_step(world) -> None:
    _, truth = world
    tuesday = truth.in_window(truth.window(truth.days()[1]))
    at_sink = [s for s in tuesday if s.place == "sink"]
    text = _ask(world, "What was the final thing you did at the sink on Tuesday?")
    assert at_sink[-1].action.replace("-", " ")[:4] in text.replace("-", " ") or "sink" in text, text
    moves = [s for s in tuesday if s.action == "move"]
    text = _ask(world, "Where was your last stop on Tuesday?")
    assert text.startswith("The last thing") and moves[-1].place in text.replace(" ", ""), text
    monday = truth.in_window(truth.window(truth.days()[0]))
    grasps = [s for s in monday if s.action == "grasp"]
    text = _ask(world, "What was the last object you handled on Monday?")
    assert "grasped" in text and grasps[-1].obj in text.replace(" ", ""), text


def test_what_you_did_when_something_happened_is_no_day_summary(world) -> None:
    text = _ask(world, "What were you doing when the alarm went off?")
    assert not text.startswith("On Monday"), text


def test_distinct_places_and_objects_are_counted_once_each(world) -> None:
    _, truth = world
    thursday = truth.window(truth.days()[3])
    places = set(truth.visits(thursday))
    text = _ask(world, "How many places did you visit on Thursday?")
    assert text.startswith(f"I went to {len(places)} different places"), text
    tuesday = truth.window(truth.days()[1])
    objects = set(truth.grasps(tuesday))
    text = _ask(world, "How many distinct objects did you grab on Tuesday?")
    assert text.startswith(f"I picked up {len(objects)} different objects"), text


@pytest.mark.parametrize(
    ("question", "action", "unit"),
    [
        ("How many times did the fridge get opened on Monday?", "open", "step"),
        ("How many steps did you take on Tuesday?", "", "step"),
        ("How many times did something go wrong this week?", "", "step"),
    ],
)
def test_auxiliary_and_idiom_verbs_are_no_action(world, question: str, action: str, unit: str) -> None:
    q = understand(question, lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and (q.action, q.unit) == (action, unit), (question, q)


def test_a_yes_no_about_putting_a_thing_somewhere_checks_the_place(world) -> None:
    text = _ask(world, "Did you put the red cup in the fridge on Monday?")
    assert text.startswith("No: I searched") and "at the fridge" in text, text
    text = _ask(world, "Was the milk put in the fridge on Tuesday?")
    assert text.startswith("Yes: I put the milk down on the fridge"), text


@pytest.mark.parametrize(
    ("question", "starts"),
    [
        ("Tell me whether you opened the fridge on Monday", "Yes: I opened the fridge"),
        ("You grabbed the jam on Wednesday, didn't you?", "No: I searched"),
        ("Why couldn't you grab the red cup on Wednesday?", "My grasp at 14:20"),
        ("How come the red cup was not picked up the first time on Monday?", "My grasp at 16:40"),
    ],
)
def test_whether_tags_and_negated_why_questions(world, question: str, starts: str) -> None:
    text = _ask(world, question)
    assert text.startswith(starts), (question, text)


def test_why_you_did_not_keep_following_stays_a_why_question(world) -> None:
    q = understand("Why didn't you keep following me?", lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and q.kind == "why", q


@pytest.mark.parametrize(
    ("request_", "levels"),
    [
        ("Sum up Monday in a single sentence", {"semantic": 1, "specificity": 1}),
        ("Give me the highlights of Tuesday", {"semantic": 1, "specificity": 1}),
        ("Describe Wednesday at the level of tasks", {"semantic": 1}),
        ("Describe every motion of your gripper on Thursday", {"semantic": 3}),
    ],
)
def test_more_level_words(world, request_, levels) -> None:
    answer = ask(world[0], request_, at=AT)
    lv = answer.levels
    assert lv is not None and {k: getattr(lv, k) for k in levels} == levels, (request_, answer.text[-200:])


@pytest.mark.parametrize(
    ("phrase", "clock"),
    [
        ("where were you at 9 on Tuesday", "2017-04-04 09:00"),
        ("where were you at nine on Tuesday", "2017-04-04 09:00"),
        ("what were you doing at 4 on Monday", "2017-04-03 16:00"),
    ],
)
def test_a_bare_hour_before_its_day_is_a_clock_time(phrase: str, clock: str) -> None:
    w = resolve_time(phrase, at=AT, tz=TZ)
    assert w is not None and w.point is not None and clock in w.label, (phrase, w)
    assert resolve_time("were you at 2 places on Monday", at=AT, tz=TZ).point is None  # type: ignore[union-attr]


def test_where_is_a_thing_two_objects_share_says_where_each_is(world) -> None:
    _, truth = world
    text = _ask(world, "Where is the mug?")
    assert text.startswith("You may mean one of 2 things"), text
    for name in ("bluemug", "whitemug"):
        seen = truth.where_now(name, AT)
        assert seen is not None and name in text and seen.facility in text.split(name, 1)[1][:60], (
            name,
            text,
        )


@pytest.mark.parametrize(
    ("question", "starts"),
    [
        ("Any grasps go wrong on Tuesday?", "No: I searched"),
        ("Anything fail on Thursday?", "No, nothing went wrong"),
        ("You went to the basin on Thursday?", "Yes: I went to the basin"),
    ],
)
def test_a_yes_no_question_without_its_auxiliary(world, question: str, starts: str) -> None:
    text = _ask(world, question)
    assert text.startswith(starts), (question, text)


@pytest.mark.parametrize(
    "question",
    [
        "What was the point of opening the fridge at 9:13 on Tuesday?",
        "For what purpose did you open the fridge on Tuesday at 9:13?",
        "What was opening the fridge at 9:13 on Tuesday for?",
    ],
)
def test_a_purpose_asked_at_a_clock_time_is_a_why_question(world, question: str) -> None:
    text = _ask(world, question)
    assert text.startswith("I opened the fridge because"), (question, text)


def test_least_often_and_most_time_rank_the_other_way(world) -> None:
    _, truth = world
    monday = truth.window(truth.days()[0])
    visits = truth.visits(monday)
    fewest = min(visits.values())
    text = _ask(world, "Which place did you go to least often on Monday?")
    assert "least often" in text and f"{fewest} time" in text, text
    assert all(p in text.replace(" ", "") for p, n in visits.items() if n == fewest), text
    assert visits.most_common(1)[0][0] not in text.replace(" ", ""), text
    text = _ask(world, "Where did you spend the most time on Thursday?")
    assert text.startswith("I spent the most time"), text


def test_least_is_no_slip_of_last(world) -> None:
    q = understand("What was the least used thing on Monday?", lexicon=memory_lexicon(world[0]), at=AT, tz=TZ)
    assert q is not None and q.kind == "rank", q


@pytest.mark.parametrize(
    ("typed", "read"),
    [("waht", "what"), ("wher", "where"), ("grabed", "grabbed"), ("opend", "opened"), ("wipped", "wiped")],
)
def test_slips_are_read_as_the_word_meant(typed: str, read: str) -> None:
    from review_app.ask.wording import reword

    assert reword([typed], verbs=frozenset({"grabbed", "opened", "wiped", "close", "shut", "taking"})) == [
        read
    ]


@pytest.mark.parametrize(
    "word", ["here", "along", "asks", "lose", "shout", "talking", "doesn", "sent", "root"]
)
def test_real_words_are_no_slips(word: str) -> None:
    from review_app.ask.wording import reword

    assert reword([word], verbs=frozenset({"close", "shut", "taking", "spent"})) == [word]


@pytest.mark.parametrize(
    ("phrase", "label"),
    [
        ("how many tasks before 9:10 on Tuesday", "2017-04-04 00:00-09:10"),
        ("what did you do after 10:15 on Thursday", "2017-04-06 10:15-24:00"),
        ("since 2 pm on Wednesday", "2017-04-05 14:00-24:00"),
    ],
)
def test_before_or_after_a_clock_time_bounds_the_day(phrase: str, label: str) -> None:
    w = resolve_time(phrase, at=AT, tz=TZ)
    assert w is not None and w.point is None and label in w.label, (phrase, w)
    w = resolve_time("did you stop after 5 minutes on Monday", at=AT, tz=TZ)
    assert w is not None and "2017-04-03 00:00-24:00" in w.label, w


def test_a_slip_reaches_the_older_answer_paths_too(world) -> None:
    # "befor": no rule of the parser fits the question, the facts' "what before" reads the parser's words
    text = _ask(world, "waht did you do befor you wiped the island on thursday")
    assert text.startswith("Before that step"), text
    text = _ask(world, "why did the red cup grasp fial on monday")  # a swap wins over a letter short (final)
    assert text.startswith("My grasp at 16:40"), text


@pytest.mark.parametrize(
    ("question", "starts", "has"),
    [
        ("What did you open on Tuesday?", "I opened the fridge", "times"),
        ("Which things did you stir on Thursday?", "I stirred the", "with the spoon"),
        ("What did you carry over to the dining table on Thursday?", "I put the", "diningtable"),
    ],
)
def test_what_did_you_do_to_what_lists_that_actions_steps(
    world, question: str, starts: str, has: str
) -> None:
    text = _ask(world, question)
    assert text.startswith(starts) and has in text and len(text) < 1500, (question, text)


def test_a_span_between_two_clock_times() -> None:
    w = resolve_time("what happened between 10:05 and 10:20 on Thursday", at=AT, tz=TZ)
    assert w is not None and "2017-04-06 10:05-10:20" in w.label, w


@pytest.mark.parametrize(
    "question",
    [
        "When did you open the microwave on Tuesday?",
        "How long did you stay in the garage on Monday?",
        "What did you open in the garage on Tuesday?",
        "Where were you when you grabbed the toaster?",
    ],
)
def test_an_unknown_name_is_refused_by_the_new_kinds_too(world, question: str) -> None:
    text = _ask(world, question)
    assert text.startswith("I don't know which object or place you mean by '"), (question, text)


def test_verb_forms_after_the_are_no_unknown_names(world) -> None:
    assert _ask(world, "How long did the follow last?").startswith("I was following for")
    text = _ask(world, "How long did the whole day take on Monday?")
    assert text.startswith("From my first action"), text
    text = _ask(world, "When did you grab the cup on Monday?")
    assert "I grasped the redcup" in text and "I grasped the greencup" in text, text


def test_a_polite_why_is_explained_and_a_distance_is_no_narration(world) -> None:
    text = _ask(world, "Could you tell me why you stopped following?")
    assert text.startswith("I stopped following because"), text
    text = _ask(world, "How far did your base move on Monday?")
    assert text.startswith("I moved") and " m" in text and len(text) < 300, text


def test_words_near_a_question_word_do_not_change_its_meaning(world) -> None:
    lexicon = memory_lexicon(world[0])
    q = understand("What's your favourite colour?", lexicon=lexicon, at=AT, tz=TZ)
    assert q is None or q.kind != "rank", q
    q = understand("Which error code did the arm controller return?", lexicon=lexicon, at=AT, tz=TZ)
    assert q is None or q.kind != "failure", q
    q = understand("What was your favourite place on Thursday?", lexicon=lexicon, at=AT, tz=TZ)
    assert q is not None and (q.kind, q.unit) == ("rank", "place"), q


def test_how_long_the_move_took_is_the_move_and_when_without_a_day_the_last_time(world) -> None:
    text = _ask(world, "How long did the move to the sink take on Monday?")
    assert "spent" not in text and "move" in text, text
    text = _ask(world, "When did you open the fridge?")
    assert text.startswith("The last time: I opened the fridge"), text
    text = _ask(world, "How many seconds did the grasp take?")
    assert "grasp" in text and "task" not in text, text


def test_when_the_alarm_went_off_is_the_alarms_time(world) -> None:
    from datetime import datetime

    _, truth = world
    alarm = truth.event_times("Robot.task = alarm")[0]
    hhmm = datetime.fromtimestamp(alarm, truth.zone).strftime("%H:%M")
    text = _ask(world, "Where were you when the alarm sounded?")
    assert text.startswith(f"At {hhmm} on Tuesday"), text
    text = _ask(world, "What were you doing when the alarm went off?")
    assert "when the alarm went off" in text and len(text) < 600, text


@pytest.mark.parametrize(
    "question",
    [
        "At roughly what time did you open the cupboard on Thursday?",
        "Do you remember when you opened the cupboard on Thursday?",
        "At what hour did you open the cupboard on Thursday?",
    ],
)
def test_asking_for_a_time_in_other_words(world, question: str) -> None:
    from datetime import datetime

    _, truth = world
    opened = [s for s in truth.actions(truth.window(truth.days()[3]), "open") if s.place == "cupboard"]
    hhmm = datetime.fromtimestamp(opened[0].t_start, truth.zone).strftime("%H:%M")
    text = _ask(world, question)
    assert text.startswith(f"At {hhmm}") and "cupboard" in text, (question, text)


def test_up_to_now_is_the_whole_memory_not_today(world) -> None:
    assert resolve_time("how many jobs have you done up to now", at=AT, tz=TZ) is None
    _, truth = world
    opened = sum(1 for s in truth.steps if s.action == "open" and s.place == "fridge")
    assert f"{opened} times" in _ask(world, "Up to now, how many times have you opened the fridge?")
    assert _ask(world, "What did you get done today?").startswith("On Thursday")


def test_a_yes_no_about_an_order_checks_the_order(world) -> None:
    text = _ask(world, "Did you open the fridge before you grabbed the milk on Tuesday?")
    assert text.startswith("Yes: I opened the fridge") and "before I grasped the milk" in text, text
    text = _ask(world, "Did you close the fridge after you took the milk on Tuesday?")
    assert text.startswith("Yes: I closed the fridge") and "after I grasped the milk" in text, text
    text = _ask(world, "Did you put the milk down before you opened the fridge on Tuesday?")
    assert text.split()[0] in ("Yes:", "No:"), text


# --- round 2 of the blind set's lessons: slips of names and days, the work as a whole ----------


def test_a_typing_slip_in_a_kitchen_name_is_still_that_name(world) -> None:
    lexicon = memory_lexicon(world[0])
    swapped = find_mentions("did you open the firdge", lexicon)
    assert [m.names for m in swapped] == [("fridge",)] and swapped[0].score < 1.0
    vowel = find_mentions("when did you grab the plete", lexicon)
    assert vowel and "plate" in vowel[0].names, vowel
    _, truth = world
    wednesday = truth.window(truth.days()[2])
    opened = sum(1 for s in truth.actions(wednesday, "open") if s.place == "fridge")
    assert f"{opened} times" in _ask(world, "How many times did you open the firdge on Wednesday?")


def test_a_typing_slip_in_a_day_name_keeps_the_day(world) -> None:
    _, truth = world
    lexicon = memory_lexicon(world[0])
    for typed, day in (("Tusday", 1), ("Wendesday", 2)):
        q = understand(f"how many things did you pick up on {typed}", lexicon=lexicon, at=AT, tz=TZ)
        assert q is not None and q.window is not None, typed
        assert (q.window.t_from, q.window.t_to) == truth.window(truth.days()[day]), (typed, q.window.label)


def test_whether_the_robot_worked_at_all_in_a_window(world) -> None:
    _, truth = world
    for question, day, h0, h1 in (
        ("Was there any activity on Tuesday evening?", 1, 18, 24),
        ("Were you active before noon on Wednesday?", 2, 0, 12),
        ("Did you get anything done Monday night?", 0, 18, 24),
    ):
        busy = bool(truth.in_window(truth.window(truth.days()[day], h0, h1)))
        text = _ask(world, question)
        assert text.startswith("Yes:" if busy else "No:"), (question, text)


def test_whether_the_battery_ran_low_comes_from_the_causal_log(world) -> None:
    _, truth = world
    for question, day in (
        ("Did the battery get low on Tuesday?", 1),
        ("Was the battery ever low on Thursday?", 3),
    ):
        lo, hi = truth.window(truth.days()[day])
        low = any(lo <= e.t < hi for e in truth.events if e.event == "Robot.battery = low")
        text = _ask(world, question)
        assert text.startswith("Yes: my battery ran low" if low else "No:"), (question, text)


def test_how_long_the_work_took_from_beginning_to_end(world) -> None:
    from datetime import datetime

    _, truth = world
    work = truth.in_window(truth.window(truth.days()[2]))
    first = datetime.fromtimestamp(work[0].t_start, truth.zone).strftime("%H:%M:%S")
    text = _ask(world, "How long did Wednesday's work take from beginning to end?")
    assert text.startswith(f"From my first action at {first}"), text
    text = _ask(world, "On Wednesday, how much time passed between when you began and when you stopped?")
    assert text.startswith(f"From my first action at {first}"), text


def test_a_ranking_over_every_day_with_have_you(world) -> None:
    _, truth = world
    everything = (float("-inf"), AT)
    top = truth.visits(everything).most_common(1)[0][0]
    text = _ask(world, "Across all the days, which place have you been to the most?")
    assert text.startswith("The place I went to most often was the " + top), text


def test_whereabouts_and_sum_up_are_understood(world) -> None:
    lexicon = memory_lexicon(world[0])
    q = understand("What were your whereabouts at 8:25 on Monday?", lexicon=lexicon, at=AT, tz=TZ)
    assert q is not None and q.kind == "where_robot", q
    q = understand("Can you sum up Wednesday for me?", lexicon=lexicon, at=AT, tz=TZ)
    assert q is not None and q.kind == "describe", q


def test_reaching_for_a_thing_twice_asks_why_the_grasp_was_repeated(world) -> None:
    text = _ask(world, "Why did you have to reach for the red cup twice on Wednesday?")
    assert "closed empty" in text and "tried again" in text, text


def test_a_time_question_with_a_day_between_and_two_things_named(world) -> None:
    from datetime import datetime

    _, truth = world
    tuesday = truth.window(truth.days()[1])
    pours = [
        s for s in truth.actions(tuesday, "pour") if s.obj == "milk" and s.fields.get("target") == "bowl"
    ]
    hhmm = datetime.fromtimestamp(pours[0].t_start, truth.zone).strftime("%H:%M:%S")
    text = _ask(world, "Around what time on Tuesday did you pour the milk into the bowl?")
    assert text.startswith(f"At {hhmm} on Tuesday"), text
    assert "greencup" not in text and "redcup" not in text, text


def test_where_a_thing_was_last_put_down_is_that_step_s_place(world) -> None:
    _, truth = world
    puts = [s for s in truth.steps if s.action == "put-down" and s.obj == "sponge"]
    for question in (
        "Where did you last leave the sponge?",
        "Where did you set the sponge down most recently?",
    ):
        text = _ask(world, question)
        assert text.startswith("The last time I put the sponge down") and text.endswith(
            f"on the {puts[-1].place}."
        ), (question, text)
    # the bowl was poured into, never put down: said so, not its place now
    assert _ask(world, "Where did you last put the bowl down?").startswith("I did not put the bowl down")


def test_a_short_part_of_a_day_lists_its_steps_and_its_following(world) -> None:
    text = _ask(world, "What did you do on Tuesday afternoon?")
    assert "2017-04-04" in text and "I was following someone" in text, text
    text = _ask(world, "Please sum up Wednesday afternoon for me.")
    assert "2017-04-05" in text and "redcup" in text and "following" not in text, text


def test_a_brief_request_to_be_told_about_a_day_is_a_summary(world) -> None:
    text = _ask(world, "Tell me concisely about Wednesday.")
    assert text.startswith("On Wednesday, April 5 (2017-04-05)") and len(text) < 1500, text


def test_each_day_in_turn_is_a_summary_per_day(world) -> None:
    text = _ask(world, "Describe each day of this week for me.")
    for day in ("Monday", "Tuesday", "Wednesday", "Thursday"):
        assert f"On {day}," in text, (day, text[:300])


def test_narration_levels_from_landmarks_specific_and_only_durations() -> None:
    from review_app.ask import narration_levels

    levels = narration_levels(
        "Recount Monday motion by motion near the landmarks, facing direction too, be specific"
    )
    assert (levels.semantic, levels.abstraction, levels.specificity) == (3, 2, 3), levels
    levels = narration_levels("Narrate what you did on Tuesday in full detail with coordinates")
    assert (levels.semantic, levels.abstraction, levels.specificity) == (3, 1, 3), levels
    levels = narration_levels("Narrate your moves this morning, only say how long each one took")
    assert levels.specificity == 1, levels


def test_one_step_at_a_time_is_a_narration_request(world) -> None:
    lexicon = memory_lexicon(world[0])
    q = understand("Go over Monday morning one step at a time.", lexicon=lexicon, at=AT, tz=TZ)
    assert q is not None and q.kind == "narrate", q
    q = understand(
        "Narrate this morning with each primitive motion and the landmarks by it",
        lexicon=lexicon,
        at=AT,
        tz=TZ,
    )
    assert q is not None and q.kind == "narrate" and not q.unknown, q


def test_how_long_one_task_took_is_that_task_s_span(world) -> None:
    _, truth = world
    monday = [s for s in truth.in_window(truth.window(truth.days()[0]))]
    first = [s for s in monday if s.task == monday[0].task]
    text = _ask(world, "How long did the first task take on Monday?")
    assert text.startswith("My first task") and "took" in text, text
    from datetime import datetime

    end = datetime.fromtimestamp(max(s.t_stop for s in first), truth.zone).strftime("%H:%M:%S")
    assert f"to {end}" in text and f"({len(first)} steps" in text, text


def test_a_battery_question_not_about_running_low_is_not_answered_no(world) -> None:
    text = _ask(world, "Was the battery full on Monday?")
    assert not text.startswith(("No:", "Yes:")), text
    assert _ask(world, "Did your battery go flat on Tuesday?").startswith("Yes: my battery ran low"), "flat"


def test_a_ranking_after_a_leading_phrase_about_the_whole_memory(world) -> None:
    _, truth = world
    top = truth.grasps((float("-inf"), AT)).most_common(1)[0][0]
    for question in (
        "Over the entire memory, what did you pick up the most?",
        "Throughout everything, what have you grabbed most often?",
    ):
        text = _ask(world, question)
        assert text.startswith(f"The object I picked up most often was the {top}"), (question, text)


def test_batteries_in_the_plural_is_no_unknown_object(world) -> None:
    assert _ask(world, "Did the batteries run low on Tuesday?").startswith("Yes: my battery ran low")


@pytest.mark.parametrize(
    "question",
    [
        "Did you do anything strange on Tuesday morning?",
        "Were you busy cooking for the resident on Wednesday?",
        "Did you work with the therapist on Tuesday afternoon?",
    ],
)
def test_whether_it_worked_is_not_said_when_more_is_asked(world, question: str) -> None:
    # the rest of the question is not understood: no "Yes: I did 93 steps" for another question
    text = _ask(world, question)
    assert not re.match(r"(Yes|No): I (did|searched my memory)", text), (question, text)
