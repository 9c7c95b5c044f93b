"""The whole pipeline over a memory: :func:`ask`.

Question understanding (:mod:`review_app.ask.questions`), then a why-explanation
(from the causal log, :mod:`review_app.ask.explanation`, or the plan's causal
links, :mod:`review_app.ask.plan`), a factual answer (:mod:`review_app.ask.facts`,
never the language model), a location, or a narration.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass, replace
from typing import Any

from review_app.clock import clock_text, memory_zone
from review_app.domain import Domain, load_domain
from review_app.errors import QueryError, ReviewAppError
from review_app.memory import ActionRecord, MemoryReader

from .classifiers import load_examples
from .explanation import Provenance, RawExplanation, explain_event
from .facts import FactAnswer, answer_fact, where_from_memory
from .intent import MemoryQuery, reworded, understand
from .plan import explain_step, steps_from_records
from .prompt import Refiner, refine, template_answer
from .questions import Lexicon, ParsedQuestion, narration_levels, parse_question
from .recall import answer_query
from .semantic_memory import SemanticMemory, load_semantic_memory
from .time_expressions import TimeWindow, unclear_day_phrase

__all__ = ["Answer", "ask", "memory_lexicon"]


@dataclass(frozen=True)
class Answer:
    """An answer to one question, with what it rests on."""

    text: str
    #: The raw explanation or the facts the answer was made from.
    raw: str
    event: str
    role: str
    kind: str  # why | fact | narrate | where | unknown
    provenance: tuple[Provenance, ...]
    #: Verbalization levels of a narration request (narrate.Levels), else None.
    levels: Any | None = None
    refined_by: str = "template"
    #: How sure the recognizers were, and any note (time window used, levels chosen).
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        lv = self.levels
        return {
            "text": self.text,
            "raw": self.raw,
            "event": self.event,
            "role": self.role,
            "kind": self.kind,
            "refined_by": self.refined_by,
            "levels": None
            if lv is None
            else {"semantic": lv.semantic, "abstraction": lv.abstraction, "specificity": lv.specificity},
            "provenance": [p.__dict__ for p in self.provenance],
            "notes": list(self.notes),
        }


def examples_of_questions() -> tuple[str, ...]:
    """A few questions the robot can answer, one per kind, for "I don't know" answers."""
    ex = load_examples("events")
    wanted = (
        "Robot.task_abort = following",
        "action",
        "fact.what",
        "fact.when",
        "fact.how_often",
        "where",
        "narrate",
    )
    picked = []
    for label in wanted:
        qs = [q for q, lab in ex.train if lab == label]
        if qs:
            picked.append(qs[0])
    return tuple(picked)


def _dont_know(reason: str, parsed: ParsedQuestion, notes: tuple[str, ...] = ()) -> Answer:
    examples = "; ".join(f'"{q}"' for q in examples_of_questions())
    return Answer(
        text=f"I don't know: {reason}. I can answer questions such as {examples}.",
        raw="",
        event=parsed.event,
        role=parsed.role,
        kind="unknown",
        provenance=(),
        refined_by="template",
        notes=notes,
    )


@dataclass(frozen=True)
class _Context:
    memory: MemoryReader
    at: float
    tz: str
    lexicon: Lexicon
    domain: Domain
    semantic: SemanticMemory


def memory_lexicon(memory: MemoryReader, domain: Domain | None = None) -> Lexicon:
    """Names the memory and its kitchens know: objects (with kind and characteristic), places, verbs."""
    maps = tuple(sorted({e.map for e in memory.episodes() if e.map}))
    names = tuple(memory.object_names())
    return _lexicon(maps or ("armar3",), names, domain or load_domain(), memory)


def _lexicon(maps: tuple[str, ...], names: tuple[str, ...], domain: Domain, memory: MemoryReader) -> Lexicon:
    key = (maps, names, id(domain))
    if key in _LEXICONS:
        return _LEXICONS[key]
    from review_app.world import load_kitchen

    objects: dict[str, tuple[str, str]] = {}
    places: dict[str, tuple[str, ...]] = {}
    object_phrases: dict[str, tuple[str, ...]] = {}
    for name in maps:
        try:
            k = load_kitchen(name)
        except ReviewAppError:
            continue
        places.update({f: k.names.spoken(f, "en") for f in k.facilities})  # questions are English
        objects.update({n: (o.kind, o.characteristic) for n, o in k.objects.items()})
        object_phrases.update({n: k.names.spoken(n, "en") for n in k.objects})
    for n in names:
        if n not in objects:
            states = memory.object_states(name=n)
            objects[n] = (states[-1].kind, states[-1].characteristic) if states else ("", "")
    lex = Lexicon.build(objects, places, domain.verbs, object_phrases=object_phrases)
    if len(_LEXICONS) > 16:
        _LEXICONS.clear()
    _LEXICONS[key] = lex
    return lex


_LEXICONS: dict[tuple[Any, ...], Lexicon] = {}


def _causal_log(memory: MemoryReader, at: float) -> list[Any]:
    events = memory.causal_events()
    return [e for e in events if float(e.t) <= at]


def _why_event(parsed: ParsedQuestion, ctx: _Context) -> RawExplanation | None:
    return explain_event(_causal_log(ctx.memory, ctx.at), parsed.event, at=ctx.at, semantic=ctx.semantic)


def _why_action(parsed: ParsedQuestion, ctx: _Context) -> RawExplanation | None:
    """The latest executed step that matches the question's verb, object and place."""
    kwargs: dict[str, Any] = {"types": ["action"], "t_to": ctx.at}
    if parsed.window:
        kwargs.update(t_from=parsed.window.t_from, t_to=parsed.window.t_to)
    records = [
        r for r in ctx.memory.query(**kwargs) if isinstance(r, ActionRecord) and float(r.t_start) <= ctx.at
    ]
    wanted_objects = {n for names in parsed.objects for n in names}
    best = None
    for r in sorted(records, key=lambda r: float(r.t_start)):
        values = {str(p) for p in r.parameters}
        if parsed.actions and r.name not in parsed.actions:
            continue
        if wanted_objects and not values & wanted_objects:
            continue
        if parsed.places and not values & set(parsed.places):
            continue
        if (
            r.name == "move"
            and parsed.places
            and (r.parameter("to") or "") not in parsed.places
            and " from " not in f" {parsed.text.lower()} "
        ):
            continue  # "why did you move to the fridge": the move that ended there
        if not parsed.actions and not wanted_objects and not parsed.places:
            continue
        best = r
    if best is None:
        return None
    episode = best.episode_id
    plan = [r for r in ctx.memory.query(types=["action"], episode_id=episode)] if episode else records
    steps = steps_from_records(plan, ctx.domain)
    index = next(
        (s.index for s in steps if s.record_id == best.id and s.t_start == float(best.t_start)),
        next(s.index for s in steps if s.t_start == float(best.t_start) and s.name == best.name),
    )
    task = ""
    meta = ctx.memory.episode_meta(episode) if episode else None
    if meta is not None:
        task = meta.task or ""
    return explain_step(
        steps, index, domain=ctx.domain, semantic=ctx.semantic, lexicon=ctx.lexicon, task=task
    )


