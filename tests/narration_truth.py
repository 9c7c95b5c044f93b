"""The truth checker: every number, direction, turn sense, count and landmark of an English
narration, recomputed from the episode file alone.

Nothing here calls the narrator or the segmenter. The episode is read with the episode
reader; base poses come straight from its samples, TCP positions from the robot's forward
kinematics (Pinocchio on the logged joints), landmarks from the kitchen's map files
(nearest facility point, nearest mark, 3 x 3 floor grid), display names from the data files
(``templates/en/lang.toml`` and the map's ``names.toml``). A sentence claims what happened in
its segment's time span ``[t_start, t_stop]``; each value is checked against the truth within
the rounding the sentence shows (about three significant digits: 0.005 below 10, 0.05 below
100, 0.5 above).
"""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from review_app.episode import Episode
from review_app.robot import Robot
from review_app.world import Kitchen

REPO = Path(__file__).resolve().parent.parent
_NUM = r"(-?[\d,]+(?:\.\d+)?)"
_COUNT_WORDS = {
    f"{w} times": k
    for k, w in enumerate("zero one two three four five six seven eight nine ten eleven twelve".split())
}
_COUNT_WORDS["twice"] = 2
_COMPASS = ("east", "north-east", "north", "north-west", "west", "south-west", "south", "south-east")
_REGIONS = (
    ("south-west", "south", "south-east"),
    ("west", "centre", "east"),
    ("north-west", "north", "north-east"),
)
#: The base counts as translating above this speed, as turning above this rate (truth, not a segmenter knob).
MOVING_M_S = 0.01
TURNING_RAD_S = math.radians(2.0)


def _tol(text: str) -> float:
    """Half a unit of the last digit the printed number ``text`` can show at its magnitude."""
    a = abs(float(text.replace(",", "")))
    unit = 1.0 if a >= 99.5 else 0.1 if a >= 9.95 else 0.01
    return unit / 2 + 1e-9


def _count(text: str | None) -> int:
    if not text:
        return 1
    text = text.strip(" ,")
    if text in _COUNT_WORDS:
        return _COUNT_WORDS[text]
    m = re.fullmatch(r"(\d+) times", text)
    if not m:
        raise AssertionError(f"count {text!r} is not a count")
    return int(m.group(1))


@dataclass
class Report:
    """What was checked and what disagreed."""

    sentences: int = 0
    values: int = 0
    unparsed: list[str] = field(default_factory=list)
    disagreements: list[str] = field(default_factory=list)

    def add(self, other: Report) -> None:
        self.sentences += other.sentences
        self.values += other.values
        self.unparsed += other.unparsed
        self.disagreements += other.disagreements


