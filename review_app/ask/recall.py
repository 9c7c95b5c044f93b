"""Answers to a :class:`~review_app.ask.intent.MemoryQuery`, computed from the memory alone.

Units are the ones people count in: a *task* is a run of plan steps the robot did without an
idle pause (a generated day's tasks follow each other with the robot idling in between; a
scenario episode is its one named task), a *visit* is an arrival (a move that reached its
destination), a *grasp* a grasp step that held its object. A yes/no answer says "no" only
after searching its window, and says what it searched.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from review_app.clock import local_time
from review_app.memory import ActionRecord, MemoryReader

from .explanation import Provenance
from .facts import _GERUND, FactAnswer, _is_problem, _say_step, where_from_memory
from .intent import MemoryQuery
from .plan import _said, steps_from_records
from .semantic_memory import load_semantic_memory

__all__ = ["answer_query", "tasks_of"]

#: A pause between two steps of a generated day longer than this is idling: the end of a task.
IDLE_PAUSE_S = 1.0


@dataclass(frozen=True)
class _Ctx:
    memory: MemoryReader
    at: float
    tz: str


def _bounds(q: MemoryQuery, ctx: _Ctx) -> tuple[float, float]:
    if q.window is None:
        return float("-inf"), ctx.at
    return q.window.t_from, min(q.window.t_to, ctx.at)


def _steps(ctx: _Ctx, lo: float, hi: float) -> list[ActionRecord]:
    """Plan steps that started in [lo, hi), in time order."""
    kw: dict[str, Any] = {"types": ["action"], "t_to": hi}
    if lo > float("-inf"):
        kw["t_from"] = lo
    recs = [r for r in ctx.memory.query(**kw) if isinstance(r, ActionRecord)]
    return sorted((r for r in recs if lo <= float(r.t_start) < hi), key=lambda r: float(r.t_start))


def tasks_of(memory: MemoryReader, steps: Sequence[ActionRecord]) -> list[list[ActionRecord]]:
    """The tasks ``steps`` belong to: per episode, runs of steps without an idle pause.

    A scenario episode (one named task) is one task however it paused; a
    generated day's steps are split where the robot idled more than
    :data:`IDLE_PAUSE_S` between two steps.
    """
    scenes = {e.episode_id: e.scene for e in memory.episodes()}
    out: list[list[ActionRecord]] = []
    by_episode: dict[str, list[ActionRecord]] = {}
    for r in steps:
        by_episode.setdefault(r.episode_id, []).append(r)
    for episode, recs in by_episode.items():
        recs.sort(key=lambda r: float(r.t_start))
        if scenes.get(episode) != "day":
            out.append(recs)
            continue
        run = [recs[0]]
        for prev, r in zip(recs, recs[1:], strict=False):
            if float(r.t_start) - float(prev.t_stop) > IDLE_PAUSE_S:
                out.append(run)
                run = []
            run.append(r)
        out.append(run)
    return sorted(out, key=lambda t: float(t[0].t_start))


def _task_groups_in(ctx: _Ctx, lo: float, hi: float) -> list[list[ActionRecord]]:
    """Tasks with a step starting in [lo, hi): grouped over their whole episodes, so a task that
    began before the window still counts once and is not split."""
    steps = _steps(ctx, lo, hi)
    episodes = {r.episode_id for r in steps}
    every = [r for e in episodes for r in ctx.memory.query(types=["action"], episode_id=e)]
    ids = {r.id for r in steps}
    return [
        t
        for t in tasks_of(ctx.memory, [r for r in every if isinstance(r, ActionRecord)])
        if any(r.id in ids for r in t)
    ]


def _clock(t: float, ctx: _Ctx) -> str:
    return f"{local_time(t, ctx.tz):%H:%M:%S}"


def _day(t: float, ctx: _Ctx) -> str:
    d = local_time(t, ctx.tz)
    return f"{d:%A}, {d:%B} {d.day} ({d:%Y-%m-%d})"


def _span(q: MemoryQuery) -> str:
    return f" {q.window.label}" if q.window else ""


def _duration(seconds: float) -> str:
    """1 h 5 min 3 s; 42.5 s."""
    if seconds < 60:
        return f"{seconds:.1f} s"
    h, rest = divmod(round(seconds), 3600)
    m, s = divmod(rest, 60)
    parts = [f"{h} h" if h else "", f"{m} min" if m else "", f"{s} s" if s else ""]
    return " ".join(p for p in parts if p)


def _say(r: ActionRecord) -> str:
    return _say_step(steps_from_records([r])[0])


def _prov(r: Any, label: str = "") -> Provenance:
    return Provenance(
        "record", int(r.id or 0), float(r.t_start), float(r.t_stop), str(r.episode_id), label or str(r.type)
    )


def _fact(text: str, recs: Sequence[Any] = (), raw: str = "", obj: str = "") -> FactAnswer:
    return FactAnswer(text, raw or text, tuple(_prov(r) for r in recs), obj)


def _nothing(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    return _fact(f"I don't know: my memory has no steps{_span(q) or ' before now'}.")


def _involves(r: ActionRecord, names: Sequence[str]) -> bool:
    return not names or bool(set(r.parameters) & set(names))


def _place_of(r: ActionRecord) -> str:
    return r.parameter("to") or r.parameter("location") or ""


# --------------------------------------------------------------------------- kinds


def _count(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    lo, hi = _bounds(q, ctx)
    steps = _steps(ctx, lo, hi)
    if q.unit == "task":
        tasks = _task_groups_in(ctx, lo, hi)
        n = len(tasks)
        return _fact(
            f"I did {n} task{'s' if n != 1 else ''}{_span(q)} ({len(steps)} plan steps in all).", steps
        )
    if q.unit == "visit":
        place = q.places[0]
        arrivals = [
            r for r in steps if r.name == "move" and r.outcome == "success" and r.parameter("to") == place
        ]
        n = len(arrivals)
        return _fact(f"I went to the {_said(place)} {n} time{'s' if n != 1 else ''}{_span(q)}.", arrivals)
    names = q.object_names
    if q.outcome == "failure" or re.search(r"\bsucce\w*", (q.words or q.text.lower())):
        action = q.action or ("grasp" if q.unit == "grasp" else "")
        recs = [r for r in steps if (not action or r.name == action) and _involves(r, names)]
        failed = sum(r.outcome != "success" for r in recs)
        noun = {"grasp": "grasps", "put-down": "put-downs", "move": "moves"}.get(action, "steps")
        thing = f" of the {' or '.join(_said(n) for n in names)}" if names else ""
        if q.outcome == "failure":
            return _fact(f"{failed} of my {len(recs)} {noun}{thing} failed{_span(q)}.", recs)
        return _fact(f"{len(recs) - failed} of my {len(recs)} {noun}{thing} succeeded{_span(q)}.", recs)
    if q.unit == "grasp" and not q.places or q.action == "grasp":
        grasps = [r for r in steps if r.name == "grasp" and _involves(r, names)]
        ok = [r for r in grasps if r.outcome == "success"]
        thing = f" the {' or '.join(_said(n) for n in names)}" if names else " something"
        missed = len(grasps) - len(ok)
        extra = f" ({missed} more attempt{'s' if missed != 1 else ''} missed)" if missed else ""
        return _fact(f"I picked up{thing} {len(ok)} time{'s' if len(ok) != 1 else ''}{_span(q)}{extra}.", ok)
    action = q.action or ("move" if q.places else "")
    hits = [
        r
        for r in steps
        if (not action or r.name == action)
        and _involves(r, names)
        and (not q.places or _place_of(r) in q.places)
    ]
    what = action.replace("-", " ") or "acted"
    thing = " the " + " or ".join(_said(x) for x in (*names, *q.places)) if names or q.places else ""
    n = len(hits)
    verb = {"open": "opened", "close": "closed", "wipe": "wiped", "pour": "poured", "stir": "stirred"}
    return _fact(f"I {verb.get(action, what)}{thing} {n} time{'s' if n != 1 else ''}{_span(q)}.", hits)


def _rank(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    lo, hi = _bounds(q, ctx)
    steps = _steps(ctx, lo, hi)
    if q.unit == "place":
        counts = Counter(
            r.parameter("to") or "" for r in steps if r.name == "move" and r.outcome == "success"
        )
        what, verb = "place", "went to"
    else:
        counts = Counter(
            r.parameter("object") or "" for r in steps if r.name == "grasp" and r.outcome == "success"
        )
        what, verb = "object", "picked up"
    counts.pop("", None)
    if not counts:
        return _nothing(q, ctx)
    top = counts.most_common()
    best = [name for name, n in top if n == top[0][1]]
    rest = ", ".join(f"the {_said(name)} ({n})" for name, n in top[len(best) : len(best) + 3])
    lead = " and ".join(f"the {_said(b)}" for b in best)
    tie = " (a tie)" if len(best) > 1 else ""
    return _fact(
        f"The {what} I {verb} most often{_span(q)} was {lead}{tie}: {top[0][1]} times"
        + (f"; then {rest}." if rest else "."),
        [r for r in steps],
    )


def _first_last(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    lo, hi = _bounds(q, ctx)
    steps = [
        r
        for r in _steps(ctx, lo, hi)
        if _involves(r, q.object_names)
        and (not q.action or r.name == q.action)
        and (not q.places or _place_of(r) in q.places)
    ]
    if not steps:
        return _nothing(q, ctx)
    r = steps[0] if q.kind == "first" else steps[-1]
    word = "first" if q.kind == "first" else "last"
    return _fact(f"The {word} thing I did{_span(q)} was at {_clock(float(r.t_start), ctx)}: {_say(r)}.", [r])


def _duration_of(q: MemoryQuery, ctx: _Ctx) -> FactAnswer | None:
    lo, hi = _bounds(q, ctx)
    if re.search(r"\b(on )?average\b|\busually\b|\btypically\b|\bmean\b", (q.words or q.text.lower())):
        return None  # an average per step: the facts' how long
    if q.activity == "following":
        return _activity_span(q, ctx, "following", lo, hi)
    steps = _steps(ctx, lo, hi)
    if q.action and q.action != "move" or (q.action == "move" and "driving" in (q.words or q.text.lower())):
        hits = [r for r in steps if r.name == q.action and _involves(r, (*q.object_names, *q.places))]
        if not steps:
            return _fact(f"I don't know: I find no such action{_span(q) or ' before now'}.")
        if not hits:
            return _fact(
                f"I did not {q.action.replace('-', ' ')}{_span(q) or ' before now'}: I searched my memory."
            )
        total = sum(float(r.t_stop) - float(r.t_start) for r in hits)
        if len(hits) == 1:
            things = [n for n in (hits[0].parameter("object"), hits[0].parameter("location")) if n]
            doing = _GERUND.get(q.action, "The step") + (f" the {_said(things[0])}" if things else "")
            return _fact(f"{doing} took {_duration(total)}{_span(q)}.", hits)
        return _fact(
            f"In total {_duration(total)}, over {len(hits)} "
            f"{q.action.replace('-', ' ')} step{'s' if len(hits) != 1 else ''}{_span(q)}.",
            hits,
        )
    if re.search(r"\bfirst\b.*\blast\b|\bbusy\b|\bwork(ed|ing)?\b|\bday\b", (q.words or q.text.lower())):
        if not steps:
            return _nothing(q, ctx)
        t0, t1 = float(steps[0].t_start), max(float(r.t_stop) for r in steps)
        return _fact(
            f"From my first action at {_clock(t0, ctx)} to the end of my last at {_clock(t1, ctx)}{_span(q)}: "
            f"{_duration(t1 - t0)}.",
            [steps[0], steps[-1]],
        )
    return None


def _activity_span(q: MemoryQuery, ctx: _Ctx, activity: str, lo: float, hi: float) -> FactAnswer:
    """From the causal log: when the task became ``activity`` and when it stopped or was aborted."""
    events = [
        e
        for e in ctx.memory.causal_events()
        if lo <= float(e.t) < hi or lo == float("-inf") and float(e.t) < hi
    ]
    starts = [e for e in events if str(e.event) == f"Robot.task = {activity}"]
    if not starts:
        return _fact(f"I was not {activity}{_span(q) or ' before now'}: my causal log has no such task.")
    start = starts[-1]
    after = [e for e in events if float(e.t) > float(start.t) and str(e.event).startswith("Robot.task")]
    if not after:
        return _fact(f"I started {activity} at {_clock(float(start.t), ctx)} and my log has no end to it.")
    end = after[0]
    how = "when it was aborted" if "abort" in str(end.event) else "when my task changed"
    secs = float(end.t) - float(start.t)
    return FactAnswer(
        f"I was {activity} for {_duration(secs)}, from {_clock(float(start.t), ctx)} on {_day(float(start.t), ctx)} "
        f"to {_clock(float(end.t), ctx)}, {how}.",
        f"{start.event} t={float(start.t):.3f}; {end.event} t={float(end.t):.3f}",
        tuple(
            Provenance(
                "causal",
                int(getattr(e, "id", 0) or 0),
                float(e.t),
                float(e.t),
                str(e.episode_id),
                str(e.event),
            )
            for e in (start, end)
        ),
    )


def _neighbour(ctx: _Ctx, r: ActionRecord, offset: int) -> ActionRecord | None:
    """The step ``offset`` places from ``r`` in its episode."""
    same = sorted(
        (
            x
            for x in ctx.memory.query(types=["action"], episode_id=r.episode_id)
            if isinstance(x, ActionRecord)
        ),
        key=lambda x: float(x.t_start),
    )
    k = next(i for i, x in enumerate(same) if x.id == r.id) + offset
    return same[k] if 0 <= k < len(same) else None


def _event_steps(q: MemoryQuery, ctx: _Ctx) -> list[ActionRecord]:
    lo, hi = _bounds(q, ctx)
    names = [n for names in q.event_objects for n in names]
    hits = []
    for r in _steps(ctx, lo, hi):
        if q.event_action and r.name != q.event_action:
            continue
        if q.event_outcome == "failure" and r.outcome == "success":
            continue  # "before you missed the cup": the failed grasp, not the one that held
        values = set(r.parameters)
        # every object mention must be one of the step's parameters (the cup *and* the bowl it was poured into)
        if any(not values & set(m) for m in q.event_objects):
            continue
        if q.event_places and not values & set(q.event_places):
            continue
        if not (q.event_action or names or q.event_places):
            continue
        hits.append(r)
    return hits


def _sequence(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    hits = _event_steps(q, ctx)
    if not hits:
        return _fact(
            f"I don't know which step you mean: I find none{_span(q) or ' before now'} that matches "
            f"{q.text.strip()!r}."
        )
    anchor = hits[0] if q.kind == "after" else hits[-1]
    other = _neighbour(ctx, anchor, 1 if q.kind == "after" else -1)
    said = _say(anchor)
    if other is None:
        edge = "the last step" if q.kind == "after" else "the first step"
        return _fact(
            f"That ({said}, at {_clock(float(anchor.t_start), ctx)}) was {edge} of that task.", [anchor]
        )
    lead = "Right after" if q.kind == "after" else "Just before"
    several = (
        f" (the {'first' if q.kind == 'after' else 'last'} of {len(hits)} such steps)"
        if len(hits) > 1
        else ""
    )
    return _fact(
        f"{lead} that ({said} at {_clock(float(anchor.t_start), ctx)} on {_day(float(anchor.t_start), ctx)}{several}), at "
        f"{_clock(float(other.t_start), ctx)}: {_say(other)}.",
        [anchor, other],
    )


def _where_robot(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    if q.window is None or q.window.point is None:
        if q.kind == "where_robot" and q.event_action:
            return _sequence(q, ctx)
        return _fact('I don\'t know which time you mean: ask e.g. "Where were you yesterday at 10:15?"')
    p = q.window.point
    steps = _steps(ctx, float("-inf"), p + 1)
    active = [r for r in steps if float(r.t_start) <= p < float(r.t_stop)]
    when = f"at {local_time(p, ctx.tz):%H:%M} on {_day(p, ctx)}"
    if active and active[-1].name == "move":
        r = active[-1]
        return _fact(
            f"{when[0].upper()}{when[1:]} I was on my way from the {_said(r.parameter('from') or '?')} "
            f"to the {_said(r.parameter('to') or '?')}.",
            [r],
        )
    if active and (place := active[-1].parameter("location")):
        return _fact(
            f"{when[0].upper()}{when[1:]} I was at the {_said(place)}: {_say(active[-1])}.", active[-1:]
        )
    episodes = [e for e in ctx.memory.episodes() if e.t_start <= p <= e.t_stop]
    if not episodes:
        return _fact(f"I don't know: my memory has nothing {when}; I was not recording then.")
    arrivals = [
        r
        for r in steps
        if r.episode_id == episodes[-1].episode_id
        and r.name == "move"
        and r.outcome == "success"
        and float(r.t_stop) <= p
    ]
    if arrivals:
        r = arrivals[-1]
        return _fact(
            f"{when[0].upper()}{when[1:]} I was at the {_said(r.parameter('to') or '?')}, idle between tasks "
            f"(I had arrived at {_clock(float(r.t_stop), ctx)}).",
            [r],
        )
    later = [r for r in steps if r.episode_id == episodes[-1].episode_id]
    first = later[0] if later else None
    if first is not None and (place := first.parameter("from") or first.parameter("location")):
        return _fact(
            f"{when[0].upper()}{when[1:]} I was at the {_said(place)}, where my next step began.", [first]
        )
    return _fact(f"I don't know where I was {when}: no step of that episode says.")


def _cause_of(r: ActionRecord, ctx: _Ctx) -> str:
    """Why a step failed, from the records around it."""
    if r.name == "grasp":
        obj = r.parameter("object") or ""
        held = [
            g
            for g in ctx.memory.query(
                types=["grasp"], t_from=float(r.t_start) - 0.5, t_to=float(r.t_stop) + 0.5
            )
            if float(r.t_start) - 0.5 <= float(g.t_start) <= float(r.t_stop) + 0.5
        ]
        if not any(getattr(g, "object", "") == obj for g in held):
            return f"my gripper closed empty: it missed the {_said(obj)}, and no grasp of it was registered"
        return f"the grasp of the {_said(obj)} did not hold"
    if r.outcome == "aborted":
        events = _abort_events(r, ctx)
        if events:
            e = events[-1]
            causes = ", ".join(_describe(c) for c in getattr(e, "causes", ()) or ())
            return f"{_describe(str(e.event))}" + (f", because {causes}" if causes else "")
        return "the step was aborted"
    return f"it ended in {r.outcome}"


def _abort_events(r: ActionRecord, ctx: _Ctx) -> list[Any]:
    """The causal log's aborts around an aborted step (the abort that ended it)."""
    if r.outcome != "aborted":
        return []
    return [
        e
        for e in ctx.memory.causal_events()
        if float(r.t_start) - 60 <= float(e.t) <= float(r.t_stop) + 5 and "abort" in str(e.event)
    ]


