"""A question's words in the parser's own vocabulary: :func:`reword` and :func:`question_start`.

People say the same thing many ways ("walk me through Monday", "what's the count of jobs",
"waht was your first action", "Tuesday, what came next ..."). Before the parser
(:mod:`review_app.ask.intent`) picks a kind, the words are rewritten from the data file
``data/questions/wording.toml``: contractions spelt out, a word one typing slip from exactly
one of the parser's question words read as that word, and synonyms replaced by the words the
grammar reads. :func:`question_start` finds where the question proper begins, after a leading
time phrase, fillers or a polite opener ("can you tell me ...").
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from review_app.errors import DataFileError
from review_app.paths import data_dir

__all__ = ["Wording", "load_wording", "mend_calendar_slips", "question_start", "reword", "slip_of"]


@dataclass(frozen=True)
class Wording:
    """The word lists of ``data/questions/wording.toml``."""

    #: Phrase (a tuple of words) -> its replacement words; contractions first, then synonyms.
    contractions: Mapping[tuple[str, ...], tuple[str, ...]]
    synonyms: Mapping[tuple[str, ...], tuple[str, ...]]
    openers: tuple[tuple[str, ...], ...]
    request_verbs: tuple[tuple[str, ...], ...]
    starts: frozenset[str]
    fillers: frozenset[str]
    vocabulary: frozenset[str]
    keep: frozenset[str]
    #: Question words a slip may also misspell by one vowel ("meny" -> "many").
    vowel_slips: frozenset[str] = frozenset()
    #: Verb forms that are nouns after "the", "your", "first" ... ("the first place").
    noun_senses: frozenset[str] = frozenset()
    #: Day and month names a slip may misspell ("mondya", "arpil"); the time parser reads them mended.
    calendar: frozenset[str] = frozenset()
    path: Path | None = None


def load_wording(path: Path | None = None) -> Wording:
    """Read ``data/questions/wording.toml`` (or ``path``), checking every section's shape."""
    return _wording(path or data_dir("data") / "questions" / "wording.toml")


@lru_cache(maxsize=4)
def _wording(path: Path) -> Wording:
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise DataFileError(f"{path}: question wording file not found") from exc
    except tomllib.TOMLDecodeError as exc:
        raise DataFileError(f"{path}: not valid TOML: {exc}") from exc

    def table(name: str) -> dict[tuple[str, ...], tuple[str, ...]]:
        value = doc.get(name, {})
        if not isinstance(value, dict):
            raise DataFileError(f'{path}: [{name}] must be a table of "phrase" = "words"')
        out = {}
        for phrase, words in value.items():
            if not isinstance(words, str) or not phrase.split():
                raise DataFileError(f"{path}: [{name}] {phrase!r} = {words!r}: both must be words (a string)")
            out[tuple(phrase.lower().split())] = tuple(words.lower().split())
        return out

    def strings(section: str, key: str) -> list[str]:
        part = doc.get(section, {})
        value = part.get(key, []) if isinstance(part, dict) else None
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise DataFileError(f"{path}: [{section}] {key} must be a list of strings")
        return [v.lower() for v in value]

    for section in ("contractions", "synonyms", "requests", "vocabulary"):
        if section not in doc:
            raise DataFileError(
                f"{path}: needs a [{section}] section (it has {', '.join(sorted(doc)) or 'nothing'})"
            )
    return Wording(
        contractions=table("contractions"),
        synonyms=table("synonyms"),
        openers=tuple(
            tuple(p.split()) for p in sorted(strings("requests", "openers"), key=len, reverse=True)
        ),
        request_verbs=tuple(tuple(p.split()) for p in strings("requests", "verbs")),
        starts=frozenset(strings("requests", "starts")),
        fillers=frozenset(strings("requests", "fillers")),
        vocabulary=frozenset(strings("vocabulary", "words")),
        keep=frozenset(strings("vocabulary", "keep")),
        vowel_slips=frozenset(strings("vocabulary", "vowel_slips")),
        noun_senses=frozenset(strings("vocabulary", "noun_senses")),
        calendar=frozenset(strings("vocabulary", "calendar")),
        path=path,
    )


