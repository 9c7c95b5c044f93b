"""The fact guard's words: stems, word groups, the vocabulary file, tokens.

The words the guard needs (function words, synonyms, event verbs and their
opposites, connectives) are data: ``data/fact_guard.toml``; the domain's actions
are added as event groups. Text is cut into stemmed tokens, with the file's
multi-word phrases joined into one.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError
from review_app.number_words import load_number_words
from review_app.paths import data_dir

__all__ = ["GuardWords", "load_guard_words", "stem"]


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
    #: Words that state an amount: the English number words (templates/en/lang.toml) and [quantities].
    numbers: Mapping[str, float]
    by_stem: Mapping[str, tuple[WordGroup, ...]] = field(compare=False, repr=False)
    path: Path | None = None


def load_guard_words(path: Path | None = None) -> GuardWords:
    """Read ``data/fact_guard.toml`` (or ``path``) and add the domain's actions as event groups."""
    return _guard_words(path or data_dir("data") / "fact_guard.toml")


def _stems(words: Iterable[str]) -> frozenset[str]:
    return frozenset(stem(w) for w in words)


def _phrase_stems(text: str) -> tuple[str, ...]:
    return tuple("*" if w == "*" else stem(w) for w in text.split())


def _quantities(table: Any, path: Path) -> dict[str, float]:
    """The English number words and the file's [quantities] (word -> amount)."""
    numbers = load_number_words("en")
    out: dict[str, float] = {w.lower(): float(n) for n, w in numbers.words.items()}
    if not isinstance(table, dict):
        raise DataFileError(f"{path}: [quantities] must be a table of word = amount")
    for word, value in table.items():
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise DataFileError(f"{path}: [quantities] {word} = {value!r}: the amount must be a number")
        out[str(word).lower()] = float(value)
    return out


@lru_cache(maxsize=4)
def _guard_words(path: Path) -> GuardWords:
    from review_app.domain import load_domain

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
        numbers=_quantities(doc.get("quantities", {}), path),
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