def _describe(event: str) -> str:
    said = load_semantic_memory().describe(event)[0].rstrip(".")
    return said[:1].lower() + said[1:]


def _failures(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    """Failed and aborted steps with their causes, and problems of the causal log no failed step explains."""
    lo, hi = _bounds(q, ctx)
    steps = _steps(ctx, lo, hi)
    bad = [r for r in steps if r.outcome != "success"]
    events = [e for e in ctx.memory.causal_events() if lo <= float(e.t) < hi and _is_problem(str(e.event))]
    explained: set[str] = set()
    for r in bad:
        for e in _abort_events(r, ctx):
            explained |= {str(e.event), *map(str, getattr(e, "causes", ()) or ())}
    loose = [e for e in events if str(e.event) not in explained]
    if not bad and not loose:
        if not steps:
            return _fact(f"I don't know: my memory has no actions{_span(q) or ' before now'}.")
        ok = "Yes" if q.polarity == "ok" else "No"  # "did everything go well?": yes, nothing went wrong
        return _fact(f"{ok}, nothing went wrong{_span(q)}: all {len(steps)} of my steps succeeded.", steps)
    timed = [
        (
            float(r.t_start),
            f"at {_clock(float(r.t_start), ctx)} on {_day(float(r.t_start), ctx)} {_say(r)}: {_cause_of(r, ctx)}",
        )
        for r in bad
    ]
    timed += [
        (float(e.t), f"at {_clock(float(e.t), ctx)} on {_day(float(e.t), ctx)} {_describe(str(e.event))}")
        for e in loose
    ]
    parts = [text for _, text in sorted(timed)]
    n = len(parts)
    text = f"{'No' if q.polarity == 'ok' else 'Yes'}, {n} thing{'s' if n != 1 else ''} went wrong{_span(q)}: "
    text += "; ".join(parts) + "."
    causal = tuple(
        Provenance(
            "causal", int(getattr(e, "id", 0) or 0), float(e.t), float(e.t), str(e.episode_id), str(e.event)
        )
        for e in loose
    )
    return FactAnswer(text, "; ".join(parts), tuple(_prov(r) for r in bad) + causal)


def _why_failure(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    lo, hi = _bounds(q, ctx)
    names = q.object_names
    bad = [
        r
        for r in _steps(ctx, lo, hi)
        if r.outcome != "success" and _involves(r, names) and (not q.action or r.name == q.action)
    ]
    if not bad:
        thing = f" with the {' or '.join(_said(n) for n in names)}" if names else ""
        return _fact(
            f"No step{thing} failed{_span(q) or ' before now'}: I searched my memory and found none."
        )
    r = bad[0]
    retry = next(
        (
            x
            for x in _steps(ctx, float(r.t_stop), hi + 3600)
            if x.episode_id == r.episode_id and x.name == r.name and x.parameters == r.parameters
        ),
        None,
    )
    text = f"My {r.name.replace('-', ' ')} at {_clock(float(r.t_start), ctx)} on {_day(float(r.t_start), ctx)} failed because {_cause_of(r, ctx)}."
    if retry is not None:
        text += f" I tried again at {_clock(float(retry.t_start), ctx)} and that attempt {'succeeded' if retry.outcome == 'success' else 'failed too'}."
    return _fact(text, [x for x in (r, retry) if x is not None])


def _yesno(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    lo, hi = _bounds(q, ctx)
    steps = _steps(ctx, lo, hi)
    searched = f"I searched{_span(q) or ' my whole memory'} ({len(steps)} steps)"
    if q.activity == "abort" or q.outcome == "failure":
        if q.activity == "abort":
            bad = [r for r in steps if r.outcome == "aborted"]
        else:
            bad = [r for r in steps if r.outcome != "success" and (q.unit != "grasp" or r.name == "grasp")]
        if bad:
            return _fact(
                "Yes: "
                + "; ".join(
                    f"at {_clock(float(r.t_start), ctx)} on {_day(float(r.t_start), ctx)} {_say(r)}: {_cause_of(r, ctx)}"
                    for r in bad
                )
                + ".",
                bad,
            )
        what = (
            "aborted" if q.activity == "abort" else ("failed grasp" if q.unit == "grasp" else "failed step")
        )
        return _fact(f"No: {searched} and found no {what}.", steps)
    if q.unit == "visit" and q.places:
        place = q.places[0]
        arrivals = [
            r for r in steps if r.name == "move" and r.outcome == "success" and r.parameter("to") == place
        ]
        if arrivals:
            n = len(arrivals)
            return _fact(
                f"Yes: I went to the {_said(place)} {n} time{'s' if n != 1 else ''}{_span(q)}, first at {_clock(float(arrivals[0].t_stop), ctx)}.",
                arrivals,
            )
        return _fact(f"No: {searched} and never went to the {_said(place)}.", steps)
    names = q.object_names
    if names:
        action = q.action if q.action not in ("", "move") else "grasp"
        done = [r for r in steps if r.name == action and r.outcome == "success"]
        hits = [r for r in done if _involves(r, names) and _involves(r, q.places)]  # "put in the fridge"
        said = " or ".join(_said(n) for n in names)
        if hits:
            return _fact(
                f"Yes: {_say(hits[0])} at {_clock(float(hits[0].t_start), ctx)}"
                + (f", and {len(hits) - 1} more time{'s' if len(hits) != 2 else ''}" if len(hits) > 1 else "")
                + ".",
                hits,
            )
        said += f" at the {_said(q.places[0])}" if q.places else ""
        return _fact(f"No: {searched} and did not {action.replace('-', ' ')} the {said}.", steps)
    if q.places:
        hits = [r for r in steps if _place_of(r) in q.places and (not q.action or r.name == q.action)]
        if hits:
            return _fact(f"Yes: {_say(hits[0])} at {_clock(float(hits[0].t_start), ctx)}.", hits)
        return _fact(f"No: {searched} and found nothing at the {_said(q.places[0])}.", steps)
    if q.action:
        hits = [r for r in steps if r.name == q.action and r.outcome == "success"]
        if hits:
            return _fact(f"Yes: {_say(hits[0])} at {_clock(float(hits[0].t_start), ctx)}.", hits)
        return _fact(f"No: {searched} and did not {q.action.replace('-', ' ')} anything.", steps)
    return _fact(
        'I don\'t understand what you want me to check; ask e.g. "Did you open the fridge yesterday?"'
    )


def _summary(q: MemoryQuery, ctx: _Ctx) -> FactAnswer:
    """A few sentences per day of the window, each starting with its day."""
    lo, hi = _bounds(q, ctx)
    steps = _steps(ctx, lo, hi)
    if not steps:
        return _fact(f"I did nothing{_span(q) or ' before now'}: my memory has no steps there.")
    days: dict[str, list[ActionRecord]] = {}
    for r in steps:
        days.setdefault(_day(float(r.t_start), ctx), []).append(r)
    kitchens = {e.episode_id: e.map for e in ctx.memory.episodes()}
    parts = []
    for day, recs in list(days.items())[:7]:
        tasks = _task_groups_in(ctx, float(recs[0].t_start), float(recs[-1].t_start) + 1)
        visits = Counter(r.parameter("to") for r in recs if r.name == "move" and r.outcome == "success")
        grasps = Counter(r.parameter("object") for r in recs if r.name == "grasp" and r.outcome == "success")
        bad = [r for r in recs if r.outcome != "success"]
        where = ", ".join(sorted({kitchens.get(r.episode_id, "") for r in recs} - {""}))
        text = (
            f"On {day}{f' in the {where} kitchen' if where else ''} I worked from {_clock(float(recs[0].t_start), ctx)} "
            f"to {_clock(max(float(r.t_stop) for r in recs), ctx)}: {len(tasks)} tasks in {len(recs)} steps."
        )
        if visits:
            text += f" I went most often to the {_said(visits.most_common(1)[0][0] or '')}"
            text += f" and picked up the {_said(grasps.most_common(1)[0][0] or '')} most." if grasps else "."
        text += (
            f" {len(bad)} thing{'s' if len(bad) != 1 else ''} went wrong: {'; '.join(_say(r) for r in bad)}."
            if bad
            else " Nothing went wrong."
        )
        parts.append(text)
    more = f" ({len(days) - 7} more days not shown.)" if len(days) > 7 else ""
    return _fact(" ".join(parts) + more, steps)


def answer_query(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """The answer to ``q`` from ``memory``; None where the kind is left to the older paths."""
    ctx = _Ctx(memory, at, tz)
    if q.kind == "where_object":
        return where_from_memory(memory, list(q.object_names), at=at, tz=tz)
    handler = {
        "count": _count,
        "rank": _rank,
        "first": _first_last,
        "last": _first_last,
        "duration": _duration_of,
        "before": _sequence,
        "after": _sequence,
        "where_robot": _where_robot,
        "failure": _failures,
        "why_failure": _why_failure,
        "yesno": _yesno,
        "describe": _summary,
    }.get(q.kind)
    return handler(q, ctx) if handler is not None else None
