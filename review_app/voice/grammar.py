"""The questions the recogniser is biased to: question sets, their words and a JSGF grammar.

The example questions come from ``data/questions/`` (the ask feature's files) or
``data/voice_questions.txt``; words are normalized as a recogniser writes them, and
the best-matching known question gives the intent of what was heard.
"""

from __future__ import annotations

import difflib
import os
import re
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from review_app.number_words import load_number_words
from review_app.paths import data_dir

from .errors import VoiceError

__all__ = [
    "STT_BIASES",
    "QuestionSet",
    "build_jsgf",
    "load_question_set",
    "match_question",
    "normalize_words",
    "word_error_rate",
]

#: How PocketSphinx is biased: the known questions' grammar, their n-gram model, or not at all.
STT_BIASES = ("grammar", "lm", "none")


def normalize_words(text: str) -> list[str]:
    """Lower-case words of ``text`` as a recogniser would write them (numbers spelled out).

    Numbers are said with the English number words of ``templates/en/lang.toml`` (the
    recogniser's language): up to 999 as words, longer ones digit by digit.
    """
    numbers = load_number_words("en")
    text = text.lower().replace("’", "'")
    text = re.sub(r"(\d+):(\d+)", r"\1 \2", text)
    words: list[str] = []
    for token in re.findall(r"[a-z0-9']+", text):
        token = token.strip("'")
        if not token:
            continue
        for piece in re.findall(r"[a-z']+|\d+", token):
            words.extend(numbers.spoken_words(int(piece)) if piece.isdigit() else [piece])
    return words


@dataclass(frozen=True)
class QuestionSet:
    """Example questions the robot understands, each with its intent."""

    questions: tuple[str, ...]
    intents: tuple[str, ...]
    source: str

    def __post_init__(self) -> None:
        if len(self.questions) != len(self.intents):
            raise VoiceError("question set: one intent per question")


def _read_voice_questions(path: Path) -> tuple[list[str], list[str]]:
    questions: list[str] = []
    intents: list[str] = []
    intent = ""
    for lineno, raw in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith("[") and line.endswith("]"):
            intent = line[1:-1].strip()
            continue
        if not intent:
            raise VoiceError(f"{path}:{lineno}: a question before any [intent] line")
        questions.append(line)
        intents.append(intent)
    return questions, intents


def _read_toml_questions(path: Path, *, include_eval: bool) -> list[tuple[str, str]]:
    """Questions of a TOML file of the ask feature's form: ``[labels."EVENT"] train = [...]``.

    The tables under ``labels`` (or ``roles``) are the intents; ``train`` lists are read,
    ``eval`` lists (held out to measure the classifiers) only when asked for.
    """
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, OSError) as exc:
        raise VoiceError(f"question file {path} is not valid TOML: {exc}") from exc
    table = doc.get("labels", doc.get("roles"))
    if not isinstance(table, dict):
        raise VoiceError(f"question file {path} needs a [labels.<intent>] table per intent")
    keys = ("train", "eval") if include_eval else ("train",)
    out: list[tuple[str, str]] = []
    for intent, entry in table.items():
        if not isinstance(entry, dict):
            raise VoiceError(f"question file {path}: [labels.{intent!r}] is not a table")
        for key in keys:
            out.extend((str(q), str(intent)) for q in entry.get(key, []))
    return out


def load_question_set(
    path: str | os.PathLike[str] | None = None, *, include_eval: bool = False
) -> QuestionSet:
    """The questions to bias recognition to, each with its intent.

    Args:
        path: a ``.txt`` file in the ``[intent]`` format of ``data/voice_questions.txt`` or a
            TOML file like the ask feature's ``data/questions/events.toml``. None: that
            events file when it exists, else ``data/voice_questions.txt``.
        include_eval: also read the TOML files' held-out ``eval`` questions.

    Raises:
        VoiceError: a missing or malformed file, or one without questions.
    """
    if path is None:
        events = data_dir("data") / "questions" / "events.toml"
        source = events if events.is_file() else data_dir("data") / "voice_questions.txt"
    else:
        source = Path(path)
    if not source.is_file():
        raise VoiceError(f"question file not found: {source}")
    if source.suffix == ".toml":
        pairs = _read_toml_questions(source, include_eval=include_eval)
    else:
        qs, ints = _read_voice_questions(source)
        pairs = list(zip(qs, ints, strict=True))
    seen: set[str] = set()
    questions: list[str] = []
    intents: list[str] = []
    for q, i in pairs:
        key = " ".join(normalize_words(q))
        if key and key not in seen:
            seen.add(key)
            questions.append(q.strip())
            intents.append(i)
    if not questions:
        raise VoiceError(f"no questions found in {source}")
    return QuestionSet(tuple(questions), tuple(intents), str(source))


