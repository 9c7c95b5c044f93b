"""The fresh question set: ``fresh.toml``'s phrasings filled from :class:`~.truth.Truth`'s facts.

A fourth set, written after the blind one had been used to tune the parser: its wording was written
apart from the parser and from the tuned, held-out and blind sets' wording, and is never changed
after seeing the parser's answers. It reuses the blind set's machinery (:class:`~.blind.BlindSet`:
which facts are asked and how each is graded, the same strict :class:`~.questions.Expect` choices)
with its own phrasings, day, part-of-day and name typos, and adds questions over the whole memory
(tasks, missed grasps and visits in total) and the clock times the follow run began and was aborted.
"""

from __future__ import annotations

import tomllib
from collections import Counter
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path

from .blind import BlindSet, _seconds_of_day
from .questions import Expect, Question
from .truth import Truth, name_variants

_HERE = Path(__file__).resolve().parent


class FreshSet(BlindSet):
    """Fills ``fresh.toml`` from the truth."""

    def __init__(self, truth: Truth, at: float, kitchens: Sequence[str]) -> None:
        # BlindSet's state, with fresh.toml's phrasings (blind.toml is not read).
        self.truth = truth
        self.at = at
        self.doc = tomllib.loads((_HERE / "fresh.toml").read_text())
        self.names = name_variants(kitchens)
        self.days = truth.days()
        self.today = truth.day_of(at)
        self.questions: list[Question] = []
        self._turn: Counter[str] = Counter()
        self.following: list[tuple[float, float]] = []
        tasks = [e for e in truth.events if e.event.startswith("Robot.task")]
        for e, nxt in zip(tasks, tasks[1:], strict=False):
            if e.event == "Robot.task = following":
                self.following.append((e.t, nxt.t))

    def build(self) -> list[Question]:
        super().build()
        self._totals()
        self._follow_times()
        return self.questions

    def _totals(self) -> None:
        """Counts over the whole memory: tasks, missed grasps, arrivals at the most and least visited place."""
        t = self.truth
        everything = (0.0, self.at)
        for text in self.doc["phrasings"]["count_tasks_all"]:
            self.add_text("count", text, Expect(number=t.tasks(everything)))
        missed = sum(t.grasps(everything, outcome="failure").values())
        for text in self.doc["phrasings"]["count_missed_all"]:
            self.add_text("count", text, Expect(number=missed))
        visits = sorted(t.visits(everything).items(), key=lambda kv: (-kv[1], kv[0]))
        for place, n in {visits[0], visits[-1]}:
            self.add("count", "count_visits_all", Expect(number=n), place=self.said(place))

    def _follow_times(self) -> None:
        """When the follow run began and was aborted: the answer's clock time at the causal event."""
        t = self.truth
        by_event = {e.event: e for e in t.events}
        for key, event in (
            ("when_follow_start", "Robot.task = following"),
            ("when_follow_stop", "Robot.task_abort = following"),
        ):
            if event not in by_event:
                continue
            at = _seconds_of_day(datetime.fromtimestamp(by_event[event].t, t.zone))
            for text in self.doc["phrasings"][key]:
                self.add_text("when", text, Expect(clock_s=(at, at)))


def build_fresh(truth: Truth, at: float, kitchens: Sequence[str]) -> list[Question]:
    return FreshSet(truth, at, kitchens).build()
