"""Why did you ...? The causal log, semantic memory, raw explanations, the fact guard.

Follows the CORTEX paper (sections 4 and 5.2): the causal log records events
with their causes (Table 2); the semantic memory describes each event pattern
(Table 1, ``data/semantic_memory.toml``); cause-effect extraction finds the most
recent occurrence of the asked event before the time of asking and builds the
*raw explanation* ("Cause: ... Effect: ..."). A language model may rephrase it
for the asker's role (:mod:`review_app.ask.llm`), but only through
:func:`check_rephrasing` (:mod:`review_app.ask.guard`), which compares the structure
of the two: every cause and the effect must still be there, with who did what
to whom and what was negated, and nothing (no event, object, place, number or
time) may appear that the facts lack, whatever the question says.

Beside the causal log, causal links come from the executed plan itself: the
domain file (``data/domain.toml``) gives each action's preconditions and
effects; every precondition links to the latest earlier step whose effect made
it true (an *enabler*), and a step's ``demands`` link to the later step that
restores them (a *demander*, Lindner and Olz). "Why did you open the fridge?" is
answered by what came next.

:func:`ask` is the whole pipeline over a memory: question understanding
(:mod:`review_app.ask.questions`), then a why-explanation, a factual answer
(:mod:`review_app.ask.facts`, never the LLM), a location, or a narration.
"""

from __future__ import annotations

import re
import time
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import datetime
from functools import lru_cache
from pathlib import Path
from typing import Any, Protocol
from zoneinfo import ZoneInfo

from review_app.ask.guard import GuardResult, check_rephrasing
from review_app.ask.questions import Lexicon, ParsedQuestion, load_examples, narration_levels, parse_question
from review_app.errors import DataFileError, QueryError, ReviewAppError, UnknownNameError
from review_app.paths import data_dir

__all__ = [
    "Answer",
    "ActionSchema",
    "CausalLink",
    "Cause",
    "Domain",
    "EventDescription",
    "GuardResult",
    "Provenance",
    "RawExplanation",
    "Refiner",
    "SemanticMemory",
    "Step",
    "ask",
    "check_rephrasing",
    "explain_event",
    "explain_step",
    "first_person",
    "load_domain",
    "load_semantic_memory",
    "plan_links",
    "refine",
    "steps_from_records",
    "template_answer",
    "tidy",
]


# ---------------------------------------------------------------------------
# Semantic memory
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class EventDescription:
    """One event pattern of the semantic memory and how to describe it."""

    pattern: str
    description: str
    #: Groups of words a rephrasing must keep (one word of each group); may hold {slots}.
    keywords: tuple[tuple[str, ...], ...]
    regex: re.Pattern[str] = field(compare=False, repr=False)


_SMALL = (
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
)


def _spell(value: str) -> str:
    """Small counts as words ("3" -> "three"), as the paper's raw answers write them."""
    return _SMALL[int(value)] if value.isdigit() and int(value) < len(_SMALL) else value


def _compile(pattern: str) -> re.Pattern[str]:
    parts = re.split(r"\{(\w+)\}", pattern)
    out = ""
    for i, part in enumerate(parts):
        out += rf"(?P<{part}>[\w.\-]+)" if i % 2 else re.escape(part).replace(r"\ ", r"\s*")
    return re.compile(rf"^\s*{out}\s*$")


@dataclass(frozen=True)
class SemanticMemory:
    """Descriptions of event patterns and of plan actions."""

    events: tuple[EventDescription, ...]
    #: action -> {"done": ..., "enable": ..., "demand": ...} templates with {meaning} slots.
    actions: Mapping[str, Mapping[str, str]]
    #: action -> how a later step is named inside an enable sentence.
    next_phrases: Mapping[str, str]
    path: Path | None = None

    def match(self, event: str) -> tuple[EventDescription, dict[str, str]] | None:
        """The first pattern that matches ``event`` and its slot values."""
        for desc in self.events:
            if m := desc.regex.match(event):
                return desc, {k: _spell(v.replace("_", " ")) for k, v in m.groupdict().items()}
        return None

    def pattern_matches(self, pattern: str, event: str) -> bool:
        return bool(_compile(pattern).match(event))

    def describe(self, event: str) -> tuple[str, tuple[tuple[str, ...], ...]]:
        """The description of ``event`` and its keyword groups (slots filled).

        An event no pattern describes is spelled out from its own name, so a
        new event in a log is explained (plainly) rather than dropped.
        """
        found = self.match(event)
        if found is None:
            words = re.sub(r"[_.()=]+", " ", event).strip()
            content = [w for w in words.split() if len(w) > 2][:1] or [words]
            return words[:1].upper() + words[1:], ((content[0].lower(),),)
        desc, slots = found
        text = desc.description.format(**slots)
        keywords = tuple(tuple(w.format(**slots).lower() for w in group) for group in desc.keywords)
        return text, keywords


