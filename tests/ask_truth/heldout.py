"""The held-out question set: ``heldout.toml``'s phrasings filled from the same facts as the tuned set.

The phrasings were written without seeing the parser or the tuned set's wording, so this set
measures how the parser generalises. Truth comes from :class:`~.truth.Truth` alone, graded by
:func:`.questions.grade`, exactly as for the tuned set.
"""

from __future__ import annotations

import math
import re
import tomllib
from collections import Counter
from collections.abc import Sequence
from datetime import date, datetime
from pathlib import Path

from .questions import Expect, Question
from .truth import Step, Truth, name_variants

_HERE = Path(__file__).resolve().parent
_GERUND = {"wipe": "wiping", "pour": "pouring", "stir": "stirring"}
_NOUNS = ("mug", "cup", "bowl", "table", "setting", "board", "washer", "cereal", "cloth", "pot")


def _ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def clock(t: datetime, style: int) -> str:
    """A clock time as people write or say it; quarter hours in words when they fall on one."""
    h, m = t.hour, t.minute
    h12 = h % 12 or 12
    ampm = "am" if h < 12 else "pm"
    part = "in the morning" if h < 12 else ("in the afternoon" if h < 18 else "in the evening")
    if m in (15, 30, 45):
        words = {15: f"quarter past {h12}", 30: f"half past {h12}", 45: f"quarter to {(h + 1) % 12 or 12}"}
        return f"{words[m]} {part}"
    return [
        f"{h12}:{m:02d}{ampm}",
        f"{h:02d}:{m:02d}",
        f"{h12}.{m:02d} {ampm}",
        f"{h12}:{m:02d} {part}",
        f"{h12}:{m:02d} {ampm.upper()}",
    ][style % 5]


