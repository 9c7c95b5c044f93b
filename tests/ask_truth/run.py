"""Ask every question of the set against the memory and tally the grades."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .blind import build_blind
from .build import AT, TZ, build
from .fresh import build_fresh
from .heldout import build_heldout
from .questions import Question, build_questions, grade, tally
from .truth import Truth

KITCHENS = ("armar3", "loft")
#: The question sets: the tuned one (questions.toml), the held-out one (heldout.toml), the blind
#: one (blind.toml, written apart from the parser and never changed after seeing its answers), and the
#: fresh one (fresh.toml, written apart from the parser and the other three after the blind set had
#: been used to tune it; scored once).
SETS = {"tuned": build_questions, "heldout": build_heldout, "blind": build_blind, "fresh": build_fresh}


def evaluate(
    directory: Path, *, hours: float = 0.5, question_set: str = "tuned"
) -> tuple[dict[str, Any], list[tuple[Question, str, str]]]:
    """Build the memory in ``directory``, ask the set, return (tally, [(question, outcome, answer)]).

    ``question_set`` is ``tuned`` (questions.toml), ``heldout`` (heldout.toml), ``blind`` (blind.toml)
    or ``fresh`` (fresh.toml).
    """
    from review_app.ask import ask
    from review_app.memory import Memory

    if question_set not in SETS:
        raise ValueError(f"unknown question set {question_set!r}; choose one of {', '.join(SETS)}")
    memory_path, files = build(directory, hours=hours)
    truth = Truth(files, zone=TZ)
    questions = SETS[question_set](truth, AT, KITCHENS)
    memory = Memory.open(memory_path, create=False)
    rows: list[tuple[Question, str, str]] = []
    try:
        for q in questions:
            try:
                answer = ask(memory, q.text, at=q.at)
                text, levels = answer.text, answer.levels
            except Exception as exc:  # noqa: BLE001 - a crash is graded, not hidden
                text, levels = f"(error: {type(exc).__name__}: {exc})", None
            outcome = grade(q, text, levels)
            rows.append((q, outcome, text))
    finally:
        memory.close()
    return tally([(q, o) for q, o, _ in rows]), rows


def report(
    summary: dict[str, Any], rows: Sequence[tuple[Question, str, str]], *, show_failures: int = 0
) -> str:
    lines = [
        f"questions: {summary['n']}",
        f"correct:            {summary['correct']:.1%}  (Done when: >= 95%)",
        f"confidently wrong:  {summary['confidently_wrong']:.1%}  (Done when: < 2%)",
        f"refused:            {summary['refused']:.1%}",
        "per kind (Done when: each >= 90%):",
    ]
    for kind, acc in summary["per_kind"].items():
        lines.append(f"  {kind:13s} {acc:6.1%}  of {summary['per_kind_n'][kind]}")
    shown = [r for r in rows if r[1] != "correct"][:show_failures]
    for q, outcome, text in shown:
        lines.append(f"[{outcome}] {q.kind}: {q.text}\n    -> {text[:200]!r}\n    expected {q.expect}")
    return "\n".join(lines)