def load_semantic_memory(path: Path | None = None) -> SemanticMemory:
    """Read ``data/semantic_memory.toml`` (or ``path``)."""
    return _semantic_memory(path or data_dir("data") / "semantic_memory.toml")


@lru_cache(maxsize=4)
def _semantic_memory(path: Path) -> SemanticMemory:
    doc = _read_toml(path, "semantic memory")
    events = []
    for i, entry in enumerate(doc.get("events", [])):
        try:
            pattern, description = str(entry["pattern"]), str(entry["description"])
        except (KeyError, TypeError) as exc:
            raise DataFileError(f"{path}: events[{i}] needs 'pattern' and 'description'") from exc
        groups = tuple(tuple(str(w) for w in g) for g in entry.get("keywords", []))
        events.append(EventDescription(pattern, description, groups, _compile(pattern)))
    if not events:
        raise DataFileError(f"{path}: no [[events]] entries")
    actions = {str(k): {str(a): str(b) for a, b in v.items()} for k, v in doc.get("actions", {}).items()}
    return SemanticMemory(
        tuple(events), actions, {str(k): str(v) for k, v in doc.get("next", {}).items()}, path
    )


def _read_toml(path: Path, what: str) -> dict[str, Any]:
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise DataFileError(f"{path}: {what} file not found") from exc
    except tomllib.TOMLDecodeError as exc:
        raise DataFileError(f"{path}: not valid TOML: {exc}") from exc


# ---------------------------------------------------------------------------
# Raw explanations from the causal log
# ---------------------------------------------------------------------------


class CausalEventLike(Protocol):
    t: float
    event: str
    causes: tuple[str, ...]


@dataclass(frozen=True)
class Provenance:
    """What an answer rests on: a record, a causal event or an object state, and its time span."""

    kind: str  # "record", "causal", "object_state", "episode"
    id: int
    t_start: float
    t_stop: float
    episode_id: str = ""
    label: str = ""


@dataclass(frozen=True)
class Cause:
    """One cause of a raw explanation."""

    event: str
    description: str
    #: Word groups a rephrasing must keep to still state this cause.
    keywords: tuple[tuple[str, ...], ...]
    provenance: tuple[Provenance, ...] = ()


@dataclass(frozen=True)
class RawExplanation:
    """The paper's raw explanation: the causes and the effect, in plain sentences."""

    event: str
    effect: str
    causes: tuple[Cause, ...]
    t: float
    provenance: tuple[Provenance, ...]
    #: Word groups a rephrasing must keep to still state the effect (as for a cause).
    effect_keywords: tuple[tuple[str, ...], ...] = ()

    @property
    def text(self) -> str:
        causes = " ".join(_sentence(c.description) for c in self.causes) or "None recorded."
        return f"Cause: {causes} Effect: {_sentence(self.effect)}"


def _sentence(text: str) -> str:
    text = text.strip()
    text = text[:1].upper() + text[1:]
    return text if text.endswith((".", "!", "?")) else text + "."


def _split_causes(causes: Iterable[str]) -> list[str]:
    out: list[str] = []
    for c in causes:
        for part in re.split(r"\s*(?:∧|&&|\band\b)\s*", c):
            if part.strip() and part.strip() != "-":
                out.append(part.strip())
    return out


def _causal_provenance(ev: Any, index: int) -> Provenance:
    return Provenance(
        "causal",
        int(getattr(ev, "id", index) or index),
        float(ev.t),
        float(ev.t),
        str(getattr(ev, "episode_id", "")),
        str(ev.event),
    )


