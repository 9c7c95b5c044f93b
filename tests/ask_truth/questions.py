"""The question set: phrasings of ``questions.toml`` filled from the episode files' facts, and grading.

Each question carries its truth as an :class:`Expect` computed by :class:`~.truth.Truth`; an answer is
*correct* when it says what the truth says, *refused* when it says it does not know or understand,
else *wrong* (confidently wrong: it answered another question or got the fact wrong).
"""

from __future__ import annotations

import math
import re
import tomllib
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import date, datetime
from pathlib import Path
from typing import Any

from .truth import Step, Truth, name_variants

_HERE = Path(__file__).resolve().parent
_REFUSAL = re.compile(
    r"\bI (?:don't|do not|did not|didn't) (?:know|understand)\b|\bI (?:can't|cannot) tell\b|\bnot sure which\b",
    re.I,
)
_NUMBER_WORDS = (
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen "
    "sixteen seventeen eighteen nineteen twenty"
).split()
_GERUND = {"wipe": "wiping", "pour": "pouring", "stir": "stirring", "grasp": "grasping", "move": "driving"}


@dataclass(frozen=True)
class Expect:
    """What a correct answer says."""

    #: Every group must appear in the answer (any one phrase of a group).
    things: tuple[tuple[str, ...], ...] = ()
    number: int | None = None
    yes: bool | None = None
    duration_s: float | None = None
    levels: dict[str, int] = field(default_factory=dict)
    #: Bounded summary: at most this many characters, naming the day (any of ``day_names``).
    max_chars: int | None = None
    day_names: tuple[str, ...] = ()
    #: A "when" answer: some clock time it states lies in [earliest, latest] (seconds after local
    #: midnight), give or take a minute (an answer rounds to the minute).
    clock_s: tuple[float, float] | None = None


@dataclass(frozen=True)
class Question:
    kind: str
    text: str
    at: float
    expect: Expect


# -- grading ---------------------------------------------------------------------------------------
def _norm(text: str) -> str:
    return " " + re.sub(r"[^a-z0-9]+", " ", text.lower()) + " "


def _has(text: str, phrase: str) -> bool:
    return f" {_norm(phrase).strip()} " in text or f" {phrase.replace(' ', '')} " in text


def _numbers(text: str) -> set[int]:
    found = {int(n) for n in re.findall(r"\b\d+\b", text)}
    words = _norm(text).split()
    found |= {_NUMBER_WORDS.index(w) for w in words if w in _NUMBER_WORDS}
    return found


_UNIT_S = {"h": 3600, "hour": 3600, "hours": 3600, "min": 60, "minute": 60, "minutes": 60, "mins": 60}
_UNIT_S |= {"s": 1, "sec": 1, "secs": 1, "second": 1, "seconds": 1}


def _durations(text: str) -> list[float]:
    """Every duration the text states; adjacent parts add up ("1 h 5 min" = 3900 s)."""
    out: list[float] = []
    pattern = r"(\d+(?:\.\d+)?)\s*(hours?|h|minutes?|mins?|min|seconds?|secs?|sec|s)\b"
    last_end = -10
    for m in re.finditer(pattern, text.lower()):
        value = float(m.group(1)) * _UNIT_S[m.group(2)]
        if out and m.start() - last_end <= 6:
            out[-1] += value
        else:
            out.append(value)
        last_end = m.end()
    return out


_CLOCK = re.compile(r"\b(\d{1,2}):(\d{2})(?::(\d{2}))?\s*(?:(a\.?m\.?|p\.?m\.?)(?![a-z]))?", re.I)


def _clock_times(text: str) -> list[float]:
    """Every clock time the text states ("8:03", "16:40:12", "4:40 pm"), in seconds after midnight."""
    out: list[float] = []
    for m in _CLOCK.finditer(text):
        h, mi, sec = int(m.group(1)), int(m.group(2)), int(m.group(3) or 0)
        half = (m.group(4) or "").lower().replace(".", "")
        if half and not 1 <= h <= 12:
            continue
        if half:
            h = h % 12 + (12 if half == "pm" else 0)
        if h < 24 and mi < 60 and sec < 60:
            out.append(h * 3600.0 + mi * 60 + sec)
    return out


