"""The narrator: the verbalization space (E, A, S), content selection, templates, segments.

The narration paper, section IV.B and Algorithm 1. Semantic level E picks what
is told: 1 the task (inferred from the executed actions by the rules in
``data/task_rules.toml``), 2 the executed plan (one sentence per action), 3 the
primitive actions (platform moves, TCP moves, grasps and releases). At E = 3,
abstraction A picks how places are told (1 world coordinates, 2 nearest
landmarks, 3 moving tendency and rough region) and specificity S how much
(1 execution time only; 2 adds distance, speed, hand and the base's turn;
3 adds the base's facing direction at start and stop and object
characteristics). Consecutive similar primitives are aggregated at S <= 2.

Sentences come from Jinja2 templates in ``templates/<lang>/`` (one file per
record type and level), rendered in the shared sandbox of
:mod:`review_app.templating` (``StrictUndefined``, files only from the
language's folder, bounded output, loops and time); a template using a slot
that does not exist, or leaving one unfilled, raises :class:`TemplateError`
naming the template, the slot and the line. Each language has a
``lang.toml`` with its number format, unit plurals, counts, direction words
and display names, so a new language needs no code.

Each :class:`Segment` carries its text, time span, the ids of the records it
came from and what the app highlights.
"""

from __future__ import annotations

import math
import numbers
import re
import time
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import date
from pathlib import Path
from typing import Any

import jinja2
import numpy as np
from jinja2 import nodes as jinja_nodes

from review_app.errors import DataFileError, QueryError, TemplateError, TemplateSandboxError, UnknownNameError
from review_app.memory import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record
from review_app.narrate.fusion import (
    FusionConfig,
    GraspFacts,
    PlatformFacts,
    TcpFacts,
    fuse_grasps,
    fuse_platforms,
    fuse_tcp,
)
from review_app.paths import data_dir
from review_app.templating import TemplateSandbox
from review_app.world import Kitchen, ObjectMap, load_kitchen, nearest_facility

__all__ = [
    "LEVEL_RANGE",
    "PRIMITIVE_TYPES",
    "Highlight",
    "Levels",
    "NarrationQuery",
    "Segment",
    "TaskRule",
    "available_languages",
    "format_number",
    "load_task_rules",
    "narrate_query",
    "narrate_records",
]

LEVEL_RANGE = (1, 3)
PRIMITIVE_TYPES = ("platform", "endEffector", "grasp", "release")
#: Consecutive primitives further apart than this are not aggregated or merged.
MERGE_GAP_S = 2.0


# ---------------------------------------------------------------------------- the contract


@dataclass(frozen=True)
class Levels:
    """A point of the verbalization space: semantic E, abstraction A, specificity S (1..3)."""

    semantic: int
    abstraction: int
    specificity: int

    def __post_init__(self) -> None:
        lo, hi = LEVEL_RANGE
        for name in ("semantic", "abstraction", "specificity"):
            value = getattr(self, name)
            whole = isinstance(value, numbers.Integral) or (isinstance(value, float) and value.is_integer())
            if isinstance(value, bool) or not whole or not lo <= value <= hi:
                raise QueryError(f"{name} level must be an integer from {lo} to {hi}, got {value!r}")
            object.__setattr__(self, name, int(value))  # a slider's 2.0 or a numpy int is 2


@dataclass(frozen=True)
class NarrationQuery:
    """A user query (Algorithm 1): levels, time of interest and objects of interest."""

    levels: Levels
    episode_id: str | None = None
    day: date | None = None
    t_from: float | None = None
    t_to: float | None = None
    objects: tuple[str, ...] = ()


@dataclass(frozen=True)
class Highlight:
    """What the app lights up for a segment (times in the episode clock)."""

    base_span: tuple[float, float] | None
    hand: str | None
    tcp_span: tuple[float, float] | None
    objects: tuple[str, ...]


@dataclass(frozen=True)
class Segment:
    """One narrated sentence (or a few) with its provenance."""

    text: str
    t_start: float
    t_stop: float
    record_ids: tuple[int, ...]
    highlight: Highlight


# ---------------------------------------------------------------------------- language and templates

_COMMON_SLOTS = frozenset({"semantic", "abstraction", "specificity", "count", "duration_s"})
_PLATFORM_SLOTS = _COMMON_SLOTS | {
    "distance_m",
    "speed_m_s",
    "rotation_deg",
    "rotation_speed_deg_s",
    "turn",
    "start_x_m",
    "start_y_m",
    "start_theta_deg",
    "stop_x_m",
    "stop_y_m",
    "stop_theta_deg",
    "start_place",
    "stop_place",
    "start_near",
    "stop_near",
    "start_region",
    "stop_region",
    "tendency",
    "toward",
    "facing_start",
    "facing_stop",
    "facing_start_compass",
    "facing_stop_compass",
}
_TCP_SLOTS = _COMMON_SLOTS | {
    "hand",
    "range",
    "distance_mm",
    "speed_mm_s",
    "start_x_mm",
    "start_y_mm",
    "start_z_mm",
    "stop_x_mm",
    "stop_y_mm",
    "stop_z_mm",
    "start_place",
    "stop_place",
    "start_near",
    "stop_near",
    "tendency",
    "toward",
    "holding",
    "holding_characteristic",
}
_GRASP_SLOTS = _COMMON_SLOTS | {
    "kind",
    "object",
    "hand",
    "characteristic",
    "object_kind",
    "has_position",
    "x_mm",
    "y_mm",
    "z_mm",
    "place",
    "region",
}
_ACTION_SLOTS = _COMMON_SLOTS | {
    "action",
    "location_container",
    "params",
    "agent",
    "hand",
    "object",
    "location",
    "target",
    "from_place",
    "to_place",
    "outcome",
    "characteristic",
}
_TASK_SLOTS = _COMMON_SLOTS | {"task", "outcome", "steps"}

_SLOTS_BY_FOLDER = {
    "platform": _PLATFORM_SLOTS,
    "endEffector": _TCP_SLOTS,
    "grasp": _GRASP_SLOTS,
    "release": _GRASP_SLOTS,
    "action": _ACTION_SLOTS,
}


