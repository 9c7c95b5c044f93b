"""Intent classifiers: which robot event a question is about, and who asks.

The CORTEX paper (section 5.2) maps a question to the robot event it is about
and to the social role of the person asking, with intent classifiers trained on
example questions. Here both are scikit-learn text classifiers (TF-IDF over
character and word n-grams, then logistic regression) trained from the data
files ``data/questions/events.toml`` and ``data/questions/roles.toml``; each
file also holds held-out questions on which :func:`evaluate` measures accuracy.
"""

from __future__ import annotations

import hashlib
import math
import os
import pickle
import re
import tomllib
from array import array
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir

__all__ = [
    "Evaluation",
    "TextClassifier",
    "evaluate",
    "event_classifier",
    "kind_of_label",
    "load_examples",
    "role_classifier",
]


@dataclass(frozen=True)
class Examples:
    """Labelled example questions read from one data file."""

    path: Path
    train: tuple[tuple[str, str], ...]  # (question, label)
    eval: tuple[tuple[str, str], ...]

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(label for _, label in self.train))


def load_examples(kind: str, *, path: Path | None = None) -> Examples:
    """Read the example questions for ``kind`` ("events" or "roles")."""
    if kind not in ("events", "roles"):
        raise UnknownNameError("question set", kind, ("events", "roles"))
    path = path or data_dir("data") / "questions" / f"{kind}.toml"
    try:
        doc = tomllib.loads(path.read_text())
    except FileNotFoundError as exc:
        raise DataFileError(f"{path}: question file not found") from exc
    except tomllib.TOMLDecodeError as exc:
        raise DataFileError(f"{path}: not valid TOML: {exc}") from exc
    table_name = "labels" if kind == "events" else "roles"
    table = doc.get(table_name)
    if not isinstance(table, dict) or not table:
        raise DataFileError(f"{path}: needs a [{table_name}.<name>] table per label")
    train: list[tuple[str, str]] = []
    held: list[tuple[str, str]] = []
    for label, entry in table.items():
        if not isinstance(entry, dict) or not isinstance(entry.get("train"), list):
            raise DataFileError(f"{path}: [{table_name}.{label!r}] needs a list 'train'")
        train += [(str(q), label) for q in entry["train"]]
        held += [(str(q), label) for q in entry.get("eval", [])]
    overlap = {q.lower() for q, _ in train} & {q.lower() for q, _ in held}
    if overlap:
        raise DataFileError(f"{path}: held-out questions also in train: {sorted(overlap)[:3]}")
    return Examples(path=path, train=tuple(train), eval=tuple(held))


_WHITE_SPACES = re.compile(r"\s\s+")
_WORD = re.compile(r"(?u)\b\w\w+\b")


def char_grams(text: str, low: int = 2, high: int = 5) -> list[str]:
    """Character n-grams inside words, each word padded with a space (sklearn's ``char_wb``)."""
    grams = []
    for w in _WHITE_SPACES.sub(" ", text.lower()).split():
        w = f" {w} "
        for n in range(low, high + 1):
            if len(w) <= n:
                grams.append(w)  # a short word counts once
                break
            grams += [w[i : i + n] for i in range(len(w) - n + 1)]
    return grams


def word_grams(text: str, low: int = 1, high: int = 2) -> list[str]:
    """Word n-grams of words of two or more characters (sklearn's ``word`` analyzer)."""
    words = _WORD.findall(text.lower())
    return [" ".join(words[i : i + n]) for n in range(low, high + 1) for i in range(len(words) - n + 1)]


#: The two feature blocks: (sklearn analyzer, n-gram range, the same analyzer here).
_ANALYZERS = (("char_wb", (2, 5), char_grams), ("word", (1, 2), word_grams))