def _replace(words: list[str], table: Mapping[tuple[str, ...], tuple[str, ...]]) -> list[str]:
    """``words`` with every phrase of ``table`` replaced, longest phrase first, left to right."""
    if not table:
        return words
    longest = max(len(k) for k in table)
    out: list[str] = []
    i = 0
    while i < len(words):
        for n in range(min(longest, len(words) - i), 0, -1):
            new = table.get(tuple(words[i : i + n]))
            if new is not None:
                out.extend(new)
                i += n
                break
        else:
            out.append(words[i])
            i += 1
    return out


def _one_slip(typed: str, word: str) -> bool:
    """Whether ``typed`` is ``word`` with two neighbouring letters swapped, or (``word`` of five
    letters or more) one letter left out, or (``word`` of four or more) one letter doubled or added."""
    if typed == word or typed in (word + "s", word + "es", word + "ed", word + "d"):
        return False  # "attempts" is the plural of "attempt", no slip
    if len(typed) == len(word):
        diff = [i for i, (a, b) in enumerate(zip(typed, word, strict=True)) if a != b]
        return (
            len(diff) == 2
            and diff[1] == diff[0] + 1
            and typed[diff[0]] == word[diff[1]]
            and typed[diff[1]] == word[diff[0]]
        )
    # a letter left out or added, never the first ("here" is no slip of "where", "along" of "long")
    if len(typed) == len(word) - 1 and len(word) >= 5:
        return any(word[:i] + word[i + 1 :] == typed for i in range(1, len(word)))
    if len(typed) == len(word) + 1 and len(word) >= 4:
        return any(typed[:i] + typed[i + 1 :] == word for i in range(1, len(typed)))
    return False


def _vowel_slip(typed: str, word: str) -> bool:
    """Whether ``typed`` is ``word`` (four letters or more) with one vowel written as another."""
    if len(typed) != len(word) or len(word) < 4:
        return False
    diff = [(a, b) for a, b in zip(typed, word, strict=True) if a != b]
    return len(diff) == 1 and diff[0][0] in "aeiou" and diff[0][1] in "aeiou"


def _verb_slip(typed: str, word: str) -> bool:
    """Whether ``typed`` is the verb form ``word`` misspelt the way verb forms are: two neighbouring
    letters swapped, a doubled letter written once or a single one twice ("grabed", "wipped"), or
    "-ed" as "-d" ("opend"); a real word one letter away ("lose", "shout", "talking") is none."""
    if typed == word or typed in (word + "s", word + "es", word + "ed", word + "d"):
        return False
    if len(typed) == len(word):
        return _one_slip(typed, word)
    short, long_ = sorted((typed, word), key=len)
    if len(long_) - len(short) != 1 or len(short) < 3:
        return False
    doubled = any(
        long_[:i] + long_[i + 1 :] == short and long_[i] == long_[i - 1] for i in range(1, len(long_))
    )
    return doubled or (word.endswith("ed") and typed == word[:-2] + "d")


def slip_of(
    typed: str, vocabulary: Iterable[str], vowel_slips: Iterable[str] = (), verbs: Iterable[str] = ()
) -> str | None:
    """The one word of ``vocabulary`` or ``verbs`` that ``typed`` is a typing slip of, else None (none, or
    several); a word of ``vowel_slips`` may also have one vowel written as another."""
    hits = {w for w in vocabulary if _one_slip(typed, w)} | {w for w in vowel_slips if _vowel_slip(typed, w)}
    hits |= {v for v in verbs if _verb_slip(typed, v)}
    same_length = {
        h for h in hits if len(h) == len(typed)
    }  # "fial": fail (swapped), not final (a letter short)
    hits = same_length or hits
    return hits.pop() if len(hits) == 1 else None


