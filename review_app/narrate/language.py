"""One language's templates and words: loading, validating and rendering narration templates.

Sentences come from Jinja2 templates in ``templates/<lang>/`` (one file per
record type and level), rendered in the shared sandbox of
:mod:`review_app.templating` (``StrictUndefined``, files only from the
language's folder, bounded output, loops and time); a template using a slot
that does not exist, or leaving one unfilled, raises :class:`TemplateError`
naming the template, the slot and the line. Includes are inlined at load time
with a line map, so errors name the included file. Each language has a
``lang.toml`` with its number format, unit plurals, counts, direction words
and display names, so a new language needs no code. Languages are loaded
once and reloaded when one of their files changes.
"""

from __future__ import annotations

import math
import re
import time
import tomllib
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import Any

import jinja2
from jinja2 import nodes as jinja_nodes

from review_app.errors import DataFileError, TemplateError, TemplateSandboxError, UnknownNameError
from review_app.number_words import load_number_words
from review_app.paths import data_dir
from review_app.templating import TemplateSandbox
from review_app.world import KitchenNames, words_of

__all__ = [
    "available_languages",
    "format_number",
]

#: The names of the kitchen being narrated (its maps/<kitchen>/names.toml): they win over the
#: language's [names] while :func:`kitchen_names` is in force (the rendering of one narration).
_KITCHEN_NAMES: ContextVar[KitchenNames | None] = ContextVar("review_app_kitchen_names", default=None)


#: The facilities of the kitchen being narrated that are containers (``is_container(x)`` in a template).
_CONTAINERS: ContextVar[frozenset[str]] = ContextVar("review_app_containers", default=frozenset())


#: What ``name(x, case)`` gave, by (language, x, case), while :func:`kitchen_names` is in force.
_NAMES_SAID: ContextVar[dict[tuple[Any, str, str], str] | None] = ContextVar(
    "review_app_names_said", default=None
)


@contextmanager
def kitchen_names(names: KitchenNames, *, containers: frozenset[str] = frozenset()) -> Iterator[None]:
    """While in force, ``name(x)`` in a template shows ``x`` as the kitchen's own names say, where they do,
    and ``is_container(x)`` says whether ``x`` is one of ``containers``."""
    token = _KITCHEN_NAMES.set(names)
    token_c = _CONTAINERS.set(containers)
    token_s = _NAMES_SAID.set({})
    try:
        yield
    finally:
        _NAMES_SAID.reset(token_s)
        _CONTAINERS.reset(token_c)
        _KITCHEN_NAMES.reset(token)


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


