"""Factual questions answered by memory queries, never by a language model.

What did you do (on a day, at a time, before or after something)? When did you
first or last grasp or see an object? How often did an action succeed or fail?
How long did it take (on average)? How far did you move? Where did you put an
object? Did anything go wrong? Each answer is a sentence filled from query
results, with the records it rests on as provenance.

The memory is a :class:`review_app.memory.MemoryReader`: ``query(day=, t_from=,
t_to=, episode_id=, objects=, types=)`` returning records in time order,
``object_states(name=, t_to=, episode_id=)``, ``causal_events()``, ``episodes()``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from review_app.clock import local_time
from review_app.memory import MemoryReader

from .explanation import Provenance
from .plan import Step, _said, steps_from_records
from .plan import _phrase as phrase_step
from .questions import Anchor, ParsedQuestion
from .semantic_memory import load_semantic_memory

__all__ = ["FactAnswer", "answer_fact", "where_from_memory"]


@dataclass(frozen=True)
class FactAnswer:
    """A factual answer: the sentence, the facts it lists, what it rests on."""

    text: str
    raw: str
    provenance: tuple[Provenance, ...]
    #: The object the answer is about, when one was resolved.
    object: str = ""


_PAST = {
    "move": "moved",
    "grasp": "grasped",
    "put-down": "put down",
    "open": "opened",
    "close": "closed",
    "pour": "poured",
    "wipe": "wiped",
    "stir": "stirred",
    "shift-left": "shifted left",
    "shift-right": "shifted right",
}
_GERUND = {
    "move": "Moving",
    "grasp": "Grasping",
    "put-down": "Putting down",
    "open": "Opening",
    "close": "Closing",
    "pour": "Pouring",
    "wipe": "Wiping",
    "stir": "Stirring",
    "shift-left": "Shifting left",
    "shift-right": "Shifting right",
}
_NOUN = {"grasp": "grasps", "put-down": "put-downs", "move": "moves", "open": "openings", "close": "closings"}


def _clock(t: float, tz: str, at: float) -> str:
    when, now = local_time(t, tz), local_time(at, tz)
    if when.date() == now.date():
        return f"at {when:%H:%M:%S} today"
    if (now.date() - when.date()).days == 1:
        return f"at {when:%H:%M:%S} yesterday"
    return f"at {when:%H:%M:%S} on {when:%Y-%m-%d}"


def _record_prov(r: Any, label: str = "") -> Provenance:
    return Provenance(
        "record",
        int(getattr(r, "id", 0) or 0),
        float(r.t_start),
        float(r.t_stop),
        str(getattr(r, "episode_id", "")),
        label or str(getattr(r, "type", "")),
    )


def _window(parsed: ParsedQuestion, at: float) -> tuple[float | None, float]:
    if parsed.window is None:
        return None, at
    return parsed.window.t_from, min(parsed.window.t_to, at)


def _during(parsed: ParsedQuestion) -> str:
    return f" {parsed.window.label}" if parsed.window else ""


def _names(parsed: ParsedQuestion) -> list[str]:
    return list(dict.fromkeys(n for names in parsed.objects for n in names))


def _states(memory: MemoryReader, name: str) -> list[Any]:
    """Object states of ``name`` (none when the memory never saw it)."""
    return list(memory.object_states(name=name)) if name in set(memory.object_names()) else []


def _query(memory: MemoryReader, *, t_from: float | None, t_to: float, **kw: Any) -> list[Any]:
    return [r for r in memory.query(t_from=t_from, t_to=t_to, **kw) if float(r.t_start) <= t_to]


def _say_step(step: Step) -> str:
    sem = load_semantic_memory()
    tpl = sem.actions.get(step.name, {}).get("done", "I did " + step.name)
    text = phrase_step(tpl, step)
    if step.outcome != "success":
        text += f" ({step.outcome})"
    return text


def _involves(r: Any, names: Sequence[str]) -> bool:
    return not names or bool({str(p) for p in r.parameters} & set(names))


def _anchor_time(
    memory: MemoryReader, anchor: Anchor, at: float, t_from: float | None = None
) -> tuple[float, float, Any] | None:
    """The last step matching ``anchor`` that started in [t_from, at], as (start, stop, record)."""
    records = _query(memory, t_from=t_from, t_to=at, types=["action"])
    names = list(anchor.objects)
    hits = [r for r in records if (not anchor.action or r.name == anchor.action) and _involves(r, names)]
    if not hits:
        return None
    r = hits[-1]
    return float(r.t_start), float(r.t_stop), r


def _what(memory: MemoryReader, parsed: ParsedQuestion, at: float, tz: str) -> FactAnswer:
    t_from, t_to = _window(parsed, at)
    names = _names(parsed)
    prov: list[Provenance] = []
    lead = "I did"
    if parsed.anchor is not None:
        # the named step inside the question's window ("... the day before yesterday"), not the last of all
        found = _anchor_time(memory, parsed.anchor, t_to, t_from)
        if found is None:
            return FactAnswer(f"I don't know: I find no such step{_during(parsed)} to count from.", "", ())
        a0, a1, ar = found
        prov.append(_record_prov(ar, "anchor"))
        if parsed.anchor.relation == "after":
            t_from, lead = a1, f"After that step ({_clock(a1, tz, at)}) I did"
        else:
            t_to, lead = a0, f"Before that step ({_clock(a0, tz, at)}) I did"
            t_from = t_from if t_from is not None else a0 - 3600.0
    if t_from is not None and t_to < t_from:  # an empty window: nothing is remembered there
        return FactAnswer(f"I have no memory of that time{_during(parsed)}: I did nothing there.", "", ())
    records = [r for r in _query(memory, t_from=t_from, t_to=t_to, types=["action"]) if _involves(r, names)]
    if parsed.anchor is not None:
        records = [r for r in records if r.id != prov[0].id]
        records = records[:5] if parsed.anchor.relation == "after" else records[-5:]
    if parsed.window and parsed.window.point is not None:
        p = parsed.window.point
        active = [
            r
            for r in _query(memory, t_from=None, t_to=p + 60, types=["action"])
            if r.t_start <= p + 60 and r.t_stop >= p
        ]
        records = active or records
    if not records:
        where = _during(parsed) or " before now"
        return FactAnswer(f"I did nothing{where}: my memory has no actions there.", "", tuple(prov))
    steps = steps_from_records(records)
    shown = steps[:12]
    days = {_clock(s.t_start, tz, at).split(" ", 2)[2] for s in steps}
    if len(days) == 1:  # one day: say it once, then clock times
        parts = [f"at {_clock(s.t_start, tz, at).split(' ')[1]} {_say_step(s)}" for s in shown]
        day = f" {days.pop()}" if not parsed.window else ""
    else:
        parts, day = [f"{_clock(s.t_start, tz, at)} {_say_step(s)}" for s in shown], ""
    more = f", and {len(steps) - len(shown)} more" if len(steps) > len(shown) else ""
    count = f"{len(steps)} action{'s' if len(steps) != 1 else ''}"
    text = f"{lead} {count}{_during(parsed)}{day}: " + "; ".join(parts) + more + "."
    prov += [_record_prov(r, f"action {r.name}") for r in records]
    return FactAnswer(
        text, "; ".join(f"{r.name}({', '.join(r.parameters)}) {r.outcome}" for r in records), tuple(prov)
    )


def _when(memory: MemoryReader, parsed: ParsedQuestion, at: float, tz: str) -> FactAnswer:
    t_from, t_to = _window(parsed, at)
    names = _names(parsed)
    order = parsed.order or "last"
    if parsed.perceive == "see":
        if not names:
            return FactAnswer("I don't know which object you mean.", "", ())
        states = [
            s
            for n in names
            for s in _states(memory, n)
            if float(s.t) <= t_to and (t_from is None or s.t >= t_from)
        ]
        if not states:
            return FactAnswer(f"I have not seen the {' or '.join(names)}{_during(parsed)}.", "", ())
        s = min(states, key=lambda s: s.t) if order == "first" else max(states, key=lambda s: s.t)
        where = f" on the {s.facility}" if s.facility else (f" in my {s.held_by} hand" if s.held_by else "")
        text = f"I {order} saw the {s.name}{where} {_clock(s.t, tz, at)}."
        return FactAnswer(
            text,
            f"object state {s.name} t={s.t:.3f}",
            (Provenance("object_state", 0, s.t, s.t, str(getattr(s, "episode_id", "")), s.name),),
            s.name,
        )
    action = parsed.actions[0] if parsed.actions else "grasp"
    if action in ("grasp", "put-down"):
        kind = "grasp" if action == "grasp" else "release"
        recs = [
            r
            for r in _query(memory, t_from=t_from, t_to=t_to, types=[kind])
            if not names or r.object in names
        ]
        if recs:
            r = recs[0] if order == "first" else recs[-1]
            verb = "grasped" if kind == "grasp" else "released"
            hand = f" with my {r.hand} hand" if r.hand else ""
            return FactAnswer(
                f"I {order} {verb} the {r.object}{hand} {_clock(r.t_happen, tz, at)}.",
                f"{kind} {r.object} t={r.t_happen:.3f}",
                (_record_prov(r, f"{kind} {r.object}"),),
                r.object,
            )
    recs = [
        r
        for r in _query(memory, t_from=t_from, t_to=t_to, types=["action"])
        if r.name == action and (_involves(r, names) and _involves(r, list(parsed.places)))
    ]
    if not recs:
        what = f" the {' or '.join(names or list(parsed.places))}" if names or parsed.places else ""
        return FactAnswer(
            f"I did not {action.replace('-', ' ')}{what}{_during(parsed) or ' before now'}.", "", ()
        )
    r = recs[0] if order == "first" else recs[-1]
    step = steps_from_records([r])[0]
    return FactAnswer(
        f"The {order} time: {_say_step(step)} {_clock(r.t_start, tz, at)}.",
        f"{r.name}({', '.join(r.parameters)}) t={r.t_start:.3f}",
        (_record_prov(r, f"action {r.name}"),),
    )


def _how_often(memory: MemoryReader, parsed: ParsedQuestion, at: float, tz: str) -> FactAnswer:
    t_from, t_to = _window(parsed, at)
    names = _names(parsed)
    action = parsed.actions[0] if parsed.actions else ""
    recs = [
        r
        for r in _query(memory, t_from=t_from, t_to=t_to, types=["action"])
        if (not action or r.name == action) and _involves(r, names) and _involves(r, list(parsed.places))
    ]
    what = _PAST.get(action, "acted") if action else "did an action"
    thing = f" the {' or '.join(names)}" if names else ""
    if not recs:
        return FactAnswer(f"I never {what}{thing}{_during(parsed) or ' before now'}.", "", ())
    ok = sum(r.outcome == "success" for r in recs)
    failed = len(recs) - ok
    if parsed.outcome == "failure":
        head = f"{failed} of my {len(recs)} {_NOUN.get(action, 'actions')}{thing} failed{_during(parsed)}"
    elif parsed.outcome == "success":
        head = f"{ok} of my {len(recs)} {_NOUN.get(action, 'actions')}{thing} succeeded{_during(parsed)}"
    else:
        head = f"I {what}{thing} {len(recs)} time{'s' if len(recs) != 1 else ''}{_during(parsed)}"
    text = f"{head} ({ok} succeeded, {failed} did not)."
    return FactAnswer(
        text, f"{len(recs)} records, {ok} success", tuple(_record_prov(r, f"action {r.name}") for r in recs)
    )


def _how_long(memory: MemoryReader, parsed: ParsedQuestion, at: float, tz: str) -> FactAnswer:
    t_from, t_to = _window(parsed, at)
    names = _names(parsed)
    action = parsed.actions[0] if parsed.actions else ""
    if not action and not names:
        eps = [e for e in (memory.episodes() or [])]
        spans = []
        for e in eps:
            t0 = _get(e, "t_start", "start_time")
            t1 = _get(e, "t_stop", "end_time")
            if t0 is None or t1 is None or t0 > t_to or (t_from is not None and t1 < t_from):
                continue
            spans.append((float(t0), float(t1), str(_get(e, "episode_id") or ""), str(_get(e, "task") or "")))
        if not spans:
            return FactAnswer(
                f"I don't know: no task is in my memory{_during(parsed) or ' before now'}.", "", ()
            )
        t0, t1, eid, task = spans[-1]
        return FactAnswer(
            f"My last task{f' ({task})' if task else ''} took {t1 - t0:.1f} s, from {_clock(t0, tz, at)} to {_clock(t1, tz, at)}.",
            f"episode {eid} {t1 - t0:.3f} s",
            (Provenance("episode", 0, t0, t1, eid, task),),
        )
    recs = [
        r
        for r in _query(memory, t_from=t_from, t_to=t_to, types=["action"])
        if (not action or r.name == action) and _involves(r, names) and _involves(r, list(parsed.places))
    ]
    if not recs:
        return FactAnswer(f"I don't know: I find no such action{_during(parsed) or ' before now'}.", "", ())
    durations = [float(r.t_stop) - float(r.t_start) for r in recs]
    things = names or list(parsed.places)
    what = f"{action.replace('-', ' ') if action else 'action'}{' of the ' + ' or '.join(things) if things else ''}"
    prov = tuple(_record_prov(r, f"action {r.name}") for r in recs)
    if len(recs) == 1:
        doing = _GERUND.get(action, "The action") + (f" the {' or '.join(things)}" if things else "")
        return FactAnswer(f"{doing} took {durations[0]:.1f} s.", f"{durations[0]:.3f} s", prov)
    mean = sum(durations) / len(durations)
    text = (
        f"On average a {what} took {mean:.1f} s over {len(recs)} times{_during(parsed)} "
        f"(shortest {min(durations):.1f} s, longest {max(durations):.1f} s; the last one {durations[-1]:.1f} s)."
    )
    return FactAnswer(text, f"mean {mean:.3f} s n={len(recs)}", prov)


def _get(obj: Any, *keys: str) -> Any:
    for key in keys:
        if isinstance(obj, dict) and key in obj:
            return obj[key]
        meta = getattr(obj, "meta", None)
        if meta is not None and hasattr(meta, key):
            return getattr(meta, key)
        if hasattr(obj, key):
            return getattr(obj, key)
    return None


def _how_far(memory: MemoryReader, parsed: ParsedQuestion, at: float, tz: str) -> FactAnswer:
    t_from, t_to = _window(parsed, at)
    recs = _query(memory, t_from=t_from, t_to=t_to, types=["platform"])
    if not recs:
        return FactAnswer(f"I did not move my base{_during(parsed) or ' before now'}.", "", ())
    dist = sum(math.hypot(r.pose_stop[0] - r.pose_start[0], r.pose_stop[1] - r.pose_start[1]) for r in recs)
    text = f"I moved {dist:.1f} m{_during(parsed)}, in {len(recs)} straight platform move{'s' if len(recs) != 1 else ''}."
    return FactAnswer(text, f"{dist:.3f} m n={len(recs)}", tuple(_record_prov(r, "platform") for r in recs))


def _went_wrong(memory: MemoryReader, parsed: ParsedQuestion, at: float, tz: str) -> FactAnswer:
    t_from, t_to = _window(parsed, at)
    recs = _query(memory, t_from=t_from, t_to=t_to, types=["action"])
    bad = [r for r in recs if r.outcome != "success"]
    causal = [
        e
        for e in (memory.causal_events() or [])
        if float(e.t) <= t_to and (t_from is None or float(e.t) >= t_from) and _is_problem(str(e.event))
    ]
    sem = load_semantic_memory()
    timed = [(s.t_start, f"{_clock(s.t_start, tz, at)} {_say_step(s)}") for s in steps_from_records(bad)]
    for e in causal:
        said = sem.describe(str(e.event))[0]
        timed.append((float(e.t), f"{_clock(float(e.t), tz, at)} {said[:1].lower()}{said[1:]}"))
    parts = [text for _, text in sorted(timed)]
    prov = [_record_prov(r, f"action {r.name} {r.outcome}") for r in bad]
    prov += [
        Provenance(
            "causal",
            int(getattr(e, "id", 0) or 0),
            float(e.t),
            float(e.t),
            str(getattr(e, "episode_id", "")),
            str(e.event),
        )
        for e in causal
    ]
    if not parts:
        if not recs:
            return FactAnswer(
                f"I don't know: my memory has no actions{_during(parsed) or ' before now'}.", "", ()
            )
        return FactAnswer(
            f"Nothing went wrong{_during(parsed)}: all {len(recs)} of my actions succeeded.",
            f"{len(recs)} actions, all success",
            tuple(_record_prov(r) for r in recs),
        )
    n = len(parts)
    text = f"Yes, {n} thing{'s' if n != 1 else ''} went wrong{_during(parsed)}: " + "; ".join(parts) + "."
    return FactAnswer(text, "; ".join(parts), tuple(prov))


def _is_problem(event: str) -> bool:
    e = event.lower()
    return any(
        w in e
        for w in ("abort", "fail", "lost", "error", "collision", "battery = low", "safe = false", "= unsafe")
    )


def _episode_at(memory: MemoryReader, t: float) -> str:
    """The episode whose span holds ``t`` (the latest one, where two touch), or ""."""
    spans = [e for e in memory.episodes() if e.t_start <= t <= e.t_stop]
    return max(spans, key=lambda e: e.t_start).episode_id if spans else ""


def where_from_memory(memory: MemoryReader, names: Sequence[str], *, at: float, tz: str) -> FactAnswer:
    """Where an object is at ``at`` by the memory: its last facility, and where I put it."""
    best = None
    for n in names:
        states = [s for s in _states(memory, n) if float(s.t) <= at]
        if states and (best is None or states[-1].t > best.t):
            best = states[-1]
    if best is None:
        return FactAnswer(
            f"I don't know where the {' or '.join(names)} is: I have not seen it.",
            "",
            (),
            names[0] if names else "",
        )
    episode = _episode_at(memory, float(best.t))
    prov = [Provenance("object_state", 0, float(best.t), float(best.t), episode, best.name)]
    seen = f", last seen in episode {episode}" if episode else ""
    if best.held_by:
        text = (
            f"The {_said(best.name)} is in my {best.held_by} hand (since {_clock(best.t, tz, at)[3:]}{seen})."
        )
    else:
        text = (
            f"The {_said(best.name)} is on the {_said(best.facility)} "
            f"(as of {_clock(best.t, tz, at)[3:]}{seen})."
        )
    releases = [r for r in _query(memory, t_from=None, t_to=at, types=["release"]) if r.object == best.name]
    if releases and not best.held_by:
        r = releases[-1]
        text += f" I put it there {_clock(r.t_happen, tz, at)}."
        prov.append(_record_prov(r, f"release {r.object}"))
    return FactAnswer(
        text,
        f"{best.name} facility={best.facility} held_by={best.held_by} t={best.t:.3f}",
        tuple(prov),
        best.name,
    )


def _where(memory: MemoryReader, parsed: ParsedQuestion, at: float, tz: str) -> FactAnswer:
    names = _names(parsed)
    if not names:
        return FactAnswer("I don't know which object you mean.", "", ())
    return where_from_memory(memory, names, at=at, tz=tz)


_HANDLERS = {
    "fact.what": _what,
    "fact.when": _when,
    "fact.how_often": _how_often,
    "fact.how_long": _how_long,
    "fact.how_far": _how_far,
    "fact.went_wrong": _went_wrong,
    "where": _where,
}


def answer_fact(memory: MemoryReader, parsed: ParsedQuestion, *, at: float, tz: str = "UTC") -> FactAnswer:
    """Answer a factual question (``parsed.event`` is one of the fact.* labels) by memory queries."""
    handler = _HANDLERS.get(parsed.event)
    if handler is None:
        return FactAnswer(f"I don't know how to answer a {parsed.event!r} question from my memory.", "", ())
    return handler(memory, parsed, at, tz)