def explain_event(
    log: Sequence[CausalEventLike],
    pattern: str,
    *,
    at: float,
    semantic: SemanticMemory | None = None,
) -> RawExplanation | None:
    """Cause-effect extraction: the latest event matching ``pattern`` at or before ``at``.

    The causes' descriptions come from the semantic memory; each cause also
    cites its own latest log entry before the effect, when the log has one.
    Returns None when the log holds no such event before ``at``.
    """
    sem = semantic or load_semantic_memory()
    regex = _compile(pattern)
    order = sorted(range(len(log)), key=lambda i: float(log[i].t))
    hits = [i for i in order if float(log[i].t) <= at and regex.match(str(log[i].event))]
    if not hits:
        return None
    i = hits[-1]
    ev = log[i]
    effect, effect_keywords = sem.describe(str(ev.event))
    causes = []
    for name in _split_causes(ev.causes):
        text, keywords = sem.describe(name)
        own = [j for j in order if float(log[j].t) <= float(ev.t) and str(log[j].event) == name and j != i]
        cited = (_causal_provenance(log[own[-1]], own[-1]),) if own else ()
        causes.append(Cause(name, text, keywords, cited))
    prov = (_causal_provenance(ev, i),) + tuple(p for c in causes for p in c.provenance)
    return RawExplanation(str(ev.event), effect, tuple(causes), float(ev.t), prov, effect_keywords)


# ---------------------------------------------------------------------------
# Causal links from the plan
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class ActionSchema:
    """An action of the domain: parameter meanings, preconditions, effects, demands."""

    name: str
    parameters: tuple[str, ...]
    preconditions: tuple[str, ...]
    effects: tuple[str, ...]
    demands: tuple[str, ...]
    verbs: tuple[str, ...]


@dataclass(frozen=True)
class Domain:
    actions: Mapping[str, ActionSchema]
    path: Path | None = None

    def schema(self, name: str) -> ActionSchema:
        if name not in self.actions:
            raise UnknownNameError("action", name, tuple(self.actions))
        return self.actions[name]

    @property
    def verbs(self) -> dict[str, list[str]]:
        return {a.name: [a.name, *a.verbs] for a in self.actions.values()}


def load_domain(path: Path | None = None) -> Domain:
    """Read ``data/domain.toml`` (or ``path``)."""
    return _domain(path or data_dir("data") / "domain.toml")


_CONDITION = re.compile(r"^(not\s+)?([\w\-]+)\(([^)]*)\)$")


@lru_cache(maxsize=4)
def _domain(path: Path) -> Domain:
    doc = _read_toml(path, "domain")
    actions = {}
    for name, t in doc.get("actions", {}).items():
        if not isinstance(t, dict) or "parameters" not in t:
            raise DataFileError(f"{path}: [actions.{name}] needs 'parameters'")
        params = tuple(str(p) for p in t["parameters"])
        lists = {}
        for key in ("preconditions", "effects", "demands"):
            items = tuple(str(c).strip() for c in t.get(key, []))
            for c in items:
                m = _CONDITION.match(c)
                if not m or (m.group(1) and key != "effects"):
                    raise DataFileError(f"{path}: [actions.{name}] {key}: bad condition {c!r}")
                for var in re.findall(r"\?(\w+)", c):
                    if var not in params:
                        raise DataFileError(
                            f"{path}: [actions.{name}] {key} {c!r} uses ?{var}; parameters are {', '.join(params)}"
                        )
            lists[key] = items
        verbs = tuple(str(v) for v in t.get("verbs", []))
        actions[name] = ActionSchema(
            name, params, lists["preconditions"], lists["effects"], lists["demands"], verbs
        )
    if not actions:
        raise DataFileError(f"{path}: no [actions.<name>] tables")
    return Domain(actions, path)


@dataclass(frozen=True)
class Step:
    """One executed plan step, with its parameters bound by meaning."""

    index: int
    name: str
    bindings: Mapping[str, str]
    t_start: float
    t_stop: float
    outcome: str = "success"
    record_id: int = 0
    episode_id: str = ""

    def provenance(self) -> Provenance:
        return Provenance(
            "record", self.record_id, self.t_start, self.t_stop, self.episode_id, f"action {self.name}"
        )


@dataclass(frozen=True)
class CausalLink:
    """``producer``'s effect ``condition`` enabled ``consumer``, or demanded it."""

    producer: int
    consumer: int
    condition: str
    kind: str  # "enable" or "demand"


