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
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from review_app.errors import DataFileError
from review_app.paths import data_dir

if TYPE_CHECKING:
    from .explanation import RawExplanation
    from .questions import Lexicon

__all__ = ["GuardResult", "GuardWords", "check_rephrasing", "load_guard_words", "stem"]


@dataclass(frozen=True)
class GuardResult:
    """Whether a rephrasing keeps to the facts, and what it got wrong."""

    ok: bool
    problems: tuple[str, ...]


# ---------------------------------------------------------------------------
# Words
# ---------------------------------------------------------------------------

_IRREGULAR = {
    "am": "be", "is": "be", "are": "be", "was": "be", "were": "be", "been": "be", "being": "be",
    "has": "have", "had": "have", "having": "have", "does": "do", "did": "do", "done": "do",
    "saw": "see", "seen": "see", "told": "tell", "held": "hold", "made": "make", "led": "lead",
    "lost": "lose", "heard": "hear", "ran": "run", "began": "begin", "begun": "begin", "stood": "stand",
    "felt": "feel", "caught": "catch", "fell": "fall", "fallen": "fall", "broke": "break",
    "broken": "break", "took": "take", "taken": "take", "went": "go", "gone": "go", "came": "come",
    "gave": "give", "given": "give", "knew": "know", "known": "know", "thought": "think",
    "brought": "bring", "left": "leave", "kept": "keep", "got": "get", "gotten": "get", "said": "say",
    "drove": "drive", "driven": "drive", "found": "find", "sent": "send", "spoke": "speak",
    "spoken": "speak", "wrote": "write", "ate": "eat", "eaten": "eat", "drank": "drink", "slid": "slide",
    "woke": "wake", "woken": "wake", "rose": "rise", "spilt": "spill", "people": "person",
    "persons": "person", "children": "child", "men": "man", "women": "woman", "lit": "lit",
    "this": "this", "its": "its", "his": "his", "as": "as", "us": "us", "yes": "yes",
    "understood": "understand", "meant": "mean", "sometimes": "sometimes", "always": "always",
    "less": "less", "unless": "unless", "news": "news",
}  # fmt: skip

_PARTICIPLES = frozenset(
    "seen told held made lost heard put set shut begun felt caught taken given known brought left kept "
    "found sent done gone come run broken fallen stood said driven spoken woken slid eaten drunk thought "
    "led got gotten spilt lit".split()
)


def _suffix(word: str) -> str:
    if len(word) <= 3 or not word.isalpha():
        return word
    w = word
    if w.endswith("ies") and len(w) > 4:
        w = w[:-3] + "y"
    elif w.endswith("s") and not w.endswith(("ss", "us", "is")):
        w = w[:-1]
    for suf in ("ing", "ed"):
        if w.endswith(suf) and len(w) - len(suf) >= 3:
            w = w[: -len(suf)]
            if len(w) > 3 and w[-1] == w[-2] and w[-1] not in "lsz":
                w = w[:-1]
            break
    if w.endswith("ly") and len(w) > 5:
        w = w[:-2]
    if w.endswith("e") and len(w) > 3:
        w = w[:-1]
    return w


def stem(word: str) -> str:
    """A crude stem: "detected", "detects", "detecting" -> "detect"; "was" -> "be"; "people" -> "person"."""
    w = word.lower()
    return _suffix(_IRREGULAR.get(w, w))


@dataclass(frozen=True)
class WordGroup:
    """Words that say the same thing (stems), and the words that say its negation."""

    name: str
    kind: str  # event | state | thing
    words: frozenset[str]
    opposite: frozenset[str] = frozenset()
    control: bool = False
    stops: bool = False
    ergative: bool = False
    symmetric: bool = False


@dataclass(frozen=True)
class GuardWords:
    """The word lists of ``data/fact_guard.toml`` (as stems), with the domain's actions as groups."""

    neutral: frozenset[str]
    negations: frozenset[str]
    copulas: frozenset[str]
    robot: frozenset[str]
    robot_parts: frozenset[str]
    addressee: frozenset[str]
    unresolved: frozenset[str]
    persons: frozenset[str]
    generic_persons: frozenset[str]
    determiners: frozenset[str]
    prepositions: Mapping[str, str]
    cause_after: tuple[tuple[str, ...], ...]
    effect_after: tuple[tuple[str, ...], ...]
    breaks: frozenset[str]
    phrases: tuple[tuple[tuple[str, ...], str], ...]
    groups: tuple[WordGroup, ...]
    outcomes: Mapping[str, frozenset[str]]
    success: frozenset[str]
    #: Domain verbs that are no synonym of their action (stems), never allowed unless the facts use them.
    not_synonyms: frozenset[str]
    by_stem: Mapping[str, tuple[WordGroup, ...]] = field(compare=False, repr=False)
    path: Path | None = None