def _smaller_units(
    table: Any, units: dict[str, list[str]], lang_path: Path
) -> dict[str, tuple[str, float, float]]:
    """``[smaller_units]``: unit -> (smaller unit, factor, said in it below this value)."""
    out: dict[str, tuple[str, float, float]] = {}
    for unit, entry in dict(table).items():
        where = f"{lang_path}: [smaller_units] {unit}"
        if not isinstance(entry, dict) or set(entry) != {"unit", "factor", "below"}:
            raise DataFileError(
                f"{where}: expected {{ unit = ..., factor = ..., below = ... }}, got {entry!r}"
            )
        if unit not in units or entry["unit"] not in units:
            raise DataFileError(
                f"{where}: {unit!r} and {entry['unit']!r} must both be in [units]; known: {', '.join(sorted(units))}"
            )
        try:
            factor, below = float(entry["factor"]), float(entry["below"])
        except (TypeError, ValueError):
            raise DataFileError(f"{where}: factor and below must be numbers, got {entry!r}") from None
        out[unit] = (str(entry["unit"]), factor, below)
    return out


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
        self.smaller_units = _smaller_units(doc.get("smaller_units", {}), self.units, lang_path)
        self.times: dict[str, str] = {str(k): str(v) for k, v in doc.get("times", {}).items()}
        self.numbers = load_number_words(lang, root)
        self.words: dict[str, str] = {str(k): str(v) for k, v in doc.get("words", {}).items()}
        self.names: dict[str, Any] = dict(doc.get("names", {}))
        #: An object's characteristic in this language ("yellow" -> "gelb"); unlisted ones unchanged.
        self.characteristics: dict[str, str] = {
            str(k): str(v) for k, v in doc.get("characteristics", {}).items()
        }
        #: The transcript's title ([title]: whole, part, memory, episode, day, window, objects, levels).
        self.title: dict[str, str] = {str(k): str(v) for k, v in doc.get("title", {}).items()}
        self.contractions = _contractions(doc.get("contractions", {}), lang_path)
        derived = doc.get("derived_names", {})
        #: "counter2" is said as the name of "counter" and the number ([derived_names] numbered).
        self.numbered_names = bool(derived.get("numbered", False))
        #: n -> the stem of the n-th ("zweit"), and its ending by case (and case:article), "other" for the rest.
        self.ordinals: list[str] = [str(o) for o in derived.get("ordinals", [])]
        self.ordinal_endings: dict[str, str] = {
            str(k): str(v) for k, v in dict(derived.get("ordinal_endings", {})).items()
        }
        #: id suffix -> case -> pattern with {gen}, the name of the id without it ([derived_names.suffixes]).
        self.name_suffixes: dict[str, dict[str, str]] = {}
        for suffix, forms in dict(derived.get("suffixes", {})).items():
            if (
                not isinstance(forms, dict)
                or "nom" not in forms
                or not all(isinstance(v, str) for v in forms.values())
            ):
                raise DataFileError(
                    f"{lang_path}: [derived_names.suffixes] {suffix}: expected {{ nom = ..., acc = ..., dat = ... }} "
                    f"with {{gen}} for the name it is built from, got {forms!r}"
                )
            self.name_suffixes[str(suffix)] = {str(k): str(v) for k, v in forms.items()}
        self._name_cache: dict[tuple[str, str], str] = {}
        unlisted = doc.get("unlisted_names", {})
        self.unlisted_prefix = str(unlisted.get("prefix", ""))
        words = unlisted.get("words", False)
        if not isinstance(words, bool):
            raise DataFileError(f"{lang_path}: [unlisted_names] words must be true or false, got {words!r}")
        #: Say an unlisted id as its words ("tableCenter" -> "the table center").
        self.unlisted_words = words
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
            is_container=self.is_container,
            trait=self.trait,
        )
        # The shared sandbox (review_app.templating), confined to this language's folder; the
        # helpers are called without its per-call checks.
        self.env = TemplateSandbox(
            self.folder, helpers=helpers, trim_blocks=True, lstrip_blocks=True, auto_reload=False
        )
        self._templates: dict[str, jinja2.Template] = {}
        #: The names each template reads (None: it may read any, through an include left to run time).
        self._uses: dict[str, tuple[str, ...] | None] = {}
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
        smaller = self.smaller_units.get(unit)
        if smaller is not None and 0 < abs(float(value)) < smaller[2]:
            unit, value = smaller[0], float(value) * smaller[1]  # 0.0455 metres: "45.5 mm"
        text = self.num(value)
        one, other = (self.units[unit] + self.units[unit])[:2]
        return f"{text} {one if text == '1' else other}"

    def number_word(self, n: int) -> str:
        return self.numbers.count_word(int(n))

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
        said = _NAMES_SAID.get()
        if said is not None:  # names said before in this narration, by this language
            hit = said.get((self, key, case))
            if hit is not None:
                return hit
        own = _KITCHEN_NAMES.get()
        shown = own.shown(key, self.lang, case) if own is not None else None
        if shown is None:
            shown = self._name_cache.get((key, case))
            if shown is None:
                shown = self._name_cache[(key, case)] = self._name(key, case)
        if said is not None:
            said[(self, key, case)] = shown
        return shown

    def _derived(self, key: str, case: str, depth: int = 0) -> str | None:
        """A name built from a listed one ([derived_names]): "counter2" -> "die Arbeitsfläche 2",
        "counterCenter" -> "die Mitte der Arbeitsfläche"; None when ``key`` is not built so."""
        value = self.names.get(key)
        if value is not None:
            return str(value.get(case) or value.get("nom") or key) if isinstance(value, dict) else str(value)
        if depth > 2:
            return None
        numbered = re.fullmatch(r"(.*?[^\d])(\d+)", key) if self.numbered_names else None
        if numbered is not None:
            base = self._derived(numbered.group(1), case, depth + 1)
            if base is not None:
                return self._numbered(base, int(numbered.group(2)), case)
        for suffix, forms in self.name_suffixes.items():
            if key.endswith(suffix) and len(key) > len(suffix):
                stem = key[: -len(suffix)]
                root = self.names.get(stem.rstrip("0123456789") if self.numbered_names else stem)
                if isinstance(root, dict) and "gen" in root:
                    of = self._derived(stem, "gen", depth + 1)  # "die Mitte der Arbeitsfläche"
                else:
                    dat = self._derived(stem, "dat", depth + 1)
                    of = None if dat is None else f"von {dat}"  # no genitive given: "die Mitte von der Spüle"
                if of is not None:
                    return (forms.get(case) or forms["nom"]).replace("{gen}", of)
        return None

    def _numbered(self, base: str, n: int, case: str) -> str:
        """``base`` (a name with its article) as the ``n``-th of its kind: "die zweite Arbeitsfläche",
        "dem zweiten Topf" ([derived_names] ordinals and ordinal_endings); "base n" without them."""
        article, _, rest = base.partition(" ")
        if 0 < n < len(self.ordinals) and self.ordinals[n] and rest:
            ending = self.ordinal_endings.get(f"{case}:{article}") or self.ordinal_endings.get(case)
            if ending is None:
                ending = self.ordinal_endings.get("other", "")
            return f"{article} {self.ordinals[n]}{ending} {rest}"
        return f"{base} {n}"

    def _name(self, key: str, case: str) -> str:
        value = self.names.get(key)
        if value is None:
            derived = self._derived(key, case) if (self.numbered_names or self.name_suffixes) else None
            if derived is not None:
                return derived
            if self.unlisted_prefix and self.unlisted_pattern.fullmatch(key):
                return self.unlisted_prefix + (words_of(key) if self.unlisted_words else key)
            return key
        if isinstance(value, dict):
            return str(value.get(case) or value.get("nom") or key)
        return str(value)

    def is_container(self, key: str) -> bool:
        """Whether ``key`` is a container of the kitchen being narrated (its scene's ``container = true``).

        One takes things out of a container and puts them into it ("aus dem Kühlschrank", "in den
        Kühlschrank"), but from and onto a surface ("von der Anrichte", "auf den Tisch").
        """
        return key in _CONTAINERS.get()

    def trait(self, characteristic: str) -> str:
        """An object's characteristic ("yellow") in this language's words ([characteristics])."""
        return self.characteristics.get(characteristic, characteristic)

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
            origin = lambda n: lines[min(max(n, 1), len(lines)) - 1]  # noqa: E731
            tpl = self.env.compile_source(source, origin=origin)
            tpl.globals = dict(tpl.globals)  # a plain dict: each render copies it
            self._uses[rel] = _names_used(self.env, source, origin)
            self._templates[rel] = tpl
        return tpl

    def render(self, rel: str, slots: frozenset[str], values: Mapping[str, Any]) -> str:
        template = self.template(rel, slots)
        uses = self._uses.get(rel)
        if uses is not None:  # only the slots the template reads: a smaller context to build
            values = {k: values[k] for k in uses if k in values}
        text = self.env.render_template(template, values)
        text = " ".join(text.split())
        if self.contractions is not None:
            pattern, words = self.contractions
            text = pattern.sub(
                lambda m: words[m.group(0)], text
            )  # "von dem Kühlschrank" -> "vom Kühlschrank"
        if _PUNCT_HINT.search(text) is None:
            return text
        return _PUNCT.sub(_fix_punct, text)

    def has(self, rel: str) -> bool:
        """Whether template ``rel`` exists in this language (cached)."""
        hit = self._exists.get(rel)
        if hit is None:
            hit = self._exists[rel] = self.env.is_template(rel)
        return hit