def steps_from_records(records: Iterable[Any], domain: Domain | None = None) -> list[Step]:
    """Plan steps from action records (or PlanSteps), in time order.

    Parameters are bound by the record's ``parameter_roles`` when it has them,
    otherwise by position through the domain's parameter list.
    """
    dom = domain or load_domain()
    out: list[Step] = []
    for r in sorted(records, key=lambda r: (float(r.t_start), float(r.t_stop))):
        params = tuple(str(p) for p in r.parameters)
        roles = tuple(getattr(r, "parameter_roles", ()) or ())
        if not roles and r.name in dom.actions:
            roles = dom.actions[r.name].parameters
        bindings = {role: value for role, value in zip(roles, params, strict=False)}
        out.append(
            Step(
                len(out),
                str(r.name),
                bindings,
                float(r.t_start),
                float(r.t_stop),
                str(getattr(r, "outcome", "success")),
                int(getattr(r, "id", 0) or 0),
                str(getattr(r, "episode_id", "")),
            )
        )
    return out


def _ground(condition: str, bindings: Mapping[str, str]) -> tuple[bool, str] | None:
    """(negated, "pred(a, b)") with variables bound; None if a variable is unbound."""
    m = _CONDITION.match(condition)
    assert m is not None
    args = []
    for a in (x.strip() for x in m.group(3).split(",") if x.strip()):
        if a.startswith("?"):
            if a[1:] not in bindings:
                return None
            a = bindings[a[1:]]
        args.append(a)
    return bool(m.group(1)), f"{m.group(2)}({', '.join(args)})"


def plan_links(steps: Sequence[Step], domain: Domain | None = None) -> tuple[CausalLink, ...]:
    """Enabling and demanding links between the steps of one executed plan.

    Walks the plan keeping, for every true condition, the step that made it
    true. A step's grounded precondition links to that step (enable). A step's
    grounded demands wait until a later step's effect makes them true (demand).
    Only successful steps have effects; a failed step still consumes (its
    preconditions were met) but enables nothing.
    """
    dom = domain or load_domain()
    made_by: dict[str, int] = {}
    pending: dict[str, int] = {}
    links: list[CausalLink] = []
    for step in steps:
        schema = dom.actions.get(step.name)
        if schema is None:
            continue
        for pre in schema.preconditions:
            g = _ground(pre, step.bindings)
            if g and g[1] in made_by:
                links.append(CausalLink(made_by[g[1]], step.index, g[1], "enable"))
        if step.outcome != "success":
            continue
        for eff in schema.effects:
            g = _ground(eff, step.bindings)
            if g is None:
                continue
            negated, cond = g
            if negated:
                made_by.pop(cond, None)
            else:
                made_by[cond] = step.index
                if cond in pending:
                    links.append(CausalLink(pending.pop(cond), step.index, cond, "demand"))
        for dem in schema.demands:
            g = _ground(dem, step.bindings)
            if g:
                pending[g[1]] = step.index
    return tuple(links)


#: At most this many later steps are named as the purpose of a step.
MAX_PURPOSES = 3


class _Slots(dict[str, str]):
    def __missing__(self, key: str) -> str:
        return key.replace("_", " ")


def _phrase(template: str, step: Step) -> str:
    return template.format_map(_Slots(step.bindings))


def _step_keywords(step: Step, domain: Domain, lexicon: Lexicon | None) -> tuple[tuple[str, ...], ...]:
    """What a rephrasing must keep of a step: one of its verbs and its object or place."""
    schema = domain.actions.get(step.name)
    verbs = (step.name.split("-")[0], *(schema.verbs if schema else ()))
    groups: list[tuple[str, ...]] = [tuple(dict.fromkeys(v.lower() for v in verbs))]
    thing = step.bindings.get("object") or step.bindings.get("to") or step.bindings.get("location")
    if thing:
        words = {thing.lower()}
        if lexicon is not None:
            words |= {p for p, names in lexicon.objects.items() if thing in names and len(names) == 1}
            words |= {p for p, name in lexicon.places.items() if name == thing}
        groups.append(tuple(sorted(words)))
    return tuple(groups)


#: What a rephrasing must say to keep "it was a step of my task ...": that there was a task, and which.
_TASK_WORDS = ("task", "job", "plan", "assignment", "mission", "chore", "step of", "part of")


def _first_word_stem(task: str) -> str:
    """The task's first word, without an ending ("prepare" -> "prepar"), to match "preparing" too."""
    word = re.split(r"[_\s]+", task.strip())[0].lower()
    return word[:-1] if word.endswith("e") and len(word) > 4 else word