def _load_refiner(llm: str) -> tuple[Refiner, str] | None:
    if llm == "none":
        return None
    from .llm import load_refiner

    r = load_refiner(llm)
    return r, r.name


def ask(
    memory: MemoryReader,
    question: str,
    *,
    role: str = "auto",
    at: float | None = None,
    llm: str = "none",
    refiner: Refiner | None = None,
    refiner_name: str = "custom",
) -> Answer:
    """Answer ``question`` from ``memory`` as the robot, at time ``at`` (epoch s, default now).

    Args:
        memory: a :class:`review_app.memory.MemoryReader` (query, causal_events, object_states, episodes).
        question: the question in words.
        role: "auto" (recognized from the words) or one of therapist, technician, resident, familiar.
        at: the time of asking; only what happened before it is known.
        llm: "none" (template answers), "default" (the bundled SmolLM2 GGUF) or a path to a .gguf.
        refiner: a rephrasing callable to use instead of ``llm`` (tests use a wrong one).
        refiner_name: its name in ``refined_by``.
    """
    if not question.strip():
        raise QueryError('the question is empty; ask e.g. "Why did you stop following me?"')
    at = time.time() if at is None else float(at)
    tz = memory_zone(memory.episodes())
    dom = load_domain()
    ctx = _Context(memory, at, tz, memory_lexicon(memory, dom), dom, load_semantic_memory())
    unclear = unclear_day_phrase(question, at=at, tz=tz)
    if unclear is not None:  # a day named but not understood: never an answer over the whole memory
        return Answer(
            f"I don't know which day you mean by '{unclear}'; ask e.g. \"on Tuesday\", \"on the 4th of "
            'April", "yesterday" or "two days ago".',
            "",
            "unknown",
            role if role != "auto" else "unknown",
            "unknown",
            (),
            None,
            "template",
            (f"asked at {clock_text(at, tz)} {tz}", f"time: not understood ({unclear!r})"),
        )
    query = understand(question, lexicon=ctx.lexicon, at=at, tz=tz)
    if query is not None and query.kind == "describe" and _part_of_a_day(query, memory):
        return _listed(question, query, ctx, role)  # an hour, a short morning: the steps themselves, listed
    if query is not None and query.kind == "where_object" and query.objects and query.action == "put-down":
        from .activity import last_put_down  # "where did you put it the last time": that step's place

        if put := last_put_down(memory, query, at=at, tz=tz):
            put_notes = (
                f"query where_object, last put-down ('{query.cue}')",
                f"asked at {clock_text(at, tz)} {tz}",
            )
            shown = role if role != "auto" else "unknown"
            return Answer(
                put.text, put.raw, "where", shown, "where", put.provenance, None, "template", put_notes
            )
    if query is not None and query.kind == "where_object" and query.objects:
        parsed = parse_question(question, at=at, tz=tz, role=role, lexicon=ctx.lexicon)
        parsed = replace(parsed, kind="where", event="where", objects=query.objects)
        return _answer_where(parsed, ctx, (f"query where_object ('{query.cue}')",))
    if query is not None and "alarm" in query.cue and query.kind in ("at_time", "where_robot"):
        query = _at_the_alarm(query, ctx)  # "when the alarm went off": the alarm's time from the causal log
    if query is not None and query.kind == "at_time":  # the step at a clock time: the facts' what
        return _listed(question, query, ctx, role)
    if query is not None and query.kind not in ("why", "narrate"):
        answered = _answer_query(query, ctx, role)
        if answered is not None:
            return answered
    parsed = parse_question(question, at=at, tz=tz, role=role, lexicon=ctx.lexicon)
    words = reworded(question, lexicon=ctx.lexicon)
    if query is None and words != " ".join(re.sub(r"[^\w\- ]+", " ", question.lower()).split()):
        # a slip or a synonym ("befor you wiped"): the older paths read the parser's words, the clock the question's
        again = parse_question(words, at=at, tz=tz, role=role, lexicon=ctx.lexicon)
        if again.kind != "unknown":
            parsed = replace(again, text=question, window=parsed.window)
    if query is not None and query.kind == "why" and parsed.kind != "why" and query.words:
        # "for what reason did you wipe the island": the classifier reads the parser's words ("why ...")
        why_parsed = parse_question(query.core or query.words, at=at, tz=tz, role=role, lexicon=ctx.lexicon)
        if why_parsed.kind == "why":
            parsed = replace(why_parsed, text=question, window=parsed.window)
    if query is not None and query.kind == "narrate":
        parsed = replace(parsed, kind="narrate", event="narrate")
    notes = [
        f"event {parsed.event} (p={parsed.event_confidence:.2f})",
        f"role {parsed.role} ({'given' if parsed.role_given else f'p={parsed.role_confidence:.2f}'})",
        f"asked at {clock_text(at, tz)} {tz}",
    ]
    if parsed.window:
        notes.append(f"time: {parsed.window.label}")
    if parsed.kind == "unknown":
        return _dont_know("that is outside what I remember or can do", parsed, tuple(notes))
    if parsed.kind == "fact":
        fact = answer_fact(memory, parsed, at=at, tz=tz)
        return Answer(
            fact.text,
            fact.raw,
            parsed.event,
            parsed.role,
            "fact",
            fact.provenance,
            None,
            "template",
            tuple(notes),
        )
    if parsed.kind == "where":
        return _answer_where(parsed, ctx, tuple(notes))
    if parsed.kind == "narrate":
        return _answer_narrate(parsed, ctx, tuple(notes))

    raw = None
    if parsed.event != "action":
        raw = _why_event(parsed, ctx)
    if raw is None and (parsed.actions or parsed.objects or parsed.places):
        raw = _why_action(parsed, ctx)
    if raw is None and parsed.event == "action":
        return _dont_know(
            f"I find no step of my plans before {clock_text(at, tz)} that matches {question.strip()!r}",
            parsed,
            tuple(notes),
        )
    if raw is None:
        return _dont_know(
            f"my causal log has no event {parsed.event!r} before {clock_text(at, tz)}", parsed, tuple(notes)
        )
    text, refined_by = template_answer(raw, role=parsed.role), "template"
    loaded = (refiner, refiner_name) if refiner is not None else _load_refiner(llm)
    if loaded is not None:
        result = refine(
            raw, question=question, role=parsed.role, refiner=loaded[0], name=loaded[1], lexicon=ctx.lexicon
        )
        text, refined_by = result.text, result.refined_by
        notes += result.notes
        if result.refined_by.startswith("raw"):
            text = f"{raw.text} (I could not rephrase this without changing the facts, so these are the recorded facts.)"
    return Answer(
        text, raw.text, raw.event, parsed.role, "why", raw.provenance, None, refined_by, tuple(notes)
    )


