"""Raw explanations and cause-effect extraction from the causal log.

Follows the CORTEX paper (sections 4 and 5.2): the causal log records events
with their causes (Table 2); cause-effect extraction finds the most recent
occurrence of the asked event before the time of asking and builds the *raw
explanation* ("Cause: ... Effect: ..."), each part citing what it rests on.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from .semantic_memory import SemanticMemory, _compile, load_semantic_memory

__all__ = ["Cause", "Provenance", "RawExplanation", "explain_event"]


class CausalEventLike(Protocol):
    """A causal-log entry, read only (an episode's ``CausalEvent``, the memory's ``StoredCausalEvent``)."""

    @property
    def t(self) -> float: ...

    @property
    def event(self) -> str: ...

    @property
    def causes(self) -> tuple[str, ...]: ...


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
