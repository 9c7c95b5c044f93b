"""Where is it? Reference-direction-target (RDT) descriptions of object locations.

Follows Huo and Skubic, *Natural Spatial Language Generation for Indoor Robot*
(``papers/spatial-language-generation.txt``) in three steps:

1. **Environment model** (:func:`environment_model`): one :class:`Entity` per
   facility of the kitchen and per object at the asked time: id, name, floor
   footprint polygon, functional front, heights.
2. **Content selection** (:func:`describe_location`): the spatial relations
   between entities (:func:`relations`: on, in, left of, right of, in front
   of, behind, next to, near, between, the sides of a support, plus the gap
   in metres) give each candidate RDT node a probability. The chain always
   names the target's support when it has one (people do), and is otherwise
   the *shortest* one that tells the target apart from every other entity of
   its kind: the support first, then one more node, then two, each distractor
   ruled out by a node that clearly does not hold for it. Among chains of
   that length it takes the largest value of the paper's objective (eq. 2):
   mean node probability, plus how well the nodes go together, minus a
   length cost; node probabilities are weighted by the salience of the
   reference, so large, fixed facilities win over small objects. A reference
   that is not unique itself ("the bowl" with two bowls about) is pinned down
   by a nested node ("next to the bowl on the control table"); with two of a
   kind, "the other cup" is a reference too. ``landmark=True`` adds one
   relation to a nearby object even when the support suffices.
3. **Surface realization** (:func:`realize`): the chain becomes a sentence
   through the templates in ``templates/en/spatial.toml`` (data, Jinja2 with
   StrictUndefined), nested phrases after the reference they pin down.

Frames: left and right (and the left and right sides of a support) are taken
from a viewpoint, the listener's (default: :func:`default_listener_pose`, the
free floor point nearest the floor's centre) or the robot's (its base pose);
in front of and behind use the reference's own functional front when it has
one (the fridge's door side) and the viewpoint otherwise. Each node records
its frame, and the robot's frame is named in the sentence ("from where I
stand").
"""

from __future__ import annotations

import functools
import itertools
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Protocol

import jinja2
import numpy as np

from review_app.episode import ObjectState
from review_app.errors import DataFileError, QueryError, TemplateError, UnknownNameError
from review_app.paths import data_dir
from review_app.templating import TemplateSandbox
from review_app.world import Kitchen, load_kitchen, read_toml