def grade(question: Question, text: str, levels: Any = None) -> str:
    """``correct``, ``refused`` or ``wrong``."""
    e = question.expect
    if _REFUSAL.search(text):
        return "refused"
    norm = _norm(text)
    ok = all(any(_has(norm, p) for p in group) for group in e.things)
    if e.number is not None:
        ok = ok and e.number in _numbers(text)
    if e.yes is not None:
        first = norm.split()[0] if norm.split() else ""
        ok = ok and first == ("yes" if e.yes else "no")
    if e.duration_s is not None:
        ok = ok and any(abs(d - e.duration_s) <= max(3.0, 0.1 * e.duration_s) for d in _durations(text))
    if e.levels:
        got = {} if levels is None else {k: getattr(levels, k) for k in e.levels}
        ok = ok and got == e.levels
    if e.max_chars is not None:
        ok = ok and len(text) <= e.max_chars and any(_has(norm, d) for d in e.day_names)
    if e.clock_s is not None:
        lo, hi = e.clock_s
        ok = ok and any(lo - 60.0 <= c <= hi + 60.0 for c in _clock_times(text))
    return "correct" if ok else "wrong"


# -- building the set --------------------------------------------------------------------------------
@dataclass(frozen=True)
class DayRef:
    phrase: str
    day: date
    h0: int = 0
    h1: int = 24


def _ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def day_refs(days: Sequence[date], today: date) -> dict[date, list[DayRef]]:
    """Ways to name each whole day, relative ones against ``today``."""
    out: dict[date, list[DayRef]] = {}
    for d in days:
        wd = d.strftime("%A")
        refs = [
            DayRef(f"on {wd}", d),
            DayRef(f"on {d.strftime('%B')} {_ordinal(d.day)}", d),
            DayRef(f"on {d.day} {d.strftime('%B')} {d.year}", d),
            DayRef(f"on {wd}, {d.strftime('%B')} {d.day}", d),
        ]
        back = (today - d).days
        refs.append(DayRef({0: "today", 1: "yesterday", 2: "two days ago", 3: "three days ago"}[back], d))
        out[d] = refs
    return out


def part_refs(days: Sequence[date], today: date) -> list[DayRef]:
    out = []
    for d in days:
        wd = d.strftime("%A")
        out += [DayRef(f"on {wd} morning", d, 0, 12), DayRef(f"on {wd} afternoon", d, 12, 18)]
        out.append(DayRef(f"before noon on {wd}", d, 0, 12))
    out.append(DayRef("this morning", today, 0, 12))
    return out


def clock_phrase(t: datetime, style: int) -> str:
    h, m = t.hour, t.minute
    h12 = h % 12 or 12
    part = "in the morning" if h < 12 else ("in the afternoon" if h < 18 else "in the evening")
    if style % 4 == 0:
        return f"{h}:{m:02d}"
    if style % 4 == 1:
        return f"{h12}:{m:02d} {part}"
    if style % 4 == 2:
        return f"{h12}:{m:02d} {'am' if h < 12 else 'pm'}"
    return f"{h12}:{m:02d} {part}"


