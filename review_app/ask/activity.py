"""Whether the robot worked at all in a window, how long its work ran, and its battery.

Answers to a :class:`~review_app.ask.intent.MemoryQuery` computed from the memory alone:
"were you busy on Monday morning", "did you do anything in the evening" search the plan steps
of the window (yes with how many and when, no after searching); "how long did the morning's
work take from start to finish" runs from the first step's start to the last step's end;
"was your battery low on Tuesday" searches the causal log for the battery's state; "where did you
put the cup the last time" is the place of the last step that put it down.
"""

from __future__ import annotations

import re

from review_app.memory import MemoryReader

from .facts import FactAnswer
from .intent import _TIME_TOKEN, MemoryQuery
from .plan import _said
from .recall import _bounds, _clock, _Ctx, _day, _duration, _fact, _say, _span, _steps, _task_groups_in

__all__ = ["battery_low", "following_in", "last_put_down", "task_span", "worked_at_all", "work_span"]

#: Words asking whether the robot did any work at all ("busy", "do anything", "any work").
_ANY_WORK = (
    r"\b(busy|active|occupied|working|at work|on duty)\b|"
    r"\b(do|did|done|doing) (anything|something|any work|some work|any tasks?|any jobs?|any chores?)\b|"
    r"\b(any|some) (work|activity|tasks?|jobs?|chores?)\b|\b(work|worked)\b"
)

#: Words a question whether the robot worked may have beside its time phrase.
_AROUND_WORK = frozenset(
    "did do does were was is are have has had you i there it any ever at all get got go going on "
    "happen happening happened going robot".split()
)

#: Words asking for the span of the work: from its start to its end.
_START_TO_END = (
    r"\b(start\w*|began|begin\w*|first)\b.*\b(finish\w*|end\w*|stop\w*|last|done)\b|"
    r"\b(beginning|start) to (the )?(end|finish)\b"
)


def _plain(q: MemoryQuery) -> bool:
    """The question names no action, object, place or activity: it is about the work as a whole."""
    return not (q.action or q.objects or q.places or q.activity or q.outcome or q.relation)