def load_guard_words(path: Path | None = None) -> GuardWords:
    """Read ``data/fact_guard.toml`` (or ``path``) and add the domain's actions as event groups."""
    return _guard_words(path or data_dir("data") / "fact_guard.toml")


def _stems(words: Iterable[str]) -> frozenset[str]:
    return frozenset(stem(w) for w in words)


def _phrase_stems(text: str) -> tuple[str, ...]:
    return tuple("*" if w == "*" else stem(w) for w in text.split())


@lru_cache(maxsize=4)
def _guard_words(path: Path) -> GuardWords:
    from .plan import load_domain

    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise DataFileError(f"{path}: fact guard word file not found") from exc
    except tomllib.TOMLDecodeError as exc:
        raise DataFileError(f"{path}: not valid TOML: {exc}") from exc

    def strings(table: Mapping[str, Any], key: str, where: str) -> list[str]:
        value = table.get(key, [])
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise DataFileError(f"{path}: {where}.{key} must be a list of strings")
        return [v.lower() for v in value]

    words = doc.get("words", {})
    required = ("neutral", "negations", "copulas", "robot", "addressee", "persons")
    for key in required:
        if key not in words:
            raise DataFileError(
                f"{path}: [words] needs '{key}' (it has {', '.join(sorted(words)) or 'nothing'})"
            )
    groups: list[WordGroup] = []
    kinds = ("event", "state", "thing")
    for i, g in enumerate(doc.get("groups", [])):
        where = f"groups[{i}]"
        if not isinstance(g, dict) or "name" not in g or "words" not in g:
            raise DataFileError(f"{path}: {where} needs 'name' and 'words'")
        kind = str(g.get("kind", "thing"))
        if kind not in kinds:
            raise DataFileError(
                f"{path}: {where} ({g['name']}): kind {kind!r}; valid kinds are {', '.join(kinds)}"
            )
        groups.append(
            WordGroup(
                str(g["name"]),
                kind,
                _stems(strings(g, "words", where)),
                _stems(strings(g, "opposite", where)),
                bool(g.get("control", False)),
                bool(g.get("stops", False)),
                bool(g.get("ergative", False)),
                bool(g.get("symmetric", False)),
            )
        )
    actions = doc.get("actions", {})
    excluded = set(strings(actions, "not_synonyms", "actions"))
    more = actions.get("more", {})
    for name, verbs in load_domain().verbs.items():
        extra = strings(more, name, "actions.more") if name in more else []
        chosen = [v for v in [*verbs, *extra] if v.lower() not in excluded and " " not in v]
        groups.append(WordGroup(f"action {name}", "event", _stems(chosen)))
    by_stem: dict[str, list[WordGroup]] = {}
    for g in groups:
        for w in g.words | g.opposite:
            by_stem.setdefault(w, []).append(g)
    preps = doc.get("prepositions", {})
    roles = ("where", "instrument", "agent", "source", "of", "other")
    for k, v in preps.items():
        if v not in roles:
            raise DataFileError(f"{path}: [prepositions] {k} = {v!r}; valid roles are {', '.join(roles)}")
    conn = doc.get("connectives", {})
    phrases = sorted(
        ((_phrase_stems(k), str(v).lower()) for k, v in doc.get("phrases", {}).items()),
        key=lambda kv: -len(kv[0]),
    )
    outcomes = doc.get("outcomes", {})
    return GuardWords(
        neutral=frozenset(strings(words, "neutral", "words")) | _stems(strings(words, "neutral", "words")),
        negations=_stems(strings(words, "negations", "words")),
        copulas=_stems(strings(words, "copulas", "words")),
        robot=frozenset(strings(words, "robot", "words")),
        robot_parts=_stems(strings(words, "robot_parts", "words")),
        addressee=frozenset(strings(words, "addressee", "words")),
        unresolved=frozenset(strings(words, "unresolved", "words")),
        persons=_stems(strings(words, "persons", "words")),
        generic_persons=_stems(strings(words, "generic_persons", "words")),
        determiners=frozenset(strings(words, "determiners", "words")),
        prepositions={str(k): str(v) for k, v in preps.items()},
        cause_after=tuple(
            sorted(
                (_phrase_stems(c) for c in strings(conn, "cause_after", "connectives")), key=len, reverse=True
            )
        ),
        effect_after=tuple(
            sorted(
                (_phrase_stems(c) for c in strings(conn, "effect_after", "connectives")),
                key=len,
                reverse=True,
            )
        ),
        breaks=_stems(strings(conn, "breaks", "connectives")),
        phrases=tuple(phrases),
        groups=tuple(groups),
        outcomes={
            str(k): _stems(w for v in strings(outcomes, k, "outcomes") for w in v.split())
            for k in outcomes
            if k != "success"
        },
        success=_stems(strings(outcomes, "success", "outcomes")),
        not_synonyms=_stems(excluded),
        by_stem={k: tuple(v) for k, v in by_stem.items()},
        path=path,
    )


