"""review_app.world's shared places: the one dynamic objects map and the one nearest facility."""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest

from review_app.episode import ObjectState
from review_app.world import Kitchen, ObjectMap, latest_states, load_kitchen, nearest_facility


@cache
def kitchen() -> Kitchen:
    return load_kitchen("armar3")


def test_nearest_facility_is_the_brute_force_nearest_map_point() -> None:
    k = kitchen()
    for f in k.facilities.values():
        at_point = nearest_facility(k, f.position, threshold_m=0.0)[0]
        assert (at_point.name, at_point.distance_m, at_point.near) == (f.name, 0.0, True)
    xy = np.random.default_rng(3).uniform(k.floor[:2], k.floor[2:], size=(200, 2))
    got = [m.name for m in nearest_facility(k, xy, threshold_m=math.inf)]
    assert got == [min(k.facilities.values(), key=lambda f: math.dist(f.position, p)).name for p in xy]


def test_nearest_facility_of_facilities_given_by_their_points() -> None:
    points = {"counter": (0.0, 0.0), "fridge": (3.0, 0.0)}
    near, far = nearest_facility(points, [(0.4, 0.0), (1.9, 0.0)], threshold_m=1.0)
    assert (near.name, near.near) == ("counter", True)
    assert (far.name, far.near, far.distance_m) == ("fridge", False, pytest.approx(1.1))
    assert nearest_facility({}, (1.0, 2.0))[0].name == ""


def test_object_map_is_the_first_instance_until_a_state_moves_it() -> None:
    k = kitchen()
    name, spec = next(iter(k.objects.items()))
    moved = ObjectState(10.0, name, (1.0, 2.0, 0.9), "", "", "right")
    objects = ObjectMap(k, [moved])
    assert objects.at(5.0)[name].position == spec.position
    assert objects.at(10.0)[name].held_by == "right"
    assert objects.at(10.0)[name].kind == spec.kind  # the state names no kind: the map's
    assert objects.state_at(name, 5.0) is None
    assert set(objects.names) == set(k.objects)


def test_object_map_nearest_skips_what_the_other_hand_holds() -> None:
    cup = ObjectState(0.0, "cup", (1.0, 1.0, 1.0), "", "", "left")
    plate = ObjectState(0.0, "plate", (1.2, 1.0, 1.0), "table", "")
    objects = ObjectMap(None, [cup, plate])
    assert objects.nearest((1.0, 1.0, 1.0), 0.0, hand="left") == "cup"  # tightening its grip
    assert objects.nearest((1.0, 1.0, 1.0), 0.0, hand="right") == "plate"
    assert objects.nearest((1.0, 1.0, 1.0), 0.0, hand="right", max_distance_m=0.1) == ""


def test_latest_states_keeps_each_names_latest_state() -> None:
    a0, a1 = ObjectState(0.0, "a", (0, 0, 0), "x", ""), ObjectState(2.0, "a", (1, 0, 0), "y", "")
    b = ObjectState(1.0, "b", (0, 1, 0), "x", "")
    assert latest_states([a1, b, a0]) == {"a": a1, "b": b}
