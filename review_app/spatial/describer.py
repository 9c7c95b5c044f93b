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

import math
from typing import Any

from review_app.episode import ObjectState
from review_app.errors import QueryError, UnknownNameError
from review_app.memory import MemoryReader, PlatformRecord
from review_app.world import NO_MAP, Kitchen, ObjectMap, latest_states, load_kitchen, no_map

from .environment import Environment, ObjectsAtT, _by_name, environment_model
from .realization import _capitalize, realize
from .relations import _view
from .selection import (
    Description,
    RDTNode,
    _candidates,
    _chain,
    _far_candidate,
    _landmark,
    _order,
    _select,
)
from .templates import SUPPORT, SpatialTemplates, Viewpoint, load_spatial_templates

__all__ = [
    "describe_location",
    "objects_at",
    "where",
]


def describe_location(
    kitchen: Kitchen,
    object_states_at_t: ObjectsAtT,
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
        object_states_at_t: every object at the time asked: by name (states, or the
            instances of :meth:`review_app.world.ObjectMap.at`), or a list of states.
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
    states = _by_name(object_states_at_t)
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


def objects_at(
    memory: MemoryReader, t: float | None, episode_id: str | None = None
) -> dict[str, ObjectState]:
    """The latest state of every object at time ``t`` (epoch s; None: the latest known)."""
    return latest_states(memory.object_states(t_to=t, episode_id=episode_id))


def _episode_of(memory: MemoryReader, object_name: str, at: float | None) -> str | None:
    """The episode holding the object's latest state up to ``at`` (else its first)."""
    seen = memory.object_states(name=object_name, t_to=at) or memory.object_states(name=object_name)
    if not seen:
        return None
    t = seen[-1].t if seen[-1].t <= (math.inf if at is None else at) else seen[0].t
    for e in memory.episodes():
        if e.t_start - 1e-6 <= t <= e.t_stop + 1e-6:
            return e.episode_id
    return None


def _kitchen_of(memory: MemoryReader, episode_id: str | None, at: float | None) -> Kitchen:
    """The kitchen of the episode asked about (or running at ``at``, or the latest one)."""
    episodes = memory.episodes()
    if episode_id is not None:
        episodes = [e for e in episodes if e.episode_id == episode_id] or episodes
    if at is not None:
        started = [e for e in episodes if e.t_start <= at]
        episodes = started or episodes
    if episodes and not max(episodes, key=lambda e: e.t_start).map:
        return no_map()  # the episode asked about names no map: there is no kitchen to tell places by
    maps = [e.map for e in reversed(episodes) if e.map]
    return load_kitchen(maps[0] if maps else "armar3")


def _without_map(
    memory: MemoryReader, object_name: str, *, at: float | None, episode_id: str | None, viewpoint: str
) -> Description:
    """Where ``object_name`` was in an episode without a map: its coordinates if the log has them."""
    episodes = memory.episodes()
    if episode_id is not None:
        episodes = [e for e in episodes if e.episode_id == episode_id] or episodes
    latest = max(episodes, key=lambda e: e.t_start)
    known = set(memory.object_names())
    states = (
        memory.object_states(name=object_name, t_to=at, episode_id=episode_id) if object_name in known else []
    )
    place = f"episode {latest.episode_id}" if episode_id is None else f"episode {episode_id}"
    if not states:
        seen = f"; the objects the memory has seen: {', '.join(sorted(known))}" if known else ""
        raise QueryError(
            f"I have no map of the place of {place} (it names none), and no sighting of {object_name!r} "
            f"there{' up to that time' if at is not None else ''}{seen}"
        )
    x, y, z = states[-1].position
    location = f"at ({x:.2f} m, {y:.2f} m, {z:.2f} m)"
    text = f"I have no map of the place of {place}; the {object_name} was last seen {location}."
    return Description(text, location, (), object_name, True, viewpoint)


def where(
    memory: MemoryReader,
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
    if kitchen.name == NO_MAP:
        return _without_map(memory, object_name, at=at, episode_id=episode_id, viewpoint=viewpoint)
    if object_name not in known and object_name not in kitchen.objects:
        raise UnknownNameError("object", object_name, sorted(known | set(kitchen.objects)))
    seen = memory.object_states(t_to=at, episode_id=episode_id)
    states = ObjectMap(kitchen, seen).at(math.inf if at is None else at)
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


def _robot_pose(
    memory: MemoryReader, at: float | None, episode_id: str | None
) -> tuple[float, float, float] | None:
    """The robot's base pose at ``at`` from the memory's platform records (None when it has none)."""
    moves = [
        r
        for r in memory.query(t_to=at, episode_id=episode_id, types=("platform",))
        if isinstance(r, PlatformRecord) and (at is None or r.t_start <= at)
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