class QuestionSet:
    """Fills the phrasings from the truth."""

    def __init__(self, truth: Truth, at: float, kitchens: Sequence[str]) -> None:
        self.truth = truth
        self.at = at
        self.doc = tomllib.loads((_HERE / "questions.toml").read_text())
        self.names = name_variants(kitchens)
        self.days = truth.days()
        self.today = truth.day_of(at)
        self.refs = day_refs(self.days, self.today)
        self.questions: list[Question] = []
        self._n = 0

    # helpers
    def variants(self, thing: str) -> tuple[str, ...]:
        base = {thing, re.sub(r"(\d+)$", r" \1", thing)}
        for noun in ("mug", "cup", "bowl", "table", "setting", "board", "washer", "cereal", "cloth"):
            if thing.endswith(noun) and thing != noun:
                base.add(thing[: -len(noun)] + " " + noun)
        return tuple(sorted(base | set(self.names.get(thing, ()))))

    def said(self, thing: str) -> str:
        """How a question names ``thing``: its spoken or display name, varied."""
        options = [v for v in self.variants(thing) if " " in v] or [thing]
        self._n += 1
        return options[self._n % len(options)]

    def phrasing(self, kind: str) -> str:
        options = self.doc["phrasings"][kind]
        self._n += 1
        return str(options[self._n % len(options)])

    def ref(self, d: date) -> DayRef:
        self._n += 1
        refs = self.refs[d]
        return refs[self._n % len(refs)]

    def add(self, kind: str, text: str, expect: Expect, **slots: str) -> None:
        if "day" in slots:
            slots.setdefault("day_cap", slots["day"][0].upper() + slots["day"][1:])
        filled = text.format(**slots)
        filled = filled[0].upper() + filled[1:]
        self.questions.append(Question(kind, filled, self.at, expect))

    def step_things(self, step: Step) -> tuple[tuple[str, ...], ...]:
        """What an answer about ``step`` must name: its object, else its place."""
        if step.obj:
            return (self.variants(step.obj),)
        return (self.variants(step.place),)

    def day_names(self, d: date) -> tuple[str, ...]:
        return (
            d.strftime("%A").lower(),
            d.isoformat(),
            f"{d.strftime('%B').lower()} {d.day}",
            f"{d.day} {d.strftime('%B').lower()}",
        )

    # kinds
    def build(self) -> list[Question]:
        t = self.truth
        for d in self.days:
            whole = t.window(d)
            work = t.in_window(whole)
            n_tasks = t.tasks(whole)
            for _ in range(2):
                r = self.ref(d)
                self.add(
                    "describe",
                    self.phrasing("describe"),
                    Expect(max_chars=1500, day_names=self.day_names(d)),
                    day=r.phrase,
                )
            for _ in range(3):
                r = self.ref(d)
                self.add("count", self.phrasing("count_tasks"), Expect(number=n_tasks), day=r.phrase)
                self.add(
                    "count",
                    self.phrasing("count_grasps"),
                    Expect(number=sum(t.grasps(whole).values())),
                    day=r.phrase,
                )
            self.add(
                "first",
                self.phrasing("first"),
                Expect(things=self.step_things(work[0])),
                day=self.ref(d).phrase,
            )
            self.add(
                "first",
                self.phrasing("first"),
                Expect(things=self.step_things(work[0])),
                day=self.ref(d).phrase,
            )
            self.add(
                "last",
                self.phrasing("last"),
                Expect(things=self.step_things(work[-1])),
                day=self.ref(d).phrase,
            )
            self.add(
                "last",
                self.phrasing("last"),
                Expect(things=self.step_things(work[-1])),
                day=self.ref(d).phrase,
            )
            visits = t.visits(whole)
            for place, n in sorted(visits.items())[:4]:
                self.add(
                    "count",
                    self.phrasing("count_visits"),
                    Expect(number=n),
                    day=self.ref(d).phrase,
                    place=self.said(place),
                )
            for place in sorted({s.place for s in t.actions(whole, "open")})[:2]:
                n_open = sum(1 for s in t.actions(whole, "open") if s.place == place)
                self.add(
                    "count",
                    "How many times did you open the {place} {day}?",
                    Expect(number=n_open),
                    day=self.ref(d).phrase,
                    place=self.said(place),
                )
            self._rank(d, "rank_object", t.grasps(whole))
            self._rank(d, "rank_place", visits)
            span = work[-1].t_stop - work[0].t_start
            self.add(
                "duration", self.phrasing("duration_work"), Expect(duration_s=span), day=self.ref(d).phrase
            )
            for action in ("wipe", "pour", "stir"):
                steps = t.actions(whole, action)
                if steps:
                    total = sum(s.t_stop - s.t_start for s in steps)
                    self.add(
                        "duration",
                        self.phrasing("duration_action"),
                        Expect(duration_s=total),
                        day=self.ref(d).phrase,
                        verbing=_GERUND[action],
                    )
            self._times(d)
            self._sequence(d, work)
            self._failures(d)
            self._yesno(d)
        self._objects()
        self._cortex()
        for part in part_refs(self.days, self.today):
            win = t.window(part.day, part.h0, part.h1)
            if t.in_window(win):
                self.add("count", self.phrasing("count_tasks"), Expect(number=t.tasks(win)), day=part.phrase)
        for k, entry in enumerate(self.doc["narrate"]):
            for d in self.days[k % 2 :: 2]:
                self.add(
                    "narrate", entry["text"], Expect(levels=dict(entry["levels"])), day=self.ref(d).phrase
                )
        return self.questions

    def _rank(self, d: date, kind: str, counts: Counter[str]) -> None:
        top = counts.most_common(2)
        if top and (len(top) == 1 or top[0][1] > top[1][1]):
            for _ in range(2):
                self.add(
                    "rank",
                    self.phrasing(kind),
                    Expect(things=(self.variants(top[0][0]),)),
                    day=self.ref(d).phrase,
                )

    def _times(self, d: date) -> None:
        """At-time and where-was-I questions at whole minutes that fall inside a step."""
        t = self.truth
        lo, hi = t.window(d)
        minute = math.ceil(lo / 60) * 60
        picked_action = picked_where = picked_open = 0
        seen_open: set[str] = set()
        for s in t.in_window((lo, hi), work=False):
            mark = math.ceil((s.t_start + 1.5) / 60) * 60
            if not s.t_start + 1.5 <= mark <= s.t_stop - 1.5 or mark < minute:
                continue
            local = datetime.fromtimestamp(mark, t.zone)
            phrase = clock_phrase(local, picked_action + picked_where)
            turn_for_action = picked_action <= picked_where
            if (
                s.action not in ("wait", "move")
                and picked_action < 5
                and (turn_for_action or picked_where >= 5)
            ):
                self.add(
                    "at_time",
                    self.phrasing("at_time"),
                    Expect(things=self.step_things(s)),
                    day=self.ref(d).phrase,
                    time=phrase,
                )
                picked_action += 1
            elif picked_where < 5 and s.action != "move":
                place = s.place if s.action != "wait" else self._last_arrival(s)
                if not place:
                    continue
                self.add(
                    "where_robot",
                    self.phrasing("where_robot"),
                    Expect(things=(self.variants(place),)),
                    day=self.ref(d).phrase,
                    time=phrase,
                )
                picked_where += 1
            else:
                continue
            minute = mark + 60
        for s in t.in_window((lo, hi)):
            if s.action == "open" and s.place not in seen_open and picked_open < 2:
                nxt = t.neighbour(s, 1)
                if nxt is not None and nxt.obj:
                    local = datetime.fromtimestamp(s.t_start + 1.0, t.zone)
                    self.add(
                        "why",
                        self.phrasing("why_open"),
                        Expect(things=(self.variants(nxt.obj),)),
                        day=self.ref(d).phrase,
                        place=self.said(s.place),
                        time=f"{local.hour}:{local.minute:02d}",
                    )
                    seen_open.add(s.place)
                    picked_open += 1

    def _last_arrival(self, step: Step) -> str:
        moves = [
            s
            for s in self.truth.steps
            if s.episode == step.episode
            and s.action == "move"
            and s.t_stop <= step.t_start
            and s.outcome == "success"
        ]
        return moves[-1].fields["to"] if moves else ""

    def _event(self, s: Step, *, perfect: bool = False) -> str:
        obj, place = self.said(s.obj) if s.obj else "", self.said(s.place)
        target = self.said(s.fields["target"]) if "target" in s.fields else ""
        if s.action == "grasp":
            return f"{'grasped' if perfect else 'picked up'} the {obj}"
        if s.action == "put-down":
            return f"put the {obj} down on the {place}"
        if s.action == "pour":
            return f"poured the {obj} into the {target}"
        if s.action == "wipe":
            return f"wiped the {place} with the {obj}"
        return f"stirred the {target} with the {obj}"

    def _sequence(self, d: date, work: list[Step]) -> None:
        """Before/after an action that happens once that day."""
        key = Counter((s.action, s.obj, s.fields.get("target", "")) for s in work)
        n = 0
        for s in work:
            if (
                s.action in ("grasp", "pour", "wipe", "stir", "put-down")
                and key[(s.action, s.obj, s.fields.get("target", ""))] == 1
                and n < 4
            ):
                prev, nxt = self.truth.neighbour(s, -1), self.truth.neighbour(s, 1)
                if prev is not None and n % 2 == 0:
                    self.add(
                        "before",
                        self.phrasing("before"),
                        Expect(things=self.step_things(prev)),
                        day=self.ref(d).phrase,
                        event=self._event(s),
                        event_pp=self._event(s, perfect=True),
                    )
                    n += 1
                elif nxt is not None and n % 2 == 1:
                    self.add(
                        "after",
                        self.phrasing("after"),
                        Expect(things=self.step_things(nxt)),
                        day=self.ref(d).phrase,
                        event=self._event(s),
                        event_pp=self._event(s, perfect=True),
                    )
                    n += 1

    def _failures(self, d: date) -> None:
        t = self.truth
        fails = t.failures(t.window(d))
        missed = [s for s in fails if s.action == "grasp"]
        if fails:
            # An aborted move of the follow run is the following that was aborted.
            things = tuple(
                ("follow", "following", *self.variants(s.place))
                if s.action == "move"
                else self.step_things(s)[0]
                for s in fails
            )
            for _ in range(2):
                self.add("failure", self.phrasing("failures"), Expect(things=things), day=self.ref(d).phrase)
        else:
            self.add("failure", "Did anything go wrong {day}?", Expect(yes=False), day=self.ref(d).phrase)
        for s in missed:
            for _ in range(3):
                self.add(
                    "why",
                    self.phrasing("why_failure"),
                    Expect(things=(("empty", "nothing", "missed", "miss"),)),
                    day=self.ref(d).phrase,
                    object=self.said(s.obj),
                )
        for _ in range(2):
            self.add(
                "yesno", self.phrasing("yesno_grasp_failed"), Expect(yes=bool(missed)), day=self.ref(d).phrase
            )

    def _yesno(self, d: date) -> None:
        t = self.truth
        whole = t.window(d)
        grasped = t.grasps(whole)
        visited = t.visits(whole)
        everything = sorted({s.obj for s in t.steps if s.action == "grasp"})
        places = sorted({s.fields["to"] for s in t.steps if s.action == "move"})
        for k in range(3):
            obj = everything[(k * 5 + d.day) % len(everything)]
            self.add(
                "yesno",
                self.phrasing("yesno_object"),
                Expect(yes=obj in grasped),
                day=self.ref(d).phrase,
                object=self.said(obj),
            )
            place = places[(k * 3 + d.day) % len(places)]
            self.add(
                "yesno",
                self.phrasing("yesno_place"),
                Expect(yes=place in visited),
                day=self.ref(d).phrase,
                place=self.said(place),
            )

    def _objects(self) -> None:
        t = self.truth
        handled = sorted({s.obj for s in t.steps if s.action == "grasp"})
        week = t.grasps((0.0, self.at))
        for obj in handled:
            seen = t.where_now(obj, self.at)
            if seen is not None and seen.facility:
                for _ in range(2):
                    self.add(
                        "where_object",
                        self.phrasing("where_object"),
                        Expect(things=(self.variants(seen.facility),)),
                        object=self.said(obj),
                    )
            self.add("count", self.phrasing("count_object"), Expect(number=week[obj]), object=self.said(obj))

    def _cortex(self) -> None:
        t = self.truth
        start = t.event_times("Robot.task = following")
        stop = t.event_times("Robot.task_abort = following")
        if not (start and stop):
            return
        for k in range(3):
            self.add(
                "duration", self.doc["phrasings"]["duration_follow"][k], Expect(duration_s=stop[0] - start[0])
            )
            self.add(
                "why",
                self.doc["phrasings"]["why_follow"][k],
                Expect(things=(("battery",), ("unsafe", "path"))),
            )
        for text in self.doc["phrasings"]["why_alarm"]:
            self.add("why", text, Expect(things=(("follow", "following"),)))
        self.add(
            "yesno",
            "Did you abort anything two days ago?",
            Expect(yes=True, things=(("follow", "following"),)),
        )


def build_questions(truth: Truth, at: float, kitchens: Sequence[str]) -> list[Question]:
    return QuestionSet(truth, at, kitchens).build()


def tally(results: Sequence[tuple[Question, str]]) -> dict[str, Any]:
    """Accuracy per kind, overall, confidently-wrong and refusal rates."""
    by_kind: dict[str, Counter[str]] = {}
    for q, outcome in results:
        by_kind.setdefault(q.kind, Counter())[outcome] += 1
    n = len(results)
    total = Counter(outcome for _, outcome in results)
    return {
        "n": n,
        "correct": total["correct"] / n,
        "confidently_wrong": total["wrong"] / n,
        "refused": total["refused"] / n,
        "per_kind": {k: c["correct"] / sum(c.values()) for k, c in sorted(by_kind.items())},
        "per_kind_n": {k: sum(c.values()) for k, c in sorted(by_kind.items())},
    }
