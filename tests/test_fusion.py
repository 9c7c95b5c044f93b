"""Information fusion: nearest landmarks, angular distance (eq. 1-3), tendencies, mined facts."""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from review_app.episode.model import ObjectState
from review_app.memory.records import EndEffectorRecord, GraspRecord, PlatformRecord
from review_app.narrate.fusion import FusionConfig, fuse_grasps, fuse_platforms, fuse_tcp
from review_app.world import (
    COMPASS,
    Kitchen,
    ObjectMap,
    angular_distance,
    base_tendency,
    compass,
    heading_target,
    load_kitchen,
    nearest_facility,
    nearest_mark,
    region,
    tcp_tendency,
    wrap_angle,
)

T0 = 1490757888.0


@cache
def kitchen() -> Kitchen:
    return load_kitchen("armar3")


def test_paper_platform_example_is_near_sideboard_then_control_table() -> None:
    # section IV.A: (3409.55, 7100.15, -1.56999) -> (2932.31, 5618.54, 2.3293) mm
    start, stop = nearest_facility(kitchen(), np.array([[3.40955, 7.10015], [2.93231, 5.61854]]))
    assert (start.name, start.near) == ("sideboard", True)
    assert (stop.name, stop.near) == ("controltable", True)
    assert start.distance_m == pytest.approx(math.hypot(0.00955, 0.10015))


def test_far_point_is_not_near_but_still_names_the_nearest() -> None:
    (lm,) = nearest_facility(kitchen(), np.array([[0.2, 4.0]]), threshold_m=1.0)
    assert lm.near is False
    names = list(kitchen().facilities)
    d = [
        math.hypot(0.2 - kitchen().facilities[n].position[0], 4.0 - kitchen().facilities[n].position[1])
        for n in names
    ]
    assert lm.name == names[int(np.argmin(d))]


@settings(max_examples=60, deadline=None)
@given(
    st.floats(0.0, 6.0),
    st.floats(3.8, 11.0),
    st.floats(0.5, 1.5),
)
def test_nearest_mark_is_the_brute_force_nearest(x: float, y: float, z: float) -> None:
    k = kitchen()
    objects = ObjectMap(k).at(T0)
    (lm,) = nearest_mark(k, np.array([[x, y, z]]), objects=objects, threshold_m=0.5)
    points = {n: m.position for n, m in k.marks.items()} | {n: o.position for n, o in objects.items()}
    best = min(points, key=lambda n: math.dist(points[n], (x, y, z)))
    assert lm.name == best
    assert lm.distance_m == pytest.approx(math.dist(points[best], (x, y, z)))
    assert lm.near == (lm.distance_m <= 0.5)


def test_held_objects_are_not_landmarks() -> None:
    k = kitchen()
    cereal = k.objects["vitaliscereal"].position
    held = ObjectMap(k, [ObjectState(T0, "vitaliscereal", cereal, "", "chocolate flavour", "right")])
    (before,) = nearest_mark(k, np.array([cereal]), objects=held.at(T0 - 1))
    (after,) = nearest_mark(k, np.array([cereal]), objects=held.at(T0 + 1))
    assert before.name == "vitaliscereal"
    assert after.name != "vitaliscereal"


def test_angular_distance_equations_1_to_3() -> None:
    start = np.array([[0.0, 0.0]])
    targets = np.array([[1.0, 0.0], [0.0, 2.0], [-3.0, 0.0], [1.0, 1.0]])
    ang = angular_distance(start, np.array([[0.5, 0.0]]), targets)[0]
    assert ang == pytest.approx([0.0, math.pi / 2, math.pi, math.pi / 4])
    # a move of zero length heads for nothing
    assert angular_distance(start, start, targets)[0] == pytest.approx([math.pi] * 4)


@settings(max_examples=60, deadline=None)
@given(*(st.floats(-5, 5) for _ in range(6)))
def test_angular_distance_matches_arccos_of_the_normalised_dot(
    x0: float, y0: float, x1: float, y1: float, xo: float, yo: float
) -> None:
    r_tcp = np.array([x1 - x0, y1 - y0])
    r_obj = np.array([xo - x0, yo - y0])
    if np.linalg.norm(r_tcp) < 1e-3 or np.linalg.norm(r_obj) < 1e-3:
        return
    expected = math.acos(
        max(-1.0, min(1.0, float(r_tcp @ r_obj) / (np.linalg.norm(r_tcp) * np.linalg.norm(r_obj))))
    )
    got = angular_distance(np.array([[x0, y0]]), np.array([[x1, y1]]), np.array([[xo, yo]]))[0, 0]
    assert got == pytest.approx(expected, abs=1e-6)


