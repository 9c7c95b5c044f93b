"""Answers to "when did you ...?" (a :class:`~review_app.ask.intent.MemoryQuery` of kind ``when``).

Computed from the memory alone: the steps that match the question's action, objects and places
inside its window (a visit is an arrival at the place), said with their clock times; "first" and
"last" pick one, several matches are listed in order. "When did you start / finish work" is the
window's first or last step; "when did you follow" the following span of the causal log.
"""

from __future__ import annotations

import re

from review_app.memory import MemoryReader

from .facts import FactAnswer
from .intent import MemoryQuery
from .recall import (
    _activity_span,
    _bounds,
    _clock,
    _Ctx,
    _day,
    _fact,
    _involves,
    _place_of,
    _say,
    _span,
    _steps,
)

__all__ = ["answer_when"]

#: At most this many times are listed for a step done several times.
MAX_TIMES = 6

_VISIT = r"\b(visit\w*|go|went|gone|been|drive|drove|move[sd]?|travel\w*|arriv\w*|head\w*|get to|got to|come|came)\b"


def answer_when(memory: MemoryReader, q: MemoryQuery, *, at: float, tz: str) -> FactAnswer | None:
    """When the steps ``q`` names happened; None where it names no step (the older paths answer)."""
    ctx = _Ctx(memory, at, tz)
    lo, hi = _bounds(q, ctx)
    words = q.words or q.text.lower()
    if q.activity == "following":
        return _activity_span(q, ctx, "following", lo, hi)
    if q.activity == "alarm":  # "when did the alarm go off": the causal log's alarms
        alarms = [
            e for e in memory.causal_events() if lo <= float(e.t) < hi and "alarm" in str(e.event).lower()
        ]
        if not alarms:
            return _fact(f"I raised no alarm{_span(q) or ' before now'}: my causal log has none.")
        t = float(alarms[0].t)
        more = f" ({len(alarms)} alarm events in all)" if len(alarms) > 1 else ""
        return _fact(f"At {_clock(t, ctx)} on {_day(t, ctx)} I raised an alarm{more}.")
    steps = _steps(ctx, lo, hi)
    names, places = q.object_names, set(q.places)
    order = (
        "first"
        if re.search(r"\b(first|earliest|start\w*|begin\w*|began)\b", words)
        else "last"
        if re.search(r"\b(last|latest|most recent|final\w*|finish\w*|end\w*|stop\w*|done)\b", words)
        else ""
    )
    if not (q.action or names or places):
        if order and re.search(
            r"\b(work\w*|start\w*|begin\w*|began|finish\w*|end\w*|stop\w*|done|day)\b", words
        ):
            if not steps:
                return _fact(f"I did nothing{_span(q) or ' before now'}: my memory has no steps there.")
            r = steps[0] if order == "first" else max(steps, key=lambda x: float(x.t_stop))
            t = float(r.t_start) if order == "first" else float(r.t_stop)
            verb = "started" if order == "first" else "finished"
            return _fact(f"I {verb} at {_clock(t, ctx)} on {_day(t, ctx)}: {_say(r)}.", [r])
        return None
    # "when did you go to the sink", "when were you at the cooker": the arrivals there
    visit = places and q.action in ("", "move") and (bool(re.search(_VISIT, words)) or not names)
    if q.action == "move" and not (names or places):
        return None  # "when did you go": no step named
    if re.search(r"\b(see|saw|seen|notic\w*|spot\w*|observ\w*)\b", words) or (
        order and (q.action not in ("", "move") or names) and not visit
    ):
        return None  # a sighting, or the first/last time of a step: the facts' when says it
    if q.window is None and not visit:
        return None  # "when did you open the fridge": the last time, the facts' when
    hits = []
    for r in steps:
        if visit:
            if r.name != "move" or r.parameter("to") not in places:
                continue
        else:
            if q.action and r.name != q.action:
                continue
            if not _involves(r, names):
                continue
            if places and not (places & set(r.parameters) or _place_of(r) in places):
                continue
        hits.append(r)
    if len(q.objects) > 1 and (every := [r for r in hits if all(_involves(r, m) for m in q.objects)]):
        hits = every  # "pour the milk into the red cup": the steps naming both, not every milk pour
    failed = [r for r in hits if r.outcome != "success"]
    hits = failed if q.outcome == "failure" else [r for r in hits if r.outcome == "success"] or hits
    if not hits:
        return _fact(
            f"I did not do that{_span(q) or ' before now'}: I searched ({len(steps)} steps) and found no step "
            f"that matches {q.text.strip()!r}."
        )
    if order or len(hits) == 1:
        r = hits[0] if order != "last" else hits[-1]
        several = f" (the {order} of {len(hits)} times)" if len(hits) > 1 else ""
        t = float(r.t_start)
        return _fact(f"At {_clock(t, ctx)} on {_day(t, ctx)}: {_say(r)}{several}.", [r])
    groups: dict[str, list[str]] = {}  # "the cup": the red cup's grasps and the green cup's apart
    for r in hits:
        groups.setdefault(_say(r), []).append(_clock(float(r.t_start), ctx))
    parts = []
    for said, times in groups.items():
        if len(times) == 1:
            listed = times[0]
        elif len(times) <= MAX_TIMES:
            listed = ", ".join(times[:-1]) + f" and {times[-1]}"
        else:
            listed = ", ".join(times[: MAX_TIMES - 1]) + f" ... and last at {times[-1]}"
        parts.append(f"{said} {len(times)} time{'s' if len(times) != 1 else ''}: at {listed}")
    return _fact(
        "; ".join(parts) + f"{_span(q)}; the first on {_day(float(hits[0].t_start), ctx)}.",
        hits,
    )