class HeldOutSet:
    """Fills ``heldout.toml`` from the truth."""

    def __init__(self, truth: Truth, at: float, kitchens: Sequence[str]) -> None:
        self.truth = truth
        self.at = at
        self.doc = tomllib.loads((_HERE / "heldout.toml").read_text())
        self.names = name_variants(kitchens)
        self.days = truth.days()
        self.today = truth.day_of(at)
        self.questions: list[Question] = []
        self._turn: Counter[str] = Counter()

    # -- helpers ----------------------------------------------------------------------------------
    def _next(self, key: str, options: Sequence[str]) -> str:
        k = self._turn[key]
        self._turn[key] += 1
        return str(options[k % len(options)])

    def variants(self, thing: str) -> tuple[str, ...]:
        base = {thing, re.sub(r"(\d+)$", r" \1", thing)}
        for noun in _NOUNS:
            if thing.endswith(noun) and thing != noun:
                base.add(thing[: -len(noun)] + " " + noun)
        return tuple(sorted(base | set(self.names.get(thing, ()))))

    def said(self, thing: str) -> str:
        """A spoken name of ``thing`` (one with a space when there is one)."""
        options = [v for v in self.variants(thing) if " " in v] or [thing]
        return self._next("said:" + thing, options)

    def day(self, d: date) -> str:
        styles = self.doc["days"]["styles"]
        relative = self.doc["days"]["relative"].get(str((self.today - d).days), [])
        typo = self.doc["days"].get("typos", {}).get(d.strftime("%A"))
        for _ in range(len(styles)):
            style = self._next("day", styles)
            if style == "{relative}":
                if relative:
                    return self._next(f"rel:{d}", relative)
                continue
            if "{typo}" in style and not typo:
                continue
            return style.format(
                typo=typo,
                weekday=d.strftime("%A"),
                wd3=d.strftime("%a"),
                month=d.strftime("%B"),
                mon=d.strftime("%b"),
                dom=d.day,
                ord=_ordinal(d.day),
                iso=d.isoformat(),
            )
        return f"on {d.strftime('%A')}"

    def add(self, kind: str, key: str, expect: Expect, **slots: str) -> None:
        text = self._next(key, self.doc["phrasings"][key])
        self.add_text(kind, text, expect, **slots)

    def add_text(self, kind: str, text: str, expect: Expect, **slots: str) -> None:
        if "day" in slots:
            slots["day_cap"] = slots["day"][0].upper() + slots["day"][1:]
            slots["day_bare"] = slots["day"].removeprefix("on ").removeprefix("at ")
        filled = text.format(**slots)
        self.questions.append(Question(kind, filled[0].upper() + filled[1:], self.at, expect))

    def step_things(self, step: Step) -> tuple[tuple[str, ...], ...]:
        return (self.variants(step.obj or step.place),)

    def day_names(self, d: date) -> tuple[str, ...]:
        return (
            d.strftime("%A").lower(),
            d.isoformat(),
            f"{d.strftime('%B').lower()} {d.day}",
            f"{d.day} {d.strftime('%B').lower()}",
        )

    def event(self, s: Step) -> str:
        obj, place = (self.said(s.obj) if s.obj else ""), self.said(s.place)
        if s.action == "grasp" and s.outcome != "success":
            return self._next("ev:miss", [f"missed the {obj}", f"failed to pick up the {obj}"])
        if s.action == "grasp":
            return self._next("ev:grasp", [f"grabbed the {obj}", f"took the {obj}"])
        if s.action == "put-down":
            return f"set the {obj} down on the {place}"
        if s.action == "pour":
            return f"poured the {obj} into the {self.said(s.fields['target'])}"
        if s.action == "wipe":
            return f"wiped down the {place} with the {obj}"
        return f"stirred the {self.said(s.fields['target'])} with the {obj}"

    # -- the set ----------------------------------------------------------------------------------
    def build(self) -> list[Question]:
        t = self.truth
        for d in self.days:
            whole = t.window(d)
            work = t.in_window(whole)
            for _ in range(2):
                expect = Expect(max_chars=1500, day_names=self.day_names(d))
                self.add("describe", "describe", expect, day=self.day(d))
            for _ in range(2):
                self.add("count", "count_tasks", Expect(number=t.tasks(whole)), day=self.day(d))
                self.add(
                    "count", "count_grasps", Expect(number=sum(t.grasps(whole).values())), day=self.day(d)
                )
            visits = t.visits(whole)
            # Two places per day, not the alphabetically first ones the tuned set asks about.
            for place, n in sorted(visits.items(), key=lambda kv: (-kv[1], kv[0]))[1:3]:
                self.add("count", "count_visits", Expect(number=n), day=self.day(d), place=self.said(place))
            opened = sorted({s.place for s in t.actions(whole, "open")})
            if opened:
                place = opened[-1]
                n_open = sum(1 for s in t.actions(whole, "open") if s.place == place)
                self.add(
                    "count", "count_open", Expect(number=n_open), day=self.day(d), place=self.said(place)
                )
            self._rank(d, "rank_object", t.grasps(whole))
            self._rank(d, "rank_place", visits)
            span = work[-1].t_stop - work[0].t_start
            self.add("duration", "duration_work", Expect(duration_s=span), day=self.day(d))
            for action in ("pour", "stir", "wipe"):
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
                    break
            self.add("first", "first", Expect(things=self.step_things(work[0])), day=self.day(d))
            self.add("last", "last", Expect(things=self.step_things(work[-1])), day=self.day(d))
            self._times(d)
            self._sequence(d, work)
            self._failures(d)
            self._yesno(d)
        self._parts()
        self._objects()
        self._cortex()
        for k, entry in enumerate(self.doc["narrate"]):
            d = self.days[k % len(self.days)]
            self.add_text("narrate", entry["text"], Expect(levels=dict(entry["levels"])), day=self.day(d))
        return self.questions

    def _rank(self, d: date, key: str, counts: Counter[str]) -> None:
        top = counts.most_common(2)
        if top and (len(top) == 1 or top[0][1] > top[1][1]):
            self.add("rank", key, Expect(things=(self.variants(top[0][0]),)), day=self.day(d))

    def _parts(self) -> None:
        """Counts of tasks in part of a day."""
        t = self.truth
        monday, wednesday = self.days[0], self.days[2]
        parts = [
            ("how many jobs did you do yesterday morning?", wednesday, 0, 12),
            ("monday afternoon, how many tasks were there?", monday, 12, 18),
            ("how many tasks have you done this morning", self.today, 0, 12),
            ("before midday on the 3rd, how many tasks did you do?", monday, 0, 12),
        ]
        for text, d, h0, h1 in parts:
            self.add_text("count", text, Expect(number=t.tasks(t.window(d, h0, h1))))

    def _times(self, d: date) -> None:
        """At-time and where-were-you questions at minutes that fall well inside a step."""
        t = self.truth
        lo, hi = t.window(d)
        candidates: list[tuple[float, Step]] = []
        for s in t.in_window((lo, hi), work=False):
            if s.action == "move":
                continue
            first = float(math.ceil((s.t_start + 1.5) / 60) * 60)
            mark = first
            while mark <= s.t_stop - 1.5:
                candidates.append((mark, s))
                mark += 60

        # At-time questions about actions, where-were-you ones about any step; quarter hours first.
        def spread(pool: list[tuple[float, Step]], n: int) -> list[tuple[float, Step]]:
            quarter = [c for c in pool if datetime.fromtimestamp(c[0], t.zone).minute % 15 == 0]
            rest = [c for c in pool if c not in quarter]
            return (quarter[:1] + rest[:: max(1, len(rest) // n)])[:n]

        actions = spread([c for c in candidates if c[1].action != "wait"], 2)
        used = {mark for mark, _ in actions}
        wheres = spread([c for c in candidates if c[0] not in used], 2)
        for mark, s in actions:
            phrase = clock(datetime.fromtimestamp(mark, t.zone), self._turn["clock"])
            self._turn["clock"] += 1
            self.add("at_time", "at_time", Expect(things=self.step_things(s)), day=self.day(d), time=phrase)
        for mark, s in wheres:
            place = s.place if s.action != "wait" else self._last_arrival(s)
            if not place:
                continue
            phrase = clock(datetime.fromtimestamp(mark, t.zone), self._turn["clock"])
            self._turn["clock"] += 1
            expect = Expect(things=(self.variants(place),))
            self.add("where_robot", "where_robot", expect, day=self.day(d), time=phrase)
        for s in t.in_window((lo, hi)):
            if s.action == "open":
                nxt = t.neighbour(s, 1)
                if nxt is not None and nxt.obj:
                    local = datetime.fromtimestamp(s.t_start + 1.0, t.zone)
                    self.add(
                        "why",
                        "why_open",
                        Expect(things=(self.variants(nxt.obj),)),
                        day=self.day(d),
                        place=self.said(s.place),
                        time=clock(local, 1),
                    )
                    break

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

    def _sequence(self, d: date, work: list[Step]) -> None:
        """Before/after questions about actions that happen once that day (a missed grasp included)."""

        def key(s: Step) -> tuple[str, str, str, str]:
            return (s.action, s.obj, s.fields.get("target", ""), s.outcome)

        n = Counter(key(s) for s in work)
        once = [
            s for s in work if s.action in ("grasp", "pour", "wipe", "stir", "put-down") and n[key(s)] == 1
        ]
        asked = Counter[str]()
        for s in reversed(once):
            prev, nxt = self.truth.neighbour(s, -1), self.truth.neighbour(s, 1)
            ask = "before" if asked["before"] <= asked["after"] else "after"
            near = prev if ask == "before" else nxt
            if near is None:  # the day's first or last step: ask the other way
                ask, near = ("after", nxt) if ask == "before" else ("before", prev)
            if near is None:
                continue
            self.add(ask, ask, Expect(things=self.step_things(near)), day=self.day(d), event=self.event(s))
            asked[ask] += 1
            if sum(asked.values()) == 4:
                break

    def _failures(self, d: date) -> None:
        t = self.truth
        fails = t.failures(t.window(d))
        if fails:
            things = tuple(
                ("follow", "following", *self.variants(s.place))
                if s.action == "move"
                else self.step_things(s)[0]
                for s in fails
            )
            self.add("failure", "failures", Expect(things=things), day=self.day(d))
        else:
            # "Any issues?" is as well answered by "Nothing went wrong ..." as by "No, ...".
            said_none = ("nothing went wrong", "nothing failed", "no problems", "no issues", "no failures")
            text = self._next("no_failures", self.doc["phrasings"]["no_failures"])
            first_word_free = text.lower().startswith("any ")
            expect = Expect(things=(said_none,)) if first_word_free else Expect(yes=False)
            self.add_text("failure", text, expect, day=self.day(d))
            self.add_text("failure", "did everything go ok {day}?", Expect(yes=True), day=self.day(d))
        missed = [s for s in fails if s.action == "grasp"]
        for s in missed:
            self.add(
                "why",
                "why_failure",
                Expect(things=(("empty", "nothing", "missed", "miss"),)),
                day=self.day(d),
                object=self.said(s.obj),
            )
        self.add("yesno", "yesno_grasp_failed", Expect(yes=bool(missed)), day=self.day(d))

    def _yesno(self, d: date) -> None:
        t = self.truth
        whole = t.window(d)
        grasped, visited = t.grasps(whole), t.visits(whole)
        everything = sorted({s.obj for s in t.steps if s.action == "grasp"})
        places = sorted({s.fields["to"] for s in t.steps if s.action == "move"})
        obj = everything[(d.day * 7 + 3) % len(everything)]
        place = places[(d.day * 5 + 1) % len(places)]
        self.add("yesno", "yesno_object", Expect(yes=obj in grasped), day=self.day(d), object=self.said(obj))
        self.add(
            "yesno", "yesno_place", Expect(yes=place in visited), day=self.day(d), place=self.said(place)
        )

    def _objects(self) -> None:
        t = self.truth
        handled = sorted({s.obj for s in t.steps if s.action == "grasp"})
        week = t.grasps((0.0, self.at))
        for k, obj in enumerate(handled):
            seen = t.where_now(obj, self.at)
            if seen is not None and seen.facility:
                self.add(
                    "where_object",
                    "where_object",
                    Expect(things=(self.variants(seen.facility),)),
                    object=self.said(obj),
                )
            if k % 3 == 0:
                self.add("count", "count_object", Expect(number=week[obj]), object=self.said(obj))

    def _cortex(self) -> None:
        t = self.truth
        start = t.event_times("Robot.task = following")
        stop = t.event_times("Robot.task_abort = following")
        if not (start and stop):
            return
        for text in self.doc["phrasings"]["duration_follow"]:
            self.add_text("duration", text, Expect(duration_s=stop[0] - start[0]))
        for text in self.doc["phrasings"]["why_follow"]:
            self.add_text("why", text, Expect(things=(("battery",), ("unsafe", "path"))))
        for text in self.doc["phrasings"]["why_alarm"]:
            self.add_text("why", text, Expect(things=(("follow", "following"),)))
        # At 15:00 on Tuesday the robot was following (its move to the sideboard was then aborted).
        self.add_text(
            "at_time",
            "what happened around 3pm the day before yesterday?",
            Expect(things=(("follow", "following", *self.variants("sideboard")),)),
        )
        self.add_text(
            "yesno",
            "Did you give up on anything on tuesday?",
            Expect(yes=True, things=(("follow", "following"),)),
        )


def build_heldout(truth: Truth, at: float, kitchens: Sequence[str]) -> list[Question]:
    return HeldOutSet(truth, at, kitchens).build()