class Truth:
    """What really happened in one episode, computed from its samples."""

    def __init__(self, episode: Episode, robot: Robot, kitchen: Kitchen) -> None:
        self.ep = episode
        self.t = np.asarray(episode.t, dtype=float)
        self.base = np.asarray(episode.base_poses, dtype=float)
        self.robot = robot
        self.kitchen = kitchen
        self._tcp: dict[str, np.ndarray] = {}
        self._names = self._display_names()

    # ------------------------------------------------------------------ names
    def _display_names(self) -> dict[str, set[str]]:
        lang = tomllib.loads((REPO / "templates" / "en" / "lang.toml").read_text())
        shown = lang.get("names", {})
        own_path = self.kitchen.map_dir / "names.toml"
        own = tomllib.loads(own_path.read_text()).get("en", {}) if own_path.is_file() else {}
        ids = list(self.kitchen.facilities) + list(self.kitchen.marks) + list(self.kitchen.objects)
        ids += [o.name for o in self.ep.objects]
        out: dict[str, set[str]] = {}
        for i in ids:
            words = re.sub(r"(?<=[a-z])(?=[A-Z0-9])", " ", i).lower()
            phrases = {i, f"the {i}", words, f"the {words}"}
            if isinstance(shown.get(i), str):
                phrases.add(shown[i])
            entry = own.get(i)
            if isinstance(entry, dict) and isinstance(entry.get("name"), str):
                phrases.add(entry["name"])
            out[i] = phrases
        return out

    def is_named(self, phrase: str, thing: str) -> bool:
        return phrase in self._names.get(thing, {thing, f"the {thing}"})

    # ------------------------------------------------------------------ samples
    def idx(self, t: float) -> int:
        k = int(np.searchsorted(self.t, t))
        if k >= len(self.t):
            return len(self.t) - 1
        if k > 0 and abs(self.t[k - 1] - t) <= abs(self.t[k] - t):
            return k - 1
        return k

    def pose(self, t: float) -> np.ndarray:
        return self.base[self.idx(t)]

    def base_path_m(self, t0: float, t1: float) -> float:
        a, b = self.idx(t0), self.idx(t1)
        xy = self.base[a : b + 1, :2]
        return float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if b > a else 0.0

    def base_moving_s(self, t0: float, t1: float) -> float:
        a, b = self.idx(t0), self.idx(t1)
        if b <= a:
            return 0.0
        dt = np.diff(self.t[a : b + 1])
        step = np.hypot(*np.diff(self.base[a : b + 1, :2], axis=0).T)
        speed = step / np.where(dt > 0, dt, np.inf)
        return float(np.sum(dt[speed > MOVING_M_S]))

    def net_turn_rad(self, t0: float, t1: float) -> float:
        a, b = self.idx(t0), self.idx(t1)
        theta = np.unwrap(self.base[a : b + 1, 2])
        return float(theta[-1] - theta[0]) if b > a else 0.0

    def drive_heading(self, t0: float, t1: float) -> float | None:
        """Heading of the base while it translated (the pose's theta at mid-drive), None if it did not."""
        a, b = self.idx(t0), self.idx(t1)
        if b <= a:
            return None
        dt = np.diff(self.t[a : b + 1])
        step = np.hypot(*np.diff(self.base[a : b + 1, :2], axis=0).T)
        moving = np.flatnonzero(step / np.where(dt > 0, dt, np.inf) > MOVING_M_S)
        if moving.size == 0:
            return None
        d = self.base[a + moving[-1] + 1, :2] - self.base[a + moving[0], :2]
        return float(math.atan2(d[1], d[0]))

    def base_runs(self, t0: float, t1: float) -> int:
        """How many separate times the base moved (translating or turning) in the span."""
        a, b = self.idx(t0), self.idx(t1)
        if b <= a:
            return 0
        dt = np.diff(self.t[a : b + 1])
        safe = np.where(dt > 0, dt, np.inf)
        step = np.hypot(*np.diff(self.base[a : b + 1, :2], axis=0).T) / safe
        turn = np.abs(np.diff(np.unwrap(self.base[a : b + 1, 2]))) / safe
        return _runs(self.t[a : b + 1], (step > MOVING_M_S) | (turn > TURNING_RAD_S))

    def tcp(self, hand: str) -> np.ndarray:
        """(n, 3) TCP positions in the world at every sample, by forward kinematics."""
        if hand not in self._tcp:
            model = self.robot.model
            data = model.createData()
            spec = self.robot.hand(hand)
            fid = model.getFrameId(spec.tcp_frame)
            known = set(self.robot.joint_names)
            cols = [k for k, n in enumerate(self.ep.joint_names) if n in known]
            names = tuple(self.ep.joint_names[k] for k in cols)
            qs = self.robot.configurations(names, self.ep.joint_positions[:, cols], self.base)
            out = np.empty((len(qs), 3))
            for k, q in enumerate(qs):
                pin.forwardKinematics(model, data, q)
                out[k] = pin.updateFramePlacement(model, data, fid).translation
            self._tcp[hand] = out
        return self._tcp[hand]

    def tcp_path_m(self, hand: str, t0: float, t1: float) -> float:
        a, b = self.idx(t0), self.idx(t1)
        p = self.tcp(hand)[a : b + 1]
        return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))) if b > a else 0.0

    def tcp_runs(self, hand: str, t0: float, t1: float) -> int:
        a, b = self.idx(t0), self.idx(t1)
        if b <= a:
            return 0
        dt = np.diff(self.t[a : b + 1])
        v = np.linalg.norm(np.diff(self.tcp(hand)[a : b + 1], axis=0), axis=1) / np.where(dt > 0, dt, np.inf)
        return _runs(self.t[a : b + 1], v > 0.005)

    # ------------------------------------------------------------------ map
    def nearest_facility(self, xy: Sequence[float]) -> tuple[str, float]:
        dists = [(math.dist(xy, f.position[:2]), n) for n, f in self.kitchen.facilities.items()]
        best = min(d for d, _ in dists)
        # equally near (ALFRED's sink and faucet share one point): the first listed, as the map's rule says
        return next(n for d, n in dists if d <= best + 1e-9), best

    def nearest_mark_or_object(self, p: Sequence[float], t: float) -> tuple[str, float]:
        cands = [(math.dist(p, m.position), n) for n, m in self.kitchen.marks.items()]
        for name, (pos, held) in self.objects_at(t).items():
            if not held:
                cands.append((math.dist(p, pos), name))
        best = min(cands)
        return best[1], best[0]

    def objects_at(self, t: float) -> dict[str, tuple[tuple[float, float, float], str]]:
        out = {n: (tuple(o.position), "") for n, o in self.kitchen.objects.items()}
        for s in sorted(self.ep.objects, key=lambda s: s.t):
            if s.t <= t + 1e-9:
                out[s.name] = (tuple(s.position), s.held_by)
        return out  # type: ignore[return-value]

    def object_facility(self, name: str, t: float) -> str:
        """The facility the episode's object states put ``name`` at, at time ``t``."""
        facility = ""
        for s in sorted(self.ep.objects, key=lambda s: s.t):
            if s.name == name and s.t <= t + 1e-6 and s.facility:
                facility = s.facility
        if not facility and name in self.kitchen.objects:
            facility = self.kitchen.objects[name].facility
        return facility

    def region(self, xy: Sequence[float]) -> str:
        x0, y0, x1, y1 = self.kitchen.floor
        col = min(max(int((xy[0] - x0) / max(x1 - x0, 1e-9) * 3), 0), 2)
        row = min(max(int((xy[1] - y0) / max(y1 - y0, 1e-9) * 3), 0), 2)
        return _REGIONS[row][col]