# ---------------------------------------------------------------------------
# Reading a text: tokens, clauses, frames, causal links
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Token:
    text: str
    stem: str
    literal: bool = False  # a quoted word: "heard the word "follow""


_CONTRACTIONS = (
    (r"\bcan'?t\b", "can not"),
    (r"\bwon'?t\b", "will not"),
    (r"n't\b", " not"),
    (r"'m\b", " am"),
    (r"'re\b", " are"),
    (r"'ve\b", " have"),
    (r"'ll\b", " will"),
    (r"'d\b", " would"),
    (r"\b(it|that|there|here|what|who|he|she|this)'s\b", r"\1 is"),
)
_TOKEN = re.compile(r"«[^»]*»|\d+(?:[.,]\d+)?|[a-z]+\d*|'s|[.,;:!?()\[\]]")
_ENDS = frozenset(".!?;:")


def _tokens(text: str, words: GuardWords, merge: frozenset[str] = frozenset()) -> list[Token]:
    s = text.lower().replace("’", "'").replace("‘", "'").replace("“", '"').replace("”", '"')
    for pattern, repl in _CONTRACTIONS:
        s = re.sub(pattern, repl, s)
    s = re.sub(r'"([^"]{1,40})"', lambda m: " «" + re.sub(r"[^a-z0-9]+", " ", m.group(1)).strip() + "» ", s)
    raw = _TOKEN.findall(s)
    merged: list[str] = []
    i = 0
    while i < len(raw):
        for k in (3, 2):
            joined = "".join(raw[i : i + k])
            if len(raw[i : i + k]) == k and joined in merge and all(t.isalnum() for t in raw[i : i + k]):
                merged.append(joined)
                i += k
                break
        else:
            merged.append(raw[i])
            i += 1
    toks = [
        Token(t[1:-1], t[1:-1], True) if t.startswith("«") else Token(t, "'s" if t == "'s" else stem(t))
        for t in merged
    ]
    return _join_phrases(toks, words)


def _join_phrases(toks: list[Token], words: GuardWords) -> list[Token]:
    out: list[Token] = []
    i = 0
    while i < len(toks):
        for pattern, replacement in words.phrases:
            j, ok = i, True
            for part in pattern:
                if part == "*":
                    if j < len(toks) and toks[j].text in words.determiners:
                        j += 1
                    continue
                if j < len(toks) and toks[j].stem == part and not toks[j].literal:
                    j += 1
                else:
                    ok = False
                    break
            if ok and j > i:
                out.append(Token(" ".join(t.text for t in toks[i:j]), stem(replacement)))
                i = j
                break
        else:
            out.append(toks[i])
            i += 1
    return out


ROBOT, YOU, UNKNOWN = "<robot>", "<you>", "<?>"


