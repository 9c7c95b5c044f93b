"""How long the robot was at a place or held a thing, and where it was when it did something.

Answers to a :class:`~review_app.ask.intent.MemoryQuery` computed from the memory alone: a stay
at a place runs from an arrival (a move that reached it) to the next move of that episode; a hold
from a grasp that held the object to the step that put it down; "where were you when you grasped
the teapot" is the place of the matching steps; "did you follow anyone", "did an alarm go off" search
the causal log.
"""

from __future__ import annotations

import re

from review_app.memory import ActionRecord, MemoryReader

from .facts import FactAnswer
from .intent import MemoryQuery
from .plan import _said
from .recall import (
    _bounds,
    _clock,
    _Ctx,
    _day,
    _duration,
    _event_steps,
    _fact,
    _place_of,
    _say,
    _span,
    _steps,
)

__all__ = [
    "distinct",
    "followed",
    "ranked_otherwise",
    "time_at_place",
    "time_holding",
    "what_steps",
    "where_when",
]


def _episode_steps(memory: MemoryReader, r: ActionRecord) -> list[ActionRecord]:
    same = (x for x in memory.query(types=["action"], episode_id=r.episode_id) if isinstance(x, ActionRecord))
    return sorted(same, key=lambda x: float(x.t_start))


def time_at_place(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "How long were you at the sink": from each arrival there to the next move; None if no place."""
    words = q.words or q.text.lower()
    stay = r"\b(spen[dt]|stay\w*|stood|standing|wait\w*|were you|was the robot|been|remain\w*|park\w*)\b"
    if not q.places or q.action not in ("", "move") or q.objects or not re.search(stay, words):
        return None  # "how long did the move to the sink take": the move, not the stay
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    place = q.places[0]
    arrivals = [
        r
        for r in _steps(ctx, lo, hi)
        if r.name == "move" and r.outcome == "success" and r.parameter("to") == place
    ]
    if not arrivals:
        return _fact(
            f"I was not at the {_said(place)}{_span(q) or ' before now'}: I searched my memory and found no arrival there."
        )
    total = 0.0
    for r in arrivals:
        later = [x for x in _episode_steps(memory, r) if float(x.t_start) >= float(r.t_stop)]
        leave = next((x for x in later if x.name == "move"), None)
        end = (
            float(leave.t_start)
            if leave is not None
            else max([float(r.t_stop), *(float(x.t_stop) for x in later)])
        )
        total += max(0.0, min(end, hi) - float(r.t_stop))
    n = len(arrivals)
    return _fact(
        f"I spent {_duration(total)} at the {_said(place)}{_span(q)}, over {n} visit{'s' if n != 1 else ''} "
        f"(from each arrival to my next move).",
        arrivals,
    )


def time_holding(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "How long did you hold the cloth": from each grasp that held it to the step that let it go."""
    words = q.words or q.text.lower()
    names = set(q.object_names)
    if not names or not re.search(r"\b(held|hold\w*|carr\w*|in (your|my) (hand|gripper|grip)s?)\b", words):
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    grasps = [
        r
        for r in _steps(ctx, lo, hi)
        if r.name == "grasp" and r.outcome == "success" and names & set(r.parameters)
    ]
    if not grasps:
        return _fact(
            f"I did not hold the {' or '.join(_said(n) for n in sorted(names))}{_span(q) or ' before now'}: I searched my memory."
        )
    total = 0.0
    for g in grasps:
        later = [x for x in _episode_steps(memory, g) if float(x.t_start) >= float(g.t_stop)]
        release = next(
            (x for x in later if x.name in ("put-down", "grasp") and names & set(x.parameters)), None
        )
        end = (
            float(release.t_stop)
            if release is not None
            else max([float(g.t_stop), *(float(x.t_stop) for x in later)])
        )
        total += max(0.0, min(end, hi) - float(g.t_stop))
    n = len(grasps)
    said = _said(str(grasps[0].parameter("object") or sorted(names)[0]))
    return _fact(
        f"I held the {said} for {_duration(total)} in all{_span(q)}, over {n} grasp{'s' if n != 1 else ''} "
        f"(from each grasp to putting it down).",
        grasps,
    )


def where_when(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "Where were you when you grasped the teapot": the place of the matching steps; None if none named."""
    if not (q.event_action or q.event_objects or q.event_places):
        return None
    ctx = _Ctx(memory, at, tz)
    hits = _event_steps(q, ctx)
    if not hits:
        return _fact(
            f"I don't know which step you mean: I find none{_span(q) or ' before now'} that matches {q.text.strip()!r}."
        )
    places = list(dict.fromkeys(_place_of(r) for r in hits if _place_of(r)))
    first = hits[0]
    t = float(first.t_start)
    if len(hits) == 1:
        return _fact(
            f"I was at the {_said(places[0]) if places else 'same place'} when {_say(first)} at {_clock(t, ctx)} on {_day(t, ctx)}.",
            hits,
        )
    where = " and ".join(f"the {_said(p)}" for p in places)
    return _fact(
        f"At {where}: {_say(first)} {len(hits)} times{_span(q)}, first at {_clock(t, ctx)} on {_day(t, ctx)}.",
        hits,
    )


def followed(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "Did you follow anyone / raise an alarm on Tuesday?": yes with when, no after searching the log."""
    if q.kind != "yesno" or q.activity not in ("following", "alarm"):
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    events = [e for e in memory.causal_events() if lo <= float(e.t) < hi]
    if q.activity == "alarm":
        starts = [e for e in events if "alarm" in str(e.event).lower()]
        did, never = "raised an alarm", "raise an alarm"
    else:
        starts = [e for e in events if str(e.event) == "Robot.task = following"]
        did, never = "started following", "follow anyone"
    if not starts:
        return _fact(
            f"No: I searched my causal log{_span(q) or ''} ({len(events)} events) and did not {never}."
        )
    t = float(starts[0].t)
    more = f", and {len(starts) - 1} more time{'s' if len(starts) != 2 else ''}" if len(starts) > 1 else ""
    return FactAnswer(f"Yes: I {did} at {_clock(t, ctx)} on {_day(t, ctx)}{more}.", str(starts[0].event), ())


_DISTINCT = (
    r"\bhow many (?:(different|distinct|unique|separate|various) )?(places|spots|locations|facilities)\b|"
    r"\bhow many (different|distinct|unique|separate|various) (objects|things|items)\b"
)


def distinct(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "How many places did you visit", "how many different objects did you pick up": the distinct ones."""
    words = q.words or q.text.lower()
    m = re.search(_DISTINCT, words)
    if q.kind != "count" or m is None:
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    steps = [r for r in _steps(ctx, lo, hi) if r.outcome == "success"]
    if m.group(2):  # places: where it arrived
        names = [r.parameter("to") or "" for r in steps if r.name == "move"]
        what, verb = "places", "went to"
    else:
        action = q.action if q.action not in ("", "move") else "grasp"
        names = [r.parameter("object") or "" for r in steps if r.name == action]
        what, verb = "objects", {"grasp": "picked up", "put-down": "put down"}.get(action, "used")
    found = list(dict.fromkeys(n for n in names if n))
    listed = ", ".join(f"the {_said(n)}" for n in found)
    return _fact(f"I {verb} {len(found)} different {what}{_span(q)}{': ' + listed if found else ''}.", steps)


def ranked_otherwise(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """Rankings the recall's most-often does not give: the least visited place or least picked-up object
    ("least", "fewest"), and the place the robot spent the most time at; None for a most-often ranking."""
    words = q.words or q.text.lower()
    least = bool(re.search(r"\b(least|fewest|rarest|less often)\b", words))
    by_time = q.unit == "place" and bool(
        re.search(r"\b(most|longest)( of (your|my|the|its))? time\b|\bthe longest\b", words)
    )
    if q.kind != "rank" or not (least or by_time):
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    steps = [r for r in _steps(ctx, lo, hi) if r.outcome == "success"]
    if by_time:
        stays: dict[str, float] = {}
        for r in steps:
            if r.name != "move" or not r.parameter("to"):
                continue
            later = [x for x in _episode_steps(memory, r) if float(x.t_start) >= float(r.t_stop)]
            leave = next((x for x in later if x.name == "move"), None)
            end = (
                float(leave.t_start)
                if leave is not None
                else max([float(r.t_stop), *(float(x.t_stop) for x in later)])
            )
            place = str(r.parameter("to"))
            stays[place] = stays.get(place, 0.0) + max(0.0, min(end, hi) - float(r.t_stop))
        if not stays:
            return _fact(f"I went nowhere{_span(q) or ' before now'}: my memory has no arrivals there.")
        order = sorted(stays.items(), key=lambda kv: -kv[1])
        rest = ", ".join(f"the {_said(p)} ({_duration(t)})" for p, t in order[1:4])
        return _fact(
            f"I spent the most time{_span(q)} at the {_said(order[0][0])}: {_duration(order[0][1])} "
            f"(from each arrival to my next move){'; then ' + rest if rest else ''}.",
            steps,
        )
    if q.unit == "place":
        names = [str(r.parameter("to") or "") for r in steps if r.name == "move"]
        what, verb = "place", "went to"
    else:
        names = [str(r.parameter("object") or "") for r in steps if r.name == "grasp"]
        what, verb = "object", "picked up"
    counts: dict[str, int] = {}
    for n in names:
        if n:
            counts[n] = counts.get(n, 0) + 1
    if not counts:
        return _fact(f"I don't know: my memory has no steps{_span(q) or ' before now'}.")
    fewest = min(counts.values())
    low = [n for n, c in counts.items() if c == fewest]
    lead = " and ".join(f"the {_said(n)}" for n in low)
    return _fact(
        f"The {what}{'s' if len(low) > 1 else ''} I {verb} least often{_span(q)} (of those I {verb} at all): "
        f"{lead}, {fewest} time{'s' if fewest != 1 else ''}{' each' if len(low) > 1 else ''}.",
        steps,
    )


def what_steps(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "What did you open on Tuesday", "which objects did you pick up": that action's steps, grouped."""
    if q.kind != "what" or not q.action:
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    names, places = set(q.object_names), set(q.places)
    hits = [
        r
        for r in _steps(ctx, lo, hi)
        if r.name == q.action
        and r.outcome == "success"
        and (not names or names & set(r.parameters))
        and (not places or places & set(r.parameters))
    ]
    if not hits:
        return _fact(
            f"I did not {q.action.replace('-', ' ')} anything{_span(q) or ' before now'}: I searched my memory."
        )
    groups: dict[str, list[ActionRecord]] = {}
    for r in hits:
        groups.setdefault(_say(r), []).append(r)
    parts = [
        f"{said} {len(rs)} time{'s' if len(rs) != 1 else ''} (first at {_clock(float(rs[0].t_start), ctx)})"
        for said, rs in list(groups.items())[:8]
    ]
    more = f"; and {len(groups) - 8} more" if len(groups) > 8 else ""
    return _fact("; ".join(parts) + more + f"{_span(q)}.", hits)


def yesno_in_order(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """ "Did you open the fridge before you grabbed the milk?": yes only if such a step came before (after)
    a matching event step in the same episode; None where the question names no order."""
    if q.kind != "yesno" or not q.relation or not (q.event_action or q.event_objects or q.event_places):
        return None
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    events = _event_steps(q, ctx)
    if not events:
        return _fact(
            f"I don't know which step you mean: I find none{_span(q) or ' before now'} that matches "
            f"{q.text.strip()!r}."
        )
    names, places = set(q.object_names), set(q.places)
    action = q.action or ("move" if places and not names else "grasp")
    heads = [
        r
        for r in _steps(ctx, lo, hi)
        if r.name == action
        and r.outcome == "success"
        and (not names or names & set(r.parameters))
        and (not places or places & set(r.parameters))
    ]
    earlier = q.relation == "before"
    for e in events:
        for h in heads:
            if (
                h.episode_id == e.episode_id
                and (float(h.t_start) < float(e.t_start)) == earlier
                and h.id != e.id
            ):
                return _fact(
                    f"Yes: {_say(h)} at {_clock(float(h.t_start), ctx)}, {q.relation} {_say(e)} at "
                    f"{_clock(float(e.t_start), ctx)} on {_day(float(e.t_start), ctx)}.",
                    [h, e],
                )
    return _fact(
        f"No: I searched{_span(q) or ' my whole memory'}; {_say(events[0])} at {_clock(float(events[0].t_start), ctx)} "
        f"had no such step {q.relation} it in its episode.",
        events,
    )
