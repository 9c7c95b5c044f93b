"""Question understanding: event and role recognition, time expressions, names.

The CORTEX paper (section 5.2) maps a question to the robot event it is about
and to the social role of the person asking, with intent classifiers trained on
example questions. Here both are scikit-learn text classifiers (TF-IDF over
character and word n-grams, then logistic regression) trained from the data
files ``data/questions/events.toml`` and ``data/questions/roles.toml``; each
file also holds held-out questions on which :func:`evaluate` measures accuracy.

Beside the classifiers this module resolves time expressions ("yesterday before
noon", "two days ago at 11:24", "this morning") against the time of asking,
finds object, place, hand and action words, and turns a request for narration
in words ("briefly, what did you do with the cereal?") into verbalization
levels. Nothing here reads the memory.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import re
import tomllib
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from functools import lru_cache
from pathlib import Path
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

import numpy as np

from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir

__all__ = [
    "ROLES",
    "Anchor",
    "Evaluation",
    "LevelChoice",
    "Lexicon",
    "ParsedQuestion",
    "TextClassifier",
    "TimeWindow",
    "evaluate",
    "event_classifier",
    "kind_of_label",
    "load_examples",
    "narration_levels",
    "parse_question",
    "resolve_time",
    "role_classifier",
]

ROLES = ("therapist", "technician", "resident", "familiar")

#: Below this probability the event classifier's best label is not trusted:
#: the question is treated as outside what the robot knows.
MIN_EVENT_CONFIDENCE = 0.2


# ---------------------------------------------------------------------------
# Classifiers
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# Time expressions
# ---------------------------------------------------------------------------

_NUMBER_WORDS = {
    "one": 1,
    "a": 1,
    "an": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
}
_WEEKDAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")
_MONTH_NAMES = (
    "january", "february", "march", "april", "may", "june",
    "july", "august", "september", "october", "november", "december",
)  # fmt: skip
_MONTHS = "|".join(n for name in _MONTH_NAMES for n in (name, name[:3])) + "|sept"


def _month(word: str) -> int:
    return next(i + 1 for i, name in enumerate(_MONTH_NAMES) if name.startswith(word[:3]))


_NUM = r"(\d+|" + "|".join(_NUMBER_WORDS) + r")"
#: Parts of the day, local hours [from, to).
_PARTS = {"morning": (6, 12), "afternoon": (12, 18), "evening": (18, 24), "night": (0, 6)}


@dataclass(frozen=True)
class TimeWindow:
    """A resolved time expression: [t_from, t_to) epoch seconds, and its words."""

    t_from: float
    t_to: float
    #: What the expression said, as resolved ("yesterday before noon (2026-12-12 00:00-12:00)").
    label: str
    #: A clock time the question named ("at 11:24"), else None.
    point: float | None = None


def _number(word: str) -> int:
    return int(word) if word.isdigit() else _NUMBER_WORDS[word]


def _zone(tz: str) -> ZoneInfo:
    try:
        return ZoneInfo(tz)
    except (ZoneInfoNotFoundError, ValueError) as exc:
        raise UnknownNameError("timezone", tz, ("UTC", "Europe/Berlin", "America/New_York")) from exc


def resolve_time(text: str, *, at: float, tz: str = "UTC") -> TimeWindow | None:
    """Resolve the time expression in ``text`` relative to ``at`` (epoch s), or None.

    Understands days (today, yesterday, the day before yesterday, N days ago,
    on <weekday>, on YYYY-MM-DD), parts of days (this morning, in the afternoon,
    last night, before/after noon), clock times (at 11:24, at 9 am), spans back
    from now (in the last N hours/minutes, this week) and "since <expr>". The
    window never reaches past ``at``: the robot only knows its past.
    """
    s = " " + re.sub(r"[^\w:\-/ ]+", " ", text.lower()) + " "
    zone = _zone(tz)
    now = datetime.fromtimestamp(at, zone)
    today = now.replace(hour=0, minute=0, second=0, microsecond=0)
    words: list[str] = []

    # Spans back from now.
    m = re.search(rf" (?:in|during|over) the (?:last|past) (?:{_NUM} )?(minute|hour|day|week)s? ", s)
    if m:
        n = _number(m.group(1)) if m.group(1) else 1
        unit = {"minute": 60.0, "hour": 3600.0, "day": 86400.0, "week": 7 * 86400.0}[m.group(2)]
        return TimeWindow(at - n * unit, at, m.group(0).strip())
    if re.search(r" this week ", s):
        start = today - timedelta(days=today.weekday())
        return TimeWindow(start.timestamp(), at, "this week")

    since = " since " in s
    # The day.
    day: datetime | None = None
    if m := re.search(r" (\d{4})-(\d{2})-(\d{2}) ", s):
        day = today.replace(year=int(m.group(1)), month=int(m.group(2)), day=int(m.group(3)))
        words.append(m.group(0).strip())
    elif m := re.search(
        rf" ({_MONTHS}) (\d{{1,2}})(?:st|nd|rd|th)? | (\d{{1,2}})(?:st|nd|rd|th)? (?:of )?({_MONTHS}) ", s
    ):
        month = _month(m.group(1) or m.group(4))
        dom = int(m.group(2) or m.group(3))
        year = today.year if (month, dom) <= (today.month, today.day) else today.year - 1
        try:
            day = today.replace(year=year, month=month, day=dom)
        except ValueError:
            day = None
        else:
            words.append(m.group(0).strip())
    elif " day before yesterday " in s:
        day = today - timedelta(days=2)
        words.append("the day before yesterday")
    elif m := re.search(rf" {_NUM} days? ago ", s):
        day = today - timedelta(days=_number(m.group(1)))
        words.append(m.group(0).strip())
    elif " yesterday " in s or " last night " in s:
        day = today - timedelta(days=1)
        words.append("yesterday" if " yesterday " in s else "last night")
    elif m := re.search(r" (?:on |last )?(" + "|".join(_WEEKDAYS) + ") ", s):
        back = (today.weekday() - _WEEKDAYS.index(m.group(1))) % 7
        day = today - timedelta(days=back or (7 if " last " in m.group(0) else 0))
        words.append(m.group(1))
    elif re.search(r" (today|this (morning|afternoon|evening)|tonight|now) ", s):
        day = today
        words.append("today")

    # A clock time.
    point: datetime | None = None
    m = re.search(r" at (\d{1,2}):(\d{2})(?: ?(am|pm))? ", s) or re.search(r" at (\d{1,2}) ?(am|pm) ", s)
    if m:
        hour = int(m.group(1))
        minute = int(m.group(2)) if m.lastindex and m.lastindex >= 2 and m.group(2).isdigit() else 0
        ampm = m.group(m.lastindex) if m.lastindex and m.group(m.lastindex) in ("am", "pm") else None
        if ampm == "pm" and hour < 12:
            hour += 12
        if ampm == "am" and hour == 12:
            hour = 0
        if hour < 24 and minute < 60:
            base = day or today
            point = base.replace(hour=hour, minute=minute)
            if day is None and point > now:  # "at 11:24" later than now: yesterday's
                point -= timedelta(days=1)
            words.append(m.group(0).strip())
    if m := re.search(r" at noon ", s):
        point = (day or today).replace(hour=12)
        words.append("at noon")

    # A part of the day.
    part: tuple[int, int] | None = None
    if " before noon " in s or " before lunch " in s:
        part = (0, 12)
        words.append("before noon")
    elif " after noon " in s or " after lunch " in s:
        part = (12, 24)
        words.append("after noon")
    elif " last night " in s:
        part = (18, 30)  # into the next morning
        words.append("night")
    elif " tonight " in s:
        part = (18, 24)
        words.append("tonight")
    else:
        for name, hours in _PARTS.items():
            if f" {name} " in s:
                part = hours
                words.append(name)
                break

    if point is not None:
        width = timedelta(minutes=1) if ":" in " ".join(words) else timedelta(hours=1)
        t0 = point.timestamp()
        label = " ".join(words) + f" ({point:%Y-%m-%d %H:%M} {tz})"
        return TimeWindow(t0, min((point + width).timestamp(), at), label, point=t0)
    if day is None and part is None:
        return None
    base = day or today
    if part is not None:
        start, stop = base + timedelta(hours=part[0]), base + timedelta(hours=part[1])
        if day is None and start > now:  # "in the evening" asked in the morning: yesterday's
            start, stop = start - timedelta(days=1), stop - timedelta(days=1)
    else:
        start, stop = base, base + timedelta(days=1)
    if since:
        stop = now
    t_from, t_to = start.timestamp(), min(stop.timestamp(), at)
    label = ("since " if since else "") + " ".join(words)
    end = datetime.fromtimestamp(t_to, zone)
    shown_end = "24:00" if end.date() > start.date() and end.hour == 0 and end.minute == 0 else f"{end:%H:%M}"
    label += f" ({start:%Y-%m-%d %H:%M}-{shown_end} {tz})"
    return TimeWindow(t_from, t_to, label)


# ---------------------------------------------------------------------------
# Names: objects, places, hands, actions
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Lexicon:
    """Words that name things the robot knows, each mapped to canonical names."""

    #: phrase -> object names it may mean ("cup" -> greencup, redcup).
    objects: dict[str, tuple[str, ...]] = field(default_factory=dict)
    #: phrase -> facility name ("control table" -> controltable).
    places: dict[str, str] = field(default_factory=dict)
    #: verb -> action name ("picked" -> grasp).
    verbs: dict[str, str] = field(default_factory=dict)

    @staticmethod
    def build(
        objects: dict[str, tuple[str, str]],
        places: list[str],
        verbs: dict[str, list[str]],
    ) -> Lexicon:
        """Build from {object name: (kind, characteristic)}, facility names and {action: verbs}."""
        obj: dict[str, list[str]] = {}

        def add(phrase: str, name: str) -> None:
            phrase = phrase.strip().lower()
            if phrase and name not in obj.setdefault(phrase, []):
                obj[phrase].append(name)

        for name, (kind, characteristic) in objects.items():
            add(name, name)
            if kind:
                add(kind, name)
                for word in characteristic.split():
                    add(f"{word} {kind}", name)
                if characteristic:
                    add(f"{characteristic} {kind}", name)
        place: dict[str, str] = {}
        for name in places:
            place[name.lower()] = name
            spaced = re.sub(r"(table|setting|board|washer)(\d*)$", r" \1\2", name.lower()).strip()
            place[spaced] = name
            place[re.sub(r"\d+$", "", spaced).strip()] = name
        verb = {}
        for action, vs in verbs.items():
            for v in vs:
                v = v.lower()
                verb[v] = action
                if " " not in v and "-" not in v and not v.endswith(("ed", "ing")):
                    stem = v[:-1] if v.endswith("e") and len(v) > 3 else v
                    verb[stem + "ing"] = action
                    if re.search(r"[^aeiou][aeiou][ptgb]$", v):
                        verb[v + v[-1] + "ing"] = action
        verb.update(
            {"pick up": "grasp", "picked up": "grasp", "put down": "put-down", "set down": "put-down"}
        )
        return Lexicon({k: tuple(v) for k, v in obj.items()}, place, verb)

    @staticmethod
    def _find(text: str, phrases: list[str]) -> list[tuple[int, str]]:
        """Non-overlapping matches, longest phrase first, as (position, phrase)."""
        s = " " + re.sub(r"[^\w\- ]+", " ", text.lower().replace("'s", "")) + " "
        taken = [False] * len(s)
        found: list[tuple[int, str]] = []
        for phrase in sorted(phrases, key=len, reverse=True):
            for m in re.finditer(rf"(?<=[ ]){re.escape(phrase)}s?(?=[ ])", s):
                if not any(taken[m.start() : m.end()]):
                    found.append((m.start(), phrase))
                    for i in range(m.start(), m.end()):
                        taken[i] = True
        return sorted(found)

    def objects_in(self, text: str) -> tuple[tuple[str, ...], ...]:
        """Object mentions in order; each is the tuple of names the words may mean."""
        phrases = [p for p in self.objects if p not in self.places]
        return tuple(self.objects[p] for _, p in self._find(text, phrases))

    def places_in(self, text: str) -> tuple[str, ...]:
        return tuple(dict.fromkeys(self.places[p] for _, p in self._find(text, list(self.places))))

    def actions_in(self, text: str) -> tuple[str, ...]:
        s = re.sub(r"\bleft hand\b|\bright hand\b|\bto the (left|right)\b", " ", text.lower())
        return tuple(self.verbs[p] for _, p in self._find(s, list(self.verbs)))


def hands_in(text: str) -> tuple[str, ...]:
    s = text.lower()
    return tuple(h for h in ("left", "right") if re.search(rf"\b{h} (hand|arm|gripper)\b", s))


# ---------------------------------------------------------------------------
# Requests for narration in words
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class LevelChoice:
    """Verbalization levels (E, A, S) chosen from a request's words, and why."""

    semantic: int
    abstraction: int
    specificity: int
    #: One phrase per level saying which words set it ("'briefly' -> specificity 1").
    reasons: tuple[str, ...]