# --------------------------------------------------------------------------- the typed query

#: Below this confidence the parser's reading is not answered: the answer says what it did not understand.
MIN_QUERY_CONFIDENCE = 0.5
_NEEDS_OBJECT = ("where_object", "why_failure")


def _answer_query(query: MemoryQuery, ctx: _Context, role: str) -> Answer | None:
    """Answer a question the rule parser read, from the memory alone (None: the older paths answer it)."""
    notes = (
        f"query {query.kind} (unit {query.unit or '-'}, confidence {query.confidence:.2f}; '{query.cue}')",
        f"asked at {clock_text(ctx.at, ctx.tz)} {ctx.tz}",
        *((f"time: {query.window.label}",) if query.window else ()),
    )
    shown_role = role if role != "auto" else "unknown"
    # "why did the grasp fail on Monday" names no object but its day: that day's failed step
    missing = (
        query.kind in _NEEDS_OBJECT
        and not query.objects
        and not (query.kind == "why_failure" and query.window)
    )
    if query.unknown and (query.confidence < MIN_QUERY_CONFIDENCE or missing):
        text = _unknown_name_text(query, ctx)
        return Answer(text, "", "unknown", shown_role, "unknown", (), None, "template", notes)
    if missing:
        text = f"I don't know which object you mean; I know {_known_objects(ctx)}."
        return Answer(text, "", "unknown", shown_role, "unknown", (), None, "template", notes)
    if query.kind == "when":
        from .when import answer_when

        fact = answer_when(ctx.memory, query, at=ctx.at, tz=ctx.tz)
    elif query.kind == "duration":  # at a place, holding a thing, else the recall's durations
        from .activity import task_span, work_span
        from .spans import time_at_place, time_holding

        fact = (
            work_span(ctx.memory, query, at=ctx.at, tz=ctx.tz)
            or task_span(ctx.memory, query, at=ctx.at, tz=ctx.tz)
            or time_at_place(ctx.memory, query, at=ctx.at, tz=ctx.tz)
            or time_holding(ctx.memory, query, at=ctx.at, tz=ctx.tz)
            or answer_query(ctx.memory, query, at=ctx.at, tz=ctx.tz)
        )
    elif query.kind == "what":  # "what did you open on Tuesday": that action's steps
        from .spans import what_steps

        fact = what_steps(ctx.memory, query, at=ctx.at, tz=ctx.tz)
    elif query.kind == "rank":  # least often, most time at; else the recall's most often
        from .spans import ranked_otherwise

        fact = ranked_otherwise(ctx.memory, query, at=ctx.at, tz=ctx.tz) or answer_query(
            ctx.memory, query, at=ctx.at, tz=ctx.tz
        )
    elif query.kind == "count":  # distinct places or objects, else the recall's counts
        from .spans import distinct

        fact = distinct(ctx.memory, query, at=ctx.at, tz=ctx.tz) or answer_query(
            ctx.memory, query, at=ctx.at, tz=ctx.tz
        )
    elif query.kind == "yesno" and (
        fact := _activity_yesno(query, ctx)
    ):  # "were you busy this morning", "was your battery low"
        pass
    elif query.kind == "yesno" and query.relation:  # "did you open the fridge before you grabbed the milk"
        from .spans import yesno_in_order

        fact = yesno_in_order(ctx.memory, query, at=ctx.at, tz=ctx.tz)
    elif query.kind == "yesno" and query.activity in ("following", "alarm"):
        from .spans import followed

        fact = followed(ctx.memory, query, at=ctx.at, tz=ctx.tz)
    elif query.kind == "where_robot" and (query.window is None or query.window.point is None):
        from .spans import where_when

        fact = where_when(ctx.memory, query, at=ctx.at, tz=ctx.tz) or answer_query(
            ctx.memory, query, at=ctx.at, tz=ctx.tz
        )
    else:
        fact = answer_query(ctx.memory, query, at=ctx.at, tz=ctx.tz)
    if fact is None:
        return None
    return Answer(
        fact.text,
        fact.raw,
        "where" if query.kind == "where_object" else f"query.{query.kind}",
        shown_role,
        "where" if query.kind == "where_object" else "fact",
        fact.provenance,
        None,
        "template",
        notes,
    )


