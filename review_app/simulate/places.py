"""Where things go at a facility: free places on its top, reachable stand lines, its door's handle.

Geometry over the kitchen and the robot's body: whether the base can line a
hand up with a floor point (:func:`_can_line_up`), how many objects a top takes
(:func:`_place_slots`, for the day generator), a random free place for a
put-down (:func:`_free_place`) and how a container's door swings
(:func:`_handle`, :func:`_door_angles`, :func:`_door_point`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from review_app.robot import Robot
from review_app.world import Kitchen

from .body import _planner_for, _Shared, _shared
from .planner import BasePlanner

__all__: list[str] = []

# Base distance to a facility's front face when working there.
_STANDOFF_REACH = 0.39
_STANDOFF_DOOR = 0.80
#: Wanted horizontal distance from the base centre to a target the hand works on.
_REACH_M = 0.70


def _can_line_up(
    planner: BasePlanner,
    shared: _Shared,
    kitchen: Kitchen,
    facility: str,
    xy: np.ndarray,
    depth: float,
    hand: str,
) -> bool:
    """Whether the base could stand with ``hand``'s shoulder in line with floor point ``xy``.

    Keeps put-down places where either hand can pick the object up again
    (not, say, tucked against a wall beside a tall cupboard).
    """
    f = kitchen.facility(facility)
    theta = f.front + math.pi
    normal = np.array([math.cos(f.front), math.sin(f.front)])
    left = np.array([-math.sin(theta), math.cos(theta)])
    standoff = max(_STANDOFF_REACH, _REACH_M - depth)
    ideal = np.asarray(xy) + normal * (depth + standoff) - left * shared.shoulder_y[hand]
    for off in (0.0, 0.05, -0.05, 0.1, -0.1, 0.15, -0.15):  # the arm copes with this much sideways
        base = ideal + left * off
        pose = (float(base[0]), float(base[1]), theta)
        if (
            not planner.base_overlaps(pose)
            and planner.base_in_floor(pose)
            and not planner.arms_inside(pose, skip=facility)
        ):
            return True
    return False


def _place_slots(kitchen: Kitchen, robot: Robot) -> dict[str, int]:
    """How many objects each facility takes where every hand can reach them (a grid count)."""
    shared = _shared(robot)
    planner = _planner_for(kitchen, shared)
    slots = {}
    for f in kitchen.facilities.values():
        normal = np.array([math.cos(f.front), math.sin(f.front)])
        tangent = np.array([-normal[1], normal[0]])
        center = np.array(f.center)
        corners = np.array(f.footprint())
        face = float(((corners - center) @ normal).max())
        half = float(np.abs((corners - center) @ tangent).max())
        depths = [d for d in (0.15, 0.32) if d + 0.08 <= 2 * face] or [face]
        count = 0
        for lateral in np.arange(-half + 0.1, half - 0.1 + 1e-9, 0.17):
            for depth in depths:
                xy = center + normal * (face - depth) + tangent * lateral
                if all(_can_line_up(planner, shared, kitchen, f.name, xy, depth, h) for h in robot.hands):
                    count += 1
        slots[f.name] = count
    return slots


def _width(size: tuple[float, float, float]) -> float:
    """An object's width across the gripper: its smaller horizontal side."""
    return min(size[0], size[1])


def _surface_z(kitchen: Kitchen, facility: str, obj: str) -> float:
    """Height of ``obj``'s centre standing on ``facility`` (half way up inside a container)."""
    f = kitchen.facility(facility)
    h = kitchen.objects[obj].size[2]
    return f.height * 0.5 + h / 2 if f.container else f.height + h / 2