def worked_at_all(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "Were you busy on Monday morning?": yes with the number of steps and when; no after searching."""
    words = q.words or q.text.lower()
    m = re.search(_ANY_WORK, words)
    if q.kind != "yesno" or not _plain(q) or q.window is None or m is None:
        return None
    rest = (words[: m.start()] + " " + words[m.end() :]).split()
    if any(w not in _AROUND_WORK and not re.fullmatch(_TIME_TOKEN, w) for w in rest):
        return None  # "anything unusual", "for the therapist": more is asked than whether it worked
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    steps = _steps(ctx, lo, hi)
    if not steps:
        return _fact(f"No: I searched my memory{_span(q)} and found no steps; I did nothing then.")
    t0, t1 = float(steps[0].t_start), max(float(r.t_stop) for r in steps)
    n = len(steps)
    return _fact(
        f"Yes: I did {n} step{'s' if n != 1 else ''}{_span(q)}, from {_clock(t0, ctx)} to {_clock(t1, ctx)} "
        f"on {_day(t0, ctx)}.",
        [steps[0], steps[-1]],
    )


def work_span(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "How long did the work take from start to finish?": the first step's start to the last's end."""
    words = q.words or q.text.lower()
    if q.kind != "duration" or not _plain(q) or not re.search(_START_TO_END, words):
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    steps = _steps(ctx, lo, hi)
    if not steps:
        return _fact(f"I don't know: my memory has no steps{_span(q) or ' before now'}.")
    t0, t1 = float(steps[0].t_start), max(float(r.t_stop) for r in steps)
    return _fact(
        f"From my first action at {_clock(t0, ctx)} to the end of my last at {_clock(t1, ctx)}{_span(q)}: "
        f"{_duration(t1 - t0)}.",
        [steps[0], steps[-1]],
    )


#: Words asking whether the battery ran low (not whether it was full or charged).
_LOW = r"\b(low|empty|flat|drain\w*|dead|died|(run|ran|running|go|went|get|got) (out|low|down|flat))\b"


#: "the first task", "your last job": one task of the window, first or last.
_NTH_TASK = r"\b(first|earliest|last|final|latest)( \w+)? (task|job|chore|errand)\b"


def task_span(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "How long did the first task take on Monday?": from that task's first step to its last's end
    (tasks as the plan grouped them)."""
    words = q.words or q.text.lower()
    m = re.search(_NTH_TASK, words)
    if q.kind != "duration" or m is None or q.objects or q.places or q.activity:
        return None
    ctx = _Ctx(memory, at, tz)
    tasks = _task_groups_in(ctx, *_bounds(q, ctx))
    if not tasks:
        return _fact(f"I don't know: my memory has no tasks{_span(q) or ' before now'}.")
    first = m.group(1) in ("first", "earliest")
    task = tasks[0] if first else tasks[-1]
    t0, t1 = float(task[0].t_start), max(float(r.t_stop) for r in task)
    which = "first" if first else "last"
    return _fact(
        f"My {which} task{_span(q)} took {_duration(t1 - t0)}, from {_clock(t0, ctx)} to {_clock(t1, ctx)} on "
        f"{_day(t0, ctx)} ({len(task)} step{'s' if len(task) != 1 else ''}; the first: {_say(task[0])}).",
        [task[0], task[-1]],
    )


def battery_low(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "Was your battery low on Tuesday?": yes with when, from the causal log; no after searching it."""
    words = q.words or q.text.lower()
    if q.kind != "yesno" or not re.search(r"\bbatter(y|ies)\b", words) or not re.search(_LOW, words):
        return None  # "was the battery full": not asked whether it ran low
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    events = [e for e in memory.causal_events() if lo <= float(e.t) < hi]
    low = [e for e in events if re.search(r"battery\b.*\blow\b", str(e.event).lower())]
    if not low:
        return _fact(
            f"No: I searched my causal log{_span(q) or ''} ({len(events)} events) and my battery never ran low."
        )
    t = float(low[0].t)
    more = f", and {len(low) - 1} more time{'s' if len(low) != 2 else ''}" if len(low) > 1 else ""
    return FactAnswer(
        f"Yes: my battery ran low at {_clock(t, ctx)} on {_day(t, ctx)}{more}.", str(low[0].event), ()
    )


def following_in(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> str:
    """A sentence saying when the robot started following someone in ``q``'s window (the causal
    log), or "" where it did not: a listing of a short part of a day names its following too."""
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    starts = [
        float(e.t)
        for e in memory.causal_events()
        if lo <= float(e.t) < hi and str(e.event) == "Robot.task = following"
    ]
    if not starts:
        return ""
    times = ", ".join(_clock(t, ctx) for t in starts)
    return f" I was following someone (following mode), starting at {times}."


#: "the last time you set it down", "where did you most recently put ...": the last put-down step.
_LAST_PUT = r"\b(last|latest|most recent\w*)\b"


def last_put_down(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "Where did you put the green cup the last time?": where the last step that put it down left
    it (the world may have moved it since); None where the question asks where it is now."""
    words = q.words or q.text.lower()
    if q.kind != "where_object" or q.action != "put-down" or not q.objects or not re.search(_LAST_PUT, words):
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    names = set(q.object_names)
    puts = [
        r
        for r in _steps(ctx, lo, hi)
        if r.name == "put-down" and r.outcome == "success" and r.parameter("object") in names
    ]
    if not puts:
        return _fact(
            f"I did not put the {_said(q.object_names[0])} down{_span(q) or ' before now'}: I searched my memory."
        )
    r = puts[-1]
    t = float(r.t_start)
    return _fact(
        f"The last time I put the {_said(r.parameter('object') or '')} down was at {_clock(t, ctx)} on {_day(t, ctx)}: "
        f"on the {_said(r.parameter('location') or '')}.",
        [r],
    )