def narration_levels(text: str) -> LevelChoice:
    """Choose semantic level, abstraction and specificity from a request's words.

    Semantic 1 (task) for summaries, 2 (actions) for what was done, 3 (primitive
    motions) for how a hand or the base moved. Abstraction 1 for coordinates or
    exact positions, 3 for rough descriptions, else 2. Specificity 1 for brief
    requests, 3 for detailed ones, else 2.
    """
    s = text.lower()
    reasons: list[str] = []

    def hit(pattern: str) -> str | None:
        m = re.search(pattern, s)
        return m.group(0) if m else None

    if w := hit(r"\bsumm?ari[sz]e\w*|\boverview\b|\bstory\b|\bmy day\b|\bsummary\b"):
        semantic = 1
    elif w := hit(
        r"\bhow (did )?you moved?\b|\bmov(ed|ing) your\b|\bmotions?\b|\bhand\b|\barm\b|\bbase\b|\bplatform\b|\bwhere you went\b|\bmoves\b"
    ):
        semantic = 3
    else:
        w = hit(r"\bwhat (did|have) you (do|done)\b|\bsteps?\b|\bactions?\b|\bwhat you did\b")
        semantic = 2
    reasons.append(f"'{w}' -> semantic level {semantic}" if w else "no cue -> semantic level 2 (actions)")

    if w := hit(r"\bcoordinates?\b|\bexact(ly)?\b|\bprecise(ly)?\b|\bin millimet\w+"):
        abstraction = 1
    elif w := hit(r"\brough(ly)?\b|\bgeneral(ly)?\b|\bvaguely\b|\bdirections?\b"):
        abstraction = 3
    else:
        abstraction = 2
    reasons.append(f"'{w}' -> abstraction {abstraction}" if w else "no cue -> abstraction 2 (places)")

    if w := hit(r"\bbrief(ly)?\b|\bshort\b|\bquick(ly)?\b|\bsumm?ar\w+|\boverview\b"):
        specificity = 1
    elif w := hit(
        r"\bin detail\b|\bdetail(s|ed)?\b|\beverything\b|\bstep by step\b|\bprecise(ly)?\b|\bexact(ly)?\b"
    ):
        specificity = 3
    else:
        specificity = 2
    reasons.append(f"'{w}' -> specificity {specificity}" if w else "no cue -> specificity 2")
    return LevelChoice(semantic, abstraction, specificity, tuple(reasons))