__all__ = [
    "DIRECTIONS",
    "Description",
    "Entity",
    "Environment",
    "RDTNode",
    "Relation",
    "SpatialTemplates",
    "Viewpoint",
    "default_listener_pose",
    "describe_location",
    "environment_model",
    "load_spatial_templates",
    "objects_at",
    "realize",
    "relations",
    "where",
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

#: A node is a candidate when its membership is at least this.
CANDIDATE_MIN = 0.5
#: A distractor is ruled out by a node whose membership for it is below this
#: (well below CANDIDATE_MIN, so that a listener with other thresholds agrees) ...
EXCLUDE_MAX = 0.15
#: ... and when its joint score is at most this fraction of the target's.
RATIO_MAX = 0.3
#: Height tolerance for "on" (object bottom vs support top), metres.
ON_TOLERANCE_M = 0.06
#: Projective relations fade from this gap (metres) ...
PROJECTIVE_FULL_M = 0.6
#: ... to nothing at this one.
PROJECTIVE_ZERO_M = 2.0
NEXT_TO_FULL_M, NEXT_TO_ZERO_M = 0.10, 0.40
#: "Next to" means adjacent: a movable object in between scales it by this.
NEXT_TO_BLOCKED = 0.6
NEAR_FULL_M, NEAR_ZERO_M = 0.5, 1.2
#: Default footprint of an object whose size nobody gives, metres.
DEFAULT_OBJECT_SIZE = (0.08, 0.08, 0.10)


# --------------------------------------------------------------------------- templates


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


# --------------------------------------------------------------------------- environment model


@dataclass(frozen=True)
class Entity:
    """One thing in the environment model (the paper's e = {id, name, rho, theta})."""

    id: int
    #: Unique name (facility or object name in the maps).
    name: str
    #: Category: a facility's kind ("table") or an object's kind ("cup").
    kind: str
    #: What a listener matches to find it: "the cup", "the sink". Two entities
    #: with the same noun can only be told apart by where they are.
    noun: str
    #: Phrase when it is the thing being located: "the green cup".
    label: str
    #: (K, 2) floor polygon, counter-clockwise, metres (read-only).
    footprint: np.ndarray
    #: Functional front, radians in the map frame; None when it has none.
    front: float | None
    z_bottom: float
    z_top: float
    fixed: bool
    container: bool = False
    #: Facility it stands on or in ("" when none is known).
    support: str = ""
    #: Hand holding it, "" when not held.
    held_by: str = ""

    @property
    def centroid(self) -> tuple[float, float]:
        c = self.footprint.mean(axis=0)
        return float(c[0]), float(c[1])

    @property
    def area_m2(self) -> float:
        x, y = self.footprint[:, 0], self.footprint[:, 1]
        return float(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@dataclass(frozen=True)
class Environment:
    """The environment model: entities plus the arrays relations are computed from."""

    entities: tuple[Entity, ...]
    index: Mapping[str, int]
    #: (N, K, 2) footprints padded to one vertex count.
    polygons: np.ndarray
    #: (N, 2) centroids.
    centroids: np.ndarray
    #: (N,) functional front, NaN where none.
    fronts: np.ndarray
    z_bottom: np.ndarray
    z_top: np.ndarray
    fixed: np.ndarray
    container: np.ndarray
    #: (N,) index of the support entity, -1 where none.
    support: np.ndarray
    #: (N,) salience in (0, 1]: large fixed things are better references.
    salience: np.ndarray
    #: (N,) whether its noun is shared with another entity.
    noun_shared: np.ndarray
    #: (N,) footprint areas, square metres.
    areas: np.ndarray
    #: Floor rectangle of the kitchen (x_min, y_min, x_max, y_max).
    floor: tuple[float, float, float, float]
    #: Where the listener stands unless told: see :func:`default_listener_pose`.
    listener_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: Rows of the world state already computed, by viewpoint, then by entity index.
    _world_states: dict[tuple[str, float, float, float], dict[int, tuple[np.ndarray, np.ndarray]]] = field(
        default_factory=dict, compare=False, repr=False
    )

    def entity(self, name: str) -> Entity:
        if name not in self.index:
            raise UnknownNameError("object", name, [e.name for e in self.entities])
        return self.entities[self.index[name]]

    def same_noun(self, i: int) -> list[int]:
        """Indices of the other entities a listener could take for entity ``i``."""
        noun = self.entities[i].noun
        return [j for j, e in enumerate(self.entities) if j != i and e.noun == noun]


def _spelled(name: str) -> str:
    spaced = re.sub(r"(?<=[a-z])(?=[0-9])", " ", name)
    spaced = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", spaced).replace("_", " ")
    return f"the {spaced.lower()}"


def _rectangle(cx: float, cy: float, dx: float, dy: float) -> np.ndarray:
    hx, hy = dx / 2, dy / 2
    return np.array([[cx - hx, cy - hy], [cx + hx, cy - hy], [cx + hx, cy + hy], [cx - hx, cy + hy]])


def _latest_states(states: Mapping[str, ObjectState] | Iterable[ObjectState]) -> dict[str, ObjectState]:
    if isinstance(states, Mapping):
        return dict(states)
    latest: dict[str, ObjectState] = {}
    for s in states:
        if s.name not in latest or s.t >= latest[s.name].t:
            latest[s.name] = s
    return latest


def environment_model(
    kitchen: Kitchen,
    object_states: Mapping[str, ObjectState] | Iterable[ObjectState],
    *,
    templates: SpatialTemplates | None = None,
) -> Environment:
    """Build the environment model: the kitchen's facilities, then the objects.

    Args:
        kitchen: facilities (boxes, fronts) and object shapes.
        object_states: the objects at one time, by name or as a list (the
            latest state of each name is used).
        templates: where nouns come from (default: English).
    """
    tpl = templates or load_spatial_templates()
    entities: list[Entity] = []
    for f in kitchen.facilities.values():
        poly = np.asarray(f.footprint(), dtype=float)
        poly.setflags(write=False)
        noun = tpl.names.get(f.name, _spelled(f.name))
        entities.append(
            Entity(
                id=len(entities),
                name=f.name,
                kind=f.kind,
                noun=noun,
                label=noun,
                footprint=poly,
                front=f.front,
                z_bottom=0.0,
                z_top=f.height,
                fixed=True,
                container=f.container,
            )
        )
    facility_names = set(kitchen.facilities)
    size_by_kind = {o.kind: o.size for o in kitchen.objects.values()}
    for s in _latest_states(object_states).values():
        if s.name in facility_names:
            raise DataFileError(
                f"object state {s.name!r} has the name of a facility of kitchen {kitchen.name!r}"
            )
        spec = kitchen.objects.get(s.name)
        kind = s.kind or (spec.kind if spec else s.name)
        size = spec.size if spec else size_by_kind.get(kind, DEFAULT_OBJECT_SIZE)
        x, y, z = (float(v) for v in s.position)
        poly = _rectangle(x, y, size[0], size[1])
        poly.setflags(write=False)
        noun = tpl.kinds.get(kind, f"the {kind}")
        characteristic = s.characteristic or (spec.characteristic if spec else "")
        if s.name in tpl.names:
            label = tpl.names[s.name]
        elif characteristic and len(characteristic.split()) <= 2:
            label = f"the {characteristic} {kind}"
        else:
            label = noun
        entities.append(
            Entity(
                id=len(entities),
                name=s.name,
                kind=kind,
                noun=noun,
                label=label,
                footprint=poly,
                front=None,
                z_bottom=z - size[2] / 2,
                z_top=z + size[2] / 2,
                fixed=False,
                support=s.facility if s.facility in facility_names else "",
                held_by=s.held_by,
            )
        )
    return _environment(tuple(entities), kitchen.floor, default_listener_pose(kitchen))


_LISTENER_POSES: dict[tuple[Any, ...], tuple[float, float, float]] = {}
#: The default listener keeps this far from every facility, metres.
LISTENER_CLEARANCE_M = 0.5


def default_listener_pose(kitchen: Kitchen) -> tuple[float, float, float]:
    """Where a listener stands unless told: the free floor point nearest the floor's centre.

    Free means at least :data:`LISTENER_CLEARANCE_M` from every facility's box
    (the centre of a kitchen may be an island). The heading faces the middle
    of the facilities.
    """
    boxes = tuple((f.center, f.size, f.yaw) for f in kitchen.facilities.values())
    key = (kitchen.floor, boxes)
    if key not in _LISTENER_POSES:
        x0, y0, x1, y1 = kitchen.floor
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        gx, gy = np.meshgrid(np.arange(x0 + 0.3, x1 - 0.29, 0.1), np.arange(y0 + 0.3, y1 - 0.29, 0.1))
        px, py = gx.ravel(), gy.ravel()
        if kitchen.facilities:
            polys = np.array([f.footprint() for f in kitchen.facilities.values()], dtype=float)
            dist, _, _ = _point_polygon(px[None, :], py[None, :], polys)
            clearance = dist[0].min(axis=0)
            free = clearance >= LISTENER_CLEARANCE_M
            if not free.any():
                free = clearance >= clearance.max()
            centre = polys.reshape(-1, 2).mean(axis=0)
        else:
            free = np.ones(px.shape, dtype=bool)
            centre = np.array([cx, cy + 1.0])
        d2 = np.where(free, (px - cx) ** 2 + (py - cy) ** 2, np.inf)
        i = int(np.argmin(d2)) if len(px) else 0
        x, y = (float(px[i]), float(py[i])) if len(px) else (cx, cy)
        _LISTENER_POSES[key] = (x, y, math.atan2(centre[1] - y, centre[0] - x))
    return _LISTENER_POSES[key]


def _environment(
    entities: tuple[Entity, ...],
    floor: tuple[float, float, float, float],
    listener_pose: tuple[float, float, float],
) -> Environment:
    index = {e.name: i for i, e in enumerate(entities)}
    k = max(len(e.footprint) for e in entities) if entities else 4
    polygons = np.zeros((len(entities), k, 2))
    for i, e in enumerate(entities):
        n = len(e.footprint)
        polygons[i, :n] = e.footprint
        polygons[i, n:] = e.footprint[-1]
    if entities:
        counts = np.array([len(e.footprint) for e in entities])
        stacked = np.concatenate([e.footprint for e in entities])
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        centroids = np.add.reduceat(stacked, starts, axis=0) / counts[:, None]
    else:
        centroids = np.zeros((0, 2))
    x, y = polygons[..., 0], polygons[..., 1]
    areas = 0.5 * np.abs((x * np.roll(y, -1, axis=1)).sum(1) - (y * np.roll(x, -1, axis=1)).sum(1))
    fixed = np.array([e.fixed for e in entities], dtype=bool)
    nouns = [e.noun for e in entities]
    arrays = {
        "polygons": polygons,
        "centroids": centroids,
        "fronts": np.array([np.nan if e.front is None else e.front for e in entities], dtype=float),
        "z_bottom": np.array([e.z_bottom for e in entities], dtype=float),
        "z_top": np.array([e.z_top for e in entities], dtype=float),
        "fixed": fixed,
        "container": np.array([e.container for e in entities], dtype=bool),
        "support": np.array([index.get(e.support, -1) if e.support else -1 for e in entities], dtype=int),
        "salience": 0.4 + 0.35 * fixed + 0.25 * np.minimum(1.0, areas / 0.6),
        "noun_shared": np.array([nouns.count(n) > 1 for n in nouns], dtype=bool),
        "areas": areas,
    }
    for a in arrays.values():
        a.setflags(write=False)
    return Environment(entities=entities, index=index, floor=floor, listener_pose=listener_pose, **arrays)


# --------------------------------------------------------------------------- relations


@dataclass(frozen=True)
class Relation:
    """How entity ``target`` lies relative to entity ``reference``."""

    target: str
    reference: str
    #: Membership in [0, 1] of each pairwise direction (keys: PAIR_DIRECTIONS).
    directions: Mapping[str, float]
    #: Frame of each projective direction and side: "listener"/"robot" or "intrinsic".
    frames: Mapping[str, str]
    #: Smallest floor distance between the two footprints (0 when they overlap), metres.
    distance_m: float
    #: Distance between the footprints' centroids, metres.
    center_distance_m: float

    def best(self) -> tuple[str, float]:
        """The direction with the largest membership."""
        d = max(self.directions, key=lambda k: self.directions[k])
        return d, self.directions[d]


@dataclass(frozen=True)
class _View:
    name: str
    xy: tuple[float, float]
    theta: float


def _ramp(x: np.ndarray, full: float, zero: float) -> np.ndarray:
    return np.clip((zero - x) / (zero - full), 0.0, 1.0)


def _point_polygon(
    px: np.ndarray, py: np.ndarray, polygons: np.ndarray, *, closest: bool = False
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    """Distance, closest point and inside flag of points (M, P) to convex polygons (N, K, 2).

    Returns (M, N, P) distances (0 inside), (M, N, P, 2) closest points when
    asked for, and (M, N, P) inside flags.
    """
    ax, ay = polygons[None, :, None, :, 0], polygons[None, :, None, :, 1]  # (1, N, 1, K)
    ex = np.roll(polygons[..., 0], -1, axis=1)[None, :, None, :] - ax
    ey = np.roll(polygons[..., 1], -1, axis=1)[None, :, None, :] - ay
    dx = px[:, None, :, None] - ax  # (M, N, P, K)
    dy = py[:, None, :, None] - ay
    u = np.clip((dx * ex + dy * ey) / np.maximum(ex * ex + ey * ey, 1e-12), 0.0, 1.0)
    qx = dx - u * ex
    qy = dy - u * ey
    d2 = qx * qx + qy * qy
    inside = ((ex * dy - ey * dx) >= -1e-9).all(-1)
    dist = np.where(inside, 0.0, np.sqrt(d2.min(-1)))
    if not closest:
        return dist, None, inside
    k = d2.argmin(-1)[..., None]
    cx = px[:, None, :] - np.take_along_axis(qx, k, -1)[..., 0]
    cy = py[:, None, :] - np.take_along_axis(qy, k, -1)[..., 0]
    return dist, np.stack([cx, cy], axis=-1), inside


def _frame_axes(env: Environment, view: _View) -> tuple[np.ndarray, np.ndarray]:
    """Per reference: heading of the line of sight, and the angle of 'front' (N,)."""
    d = env.centroids - np.asarray(view.xy)
    los = np.arctan2(d[:, 1], d[:, 0])
    los = np.where(np.hypot(d[:, 0], d[:, 1]) < 0.3, view.theta, los)
    viewer_front = los + np.pi
    front = np.where(np.isnan(env.fronts), viewer_front, env.fronts)
    return los, front


def _memberships(env: Environment, rows: Sequence[int], view: _View) -> tuple[np.ndarray, np.ndarray]:
    """Membership (M, N, D) of each row entity in each direction of each entity, and gaps (M, N)."""
    cache = env._world_states.setdefault((view.name, view.xy[0], view.xy[1], view.theta), {})
    missing = sorted({int(r) for r in rows} - set(cache))
    if missing:
        mem, gap = _world_state_rows(env, missing, view)
        for i, r in enumerate(missing):
            cache[r] = (mem[i], gap[i])
    if not len(rows):
        n = len(env.entities)
        return np.zeros((0, n, len(PAIR_DIRECTIONS))), np.zeros((0, n))
    return np.stack([cache[int(r)][0] for r in rows]), np.stack([cache[int(r)][1] for r in rows])


def _world_state_rows(env: Environment, rows: Sequence[int], view: _View) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the paper's world state: membership (M, N, D) of entities ``rows`` in every direction of each entity."""
    rows_a = np.asarray(rows, dtype=int)
    polys = env.polygons
    k = polys.shape[1]
    # Vertices and centroid of each polygon, as points (the centroid last).
    pts = np.concatenate([polys, env.centroids[:, None, :]], axis=1)  # (N, K+1, 2)
    # Gaps between footprints: vertex-to-polygon both ways.
    d_ab, closest_all, in_ab = _point_polygon(pts[rows_a, :, 0], pts[rows_a, :, 1], polys, closest=True)
    d_ba, _, in_ba = _point_polygon(pts[:, :, 0], pts[:, :, 1], polys[rows_a])  # (N, M, K+1)
    gap = np.minimum(d_ab[..., :k].min(-1), d_ba[..., :k].min(-1).T)
    c = env.centroids[rows_a]
    assert closest_all is not None
    closest = closest_all[:, :, k]
    c_in = in_ab[:, :, k]
    # Does b's centroid lie inside a (b stands on a)?
    b_in_a = in_ba[:, :, k].T
    overlap = c_in | b_in_a | in_ab[..., :k].any(-1)
    gap = np.where(overlap, 0.0, gap)

    n = len(env.entities)
    same = rows_a[:, None] == np.arange(n)[None, :]
    listed = env.support[rows_a][:, None] == np.arange(n)[None, :]
    level = np.abs(env.z_bottom[rows_a][:, None] - env.z_top[None, :]) < ON_TOLERANCE_M
    under_top = (env.z_bottom[rows_a][:, None] < env.z_top[None, :]) & (
        env.z_top[rows_a][:, None] > env.z_bottom[None, :]
    )
    container = env.container[None, :]
    on = ~container & (listed | (c_in & level))
    in_ = container & (listed | (c_in & under_top))
    supported = on | in_
    # The reverse: a carries b.
    carries = (env.support[None, :] == rows_a[:, None]) | (
        b_in_a & (np.abs(env.z_top[rows_a][:, None] - env.z_bottom[None, :]) < ON_TOLERANCE_M)
    )
    detached = ~(same | overlap | supported | carries)

    v1 = c[:, None, :] - env.centroids[None, :, :]
    v2 = c[:, None, :] - closest
    n1 = np.linalg.norm(v1, axis=-1, keepdims=True)
    n2 = np.linalg.norm(v2, axis=-1, keepdims=True)
    v = v1 / np.maximum(n1, 1e-9) + v2 / np.maximum(n2, 1e-9)
    angle = np.arctan2(v[..., 1], v[..., 0])  # (M, N)
    los, front = _frame_axes(env, view)
    axes = {
        "left": los + np.pi / 2,
        "right": los - np.pi / 2,
        "front": front,
        "behind": front + np.pi,
    }
    reach = _ramp(gap, PROJECTIVE_FULL_M, PROJECTIVE_ZERO_M) * detached
    out = np.zeros((len(rows_a), n, len(PAIR_DIRECTIONS)))
    out[..., _D["on"]] = on & ~same
    out[..., _D["in"]] = in_ & ~same
    for name, axis in axes.items():
        cos = np.cos(angle - axis[None, :])
        out[..., _D[name]] = np.maximum(cos, 0.0) ** 2 * reach
    close = _ramp(gap, NEXT_TO_FULL_M, NEXT_TO_ZERO_M) * detached
    blocked = np.where(_blocked(env, rows_a, close > 0), NEXT_TO_BLOCKED, 1.0)
    out[..., _D["next_to"]] = close * blocked
    out[..., _D["near"]] = _ramp(gap, NEAR_FULL_M, NEAR_ZERO_M) * detached
    # Sides of the support: the offset from its centre along an axis, over its half extent.
    offset = c[:, None, :] - env.centroids[None, :, :]  # (M, N, 2)
    for name, axis in zip(PARTS, (axes["left"], axes["right"], axes["front"], axes["behind"]), strict=True):
        ux, uy = np.cos(axis), np.sin(axis)  # (N,)
        proj = env.polygons[..., 0] * ux[:, None] + env.polygons[..., 1] * uy[:, None]  # (N, K)
        half = (proj.max(axis=1) - proj.min(axis=1)) / 2
        t = (offset[..., 0] * ux[None, :] + offset[..., 1] * uy[None, :]) / np.maximum(half[None, :], 1e-9)
        big = (2 * half >= PART_MIN_EXTENT_M)[None, :]
        out[..., _D[name]] = np.clip(t / 0.6, 0.0, 1.0) * supported * big * ~same
    return out, gap


def _blocked(env: Environment, rows_a: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """(M, N): whether a movable object stands between row entity a and entity b.

    "Next to" means adjacent: nothing in between. Only the pairs flagged in
    ``pairs`` (M, N) are looked at.
    """
    out = np.zeros(pairs.shape, dtype=bool)
    movers = np.nonzero(~env.fixed)[0]
    ia, ib = np.nonzero(pairs)
    if len(movers) == 0 or len(ia) == 0:
        return out
    a_idx = rows_a[ia]
    cx, cy = env.centroids[:, 0], env.centroids[:, 1]
    ax, ay = cx[a_idx][:, None], cy[a_idx][:, None]  # (P, 1)
    sx, sy = cx[ib][:, None] - ax, cy[ib][:, None] - ay
    wx, wy = cx[movers][None, :] - ax, cy[movers][None, :] - ay  # (P, O)
    length2 = np.maximum(sx * sx + sy * sy, 1e-12)
    u = (wx * sx + wy * sy) / length2
    h = np.abs(sx * wy - sy * wx) / np.sqrt(length2)
    radius = np.sqrt(env.areas[movers]) / 2
    inner = (u > 0.05) & (u < 0.95) & (h < radius[None, :] + 0.02)
    inner &= (movers[None, :] != a_idx[:, None]) & (movers[None, :] != ib[:, None])
    out[ia, ib] = inner.any(-1)
    return out


def _between(
    env: Environment, rows: Sequence[int], pairs: np.ndarray, *, lenient: bool = False
) -> np.ndarray:
    """Membership (M, P) of each row entity in 'between' for reference pairs (P, 2).

    ``lenient`` widens the region: a distractor is only ruled out when it is
    clearly not between.
    """
    if len(pairs) == 0:
        return np.zeros((len(rows), 0))
    c = env.centroids[np.asarray(rows, dtype=int)][:, None, :]
    p1 = env.centroids[pairs[:, 0]][None]
    p2 = env.centroids[pairs[:, 1]][None]
    seg = p2 - p1
    length = np.linalg.norm(seg, axis=-1)
    u = ((c - p1) * seg).sum(-1) / np.maximum(length**2, 1e-12)
    h = np.abs(seg[..., 0] * (c[..., 1] - p1[..., 1]) - seg[..., 1] * (c[..., 0] - p1[..., 0])) / np.maximum(
        length, 1e-9
    )
    if lenient:
        along = np.clip(np.minimum(u, 1 - u) / 0.03, 0.0, 1.0)
        across = np.clip(1.0 - h / (0.5 * length + 0.2), 0.0, 1.0)
    else:
        along = np.clip(np.minimum(u, 1 - u) / 0.15, 0.0, 1.0)
        across = np.clip(1.0 - h / (0.25 * length + 0.1), 0.0, 1.0)
    span = (length > 0.3) & (length < 3.0)
    return along * across * span


def _view(env: Environment, viewpoint: str, robot_pose: Any, listener_pose: Any) -> _View:
    if viewpoint not in ("listener", "robot"):
        raise QueryError(f"viewpoint must be 'listener' or 'robot', got {viewpoint!r}")
    if viewpoint == "robot":
        if robot_pose is None:
            raise QueryError(
                "the robot's viewpoint needs the robot's base pose (x, y, theta); none was given"
            )
        x, y, th = (float(v) for v in robot_pose)
        return _View("robot", (x, y), th)
    if listener_pose is None:
        x, y, th = env.listener_pose
        return _View("listener", (x, y), th)
    values = [float(v) for v in listener_pose]
    if len(values) not in (2, 3):
        raise QueryError(f"listener_pose must be (x, y) or (x, y, theta), got {listener_pose!r}")
    return _View("listener", (values[0], values[1]), values[2] if len(values) == 3 else math.pi / 2)


def _frame_of(env: Environment, ref: int, direction: str, view: _View) -> str:
    if direction in ("front", "behind", "front_side", "back_side") and not np.isnan(env.fronts[ref]):
        return "intrinsic"
    if direction in PROJECTIVE or direction in PARTS:
        return view.name
    return ""


def relations(
    env: Environment,
    *,
    viewpoint: Viewpoint = "listener",
    robot_pose: tuple[float, float, float] | None = None,
    listener_pose: tuple[float, ...] | None = None,
) -> list[Relation]:
    """The world state: the relation of every ordered pair of entities."""
    view = _view(env, viewpoint, robot_pose, listener_pose)
    n = len(env.entities)
    if n == 0:
        return []
    mem, gap = _memberships(env, range(n), view)
    centre = np.linalg.norm(env.centroids[:, None] - env.centroids[None], axis=-1)
    out = []
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            out.append(
                Relation(
                    target=env.entities[a].name,
                    reference=env.entities[b].name,
                    directions={d: float(mem[a, b, i]) for i, d in enumerate(PAIR_DIRECTIONS)},
                    frames={d: _frame_of(env, b, d, view) for d in (*PROJECTIVE, *PARTS)},
                    distance_m=float(gap[a, b]),
                    center_distance_m=float(centre[a, b]),
                )
            )
    return out


# --------------------------------------------------------------------------- content selection


@dataclass(frozen=True)
class RDTNode:
    """One reference-direction-target node: ``target`` is ``direction`` of ``reference``."""

    reference: str
    direction: str
    target: str
    #: What the listener hears for the reference and the target ("the sink").
    reference_noun: str
    target_noun: str
    #: "listener", "robot", "intrinsic" for projective directions, "" otherwise.
    frame: str
    #: Gap between target and reference footprints, metres.
    distance_m: float
    #: Membership of the target in this node, [0, 1].
    probability: float
    #: Second reference (only for "between").
    reference2: str = ""
    reference2_noun: str = ""
    #: -1 when the node locates the described object; i when it pins down the
    #: reference of node i (a nested chain: "the cup on the stove").
    describes: int = -1


@dataclass(frozen=True)
class Description:
    """A spatial description: the sentence, its RDT chain and how sure it is."""

    text: str
    #: The location phrase alone ("on the sink, to the left of the stove"), for
    #: sentences of others ("I put down the cup " + location).
    location: str
    chain: tuple[RDTNode, ...]
    target: str
    #: Whether no other entity of the target's kind fits the chain.
    unambiguous: bool
    viewpoint: str
    #: Nouns of the other entities a listener could have taken for the target.
    distractors: tuple[str, ...] = field(default=())


@dataclass(frozen=True)
class _Candidate:
    ref: int
    direction: str
    membership: float
    ref2: int = -1
    #: Nested node pinning the reference down, or None when its noun is unique.
    nested: tuple[int, str, float] | None = None
    #: The reference is the one other entity of the target's noun ("the other cup").
    other: bool = False

    @property
    def cost(self) -> int:
        return 1 + (self.nested is not None)


def _the_other(env: Environment, target: int, rows: list[int]) -> int | None:
    """The entity "the other <kind>" means: the only other one, or the only other one on the same support."""
    mates = rows[1:]
    if len(mates) == 1:
        return mates[0]
    support = env.support[target]
    if support < 0:
        return None
    beside = [j for j in mates if env.support[j] == support]
    return beside[0] if len(beside) == 1 else None


def _identify(
    env: Environment, ref: int, *, avoid: set[int], view: _View, tpl: SpatialTemplates
) -> tuple[int, str, float] | None:
    """A single node (reference, direction, membership) that tells ``ref`` from its noun-mates."""
    mates = env.same_noun(ref)
    if not mates:
        return None
    rows = [ref, *mates]
    mem, _ = _memberships(env, rows, view)
    m = mem[0]  # (N, D)
    others = mem[1:]  # (mates, N, D)
    ok = (m >= CANDIDATE_MIN) & ((others < EXCLUDE_MAX) & (others <= RATIO_MAX * m[None])).all(0)
    ok[list(avoid | {ref})] = False
    ok[env.noun_shared] = False
    if not ok.any():
        return None
    prior = np.array([tpl.prior[d] for d in PAIR_DIRECTIONS])
    score = np.where(ok, m * env.salience[:, None] * prior[None, :], -1.0)
    j, k = np.unravel_index(int(np.argmax(score)), score.shape)
    return int(j), PAIR_DIRECTIONS[int(k)], float(m[j, k])


def _candidates(
    env: Environment, target: int, rows: list[int], view: _View, tpl: SpatialTemplates, *, nested: bool
) -> tuple[list[_Candidate], np.ndarray, np.ndarray]:
    """Candidate nodes for ``target``, their memberships for ``rows`` (target first), their p.

    With ``nested``, references whose noun is shared get a nested node that
    pins them down (near ones only); without, they are left out.
    """
    mem, gap = _memberships(env, rows, view)
    n = len(env.entities)
    carried = {j for j in range(n) if env.support[j] == target}
    target_noun = env.entities[target].noun
    usable = [
        j
        for j in range(n)
        if j != target
        and j not in carried
        and env.entities[j].noun != target_noun
        and gap[0, j] < PROJECTIVE_ZERO_M
    ]
    cands: list[_Candidate] = []
    columns: list[np.ndarray] = []
    other = _the_other(env, target, rows)
    if other is not None and other not in carried:
        # "The other cup": the one other of its kind (on the same support). For that
        # one, "the other cup" is the target: only relations that are not symmetric help.
        back, _ = _memberships(env, [other], view)
        k_other = rows.index(other)
        for d in PAIR_DIRECTIONS:
            m = float(mem[0, other, _D[d]])
            if m >= CANDIDATE_MIN and d not in SUPPORT:
                column = mem[:, other, _D[d]].copy()
                column[k_other] = back[0, target, _D[d]]
                cands.append(_Candidate(other, d, m, other=True))
                columns.append(column)
    nested_cache: dict[int, tuple[int, str, float] | None] = {}

    def nested_for(j: int) -> tuple[bool, tuple[int, str, float] | None]:
        if not env.noun_shared[j]:
            return True, None
        if not nested or gap[0, j] > PROJECTIVE_ZERO_M:
            return False, None
        if j not in nested_cache:
            nested_cache[j] = _identify(env, j, avoid={target, *carried}, view=view, tpl=tpl)
        return nested_cache[j] is not None, nested_cache[j]

    usable_mask = np.zeros(n, dtype=bool)
    usable_mask[usable] = True
    hits = np.argwhere((mem[0] >= CANDIDATE_MIN) & usable_mask[:, None])
    if nested:
        # One batch for every row the nested identifications will read.
        shared = {j for j, _ in hits.tolist() if env.noun_shared[j] and gap[0, j] <= PROJECTIVE_ZERO_M}
        _memberships(env, sorted({r for j in shared for r in (j, *env.same_noun(j))}), view)
    for j, k in hits.tolist():
        ok, pin = nested_for(j)
        if ok:
            cands.append(_Candidate(j, PAIR_DIRECTIONS[k], float(mem[0, j, k]), nested=pin))
            columns.append(mem[:, j, k])
    # "between": pairs of unique, fixed-or-near references around the target.
    unique_near = [j for j in usable if not env.noun_shared[j] and gap[0, j] < 1.5]
    pairs = np.array(list(itertools.combinations(unique_near, 2)), dtype=int).reshape(-1, 2)
    if len(pairs):
        bet = _between(env, rows, pairs)
        bet[1:] = _between(env, rows[1:], pairs, lenient=True)
        for q in np.nonzero(bet[0] >= CANDIDATE_MIN)[0]:
            j1, j2 = (int(v) for v in pairs[q])
            if mem[0, j1, _D["on"]] or mem[0, j2, _D["on"]] or mem[0, j1, _D["in"]] or mem[0, j2, _D["in"]]:
                continue
            cands.append(_Candidate(j1, "between", float(bet[0, q]), ref2=j2))
            columns.append(bet[:, q])
    matrix = np.array(columns).reshape(len(cands), len(rows))
    sal = np.array(
        [
            env.salience[c.ref] if c.ref2 < 0 else 0.5 * (env.salience[c.ref] + env.salience[c.ref2])
            for c in cands
        ]
    )
    prior = np.array([tpl.prior[c.direction] for c in cands])
    p = matrix[:, 0] * sal * prior if len(cands) else np.zeros(0)
    return cands, matrix, p


def _combinations(pool: np.ndarray, r: int) -> np.ndarray:
    if r == 0:
        return np.zeros((1, 0), dtype=int)
    if len(pool) < r:
        return np.zeros((0, r), dtype=int)
    picks = np.array(list(itertools.combinations(range(len(pool)), r)), dtype=int).reshape(-1, r)
    return pool[picks]


def _landmark(env: Environment, cands: list[_Candidate], support: int, p: np.ndarray) -> int | None:
    """The best projective or next-to relation to an object on the same support, if one is clear."""
    best: int | None = None
    for i, c in enumerate(cands):
        if c.direction not in (*PROJECTIVE, "next_to") or c.nested is not None or c.other or c.ref2 >= 0:
            continue
        if env.fixed[c.ref] or env.support[c.ref] != cands[support].ref or c.membership < 0.7:
            continue
        if best is None or p[i] > p[best]:
            best = i
    return best


def _far_candidate(
    env: Environment, target: int, rows: list[int], view: _View
) -> tuple[list[_Candidate], np.ndarray, np.ndarray]:
    """Nothing is near: the side of the nearest facility it is on, however far ("in front of the fridge")."""
    fixed = np.nonzero(env.fixed)[0]
    if not len(fixed):
        raise QueryError(f"the scene has no facility to say where {env.entities[target].label} is")
    _, gap = _memberships(env, rows, view)
    j = int(fixed[np.argmin(gap[0, fixed])])
    los, front = _frame_axes(env, view)
    axes = {
        "left": los[j] + np.pi / 2,
        "right": los[j] - np.pi / 2,
        "front": front[j],
        "behind": front[j] + np.pi,
    }
    v = env.centroids[rows] - env.centroids[j]
    angle = np.arctan2(v[:, 1], v[:, 0])
    m = {d: np.maximum(np.cos(angle - a), 0.0) ** 2 for d, a in axes.items()}
    d = max(m, key=lambda k: m[k][0])
    return [_Candidate(j, d, float(m[d][0]))], m[d][None, :], np.array([float(m[d][0])])


def _select(
    cands: list[_Candidate], matrix: np.ndarray, p: np.ndarray, tpl: SpatialTemplates
) -> tuple[tuple[int, ...], bool]:
    """The shortest unambiguous combination of candidates with the best objective.

    A combination names the target's support (on/in) whenever it has one, as
    people do (Table I of the paper; ALFRED's "on the counter"); every other
    node must help rule out a distractor or the combination is not shortest.
    """
    if not cands:
        return (), False
    dir_index = {d: i for i, d in enumerate(DIRECTIONS)}
    dirs = np.array([dir_index[c.direction] for c in cands])
    cost = np.array([c.cost for c in cands])
    is_support = np.array([c.direction in SUPPORT for c in cands])
    k_total = len(cands)
    order = np.argsort(-p, kind="stable")
    supports = order[is_support[order]][:3]
    others = order[~is_support[order]]
    anchors = [np.array([s], dtype=int) for s in supports] if len(supports) else [np.zeros(0, dtype=int)]
    fallback: tuple[float, tuple[int, ...]] | None = None
    for length in range(1, max(1, tpl.max_nodes) + 1):
        best: tuple[float, tuple[int, ...]] | None = None
        for anchor in anchors:
            budget = length - int(cost[anchor].sum())
            if budget < 0:
                continue
            for r in range(0, budget + 1):
                pool = others if r <= 1 else others[:24]
                combos = _combinations(pool, r)
                if not len(combos) or (r == 0 and len(anchor) == 0):
                    continue
                idx = np.concatenate([np.broadcast_to(anchor, (len(combos), len(anchor))), combos], axis=1)
                idx = idx[cost[idx].sum(axis=1) == length]
                if not len(idx):
                    continue
                rows = matrix[idx]  # (C, r, R)
                score = rows.prod(axis=1)  # (C, R)
                s_target = score[:, 0]
                if matrix.shape[1] > 1:
                    excluded = rows[:, :, 1:].min(axis=1) < EXCLUDE_MAX
                    clear = (score[:, 1:] <= RATIO_MAX * s_target[:, None]) & excluded
                    unambiguous = clear.all(axis=1)
                    margin = (s_target[:, None] - score[:, 1:]).min(axis=1)
                else:
                    unambiguous = np.ones(len(idx), dtype=bool)
                    margin = s_target
                pk = p[idx]
                objective = pk.mean(axis=1) - tpl.alpha * length / k_total
                for a, b in itertools.combinations(range(idx.shape[1]), 2):
                    objective = objective + tpl.pair[dirs[idx[:, a]], dirs[idx[:, b]]] * pk[:, a] * pk[:, b]
                if unambiguous.any():
                    i = int(np.argmax(np.where(unambiguous, objective, -np.inf)))
                    if best is None or objective[i] > best[0]:
                        best = (float(objective[i]), tuple(int(v) for v in idx[i]))
                j = int(np.argmax(margin))
                if fallback is None or margin[j] > fallback[0]:
                    fallback = (float(margin[j]), tuple(int(v) for v in idx[j]))
        if best is not None:
            return best[1], True
    return (fallback[1] if fallback else (int(order[0]),)), False


def _order(cands: list[_Candidate], chosen: tuple[int, ...], p: np.ndarray) -> list[int]:
    """Support node first, then by falling probability, as people order them."""
    return sorted(chosen, key=lambda i: (cands[i].direction not in SUPPORT, -p[i]))


def _chain(
    env: Environment,
    target: int,
    cands: list[_Candidate],
    chosen: list[int],
    matrix_row0: np.ndarray,
    view: _View,
    tpl: SpatialTemplates,
) -> tuple[RDTNode, ...]:
    nodes: list[RDTNode] = []
    t_ent = env.entities[target]
    nested_nodes: list[tuple[int, tuple[int, str, float]]] = []
    for i in chosen:
        c = cands[i]
        ref = env.entities[c.ref]
        ref2 = env.entities[c.ref2] if c.ref2 >= 0 else None
        nodes.append(
            RDTNode(
                reference=ref.name,
                direction=c.direction,
                target=t_ent.name,
                reference_noun=(
                    tpl.render(tpl.sentence["other"], "[sentence].other", kind=t_ent.kind)
                    if c.other
                    else ref.noun
                ),
                target_noun=t_ent.noun,
                frame=_frame_of(env, c.ref, c.direction, view),
                distance_m=_gap(env, target, c.ref, view),
                probability=float(matrix_row0[i]),
                reference2=ref2.name if ref2 else "",
                reference2_noun=ref2.noun if ref2 else "",
            )
        )
        if c.nested is not None:
            nested_nodes.append((len(nodes) - 1, c.nested))
    for parent, (j, d, m) in nested_nodes:
        ref_ent = env.entities[env.index[nodes[parent].reference]]
        inner = env.entities[j]
        nodes.append(
            RDTNode(
                reference=inner.name,
                direction=d,
                target=ref_ent.name,
                reference_noun=inner.noun,
                target_noun=ref_ent.noun,
                frame=_frame_of(env, j, d, view),
                distance_m=_gap(env, ref_ent.id, j, view),
                probability=m,
                describes=parent,
            )
        )
    return tuple(nodes)


def _gap(env: Environment, a: int, b: int, view: _View) -> float:
    return float(_memberships(env, [a], view)[1][0, b])


# --------------------------------------------------------------------------- surface realization


def realize(
    chain: Sequence[RDTNode], *, target_label: str, templates: SpatialTemplates | None = None
) -> tuple[str, str]:
    """Turn an RDT chain into (sentence, location phrase) through the templates."""
    tpl = templates or load_spatial_templates()
    if not chain:
        raise TemplateError("an RDT chain needs at least one node")

    def phrase(i: int) -> str:
        node = chain[i]
        ref = node.reference_noun + "".join(" " + p for p in phrases(i))
        if node.direction not in tpl.direction:
            raise TemplateError(f"{tpl.path}: no template for direction {node.direction!r}")
        text = tpl.render(
            tpl.direction[node.direction],
            f"[direction].{node.direction}",
            ref=ref,
            ref2=node.reference2_noun,
            distance_m=node.distance_m,
        )
        if node.direction in PROJECTIVE or node.direction in PARTS:
            text += tpl.frame.get(node.frame, "")
        return text

    def said_by_a_side(i: int) -> bool:
        """A support phrase goes without saying when a side of the same support is named."""
        node = chain[i]
        return node.direction in SUPPORT and any(
            n.direction in PARTS and n.reference == node.reference and n.describes == node.describes
            for n in chain
        )

    def phrases(slot: int) -> list[str]:
        return [phrase(i) for i, n in enumerate(chain) if n.describes == slot and not said_by_a_side(i)]

    location = tpl.join.join(phrases(-1))
    sentence = tpl.render(tpl.sentence["where"], "[sentence].where", target=target_label, location=location)
    return _capitalize(sentence), location


def _capitalize(text: str) -> str:
    return text[:1].upper() + text[1:]


# --------------------------------------------------------------------------- API


def describe_location(
    kitchen: Kitchen,
    object_states_at_t: Mapping[str, ObjectState] | Iterable[ObjectState],
    target: str,
    *,
    viewpoint: Viewpoint = "listener",
    robot_pose: tuple[float, float, float] | None = None,
    listener_pose: tuple[float, ...] | None = None,
    templates: SpatialTemplates | None = None,
    landmark: bool = False,
) -> Description:
    """Describe where object ``target`` is, in the fewest RDT nodes that pin it down.

    Args:
        kitchen: the scene (facilities and object shapes).
        object_states_at_t: every object at the time asked (by name, or a list).
        target: the object's name.
        viewpoint: whose left and right: the listener's or the robot's.
        robot_pose: (x, y, theta) of the robot's base; needed for ``viewpoint="robot"``.
        listener_pose: (x, y[, theta]) of the listener; default :func:`default_listener_pose`.
        templates: surface templates (default English).
        landmark: when the support alone is enough, still add the best relation
            to a nearby object, as people often do ("on the control table, to
            the right of the cereal"; ALFRED's "to the left of the glove").

    Raises:
        UnknownNameError: ``target`` is not among the objects given.
        QueryError: a robot viewpoint without a robot pose, or a bad viewpoint.
    """
    tpl = templates or load_spatial_templates()
    states = _latest_states(object_states_at_t)
    if target not in states:
        raise UnknownNameError("object", target, sorted(states))
    env = environment_model(kitchen, states, templates=tpl)
    return _describe(env, env.index[target], viewpoint, robot_pose, listener_pose, tpl, landmark=landmark)


def _describe(
    env: Environment,
    target: int,
    viewpoint: str,
    robot_pose: Any,
    listener_pose: Any,
    tpl: SpatialTemplates,
    *,
    landmark: bool = False,
) -> Description:
    view = _view(env, viewpoint, robot_pose, listener_pose)
    t_ent = env.entities[target]
    if t_ent.held_by:
        node = RDTNode(
            reference=f"{t_ent.held_by}_hand",
            direction="in",
            target=t_ent.name,
            reference_noun=f"my {t_ent.held_by} hand",
            target_noun=t_ent.noun,
            frame="",
            distance_m=0.0,
            probability=1.0,
        )
        text = tpl.render(tpl.sentence["held"], "[sentence].held", target=t_ent.label, hand=t_ent.held_by)
        location = tpl.render(
            tpl.direction["in"], "[direction].in", ref=node.reference_noun, ref2="", distance_m=0.0
        )
        return Description(_capitalize(text), location, (node,), t_ent.name, True, view.name)
    mates = [j for j in env.same_noun(target) if not env.entities[j].held_by]
    rows = [target, *mates]
    cands, matrix, p = _candidates(env, target, rows, view, tpl, nested=False)
    chosen, unambiguous = _select(cands, matrix, p, tpl)
    # A nested node costs two: it can only help when the plain chain is long or ambiguous.
    if env.noun_shared.any() and (not unambiguous or sum(cands[i].cost for i in chosen) > 2):
        cands2, matrix2, p2 = _candidates(env, target, rows, view, tpl, nested=True)
        chosen2, unambiguous2 = _select(cands2, matrix2, p2, tpl)
        if unambiguous2 or not unambiguous:
            cands, matrix, p, chosen, unambiguous = cands2, matrix2, p2, chosen2, unambiguous2
    if not cands:
        cands, matrix, p = _far_candidate(env, target, rows, view)
        chosen, unambiguous = (0,), len(rows) == 1
    if landmark and len(chosen) == 1 and cands[chosen[0]].direction in SUPPORT:
        extra = _landmark(env, cands, chosen[0], p)
        if extra is not None:
            chosen = (*chosen, extra)
    ordered = _order(cands, chosen, p)
    chain = _chain(env, target, cands, ordered, matrix[:, 0], view, tpl)
    text, location = realize(chain, target_label=t_ent.label, templates=tpl)
    return Description(
        text=text,
        location=location,
        chain=chain,
        target=t_ent.name,
        unambiguous=unambiguous,
        viewpoint=view.name,
        distractors=tuple(env.entities[j].name for j in mates),
    )


class _ObjectMemory(Protocol):
    def object_states(
        self,
        name: str | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
    ) -> Sequence[ObjectState]: ...

    def object_names(self) -> Sequence[str]: ...


def objects_at(
    memory: _ObjectMemory, t: float | None, episode_id: str | None = None
) -> dict[str, ObjectState]:
    """The latest state of every object at time ``t`` (epoch s; None: the latest known)."""
    states = memory.object_states(t_to=t, episode_id=episode_id)
    return _latest_states(states)


def _episode_field(episode: Any, key: str) -> Any:
    if isinstance(episode, Mapping):
        return episode.get(key)
    meta = getattr(episode, "meta", None)
    if meta is not None and hasattr(meta, key):
        return getattr(meta, key)
    return getattr(episode, key, None)


def _episode_of(memory: Any, object_name: str, at: float | None) -> str | None:
    """The episode holding the object's latest state up to ``at`` (else its first), when episodes say their times."""
    seen = memory.object_states(name=object_name, t_to=at) or memory.object_states(name=object_name)
    if not seen or not hasattr(memory, "episodes"):
        return None
    t = seen[-1].t if seen[-1].t <= (math.inf if at is None else at) else seen[0].t
    for e in memory.episodes():
        t0, t1 = _episode_field(e, "t_start"), _episode_field(e, "t_stop")
        if t0 is not None and t1 is not None and t0 - 1e-6 <= t <= t1 + 1e-6:
            return str(_episode_field(e, "episode_id"))
    return None


def _kitchen_of(memory: Any, episode_id: str | None, at: float | None) -> Kitchen:
    """The kitchen of the episode asked about (or running at ``at``, or the latest one)."""
    episodes = list(memory.episodes()) if hasattr(memory, "episodes") else []
    if episode_id is not None:
        episodes = [e for e in episodes if _episode_field(e, "episode_id") == episode_id] or episodes
    if at is not None:
        started = [e for e in episodes if (_episode_field(e, "t_start") or -math.inf) <= at]
        episodes = started or episodes
    maps = [m for m in (_episode_field(e, "map") for e in reversed(episodes)) if m]
    return load_kitchen(str(maps[0]) if maps else "armar3")


def where(
    memory: Any,
    object_name: str,
    *,
    at: float | None = None,
    viewpoint: Viewpoint = "listener",
    episode_id: str | None = None,
    kitchen: Kitchen | None = None,
    robot_pose: tuple[float, float, float] | None = None,
    listener_pose: tuple[float, ...] | None = None,
    landmark: bool = False,
) -> Description:
    """Where is (or was, at time ``at``) ``object_name``, from the episodic memory.

    Without ``episode_id`` the episode is the one of the object's latest state
    up to ``at`` (a lifelong memory holds episodes in several kitchens: an
    object is described among the things of its own kitchen, where it was
    last seen). Objects the memory has no state for before ``at`` are where
    the kitchen's dynamic objects map first puts them.

    Raises:
        UnknownNameError: the memory and the kitchen know no such object (lists the known ones).
    """
    known = set(memory.object_names())
    if episode_id is None and object_name in known:
        episode_id = _episode_of(memory, object_name, at)
    kitchen = kitchen or _kitchen_of(memory, episode_id, at)
    if object_name not in known and object_name not in kitchen.objects:
        raise UnknownNameError("object", object_name, sorted(known | set(kitchen.objects)))
    states = objects_at(memory, at, episode_id)
    for name, spec in kitchen.objects.items():
        if name not in states:
            states[name] = ObjectState(
                t=float("-inf"),
                name=name,
                position=spec.position,
                facility=spec.facility,
                characteristic=spec.characteristic,
                kind=spec.kind,
            )
    if object_name not in states:
        first = memory.object_states(name=object_name, episode_id=episode_id)
        when = f"; it is first seen at t={first[0].t:.3f}" if first else ""
        raise QueryError(f"no state of object {object_name!r} at or before t={at}{when}")
    if viewpoint == "robot" and robot_pose is None:
        robot_pose = _robot_pose(memory, at, episode_id)
        if robot_pose is None:
            raise QueryError(
                f"the memory has no base move (platform record) up to t={at}, so the robot's viewpoint is unknown"
            )
    return describe_location(
        kitchen,
        states,
        object_name,
        viewpoint=viewpoint,
        robot_pose=robot_pose,
        listener_pose=listener_pose,
        landmark=landmark,
    )


def _robot_pose(memory: Any, at: float | None, episode_id: str | None) -> tuple[float, float, float] | None:
    """The robot's base pose at ``at`` from the memory's platform records (None when it has none)."""
    query = getattr(memory, "query", None)
    if query is None:
        return None
    moves = [
        r for r in query(t_to=at, episode_id=episode_id, types=("platform",)) if at is None or r.t_start <= at
    ]
    if not moves:
        return None
    last = max(moves, key=lambda r: r.t_start)
    if at is not None and at < last.t_stop and last.t_stop > last.t_start:
        f = (at - last.t_start) / (last.t_stop - last.t_start)
        (x0, y0, a0), (x1, y1, a1) = last.pose_start, last.pose_stop
        da = math.atan2(math.sin(a1 - a0), math.cos(a1 - a0))
        return (x0 + f * (x1 - x0), y0 + f * (y1 - y0), a0 + f * da)
    x, y, a = last.pose_stop
    return (float(x), float(y), float(a))