@dataclass
class Frame:
    """An event or a state in a clause, with its participants by role."""

    group: WordGroup
    roles: dict[str, str]
    #: True, False, or None where the reading cannot tell (a raw step that ended in failure).
    negated: bool | None
    #: Index of the token that names it, in the reading's tokens.
    at: int
    clause: str
    passive: bool = False
    #: The frame this one depends on (an infinitive or gerund after its verb), else None.
    parent: Frame | None = field(default=None, repr=False)
    #: Part of a task's name ("my task pour milk into the bowl"), not said to have happened.
    named: bool = False

    @property
    def concept(self) -> str:
        return self.group.name

    @property
    def kind(self) -> str:
        return self.group.kind


@dataclass
class Reading:
    """What the guard reads in one text."""

    tokens: list[Token]
    frames: list[Frame]
    #: (cause span, effect span) as token index ranges, from connectives.
    links: list[tuple[tuple[int, int], tuple[int, int]]]
    #: Nouns the robot owns in the text ("my camera", "the robot's tray").
    robot_owned: set[str]


@dataclass
class _NP:
    head: str  # an entity: ROBOT, YOU, UNKNOWN, a person, a stem
    start: int
    end: int  # exclusive
    negative: bool = False  # "no persons", "nobody", "nothing"
    owner: str = ""
    at: int = 0  # the head's index


_TASK_WORDS = frozenset({"task", "job", "assignment", "mission", "chore", "duty"})
#: "There were persons in view" and "persons were in view" say one thing; "I had to be at the sink".
_EXIST = WordGroup("at", "state", frozenset({"there"}))
_AT = WordGroup("at", "state", frozenset({"be"}))
_GERUND_PREPOSITIONS = frozenset({"for", "by", "without", "after", "before", "of", "from", "about"})
#: Negation words that negate a predicate (the quantifiers "no", "nobody" negate their noun phrase).
_NEG_CUES = frozenset({"not", "never", "cannot", "unabl", "unable", "without", "neither", "nor"})