def _runs(t: np.ndarray, moving: np.ndarray, gap_s: float = 0.3) -> int:
    """Separate runs of ``moving`` steps, joining runs less than ``gap_s`` apart."""
    idx = np.flatnonzero(moving)
    if idx.size == 0:
        return 0
    gaps = t[idx[1:]] - t[idx[:-1] + 1]
    return 1 + int(np.sum(gaps > gap_s))


_PLATFORM_A1 = re.compile(
    rf"I moved(?P<count> \w+(?: times)?)? from \({_NUM} m, {_NUM} m\) to \({_NUM} m, {_NUM} m\)\. ?"
)
_PLACE = r"(?:in the vicinity of |around the vicinity of |in open space, nearest to )"
_PLATFORM_A2_AROUND = re.compile(r"I moved around (?P<place>.+?)(?P<count> twice| \w+ times)?\. ?")
_PLATFORM_A2 = re.compile(
    rf"I started (?P<snear>{_PLACE})(?P<start>.+?) and arrived (?P<enear>{_PLACE})(?P<stop>.+?)"
    r"(?:, (?P<count>twice|\w+ times))?\. ?"
)
_PLATFORM_A3 = re.compile(
    r"I moved (?P<dir>forwards|backwards|leftwards|rightwards)(?P<count> twice| \w+ times)?"
    r"(?: within the (?P<r0>[\w-]+) of the kitchen| from the (?P<r1>[\w-]+) to the (?P<r2>[\w-]+) of the kitchen)"
    r"(?:, towards (?P<toward>.+?))?\. ?"
)
_PLATFORM_A3_SPOT = re.compile(
    r"I turned on the spot(?P<count> twice| \w+ times)? in the (?P<r0>[\w-]+) of the kitchen\. ?"
)
_TOOK = re.compile(rf"It took {_NUM} seconds?\.")
_BASE_TURN = re.compile(
    rf"I turned (?:{_NUM} degrees? to the (?P<sense>left|right) on the spot with a speed of {_NUM} degrees?/s"
    rf"|on the spot by less than a degree), which took {_NUM} seconds?\."
)
_BASE_MOVE = re.compile(
    rf"I moved a total of {_NUM} (?:metres?|(?P<mm>mm)) with a speed of {_NUM} (?:m/s|(?P<mm_s>mm/s))"
    rf"(?: and rotated {_NUM} degrees? to the (?P<sense>left|right) with a speed of {_NUM} degrees?/s| without turning)"
    rf", which took {_NUM} seconds?\."
)
_HAND = re.compile(r"I moved my (?:(?P<hand>left|right) )?hand(?P<rest>.*)")
_HAND_A1 = re.compile(
    rf"(?P<count> twice| \w+ times)? from \({_NUM}, {_NUM}, {_NUM}\) mm to \({_NUM}, {_NUM}, {_NUM}\) mm(?P<rest>.*)"
)
_HAND_S1 = re.compile(rf"\. It took {_NUM} seconds?\.(?P<rest>.*)")
_HAND_S2 = re.compile(
    rf"(?: for a total of {_NUM} mm|, {_NUM} mm in all) with a speed of {_NUM} mm/s\.(?P<rest>.*)"
)
_GRASP = re.compile(
    r"I (?P<kind>grasped|released) (?P<object>.+?)(?: \((?P<char>[^)]*)\))?"
    rf"(?: at \({_NUM}, {_NUM}, {_NUM}\) mm| at (?P<place>.+?)| in the (?P<region>[\w-]+) of the kitchen)?"
    r"(?: with my (?P<hand>left|right) hand)?\.$"
)