def mend_calendar_slips(text: str, wording: Wording | None = None) -> str:
    """``text`` with each word one typing slip from exactly one day or month name spelt as that name
    ("on Mondya at 08:20" -> "on monday at 08:20"); every other character is kept as typed."""
    w = wording or load_wording()
    known = w.calendar | w.vocabulary | w.keep

    def mend(m: re.Match[str]) -> str:
        word = m.group(0).lower()
        if word in known or len(word) < 5:
            return m.group(0)
        return slip_of(word, w.calendar, w.calendar) or m.group(0)

    return re.sub(r"[A-Za-z]+", mend, text)


def reword(
    words: Sequence[str],
    *,
    protected: frozenset[str] = frozenset(),
    verbs: frozenset[str] = frozenset(),
    wording: Wording | None = None,
) -> list[str]:
    """``words`` (lower case, no punctuation) in the parser's vocabulary.

    Contractions are spelt out, a word that is no known word (``protected``: the kitchens' names,
    time words) but one slip from exactly one question word or one of the domain's ``verbs``
    becomes that word ("waht" -> "what", "mnay" -> "many", "grabed" -> "grabbed"), then the
    synonyms are replaced.
    """
    w = wording or load_wording()
    out = _replace(list(words), w.contractions)
    verb_forms = {v for v in verbs if v.isalpha()}
    vocabulary = w.vocabulary | w.calendar
    known = vocabulary | verb_forms | protected | w.keep
    fixed = []
    for word in out:
        if word in known or len(word) < 3 or not word.isalpha():
            fixed.append(word)
        else:
            fixed.append(slip_of(word, vocabulary, w.vowel_slips, verb_forms) or word)
    return _tag_question(_replace(fixed, w.synonyms))


_TAGS = (
    ("didn", "t", "you"),
    ("did", "you", "not"),
    ("weren", "t", "you"),
    ("wasn", "t", "it"),
    ("haven", "t", "you"),
)


def _tag_question(words: list[str]) -> list[str]:
    """ "You picked up the milk on Tuesday, didn't you?" as "did you picked up the milk on Tuesday"."""
    for tag in _TAGS:
        if len(words) > len(tag) + 1 and tuple(words[-len(tag) :]) == tag and words[0] in ("you", "i", "it"):
            aux = {"weren": "were", "wasn": "was", "haven": "have"}.get(tag[0], "did")
            return [aux, *words[: -len(tag)]]
    return words


def question_start(
    words: Sequence[str], *, is_time: Callable[[str], bool], wording: Wording | None = None
) -> int:
    """The index of the word the question proper starts at.

    Leading fillers ("so", "ok"), a polite opener before a request ("can you tell me how ...":
    at "how") and a leading time phrase before a question word ("Tuesday, what ...", "on Apr 6
    where ...") are skipped; without any, 0.
    """
    w = wording or load_wording()
    i = 0
    for _ in range(4):
        start = i
        while i < len(words) and words[i] in w.fillers:
            i += 1
        for opener in w.openers:
            n = len(opener)
            if tuple(words[i : i + n]) == opener and i + n < len(words):
                nxt = words[i + n]
                if nxt in w.starts or any(tuple(words[i + n : i + n + len(v)]) == v for v in w.request_verbs):
                    i += n
                    break
        for verb in w.request_verbs:
            n = len(verb)
            if tuple(words[i : i + n]) == verb and i + n < len(words) and words[i + n] in _WH:
                i += n
                break
        if i < len(words) and words[i] not in w.starts:
            for j in range(i + 1, min(len(words), i + 9)):
                if words[j] in w.starts and is_time(" ".join(words[i:j])):
                    i = j
                    break
        if i == start:
            break
    return i if i < len(words) else 0


_WH = frozenset("what where when which why how who whom whose".split())
