"""Causal links from the executed plan, and why-explanations of its steps.

The action domain (``data/domain.toml``, :mod:`review_app.domain`) gives each action's preconditions and
effects; every precondition links to the latest earlier step whose effect made
it true (an *enabler*), and a step's ``demands`` link to the later step that
restores them (a *demander*, Lindner and Olz). "Why did you open the fridge?" is
answered by what came next.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from review_app.domain import Condition, Domain, load_domain
from review_app.world import words_of

from .explanation import Cause, Provenance, RawExplanation
from .questions import Lexicon
from .semantic_memory import SemanticMemory, load_semantic_memory

__all__ = [
    "CausalLink",
    "Step",
    "explain_step",
    "plan_links",
    "steps_from_records",
]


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


def _ground(condition: Condition, bindings: Mapping[str, str]) -> tuple[bool, str] | None:
    """(negated, "pred(a, b)") with variables bound; None if a variable is unbound."""
    grounded = condition.ground(bindings)
    return None if grounded is None else (condition.negated, grounded)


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


def _said(value: str) -> str:
    """A camelCase id as its words ("coffeeMachine" -> "coffee machine"); other values as they are."""
    return words_of(value) if re.search(r"[a-z][A-Z]", value) else value


def _phrase(template: str, step: Step) -> str:
    return template.format_map(_Slots({role: _said(value) for role, value in step.bindings.items()}))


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
