"""The language of spatial descriptions: its directions and its templates (``spatial.toml``).

The directions a node may have, and the surface templates and content-selection
weights of one language: the sentences, one phrase per direction, the frame
words, nouns for facilities and kinds, and the objective's length cost, node
limit, direction priors and pair compatibilities. Templates compile in the
shared sandbox (:mod:`review_app.templating`); errors name the file, the
``[table].key`` and its line.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import jinja2
import numpy as np

from review_app.errors import DataFileError, TemplateError
from review_app.paths import data_dir
from review_app.templating import TemplateSandbox
from review_app.world import read_toml

__all__ = [
    "DIRECTIONS",
    "SpatialTemplates",
    "Viewpoint",
    "load_spatial_templates",
]

Viewpoint = Literal["listener", "robot"]

#: Pairwise directions, in the order of the last axis of the membership arrays.
PAIR_DIRECTIONS = (
    "on",
    "in",
    "left",
    "right",
    "front",
    "behind",
    "next_to",
    "near",
    "left_side",
    "right_side",
    "front_side",
    "back_side",
)
#: Every direction a node may have (``between`` takes two references).
DIRECTIONS = (*PAIR_DIRECTIONS, "between")
PROJECTIVE = ("left", "right", "front", "behind")
#: Parts of the support an object stands on: "on the left side of the island".
PARTS = ("left_side", "right_side", "front_side", "back_side")
#: A support needs at least this extent (metres) along an axis to have sides on it.
PART_MIN_EXTENT_M = 0.5
SUPPORT = ("on", "in")
_D = {d: i for i, d in enumerate(PAIR_DIRECTIONS)}


@dataclass(frozen=True)
class SpatialTemplates:
    """The surface templates and content-selection weights of one language."""

    path: Path
    sentence: Mapping[str, jinja2.Template]
    join: str
    direction: Mapping[str, jinja2.Template]
    frame: Mapping[str, str]
    names: Mapping[str, str]
    kinds: Mapping[str, str]
    alpha: float
    max_nodes: int
    prior: Mapping[str, float]
    #: (len(DIRECTIONS), len(DIRECTIONS)) symmetric pair compatibility v.
    pair: np.ndarray

    def render(self, template: jinja2.Template, where: str, **slots: Any) -> str:
        """Render one of these templates (``where`` names it: ``[direction].on``) in its sandbox.

        Errors name the file, the template and the line (:mod:`review_app.templating`).
        """
        env = template.environment
        if not isinstance(env, TemplateSandbox):
            raise TemplateError(f"{self.path}: template {where} was not compiled by the template sandbox")
        return env.render_template(template, slots)


def _table(doc: Mapping[str, Any], key: str, path: Path) -> dict[str, Any]:
    value = doc.get(key)
    if not isinstance(value, dict):
        raise TemplateError(f"{path}: missing table [{key}]")
    return value


def _toml_line(lines: Sequence[str], where: str) -> int | None:
    """The line (1-based) of ``lines`` that sets ``[table].key`` (``where``), or ``None``."""
    m = re.fullmatch(r"\[([^\]]+)\]\.(.+)", where)
    if m is None:
        return None
    table, key = m.groups()
    inside = False
    setter = re.compile(rf"\s*[\"']?{re.escape(key)}[\"']?\s*=")
    for i, text in enumerate(lines, 1):
        header = re.fullmatch(r"\s*\[([^\]]+)\]\s*(#.*)?", text)
        if header:
            inside = header.group(1).strip() == table
        elif inside and setter.match(text):
            return i
    return None


@functools.lru_cache(maxsize=8)
def _load_templates(path: Path) -> SpatialTemplates:
    try:
        doc = read_toml(path)
    except DataFileError as exc:
        raise TemplateError(str(exc)) from None
    # The shared sandbox (review_app.templating), confined to the folder of the file.
    env = TemplateSandbox(path.parent, keep_trailing_newline=False)
    toml_lines = path.read_text(encoding="utf-8").splitlines()

    def compile_(text: Any, where: str) -> jinja2.Template:
        if not isinstance(text, str):
            raise TemplateError(f"{path}: {where} must be a string, got {text!r}")
        first = _toml_line(toml_lines, where)
        shown = f"{path} {where}"
        return env.compile_source(text, origin=lambda n: (shown, n if first is None else first + n - 1))

    sentence_doc = _table(doc, "sentence", path)
    sentence: dict[str, jinja2.Template] = {}
    for key in ("where", "held", "other"):
        if key not in sentence_doc:
            raise TemplateError(f"{path}: [sentence] lacks {key!r}")
        sentence[key] = compile_(sentence_doc[key], f"[sentence].{key}")
    direction_doc = _table(doc, "direction", path)
    missing = [d for d in DIRECTIONS if d not in direction_doc]
    if missing:
        raise TemplateError(
            f"{path}: [direction] lacks {', '.join(missing)} (needs all of {', '.join(DIRECTIONS)})"
        )
    direction = {d: compile_(direction_doc[d], f"[direction].{d}") for d in DIRECTIONS}
    frame_doc = _table(doc, "frame", path)
    frames = {}
    for key in ("listener", "robot", "intrinsic"):
        if not isinstance(frame_doc.get(key), str):
            raise TemplateError(f"{path}: [frame] lacks string {key!r}")
        frames[key] = frame_doc[key]
    selection = _table(doc, "selection", path)
    prior_doc = selection.get("prior", {})
    prior = {d: float(prior_doc.get(d, 0.5)) for d in DIRECTIONS}
    pair = np.zeros((len(DIRECTIONS), len(DIRECTIONS)))
    index = {d: i for i, d in enumerate(DIRECTIONS)}
    for key, value in selection.get("pair", {}).items():
        parts = key.split("+")
        if len(parts) != 2 or not all(p in index for p in parts):
            raise TemplateError(
                f"{path}: [selection.pair] key {key!r} must be 'a+b' with a, b in {', '.join(DIRECTIONS)}"
            )
        a, b = index[parts[0]], index[parts[1]]
        pair[a, b] = pair[b, a] = float(value)
    pair.setflags(write=False)
    return SpatialTemplates(
        path=path,
        sentence=sentence,
        join=str(sentence_doc.get("join", ", ")),
        direction=direction,
        frame=frames,
        names={str(k): str(v) for k, v in doc.get("names", {}).items()},
        kinds={str(k): str(v) for k, v in doc.get("kinds", {}).items()},
        alpha=float(selection.get("alpha", 0.1)),
        max_nodes=int(selection.get("max_nodes", 3)),
        prior=prior,
        pair=pair,
    )


def load_spatial_templates(path: Path | str | None = None) -> SpatialTemplates:
    """Load (and cache) the spatial templates, default ``templates/en/spatial.toml``."""
    if path is None:
        return _default_templates()
    return _load_templates(Path(path).resolve())


@functools.lru_cache(maxsize=1)
def _default_templates() -> SpatialTemplates:
    return _load_templates((data_dir("templates") / "en" / "spatial.toml").resolve())