def _free_place(
    kitchen: Kitchen,
    planner: BasePlanner,
    shared: _Shared,
    hands: Iterable[str],
    rng: np.random.Generator,
    facility: str,
    obj: str,
    others: list[tuple[str, np.ndarray]],
    *,
    near: np.ndarray | None,
    tried: list[np.ndarray],
) -> np.ndarray | None:
    """A random point on ``facility`` where ``obj`` stands clear of ``others`` (name, position)
    and every hand can line up with it; None where there is none.

    With ``near`` (a floor point), the free point nearest to it that is not in
    ``tried`` (which it joins), for when a first choice turned out out of reach.
    """
    f = kitchen.facility(facility)
    spec = kitchen.objects[obj]
    normal = np.array([math.cos(f.front), math.sin(f.front)])
    tangent = np.array([-normal[1], normal[0]])
    center = np.array(f.center)
    corners = np.array(f.footprint())
    face = float(((corners - center) @ normal).max())
    depth_box = 2 * face
    half_face = float(np.abs((corners - center) @ tangent).max())
    radius = 0.5 * math.hypot(spec.size[0], spec.size[1])
    lat_room = max(0.0, half_face - radius - 0.03)
    d_lo = radius + 0.06
    d_hi = max(d_lo, min(0.42, depth_box - radius - 0.03))
    free = []
    for _ in range(200 if near is None else 400):
        depth = rng.uniform(d_lo, d_hi)
        lateral = rng.uniform(-lat_room, lat_room)
        xy = center + normal * (face - depth) + tangent * lateral
        clear = all(
            math.dist(xy, position[:2]) >= radius + 0.5 * math.hypot(*kitchen.objects[name].size[:2]) + 0.02
            for name, position in others
        )
        if clear and all(_can_line_up(planner, shared, kitchen, facility, xy, depth, hand) for hand in hands):
            free.append(xy)
            if near is None:
                break
    if near is not None and free:
        # the free point nearest to where the hand works comfortably, not one tried already
        fresh = [xy for xy in free if all(math.dist(xy, t) > 0.03 for t in tried)] or free
        xy = min(fresh, key=lambda xy: math.dist(xy, near[:2]))
        tried.append(xy)
        free = [xy]
    if free:
        return np.array([free[0][0], free[0][1], _surface_z(kitchen, facility, obj)])
    return None


def _handle(kitchen: Kitchen, facility: str) -> tuple[np.ndarray, np.ndarray, float]:
    """Door handle point, hinge point (floor xy) and opening direction sign of a container."""
    f = kitchen.facility(facility)
    normal = np.array([math.cos(f.front), math.sin(f.front)])
    tangent = np.array([-normal[1], normal[0]])
    center = np.array(f.center)
    corners = np.array(f.footprint())
    face = float(((corners - center) @ normal).max())
    half_face = float(np.abs((corners - center) @ tangent).max())
    marks = [m for m in kitchen.marks.values() if m.facility == facility]
    if marks:
        mark = min(marks, key=lambda m: abs(float((np.array(m.position[:2]) - center) @ normal) - face))
        handle = np.array(mark.position, dtype=float)
    else:
        foot = center + normal * face + tangent * 0.6 * half_face
        handle = np.array([foot[0], foot[1], min(1.1, 0.6 * f.height)])
    handle_lat = float((handle[:2] - center) @ tangent)
    hinge_lat = -half_face if handle_lat >= 0 else half_face
    hinge = center + normal * face + tangent * hinge_lat
    # Rotating the handle about the hinge by +angle*sign moves it outwards (along +normal).
    rel = handle[:2] - hinge
    sign = 1.0 if (-rel[1] * normal[0] + rel[0] * normal[1]) > 0 else -1.0
    return handle, hinge, sign


def _door_angles(kitchen: Kitchen, facility: str) -> list[float]:
    """Door angles of the keyframes of an opening: until the handle is 0.25 m out (36 deg at most)."""
    handle, hinge, _ = _handle(kitchen, facility)
    radius = float(np.linalg.norm(handle[:2] - hinge))
    widest = min(math.radians(36), math.asin(min(1.0, 0.25 / max(radius, 1e-6))))
    return [widest * k / 3 for k in range(4)]


def _door_point(kitchen: Kitchen, facility: str, angle: float) -> tuple[np.ndarray, np.ndarray]:
    """Handle position and gripper approach direction with the door open by ``angle`` rad."""
    handle, hinge, sign = _handle(kitchen, facility)
    f = kitchen.facility(facility)
    a = sign * angle
    c, s = math.cos(a), math.sin(a)
    rel = handle[:2] - hinge
    xy = hinge + np.array([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
    inward = -np.array([math.cos(f.front + a), math.sin(f.front + a)])
    return np.array([xy[0], xy[1], handle[2]]), inward
