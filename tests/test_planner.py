"""Base path planning: collision-free straight segments on the kitchen floor."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from review_app.simulate.planner import (
    BASE_HALF_EXTENT_M,
    BASE_RADIUS_M,
    BasePlanner,
    NoPathError,
    base_corners,
)
from review_app.world.kitchen import Kitchen, load_kitchen

KITCHENS = ("armar3", "loft", "cafe")
_PLANNERS: dict[str, BasePlanner] = {}


def planner(name: str) -> BasePlanner:
    if name not in _PLANNERS:
        _PLANNERS[name] = BasePlanner(load_kitchen(name))
    return _PLANNERS[name]


def _free_point(p: BasePlanner, fx: float, fy: float) -> tuple[float, float] | None:
    xmin, ymin, xmax, ymax = p.kitchen.floor
    x, y = xmin + fx * (xmax - xmin), ymin + fy * (ymax - ymin)
    return (x, y) if p.is_free(x, y) else None


def _sweep_clear(p: BasePlanner, a: tuple[float, float], b: tuple[float, float]) -> bool:
    """The square base, at any heading, never overlaps a box along a-b (sampled every 2 cm)."""
    n = max(2, int(math.dist(a, b) / 0.02) + 1)
    for s in np.linspace(0, 1, n):
        x, y = a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])
        for theta in (0.0, math.pi / 4):  # the square's two extreme orientations
            if p.base_overlaps((x, y, theta)) or not p.base_in_floor((x, y, theta)):
                return False
    return True


@settings(max_examples=40, deadline=None)
@given(
    kitchen=st.sampled_from(KITCHENS),
    a=st.tuples(st.floats(0, 1), st.floats(0, 1)),
    b=st.tuples(st.floats(0, 1), st.floats(0, 1)),
)
def test_paths_between_free_points_are_collision_free(kitchen: str, a: tuple, b: tuple) -> None:
    p = planner(kitchen)
    start, goal = _free_point(p, *a), _free_point(p, *b)
    if start is None or goal is None:
        return
    path = p.plan(start, goal)
    assert path[0] == pytest.approx(start) and path[-1] == pytest.approx(goal)
    length = sum(math.dist(u, v) for u, v in zip(path, path[1:], strict=False))
    assert length >= math.dist(start, goal) - 1e-9
    for u, v in zip(path, path[1:], strict=False):
        assert p.segment_free(u, v)
        assert _sweep_clear(p, u, v), f"base would touch a facility between {u} and {v}"


def test_direct_line_when_nothing_is_in_the_way() -> None:
    p = planner("armar3")
    a, b = (1.0, 6.0), (1.5, 6.5)
    assert p.plan(a, b) == [a, b]


def test_detours_around_a_facility() -> None:
    p = planner("loft")
    island = p.kitchen.facility("island")
    # from west to east of the island: straight through it as the crow flies
    a = (island.center[0] - 1.4, island.center[1])
    b = (island.center[0] + 1.4, island.center[1])
    assert p.is_free(*a) and p.is_free(*b)
    assert not p.segment_free(a, b)
    path = p.plan(a, b)
    assert len(path) >= 3
    for u, v in zip(path, path[1:], strict=False):
        assert p.segment_free(u, v)


def test_stand_poses_face_the_front_and_touch_nothing() -> None:
    for name in KITCHENS:
        p = planner(name)
        for f in p.kitchen.facilities.values():
            stand = p.stand_pose(f.name)
            x, y, theta = stand.pose
            assert abs(math.remainder(theta - (f.front + math.pi), 2 * math.pi)) < 1e-9
            assert not p.base_overlaps(stand.pose), (name, f.name)
            assert p.is_free(*stand.approach)
            # the approach lies straight behind the pose
            back = (x - math.cos(theta), y - math.sin(theta))
            cross = (back[0] - x) * (stand.approach[1] - y) - (back[1] - y) * (stand.approach[0] - x)
            assert abs(cross) < 1e-9
            # near the front face (within reach), not at the map point inside/against the box
            assert not f.contains(x, y, margin=BASE_HALF_EXTENT_M)
            assert f.contains(x, y, margin=BASE_HALF_EXTENT_M + 0.2)


def test_stand_pose_lines_up_with_a_target() -> None:
    p = planner("armar3")
    sink = p.kitchen.facility("sink")
    left = p.stand_pose("sink", (sink.center[0] - 0.25, sink.center[1]))
    right = p.stand_pose("sink", (sink.center[0] + 0.25, sink.center[1]))
    assert right.pose[0] - left.pose[0] == pytest.approx(0.5, abs=0.06)


def test_unfree_points_and_overlaps() -> None:
    p = planner("armar3")
    fridge = p.kitchen.facility("fridge")
    with pytest.raises(NoPathError, match="path goal .* is not free"):
        p.plan((1.0, 6.0), fridge.center)
    assert p.base_overlaps((*fridge.center, 0.0)) == ["fridge"]
    x, y = fridge.center
    assert not p.is_free(x, y - fridge.size[1] / 2 - BASE_RADIUS_M + 0.01)
    assert p.is_free(x, y - fridge.size[1] / 2 - BASE_RADIUS_M - 0.01)


def test_base_corners_square() -> None:
    c = base_corners((1.0, 2.0, math.pi / 2))
    assert np.allclose(c.mean(axis=0), [1.0, 2.0])
    sides = np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)
    assert np.allclose(sides, 2 * BASE_HALF_EXTENT_M)


def test_too_small_floor_is_refused() -> None:
    k = load_kitchen("armar3")
    tiny = Kitchen(k.name, k.facilities, k.marks, k.objects, (0.0, 0.0, 0.5, 0.5), k.map_dir, k.scene_path)
    with pytest.raises(NoPathError, match="too small for the base"):
        BasePlanner(tiny)


def test_blocked_goal_has_no_path() -> None:
    k = load_kitchen("armar3")
    # a free pocket the base cannot get into or out of: floor split by a wall of boxes
    from dataclasses import replace

    wall = replace(k.facilities["sideboard"], name="wall", center=(3.0, 7.4), size=(6.2, 0.2, 1.0), yaw=0.0)
    facilities = {"wall": wall}
    blocked = Kitchen(k.name, facilities, {}, {}, k.floor, k.map_dir, k.scene_path)
    p = BasePlanner(blocked)
    with pytest.raises(NoPathError, match="no collision-free path"):
        p.plan((3.0, 5.0), (3.0, 9.5))


def test_tall_furniture_is_kept_at_arms_length() -> None:
    k = load_kitchen("armar3")
    plain = planner("armar3")
    arms = BasePlanner(k, reach_radius=0.66, reach_height=1.05, arm_points=np.array([[0.55, -0.3, 1.1]]))
    fridge, table = k.facility("fridge"), k.facility("controltable")
    in_front_of_fridge = (fridge.center[0], fridge.center[1] - fridge.size[1] / 2 - 0.55)
    assert plain.is_free(*in_front_of_fridge) and not arms.is_free(*in_front_of_fridge)
    in_front_of_table = (table.center[0], table.center[1] + table.size[1] / 2 + 0.55)
    assert arms.is_free(*in_front_of_table)  # low furniture passes under the arms
    docked = (fridge.center[0], fridge.center[1] - fridge.size[1] / 2 - 0.39, math.pi / 2)
    assert arms.arms_inside(docked) == ["fridge"]
    assert arms.arms_inside(docked, skip="fridge") == []
    stand = arms.stand_pose("sink")
    assert not arms.arms_inside(stand.pose, skip="sink")