def _names_used(
    env: TemplateSandbox, source: str, origin: Callable[[int], tuple[str, int]]
) -> tuple[str, ...] | None:
    """Every name the (inlined) template ``source`` reads (a superset of what it reads from its context:
    its own variables too), or None when a template it includes, imports or extends at run time
    could read any."""
    tree = env.parse_source(source, origin=origin)
    if any(True for _ in tree.find_all(_RUN_TIME_TEMPLATES)):
        return None
    return tuple(sorted({n.name for n in tree.find_all(jinja_nodes.Name) if n.ctx == "load"}))


#: Statements that bring in another template at run time (literal includes are inlined at load time).
_RUN_TIME_TEMPLATES = (jinja_nodes.Include, jinja_nodes.Import, jinja_nodes.FromImport, jinja_nodes.Extends)


def _contractions(table: Any, lang_path: Path) -> tuple[re.Pattern[str], dict[str, str]] | None:
    """``[contractions]``: preposition and article said as one word ("von dem" -> "vom"), as a regex and a map."""
    if not isinstance(table, dict) or not all(isinstance(v, str) for v in table.values()):
        raise DataFileError(
            f'{lang_path}: [contractions] must map word pairs to words, e.g. "von dem" = "vom"'
        )
    if not table:
        return None
    pairs: dict[str, str] = {}
    for pair, word in table.items():
        pairs[pair] = word
        pairs[pair[:1].upper() + pair[1:]] = word[:1].upper() + word[1:]
    alternatives = "|".join(re.escape(p) for p in sorted(pairs, key=len, reverse=True))
    return re.compile(rf"(?<!\w)(?:{alternatives})(?!\w)"), pairs


def title_words(lang: str, templates_dir: Path | None = None) -> dict[str, str]:
    """The language's [title] words for a transcript's title (empty: the caller's English)."""
    return _language(lang, templates_dir).title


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