class _Reader:
    def __init__(self, words: GuardWords) -> None:
        self.w = words

    # --- token classes

    def is_function(self, t: Token) -> bool:
        return not t.literal and (
            t.text in self.w.neutral or t.stem in self.w.neutral or t.text in self.w.determiners
        )

    def entity(self, t: Token) -> str | None:
        """The participant a token names, if it can head a noun phrase."""
        if t.literal:
            return "«" + t.text + "»"
        if t.text in self.w.robot:
            return ROBOT
        if t.text in self.w.addressee:
            return YOU
        if t.text in ("nobody", "nothing", "none", "noone"):
            return "person" if t.text != "nothing" else UNKNOWN
        if t.text in self.w.unresolved:
            return UNKNOWN
        if t.stem in self.w.generic_persons:
            return "person"
        if t.text in _ENDS or t.text in (",", "(", ")", "[", "]", "'s") or t.text.isdigit():
            return None
        if t.text in self.w.prepositions or t.text in self.w.negations or t.stem in self.w.negations:
            return None
        if t.text in self.w.determiners or self.is_function(t):
            return None
        if t.stem in self.w.breaks or t.stem in self.w.copulas:
            return None
        if len(t.text) > 4 and t.text.endswith("ed") and not self.groups(t, "thing"):
            return None  # "programmed", "exploded": a verb the guard does not know, no participant
        return t.stem

    def groups(self, t: Token, kind: str) -> WordGroup | None:
        if t.literal:
            return None
        for g in self.w.by_stem.get(t.stem, ()):
            if g.kind == kind:
                return g
        return None

    def prev_index(self, toks: Sequence[Token], i: int, lo: int) -> int:
        """The index of the last token before ``i`` that is not an adverb-like neutral or a negation."""
        j = i - 1
        while j >= lo and (
            toks[j].stem in self.w.negations
            or toks[j].text in ("very", "really", "too", "still", "already", "also", "just", "again", "now")
        ):
            j -= 1
        return j

    def copula_before(self, toks: Sequence[Token], i: int, lo: int) -> bool:
        j = self.prev_index(toks, i, lo)
        return j >= lo and toks[j].stem in self.w.copulas

    def predicate(self, toks: Sequence[Token], i: int, lo: int, hi: int) -> tuple[WordGroup, bool] | None:
        """(group, passive) when token ``i`` names an event or a state."""
        t = toks[i]
        if t.literal or t.text in ("'s",):
            return None
        if i > lo and toks[i - 1].text in ("word", "words") and not t.literal:
            return None  # "the word follow": a word, not an event
        event = self.groups(t, "event")
        state = self.groups(t, "state")
        if event is None and state is None:
            return None
        if t.stem in self.w.copulas and i + 1 < hi and self.groups(toks[i + 1], "state") is not None:
            return None  # "got ready": a linking verb
        first = t.text.split()[0]
        participle = first.endswith("ed") or first in _PARTICIPLES
        copula = self.copula_before(toks, i, lo)
        if state is not None and t.text in self.w.prepositions:
            nxt = toks[i + 1].text if i + 1 < hi else "."
            at_end = nxt in _ENDS or nxt == "," or (i + 1 < hi and toks[i + 1].stem in self.w.breaks)
            if not (copula and (at_end or state.symmetric)):
                return None  # "on the tray" is a place; "the lights were on", "you were near me" are states
            return state, False
        j = self.prev_index(toks, i, lo)
        if (
            j >= lo
            and toks[j].text == "to"
            and t.text.endswith("s")
            and t.text != t.stem
            and event is not None
        ):
            return None  # "listen to commands": a noun after "to", no infinitive
        if event is not None and copula and participle:
            return event, True
        if state is not None and (copula or event is None):
            return state, False
        j = self.prev_index(toks, i, lo)
        if state is not None and j >= lo and toks[j].text in self.w.determiners:
            return state, False
        if event is not None:
            # "a step of my task", "the therapist's command": a noun with a determiner is no event,
            # unless it is a gerund or the verb after "to".
            if j >= lo and toks[j].text in ("a", "an", "the", "my", "your") and not t.text.endswith("ing"):
                return None
            return event, False
        return None

    # --- noun phrases

    def noun_phrases(self, toks: Sequence[Token], lo: int, hi: int, preds: set[int]) -> list[_NP]:
        """The noun phrases of a clause: their head entity, owner and whether a quantifier negates them."""
        out: list[_NP] = []
        i = lo
        while i < hi:
            t = toks[i]
            if i in preds or (self.entity(t) is None and t.text not in self.w.determiners):
                i += 1
                continue
            start, negative, owner = i, False, ""
            head: str | None = None
            head_at = -1
            while i < hi and i not in preds:
                t = toks[i]
                if t.text in ("no", "nobody", "nothing", "none"):
                    negative = True
                if t.text in ("my", "your"):
                    owner = ROBOT if t.text == "my" else YOU
                    i += 1
                    continue
                if t.text == "'s":
                    if head is not None:
                        owner, head = head, None
                    i += 1
                    continue
                if t.text in self.w.determiners and t.text not in self.w.unresolved:
                    if head is not None:
                        break
                    i += 1
                    continue
                e = self.entity(t)
                if e is None:
                    if head is None and self.is_function(t) and t.text not in self.w.prepositions:
                        if t.stem not in self.w.breaks and t.text not in _ENDS and t.text != ",":
                            i += 1
                            continue
                    break
                if e in (ROBOT, YOU, UNKNOWN):
                    nxt = toks[i + 1] if i + 1 < hi and i + 1 not in preds else None
                    if t.text == "robot" and nxt is not None and nxt.text == "'s":
                        owner, i = ROBOT, i + 2
                        continue
                    if (
                        t.text == "robot"
                        and nxt is not None
                        and self.entity(nxt) not in (None, ROBOT, YOU, UNKNOWN)
                    ):
                        owner, i = ROBOT, i + 1  # "the robot field of view"
                        continue
                    if head is None:
                        head, head_at = e, i
                        i += 1
                    break
                head, head_at = e, i
                i += 1
            if head is not None:
                out.append(_NP(head, start, head_at + 1, negative, owner, head_at))
            if i == start:
                i += 1
        return out

    # --- reading

    def read(self, text: str, merge: frozenset[str] = frozenset()) -> Reading:
        toks = _tokens(text, self.w, merge)
        reading = Reading(toks, [], [], set())
        bounds: list[tuple[int, int]] = []
        start = 0
        for i, t in enumerate(toks):
            if t.text in _ENDS:
                if i > start:
                    bounds.append((start, i))
                start = i + 1
        if start < len(toks):
            bounds.append((start, len(toks)))
        previous: tuple[int, int] | None = None
        for lo, hi in bounds:
            self._sentence(toks, lo, hi, reading, previous)
            previous = (lo, hi)
        return reading

    def _connective(self, toks: Sequence[Token], i: int, hi: int) -> tuple[str, int] | None:
        """("cause" or "effect", length) when a connective starts at ``i``."""
        for side, table in (("cause", self.w.cause_after), ("effect", self.w.effect_after)):
            for pattern in table:
                n = len(pattern)
                if i + n <= hi and all(toks[i + k].stem == p for k, p in enumerate(pattern)):
                    if pattern == ("so",):
                        after = [t.text for t in toks[i + 1 : i + 4]]
                        if any(a in ("could", "can", "would", "might", "that") for a in after):
                            return "cause", 1  # "so I could grasp it": a purpose
                        if i + 1 < hi and toks[i + 1].stem in ("many", "much", "far", "long"):
                            return None
                    if pattern == ("make",) and not toks[i].text.endswith("ing"):
                        continue
                    return side, n
        return None

    def _sentence(
        self,
        toks: Sequence[Token],
        lo: int,
        hi: int,
        reading: Reading,
        previous: tuple[int, int] | None,
    ) -> None:
        marks: list[tuple[int, int, str]] = []
        i = lo
        while i < hi:
            found = self._connective(toks, i, hi)
            if found:
                marks.append((i, i + found[1], found[0]))
                i += found[1]
            else:
                i += 1
        spans: list[tuple[int, int]] = []
        edge = lo
        for s, e, _ in marks:
            spans.append((edge, s))
            edge = e
        spans.append((edge, hi))
        for k, (s, _, side) in enumerate(marks):
            before, after = spans[k], spans[k + 1]
            comma = next((j for j in range(after[0], after[1]) if toks[j].text == ","), None)
            opens = before[1] <= before[0] or (
                side == "cause"
                and toks[s - 1].text in (",", "and", "but")
                and comma is not None
                and comma + 1 < after[1]
                and toks[comma + 1].stem not in self.w.breaks
            )
            if opens:  # "Because B, A" (also after "..., and"): the cause comes first
                if side == "cause":
                    if comma is not None:
                        reading.links.append(((after[0], comma), (comma + 1, after[1])))
                    elif previous is not None:
                        reading.links.append((after, previous))
                elif previous is not None:
                    reading.links.append((previous, after))
                continue
            if side == "cause":
                reading.links.append((after, before))
            else:
                reading.links.append((before, after))
        # Clauses: split at commas, connectives and breaks.
        cuts = {j for s, e, _ in marks for j in range(s, e)}
        clauses: list[tuple[int, int]] = []
        start = lo
        for j in range(lo, hi):
            t = toks[j]
            if j in cuts or t.text == "," or (t.stem in self.w.breaks and not t.literal):
                if j > start:
                    clauses.append((start, j))
                start = j + 1
        if start < hi:
            clauses.append((start, hi))
        subject: str | None = None
        named = False
        for a, b in clauses:
            subject, named = self._clause(toks, a, b, subject, named, reading)

    def _clause(
        self,
        toks: Sequence[Token],
        lo: int,
        hi: int,
        subject: str | None,
        named_before: bool,
        reading: Reading,
    ) -> tuple[str | None, bool]:
        """Frames of one clause; returns the subject the next clause may take, and whether this
        clause names a task ("my task pour milk into the bowl and wipe the table")."""
        preds: dict[int, tuple[WordGroup, bool]] = {}
        for i in range(lo, hi):
            p = self.predicate(toks, i, lo, hi)
            if p is not None:
                preds[i] = p
        nps = self.noun_phrases(toks, lo, hi, set(preds))
        for np in nps:
            if np.owner == ROBOT:
                reading.robot_owned.add(np.head)
        text = " ".join(t.text for t in toks[lo:hi])
        existential = [i for i in range(lo, hi - 1) if toks[i].text == "there" and toks[i + 1].stem == "be"]
        wheres = [
            i
            for i in range(lo, hi - 1)
            if toks[i].stem == "be"
            and self.w.prepositions.get(toks[i + 1].text) == "where"
            and i + 1 not in preds
        ]
        if not preds and not existential and not wheres:
            if nps:  # "The robot, which ...": a subject for the next clause
                return nps[-1].head, nps[-1].head in _TASK_WORDS
            return subject, False
        order = sorted(preds)
        first = min([*order, *existential, *wheres])
        before = [np for np in nps if np.at < first and toks[np.at].text != "there"]
        clause_subject, subject_negative = subject, False
        if lo > 0 and toks[lo - 1].stem in ("which", "who") and subject is not None:
            pass  # "the robot, which was ...": the relative clause is about the robot
        elif before:
            clause_subject, subject_negative = before[-1].head, before[-1].negative
        # A task's name is no statement: "it was a step of my task pour milk into the bowl".
        p0 = self.prev_index(toks, first, lo - 1)
        p1 = self.prev_index(toks, p0, lo - 1) if p0 >= lo else -1
        named = (
            bool(order)
            and first == order[0]
            and (
                (p0 >= 0 and toks[p0].stem in _TASK_WORDS)
                or (p0 >= 0 and toks[p0].text == "to" and p1 >= 0 and toks[p1].stem in _TASK_WORDS)
                or (not before and named_before)
                or (
                    not before
                    and p0 == lo - 1
                    and lo >= 2
                    and toks[lo - 1].text == ","
                    and toks[lo - 2].stem in _TASK_WORDS
                )
            )
        )
        if named:
            clause_subject = UNKNOWN
        frames: list[Frame] = []
        for x in existential:
            after = [np for np in nps if np.at > x + 1]
            theme = after[0] if after else None
            cues = sum(1 for j in range(x, theme.start if theme else hi) if toks[j].stem in _NEG_CUES)
            roles: dict[str, str] = {"theme": theme.head} if theme else {}
            if theme is not None:
                rest = [np for np in after[1:] if np.start >= theme.end]
                preps = [toks[j].text for j in range(theme.end, rest[0].start)] if rest else []
                if rest and any(self.w.prepositions.get(p) == "where" for p in preps):
                    roles["where"] = rest[0].head
            there_negated = bool(cues % 2) ^ bool(theme and theme.negative)
            frames.append(Frame(_EXIST, roles, there_negated, x, text))
        bound = lo
        for n, i in enumerate(order):
            group, passive = preds[i]
            nxt = order[n + 1] if n + 1 < len(order) else hi
            t = toks[i]
            prev = self.prev_index(toks, i, lo)
            parent = next((f for f in reversed(frames) if f.at < i and f.group is not _EXIST), None)
            infinitive = prev >= lo and toks[prev].text == "to"
            ing = t.text.split()[0].endswith("ing")
            gerund_prep = ing and prev >= lo and toks[prev].text in _GERUND_PREPOSITIONS
            gerund = ing and parent is not None and prev == parent.at
            nested = parent is not None and (infinitive or gerund or gerund_prep)
            if nested and parent is not None:
                cue_from = parent.at + 1
            elif n == 0 and before:
                cue_from = before[-1].start
            else:
                cue_from = bound
            cues = sum(1 for j in range(cue_from, i) if toks[j].stem in _NEG_CUES)
            negated: bool | None
            if nested and parent is not None and (infinitive or gerund):
                if parent.group.control and parent.passive:
                    subj = parent.roles.get("patient", UNKNOWN)
                elif parent.group.control and parent.roles.get("patient"):
                    subj = parent.roles["patient"]
                else:
                    subj = parent.roles.get("agent") or parent.roles.get("theme") or UNKNOWN
                    if not self._animate(subj):
                        subj = UNKNOWN
                own_cue = bool(cues % 2)
                if parent.negated is None:
                    negated = None
                elif parent.group.stops and gerund:  # "stopped following": no longer following
                    negated = own_cue ^ (not parent.negated)
                elif not parent.group.control:  # "did not want to follow"
                    negated = own_cue ^ parent.negated
                else:  # "asked me to come back": whether I came back is not said
                    negated = own_cue
            elif nested and parent is not None:  # "for following", "without stopping"
                subj = parent.roles.get("agent") or clause_subject or UNKNOWN
                negated = bool(cues % 2)
            else:
                parent = None
                own = [np for np in nps if bound <= np.start and np.at < i]
                if n > 0 and own:
                    subj, subj_negative = own[-1].head, own[-1].negative
                elif infinitive or gerund_prep:
                    subj = clause_subject if clause_subject and self._animate(clause_subject) else UNKNOWN
                    subj_negative = False
                else:
                    subj, subj_negative = clause_subject or UNKNOWN, subject_negative and n == 0
                negated = bool(cues % 2) ^ subj_negative
            if negated is not None and t.stem in group.opposite:
                negated = not negated
            # Participants after the word, up to the next predicate.
            roles = {}
            patient: _NP | None = None
            cursor = i + 1
            after = [np for np in nps if i < np.at < nxt]
            for np in after:
                preps = [toks[j].text for j in range(cursor, np.start)]
                cursor = np.end
                role = next((self.w.prepositions[p] for p in reversed(preps) if p in self.w.prepositions), "")
                if role == "of":
                    role = (
                        "patient"
                        if group.kind == "event" and patient is None and "patient" not in roles
                        else "other"
                    )
                if role == "agent" and not passive:
                    role = "where"
                if not role:
                    if patient is None:
                        patient = np
                        continue
                    role = "other"
                if role == "patient":
                    patient = np
                    continue
                if role != "other":
                    roles[role] = f"{roles[role]}|{np.head}" if role in roles else np.head
            if patient is not None and patient.negative and negated is not None:
                negated = not negated
            if group.kind == "state":
                if self.copula_before(toks, i, lo):
                    roles["theme"] = subj
                elif patient is not None and patient.start == i + 1:
                    roles["theme"], patient = patient.head, None
                if patient is not None and group.symmetric:
                    roles.setdefault("where", patient.head)
            elif passive:
                roles["patient"] = subj
            else:
                roles["agent"] = subj
                if patient is not None:
                    roles["patient"] = patient.head
                elif group.ergative:
                    roles["patient"] = roles.pop("agent")
            frames.append(Frame(group, roles, negated, i, text, passive, parent, named))
            bound = max(i + 1, max((np.end for np in after), default=i + 1))
        for i in wheres:  # "I had to be at the sink": where the subject was
            after = [np for np in nps if np.at > i + 1]
            if after:
                cues = sum(1 for j in range(lo, i) if toks[j].stem in _NEG_CUES)
                roles = {"theme": clause_subject or UNKNOWN, "where": after[0].head}
                frames.append(Frame(_AT, roles, bool(cues % 2), i, text))
        reading.frames.extend(frames)
        return clause_subject, named

    def _animate(self, entity: str) -> bool:
        return entity in (ROBOT, YOU, "person") or entity.rstrip("0123456789") in self.w.persons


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