def explain_step(
    steps: Sequence[Step],
    index: int,
    *,
    links: Sequence[CausalLink] | None = None,
    domain: Domain | None = None,
    semantic: SemanticMemory | None = None,
    lexicon: Lexicon | None = None,
    task: str = "",
) -> RawExplanation:
    """Why was step ``index`` done: what it enabled next, or what demanded it."""
    dom = domain or load_domain()
    sem = semantic or load_semantic_memory()
    links = plan_links(steps, dom) if links is None else links
    step = steps[index]
    templates = sem.actions.get(step.name, {})
    effect = _phrase(templates.get("done", f"I did {step.name}"), step)
    if step.outcome != "success":
        effect += f", and it ended in {step.outcome}"
    causes: list[Cause] = []
    for link in links:
        if link.kind == "demand" and link.consumer == index:
            earlier = steps[link.producer]
            tpl = sem.actions.get(earlier.name, {}).get("demand", "I had done {name} before")
            causes.append(
                Cause(
                    f"demanded by {earlier.name}: {link.condition}",
                    _phrase(tpl, earlier),
                    _step_keywords(earlier, dom, lexicon),
                    (earlier.provenance(),),
                )
            )
    # A step that restores a demand was not sought (Lindner and Olz): it is not a purpose
    # of the steps that made it possible, unless nothing else is.
    demanded = {lk.consumer for lk in links if lk.kind == "demand"}
    enabled = [lk for lk in links if lk.kind == "enable" and lk.producer == index]
    purposes = [lk for lk in enabled if lk.consumer not in demanded] or enabled
    seen: set[int] = set()
    for link in purposes:
        if len(seen) < MAX_PURPOSES and link.consumer not in seen:
            later = steps[link.consumer]
            seen.add(later.index)
            nxt = _phrase(sem.next_phrases.get(later.name, later.name.replace("-", " ")), later)
            tpl = templates.get("enable", "this let me {next}")
            text = tpl.replace("{next}", nxt)
            causes.append(
                Cause(
                    f"enabled {later.name}: {link.condition}",
                    _phrase(text, step),
                    _step_keywords(later, dom, lexicon),
                    (later.provenance(),),
                )
            )
    if not causes and task:
        causes.append(
            Cause(
                f"task {task}",
                f"it was a step of my task {task.replace('_', ' ')}",
                (_TASK_WORDS, (_first_word_stem(task),)),
            )
        )
    prov = (step.provenance(),) + tuple(p for c in causes for p in c.provenance)
    return RawExplanation(
        f"action {step.name}", effect, tuple(causes), step.t_start, prov, _step_keywords(step, dom, lexicon)
    )


# ---------------------------------------------------------------------------
# Phrasing: first person template and LLM refinement
# ---------------------------------------------------------------------------


def first_person(text: str) -> str:
    """Turn the semantic memory's third person ("The robot's battery") into the robot's own voice."""
    out = re.sub(r"\b[Tt]he robot's\b|\b[Tt]he robot(?= field)", "my", text)
    out = re.sub(r"\b(of|to|at|with|for|behind|near|from) the robot\b", r"\1 me", out)
    out = re.sub(r"^The robot\b", "I", out)
    out = re.sub(r"\b[Tt]he robot\b", "I", out)
    out = re.sub(r"\bI stopped following mode\b", "I stopped following", out)
    out = re.sub(r"\bI started the use case for following\b", "I started following", out)
    return out[:1].upper() + out[1:]


def template_answer(raw: RawExplanation, *, role: str) -> str:
    """The answer without a language model: effect because causes, in the robot's voice."""
    # "The path was unsafe: there were too many ..." -> the effect's head before its own reason.
    effect = (
        first_person(raw.effect).rstrip(".").split(":")[0]
        if raw.causes
        else first_person(raw.effect).rstrip(".")
    )
    causes = [first_person(c.description).rstrip(".") for c in raw.causes]
    causes = [c[:1].lower() + c[1:] if not c.startswith("I ") else c for c in causes]
    if not causes:
        text = f"{effect}, but I have no recorded cause for it."
    elif len(causes) == 1:
        text = f"{effect} because {causes[0]}."
    else:
        text = f"{effect} because {', '.join(causes[:-1])}, and {causes[-1]}."
    if role == "technician":
        events = ", ".join(c.event for c in raw.causes) or "none"
        text += f" [event {raw.event} <- {events}]"
    return text


#: Refiner(system, prompt) -> text: a local language model, or any callable (tests pass a wrong one).
Refiner = Callable[[str, str], str]

REGISTERS = {
    "therapist": "collaborative and empathetic",
    "technician": "technical, direct and detailed",
    "resident": "clear, accessible and friendly",
    "familiar": "warm, reassuring and plain",
}

