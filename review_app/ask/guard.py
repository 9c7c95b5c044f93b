"""The fact guard: a rephrasing must say what the raw explanation says, no more and no less.

The raw explanation (CORTEX section 5.2) is a list of causes and an effect,
each a sentence of the semantic memory or of the action domain. The guard reads
the raw explanation and a language model's rephrasing of it the same way,
with rules over words (no parser model): it splits them into clauses, finds
in each clause its events and states (*frames*) with who did what to whom
(agent, patient, place, instrument) and whether it is negated, and in the
rephrasing which parts are given as causes and which as effects. It rejects a
rephrasing that

- adds a fact: a word that carries content the raw explanation lacks (an
  object, place, person, event, number or time; the question's own words are
  never facts);
- drops a cause, the effect, or the outcome the effect ended in;
- swaps roles ("you asked me" for "I asked you", the robot "was asked" for
  "asked") or moves an object or a place to another role;
- flips a negation ("safe" for "unsafe", "did not stop");
- gives the effect as a cause, or one cause as the cause of another.

The words it needs (function words, synonyms, event verbs and their
opposites, connectives) are data: ``data/fact_guard.toml``. The raw
explanation's own causes carry keyword groups from the semantic memory (what a
rephrasing must mention to keep them), used as they always were.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .guard_words import GuardWords, Token, _tokens, load_guard_words, stem
from .reading import _AT, _EXIST, ROBOT, UNKNOWN, YOU, Frame, Reading, _Reader

if TYPE_CHECKING:
    from .explanation import RawExplanation
    from .questions import Lexicon

__all__ = ["GuardResult", "check_rephrasing"]


@dataclass(frozen=True)
class GuardResult:
    """Whether a rephrasing keeps to the facts, and what it got wrong."""

    ok: bool
    problems: tuple[str, ...]


# ---------------------------------------------------------------------------
# Comparing a rephrasing with the raw explanation
# ---------------------------------------------------------------------------


@dataclass
class _Context:
    words: GuardWords
    role: str
    robot_owned: set[str]
    aliases: Mapping[str, frozenset[str]]

    def person(self, e: str) -> bool:
        return e == "person" or e.rstrip("0123456789") in self.words.persons

    def compatible(self, v: str, r: str) -> bool:
        """Whether two mentions may be the same participant ("you" and the therapist, "cup" and greencup)."""
        if "|" in v or "|" in r:
            return any(self.compatible(a, b) for a in v.split("|") for b in r.split("|"))
        if v == r or UNKNOWN in (v, r):
            return True
        if YOU in (v, r):
            other = r if v == YOU else v
            if other == "person":
                return True
            if not self.person(other):
                return False
            return self.role in ("", "auto") or other.rstrip("0123456789") == self.role
        if "person" in (v, r):
            return self.person(r if v == "person" else v)
        if ROBOT in (v, r):
            part = r if v == ROBOT else v
            return part in self.robot_owned and part in self.words.robot_parts
        if v.startswith("«") or r.startswith("«"):
            return v.strip("«»") == r.strip("«»")
        if r in self.aliases.get(v, ()) or v in self.aliases.get(r, ()):
            return True
        if any(
            g.kind == "thing" and g in self.words.by_stem.get(r, ()) for g in self.words.by_stem.get(v, ())
        ):
            return True  # "battery level" and "battery", "eyes" and "camera"
        shorter, longer = sorted((v, r), key=len)
        return (
            len(shorter) >= 3
            and longer != shorter
            and (longer.endswith(shorter) or longer.startswith(shorter))
        )


_CORE = ("agent", "patient", "theme", "where", "instrument", "source")


def _roles_fit(f: Frame, r: Frame, ctx: _Context) -> bool:
    for role in ("theme",) if r.group in (_EXIST, _AT) or f.group in (_EXIST, _AT) else _CORE:
        v, w = f.roles.get(role), r.roles.get(role)
        if v is None or w is None:
            continue
        if not ctx.compatible(v, w):
            return False
    # "I placed the medicine" where the facts say only "the medicine was placed": who did it is new.
    agent = f.roles.get("agent")
    if r.passive and "agent" not in r.roles and agent not in (None, UNKNOWN, "person"):
        return False
    if r.passive and not f.passive and r.roles.get("patient") and agent is not None:
        if ctx.compatible(agent, r.roles["patient"]) and not ctx.compatible(
            agent, r.roles.get("agent", UNKNOWN)
        ):
            return False
    return True


def _swapped(f: Frame, r: Frame, ctx: _Context) -> bool:
    for role in _CORE:
        v = f.roles.get(role)
        if v is None or v == UNKNOWN:
            continue
        w = r.roles.get(role)
        if w is not None and ctx.compatible(v, w):
            continue
        if any(
            other != role and ctx.compatible(v, r.roles[other])
            for other in r.roles
            if r.roles[other] != UNKNOWN
        ):
            return True
    return False


def _asserted(f: Frame) -> bool:
    """Whether the text says it happened: not only what someone asked for ("asked me to explain")."""
    if f.named:
        return False
    while f.parent is not None:
        if f.parent.group.control:
            return False
        f = f.parent
    return True


def _same(f: Frame, r: Frame) -> bool:
    return f.concept == r.concept and f.kind == r.kind


def _span_text(tokens: Sequence[Token], span: tuple[int, int]) -> str:
    return " ".join(t.text for t in tokens[span[0] : span[1]] if t.text not in (",",))


_TIME_WORDS = (
    r"yesterday|today|tomorrow|tonight|morning|afternoon|evening|night|noon|midnight|o'?clock|"
    r"a\.?m\.?|p\.?m\.?|monday|tuesday|wednesday|thursday|friday|saturday|sunday|january|february|"
    r"march|april|june|july|august|september|october|november|december|seconds?|minutes?|hours?|"
    r"days?|weeks?|months?|years?|ago"
)
_PEOPLE = (
    "therapist", "technician", "resident", "familiar", "nurse", "doctor", "caregiver", "patient",
    "mother", "father", "mom", "mum", "dad", "grandmother", "grandfather", "grandma", "grandpa",
    "son", "daughter", "wife", "husband", "visitor", "staff",
)  # fmt: skip
_GENERIC_PLACES = (
    "kitchen", "room", "bedroom", "bathroom", "corridor", "hallway", "hall", "garden", "office",
    "station", "charger", "charging", "door", "elevator", "stairs", "gym", "ward", "table", "shelf",
    "cupboard", "drawer", "counter", "oven", "microwave", "bed",
)  # fmt: skip
#: Pieces of the prompt a rephrasing must not echo.
_SCAFFOLDING = ("asked:", "facts:", "cause:", "effect:", "draft answer", "rewrite", "question:", "[event")
_DIRECTION = {
    "below": -1, "under": -1, "less": -1, "fewer": -1, "lower": -1, "beneath": -1,
    "above": 1, "over": 1, "more": 1, "greater": 1, "higher": 1, "exceed": 1, "exceeding": 1,
}  # fmt: skip


def _numbers(text: str, numbers: Mapping[str, float]) -> set[float]:
    s = re.sub(r"\b[a-z]+\d+\b", " ", text.lower())  # "resident3", "placesetting1" are names
    out = {float(x.replace(",", "")) for x in re.findall(r"\d+(?:[.,]\d+)?", s)}
    out |= {float(v) for w in set(re.findall(r"[a-z]+", s)) if (v := numbers.get(w)) is not None}
    return out


def _words(text: str) -> str:
    return " " + re.sub(r"[^a-z0-9]+", " ", text.lower().replace("'s", "")) + " "


def _mentions(text: str, word: str) -> bool:
    """Word-prefix match ("detect" matches "detected"), multiword phrases too."""
    return re.search(rf"(?<=[ ]){re.escape(word.lower().strip())}", _words(text)) is not None


def _joined(text: str, names: Iterable[str]) -> str:
    """The text with a raw name's spaced spelling joined ("red cup" -> "redcup"), for keyword matching."""
    out = text
    for name in names:
        if len(name) >= 5 and name.isalnum():
            spaced = r"[\s\-_]?".join(re.escape(c) for c in name)
            out = re.sub(rf"\b{spaced}\b", name, out, flags=re.IGNORECASE)
    return out