_NUMBER_WORDS = {
    "zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
    "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "twenty": 20, "hundred": 100, "first": 1, "second": 2,
    "third": 3, "twice": 2, "once": 1, "dozen": 12, "half": 0.5, "several": -1, "couple": -2,
}  # fmt: skip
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


def _numbers(text: str) -> set[float]:
    s = re.sub(r"\b[a-z]+\d+\b", " ", text.lower())  # "resident3", "placesetting1" are names
    out = {float(x.replace(",", "")) for x in re.findall(r"\d+(?:[.,]\d+)?", s)}
    out |= {float(v) for w, v in _NUMBER_WORDS.items() if re.search(rf"\b{w}\b", s)}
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


def _comparisons(text: str) -> set[tuple[int, float]]:
    """(direction, number) pairs: "below 20 percent" -> (-1, 20)."""
    toks = re.findall(r"[a-z]+|\d+(?:\.\d+)?", text.lower())
    out = set()
    for i, t in enumerate(toks):
        if t in _DIRECTION:
            for u in toks[i + 1 : i + 4]:
                value = float(u) if u[0].isdigit() else _NUMBER_WORDS.get(u)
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
    extra = sorted(n for n in _numbers(keyed) - _numbers(facts) if n >= 0)
    if extra:
        problems.append("adds the number(s) " + ", ".join(f"{n:g}" for n in extra))
    dropped = sorted(n for n in _numbers(raw.text) - _numbers(keyed) if n >= 0)
    if dropped:
        problems.append("drops the number(s) " + ", ".join(f"{n:g}" for n in dropped))
    flipped = {(-d, n) for d, n in _comparisons(facts)} & _comparisons(candidate)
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
        if t.text in _NUMBER_WORDS or re.fullmatch(rf"(?:{_TIME_WORDS})", t.text) or t.text in reported:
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
