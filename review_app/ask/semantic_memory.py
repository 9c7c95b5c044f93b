"""The semantic memory: how each event pattern and plan action is described in words.

Follows the CORTEX paper (section 4, Table 1): ``data/semantic_memory.toml`` gives
each event pattern its description and the words a rephrasing must keep, and each
plan action its "done", "enable" and "demand" sentences.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError
from review_app.number_words import load_number_words
from review_app.paths import data_dir

__all__ = ["EventDescription", "SemanticMemory", "load_semantic_memory"]


@dataclass(frozen=True)
class EventDescription:
    """One event pattern of the semantic memory and how to describe it."""

    pattern: str
    description: str
    #: Groups of words a rephrasing must keep (one word of each group); may hold {slots}.
    keywords: tuple[tuple[str, ...], ...]
    regex: re.Pattern[str] = field(compare=False, repr=False)


#: The raw answers spell counts up to this as words, as the paper's do ("3" -> "three").
_SPELLED_UP_TO = 12


def _spell(value: str) -> str:
    """Small counts as words, with the English number words of ``templates/en/lang.toml``."""
    if not value.isdigit() or int(value) > _SPELLED_UP_TO:
        return value
    return load_number_words("en").words.get(int(value), value)


def _compile(pattern: str) -> re.Pattern[str]:
    parts = re.split(r"\{(\w+)\}", pattern)
    out = ""
    for i, part in enumerate(parts):
        out += rf"(?P<{part}>[\w.\-]+)" if i % 2 else re.escape(part).replace(r"\ ", r"\s*")
    return re.compile(rf"^\s*{out}\s*$")


@dataclass(frozen=True)
class SemanticMemory:
    """Descriptions of event patterns and of plan actions."""

    events: tuple[EventDescription, ...]
    #: action -> {"done": ..., "enable": ..., "demand": ...} templates with {meaning} slots.
    actions: Mapping[str, Mapping[str, str]]
    #: action -> how a later step is named inside an enable sentence.
    next_phrases: Mapping[str, str]
    path: Path | None = None

    def match(self, event: str) -> tuple[EventDescription, dict[str, str]] | None:
        """The first pattern that matches ``event`` and its slot values."""
        for desc in self.events:
            if m := desc.regex.match(event):
                return desc, {k: _spell(v.replace("_", " ")) for k, v in m.groupdict().items()}
        return None

    def describe(self, event: str) -> tuple[str, tuple[tuple[str, ...], ...]]:
        """The description of ``event`` and its keyword groups (slots filled).

        An event no pattern describes is spelled out from its own name, so a
        new event in a log is explained (plainly) rather than dropped.
        """
        found = self.match(event)
        if found is None:
            words = re.sub(r"[_.()=]+", " ", event).strip()
            content = [w for w in words.split() if len(w) > 2][:1] or [words]
            return words[:1].upper() + words[1:], ((content[0].lower(),),)
        desc, slots = found
        text = desc.description.format(**slots)
        keywords = tuple(tuple(w.format(**slots).lower() for w in group) for group in desc.keywords)
        return text, keywords


def load_semantic_memory(path: Path | None = None) -> SemanticMemory:
    """Read ``data/semantic_memory.toml`` (or ``path``)."""
    return _semantic_memory(path or data_dir("data") / "semantic_memory.toml")


@lru_cache(maxsize=4)
def _semantic_memory(path: Path) -> SemanticMemory:
    doc = _read_toml(path, "semantic memory")
    events = []
    for i, entry in enumerate(doc.get("events", [])):
        try:
            pattern, description = str(entry["pattern"]), str(entry["description"])
        except (KeyError, TypeError) as exc:
            raise DataFileError(f"{path}: events[{i}] needs 'pattern' and 'description'") from exc
        groups = tuple(tuple(str(w) for w in g) for g in entry.get("keywords", []))
        events.append(EventDescription(pattern, description, groups, _compile(pattern)))
    if not events:
        raise DataFileError(f"{path}: no [[events]] entries")
    actions = {str(k): {str(a): str(b) for a, b in v.items()} for k, v in doc.get("actions", {}).items()}
    return SemanticMemory(
        tuple(events), actions, {str(k): str(v) for k, v in doc.get("next", {}).items()}, path
    )


def _read_toml(path: Path, what: str) -> dict[str, Any]:
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise DataFileError(f"{path}: {what} file not found") from exc
    except tomllib.TOMLDecodeError as exc:
        raise DataFileError(f"{path}: not valid TOML: {exc}") from exc
