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
import os
import pickle
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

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


class TextClassifier:
    """TF-IDF (char 2-5 within words + word 1-2 grams) and logistic regression."""

    def __init__(self, examples: tuple[tuple[str, str], ...]) -> None:
        from sklearn.feature_extraction.text import TfidfVectorizer
        from sklearn.linear_model import LogisticRegression
        from sklearn.pipeline import make_pipeline, make_union

        texts = [q for q, _ in examples]
        labels = [label for _, label in examples]
        self._pipe = make_pipeline(
            make_union(
                TfidfVectorizer(analyzer="char_wb", ngram_range=(2, 5), sublinear_tf=True, lowercase=True),
                TfidfVectorizer(analyzer="word", ngram_range=(1, 2), sublinear_tf=True, lowercase=True),
            ),
            LogisticRegression(C=20.0, max_iter=5000),
        )
        self._pipe.fit(texts, labels)
        self.labels: tuple[str, ...] = tuple(str(c) for c in self._pipe.classes_)
        # A direct path for one question: sklearn's per-call validation costs ~10 ms,
        # the arithmetic (analyzers, idf, l2 norm per block, linear scores, softmax) 0.2 ms.
        union, logreg = self._pipe.steps[0][1], self._pipe.steps[1][1]
        self._blocks = []
        offset = 0
        for _, vec in union.transformer_list:
            vocab = vec.vocabulary_
            self._blocks.append((vec.build_analyzer(), vocab, vec.idf_, offset))
            offset += len(vocab)
        self._coef = np.asarray(logreg.coef_, dtype=np.float64)
        self._intercept = np.asarray(logreg.intercept_, dtype=np.float64)

    def probabilities(self, text: str) -> np.ndarray:
        """Class probabilities for one question, in the order of :attr:`labels`."""
        scores = self._intercept.copy()
        for analyze, vocab, idf, offset in self._blocks:
            counts: dict[int, int] = {}
            for gram in analyze(text):
                j = vocab.get(gram)
                if j is not None:
                    counts[j] = counts.get(j, 0) + 1
            if not counts:
                continue
            cols = np.fromiter(counts, dtype=np.int64, count=len(counts))
            vals = (1.0 + np.log(np.fromiter(counts.values(), dtype=np.float64, count=len(counts)))) * idf[
                cols
            ]
            vals /= np.linalg.norm(vals)
            scores += self._coef[:, offset + cols] @ vals
        scores -= scores.max()
        p = np.exp(scores)
        return p / p.sum()

    def predict(self, text: str) -> tuple[str, float]:
        """The most likely label and its probability."""
        proba = self.probabilities(text)
        best = int(proba.argmax())
        return self.labels[best], float(proba[best])

    def predict_proba_reference(self, text: str) -> np.ndarray:
        """sklearn's own probabilities (for checking the direct path)."""
        return np.asarray(self._pipe.predict_proba([text])[0])

    def predict_many(self, texts: list[str]) -> list[str]:
        return [str(x) for x in self._pipe.predict(texts)]


def cache_dir() -> Path:
    """Where trained classifiers are kept between runs ($REVIEW_APP_CACHE, else ~/.cache/review_app)."""
    root = os.environ.get("REVIEW_APP_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "review_app"
    )
    return Path(root)


@lru_cache(maxsize=4)
def _trained(kind: str, path: Path | None) -> TextClassifier:
    """Train from the data file, or load the classifier trained from these exact bytes before.

    The cache key is a hash of the file, the sklearn version and this module, so
    editing the questions retrains; an unreadable cache entry is retrained too.
    """
    import sklearn

    examples = load_examples(kind, path=path)
    digest = hashlib.sha256(examples.path.read_bytes())
    digest.update(sklearn.__version__.encode())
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