def _synonym_in(keyword: str, stems: set[str], words: GuardWords) -> bool:
    """Whether a word of the keyword's group (the same side of it) is among ``stems`` ("asked" for "command")."""
    if " " in keyword.strip():
        return False
    k = stem(keyword)
    for g in words.by_stem.get(k, ()):
        side = g.words if k in g.words else g.opposite
        if side & stems:
            return True
    return False


def _comparisons(text: str, numbers: Mapping[str, float]) -> set[tuple[int, float]]:
    """(direction, number) pairs: "below 20 percent" -> (-1, 20)."""
    toks = re.findall(r"[a-z]+|\d+(?:\.\d+)?", text.lower())
    out = set()
    for i, t in enumerate(toks):
        if t in _DIRECTION:
            for u in toks[i + 1 : i + 4]:
                value = float(u) if u[0].isdigit() else numbers.get(u)
                if value is not None:
                    out.add((_DIRECTION[t], float(value)))
                    break
    return out


def check_rephrasing(
    candidate: str,
    raw: RawExplanation,
    *,
    question: str = "",
    lexicon: Lexicon | None = None,
    role: str = "",
) -> GuardResult:
    """Check a rephrased answer against the raw explanation's structure.

    Args:
        candidate: the rephrasing.
        raw: the raw explanation it rephrases.
        question: the question asked; its words are never facts (a rephrasing
            that repeats the question is rejected).
        lexicon: the memory's names (objects, places): other names they know
            are caught as added, and their spoken forms count as the raw names.
        role: the asker's role, whom "you" means ("" when unknown).

    Returns:
        ``ok`` when nothing is added, dropped, swapped or negated; else the problems.
    """
    if not candidate.strip():
        return GuardResult(False, ("the rephrasing is empty",))
    words = load_guard_words()
    problems: list[str] = []
    if role:  # "you, the therapist, ...": the asker's role is who "you" is, not a new person
        candidate = re.sub(
            rf"\byou,?\s+(?:the\s+|my\s+|dear\s+)?{re.escape(role)}s?\b,?", "you", candidate, flags=re.I
        )
    facts = " ".join((raw.text, *(c.event for c in raw.causes), raw.event))
    raw_tokens = set(re.findall(r"[a-z]+\d*", facts.lower()))
    echoed = [w for w in _SCAFFOLDING if w in candidate.lower()]
    if echoed:
        problems.append("repeats the prompt (" + ", ".join(echoed) + ")")
    if (
        question.strip()
        and len(question.strip()) > 12
        and question.strip().lower().rstrip("?") in candidate.lower()
    ):
        problems.append("repeats the question")
    sentences = [x.strip().lower() for x in re.split(r"(?<=[.!?])\s+", candidate) if x.strip()]
    if len(sentences) != len(set(sentences)):
        problems.append("repeats a sentence")
    keyed = _joined(candidate, raw_tokens)
    said = f"{candidate} {keyed}"
    said_stems = {t.stem for t in _tokens(said, words)}

    def keeps(group: Sequence[str]) -> bool:
        return any(_mentions(said, w) or _synonym_in(w, said_stems, words) for w in group)

    for cause in raw.causes:
        for group in cause.keywords:
            if group and not keeps(group):
                problems.append(f"drops the cause {cause.description!r}")
                break
    effect_head = raw.effect.split(":")[0]
    for group in getattr(raw, "effect_keywords", ()):
        if group and not keeps(group):
            problems.append(f"drops the effect {effect_head!r}")
            break
    extra = sorted(n for n in _numbers(keyed, words.numbers) - _numbers(facts, words.numbers) if n >= 0)
    if extra:
        problems.append("adds the number(s) " + ", ".join(f"{n:g}" for n in extra))
    dropped = sorted(n for n in _numbers(raw.text, words.numbers) - _numbers(keyed, words.numbers) if n >= 0)
    if dropped:
        problems.append("drops the number(s) " + ", ".join(f"{n:g}" for n in dropped))
    flipped = {(-d, n) for d, n in _comparisons(facts, words.numbers)} & _comparisons(
        candidate, words.numbers
    )
    if flipped:
        problems.append("turns a comparison around (" + ", ".join(f"{n:g}" for _, n in sorted(flipped)) + ")")
    names: dict[str, str] = {p: p for p in (*_PEOPLE, *_GENERIC_PLACES)}
    aliases: dict[str, frozenset[str]] = {}
    if lexicon is not None:
        names.update({p: p for p in lexicon.objects})
        names.update({p: p for p in lexicon.places})
        for phrase, objs in lexicon.objects.items():
            aliases[stem(phrase.replace(" ", ""))] = frozenset(objs)
        for phrase, place in lexicon.places.items():
            aliases[stem(phrase.replace(" ", ""))] = frozenset({place})
    fact_words = _words(facts)
    added = sorted(
        p
        for p in names
        if _mentions(keyed, p)
        and re.search(rf" {re.escape(p)}", fact_words) is None
        and not any(p != n and p in n and n in raw_tokens for n in raw_tokens if n.replace(" ", "") != p)
    )
    # A longer phrase the facts have ("control table") covers its parts ("table").
    added = [
        p
        for p in added
        if not any(p != q and p in q and _mentions(keyed, q) for q in names if q not in added)
    ]
    if added:
        problems.append("adds the name(s) " + ", ".join(added))
    times = {
        m.group(0) for m in re.finditer(rf"\b(?:{_TIME_WORDS})\b|\b\d{{1,2}}:\d{{2}}\b", candidate.lower())
    }
    new_times = sorted(t for t in times if not re.search(rf"\b{re.escape(t)}\b", facts.lower()))
    if new_times:
        problems.append("adds the time(s) " + ", ".join(new_times))
    problems += _structure(candidate, raw, words, lexicon, role, aliases, raw_tokens, set(added))
    return GuardResult(not problems, tuple(dict.fromkeys(problems)))