def _listed(question: str, query: MemoryQuery, ctx: _Context, role: str) -> Answer:
    """The steps at a clock time or in a short part of a day, listed (the facts' what), with the
    following the causal log records in that part ("I was following someone from 15:00:54")."""
    from .activity import following_in

    parsed = parse_question(question, at=ctx.at, tz=ctx.tz, role=role, lexicon=ctx.lexicon)
    parsed = replace(parsed, kind="fact", event="fact.what", window=query.window or parsed.window)
    listed = answer_fact(ctx.memory, parsed, at=ctx.at, tz=ctx.tz)
    follow = following_in(ctx.memory, query, at=ctx.at, tz=ctx.tz) if query.kind == "describe" else ""
    return Answer(
        listed.text + follow,
        listed.raw + follow,
        parsed.event,
        parsed.role,
        "fact",
        listed.provenance,
        None,
        "template",
        (f"query {query.kind} ('{query.cue}')", f"asked at {clock_text(ctx.at, ctx.tz)} {ctx.tz}"),
    )


def _activity_yesno(query: MemoryQuery, ctx: _Context) -> FactAnswer | None:
    from .activity import battery_low, worked_at_all

    return battery_low(ctx.memory, query, at=ctx.at, tz=ctx.tz) or worked_at_all(
        ctx.memory, query, at=ctx.at, tz=ctx.tz
    )