def available_languages(templates_dir: Path | None = None) -> list[str]:
    """Languages that have a ``lang.toml`` under ``templates_dir``."""
    root = templates_dir or data_dir("templates")
    return sorted(p.name for p in root.iterdir() if (p / "lang.toml").is_file()) if root.is_dir() else []


def format_number(value: float, *, decimal_point: str = ".", thousands_separator: str = ",") -> str:
    """A number as people write it: about three significant digits, no trailing zeros."""
    a = abs(value)
    if a >= 100:
        if a == math.inf or a != a:
            return "?"
        grouped = a >= 1000 and bool(thousands_separator)
        text = format(value, ",.0f" if grouped else ".0f")
    else:
        if a != a:
            return "?"
        grouped = False
        text = format(value, ".1f" if a >= 10 else ".2f").rstrip("0").rstrip(".")
    if text == "-0":
        return "0"
    if decimal_point == "." and (not grouped or thousands_separator == ","):
        return text
    return text.replace(",", "\0").replace(".", decimal_point).replace("\0", thousands_separator)


class _Language:
    """One language's templates and words (``templates/<lang>/``)."""

    def __init__(self, root: Path, lang: str) -> None:
        self.root = root
        self.lang = lang
        self.folder = root / lang
        lang_path = self.folder / "lang.toml"
        if not lang_path.is_file():
            raise UnknownNameError("language", lang, available_languages(root))
        try:
            doc = tomllib.loads(lang_path.read_text(encoding="utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise DataFileError(f"{lang_path}: not valid TOML ({exc})") from None
        self.lang_path = lang_path
        self.decimal_point = str(doc.get("decimal_point", "."))
        self.thousands_separator = str(doc.get("thousands_separator", ","))
        self.and_word = str(doc.get("and", "and"))
        self.units: dict[str, list[str]] = {k: list(v) for k, v in doc.get("units", {}).items()}
        self.times: dict[str, str] = {str(k): str(v) for k, v in doc.get("times", {}).items()}
        self.number_words: dict[str, str] = {str(k): str(v) for k, v in doc.get("number_words", {}).items()}
        self.words: dict[str, str] = {str(k): str(v) for k, v in doc.get("words", {}).items()}
        self.names: dict[str, Any] = dict(doc.get("names", {}))
        self._name_cache: dict[tuple[str, str], str] = {}
        unlisted = doc.get("unlisted_names", {})
        self.unlisted_prefix = str(unlisted.get("prefix", ""))
        try:
            self.unlisted_pattern = re.compile(str(unlisted.get("pattern", "$^")))
        except re.error as exc:
            raise DataFileError(
                f"{lang_path}: [unlisted_names] pattern is not a regular expression ({exc})"
            ) from None
        helpers: dict[str, Callable[..., Any]] = dict(
            num=self.num,
            qty=self.qty,
            times=self.count_times,
            word=self.word,
            name=self.name,
            join=self.join,
            coord=self.coord,
            words=self.words_of,
            number_word=self.number_word,
        )
        # The shared sandbox (review_app.templating), confined to this language's folder; the
        # helpers are called without its per-call checks.
        self.env = TemplateSandbox(
            self.folder, helpers=helpers, trim_blocks=True, lstrip_blocks=True, auto_reload=False
        )
        self._templates: dict[str, jinja2.Template] = {}
        self._exists: dict[str, bool] = {}

    # -- words and numbers
    def num(self, value: float) -> str:
        return format_number(
            float(value), decimal_point=self.decimal_point, thousands_separator=self.thousands_separator
        )

    def coord(self, value: float) -> str:
        return format_number(float(value), decimal_point=self.decimal_point, thousands_separator="")

    def qty(self, value: float, unit: str) -> str:
        if unit not in self.units:
            raise TemplateError(
                f"{self.lang_path}: no unit {unit!r} in [units]; known: {', '.join(sorted(self.units))}"
            )
        text = self.num(value)
        one, other = (self.units[unit] + self.units[unit])[:2]
        return f"{text} {one if text == '1' else other}"

    def number_word(self, n: int) -> str:
        return self.number_words.get(str(int(n)), str(int(n)))

    def count_times(self, n: int) -> str:
        key = str(int(n))
        if key in self.times:
            return self.times[key]
        return self.times.get("other", "{n} times").replace("{n}", self.number_word(int(n)))

    def word(self, key: str) -> str:
        if key not in self.words:
            raise TemplateError(f"{self.lang_path}: no word for {key!r} in [words]")
        return self.words[key]

    def words_of(self, keys: Iterable[str]) -> list[str]:
        return [self.word(k) for k in keys]

    def name(self, key: str, case: str = "") -> str:
        hit = self._name_cache.get((key, case))
        if hit is None:
            hit = self._name_cache[(key, case)] = self._name(key, case)
        return hit

    def _name(self, key: str, case: str) -> str:
        value = self.names.get(key)
        if value is None:
            if self.unlisted_prefix and self.unlisted_pattern.fullmatch(key):
                return self.unlisted_prefix + key
            return key
        if isinstance(value, dict):
            return str(value.get(case) or value.get("nom") or key)
        return str(value)

    def join(self, items: Iterable[str]) -> str:
        items = [str(i) for i in items]
        if len(items) <= 1:
            return "".join(items)
        return f"{', '.join(items[:-1])} {self.and_word} {items[-1]}"

    # -- templates
    def _source(
        self, rel: str, slots: frozenset[str], depth: int = 0, included_from: tuple[Path, int] | None = None
    ) -> tuple[str, list[tuple[str, int]]]:
        """Template ``rel``'s text with its includes inlined, each file checked for unknown slots.

        Returns the text and, for each of its lines, the file and line it comes from.
        """
        where = f" (included from {included_from[0]}, line {included_from[1]})" if included_from else ""
        try:
            path = self.env.resolve(rel)
            if not path.is_file():
                raise TemplateError(f"template {path} is missing (language {self.lang!r}){where}")
            if depth > 8:
                raise TemplateError(f"template {path}: includes nest deeper than 8 (an include loop?){where}")
            path, source = self.env.read(rel)
        except TemplateSandboxError as exc:
            if included_from is None:
                raise TemplateSandboxError(f"template {exc}") from None
            raise TemplateSandboxError(
                f"template {included_from[0]}: {exc} (line {included_from[1]})"
            ) from None
        file = str(path)
        ast = self.env.parse_source(source, origin=lambda n: (file, n))
        unknown = sorted(
            self.env.undeclared_names(ast, origin=lambda n: (file, n)) - slots - set(self.env.globals)
        )
        if unknown:
            line = min(
                (n.lineno for n in ast.find_all(jinja_nodes.Name) if n.name == unknown[0]), default=None
            )
            raise TemplateError(
                f"template {path}: unknown slot {unknown[0]!r}; slots of this template: {', '.join(sorted(slots))}"
                + (f" (line {line})" if line else "")
            )
        parts: list[str] = []
        lines = [(file, 1)]
        pos = 0
        line = 1
        for m in _INCLUDE.finditer(source):
            literal = source[pos : m.start()]
            parts.append(literal)
            for _ in range(literal.count("\n")):
                line += 1
                lines.append((file, line))
            text, origins = self._source(m.group(1), slots, depth + 1, included_from=(path, line))
            parts.append(text)
            if not literal.rpartition("\n")[2].strip():  # the include starts its line
                lines[-1] = origins[0]
            lines.extend(origins[1:])
            line += m.group(0).count("\n")
            pos = m.end()
        literal = source[pos:]
        parts.append(literal)
        for _ in range(literal.count("\n")):
            line += 1
            lines.append((file, line))
        return "".join(parts), lines

    def template(self, rel: str, slots: frozenset[str]) -> jinja2.Template:
        """Load (once) and validate template ``rel``: every name it uses must be a slot or a helper.

        Includes (``{% include "x.j2" %}`` with a literal name) are inlined at load time; errors
        name the file and line they come from.
        """
        tpl = self._templates.get(rel)
        if tpl is None:
            source, lines = self._source(rel, slots)
            tpl = self.env.compile_source(source, origin=lambda n: lines[min(max(n, 1), len(lines)) - 1])
            tpl.globals = dict(tpl.globals)  # a plain dict: each render copies it
            self._templates[rel] = tpl
        return tpl

    def render(self, rel: str, slots: frozenset[str], values: Mapping[str, Any]) -> str:
        text = self.env.render_template(self.template(rel, slots), values)
        text = " ".join(text.split())
        if _PUNCT_HINT.search(text) is None:
            return text
        return _PUNCT.sub(_fix_punct, text)

    def has(self, rel: str) -> bool:
        """Whether template ``rel`` exists in this language (cached)."""
        hit = self._exists.get(rel)
        if hit is None:
            hit = self._exists[rel] = self.env.is_template(rel)
        return hit


#: A cheap test for the spots _PUNCT tidies (a space or comma before punctuation).
_PUNCT_HINT = re.compile(r"[ ,][.,;:!?]")
#: Tidy punctuation left by optional template parts: " ." -> ".", ", ," -> ",", ",." -> ".".
_PUNCT = re.compile(r"\s*(?:,\s*)+(?=[.;:!?])|\s*,(?:\s*,)+|\s+(?=[.,;:!?])")


def _fix_punct(m: re.Match[str]) -> str:
    text = m.group(0)
    if "," not in text:
        return ""
    nxt = m.string[m.end() : m.end() + 1]
    return "" if nxt and nxt in ".;:!?" else ","


_INCLUDE = re.compile(r"\{%-?\s*include\s+[\"']([^\"']+)[\"']\s*-?%\}")


#: Data files edited while the app runs are picked up after at most this long.
RELOAD_CHECK_S = 1.0


def _tree_stamp(*folders: Path) -> float:
    """Latest modification time of the files under ``folders`` (-1 when none exists)."""
    stamps = [p.stat().st_mtime for f in folders if f.is_dir() for p in f.rglob("*") if p.is_file()]
    return max(stamps) if stamps else -1.0


_LANG_CACHE: dict[tuple[str, str], tuple[float, float, _Language]] = {}


def _language(lang: str, templates_dir: Path | None) -> _Language:
    """The language's templates, loaded once and reloaded when a file changes."""
    root = Path(templates_dir) if templates_dir is not None else data_dir("templates")
    key = (str(root), lang)
    now = time.monotonic()
    hit = _LANG_CACHE.get(key)
    if hit is not None and now - hit[1] < RELOAD_CHECK_S:
        return hit[2]
    stamp = _tree_stamp(root / lang) if (root / lang / "lang.toml").is_file() else -1.0
    if hit is not None and hit[0] == stamp:
        _LANG_CACHE[key] = (stamp, now, hit[2])
        return hit[2]
    language = _Language(root, lang)
    _LANG_CACHE[key] = (stamp, now, language)
    return language


_KITCHEN_CACHE: dict[tuple[str, str], tuple[float, float, Kitchen]] = {}


def _kitchen(name: str, maps_dir: Path | None) -> Kitchen:
    """``load_kitchen`` with a cache that notices edited map and scene files."""
    key = (name, str(maps_dir))
    now = time.monotonic()
    hit = _KITCHEN_CACHE.get(key)
    if hit is not None and now - hit[1] < RELOAD_CHECK_S:
        return hit[2]
    kitchen = hit[2] if hit is not None else load_kitchen(name, maps_dir=maps_dir)
    stamp = max(
        _tree_stamp(kitchen.map_dir),
        kitchen.scene_path.stat().st_mtime if kitchen.scene_path.is_file() else -1.0,
    )
    if hit is None or hit[0] != stamp:
        kitchen = load_kitchen(name, maps_dir=maps_dir) if hit is not None else kitchen
    _KITCHEN_CACHE[key] = (stamp, now, kitchen)
    return kitchen


# ---------------------------------------------------------------------------- task rules (E = 1)


@dataclass(frozen=True)
class TaskStep:
    """One step of a task rule: an action pattern."""

    action: str
    optional: bool = False
    repeat: bool = False
    #: role -> "?var" (binds at the first match) or a literal the parameter must equal.
    bind: Mapping[str, str] = field(default_factory=dict)
    #: role -> "?var" bound at the last match of a repeated step.
    bind_last: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class TaskRule:
    """A rule of ``data/task_rules.toml``: an action pattern that names a task."""

    task: str
    steps: tuple[TaskStep, ...]
    #: Actions that may come between the steps (they belong to the task).
    between: tuple[str, ...] = ("move", "move-hand")
    #: Pairs of variables that must differ.
    distinct: tuple[tuple[str, str], ...] = ()
    #: Variables (without "?") the rule binds; the task's template slots.
    variables: tuple[str, ...] = ()


def load_task_rules(path: Path | None = None) -> tuple[TaskRule, ...]:
    """Read and validate the task rules file."""
    path = path or data_dir("data") / "task_rules.toml"
    if not path.is_file():
        raise DataFileError(f"task rules file not found: {path}")
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: not valid TOML ({exc})") from None
    rules = []
    for i, table in enumerate(doc.get("rules", [])):
        where = f"{path}: rules[{i}]"
        if "task" not in table or "steps" not in table or not table["steps"]:
            raise DataFileError(f"{where}: a rule needs 'task' and a non-empty 'steps' list")
        steps = []
        variables: list[str] = []
        for j, st in enumerate(table["steps"]):
            if "action" not in st:
                raise DataFileError(f"{where}.steps[{j}]: missing field 'action'")
            unknown = set(st) - {"action", "optional", "repeat", "bind", "bind_last"}
            if unknown:
                raise DataFileError(f"{where}.steps[{j}]: unknown field {sorted(unknown)[0]!r}")
            bind = {str(k): str(v) for k, v in st.get("bind", {}).items()}
            bind_last = {str(k): str(v) for k, v in st.get("bind_last", {}).items()}
            for v in (*bind.values(), *bind_last.values()):
                if v.startswith("?") and v[1:] not in variables:
                    variables.append(v[1:])
            steps.append(
                TaskStep(
                    str(st["action"]),
                    bool(st.get("optional", False)),
                    bool(st.get("repeat", False)),
                    bind,
                    bind_last,
                )
            )
        distinct = tuple((str(a), str(b)) for a, b in table.get("distinct", []))
        rules.append(
            TaskRule(
                task=str(table["task"]),
                steps=tuple(steps),
                between=tuple(str(b) for b in table.get("between", ["move", "move-hand"])),
                distinct=distinct,
                variables=tuple(variables),
            )
        )
    return tuple(rules)


_RULES_CACHE: dict[str, tuple[float, tuple[TaskRule, ...]]] = {}


def _rules(path: Path | None = None) -> tuple[TaskRule, ...]:
    path = path or data_dir("data") / "task_rules.toml"
    stamp = path.stat().st_mtime if path.is_file() else -1.0
    hit = _RULES_CACHE.get(str(path))
    if hit is not None and hit[0] == stamp:
        return hit[1]
    rules = load_task_rules(path)
    _RULES_CACHE[str(path)] = (stamp, rules)
    return rules


# ---------------------------------------------------------------------------- content items


@dataclass
class _Item:
    """One unit of content before rendering: a template, its slot values, provenance."""

    folder: str
    template: str
    values: dict[str, Any]
    t_start: float
    t_stop: float
    ids: list[int]
    base_span: tuple[float, float] | None = None
    hand: str | None = None
    tcp_span: tuple[float, float] | None = None
    objects: tuple[str, ...] = ()
    agg_key: Any = None
    #: Slots the template may use (default: those of its record type).
    slots: frozenset[str] = frozenset()

    def highlight(self) -> Highlight:
        return Highlight(self.base_span, self.hand, self.tcp_span, self.objects)


@dataclass
class _Step:
    """An executed action (recorded, or derived from primitives when no plan was logged)."""

    name: str
    params: dict[str, str]
    t_start: float
    t_stop: float
    ids: list[int]
    outcome: str = "success"
    has_base: bool = False


def _span(a: tuple[float, float] | None, b: tuple[float, float] | None) -> tuple[float, float] | None:
    if a is None:
        return b
    if b is None:
        return a
    return (min(a[0], b[0]), max(a[1], b[1]))


def _levels_slots(levels: Levels) -> dict[str, Any]:
    return {"semantic": levels.semantic, "abstraction": levels.abstraction, "specificity": levels.specificity}


def _platform_items(
    records: Sequence[PlatformRecord], facts: Sequence[PlatformFacts], levels: Levels
) -> list[_Item]:
    items = []
    a = levels.abstraction
    for r, f in zip(records, facts, strict=True):
        values = {
            **_levels_slots(levels),
            "count": 1,
            "duration_s": f.duration_s,
            "distance_m": f.distance_m,
            "speed_m_s": f.speed_m_s,
            "rotation_deg": abs(math.degrees(f.rotation_rad)),
            "rotation_speed_deg_s": math.degrees(f.rotation_speed_rad_s),
            "turn": "left" if f.rotation_rad > 1e-9 else "right" if f.rotation_rad < -1e-9 else "",
            "start_x_m": f.start[0],
            "start_y_m": f.start[1],
            "start_theta_deg": math.degrees(f.start[2]),
            "stop_x_m": f.stop[0],
            "stop_y_m": f.stop[1],
            "stop_theta_deg": math.degrees(f.stop[2]),
            "start_place": f.start_place.name,
            "stop_place": f.stop_place.name,
            "start_near": f.start_place.near,
            "stop_near": f.stop_place.near,
            "start_region": f.start_region,
            "stop_region": f.stop_region,
            "tendency": f.tendency,
            "toward": f.toward,
            "facing_start": f.facing_start.facility,
            "facing_stop": f.facing_stop.facility,
            "facing_start_compass": f.facing_start.compass,
            "facing_stop_compass": f.facing_stop.compass,
        }
        key: Any = None
        if a == 2:
            key = ("platform", f.start_place.name, f.stop_place.name)
        elif a == 3:
            key = ("platform", f.start_region, f.stop_region, f.tendency, f.toward)
        items.append(
            _Item(
                "platform",
                f"platform/a{a}.j2",
                values,
                r.t_start,
                r.t_stop,
                [r.id],
                base_span=(r.t_start, r.t_stop),
                agg_key=key,
            )
        )
    return items


def _tcp_items(
    records: Sequence[EndEffectorRecord], facts: Sequence[TcpFacts], objects: ObjectMap, levels: Levels
) -> list[_Item]:
    items = []
    a = levels.abstraction
    for r, f in zip(records, facts, strict=True):
        holding_char = ""
        if f.holding:
            inst = objects.state_at(f.holding, r.t_start) or objects.initial(f.holding)
            holding_char = inst.characteristic if inst else ""
        values = {
            **_levels_slots(levels),
            "count": 1,
            "duration_s": f.duration_s,
            "hand": f.hand,
            "range": r.range,
            "distance_mm": f.distance_m * 1000.0,
            "speed_mm_s": f.speed_m_s * 1000.0,
            "start_x_mm": f.start_world[0] * 1000.0,
            "start_y_mm": f.start_world[1] * 1000.0,
            "start_z_mm": f.start_world[2] * 1000.0,
            "stop_x_mm": f.stop_world[0] * 1000.0,
            "stop_y_mm": f.stop_world[1] * 1000.0,
            "stop_z_mm": f.stop_world[2] * 1000.0,
            "start_place": f.start_place.name,
            "stop_place": f.stop_place.name,
            "start_near": f.start_place.near,
            "stop_near": f.stop_place.near,
            "tendency": list(f.tendency),
            "toward": f.toward,
            "holding": f.holding,
            "holding_characteristic": holding_char,
        }
        key: Any = None
        if a == 2:
            key = (
                "tcp",
                f.hand,
                f.start_place.name,
                f.stop_place.name,
                f.start_place.near,
                f.stop_place.near,
            )
        elif a == 3:
            key = ("tcp", f.hand, f.tendency, f.toward)
        items.append(
            _Item(
                "endEffector",
                f"endEffector/a{a}.j2",
                values,
                r.t_start,
                r.t_stop,
                [r.id],
                hand=f.hand or None,
                tcp_span=(r.t_start, r.t_stop),
                objects=(f.holding,) if f.holding else (),
                agg_key=key,
            )
        )
    return items


def _grasp_items(records: Sequence[GraspRecord], facts: Sequence[GraspFacts], levels: Levels) -> list[_Item]:
    items = []
    a = levels.abstraction
    for r, f in zip(records, facts, strict=True):
        pos = f.position
        values = {
            **_levels_slots(levels),
            "count": 1,
            "duration_s": 0.0,
            "kind": r.kind,
            "object": r.object,
            "hand": r.hand,
            "characteristic": f.characteristic,
            "object_kind": f.kind,
            "has_position": pos is not None,
            "x_mm": pos[0] * 1000.0 if pos else 0.0,
            "y_mm": pos[1] * 1000.0 if pos else 0.0,
            "z_mm": pos[2] * 1000.0 if pos else 0.0,
            "place": f.place.name if f.place else "",
            "region": f.region,
        }
        folder = "release" if r.kind == "release" else "grasp"
        items.append(
            _Item(
                folder,
                f"{folder}/a{a}.j2",
                values,
                r.t_happen,
                r.t_happen,
                [r.id],
                hand=r.hand or None,
                tcp_span=(r.t_happen, r.t_happen) if r.hand else None,
                objects=(r.object,),
            )
        )
    return items


_SUM_KEYS = {
    "platform": ("duration_s", "distance_m", "rotation_deg"),
    "endEffector": ("duration_s", "distance_mm"),
}
_STOP_KEYS = {
    "platform": (
        "stop_x_m",
        "stop_y_m",
        "stop_theta_deg",
        "stop_place",
        "stop_near",
        "stop_region",
        "facing_stop",
        "facing_stop_compass",
    ),
    "endEffector": ("stop_x_mm", "stop_y_mm", "stop_z_mm", "stop_place", "stop_near"),
}


def _aggregate(items: list[_Item]) -> list[_Item]:
    """Merge runs of consecutive similar primitives (same key, close in time) into one item."""
    out: list[_Item] = []
    for it in items:
        prev = out[-1] if out else None
        if (
            prev is not None
            and it.agg_key is not None
            and prev.agg_key == it.agg_key
            and it.t_start - prev.t_stop <= MERGE_GAP_S
        ):
            v = prev.values
            for k in _SUM_KEYS.get(it.folder, ()):
                v[k] = v[k] + it.values[k]
            for k in _STOP_KEYS.get(it.folder, ()):
                v[k] = it.values[k]
            v["count"] += 1
            dur = v["duration_s"]
            if it.folder == "platform":
                v["speed_m_s"] = v["distance_m"] / dur if dur > 0 else 0.0
                v["rotation_speed_deg_s"] = v["rotation_deg"] / dur if dur > 0 else 0.0
            else:
                v["speed_mm_s"] = v["distance_mm"] / dur if dur > 0 else 0.0
            prev.t_stop = max(prev.t_stop, it.t_stop)
            prev.ids.extend(it.ids)
            prev.base_span = _span(prev.base_span, it.base_span)
            prev.tcp_span = _span(prev.tcp_span, it.tcp_span)
            prev.objects = tuple(dict.fromkeys(prev.objects + it.objects))
            continue
        out.append(
            _Item(
                it.folder,
                it.template,
                dict(it.values),
                it.t_start,
                it.t_stop,
                list(it.ids),
                it.base_span,
                it.hand,
                it.tcp_span,
                it.objects,
                it.agg_key,
            )
        )
    return out


def _primitive_items(
    records: Sequence[Record], kitchen: Kitchen, levels: Levels, objects: ObjectMap, cfg: FusionConfig
) -> list[_Item]:
    platforms = [r for r in records if isinstance(r, PlatformRecord)]
    tcps = [r for r in records if isinstance(r, EndEffectorRecord)]
    grasps = [r for r in records if isinstance(r, GraspRecord)]
    items = _platform_items(platforms, fuse_platforms(kitchen, platforms, cfg), levels)
    items += _tcp_items(tcps, fuse_tcp(kitchen, tcps, objects, cfg), objects, levels)
    items += _grasp_items(grasps, fuse_grasps(kitchen, grasps, objects, tcps, cfg, platforms), levels)
    items.sort(key=lambda it: (it.t_start, it.t_stop, it.ids[0]))
    if levels.specificity <= 2:
        items = _aggregate(items)
    return items


# ---------------------------------------------------------------------------- E = 2 and E = 1


_DOMAIN_CACHE: dict[str, dict[str, tuple[str, ...]]] = {}


def _domain_roles() -> dict[str, tuple[str, ...]]:
    """Parameter meanings by action from ``data/action_parameters.toml`` (for records that lack them)."""
    path = data_dir("data") / "action_parameters.toml"
    if str(path) not in _DOMAIN_CACHE:
        roles: dict[str, tuple[str, ...]] = {}
        if path.is_file():
            try:
                doc = tomllib.loads(path.read_text(encoding="utf-8"))
                for name, table in doc.get("actions", {}).items():
                    roles[name] = tuple(str(p) for p in table.get("parameters", ()))
            except (tomllib.TOMLDecodeError, UnicodeDecodeError, AttributeError):
                roles = {}
        _DOMAIN_CACHE[str(path)] = roles
    return _DOMAIN_CACHE[str(path)]


def _action_steps(actions: Sequence[ActionRecord]) -> list[_Step]:
    domain = _domain_roles()
    steps = []
    for a in actions:
        roles = a.parameter_roles or domain.get(a.name, ())
        params = {r: v for r, v in zip(roles, a.parameters, strict=False)}
        steps.append(_Step(a.name, params, a.t_start, a.t_stop, [a.id], a.outcome, has_base=a.name == "move"))
    return steps


def _derived_steps(
    records: Sequence[Record], kitchen: Kitchen, objects: ObjectMap, cfg: FusionConfig
) -> list[_Step]:
    """Plan-level steps from primitives, for logs without plan steps (a real robot's log)."""
    prims = sorted(
        (r for r in records if not isinstance(r, ActionRecord)), key=lambda r: (r.t_start, r.t_stop, r.id)
    )
    grasp_records = [r for r in prims if isinstance(r, GraspRecord)]
    gfacts = {
        id(r): f
        for r, f in zip(
            grasp_records,
            fuse_grasps(
                kitchen,
                grasp_records,
                objects,
                [r for r in prims if isinstance(r, EndEffectorRecord)],
                cfg,
                [r for r in prims if isinstance(r, PlatformRecord)],
            ),
            strict=True,
        )
    }
    steps: list[_Step] = []
    run_base: list[PlatformRecord] = []
    run_hand: dict[str, list[EndEffectorRecord]] = {}

    def flush_base() -> None:
        if not run_base:
            return
        a, b = run_base[0], run_base[-1]
        places = nearest_facility(
            kitchen, np.array([a.pose_start[:2], b.pose_stop[:2]]), threshold_m=math.inf
        )
        steps.append(
            _Step(
                "move",
                {"from": places[0].name, "to": places[1].name},
                a.t_start,
                b.t_stop,
                [r.id for r in run_base],
                has_base=True,
            )
        )
        run_base.clear()

    def flush_hand(hand: str) -> None:
        run = run_hand.pop(hand, [])
        if not run:
            return
        xy = np.array([run[-1].position_stop_world[:2]])
        place = nearest_facility(kitchen, xy, threshold_m=math.inf)[0].name
        steps.append(
            _Step(
                "move-hand",
                {"hand": hand, "location": place},
                run[0].t_start,
                run[-1].t_stop,
                [r.id for r in run],
            )
        )

    for r in prims:
        if isinstance(r, PlatformRecord):
            for other in sorted(run_hand):
                flush_hand(other)
            if run_base and r.t_start - run_base[-1].t_stop > MERGE_GAP_S:
                flush_base()
            run_base.append(r)
        elif isinstance(r, EndEffectorRecord):
            flush_base()
            run = run_hand.setdefault(r.hand, [])
            if run and r.t_start - run[-1].t_stop > MERGE_GAP_S:
                flush_hand(r.hand)
                run = run_hand.setdefault(r.hand, [])
            run.append(r)
        elif isinstance(r, GraspRecord):
            flush_base()
            reach = run_hand.pop(r.hand, [])
            for other in sorted(run_hand):
                flush_hand(other)
            f = gfacts[id(r)]
            t0 = reach[0].t_start if reach else r.t_happen
            steps.append(
                _Step(
                    "grasp" if r.kind == "grasp" else "put-down",
                    {"hand": r.hand, "object": r.object, "location": f.place.name if f.place else ""},
                    t0,
                    r.t_happen,
                    [x.id for x in reach] + [r.id],
                )
            )
    flush_base()
    for hand in sorted(run_hand):
        flush_hand(hand)
    steps.sort(key=lambda s: (s.t_start, s.t_stop))
    return steps


def _step_highlight(step: _Step, objects: set[str]) -> tuple[Any, Any, Any, tuple[str, ...]]:
    params = step.params
    hand = params.get("hand") or None
    if "object" in params or "target" in params:
        objs = tuple(v for k, v in params.items() if (k == "object" or k == "target") and v in objects)
    else:
        objs = ()
    return (
        (step.t_start, step.t_stop) if step.has_base else None,
        hand,
        (step.t_start, step.t_stop) if hand else None,
        objs,
    )


def _action_items(
    steps: Sequence[_Step], levels: Levels, objects: ObjectMap, lang: _Language, kitchen: Kitchen
) -> list[_Item]:
    known = set(objects.names)
    containers = {name: f.container for name, f in kitchen.facilities.items()}
    level_slots = _levels_slots(levels)
    rels: dict[str, str] = {}
    items = []
    for s in steps:
        obj = s.params.get("object", "")
        inst = (objects.state_at(obj, s.t_start) or objects.initial(obj)) if obj else None
        values = {
            **level_slots,
            "count": 1,
            "duration_s": s.t_stop - s.t_start,
            "action": s.name,
            "params": dict(s.params),
            "agent": s.params.get("agent", ""),
            "hand": s.params.get("hand", ""),
            "object": obj,
            "location": s.params.get("location", ""),
            "target": s.params.get("target", ""),
            "from_place": s.params.get("from", ""),
            "to_place": s.params.get("to", ""),
            "outcome": s.outcome,
            "characteristic": inst.characteristic if inst else "",
            "location_container": bool(containers.get(s.params.get("location", ""), False)),
        }
        rel = rels.get(s.name)
        if rel is None:
            rel = f"action/{s.name}.j2"
            if not lang.has(rel):
                rel = "action/default.j2"
            rels[s.name] = rel
        base, hand, tcp, objs = _step_highlight(s, known)
        items.append(_Item("action", rel, values, s.t_start, s.t_stop, list(s.ids), base, hand, tcp, objs))
    return items


def _match_rule(rule: TaskRule, steps: Sequence[_Step], start: int) -> tuple[int, dict[str, str]] | None:
    """Match ``rule`` at ``steps[start]``; return (end index, bindings) or None."""

    def bind(
        step: TaskStep, s: _Step, env: dict[str, str], table: Mapping[str, str]
    ) -> dict[str, str] | None:
        out = dict(env)
        for role, pattern in table.items():
            value = s.params.get(role, "")
            if pattern.startswith("?"):
                var = pattern[1:]
                if var in out and out[var] != value:
                    return None
                out[var] = value
            elif value != pattern:
                return None
        return out

    def go(k: int, i: int, env: dict[str, str], first: bool) -> tuple[int, dict[str, str]] | None:
        if k == len(rule.steps):
            for a, b in rule.distinct:
                if env.get(a.lstrip("?")) == env.get(b.lstrip("?")):
                    return None
            return i, env
        st = rule.steps[k]
        j = i
        while True:
            if j < len(steps) and steps[j].name == st.action:
                env1 = bind(st, steps[j], env, st.bind)
                if env1 is not None:
                    if st.repeat:
                        m = j + 1
                        last = steps[j]
                        while m < len(steps) and steps[m].name == st.action:
                            last = steps[m]
                            m += 1
                        env2 = bind(st, last, env1, st.bind_last) if st.bind_last else env1
                        if env2 is not None:
                            res = go(k + 1, m, env2, False)
                            if res is not None:
                                return res
                    else:
                        res = go(k + 1, j + 1, env1, False)
                        if res is not None:
                            return res
            if first or j >= len(steps) or steps[j].name not in rule.between:
                break
            j += 1
        if st.optional:
            return go(k + 1, i, env, first)
        return None

    return go(0, start, {}, True)


def _task_items(
    steps: Sequence[_Step], levels: Levels, objects: ObjectMap, lang: _Language, rules: Sequence[TaskRule]
) -> list[_Item]:
    known = set(objects.names)
    items = []
    i = 0
    while i < len(steps):
        found: tuple[TaskRule, int, dict[str, str]] | None = None
        for rule in rules:
            res = _match_rule(rule, steps, i)
            if res is not None and res[0] > i:
                found = (rule, res[0], res[1])
                break
        if found is None:
            rule_vars: tuple[str, ...] = (
                "action",
                "hand",
                "object",
                "location",
                "target",
                "from_place",
                "to_place",
            )
            s = steps[i]
            env = {
                "action": s.name,
                "hand": s.params.get("hand", ""),
                "object": s.params.get("object", ""),
                "location": s.params.get("location", ""),
                "target": s.params.get("target", ""),
                "from_place": s.params.get("from", ""),
                "to_place": s.params.get("to", ""),
            }
            task, end = "default", i + 1
        else:
            rule, end, env = found
            task, rule_vars = rule.task, rule.variables
        chunk = steps[i:end]
        t0, t1 = chunk[0].t_start, max(s.t_stop for s in chunk)
        outcome = next((s.outcome for s in chunk if s.outcome != "success"), "success")
        values = {
            **_levels_slots(levels),
            "count": 1,
            "duration_s": t1 - t0,
            "task": task,
            "outcome": outcome,
            "steps": len(chunk),
            **{v: env.get(v, "") for v in rule_vars},
        }
        base = hand = tcp = None
        objs: tuple[str, ...] = ()
        for s in chunk:
            b, h, t, o = _step_highlight(s, known)
            base, tcp = _span(base, b), _span(tcp, t)
            hand = hand or h
            objs = tuple(dict.fromkeys(objs + o))
        objs = tuple(dict.fromkeys(objs + tuple(v for v in env.values() if v in known)))
        ids = [x for s in chunk for x in s.ids]
        it = _Item("task", f"task/{task}.j2", values, t0, t1, ids, base, hand, tcp, objs)
        it.slots = _TASK_SLOTS | set(rule_vars)
        items.append(it)
        i = end
    return items


# ---------------------------------------------------------------------------- object filter


def _story_filter(records: Sequence[Record], names: set[str]) -> list[Record]:
    """The objects' story, as the memory links records to objects (:func:`memory.object_links`):
    plan steps naming them, their grasps and releases, the hand's approach and retreat,
    and the hand and base moves while they are held."""
    from review_app.memory import object_links  # the memory's definition, so both filters agree

    by_episode: dict[str, list[Record]] = {}
    for r in sorted(records, key=lambda r: (r.t_start, r.t_stop, r.id)):
        by_episode.setdefault(r.episode_id, []).append(r)
    keep: list[Record] = []
    for recs in by_episode.values():
        linked = {k for k, obj, _role in object_links(recs) if obj in names}
        keep += [recs[k] for k in sorted(linked)]
    keep.sort(key=lambda r: (r.t_start, r.t_stop, r.id))
    return keep


# ---------------------------------------------------------------------------- narrate


def _render(items: Sequence[_Item], lang: _Language) -> list[Segment]:
    segments = []
    for it in items:
        slots = it.slots or _SLOTS_BY_FOLDER[it.folder]
        text = lang.render(it.template, slots, it.values)
        if not text:
            continue
        segments.append(
            Segment(
                text=text,
                t_start=float(it.t_start),
                t_stop=float(it.t_stop),
                record_ids=tuple(it.ids),
                highlight=it.highlight(),
            )
        )
    return segments


def narrate_records(
    records: Sequence[Record],
    kitchen: Kitchen,
    levels: Levels,
    *,
    lang: str = "en",
    templates_dir: Path | None = None,
    object_states: Iterable[Any] | None = None,
    objects: Sequence[str] = (),
    config: FusionConfig | None = None,
    rules_path: Path | None = None,
) -> list[Segment]:
    """Narrate ``records`` (any mix of types) at ``levels``; segments in time order.

    At E <= 2 the action records are told; a log without any is told from
    plan-level steps derived from its primitives. At E = 3 the primitives are
    told; a plan without any is told step by step. ``objects`` keeps only
    those objects' story. ``object_states`` are the dynamic objects map's later
    instances (``ObjectState``-like: t, name, position, facility, characteristic, held_by).
    """
    if not isinstance(levels, Levels):
        raise QueryError(f"levels must be a Levels(semantic, abstraction, specificity), got {levels!r}")
    language = _language(lang, templates_dir)
    cfg = config or FusionConfig()
    objmap = ObjectMap(kitchen, object_states)
    names = set(objects)
    if names:
        known = set(objmap.names) | {r.object for r in records if isinstance(r, GraspRecord)}
        for name in sorted(names):
            if name not in known:
                raise UnknownNameError("object", name, sorted(known))
        records = _story_filter(records, names)
    actions = sorted((r for r in records if isinstance(r, ActionRecord)), key=lambda r: (r.t_start, r.id))
    primitives = [r for r in records if not isinstance(r, ActionRecord)]
    if levels.semantic == 3 and (primitives or not actions):
        return _render(_primitive_items(primitives, kitchen, levels, objmap, cfg), language)
    # E = 3 over a plan without sensor records tells the plan: the finest level there is
    steps = _action_steps(actions) if actions else _derived_steps(records, kitchen, objmap, cfg)
    if levels.semantic >= 2:
        return _render(_action_items(steps, levels, objmap, language, kitchen), language)
    items = _task_items(steps, levels, objmap, language, _rules(rules_path))
    if names:
        items = [it for it in items if names & set(it.objects)]
    return _render(items, language)


# ---------------------------------------------------------------------------- Algorithm 1 over the memory


def narrate_query(
    memory: Any,
    query: NarrationQuery,
    *,
    lang: str = "en",
    templates_dir: Path | None = None,
    maps_dir: Path | None = None,
) -> list[Segment]:
    """Algorithm 1: select the records of interest from ``memory``, fuse them with the maps, narrate.

    ``memory`` is a :class:`review_app.memory.store.Memory` (``query``, ``episode_meta``,
    ``object_states``, ``object_names``). An empty window raises :class:`QueryError`;
    an unknown object raises :class:`UnknownNameError` listing the known ones.
    """
    levels = query.levels
    if not isinstance(levels, Levels):
        raise QueryError(f"levels must be a Levels(semantic, abstraction, specificity), got {levels!r}")
    if query.t_from is not None and query.t_to is not None and query.t_to < query.t_from:
        raise QueryError(f"time window ends ({query.t_to}) before it starts ({query.t_from})")
    if query.objects:
        known = sorted(memory.object_names())
        for name in query.objects:
            if name not in known:
                raise UnknownNameError("object", name, known)
    _language(lang, templates_dir)  # fail early on an unknown language
    window: dict[str, Any] = {
        "day": query.day,
        "t_from": query.t_from,
        "t_to": query.t_to,
        "episode_id": query.episode_id,
        "objects": tuple(query.objects),
    }
    if levels.semantic <= 2:
        records = list(memory.query(**window, types=("action",)))
        if not records:
            records = list(memory.query(**window, types=PRIMITIVE_TYPES))
    else:
        records = list(memory.query(**window, types=PRIMITIVE_TYPES))
        if not records:
            records = list(memory.query(**window, types=("action",)))
    if not records:
        raise QueryError(f"no records in the queried window ({_describe_window(query)}); nothing to narrate")
    by_episode: dict[str, list[Record]] = {}
    for r in records:
        by_episode.setdefault(r.episode_id, []).append(r)
    kitchens: dict[str, Kitchen] = {}
    segments: list[Segment] = []
    for episode_id, recs in by_episode.items():
        meta = memory.episode_meta(episode_id)
        map_name = getattr(meta, "map", "") or "armar3"
        if map_name not in kitchens:
            kitchens[map_name] = _kitchen(map_name, maps_dir)
        states = memory.object_states(
            episode_id=episode_id, t_from=min(r.t_start for r in recs), t_to=max(r.t_stop for r in recs)
        )
        segments += narrate_records(
            recs, kitchens[map_name], levels, lang=lang, templates_dir=templates_dir, object_states=states
        )
    segments.sort(key=lambda s: (s.t_start, s.t_stop, s.record_ids))
    return segments


def _describe_window(query: NarrationQuery) -> str:
    parts = []
    if query.episode_id:
        parts.append(f"episode {query.episode_id}")
    if query.day:
        parts.append(f"day {query.day.isoformat()}")
    if query.t_from is not None:
        parts.append(f"from {query.t_from}")
    if query.t_to is not None:
        parts.append(f"to {query.t_to}")
    if query.objects:
        parts.append(f"objects {', '.join(query.objects)}")
    return ", ".join(parts) or "everything"