class Checker:
    """Checks English narration segments of one episode against :class:`Truth`."""

    def __init__(self, truth: Truth) -> None:
        self.truth = truth
        self.report = Report()
        self._where = ""

    # ---------------------------------------------------------------- values
    def num(self, what: str, text: str, true: float) -> None:
        self.report.values += 1
        said = float(text.replace(",", ""))
        if not abs(said - true) <= _tol(text):
            self.report.disagreements.append(f"{self._where}: {what} said {text}, true {true:.4g}")

    def same(self, what: str, said: object, true: object) -> None:
        self.report.values += 1
        if said != true:
            self.report.disagreements.append(f"{self._where}: {what} said {said!r}, true {true!r}")

    def name(self, what: str, phrase: str, thing: str) -> None:
        self.report.values += 1
        if not self.truth.is_named(phrase, thing):
            self.report.disagreements.append(f"{self._where}: {what} said {phrase!r}, true {thing!r}")

    # ---------------------------------------------------------------- segments
    def check(self, text: str, t0: float, t1: float) -> None:
        self.report.sentences += 1
        self._where = f"[{t0 - self.truth.t[0]:.2f}-{t1 - self.truth.t[0]:.2f} s] {text!r}"
        try:
            ok = self._check(text, t0, t1)
        except AssertionError as exc:
            self.report.disagreements.append(f"{self._where}: {exc}")
            return
        if not ok:
            self.report.unparsed.append(self._where)

    def _check(self, text: str, t0: float, t1: float) -> bool:
        for regex in (_PLATFORM_A1, _PLATFORM_A2_AROUND, _PLATFORM_A2, _PLATFORM_A3, _PLATFORM_A3_SPOT):
            m = regex.match(text)
            if m and not text.startswith("I moved my"):
                rest = text[m.end() :]
                self._platform_head(regex, m, t0, t1)
                return self._platform_tail(rest, t0, t1)
        m = _HAND.match(text)
        if m:
            return self._hand(m.group("hand") or "", m.group("rest"), t0, t1)
        m = _GRASP.match(text)
        if m:
            return self._grasp(m, t0)
        return self._plan_level(text, t0, t1)

    def _plan_level(self, text: str, t0: float, t1: float) -> bool:
        """E <= 2: a plan step's time and, for a move, where the base started and ended."""
        tr = self.truth
        checked = False
        m = re.match(
            r"I (?:moved|went) from (?P<a>.+?) to (?P<b>.+?)(?: carrying (?P<carried>.+?))?(?P<but>, but [^.]*)?\.",
            text,
        )
        if m:
            self.name("move from (the plan's place)", m.group("a"), tr.nearest_facility(tr.pose(t0)[:2])[0])
            if not m.group("but"):  # a failed or aborted move names where it was going
                self.name("move to (the plan's place)", m.group("b"), tr.nearest_facility(tr.pose(t1)[:2])[0])
            if m.group("carried"):  # each object said carried is in a hand halfway along the move
                held = sorted(n for n, (_, hand) in tr.objects_at((t0 + t1) / 2).items() if hand)
                for phrase in m.group("carried").split(" and "):
                    thing = next((n for n in held if tr.is_named(phrase, n)), ", ".join(held) or "nothing")
                    self.name("move carrying (held on the way)", phrase, thing)
            checked = True
        m = _TOOK.search(text)
        if m:
            self.num("duration", m.group(1), t1 - t0)
            checked = True
        m = re.match(
            r"I (?:brought|fetched) (?P<obj>.+?) from (?P<a>.+?) (?:to|and put it (?:on|in)) (?P<b>.+?)\.",
            text,
        )
        if m:
            thing = next((i for i in tr._names if tr.is_named(m.group("obj"), i)), m.group("obj"))
            self.name("carried from", m.group("a"), tr.object_facility(thing, t0))
            self.name("carried to", m.group("b"), tr.object_facility(thing, t1))
            return True
        if not checked:
            # a plan step told by name: every thing it names is a parameter of a step in its span
            steps = [p for p in tr.ep.plan if p.t_start < t1 + 1e-6 and p.t_stop > t0 - 1e-6]
            params = {v for p in steps for v in p.parameters}
            for thing, phrases in tr._names.items():
                said = [
                    ph for ph in phrases if ph.startswith("the ") and re.search(rf"\b{re.escape(ph)}\b", text)
                ]
                if said:
                    self.same(f"thing named {said[0]!r} is in the plan step", thing in params, True)
                    checked = True
        return checked

    def _platform_head(self, regex: re.Pattern[str], m: re.Match[str], t0: float, t1: float) -> None:
        tr = self.truth
        p0, p1 = tr.pose(t0), tr.pose(t1)
        self.same("how many moves", _count(m.group("count")), max(tr.base_runs(t0, t1), 1))
        if regex is _PLATFORM_A1:
            for k, true in enumerate((p0[0], p0[1], p1[0], p1[1])):
                self.num(("start x", "start y", "stop x", "stop y")[k], m.group(k + 2), true)
        elif regex is _PLATFORM_A2_AROUND:
            self.name("place", m.group("place"), tr.nearest_facility(p0[:2])[0])
            self.name("place at the end", m.group("place"), tr.nearest_facility(p1[:2])[0])
        elif regex is _PLATFORM_A2:
            for key, p, near in (("start", p0, "snear"), ("stop", p1, "enear")):
                thing, d = tr.nearest_facility(p[:2])
                self.name(f"{key} place", m.group(key), thing)
                self.same(f"{key} near", "open space" not in m.group(near), d <= 1.0)
        else:
            if m.group("r0"):
                self.same("region", m.group("r0"), tr.region(p0[:2]))
                self.same("region at the end", m.group("r0"), tr.region(p1[:2]))
            else:
                self.same("start region", m.group("r1"), tr.region(p0[:2]))
                self.same("stop region", m.group("r2"), tr.region(p1[:2]))
            if regex is _PLATFORM_A3:
                heading = tr.drive_heading(t0, t1)
                facing = tr.pose(t0)[2] if heading is None else self._heading_at_drive(t0, t1)
                if heading is not None:
                    rel = math.remainder(heading - facing, 2 * math.pi)
                    true_dir = ("forwards", "leftwards", "backwards", "rightwards")[
                        int(round(rel / (math.pi / 2))) % 4
                    ]
                    self.same("direction", m.group("dir"), true_dir)

    def _heading_at_drive(self, t0: float, t1: float) -> float:
        """The base's own heading while it drove (at the first translating sample)."""
        tr = self.truth
        a, b = tr.idx(t0), tr.idx(t1)
        dt = np.diff(tr.t[a : b + 1])
        step = np.hypot(*np.diff(tr.base[a : b + 1, :2], axis=0).T) / np.where(dt > 0, dt, np.inf)
        moving = np.flatnonzero(step > MOVING_M_S)
        mid = a + int(moving[len(moving) // 2])
        return float(tr.base[mid, 2])

    def _platform_tail(self, rest: str, t0: float, t1: float) -> bool:
        tr = self.truth
        rest = rest.strip()
        m = _TOOK.match(rest)
        if m:
            self.num("duration", m.group(1), t1 - t0)
            return not rest[m.end() :].strip()
        m = _BASE_TURN.match(rest)
        if m:
            turn = tr.net_turn_rad(t0, t1)
            if m.group(1) is not None:
                self.num("turn angle", m.group(1), abs(math.degrees(turn)))
                self.same("turn sense", m.group("sense"), "left" if turn > 0 else "right")
                self.num("turn speed", m.group(3), abs(math.degrees(turn)) / (t1 - t0))
            else:
                self.same("turned less than a degree", abs(math.degrees(turn)) < 0.5, True)
            self.num("duration", m.group(4), t1 - t0)
            return self._facing(rest[m.end() :].strip(), t0, t1)
        m = _BASE_MOVE.match(rest)
        if m:
            path = tr.base_path_m(t0, t1)
            moving = tr.base_moving_s(t0, t1)
            # a distance or speed said in millimetres is checked in millimetres (at the digits it shows)
            to_shown, to_speed = (1000.0 if m.group("mm") else 1.0), (1000.0 if m.group("mm_s") else 1.0)
            speed = path / moving if moving > 0 else 0.0
            self.num("distance travelled", m.group(1), path * to_shown)
            self.num("driving speed", m.group(3), speed * to_speed)
            turn = tr.net_turn_rad(t0, t1)
            if m.group(5) is not None:
                self.num("net turn of a move", m.group(5), abs(math.degrees(turn)))
                self.same("turn sense of a move", m.group("sense"), "left" if turn > 0 else "right")
                self.num("turn speed of a move", m.group(7), abs(math.degrees(turn)) / (t1 - t0))
            else:
                self.num("net turn of a move", "0", abs(math.degrees(turn)))
            self.num("duration", m.group(8), t1 - t0)
            return self._facing(rest[m.end() :].strip(), t0, t1)
        return False

    def _facing(self, rest: str, t0: float, t1: float) -> bool:
        return not rest or rest.startswith(("I was facing", "At the start I was facing"))

    def _hand(self, hand: str, rest: str, t0: float, t1: float) -> bool:
        tr = self.truth
        hands = [hand] if hand else list(tr.robot.hands)
        if not hand:
            # S = 1 does not say which hand: the one that moved
            paths = {h: tr.tcp_path_m(h, t0, t1) for h in hands}
            hand = max(paths, key=lambda h: paths[h])
        tcp = tr.tcp(hand)
        p0, p1 = tcp[tr.idx(t0)], tcp[tr.idx(t1)]
        m = _HAND_A1.match(rest)
        if m:
            count = m.group("count")
            self.same("how many hand moves", _count(count), max(tr.tcp_runs(hand, t0, t1), 1))
            for k, true in enumerate((*p0, *p1)):
                self.num(
                    f"TCP {'start' if k < 3 else 'stop'} {'xyz'[k % 3]} (mm)", m.group(k + 2), true * 1000
                )
            rest = m.group("rest")
        else:
            m = re.match(
                r" (?:around (?P<around>.+?)|from (?P<start>.+?) to (?P<stop>.+?)|(?P<tendency>[a-z, ]+?)"
                r"(?:, towards (?P<toward>.+?),?)?)(?P<count> twice| \w+ times)?(?=\. It took| for a total|, [\d,.]+ mm in all)",
                rest,
            )
            if not m:
                return False
            count = m.group("count")
            self.same("how many hand moves", _count(count), max(tr.tcp_runs(hand, t0, t1), 1))
            for key, p, t in (("start", p0, t0), ("stop", p1, t1)):
                phrase = m.group("around") or m.group(key)
                if phrase is None:
                    continue
                away = phrase.startswith("a point away from ")
                thing, d = tr.nearest_mark_or_object(p, t)
                self.name(f"hand {key} landmark", phrase.removeprefix("a point away from "), thing)
                self.same(f"hand {key} near", not away, d <= 0.5)
            rest = rest[m.end() :]
        m = _HAND_S1.match(rest)
        if m:
            merged = re.search(r" (twice|\w+ times)\. It took", " " + rest) is not None or _count(count) > 1
            self.num("merged hand moves' duration" if merged else "duration", m.group(1), t1 - t0)
            return not m.group("rest").strip()
        m = _HAND_S2.match(rest)
        if m:
            said = m.group(1) or m.group(2)
            path = tr.tcp_path_m(hand, t0, t1) * 1000
            self.num("hand distance travelled (mm)", said, path)
            self.num("hand speed (mm/s)", m.group(3), path / (t1 - t0) if t1 > t0 else 0.0)
            tail = m.group("rest").strip()
            took = _TOOK.search(tail)
            if took:
                self.num("duration", took.group(1), t1 - t0)
            return True
        return False

    def _grasp(self, m: re.Match[str], t: float) -> bool:
        tr = self.truth
        if m.group(4) is not None and m.group("hand"):
            p = tr.tcp(m.group("hand"))[tr.idx(t)]
            for k in range(3):
                self.num(f"{m.group('kind')} position (mm)", m.group(4 + k), p[k] * 1000)
        return True


def check_segments(truth: Truth, segments: Sequence[object]) -> Report:
    """Check every segment (``text``, ``t_start``, ``t_stop``) of an English narration."""
    checker = Checker(truth)
    for s in segments:
        checker.check(s.text, s.t_start, s.t_stop)  # type: ignore[attr-defined]
    return checker.report