#: A part of a day with more steps than this is described as a summary, not listed step by step.
MAX_LISTED_STEPS = 12


def _at_the_alarm(query: MemoryQuery, ctx: _Context) -> MemoryQuery:
    """``query`` at the first alarm of its window (the causal log's), a clock point; unchanged if none."""
    lo = query.window.t_from if query.window else float("-inf")
    hi = query.window.t_to if query.window else ctx.at
    alarms = [
        float(e.t)
        for e in ctx.memory.causal_events()
        if lo <= float(e.t) < hi and "alarm" in str(e.event).lower()
    ]
    if not alarms:
        return query
    t = alarms[0]
    label = f"when the alarm went off ({clock_text(t, ctx.tz)} {ctx.tz})"
    return replace(query, window=TimeWindow(t, min(t + 60.0, ctx.at), label, point=t, day_known=True))


def _part_of_a_day(query: MemoryQuery, memory: MemoryReader) -> bool:
    w = query.window
    if w is None or w.t_to - w.t_from >= 20 * 3600:
        return False
    return 0 < len(memory.query(types=["action"], t_from=w.t_from, t_to=w.t_to)) <= MAX_LISTED_STEPS


def _known_objects(ctx: _Context) -> str:
    names = sorted(set(ctx.memory.object_names()))
    return ", ".join(f"the {n}" for n in names[:12]) + (" and more" if len(names) > 12 else "")


