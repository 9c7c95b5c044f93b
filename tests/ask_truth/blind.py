"""The blind question set: ``blind.toml``'s phrasings filled from :class:`~.truth.Truth`'s facts.

Written apart from the parser and from the tuned and held-out sets' wording, and never changed after
seeing the parser's answers, so its score is a blind figure. Every expectation is computed here from
the facts truth.py reads out of the episode files (plan steps, object sightings, causal events); the
answers are graded by :func:`.questions.grade`, as for the other sets.
"""

from __future__ import annotations

import math
import re
import tomllib
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import date, datetime
from pathlib import Path
from typing import Any

from .questions import Expect, Question
from .truth import Step, Truth, name_variants

_HERE = Path(__file__).resolve().parent
_NOUNS = ("mug", "cup", "bowl", "table", "setting", "board", "washer", "cereal", "cloth", "pot", "top")
_GERUND = {"wipe": "wiping", "pour": "pouring", "stir": "stirring"}
_ORDWORDS = {3: "third", 4: "fourth", 5: "fifth", 6: "sixth", 7: "seventh", 8: "eighth", 9: "ninth"}
_HOUR_WORDS = "twelve one two three four five six seven eight nine ten eleven".split()
_MINUTE_WORDS = {5: "five", 10: "ten", 15: "quarter", 20: "twenty", 25: "twenty-five", 30: "half"}
#: Where a thing is put "in" rather than "on".
_CONTAINERS = ("fridge", "dishwasher", "cupboard", "larder", "sink", "basin")
#: Actions an event phrase names, and what of the step the phrase says (so "once that day" is decidable).
_EVENT_KEY = {
    "grasp": ("obj",),
    "put-down": ("obj", "place"),
    "pour": ("obj", "target"),
    "wipe": ("obj", "place"),
    "stir": ("obj", "target"),
    "open": ("place",),
    "close": ("place",),
}
_MISSED = ("empty", "nothing", "missed", "miss")
_COLOURS = ("red", "green", "blue", "white", "black", "yellow")


def _ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def _part_of_day(h: int) -> str:
    return "in the morning" if h < 12 else ("in the afternoon" if h < 18 else "in the evening")


def clock(t: datetime, style: int) -> str:
    """A clock time as people type or say it; never a 12-hour time without its half of the day."""
    h, m = t.hour, t.minute
    h12 = h % 12 or 12
    ampm = "am" if h < 12 else "pm"
    if style % 7 == 4 and m % 5 == 0:
        if m == 0:
            return f"{_HOUR_WORDS[h % 12]} o'clock {_part_of_day(h)}"
        if m <= 30:
            return f"{_MINUTE_WORDS[m]} past {_HOUR_WORDS[h % 12]} {_part_of_day(h)}"
        to = 60 - m
        return f"{_MINUTE_WORDS[to]} to {_HOUR_WORDS[(h + 1) % 12]} {_part_of_day(h)}"
    return [
        f"{h12}:{m:02d} {ampm}",
        f"{h:02d}:{m:02d}",
        f"{h12}:{m:02d} {_part_of_day(h)}",
        f"{h12}.{m:02d}{ampm}",
        f"{h}:{m:02d}",
        f"{h12}:{m:02d} {'a.m.' if h < 12 else 'p.m.'}",
        f"around {h12}:{m:02d} {ampm}",
    ][style % 7]


@dataclass(frozen=True)
class Period:
    """Part of a day: its phrase and its window in local hours."""

    phrase: str
    day: date
    h0: int
    h1: int


def _seconds_of_day(t: datetime) -> float:
    return t.hour * 3600.0 + t.minute * 60 + t.second + t.microsecond / 1e6


