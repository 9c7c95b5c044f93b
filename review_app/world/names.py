"""Names of a kitchen's things: how they are shown and the words people say for them.

A map id is written for machines (``coffeeMachine``, ``placesetting1``). People say
"the coffee machine" and "place setting one". The kitchen's own map folder may name its
things per language in ``maps/<kitchen>/names.toml``::

    [en.coffeeMachine]
    name = "the coffee machine"                  # how it is shown (narration, where)
    spoken = ["coffee machine", "espresso machine"]  # what people say for it (questions, voice)

    [de.coffeeMachine]                           # a language that declines nouns gives cases
    name = { nom = "die Kaffeemaschine", acc = "die Kaffeemaschine", dat = "der Kaffeemaschine" }
    spoken = ["kaffeemaschine"]

A thing the file does not name is said as its id's words (:func:`words_of`:
``coffeeMachine`` -> "coffee machine", ``sideboard2`` -> "sideboard 2"), with and without
a trailing number; its shown name is left to the language's own table (``[names]`` of
``templates/<lang>/lang.toml``), so nothing here is English.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError

__all__ = [
    "NAMES_FILE",
    "KitchenNames",
    "ThingName",
    "default_phrases",
    "load_kitchen_names",
    "type_words",
    "words_of",
]

#: The file of a map folder that names its things.
NAMES_FILE = "names.toml"

_LANG = re.compile(r"^[a-z]{2,3}(?:-[A-Za-z0-9]{2,8})?$")


def words_of(name: str) -> str:
    """A map id as the words it is made of: ``coffeeMachine`` -> "coffee machine", ``sideboard2`` -> "sideboard 2"."""
    spaced = re.sub(r"(?<=[a-z])(?=[0-9])", " ", name)
    spaced = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", spaced).replace("_", " ")
    return " ".join(spaced.lower().split())


def type_words(type_name: str) -> str:
    """A source's object type as words, a state suffix first: ``ButterKnife`` -> "butter knife",
    ``LettuceSliced`` -> "sliced lettuce", ``lettucesliced`` stays one word (its case is lost)."""
    words = words_of(type_name).split()
    if len(words) > 1 and words[-1] in _STATE_SUFFIXES:
        words = [words[-1], *words[:-1]]
    return " ".join(words)


#: Type-name endings that say a state, said before the noun ("LettuceSliced" -> "sliced lettuce").
_STATE_SUFFIXES = frozenset({"sliced", "cracked", "cooked", "broken", "open", "closed"})


def default_phrases(name: str) -> tuple[str, ...]:
    """What people may say for an id nobody named: the id, its words, its words without a trailing number."""
    words = words_of(name)
    return tuple(dict.fromkeys(p for p in (name.lower(), words, re.sub(r"\s*\d+$", "", words)) if p))


@dataclass(frozen=True)
class ThingName:
    """One thing's names in one language."""

    thing: str
    #: Grammatical case -> shown name; "" is the plain form (a language without cases has only it).
    shown: Mapping[str, str]
    #: Phrases people say for it, the likeliest first (lower-case).
    spoken: tuple[str, ...]


@dataclass(frozen=True)
class KitchenNames:
    """The names a kitchen's ``names.toml`` gives its things, by language (empty without the file)."""

    by_language: Mapping[str, Mapping[str, ThingName]] = field(default_factory=dict)
    path: Path | None = None

    def shown(self, thing: str, lang: str = "en", case: str = "") -> str | None:
        """How ``thing`` is shown in ``lang`` (in ``case`` where given), or None when the kitchen does not say."""
        entry = self.by_language.get(lang, {}).get(thing)
        if entry is None or not entry.shown:
            return None
        return (
            entry.shown.get(case)
            or entry.shown.get("")
            or entry.shown.get("nom")
            or next(iter(entry.shown.values()))
        )

    def spoken(self, thing: str, lang: str = "en") -> tuple[str, ...]:
        """Phrases people say for ``thing`` in ``lang``, strongest first: its id, the kitchen's, then its words.

        Where two things share a phrase, the one for which it is stronger should win
        ("sideboard" is sideboard's id, and only the number-less words of sideboard2).
        """
        entry = self.by_language.get(lang, {}).get(thing)
        own = entry.spoken if entry is not None else ()
        return tuple(dict.fromkeys((thing.lower(), *own, *default_phrases(thing))))


def load_kitchen_names(map_dir: Path, things: Collection[str]) -> KitchenNames:
    """Read ``map_dir/names.toml`` (no file: no names); ``things`` are the ids the kitchen has.

    Raises:
        DataFileError: the file is not TOML, names a thing the kitchen lacks, or a field is
            malformed; the message names the file, the table and the valid choices.
    """
    import tomllib

    path = map_dir / NAMES_FILE
    if not path.is_file():
        return KitchenNames()
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: not valid TOML ({exc})") from None
    by_language: dict[str, dict[str, ThingName]] = {}
    for lang, table in doc.items():
        if not isinstance(table, dict) or not _LANG.match(lang):
            raise DataFileError(
                f"{path}: top-level tables are languages ([en.THING], [de.THING]); {lang!r} is not one"
            )
        entries = {}
        for thing, value in table.items():
            if thing not in things:
                raise DataFileError(
                    f"{path}: [{lang}.{thing}]: the kitchen has no {thing!r}; "
                    f"its facilities, marks and objects: {', '.join(sorted(things))}"
                )
            entries[thing] = _thing(thing, value, f"{path}: [{lang}.{thing}]")
        by_language[lang] = entries
    return KitchenNames(by_language, path)


def _thing(thing: str, value: Any, where: str) -> ThingName:
    if isinstance(value, str):  # shorthand: the shown name only
        value = {"name": value}
    if not isinstance(value, dict):
        raise DataFileError(f"{where}: give a name string or a table with 'name' and/or 'spoken'")
    unknown = sorted(set(value) - {"name", "spoken"})
    if unknown:
        raise DataFileError(f"{where}: unknown field(s) {', '.join(unknown)}; valid: name, spoken")
    raw = value.get("name", {})
    shown = {"": raw} if isinstance(raw, str) else raw
    if not isinstance(shown, dict) or not all(isinstance(v, str) and v.strip() for v in shown.values()):
        raise DataFileError(
            f"{where}: field 'name' must be a string or a table of cases (nom = ..., dat = ...)"
        )
    spoken = value.get("spoken", [])
    if not isinstance(spoken, list) or not all(isinstance(s, str) and s.strip() for s in spoken):
        raise DataFileError(f"{where}: field 'spoken' must be a list of phrases, got {spoken!r}")
    return ThingName(thing, dict(shown), tuple(" ".join(s.lower().split()) for s in spoken))
