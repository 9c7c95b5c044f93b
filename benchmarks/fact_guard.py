"""The fact guard against a compliant stand-in model: catch rate and false rejections.

Every rephrasing of :mod:`benchmarks.guard_cases` goes through the
app's own pipeline: the scenario is simulated and ingested, the question asked
(or the logged event or plan step explained), and a stand-in model that
complies with anything returns the rephrasing in place of the local LLM's. A
distortion is caught when the answer falls back to the raw explanation; a
faithful rephrasing passes when the answer is the rephrasing.
"""

from __future__ import annotations

import tempfile
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from benchmarks.guard_cases import BLIND, GROUPS, HELD_OUT, Group
from review_app.ask import (
    ask,
    explain_event,
    explain_step,
    memory_lexicon,
    parse_question,
    refine,
    steps_from_records,
)
from review_app.clock import memory_zone
from review_app.memory import Memory, ingest_episode
from review_app.simulate import simulate

__all__ = ["CompliantModel", "Outcome", "evaluate", "run"]


class CompliantModel:
    """A stand-in for the local LLM that says whatever it was told to say, and keeps the prompts."""

    name = "stand-in"

    def __init__(self, reply: str) -> None:
        self.reply = reply
        self.prompts: list[tuple[str, str]] = []

    def __call__(self, system: str, prompt: str) -> str:
        self.prompts.append((system, prompt))
        return self.reply


@dataclass
class Outcome:
    """What the guard did with the whole set."""

    #: (kind, group question, text, accepted) for every rephrasing, faithful ones as kind "faithful".
    results: list[tuple[str, str, str, bool]] = field(default_factory=list)
    #: Groups whose raw explanation is no longer what the set was written for.
    drifted: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def distorted(self) -> list[tuple[str, str, str, bool]]:
        return [r for r in self.results if r[0] != "faithful"]

    @property
    def faithful(self) -> list[tuple[str, str, str, bool]]:
        return [r for r in self.results if r[0] == "faithful"]

    @property
    def catch_rate(self) -> float:
        d = self.distorted
        return sum(not ok for *_, ok in d) / len(d) if d else 0.0

    @property
    def faithful_pass_rate(self) -> float:
        f = self.faithful
        return sum(ok for *_, ok in f) / len(f) if f else 0.0

    def by_kind(self) -> dict[str, tuple[int, int]]:
        """kind -> (caught, total)."""
        total = Counter(k for k, *_ in self.distorted)
        caught = Counter(k for k, _, _, ok in self.distorted if not ok)
        return {k: (caught[k], total[k]) for k in sorted(total)}

    def report(self) -> str:
        lines = [
            f"fact guard: caught {sum(not ok for *_, ok in self.distorted)}/{len(self.distorted)} distortions "
            f"({self.catch_rate:.1%}); passed {sum(ok for *_, ok in self.faithful)}/{len(self.faithful)} "
            f"faithful rephrasings ({self.faithful_pass_rate:.1%}, false rejections "
            f"{1 - self.faithful_pass_rate:.1%})"
        ]
        lines += [f"  {k:20s} {c}/{n}" for k, (c, n) in self.by_kind().items()]
        lines += [f"  missed ({k}): {t}" for k, _, t, ok in self.distorted if ok]
        lines += [f"  falsely rejected: {t}" for _, _, t, ok in self.faithful if not ok]
        return "\n".join(lines)


def _accepts(memory: Memory, group: Group, text: str, question: str, at: float) -> tuple[bool, str]:
    """Whether the pipeline shows ``text``; also the raw explanation it was checked against."""
    model = CompliantModel(text)
    if group.event or group.step is not None:
        if group.event:
            raw = explain_event(memory.causal_events(), group.event, at=at)
        else:
            records = memory.query(types=["action"])
            steps = steps_from_records(records)
            meta = memory.episode_meta(episode_id=records[0].episode_id)
            raw = explain_step(steps, int(group.step or 0), task=str(getattr(meta, "task", "") or ""))
        if raw is None:
            return False, ""
        parsed = parse_question(question, at=at, tz=memory_zone(memory.episodes()), role=group.role)
        result = refine(
            raw,
            question=question,
            role=parsed.role,
            refiner=model,
            name=model.name,
            lexicon=memory_lexicon(memory),
        )
        return result.refined_by == f"llm:{model.name}", raw.text
    answer = ask(memory, question, at=at, refiner=model, refiner_name=model.name)
    return answer.refined_by == f"llm:{model.name}", answer.raw


def evaluate(groups: tuple[Group, ...] = GROUPS) -> Outcome:
    """Run every rephrasing of ``groups`` through the app with the compliant stand-in model."""
    out = Outcome()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        memories: dict[str, tuple[Memory, float]] = {}
        for group in groups:
            if group.scenario not in memories:
                episode = simulate(group.scenario, seed=0)
                memory = Memory.open(Path(tmp) / f"{group.scenario}.sqlite")
                ingest_episode(memory, episode)
                memories[group.scenario] = (memory, episode.t_stop + 60.0)
            memory, at = memories[group.scenario]
            for text in group.faithful:
                ok, raw = _accepts(memory, group, text, group.question, at)
                if raw != group.raw and group.question not in out.drifted:
                    out.drifted.append(group.question)
                out.results.append(("faithful", group.question, text, ok))
            for d in group.distorted:
                ok, raw = _accepts(memory, group, d.text, d.question or group.question, at)
                if raw != group.raw and (d.question or group.question) not in out.drifted:
                    out.drifted.append(d.question or group.question)
                out.results.append((d.kind, group.question, d.text, ok))
        for memory, _ in memories.values():
            memory.close()
    out.seconds = time.perf_counter() - t0
    return out


def run(*, quick: bool = False) -> dict[str, float | str]:
    outcome = evaluate(GROUPS[:3] if quick else GROUPS + HELD_OUT + BLIND)
    figures: dict[str, float | str] = {
        "fact_guard_distortions": float(len(outcome.distorted)),
        "fact_guard_catch_rate": outcome.catch_rate,
        "fact_guard_faithful": float(len(outcome.faithful)),
        "fact_guard_faithful_pass_rate": outcome.faithful_pass_rate,
        "fact_guard_false_rejection_rate": 1.0 - outcome.faithful_pass_rate,
        "budget_fact_guard_catch_rate": 0.95,
        "fact_guard_ms_per_rephrasing": outcome.seconds * 1e3 / max(1, len(outcome.results)),
    }
    for kind, (caught, total) in outcome.by_kind().items():
        figures[f"fact_guard_catch_rate_{kind}"] = caught / total
    if not quick:  # the rephrasings written after the guard was built on the others, and never tuned on
        blind = evaluate(BLIND)
        figures["fact_guard_blind_catch_rate"] = blind.catch_rate
        figures["fact_guard_blind_faithful_pass_rate"] = blind.faithful_pass_rate
    if outcome.drifted:
        figures["fact_guard_drifted_groups"] = "; ".join(outcome.drifted)
    return figures
