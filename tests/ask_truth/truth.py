"""Facts about the memory computed from the episode files alone.

Reads each MCAP with the episode reader and works on its plan steps, object
states and causal events directly: no parser, no memory, no segmenter. A
*task* is the plan's grouping: in a generated day the steps of one task follow
each other without a pause and the robot idles (no plan step, at least 5 s)
between tasks; a scenario episode is one task. Idle pauses become ``wait`` steps here. A *visit* is an arrival
(a ``move`` that succeeded, counted at its destination).
"""

from __future__ import annotations

import tomllib
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import date, datetime
from pathlib import Path
from zoneinfo import ZoneInfo

from review_app.episode import read_episode
from review_app.paths import data_dir

#: Which parameter of each action is its object and its place (plan order of data/domain.toml).
_ROLES = {
    "move": ("agent", "from", "to"),
    "grasp": ("agent", "hand", "location", "object"),
    "put-down": ("agent", "hand", "location", "object"),
    "open": ("agent", "hand", "location"),
    "close": ("agent", "hand", "location"),
    "pour": ("agent", "hand", "location", "object", "target"),
    "wipe": ("agent", "hand", "location", "object"),
    "stir": ("agent", "hand", "location", "object", "target"),
    "shift-left": ("agent", "hand", "location", "object"),
    "shift-right": ("agent", "hand", "location", "object"),
    "wait": ("agent",),
}


#: A pause between two plan steps longer than this is idling (the day generator idles 5 s or more).
_IDLE_S = 1.0


@dataclass(frozen=True)
class Step:
    """One plan step with its episode's context."""

    action: str
    fields: dict[str, str]
    t_start: float
    t_stop: float
    outcome: str
    episode: str
    kitchen: str
    scene: str
    task: int  # global task index

    @property
    def obj(self) -> str:
        return self.fields.get("object", "")

    @property
    def place(self) -> str:
        """Where the step happens: a move's destination, else its location."""
        return self.fields.get("to") or self.fields.get("location", "")


@dataclass(frozen=True)
class Sighting:
    t: float
    name: str
    facility: str
    held_by: str
    kitchen: str


@dataclass(frozen=True)
class Event:
    t: float
    event: str
    causes: tuple[str, ...]
    episode: str


class Truth:
    """Everything the episode files say, in the memory's zone."""

    def __init__(self, files: Iterable[Path], *, zone: str) -> None:
        self.zone = ZoneInfo(zone)
        self.steps: list[Step] = []
        self.sightings: list[Sighting] = []
        self.events: list[Event] = []
        self.episodes: list[tuple[str, str, str, float, float]] = []  # id, kitchen, scene, t0, t1
        task = 0
        for path in sorted(files):
            ep = read_episode(path)
            meta = ep.meta
            self.episodes.append((meta.episode_id, meta.map, meta.scene, float(ep.t[0]), float(ep.t[-1])))
            task += 1
            previous = None
            for s in ep.plan:
                roles = _ROLES[s.name]
                fields = dict(zip(roles, s.parameters, strict=False))
                if previous is not None and s.t_start - previous.t_stop > _IDLE_S:
                    # An idle pause between two steps: in a generated day, the end of a task.
                    self.steps.append(
                        Step(
                            "wait",
                            {},
                            previous.t_stop,
                            s.t_start,
                            "success",
                            meta.episode_id,
                            meta.map,
                            meta.scene,
                            task,
                        )
                    )
                    if meta.scene == "day":
                        task += 1
                self.steps.append(
                    Step(
                        s.name,
                        fields,
                        s.t_start,
                        s.t_stop,
                        s.outcome,
                        meta.episode_id,
                        meta.map,
                        meta.scene,
                        task,
                    )
                )
                previous = s
            self.sightings += [Sighting(o.t, o.name, o.facility, o.held_by, meta.map) for o in ep.objects]
            self.events += [Event(c.t, c.event, tuple(c.causes), meta.episode_id) for c in ep.causal]
        self.steps.sort(key=lambda s: s.t_start)
        self.sightings.sort(key=lambda s: s.t)

    # -- time -----------------------------------------------------------------------------------
    def day_of(self, t: float) -> date:
        return datetime.fromtimestamp(t, self.zone).date()

    def days(self) -> list[date]:
        return sorted({self.day_of(s.t_start) for s in self.steps})

    def local(self, d: date, hour: int, minute: int = 0) -> float:
        return datetime(d.year, d.month, d.day, hour, minute, tzinfo=self.zone).timestamp()

    def window(self, d: date, h0: int = 0, h1: int = 24) -> tuple[float, float]:
        return self.local(d, h0), self.local(d, 0) + h1 * 3600.0

    def in_window(self, window: tuple[float, float], *, work: bool = True) -> list[Step]:
        """Steps that start in ``window``; ``work`` leaves out the idle waits."""
        lo, hi = window
        return [s for s in self.steps if lo <= s.t_start < hi and not (work and s.action == "wait")]

    # -- facts --------------------------------------------------------------------------------
    def tasks(self, window: tuple[float, float]) -> int:
        return len({s.task for s in self.in_window(window)})

    def visits(self, window: tuple[float, float], place: str | None = None) -> Counter[str]:
        return Counter(
            s.fields["to"]
            for s in self.in_window(window)
            if s.action == "move" and s.outcome == "success" and (place is None or s.fields["to"] == place)
        )

    def grasps(self, window: tuple[float, float], *, outcome: str = "success") -> Counter[str]:
        return Counter(s.obj for s in self.in_window(window) if s.action == "grasp" and s.outcome == outcome)

    def actions(self, window: tuple[float, float], action: str) -> list[Step]:
        return [s for s in self.in_window(window) if s.action == action]

    def step_at(self, t: float) -> Step | None:
        for s in self.steps:
            if s.t_start <= t < s.t_stop:
                return s
        return None

    def where_now(self, name: str, at: float) -> Sighting | None:
        seen = [s for s in self.sightings if s.name == name and s.t <= at]
        return seen[-1] if seen else None

    def failures(self, window: tuple[float, float]) -> list[Step]:
        return [s for s in self.in_window(window) if s.outcome != "success"]

    def neighbour(self, step: Step, offset: int) -> Step | None:
        """The work step ``offset`` places before (<0) or after (>0) ``step`` in the same episode."""
        same = [s for s in self.steps if s.episode == step.episode and s.action != "wait"]
        k = same.index(step) + offset
        return same[k] if 0 <= k < len(same) else None

    def event_times(self, event: str) -> list[float]:
        return [e.t for e in self.events if e.event == event]


# -- names: what a correct answer may call a thing ---------------------------------------------
def name_variants(kitchens: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """Lower-case words an answer may use for each thing: id, display name, spoken phrases."""
    lang = tomllib.loads((data_dir("templates") / "en" / "lang.toml").read_text())
    display = {k: str(v).lower().removeprefix("the ") for k, v in lang.get("names", {}).items()}
    out: dict[str, set[str]] = {}
    for kitchen in kitchens:
        names_path = data_dir("maps") / kitchen / "names.toml"
        doc = tomllib.loads(names_path.read_text()) if names_path.is_file() else {}
        for thing, entry in doc.get("en", {}).items():
            spoken = entry.get("spoken", [])
            out.setdefault(thing, set()).update(str(p).lower() for p in spoken)
            if "name" in entry:
                out[thing].add(str(entry["name"]).lower().removeprefix("the "))
    for thing, shown in display.items():
        out.setdefault(thing, set()).add(shown)
    return {thing: tuple(sorted(v)) for thing, v in out.items()}