def _allowed_stems(raw: RawExplanation, words: GuardWords, lexicon: Lexicon | None, role: str) -> set[str]:
    texts = [raw.text, raw.event, *(c.event for c in raw.causes)]
    texts += [w for c in raw.causes for g in c.keywords for w in g]
    texts += [w for g in getattr(raw, "effect_keywords", ()) for w in g]
    found = {stem(w) for t in texts for w in re.findall(r"[a-z]+\d*", t.lower())}
    found |= {t.stem for text in texts for t in _tokens(text, words)}  # "come back" -> return
    allowed = set(found)
    for g in words.groups:
        if g.words & found:
            allowed |= g.words
        if g.opposite & found:
            allowed |= g.opposite
    if lexicon is not None:
        raw_words = {w for t in texts for w in re.findall(r"[a-z]+\d*", t.lower())}
        for phrase, objs in lexicon.objects.items():
            if set(objs) & raw_words:
                allowed |= {stem(w) for w in phrase.split()}
        for phrase, place in lexicon.places.items():
            if place in raw_words:
                allowed |= {stem(w) for w in phrase.split()}
    said = {stem(w) for w in re.findall(r"[a-z]+", raw.text.lower())}
    return allowed - (words.not_synonyms - said)


def _structure(
    candidate: str,
    raw: RawExplanation,
    words: GuardWords,
    lexicon: Lexicon | None,
    role: str,
    aliases: Mapping[str, frozenset[str]],
    raw_tokens: set[str],
    reported: set[str],
) -> list[str]:
    reader = _Reader(words)
    parts: list[tuple[str, Reading, tuple[tuple[str, ...], ...]]] = []
    outcome_m = re.search(r",?\s*and it ended in (\w+)\s*\.?$", raw.effect)
    outcome = outcome_m.group(1) if outcome_m else ""
    effect = reader.read((raw.effect[: outcome_m.start()] if outcome_m else raw.effect).split(":")[0])
    parts.append(("effect", effect, tuple(getattr(raw, "effect_keywords", ()))))
    for k, c in enumerate(raw.causes):
        parts.append((f"cause {k}", reader.read(c.description), c.keywords))
    if outcome:  # "I grasped the cup, and it ended in failure": did I grasp it? The outcome says.
        for f in effect.frames:
            if f.kind == "event":
                f.negated = None
    raw_frames = [f for _, r, _ in parts for f in r.frames]
    robot_owned = set().union(*(r.robot_owned for _, r, _ in parts))
    merge = frozenset(t for t in raw_tokens if len(t) >= 4)
    cand = reader.read(candidate, merge)
    ctx = _Context(words, role, robot_owned | cand.robot_owned, aliases)
    problems: list[str] = []

    # Added words: content the raw explanation does not have.
    allowed = _allowed_stems(raw, words, lexicon, role)
    if outcome:
        allowed |= words.outcomes.get(outcome, frozenset())
    raw_words = {t for t in raw_tokens}
    new_words = []
    for t in cand.tokens:
        if t.literal:
            if stem(t.text) not in allowed and t.text not in raw_words:
                new_words.append(f'"{t.text}"')
            continue
        if " " in t.text:  # a phrase: its meaning or each of its words must be known
            pieces = [stem(w) for w in t.text.split()]
            if t.stem not in allowed and not all(p in allowed or p in words.neutral for p in pieces):
                new_words.append(t.text)
            continue
        if not re.fullmatch(r"[a-z]+\d*", t.text):
            continue
        if t.text in words.numbers or re.fullmatch(rf"(?:{_TIME_WORDS})", t.text) or t.text in reported:
            continue
        if t.stem in allowed or t.text in raw_words or t.stem in words.neutral or t.text in words.neutral:
            continue
        if (
            t.text in words.robot
            or t.text in words.addressee
            or t.text in words.negations
            or t.stem in words.copulas
        ):
            continue
        if t.text in words.determiners or t.text in words.prepositions or t.text in words.unresolved:
            continue
        if any(len(n) >= len(t.text) + 3 and (n.endswith(t.text) or n.startswith(t.text)) for n in raw_words):
            continue  # "cup" of "greencup", "cereal" of "vitaliscereal"
        if t.text in aliases and aliases[t.text] & raw_words:
            continue
        new_words.append(t.text)
    if new_words:
        problems.append("adds the word(s) " + ", ".join(dict.fromkeys(new_words)))

    # Frames: each must be in the facts, with its roles and its polarity.
    raw_concepts = {f.concept for f in raw_frames} | {
        g.name for s in allowed & set(words.by_stem) for g in words.by_stem[s] if g.kind == "event"
    }
    for f in cand.frames:
        same = [r for r in raw_frames if _same(f, r)]
        if not same:
            if f.kind == "event" and f.concept not in raw_concepts:
                problems.append(f"adds the event {f.concept!r} ({f.clause!r})")
            continue
        fitting = [r for r in same if _roles_fit(f, r, ctx)]
        if not fitting:
            if f.group.symmetric:
                continue
            if any(_swapped(f, r, ctx) for r in same):
                problems.append(f"swaps who did what in {f.clause!r}")
            else:
                problems.append(f"changes who or what in {f.clause!r}")
            continue
        if f.kind == "state" and "theme" not in f.roles:
            continue  # "for your safety": a state named, not said of anything
        if f.negated is not None and all(r.negated is not None and r.negated != f.negated for r in fitting):
            problems.append(f"flips a negation in {f.clause!r}")

    # The effect must be there as an event (or state), with its roles.
    stated = [f for f in cand.frames if _asserted(f)]

    def matched(target: Frame) -> bool:
        family = [target, *(r for r in effect.frames if r.parent is target)]
        return any(_same(f, t) and _roles_fit(f, t, ctx) for f in stated for t in family)

    tops = [f for f in effect.frames if f.parent is None and f.kind == "event"] or [
        f for f in effect.frames if f.parent is None and f.concept != "at"
    ]
    missing = [t for t in tops if not matched(t)]
    if missing:
        problems.append(f"drops the effect {raw.effect.split(':')[0]!r}")

    # The effect's outcome (a failed or aborted step) must be kept, and not turned into success.
    if outcome:
        keep = words.outcomes.get(outcome, frozenset({stem(outcome)}))
        stems = {t.stem for t in cand.tokens}
        negated_effect = any(
            f.negated and any(_same(f, t) for t in effect.frames) for f in cand.frames if f.kind == "event"
        )
        if stems & words.success:
            problems.append(f"changes the outcome ({outcome}) to a success")
        elif not (stems & keep) and not negated_effect:
            problems.append(f"drops the outcome ({outcome})")

    # Causes given as causes, the effect as the effect.
    def parts_in(span: tuple[int, int]) -> set[str]:
        found: set[str] = set()
        plain = _span_text(cand.tokens, span)
        text = f"{plain} {_joined(plain, raw_tokens)}"
        frames = [f for f in stated if span[0] <= f.at < span[1]]
        for name, reading, keywords in parts:
            own = [r for r in reading.frames if _asserted(r)]
            if any(_same(f, r) and _roles_fit(f, r, ctx) for f in frames for r in own):
                found.add(name)
            elif not own and keywords and all(any(_mentions(text, w) for w in g) for g in keywords if g):
                found.add(name)
        return found

    for cause_span, effect_span in cand.links:
        causes, effects = parts_in(cause_span), parts_in(effect_span)
        if not causes and any(cause_span[0] <= f.at < cause_span[1] for f in stated):
            problems.append(f"gives a cause the facts do not have ({_span_text(cand.tokens, cause_span)!r})")
            continue
        if not causes or not effects:
            continue
        if any(c == e or (c != "effect" and e == "effect") for c in causes for e in effects):
            continue
        said = f"{_span_text(cand.tokens, cause_span)!r} -> {_span_text(cand.tokens, effect_span)!r}"
        if "effect" in causes:
            problems.append(f"gives the effect as a cause ({said})")
        else:
            problems.append(f"links causes the facts do not link ({said})")
    return problems