SYSTEM_INSTRUCTION = (
    "You are an assistance robot in a residential facility. You talk with therapists, technicians, residents "
    "and familiars (relatives of residents): technical, direct and detailed with technicians; collaborative "
    "and empathetic with therapists; clear and friendly with residents; warm and plain with familiars. "
    "Speak as the robot, in the first person. Use only the facts given: keep every cause and add no number, "
    "object, place, person or time."
)


def build_prompt(raw: RawExplanation, *, question: str, role: str, strict: bool = False) -> tuple[str, str]:
    """The system instruction and the prompt.

    The paper's ingredients (role, question, raw explanation) go into the system
    message; the user message asks to rephrase a draft in the robot's own voice,
    which small models keep to more faithfully than the raw "Cause: ... Effect:
    ..." form. The retry (``strict``) lists the causes that must stay.
    """
    draft = template_answer(raw, role="")
    system = (
        f"{SYSTEM_INSTRUCTION} Now you are answering a {role}, who asked you: {question} "
        f"Your memory records: {raw.text}"
    )
    prompt = f"Rewrite this answer for the {role}, {REGISTERS.get(role, 'plainly')}, in one or two sentences: {draft}"
    if strict:
        causes = "; ".join(first_person(c.description) for c in raw.causes) or "none recorded"
        prompt += f" Keep every cause ({causes}) and add nothing."
    return system, prompt


def tidy(text: str) -> str:
    """A model's reply cut to its complete sentences, each said once, on one line."""
    text = " ".join(text.split())
    # Small models frame the answer as a story: 'The robot replied: "..."'.
    text = re.sub(
        r"\bThe robot(?:'s answer(?: was)?| replied| responded| continued| said| answered):\s*", "", text
    )
    text = text.replace('"', "").strip()
    # Echoes of the question and labels of the prompt: "The therapist asked: Why ...? The answer: ..."
    text = re.sub(r"^The \w+(?: asked(?: you)?)?:[^?]*\?\s*|^The \w+ in your own words:\s*", "", text)
    text = re.sub(r"\b(?:The answer(?: is)?|The response|Answer|Draft answer|Rewritten answer):\s*", "", text)
    sentences = re.findall(r"[^.!?]+[.!?]+(?:\s|$)", text + " ")
    if not sentences:
        return text.strip()
    seen: list[str] = []
    for sentence in (x.strip() for x in sentences):
        if sentence.lower() not in (x.lower() for x in seen):
            seen.append(sentence)
    return " ".join(seen)


@dataclass(frozen=True)
class Refinement:
    text: str
    refined_by: str
    attempts: tuple[tuple[str, GuardResult], ...]
    #: What the user should know: the question was cut to fit the model, or did not fit at all.
    notes: tuple[str, ...] = ()


def _fit_question(raw: RawExplanation, question: str, role: str, refiner: Refiner) -> tuple[str, str] | None:
    """The question as the model can read it, and a note when it had to be cut.

    A refiner with ``fits(system, prompt)`` (the local model) is asked whether
    the longer (strict) prompt leaves room for an answer; the question is cut
    at a word boundary, keeping its start, until it does. None when not even
    the explanation without the question fits.
    """
    fits = getattr(refiner, "fits", None)
    if not callable(fits):
        return question, ""

    def ok(q: str) -> bool:
        return bool(fits(*build_prompt(raw, question=q, role=role, strict=True)))

    if ok(question):
        return question, ""
    if not ok(""):
        return None
    lo, hi = 0, len(question)
    while lo < hi:  # the longest start of the question that fits
        mid = (lo + hi + 1) // 2
        if ok(question[:mid] + " [...]"):
            lo = mid
        else:
            hi = mid - 1
    kept = question[:lo]
    if " " in kept.strip() and lo < len(question) and not question[lo].isspace():
        kept = kept.rsplit(" ", 1)[0]
    kept = kept.rstrip()
    limit = getattr(refiner, "context_tokens", None)
    room = f" (its context holds {limit} tokens)" if limit else ""
    return kept + " [...]", (
        f"the question is {len(question)} characters long; the language model read only its first "
        f"{len(kept)}{room}"
    )