def match_question(text: str, questions: QuestionSet) -> tuple[int, float]:
    """Index of the known question whose words are closest to ``text``, and the similarity 0..1."""
    words = normalize_words(text)
    best, best_score = -1, 0.0
    for i, q in enumerate(questions.questions):
        score = difflib.SequenceMatcher(None, words, normalize_words(q), autojunk=False).ratio()
        if score > best_score:
            best, best_score = i, score
    return best, best_score


def word_error_rate(reference: str, hypothesis: str) -> float:
    """Word error rate: word-level edit distance over the reference's word count."""
    ref, hyp = normalize_words(reference), normalize_words(hypothesis)
    if not ref:
        return 0.0 if not hyp else 1.0
    prev = list(range(len(hyp) + 1))
    for i, r in enumerate(ref, 1):
        cur = [i] + [0] * len(hyp)
        for j, h in enumerate(hyp, 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (r != h))
        prev = cur
    return prev[-1] / len(ref)


def _in_vocabulary(words: Sequence[str], has_word: Callable[[str], bool]) -> list[str] | None:
    """The words, splitting run-together ones ("greencup") into dictionary words; None if impossible."""
    out: list[str] = []
    for w in words:
        if has_word(w):
            out.append(w)
            continue
        split = _split_compound(w, has_word)
        if split is None:
            return None
        out.extend(split)
    return out


def _split_compound(word: str, has_word: Callable[[str], bool]) -> list[str] | None:
    n = len(word)
    best: list[list[str] | None] = [None] * (n + 1)
    best[0] = []
    for end in range(2, n + 1):
        for start in range(0, end - 1):
            prefix = best[start]
            if prefix is not None and has_word(word[start:end]):
                cand = prefix + [word[start:end]]
                known = best[end]
                # fewest pieces, then the longest shortest piece ("side board", not "si deboard")
                if known is None or (len(cand), -min(map(len, cand))) < (len(known), -min(map(len, known))):
                    best[end] = cand
    return best[n]


def build_jsgf(
    sentences: Iterable[Sequence[str]],
    *,
    slots: Mapping[str, Sequence[Sequence[str]]] | None = None,
    name: str = "questions",
) -> str:
    """A JSGF grammar whose public rule is any one of ``sentences`` (lists of words).

    A word ``<object>`` in a sentence stands for any value of the slot ``object`` in
    ``slots`` (each value a list of words), so one sentence covers every object.
    """
    alts = sorted({" ".join(s) for s in sentences if s})
    if not alts:
        raise VoiceError("cannot build a grammar from no sentences")
    rules = []
    for slot, values in sorted((slots or {}).items()):
        if f"<{slot}>" in " ".join(alts):
            rules.append(f"<{slot}> = {' | '.join(sorted({' '.join(v) for v in values}))};\n")
    body = "\n    | ".join(alts)
    return f"#JSGF V1.0;\ngrammar {name};\n{''.join(rules)}public <question> = {body};\n"


_Token = str | tuple[str, tuple[str, ...]]  # a word, or (slot, the words it replaced)


def _templatize(words: Sequence[str], slots: dict[str, tuple[tuple[str, ...], ...]]) -> list[_Token]:
    """Replace the longest slot phrases in ``words`` by (slot, phrase) tokens."""
    phrases = sorted(((v, k) for k, vs in slots.items() for v in vs), key=lambda p: -len(p[0]))
    out: list[_Token] = []
    i = 0
    while i < len(words):
        for value, slot in phrases:
            if tuple(words[i : i + len(value)]) == value:
                out.append((slot, value))
                i += len(value)
                break
        else:
            out.append(words[i])
            i += 1
    return out


def _template_key(tokens: Sequence[_Token]) -> str:
    return " ".join(t if isinstance(t, str) else f"<{t[0]}>" for t in tokens)