class BlindSet:
    """Fills ``blind.toml`` from the truth."""

    def __init__(self, truth: Truth, at: float, kitchens: Sequence[str]) -> None:
        self.truth = truth
        self.at = at
        self.doc: dict[str, Any] = tomllib.loads((_HERE / "blind.toml").read_text())
        self.names = name_variants(kitchens)
        self.days = truth.days()
        self.today = truth.day_of(at)
        self.questions: list[Question] = []
        self._turn: Counter[str] = Counter()
        #: When the robot was following someone: from "Robot.task = following" to the next task event.
        self.following: list[tuple[float, float]] = []
        tasks = [e for e in truth.events if e.event.startswith("Robot.task")]
        for e, nxt in zip(tasks, tasks[1:], strict=False):
            if e.event == "Robot.task = following":
                self.following.append((e.t, nxt.t))

    # -- helpers ----------------------------------------------------------------------------------
    def _next(self, key: str, options: Sequence[Any]) -> Any:
        k = self._turn[key]
        self._turn[key] += 1
        return options[k % len(options)]

    def variants(self, thing: str) -> tuple[str, ...]:
        base = {thing, re.sub(r"(\d+)$", r" \1", thing)}
        for noun in _NOUNS:
            if thing.endswith(noun) and thing != noun:
                base.add(thing[: -len(noun)] + " " + noun)
        return tuple(sorted(base | set(self.names.get(thing, ()))))

    def said(self, thing: str) -> str:
        """How a question names ``thing``: a spoken or shown name, once in a while misspelt.

        A thing without one is said as its id ("worktop"), or split where the id joins a colour
        and a noun ("whitemug" -> "white mug").
        """
        options = list(self.names.get(thing, ()))
        if not options:
            split = [v for v in self.variants(thing) if " " in v and v.split()[0] in _COLOURS]
            options = split or [thing]
        typo = self.doc["names"]["typos"].get(thing)
        k = self._turn["said:" + thing]
        if typo and k in (2, 7):
            self._turn["said:" + thing] += 1
            return str(typo)
        return str(self._next("said:" + thing, options))

    def _date_slots(self, d: date) -> dict[str, Any]:
        return {
            "weekday": d.strftime("%A"),
            "weekday_lower": d.strftime("%A").lower(),
            "wd3": d.strftime("%a"),
            "month": d.strftime("%B"),
            "mon": d.strftime("%b"),
            "dom": d.day,
            "ord": _ordinal(d.day),
            "ordword": _ORDWORDS.get(d.day, _ordinal(d.day)),
            "iso": d.isoformat(),
            "typo": self.doc["days"]["typos"].get(d.strftime("%A"), d.strftime("%A")),
        }

    def day(self, d: date) -> str:
        styles = self.doc["days"]["styles"]
        relative = self.doc["days"]["relative"].get(str((self.today - d).days), [])
        for _ in range(len(styles)):
            style = self._next("day", styles)
            if style == "{relative}":
                if relative:
                    return str(self._next(f"rel:{d}", relative))
                continue
            return str(style.format(**self._date_slots(d)))
        return f"on {d.strftime('%A')}"

    def periods(self) -> list[Period]:
        """Each part of a day the robot worked in, named the ways blind.toml's [[parts]] allow."""
        out: list[Period] = []
        for d in self.days:
            back = (self.today - d).days
            for h0, h1 in ((0, 12), (12, 18), (12, 24)):
                if not self.truth.in_window(self.truth.window(d, h0, h1)):
                    continue
                fits = [p for p in self.doc["parts"] if (p["h0"], p["h1"]) == (h0, h1)]
                relative = [p for p in fits if p.get("rel") == back]
                plain = [p for p in fits if "rel" not in p]
                chosen = relative[:1] + [self._next(f"part:{h0}", plain)]
                if h0 == 0:  # mornings twice: most of the work is there
                    chosen.append(self._next(f"part:{h0}", plain))
                for p in chosen[: 2 if h0 == 0 else 1]:
                    out.append(Period(p["text"].format(**self._date_slots(d)), d, h0, h1))
        return out

    def add(self, kind: str, key: str, expect: Expect, **slots: Any) -> None:
        self.add_text(kind, str(self._next(key, self.doc["phrasings"][key])), expect, **slots)

    def add_text(self, kind: str, text: str, expect: Expect, **slots: Any) -> None:
        for name in ("day", "period"):
            if name in slots:
                phrase = str(slots[name])
                slots[f"{name}_cap"] = phrase[0].upper() + phrase[1:]
                slots[f"{name}_bare"] = phrase.removeprefix("on ")
        filled = text.format(**slots)
        self.questions.append(Question(kind, filled[0].upper() + filled[1:], self.at, expect))

    def things(self, step: Step) -> tuple[str, ...]:
        """What an answer about ``step`` must name: its object, else its place; a drive while
        following someone may be told as the following."""
        names = self.variants(step.obj or step.place)
        if step.action == "move" and any(lo < step.t_stop and step.t_start < hi for lo, hi in self.following):
            names += ("follow", "following", "followed")
        return names

    def day_names(self, d: date) -> tuple[str, ...]:
        return (
            d.strftime("%A").lower(),
            d.isoformat(),
            f"{d.strftime('%B').lower()} {d.day}",
            f"{d.day} {d.strftime('%B').lower()}",
        )

    def event(self, s: Step) -> tuple[str, str]:
        """A phrase for ``s`` naming exactly what its :data:`_EVENT_KEY` says: (past tense, base form)."""
        obj = self.said(s.obj) if s.obj else ""
        place = self.said(s.place)
        prep = "in" if s.place in _CONTAINERS else "on"
        if s.action == "grasp":
            verb = self._next("ev:grasp", [("picked", "pick"), ("grabbed", "grab"), ("took", "take")])
            return f"{verb[0]} up the {obj}" if verb[1] == "pick" else f"{verb[0]} the {obj}", (
                f"pick up the {obj}" if verb[1] == "pick" else f"{verb[1]} the {obj}"
            )
        if s.action == "put-down":
            if self._next("ev:put", [0, 1]):
                return f"placed the {obj} {prep} the {place}", f"place the {obj} {prep} the {place}"
            return f"put the {obj} down {prep} the {place}", f"put the {obj} down {prep} the {place}"
        if s.action == "pour":
            target = self.said(s.fields["target"])
            source = f"from the {obj}" if s.obj.endswith(("pot", "jug", "kettle")) else f"the {obj}"
            return f"poured {source} into the {target}", f"pour {source} into the {target}"
        if s.action == "wipe":
            verb = self._next("ev:wipe", [("wiped", "wipe"), ("cleaned", "clean")])
            return f"{verb[0]} the {place} with the {obj}", f"{verb[1]} the {place} with the {obj}"
        if s.action == "stir":
            target = self.said(s.fields["target"])
            return f"stirred the {target} with the {obj}", f"stir the {target} with the {obj}"
        verb = ("opened", "open") if s.action == "open" else ("closed", "close")
        return f"{verb[0]} the {place}", f"{verb[1]} the {place}"

    def once(self, work: Sequence[Step]) -> list[Step]:
        """The steps an event phrase names unambiguously: successful, and the only such that day."""

        def key(s: Step) -> tuple[str, ...]:
            attrs = {"obj": s.obj, "place": s.place, "target": s.fields.get("target", "")}
            return (s.action, *(attrs[a] for a in _EVENT_KEY[s.action]))

        named = [s for s in work if s.action in _EVENT_KEY and s.outcome == "success"]
        n = Counter(key(s) for s in named)
        return [s for s in named if n[key(s)] == 1]

    def _straddles(self, lo: float, hi: float) -> bool:
        """Whether a task has steps both inside and outside [lo, hi) (its count would be ambiguous)."""
        inside = {s.task for s in self.truth.in_window((lo, hi))}
        return any(s.task in inside and not lo <= s.t_start < hi for s in self.truth.steps)

    # -- the set ----------------------------------------------------------------------------------
    def build(self) -> list[Question]:
        for d in self.days:
            self._day(d)
            self._times(d)
            self._sequence(d)
            self._failures(d)
            self._yesno(d)
        self._periods()
        self._objects()
        self._week()
        self._cortex()
        return self.questions

    def _day(self, d: date) -> None:
        t = self.truth
        whole = t.window(d)
        work = t.in_window(whole)
        for _ in range(2):
            self.add(
                "describe",
                "describe_day",
                Expect(max_chars=1500, day_names=self.day_names(d)),
                day=self.day(d),
            )
        for _ in range(2):
            self.add("count", "count_tasks", Expect(number=t.tasks(whole)), day=self.day(d))
            self.add("count", "count_grasps", Expect(number=sum(t.grasps(whole).values())), day=self.day(d))
        visits = sorted(t.visits(whole).items(), key=lambda kv: (-kv[1], kv[0]))
        for place, n in {visits[0], visits[len(visits) // 2], visits[-1]}:
            self.add("count", "count_visits", Expect(number=n), day=self.day(d), place=self.said(place))
        grasped = t.grasps(whole)
        missed = t.grasps(whole, outcome="failure")
        clean = [o for o, _ in grasped.most_common() if o not in missed]
        if len(clean) > 1:
            obj = clean[1]
            self.add(
                "count",
                "count_object_day",
                Expect(number=grasped[obj]),
                day=self.day(d),
                object=self.said(obj),
            )
        for action in self._next("count_action", [("wipe", "pour"), ("pour", "wipe")]):
            steps = t.actions(whole, action)
            if steps:
                self.add("count", "count_action", Expect(number=len(steps)), day=self.day(d), verb=action)
                break
        opened = Counter(s.place for s in t.actions(whole, "open"))
        if opened:
            place, n = opened.most_common()[-1]
            self.add("count", "count_opens", Expect(number=n), day=self.day(d), place=self.said(place))
        for key, step in (("first", work[0]), ("first", work[0]), ("last", work[-1]), ("last", work[-1])):
            self.add(key, key, Expect(things=(self.things(step),)), day=self.day(d))
        self._rank(d, "rank_object", grasped)
        self._rank(d, "rank_place", t.visits(whole))
        span = work[-1].t_stop - work[0].t_start
        self.add("duration", "duration_span", Expect(duration_s=span), day=self.day(d))
        for action in ("wipe", "pour", "stir"):
            steps = t.actions(whole, action)
            if steps:
                total = sum(s.t_stop - s.t_start for s in steps)
                self.add(
                    "duration",
                    "duration_action",
                    Expect(duration_s=total),
                    day=self.day(d),
                    verbing=_GERUND[action],
                )

    def _rank(self, d: date | None, key: str, counts: Counter[str]) -> None:
        top = counts.most_common(2)
        if top and (len(top) == 1 or top[0][1] > top[1][1]):
            slots = {"day": self.day(d)} if d is not None else {}
            self.add("rank", key, Expect(things=(self.variants(top[0][0]),)), **slots)

    def _times(self, d: date) -> None:
        """At-time, where-were-you and when questions, at whole minutes the steps make unambiguous."""
        t = self.truth
        lo, hi = t.window(d)
        steps = t.in_window((lo, hi), work=False)
        work = [s for s in steps if s.action != "wait"]
        moves = [s for s in steps if s.action == "move"]
        marks = [float(m) for m in range(int(math.ceil(lo / 60) * 60), int(hi), 60)]
        # At-time: a minute that starts inside an action; any action of that minute is a true answer.
        acting = [
            m
            for m in marks
            if any(s.t_start + 1.5 <= m <= s.t_stop - 1.5 and s.action != "move" for s in work)
        ]
        for m in acting[len(acting) // 7 :: max(1, len(acting) // 3)][:3]:
            during = [s for s in work if s.t_start < m + 60 and s.t_stop > m]
            names = tuple(sorted({v for s in during for v in self.things(s)}))
            phrase = clock(datetime.fromtimestamp(m, t.zone), self._turn["clock"])
            self._turn["clock"] += 1
            self.add("at_time", "at_time", Expect(things=(names,)), day=self.day(d), time=phrase)
        # Where-were-you: a minute that starts with the robot standing at a place (not moving); where
        # it drives to within that minute is as true an answer.
        still: list[tuple[float, frozenset[str]]] = []
        for m in marks:
            now = t.step_at(m)
            if now is None or any(s.t_start - 2 < m < s.t_stop + 2 for s in moves):
                continue
            mine = [s for s in moves if s.episode == now.episode and s.outcome == "success"]
            before = [s.fields["to"] for s in mine if s.t_stop <= m]
            after = [s.fields["from"] for s in mine if s.t_start >= m]
            place = before[-1] if before else (after[0] if after else "")
            if place:
                later = [s.fields["to"] for s in mine if m <= s.t_start < m + 60]
                still.append((m, frozenset((place, *later))))
        # Minutes at one place first (the strictest questions), then those with one drive in them.
        single = [c for c in still if len(c[1]) == 1]
        picked = single if len(single) >= 4 else single + [c for c in still if len(c[1]) == 2]
        for m, places in sorted(picked[len(picked) // 9 :: max(1, len(picked) // 4)][:4]):
            names = tuple(sorted({v for p in places for v in self.variants(p)}))
            phrase = clock(datetime.fromtimestamp(m, t.zone), self._turn["clock"])
            self._turn["clock"] += 1
            self.add("where_robot", "where_robot", Expect(things=(names,)), day=self.day(d), time=phrase)
        # When: an action that happens once that day; the answer's clock time must fall in it.
        once = [s for s in self.once(work) if s.action != "close"]
        for s in once[1 :: max(1, len(once) // 2)][:2]:
            span = (
                _seconds_of_day(datetime.fromtimestamp(s.t_start, t.zone)),
                _seconds_of_day(datetime.fromtimestamp(s.t_stop, t.zone)),
            )
            past, base = self.event(s)
            self.add("when", "when", Expect(clock_s=span), day=self.day(d), event=past, do=base)
        # Why an opening: what it fetched (the next step's object), at a minute with one opening of it.
        for s in t.actions((lo, hi), "open"):
            nxt = t.neighbour(s, 1)
            minute = math.floor(s.t_start / 60) * 60
            same = [o for o in t.actions((minute, minute + 60), "open") if o.place == s.place]
            if nxt is not None and nxt.obj and len(same) == 1:
                phrase = clock(datetime.fromtimestamp(minute, t.zone), self._turn["clock"])
                self._turn["clock"] += 1
                expect = Expect(things=(self.variants(nxt.obj),))
                self.add("why", "why_open", expect, day=self.day(d), place=self.said(s.place), time=phrase)
                break

    def _sequence(self, d: date) -> None:
        """Just before and just after an action that happens once that day."""
        t = self.truth
        work = t.in_window(t.window(d))
        asked: Counter[str] = Counter()
        for s in self.once(work)[::-1]:
            ask = "before" if asked["before"] <= asked["after"] else "after"
            near = t.neighbour(s, -1 if ask == "before" else 1)
            if near is None:
                continue
            self.add(ask, ask, Expect(things=(self.things(near),)), day=self.day(d), event=self.event(s)[0])
            asked[ask] += 1
            if sum(asked.values()) == 4:
                break

    def _failures(self, d: date) -> None:
        t = self.truth
        fails = t.failures(t.window(d))
        missed = [s for s in fails if s.action == "grasp"]
        if fails:
            # An aborted move of the follow run is the following that was aborted.
            things = tuple(
                ("follow", "following", *self.variants(s.place)) if s.action == "move" else self.things(s)
                for s in fails
            )
            for _ in range(2):
                self.add("failure", "failure", Expect(things=things), day=self.day(d))
        else:
            for _ in range(2):
                self.add("failure", "no_failure", Expect(yes=False), day=self.day(d))
        for s in missed:
            self.add(
                "failure",
                "failure_cause",
                Expect(things=(self.variants(s.obj), _MISSED)),
                day=self.day(d),
                object=self.said(s.obj),
            )
            for _ in range(2):
                self.add(
                    "why", "why_missed", Expect(things=(_MISSED,)), day=self.day(d), object=self.said(s.obj)
                )
        self.add("yesno", "yesno_missed", Expect(yes=bool(missed)), day=self.day(d))

    def _yesno(self, d: date) -> None:
        t = self.truth
        whole = t.window(d)
        grasped, visited = t.grasps(whole), t.visits(whole)
        objects = sorted({s.obj for s in t.steps if s.action == "grasp"})
        places = sorted({s.fields["to"] for s in t.steps if s.action == "move"})
        yes_obj = [o for o in objects if o in grasped]
        no_obj = [o for o in objects if o not in grasped]
        yes_place = [p for p in places if p in visited]
        no_place = [p for p in places if p not in visited]
        for pool, key, slot in (
            (yes_obj, "yesno_object", "object"),
            (no_obj, "yesno_object", "object"),
            (yes_place, "yesno_place", "place"),
            (no_place, "yesno_place", "place"),
        ):
            if pool:
                thing = pool[(d.day * 3) % len(pool)]
                truth = thing in (grasped if slot == "object" else visited)
                self.add("yesno", key, Expect(yes=truth), day=self.day(d), **{slot: self.said(thing)})
        lo, hi = whole
        follow = any(lo <= e.t < hi for e in t.events if e.event == "Robot.task = following")
        battery = any(lo <= e.t < hi for e in t.events if e.event == "Robot.battery = low")
        self.add("yesno", "yesno_follow", Expect(yes=follow), day=self.day(d))
        self.add("yesno", "yesno_battery", Expect(yes=battery), day=self.day(d))
        for key, h0, h1 in (("yesno_evening", 18, 24), ("yesno_morning", 0, 12)):
            busy = bool(t.in_window(t.window(d, h0, h1)))
            self.add("yesno", key, Expect(yes=busy), **self._date_slots(d))
        verb = self._next("yesno_verb", ["stir", "pour", "open", "wipe"])
        self.add(
            "yesno", "yesno_action", Expect(yes=bool(t.actions(whole, verb))), day=self.day(d), verb=verb
        )

    def _periods(self) -> None:
        t = self.truth
        periods = self.periods()
        for p in periods:
            lo, hi = t.window(p.day, p.h0, p.h1)
            work = t.in_window((lo, hi))
            objects = sorted({s.obj for s in work if s.action == "grasp" and s.outcome == "success"})
            things: tuple[tuple[str, ...], ...] = ()
            if len(objects) <= 2:
                things = tuple(self.variants(o) for o in objects)
            if any(lo <= e.t < hi and e.event == "Robot.task = following" for e in t.events):
                things += (("follow", "following"),)
            expect = Expect(things=things, max_chars=1500, day_names=self.day_names(p.day))
            self.add("describe", "describe_period", expect, period=p.phrase)
            if self._straddles(lo, hi):
                continue
            self.add("count", "count_tasks_period", Expect(number=t.tasks((lo, hi))), period=p.phrase)
            self.add("first", "first_period", Expect(things=(self.things(work[0]),)), period=p.phrase)
            self.add("last", "last_period", Expect(things=(self.things(work[-1]),)), period=p.phrase)
            if len(work) > 1:
                span = work[-1].t_stop - work[0].t_start
                self.add("duration", "duration_period", Expect(duration_s=span), period=p.phrase)
        for k, entry in enumerate(self.doc["narrate"]):
            p = periods[(k * 5) % len(periods)]
            self.add_text("narrate", entry["text"], Expect(levels=dict(entry["levels"])), period=p.phrase)

    def _objects(self) -> None:
        t = self.truth
        handled = sorted({s.obj for s in t.steps if s.action == "grasp"})
        week = t.grasps((0.0, self.at))
        for k, obj in enumerate(handled):
            seen = t.where_now(obj, self.at)
            if seen is not None and seen.facility:
                expect = Expect(things=(self.variants(seen.facility),))
                self.add("where_object", "where_object_now", expect, object=self.said(obj))
            put = [s for s in t.steps if s.action == "put-down" and s.obj == obj and s.t_stop <= self.at]
            if put and k % 2 == 0:
                expect = Expect(things=(self.variants(put[-1].place),))
                self.add("where_object", "where_object_put", expect, object=self.said(obj))
            if k % 3 == 1:
                self.add("count", "count_object_week", Expect(number=week[obj]), object=self.said(obj))

    def _week(self) -> None:
        t = self.truth
        everything = (0.0, self.at)
        n = len(self.days)
        for _ in range(3):
            expect = Expect(
                things=tuple(self.day_names(d) for d in self.days),
                max_chars=1500 * n,
                day_names=self.day_names(self.days[0]),
            )
            self.add("describe", "describe_all", expect)
        for _ in range(2):
            self._rank(None, "rank_object_week", t.grasps(everything))
            self._rank(None, "rank_place_week", t.visits(everything))

    def _cortex(self) -> None:
        """The follow run: how long, why it stopped, why the alarm, why it began; from its causal events."""
        t = self.truth
        by_event = {e.event: e for e in t.events}
        start, stop = by_event.get("Robot.task = following"), by_event.get("Robot.task_abort = following")
        alarm = by_event.get("Robot.task = alarm")
        if start is None or stop is None or alarm is None:
            return
        for text in self.doc["phrasings"]["duration_follow"]:
            self.add_text("duration", text, Expect(duration_s=stop.t - start.t))
        for key, event in (("why_follow", stop), ("why_alarm", alarm), ("why_started_following", start)):
            expect = Expect(things=tuple(cause_words(c) for c in event.causes))
            for text in self.doc["phrasings"][key]:
                self.add_text("why", text, expect)


def cause_words(cause: str) -> tuple[str, ...]:
    """Words any correct explanation of a causal event's cause must use (one of them)."""
    person = re.fullmatch(r"Person_detected\((\w+)\)", cause)
    if person:
        return (person.group(1),)
    m = re.fullmatch(r"(\w+)\.(\w+) = (\w+)", cause)
    if m is None:
        return tuple(w.lower() for w in re.findall(r"[A-Za-z]+", cause))
    owner, attr, value = m.groups()
    if owner == "Speech":  # a spoken command: "you told me to follow"
        return ("command", "commanded", "told", "asked", "said")
    if attr == "task_abort":  # the aborted task itself
        return (value, value.removesuffix("ing"))
    return (attr, value) if value not in ("low", "true", "false") else (attr,)


def build_blind(truth: Truth, at: float, kitchens: Sequence[str]) -> list[Question]:
    return BlindSet(truth, at, kitchens).build()