def refine(
    raw: RawExplanation,
    *,
    question: str,
    role: str,
    refiner: Refiner,
    name: str,
    lexicon: Lexicon | None = None,
) -> Refinement:
    """Rephrase with ``refiner``; keep it only if the fact guard passes (one retry, stricter).

    A question too long for the model's context is cut (with a note); when
    even the explanation does not fit, or the model refuses the prompt as too
    long, the answer is the template's, with a note saying why.
    """
    from review_app.ask.llm import PromptTooLongError

    fitted = _fit_question(raw, question, role, refiner)
    if fitted is None:
        why = "the explanation is too long for the language model's context, so I answered from my template"
        return Refinement(template_answer(raw, role=role), "template (too long for the model)", (), (why,))
    asked, note = fitted
    notes = (note,) if note else ()
    attempts: list[tuple[str, GuardResult]] = []
    for strict in (False, True):
        system, prompt = build_prompt(raw, question=asked, role=role, strict=strict)
        try:
            reply = refiner(system, prompt)
        except PromptTooLongError as exc:
            return Refinement(
                template_answer(raw, role=role),
                "template (too long for the model)",
                tuple(attempts),
                (*notes, f"{exc}; I answered from my template"),
            )
        text = tidy(reply)
        verdict = check_rephrasing(text, raw, question=question, lexicon=lexicon, role=role)
        attempts.append((text, verdict))
        if verdict.ok:
            return Refinement(text, f"llm:{name}", tuple(attempts), notes)
    why = "; ".join(attempts[-1][1].problems)
    return Refinement(raw.text, f"raw (fact guard rejected: {why})", tuple(attempts), notes)


# ---------------------------------------------------------------------------
# The whole pipeline
# ---------------------------------------------------------------------------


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
    memory: Any
    at: float
    tz: str
    lexicon: Lexicon
    domain: Domain
    semantic: SemanticMemory


def memory_timezone(memory: Any) -> str:
    """The timezone of the memory's latest episode ("UTC" when it says none)."""
    for e in reversed(list(_call(memory, "episodes") or [])):
        tz = _field(e, "timezone")
        if tz:
            return str(tz)
    return "UTC"


def _field(obj: Any, key: str) -> Any:
    if isinstance(obj, Mapping):
        return obj.get(key)
    meta = getattr(obj, "meta", None)
    if meta is not None and hasattr(meta, key):
        return getattr(meta, key)
    return getattr(obj, key, None)


def _call(obj: Any, method: str, **kwargs: Any) -> Any:
    fn = getattr(obj, method, None)
    return fn(**kwargs) if callable(fn) else None


def memory_lexicon(memory: Any, domain: Domain | None = None) -> Lexicon:
    """Names the memory and its kitchens know: objects (with kind and characteristic), places, verbs."""
    maps = tuple(
        sorted({str(_field(e, "map")) for e in (_call(memory, "episodes") or []) if _field(e, "map")})
    )
    names = tuple(_call(memory, "object_names") or ())
    return _lexicon(maps or ("armar3",), names, domain or load_domain(), memory)


def _lexicon(maps: tuple[str, ...], names: tuple[str, ...], domain: Domain, memory: Any) -> Lexicon:
    key = (maps, names, id(domain))
    if key in _LEXICONS:
        return _LEXICONS[key]
    from review_app.world import load_kitchen

    objects: dict[str, tuple[str, str]] = {}
    places: list[str] = []
    for name in maps:
        try:
            k = load_kitchen(name)
        except ReviewAppError:
            continue
        places += list(k.facilities)
        objects.update({n: (o.kind, o.characteristic) for n, o in k.objects.items()})
    for n in names:
        if n not in objects:
            states = _call(memory, "object_states", name=n) or []
            objects[n] = (states[-1].kind, states[-1].characteristic) if states else ("", "")
    lex = Lexicon.build(objects, places, domain.verbs)
    if len(_LEXICONS) > 16:
        _LEXICONS.clear()
    _LEXICONS[key] = lex
    return lex


_LEXICONS: dict[tuple[Any, ...], Lexicon] = {}


def _causal_log(memory: Any, at: float) -> list[Any]:
    events = _call(memory, "causal_events") or []
    return [e for e in events if float(e.t) <= at]


def _why_event(parsed: ParsedQuestion, ctx: _Context) -> RawExplanation | None:
    return explain_event(_causal_log(ctx.memory, ctx.at), parsed.event, at=ctx.at, semantic=ctx.semantic)