def _unknown_name_text(query: MemoryQuery, ctx: _Context) -> str:
    word = query.unknown[0]
    places = sorted(set(ctx.lexicon.places.values()))
    return (
        f"I don't know which object or place you mean by '{word}'; I know the objects "
        f"{_known_objects(ctx)} and the places {', '.join(places[:12])}."
    )


# --------------------------------------------------------------------------- where and narrate


def _answer_where(parsed: ParsedQuestion, ctx: _Context, notes: tuple[str, ...]) -> Answer:
    """Route "where is X" to :func:`review_app.spatial.where`; fall back to the memory's last facility."""
    if not parsed.objects:
        return _dont_know("I do not know which object you mean", parsed, notes)
    mention = parsed.objects[0]
    candidates = [n for n in mention]
    if len(candidates) > 1:  # "the cup" with a red and a green one: where each is, not a guess
        each = [where_from_memory(ctx.memory, [n], at=ctx.at, tz=ctx.tz) for n in candidates]
        seen = [f for f in each if f.provenance]
        if len(seen) > 1:
            return Answer(
                f"You may mean one of {len(seen)} things: " + " ".join(f.text for f in seen),
                "; ".join(f.raw for f in seen),
                "where",
                parsed.role,
                "where",
                tuple(p for f in seen for p in f.provenance),
                None,
                "template (memory)",
                notes,
            )
    fact = where_from_memory(ctx.memory, candidates, at=ctx.at, tz=ctx.tz)
    text = fact.text
    how = "memory"
    located = spatial_hook(ctx.memory, fact.object or candidates[0], at=ctx.at)
    if located is not None and fact.provenance:
        text, how = located + " " + fact.text, "spatial"
    elif located is not None:  # never seen: the spatial describer falls back to the kitchen's map
        name = fact.object or candidates[0]
        text, how = (
            f"I have not seen the {name} myself; by the kitchen map: {located}",
            "spatial (kitchen map)",
        )
    return Answer(
        text, fact.raw, "where", parsed.role, "where", fact.provenance, None, f"template ({how})", notes
    )


def spatial_hook(memory: MemoryReader, name: str, *, at: float) -> str | None:
    """The spatial describer's sentence for object ``name`` at ``at``, or None where it cannot place it."""
    from review_app.spatial import where

    try:
        return str(where(memory, name, at=at).text)
    except ReviewAppError:
        return None


def _answer_narrate(parsed: ParsedQuestion, ctx: _Context, notes: tuple[str, ...]) -> Answer:
    """A request for narration in words: choose levels, time and objects, then narrate."""
    choice = narration_levels(parsed.text)
    from review_app.narrate import Levels, NarrationQuery, narrate_query

    levels = Levels(choice.semantic, choice.abstraction, choice.specificity)
    objects = tuple(dict.fromkeys(n for names in parsed.objects for n in names))
    known = set(ctx.memory.object_names() or objects)
    objects = tuple(o for o in objects if o in known)
    t_from = parsed.window.t_from if parsed.window else None
    t_to = parsed.window.t_to if parsed.window else ctx.at
    query = NarrationQuery(levels=levels, t_from=t_from, t_to=t_to, objects=objects)
    try:
        segments = narrate_query(ctx.memory, query)
    except QueryError as exc:
        return _dont_know(str(exc), parsed, notes)
    if parsed.hands:
        hand_segments = [s for s in segments if getattr(s.highlight, "hand", None) in parsed.hands]
        segments = hand_segments or segments
    chose = (
        f"(semantic level {choice.semantic}, abstraction {choice.abstraction}, specificity "
        f"{choice.specificity}: {'; '.join(choice.reasons)})"
    )
    body = " ".join(s.text for s in segments)
    prov = tuple(
        Provenance("record", rid, s.t_start, s.t_stop, "", "narration")
        for s in segments
        for rid in s.record_ids
    )
    return Answer(
        f"{body} {chose}".strip(),
        body,
        "narrate",
        parsed.role,
        "narrate",
        prov,
        levels,
        "template (narrator)",
        (*notes, chose),
    )