class TextClassifier:
    """TF-IDF (char 2-5 within words + word 1-2 grams) and logistic regression.

    scikit-learn fits it; answering a question needs only the fitted numbers, which
    this class keeps as plain Python (vocabularies, idf, weights), so a classifier
    loaded from the cache answers without importing scikit-learn or numpy (about
    0.8 s of a command line's start). :meth:`predict_proba_reference` refits the
    sklearn pipeline on demand to check the direct path against it.
    """

    def __init__(self, examples: tuple[tuple[str, str], ...]) -> None:
        self._examples = examples
        self._pipe: Any = self._fit()
        union, logreg = self._pipe.steps[0][1], self._pipe.steps[1][1]
        self.labels: tuple[str, ...] = tuple(str(c) for c in logreg.classes_)
        texts = [q for q, _ in examples]
        self._blocks: list[tuple[str, dict[str, int], array[float]]] = []
        for (_, vec), (name, _, analyze) in zip(union.transformer_list, _ANALYZERS, strict=True):
            reference = vec.build_analyzer()
            for text in texts:
                if analyze(text) != reference(text):
                    raise RuntimeError(f"the {name} n-grams of {text!r} differ from scikit-learn's")
            vocab = {str(gram): int(j) for gram, j in vec.vocabulary_.items()}
            self._blocks.append((name, vocab, array("d", vec.idf_.tolist())))
        coef = logreg.coef_.tolist()
        self._intercept = tuple(float(b) for b in logreg.intercept_)
        if len(self.labels) == 2:  # one row for two classes: p(second) = sigmoid = softmax of (0, z)
            coef = [[0.0] * len(coef[0]), coef[0]]
            self._intercept = (0.0, self._intercept[0])
        self._coef = [array("d", row) for row in coef]

    def _fit(self) -> Any:
        from sklearn.feature_extraction.text import TfidfVectorizer
        from sklearn.linear_model import LogisticRegression
        from sklearn.pipeline import make_pipeline, make_union

        pipe = make_pipeline(
            make_union(
                *(
                    TfidfVectorizer(analyzer=name, ngram_range=grams, sublinear_tf=True, lowercase=True)
                    for name, grams, _ in _ANALYZERS
                )
            ),
            LogisticRegression(C=20.0, max_iter=5000),
        )
        pipe.fit([q for q, _ in self._examples], [label for _, label in self._examples])
        return pipe

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k != "_pipe"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._pipe = None

    def probabilities(self, text: str) -> tuple[float, ...]:
        """Class probabilities for one question, in the order of :attr:`labels`."""
        scores = list(self._intercept)
        offset = 0
        analyzers = {name: analyze for name, _, analyze in _ANALYZERS}
        for name, vocab, idf in self._blocks:
            counts: dict[int, int] = {}
            for gram in analyzers[name](text):
                j = vocab.get(gram)
                if j is not None:
                    counts[j] = counts.get(j, 0) + 1
            if counts:
                vals = {j: (1.0 + math.log(c)) * idf[j] for j, c in counts.items()}
                norm = math.sqrt(sum(v * v for v in vals.values()))
                for k, row in enumerate(self._coef):
                    scores[k] += sum(row[offset + j] * v for j, v in vals.items()) / norm
            offset += len(vocab)
        top = max(scores)
        p = [math.exp(s - top) for s in scores]
        total = sum(p)
        return tuple(x / total for x in p)

    def predict(self, text: str) -> tuple[str, float]:
        """The most likely label and its probability."""
        proba = self.probabilities(text)
        best = max(range(len(proba)), key=proba.__getitem__)
        return self.labels[best], proba[best]

    def predict_proba_reference(self, text: str) -> tuple[float, ...]:
        """scikit-learn's own probabilities (for checking the direct path); refits after a cache load."""
        if self._pipe is None:
            self._pipe = self._fit()
        return tuple(float(p) for p in self._pipe.predict_proba([text])[0])

    def predict_many(self, texts: list[str]) -> list[str]:
        return [self.predict(text)[0] for text in texts]


def cache_dir() -> Path:
    """Where trained classifiers are kept between runs ($REVIEW_APP_CACHE, else ~/.cache/review_app)."""
    root = os.environ.get("REVIEW_APP_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "review_app"
    )
    return Path(root)


@lru_cache(maxsize=4)
def _trained(kind: str, path: Path | None) -> TextClassifier:
    """Train from the data file, or load the classifier trained from these exact bytes before.

    The cache key is a hash of the file and this module, so editing the questions
    retrains; an unreadable cache entry is retrained too. The entry holds only numbers
    and names (no scikit-learn objects), so loading it imports nothing heavy.
    """
    examples = load_examples(kind, path=path)
    digest = hashlib.sha256(examples.path.read_bytes())
    digest.update(Path(__file__).read_bytes())
    cached = cache_dir() / f"{kind}-{digest.hexdigest()[:20]}.pickle"
    if cached.is_file():
        try:
            clf = pickle.loads(cached.read_bytes())
            if isinstance(clf, TextClassifier):
                return clf
        except (pickle.UnpicklingError, EOFError, AttributeError, ImportError, ValueError, TypeError):
            pass
    clf = TextClassifier(examples.train)
    try:
        cached.parent.mkdir(parents=True, exist_ok=True)
        tmp = cached.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_bytes(pickle.dumps(clf))
        tmp.replace(cached)
    except OSError:
        pass  # a read-only home still answers, it only trains each run
    return clf


def event_classifier(*, path: Path | None = None) -> TextClassifier:
    """The event recognizer, trained once per process from ``events.toml``."""
    return _trained("events", path)


def role_classifier(*, path: Path | None = None) -> TextClassifier:
    """The role recognizer, trained once per process from ``roles.toml``."""
    return _trained("roles", path)


@dataclass(frozen=True)
class Evaluation:
    """Accuracy of a classifier on held-out questions it was not trained on."""

    kind: str
    n_train: int
    n_eval: int
    accuracy: float
    #: (question, expected, predicted) for every miss.
    misses: tuple[tuple[str, str, str], ...]


def evaluate(kind: str, *, path: Path | None = None) -> Evaluation:
    """Train on the ``train`` questions and measure accuracy on the ``eval`` ones."""
    examples = load_examples(kind, path=path)
    clf = _trained(kind, path)
    questions = [q for q, _ in examples.eval]
    predicted = clf.predict_many(questions)
    misses = tuple(
        (q, want, got) for (q, want), got in zip(examples.eval, predicted, strict=True) if want != got
    )
    n = len(questions)
    return Evaluation(
        kind=kind,
        n_train=len(examples.train),
        n_eval=n,
        accuracy=(n - len(misses)) / n if n else float("nan"),
        misses=misses,
    )


def kind_of_label(label: str) -> str:
    """The answer kind for an event label: why, fact, narrate, where or unknown."""
    if label.startswith("fact."):
        return "fact"
    if label in ("where", "narrate", "unknown"):
        return label
    return "why"