def _why_action(parsed: ParsedQuestion, ctx: _Context) -> RawExplanation | None:
    """The latest executed step that matches the question's verb, object and place."""
    kwargs: dict[str, Any] = {"types": ["action"], "t_to": ctx.at}
    if parsed.window:
        kwargs.update(t_from=parsed.window.t_from, t_to=parsed.window.t_to)
    records = [r for r in ctx.memory.query(**kwargs) if float(r.t_start) <= ctx.at]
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
            and r.parameter("to") not in parsed.places
            and " from " not in f" {parsed.text.lower()} "
        ):
            continue  # "why did you move to the fridge": the move that ended there
        if not parsed.actions and not wanted_objects and not parsed.places:
            continue
        best = r
    if best is None:
        return None
    episode = str(getattr(best, "episode_id", ""))
    plan = [r for r in ctx.memory.query(types=["action"], episode_id=episode)] if episode else records
    steps = steps_from_records(plan, ctx.domain)
    index = next(
        (
            s.index
            for s in steps
            if s.record_id == getattr(best, "id", -1) and s.t_start == float(best.t_start)
        ),
        next(s.index for s in steps if s.t_start == float(best.t_start) and s.name == best.name),
    )
    task = ""
    meta = _call(ctx.memory, "episode_meta", episode_id=episode) if episode else None
    if meta is not None:
        task = str(_field(meta, "task") or "")
    return explain_step(
        steps, index, domain=ctx.domain, semantic=ctx.semantic, lexicon=ctx.lexicon, task=task
    )


def _load_refiner(llm: str) -> tuple[Refiner, str] | None:
    if llm == "none":
        return None
    from review_app.ask.llm import load_refiner

    r = load_refiner(llm)
    return r, r.name


def _format_time(t: float, tz: str) -> str:
    return datetime.fromtimestamp(t, ZoneInfo(tz)).strftime("%Y-%m-%d %H:%M:%S")


def ask(
    memory: Any,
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
        memory: a :class:`review_app.memory.store.Memory` (query, causal_events, object_states, episodes).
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
    tz = memory_timezone(memory)
    dom = load_domain()
    ctx = _Context(memory, at, tz, memory_lexicon(memory, dom), dom, load_semantic_memory())
    parsed = parse_question(question, at=at, tz=tz, role=role, lexicon=ctx.lexicon)
    notes = [
        f"event {parsed.event} (p={parsed.event_confidence:.2f})",
        f"role {parsed.role} ({'given' if parsed.role_given else f'p={parsed.role_confidence:.2f}'})",
        f"asked at {_format_time(at, tz)} {tz}",
    ]
    if parsed.window:
        notes.append(f"time: {parsed.window.label}")
    if parsed.kind == "unknown":
        return _dont_know("that is outside what I remember or can do", parsed, tuple(notes))
    if parsed.kind == "fact":
        from review_app.ask.facts import answer_fact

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
            f"I find no step of my plans before {_format_time(at, tz)} that matches {question.strip()!r}",
            parsed,
            tuple(notes),
        )
    if raw is None:
        return _dont_know(
            f"my causal log has no event {parsed.event!r} before {_format_time(at, tz)}", parsed, tuple(notes)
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


# --------------------------------------------------------------------------- where and narrate


def _one_object(parsed: ParsedQuestion) -> str | None:
    names = [n for names in parsed.objects for n in names]
    return names[0] if names else None


def _answer_where(parsed: ParsedQuestion, ctx: _Context, notes: tuple[str, ...]) -> Answer:
    """Route "where is X" to :mod:`review_app.spatial.describer`; fall back to the memory's last facility."""
    if not parsed.objects:
        return _dont_know("I do not know which object you mean", parsed, notes)
    mention = parsed.objects[0]
    candidates = [n for n in mention]
    from review_app.ask.facts import where_from_memory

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


def spatial_hook(memory: Any, name: str, *, at: float) -> str | None:
    """The spatial describer's sentence for object ``name`` at ``at``, or None where it is not available."""
    try:
        from review_app.spatial import describer as spatial
    except ImportError:
        return None
    where = getattr(spatial, "where", None)
    if where is None:
        return None
    try:
        return str(where(memory, name, at=at).text)
    except ReviewAppError:
        return None


def _answer_narrate(parsed: ParsedQuestion, ctx: _Context, notes: tuple[str, ...]) -> Answer:
    """A request for narration in words: choose levels, time and objects, then narrate."""
    choice = narration_levels(parsed.text)
    try:
        from review_app.narrate import Levels, NarrationQuery, narrate_query
    except ImportError:
        return _dont_know("my narrator is not available", parsed, notes)
    levels = Levels(choice.semantic, choice.abstraction, choice.specificity)
    objects = tuple(dict.fromkeys(n for names in parsed.objects for n in names))
    known = set(_call(ctx.memory, "object_names") or objects)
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
