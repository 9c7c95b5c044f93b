"""Phrasing an explanation: the robot's own voice, the language model's prompt, refinement.

A language model may rephrase a raw explanation for the asker's role
(:mod:`review_app.ask.llm`), but only through :func:`check_rephrasing`
(:mod:`review_app.ask.guard`), which compares the structure of the two: every
cause and the effect must still be there, with who did what to whom and what was
negated, and nothing (no event, object, place, number or time) may appear that
the facts lack, whatever the question says.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

from .explanation import RawExplanation
from .guard import GuardResult, check_rephrasing
from .questions import Lexicon

__all__ = ["Refiner", "first_person", "refine", "template_answer", "tidy"]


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
    from .llm import PromptTooLongError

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