def test_heading_target_picks_the_smallest_angle_under_the_limit() -> None:
    names = ["a", "b"]
    targets = np.array([[1.0, 0.3], [1.0, -0.05]])
    start, stop = np.array([[0.0, 0.0]]), np.array([[0.1, 0.0]])
    assert heading_target(start, stop, names, targets, max_angle_rad=math.radians(30)) == ["b"]
    assert heading_target(start, -stop, names, targets, max_angle_rad=math.radians(30)) == [""]


def test_tcp_tendency_in_the_arm_base_frame() -> None:
    start = np.zeros((4, 3))
    stop = np.array([[0.0, 0.0, 0.1], [0.0, -0.1, 0.0], [0.08, 0.1, 0.0], [0.001, 0.0, 0.0]])
    assert tcp_tendency(start, stop) == [("upwards",), ("rightwards",), ("leftwards", "forwards"), ()]


def test_base_tendency_is_relative_to_the_start_heading() -> None:
    start = np.array([[0.0, 0.0, math.pi / 2]] * 4)
    stop = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    assert base_tendency(start, stop) == ["forwards", "leftwards", "backwards", "rightwards"]


def test_region_and_compass_keys() -> None:
    x0, y0, x1, y1 = kitchen().floor
    pts = np.array([[x0 + 0.1, y0 + 0.1], [(x0 + x1) / 2, (y0 + y1) / 2], [x1 - 0.1, y1 - 0.1]])
    assert region(kitchen(), pts) == ["south-west", "centre", "north-east"]
    assert compass([0.0, math.pi / 2, -math.pi / 2, math.pi, math.radians(44)]) == [
        "east",
        "north",
        "south",
        "west",
        "north-east",
    ]
    assert set(compass(np.linspace(-7, 7, 50))) <= set(COMPASS)


def test_platform_facts_are_mined_from_the_poses() -> None:
    rec = PlatformRecord((3.40955, 7.10015, -1.56999), (2.93231, 5.61854, 2.3293), T0, T0 + 2.0)
    (f,) = fuse_platforms(kitchen(), [rec])
    assert f.distance_m == pytest.approx(1.556575, abs=1e-5)
    assert f.duration_s == 2.0
    assert f.speed_m_s == pytest.approx(1.556575 / 2, abs=1e-5)
    # the shortest turn: 223.41 deg one way is 136.59 deg the other (clockwise)
    assert f.rotation_rad == pytest.approx(float(wrap_angle(2.3293 + 1.56999)))
    assert math.degrees(f.rotation_rad) == pytest.approx(-136.587, abs=1e-3)
    assert f.rotation_speed_rad_s == pytest.approx(abs(f.rotation_rad) / 2)
    assert (f.start_place.name, f.stop_place.name) == ("sideboard", "controltable")
    assert f.facing_start.facility == "controltable"  # heading south at the sideboard, the table ahead
    assert f.tendency == "forwards"
    assert f.toward == "controltable"


def test_tcp_facts_know_the_object_in_hand() -> None:
    k = kitchen()
    states = [ObjectState(T0, "vitaliscereal", (4.3, 7.0, 1.1), "", "chocolate flavour", "right")]
    recs = [
        EndEffectorRecord(
            "sideboard", "right", (4.0, 6.9, 1.0), (0.5, 0.0, 0.2), (4.0, 6.9, 1.1), (0.5, 0.0, 0.3), t, t + 1
        )
        for t in (T0 - 2, T0 + 1)
    ]
    before, after = fuse_tcp(k, recs, ObjectMap(k, states))
    assert before.holding == "" and after.holding == "vitaliscereal"
    assert before.tendency == ("upwards",)
    assert before.distance_m == pytest.approx(0.1)
    assert before.speed_m_s == pytest.approx(0.1)


def test_release_after_driving_is_placed_where_the_base_stands() -> None:
    k = kitchen()
    tcp = EndEffectorRecord(
        "sideboard", "right", (3.9, 6.9, 1.0), (0.5, 0, 0.2), (3.9, 6.9, 1.05), (0.5, 0, 0.25), T0, T0 + 1
    )
    drive = PlatformRecord((3.4, 7.0, -1.57), (2.9, 5.6, -1.57), T0 + 2, T0 + 4)
    grasp = GraspRecord("grasp", "vitaliscereal", T0 + 1.2, "right")
    release = GraspRecord("release", "vitaliscereal", T0 + 5, "right")
    g, r = fuse_grasps(k, [grasp, release], ObjectMap(k), [tcp], FusionConfig(), [drive])
    assert g.place is not None and g.place.name == "sideboard"
    assert g.position == (3.9, 6.9, 1.05)
    assert r.place is not None and r.place.name == "controltable"
    assert r.position is None  # the hand's last known position is stale after the drive
    assert g.characteristic == "chocolate flavour"
