"""Number words of a language, from its data file (``templates/<lang>/lang.toml``).

The language file lists the words of its numbers (``[number_words]``: ``3 = "three"``) and
may say how bigger ones are built (``[number_patterns]``: ``tens = "{tens} {ones}"``,
``hundreds = "{hundreds} hundred"``, ``hundreds_and = "{hundreds} hundred {rest}"``);
``spelled_numbers = [1, 12]`` is the range of counts a narration writes as words, and
``counts_one`` the words that count one in a question ("an hour ago"). The narrator, the
explainer, the question reader, the fact guard and speech recognition read numbers
through :func:`load_number_words`, so a new language needs a data file, not code.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir

__all__ = ["NumberWords", "load_number_words"]

_PATTERN_SLOTS = {"tens": {"tens", "ones"}, "hundreds": {"hundreds"}, "hundreds_and": {"hundreds", "rest"}}


@dataclass(frozen=True)
class NumberWords:
    """One language's number words."""

    lang: str
    #: Number -> its word, as the language file lists them.
    words: Mapping[int, str]
    #: How numbers the table lacks are said (keys of ``_PATTERN_SLOTS``); empty: only listed ones.
    patterns: Mapping[str, str]
    #: Counts from ``spelled[0]`` to ``spelled[1]`` are written as words in a narration.
    spelled: tuple[int, int]
    #: Words that count one in a question, beside the word for 1 ("a", "an").
    counts_one: tuple[str, ...]
    path: Path

    def count_word(self, n: int) -> str:
        """``n`` as a narration writes a count: its word inside :attr:`spelled` (when listed), else digits."""
        lo, hi = self.spelled
        return self.words.get(n, str(n)) if lo <= n <= hi else str(n)

    def spell(self, n: int) -> str | None:
        """``n`` said in words ("twenty one", "three hundred five"), or None when the language cannot say it.

        Listed numbers are their word; others up to 999 are built by the patterns; beyond 999
        (and for negatives) None.
        """
        if n in self.words:
            return self.words[n]
        if n < 0 or n > 999:
            return None
        if n >= 100:
            hundreds, rest = divmod(n, 100)
            head, tail = self.spell(hundreds), self.spell(rest) if rest else ""
            key = "hundreds_and" if rest else "hundreds"
            if head is None or tail is None or key not in self.patterns:
                return None
            return self.patterns[key].format(hundreds=head, rest=tail)
        tens, ones = divmod(n, 10)
        tens_word, ones_word = self.words.get(tens * 10), self.words.get(ones)
        if tens_word is None or ones_word is None or "tens" not in self.patterns:
            return None
        return self.patterns["tens"].format(tens=tens_word, ones=ones_word)

    def spoken_words(self, n: int) -> list[str]:
        """``n`` as words a recogniser writes: :meth:`spell`, else digit by digit, else the digits."""
        said = self.spell(n)
        if said is None and n >= 0:
            digits = [self.spell(int(d)) for d in str(n)]
            if all(d is not None for d in digits):
                said = " ".join(d for d in digits if d is not None)
        return said.split() if said is not None else [str(n)]

    def values(self) -> dict[str, int]:
        """Word -> number, for reading: every listed word and the words that count one."""
        out = {w.lower(): n for n, w in self.words.items()}
        out.update({w: 1 for w in self.counts_one if w not in out})
        return out

    def value(self, word: str) -> int | None:
        """The number ``word`` stands for (digits too), or None."""
        w = word.strip().lower()
        if w.isdigit():
            return int(w)
        return self.values().get(w)


_CACHE: dict[tuple[str, int, int], NumberWords] = {}


def load_number_words(lang: str = "en", templates_dir: Path | None = None) -> NumberWords:
    """The number words of ``lang`` from ``templates_dir/<lang>/lang.toml`` (default: the bundled templates).

    Raises:
        UnknownNameError: no such language (the message lists those there are).
        DataFileError: the file is not TOML or a table is malformed (file and field named).
    """
    root = templates_dir or data_dir("templates")
    path = root / lang / "lang.toml"
    if not re.fullmatch(r"[A-Za-z][\w\-]*", lang) or not path.is_file():
        known = sorted(p.name for p in root.iterdir() if (p / "lang.toml").is_file()) if root.is_dir() else []
        raise UnknownNameError("language", lang, known)
    stat = path.stat()
    key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    if key not in _CACHE:
        try:
            doc = tomllib.loads(path.read_text(encoding="utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise DataFileError(f"{path}: not valid TOML ({exc})") from None
        if len(_CACHE) > 8:
            _CACHE.clear()
        _CACHE[key] = _parse(doc, lang, path)
    return _CACHE[key]


def _parse(doc: dict[str, Any], lang: str, path: Path) -> NumberWords:
    raw = doc.get("number_words", {})
    if not isinstance(raw, dict):
        raise DataFileError(f'{path}: [number_words] must be a table of number = "word"')
    words: dict[int, str] = {}
    for k, v in raw.items():
        if not k.isdigit() or not isinstance(v, str) or not v.strip():
            raise DataFileError(f'{path}: [number_words] {k} = {v!r}: give a number = "its word"')
        words[int(k)] = v.strip()
    patterns = doc.get("number_patterns", {})
    if not isinstance(patterns, dict):
        raise DataFileError(f"{path}: [number_patterns] must be a table")
    for k, v in patterns.items():
        if k not in _PATTERN_SLOTS:
            raise DataFileError(
                f"{path}: [number_patterns] unknown pattern {k!r}; valid: {', '.join(_PATTERN_SLOTS)}"
            )
        slots = set(re.findall(r"\{(\w+)\}", v)) if isinstance(v, str) else None
        if slots != _PATTERN_SLOTS[k]:
            raise DataFileError(
                f"{path}: [number_patterns] {k} = {v!r} must use exactly "
                + " and ".join(f"{{{s}}}" for s in sorted(_PATTERN_SLOTS[k]))
            )
    spelled = doc.get("spelled_numbers", [0, max(words, default=0)])
    if (
        not isinstance(spelled, list)
        or len(spelled) != 2
        or not all(isinstance(x, int) and not isinstance(x, bool) for x in spelled)
    ):
        raise DataFileError(f"{path}: spelled_numbers must be [lowest, highest] counts written as words")
    counts_one = doc.get("counts_one", [])
    if not isinstance(counts_one, list) or not all(isinstance(w, str) and w.strip() for w in counts_one):
        raise DataFileError(f"{path}: counts_one must be a list of words")
    return NumberWords(
        lang,
        dict(sorted(words.items())),
        {str(k): str(v) for k, v in patterns.items()},
        (spelled[0], spelled[1]),
        tuple(w.strip().lower() for w in counts_one),
        path,
    )