# ---------------------------------------------------------------------------
# The whole question
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Anchor:
    """ "before/after <action> the <object>": a time relative to an earlier step."""

    relation: str  # "before" or "after"
    action: str  # action name, "" if only an object was named
    objects: tuple[str, ...]


@dataclass(frozen=True)
class ParsedQuestion:
    """Everything question understanding found in one question."""

    text: str
    #: Event label (a causal-log pattern, "action", "fact.*", "where", "narrate", "unknown").
    event: str
    event_confidence: float
    #: "why", "fact", "narrate", "where" or "unknown".
    kind: str
    role: str
    role_confidence: float
    #: True when the role came from the caller, not the classifier.
    role_given: bool
    window: TimeWindow | None
    #: Object mentions, each the names the words may mean.
    objects: tuple[tuple[str, ...], ...]
    places: tuple[str, ...]
    hands: tuple[str, ...]
    actions: tuple[str, ...]
    #: "first" or "last" when asked ("when did you first ..."), else "".
    order: str
    #: "success", "failure" or "" for how-often questions.
    outcome: str
    #: "see" when the question is about seeing/noticing an object, else "".
    perceive: str
    anchor: Anchor | None


def parse_question(
    text: str,
    *,
    at: float,
    tz: str = "UTC",
    role: str = "auto",
    lexicon: Lexicon | None = None,
) -> ParsedQuestion:
    """Recognize the event and role of ``text`` and find its times and names."""
    if role != "auto" and role not in ROLES:
        raise UnknownNameError("role", role, ("auto", *ROLES))
    lexicon = lexicon or Lexicon()
    event, p_event = event_classifier().predict(text)
    if p_event < MIN_EVENT_CONFIDENCE:
        event = "unknown"
    if role == "auto":
        role, p_role, given = (*role_classifier().predict(text), False)
    else:
        p_role, given = 1.0, True
    s = text.lower()
    order = "first" if re.search(r"\bfirst\b|\bearliest\b", s) else ""
    if re.search(r"\blast\b(?! (night|week|hour|minute|day))|\blatest\b|\bmost recent", s):
        order = "last"
    outcome = ""
    if re.search(r"\bfail\w*|\bunsuccessful|\bretr(y|ies)", s):
        outcome = "failure"
    elif re.search(r"\bsucce\w*|\bsuccessful", s):
        outcome = "success"
    perceive = "see" if re.search(r"\b(see|saw|seen|notice\w*|spot\w*|observe\w*)\b", s) else ""
    anchor = None
    if m := re.search(r"\b(before|after)\b(.+)$", s):
        rest = m.group(2)
        if not re.match(r"\s*(noon|lunch)\b", rest):
            acts = lexicon.actions_in(rest)
            objs = lexicon.objects_in(rest)
            if acts or objs:
                anchor = Anchor(m.group(1), acts[0] if acts else "", objs[0] if objs else ())
    head = s[: m.start()] if m and anchor else s
    # "how long did it take", "it took me": not the action take (grasp).
    head = re.sub(
        r"\b(did|does|will|would|should) (it|that|this) take\b|\btake (you|me)\b|\b(it|that) took\b",
        " ",
        head,
    )
    return ParsedQuestion(
        text=text,
        event=event,
        event_confidence=p_event,
        kind=kind_of_label(event),
        role=role,
        role_confidence=p_role,
        role_given=given,
        window=resolve_time(text, at=at, tz=tz),
        objects=lexicon.objects_in(head),
        places=lexicon.places_in(head),
        hands=hands_in(text),
        actions=lexicon.actions_in(head),
        order=order,
        outcome=outcome,
        perceive=perceive,
        anchor=anchor,
    )
