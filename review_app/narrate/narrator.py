"""The narrator: records (or a memory query) to narrated segments at levels (E, A, S).

The narration paper, section IV.B and Algorithm 1. Semantic level E picks what
is told: 1 the task (inferred from the executed actions by the rules in
``data/task_rules.toml``), 2 the executed plan (one sentence per action), 3 the
primitive actions (platform moves, TCP moves, grasps and releases). At E = 3,
abstraction A picks how places are told (1 world coordinates, 2 nearest
landmarks, 3 moving tendency and rough region) and specificity S how much
(1 execution time only; 2 adds distance, speed, hand and the base's turn;
3 adds the base's facing direction at start and stop and object
characteristics). Consecutive similar primitives are aggregated at S <= 2.

The pipeline, one module per step: the levels and the query (:mod:`.levels`),
fusion with the maps (:mod:`.fusion`), content selection (:mod:`.content`;
task rules at E = 1, :mod:`.tasks`), aggregation (:mod:`.aggregate`), and
rendering through one language's templates (:mod:`.language`) into
:class:`~.levels.Segment` s, here.
"""

from __future__ import annotations

import gc
import threading
import time
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from review_app.errors import QueryError, UnknownNameError
from review_app.memory import ActionRecord, GraspRecord, MemoryReader, Record
from review_app.world import NO_MAP, Kitchen, ObjectMap, load_kitchen, no_map

from . import language as _languages
from .aggregate import _aggregate
from .content import (
    _action_items,
    _action_steps,
    _derived_steps,
    _ground_moves,
    _Holding,
    _Item,
    _primitive_items,
)
from .fusion import FusionConfig
from .idle import idle_items
from .language import _SLOTS_BY_FOLDER, _Language, _language, _tree_stamp, kitchen_names
from .levels import PRIMITIVE_TYPES, Levels, NarrationQuery, Segment
from .tasks import _rules, _task_items

__all__ = [
    "narrate_query",
    "narrate_records",
]

_KITCHEN_CACHE: dict[tuple[str, str], tuple[float, float, Kitchen]] = {}


def _kitchen(name: str, maps_dir: Path | None) -> Kitchen:
    """``load_kitchen`` with a cache that notices edited map and scene files."""
    key = (name, str(maps_dir))
    now = time.monotonic()
    hit = _KITCHEN_CACHE.get(key)
    if hit is not None and now - hit[1] < _languages.RELOAD_CHECK_S:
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


def _render(items: Sequence[_Item], lang: _Language, kitchen: Kitchen) -> list[Segment]:
    segments = []
    containers = frozenset(n for n, f in kitchen.facilities.items() if f.container)
    with_room: dict[frozenset[str], frozenset[str]] = {}
    room = kitchen.room
    with kitchen_names(kitchen.names, containers=containers):  # the kitchen's own names win
        for it in items:
            declared = it.slots or _SLOTS_BY_FOLDER[it.folder]
            slots = with_room.get(declared)
            if slots is None:
                slots = with_room[declared] = declared | {"room"}
            values = {**it.values, "room": room}  # the kind of room, from the scene
            text = lang.render(it.template, slots, values)
            if not text:
                continue
            segments.append(Segment(text, float(it.t_start), float(it.t_stop), tuple(it.ids), it.highlight()))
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
    if kitchen.name == NO_MAP and levels.abstraction == 2:
        # No map, no landmarks: the nearest landmarks (A = 2) are the coordinates (A = 1). The other
        # levels stand: A = 3 tells moving tendencies (no regions), E <= 2 its steps (no places).
        levels = Levels(levels.semantic, 1, levels.specificity)
    language = _language(lang, templates_dir)
    cfg = config or FusionConfig()
    states = list(object_states or ())
    objmap = ObjectMap(kitchen, states)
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
        items = _primitive_items(primitives, kitchen, levels, objmap, cfg)
        return _render(_aggregate(items) if levels.specificity <= 2 else items, language, kitchen)
    # E = 3 over a plan without sensor records tells the plan: the finest level there is
    steps = _action_steps(actions) if actions else _derived_steps(records, kitchen, objmap, cfg)
    if actions:
        _ground_moves(steps, primitives, kitchen)
    if levels.semantic >= 2:
        holding = _Holding(kitchen, states)
        return _render(_action_items(steps, levels, objmap, language, kitchen, holding), language, kitchen)
    items = _task_items(steps, levels, objmap, language, _rules(rules_path))
    if names:
        items = [it for it in items if names & set(it.objects)]
    return _render(items, language, kitchen)


# ---------------------------------------------------------------------------- Algorithm 1 over the memory

_PAUSE_LOCK = threading.Lock()
_pauses = 0  # narrations under way with the collector paused (threads)
_resume = False  # whether the collector was on when the first of them began


@contextmanager
def _collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector while a narration runs (as ``timeit`` does).

    A busy day makes some 300,000 small objects that live until the narration
    returns (records, steps, slot values, segments) and no reference cycles;
    with the collector on, their number sets off about ten full collections of
    the whole heap, a third of the time. Reference counting still frees
    everything at once; the collector resumes, as it was, when the last
    narration under way returns (other threads' narrations included).
    """
    global _pauses, _resume
    with _PAUSE_LOCK:
        if _pauses == 0:
            _resume = gc.isenabled()
            gc.disable()
        _pauses += 1
    try:
        yield
    finally:
        with _PAUSE_LOCK:
            _pauses -= 1
            if _pauses == 0 and _resume:
                gc.enable()


def narrate_query(
    memory: MemoryReader,
    query: NarrationQuery,
    *,
    lang: str = "en",
    templates_dir: Path | None = None,
    maps_dir: Path | None = None,
) -> list[Segment]:
    """Algorithm 1: select the records of interest from ``memory``, fuse them with the maps, narrate.

    ``memory`` is a :class:`~review_app.memory.MemoryReader` (``query``, ``episode_meta``,
    ``object_states``, ``object_names``). A window in which an episode was logged but
    holds no record is told as a stay ("I stayed at the sideboard for 16 seconds; I did
    not move my arms"); one with no episode at all, or an object's story with nothing of
    the object in it, raises :class:`QueryError`;
    an unknown object raises :class:`UnknownNameError` listing the known ones.
    """
    with _collector_paused():
        return _narrate_query(memory, query, lang=lang, templates_dir=templates_dir, maps_dir=maps_dir)


def _narrate_query(
    memory: MemoryReader,
    query: NarrationQuery,
    *,
    lang: str,
    templates_dir: Path | None,
    maps_dir: Path | None,
) -> list[Segment]:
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
        # logged but nothing done: say that the robot stayed (an object's story with nothing in it is an error)
        stays = (
            []
            if query.objects
            else idle_items(memory, query, lambda m: _kitchen(m, maps_dir) if m else no_map())
        )
        if not stays:
            raise QueryError(
                f"no records in the queried window ({_describe_window(query)}); nothing to narrate"
            )
        told = _language(lang, templates_dir)
        return [s for kitchen, item in stays for s in _render([item], told, kitchen)]
    by_episode: dict[str, list[Record]] = {}
    for r in records:
        by_episode.setdefault(r.episode_id, []).append(r)
    kitchens: dict[str, Kitchen] = {}
    segments: list[Segment] = []
    for episode_id, recs in by_episode.items():
        meta = memory.episode_meta(episode_id)
        map_name = meta.map
        if map_name not in kitchens:  # no map: nothing to name places by, so coordinates and directions
            kitchens[map_name] = _kitchen(map_name, maps_dir) if map_name else no_map()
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
