"""The simulator's logs obey what it was told (issue 2, item 4)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from review_app.domain import load_domain
from review_app.episode.model import Episode
from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir
from review_app.robot.model import Robot, load_robot
from review_app.simulate import (
    SIMULATED_ACTIONS,
    ScenarioError,
    available_scenarios,
    generate_day,
    load_scenario,
    simulate,
    simulate_scenario,
)
from review_app.simulate.body import GRIPPER_MAX_OPENING_M
from review_app.simulate.planner import BASE_HALF_EXTENT_M
from review_app.world.kitchen import Kitchen, load_kitchen

FIXED = ["pick_and_place", "green_cup", "table_setting", "failed_grasp", "cortex_follow", "loft_breakfast"]


@pytest.fixture(scope="module")
def robot() -> Robot:
    return load_robot()


_CACHE: dict[tuple[str, int], Episode] = {}


def episode_of(name: str, seed: int = 0) -> Episode:
    key = (name, seed)
    if key not in _CACHE:
        _CACHE[key] = simulate(name, seed=seed, hours=0.08 if name == "day" else None)
    return _CACHE[key]


def kitchen_of(ep: Episode) -> Kitchen:
    return load_kitchen(ep.meta.map)


# ---------------------------------------------------------------- helpers
def _squares_overlap_box(poses: np.ndarray, box: np.ndarray, half: float) -> np.ndarray:
    """Separating-axis test of many base squares against one box; True where they overlap."""
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float) * half
    sq = np.stack(
        [
            poses[:, None, 0] + c[:, None] * local[:, 0] - s[:, None] * local[:, 1],
            poses[:, None, 1] + s[:, None] * local[:, 0] + c[:, None] * local[:, 1],
        ],
        axis=-1,
    )  # (N, 4, 2)
    overlap = np.ones(len(poses), dtype=bool)
    axes = [np.stack([c, s], -1), np.stack([-s, c], -1)]
    for k in range(2):
        e = box[(k + 1) % 4] - box[k]
        axes.append(np.broadcast_to(np.array([-e[1], e[0]]), (len(poses), 2)))
    for axis in axes:
        p_sq = np.einsum("nkd,nd->nk", sq, axis)
        p_box = box @ axis.T  # (4, N)
        separated = (p_sq.max(1) <= p_box.min(0) + 1e-9) | (p_box.max(0) <= p_sq.min(1) + 1e-9)
        overlap &= ~separated
    return overlap


def _held_intervals(ep: Episode) -> list[tuple[str, str, float, float]]:
    """(object, hand, t_grasp, t_release) from the held_by changes in the object states."""
    out = []
    by_obj: dict[str, list] = {}
    for s in ep.objects:
        by_obj.setdefault(s.name, []).append(s)
    for name, states in by_obj.items():
        holder, since = "", 0.0
        for s in states:
            if s.held_by != holder:
                if holder:
                    out.append((name, holder, since, s.t))
                holder, since = s.held_by, s.t
        if holder:
            out.append((name, holder, since, ep.t_stop))
    return sorted(out, key=lambda x: x[2])


# ---------------------------------------------------------------- invariants
@pytest.mark.parametrize("name", FIXED + ["day"])
def test_every_plan_step_has_start_before_stop_in_order(name: str) -> None:
    ep = episode_of(name)
    assert ep.plan, "no plan steps"
    for step in ep.plan:
        assert step.t_start < step.t_stop, step
        assert ep.t_start <= step.t_start and step.t_stop <= ep.t_stop
        assert step.outcome in ("success", "failure", "aborted")
        assert len(step.parameters) == len(load_domain().schema(step.name).parameters)
    for a, b in zip(ep.plan, ep.plan[1:], strict=False):
        assert a.t_stop <= b.t_start + 1e-9, (a, b)


@pytest.mark.parametrize("name", FIXED + ["day"])
def test_samples_at_100_hz_with_required_joints(name: str, robot: Robot) -> None:
    ep = episode_of(name)
    assert ep.joint_names == robot.required_joints
    assert not set(ep.joint_names) & set(robot.mimics)
    dt = np.diff(ep.t)
    assert np.allclose(dt, 0.01, atol=1e-6)
    assert np.isfinite(ep.joint_positions).all() and np.isfinite(ep.base_poses).all()


@pytest.mark.parametrize("name", FIXED + ["day"])
def test_motion_is_smooth_no_teleports(name: str) -> None:
    ep = episode_of(name)
    step = np.abs(np.diff(ep.joint_positions, axis=0)).max(axis=0)
    assert step.max() < 0.05  # < 5 rad/s on any joint, grippers included
    arm = [j for j, n in enumerate(ep.joint_names) if "gripper" not in n]
    assert step[arm].max() < 0.02  # arms under 2 rad/s
    assert np.hypot(*np.diff(ep.base_poses[:, :2], axis=0).T).max() < 0.006  # base under 0.6 m/s


@pytest.mark.parametrize("name", FIXED + ["day"])
def test_joint_limits_respected(name: str, robot: Robot) -> None:
    ep = episode_of(name)
    for j, joint in enumerate(ep.joint_names):
        lo, hi = robot.joint_limits(joint)
        col = ep.joint_positions[:, j]
        assert col.min() >= lo - 1e-9 and col.max() <= hi + 1e-9, joint


@pytest.mark.parametrize("name", FIXED + ["day"])
def test_base_never_enters_a_facility_footprint(name: str) -> None:
    ep = episode_of(name)
    kitchen = kitchen_of(ep)
    poses = ep.base_poses
    for f in kitchen.facilities.values():
        hits = _squares_overlap_box(poses, np.array(f.footprint()), BASE_HALF_EXTENT_M)
        assert not hits.any(), f"base overlaps {f.name} at t={ep.t[np.argmax(hits)] - ep.t_start:.2f} s"
    xmin, ymin, xmax, ymax = kitchen.floor
    assert (poses[:, 0] > xmin).all() and (poses[:, 0] < xmax).all()
    assert (poses[:, 1] > ymin).all() and (poses[:, 1] < ymax).all()


@pytest.mark.parametrize("name", FIXED + ["day"])
def test_grasped_object_follows_tcp_within_1cm(name: str, robot: Robot) -> None:
    ep = episode_of(name)
    intervals = _held_intervals(ep)
    if name not in ("cortex_follow",):
        assert intervals, "nothing was ever held"
    for obj, hand, t0, t1 in intervals:
        states = [s for s in ep.objects if s.name == obj and t0 <= s.t < t1]
        assert all(s.held_by == hand and s.facility == "" for s in states)
        times = np.array([s.t for s in states])
        # 10 Hz while held
        assert np.diff(times).max() <= 0.1 + 1e-6
        idx = np.searchsorted(ep.t, times)
        assert np.allclose(ep.t[idx], times)
        q = robot.configurations(ep.joint_names, ep.joint_positions[idx], ep.base_poses[idx])
        tcp = robot.tcp_positions(q, hand)
        err = np.linalg.norm(np.array([s.position for s in states]) - tcp, axis=1)
        assert err.max() < 0.01, f"{obj} is {err.max() * 100:.1f} cm from the {hand} TCP"


@pytest.mark.parametrize("name", FIXED + ["day"])
def test_hands_never_sink_into_a_table_top_or_a_closed_door(name: str, robot: Robot) -> None:
    ep = episode_of(name)
    kitchen = kitchen_of(ep)
    q = robot.configurations(ep.joint_names, ep.joint_positions[::5], ep.base_poses[::5])
    t = ep.t[::5]
    for hand in robot.hands:
        tcp = robot.tcp_positions(q, hand)
        for f in kitchen.facilities.values():
            over = np.array([f.contains(x, y) for x, y in tcp[:, :2]])
            if not f.container:
                assert (tcp[over, 2] >= f.height - 0.01).all(), f"{hand} hand inside {f.name}"
                continue
            # into a container only while its door is open (from the open step to the close step)
            opened = [s.t_start for s in ep.plan if s.name == "open" and s.parameters[2] == f.name]
            closed = [s.t_stop for s in ep.plan if s.name == "close" and s.parameters[2] == f.name]
            allowed = np.zeros(t.shape, dtype=bool)
            for a, b in zip(opened, closed + [ep.t_stop] * (len(opened) - len(closed)), strict=True):
                allowed |= (t >= a) & (t <= b)
            inside = over & (tcp[:, 2] < f.height)
            assert not (inside & ~allowed).any(), f"{hand} hand inside the closed {f.name}"


@pytest.mark.parametrize("name", FIXED)
def test_an_instance_of_every_object_at_the_start(name: str) -> None:
    ep = episode_of(name)
    kitchen = kitchen_of(ep)
    first = {s.name: s for s in ep.objects if s.t == ep.t_start}
    assert set(first) == set(kitchen.objects)
    for name_, s in first.items():
        spec = kitchen.objects[name_]
        assert s.facility == spec.facility and s.held_by == "" and s.kind == spec.kind
        assert s.characteristic == spec.characteristic


@pytest.mark.parametrize("name", FIXED + ["day"])
def test_grasps_and_releases_match_the_plan_and_the_gripper(name: str, robot: Robot) -> None:
    ep = episode_of(name)
    intervals = _held_intervals(ep)
    grasps = [s for s in ep.plan if s.name == "grasp" and s.outcome == "success"]
    puts = [s for s in ep.plan if s.name == "put-down"]
    assert len(intervals) == len(grasps)
    assert len([i for i in intervals if i[3] < ep.t_stop]) == len(puts)
    for (obj, hand, t0, t1), g in zip(intervals, grasps, strict=True):
        assert g.parameters[1] == hand and g.parameters[3] == obj
        assert g.t_start < t0 < g.t_stop
        opening = robot.gripper_opening(ep.joint_names, ep.joint_positions, hand)
        k0 = int(np.searchsorted(ep.t, t0))
        spec = kitchen_of(ep).objects[obj]
        expected = min(spec.size[0], spec.size[1]) / GRIPPER_MAX_OPENING_M
        # closed to the object's width (not fully) while held, open before the approach
        assert opening[k0] == pytest.approx(expected, abs=0.02)
        assert opening[np.searchsorted(ep.t, g.t_start) : k0].max() > 0.99
        if t1 < ep.t_stop:
            k1 = int(np.searchsorted(ep.t, t1))
            assert np.allclose(opening[k0:k1], opening[k0], atol=1e-9)
            assert opening[min(k1 + 40, len(opening) - 1)] > 0.99


@pytest.mark.parametrize("name", ["pick_and_place", "green_cup", "loft_breakfast"])
def test_head_looks_at_what_is_grasped(name: str, robot: Robot) -> None:
    ep = episode_of(name)
    for obj, _hand, t0, _t1 in _held_intervals(ep):
        k = int(np.searchsorted(ep.t, t0))
        q = robot.configurations(ep.joint_names, ep.joint_positions[k : k + 1], ep.base_poses[k : k + 1])[0]
        head = robot.frame_pose(q, "head_tilt_link")
        seen = next(s for s in ep.objects if s.name == obj and s.t == t0)
        to_obj = np.array(seen.position) - head[:3, 3]
        cos = head[:3, 0] @ to_obj / np.linalg.norm(to_obj)
        assert math.degrees(math.acos(min(1.0, cos))) < 5.0, obj


def test_deterministic_for_a_seed() -> None:
    a = simulate("green_cup", seed=3)
    b = simulate("green_cup", seed=3)
    assert np.array_equal(a.joint_positions, b.joint_positions)
    assert np.array_equal(a.base_poses, b.base_poses)
    assert a.plan == b.plan and a.objects == b.objects and a.base_targets == b.base_targets


def test_seeds_vary() -> None:
    a, b = episode_of("green_cup", 0), simulate("green_cup", seed=1)
    assert a.plan != b.plan
    assert a.n_samples != b.n_samples or not np.array_equal(a.joint_positions, b.joint_positions)


def test_start_time_defaults_to_the_scenario_date_and_can_be_set() -> None:
    ep = episode_of("pick_and_place")
    assert ep.t_start == ep.meta.start_time == pytest.approx(1490757883.401)
    assert ep.meta.timezone == "America/New_York"
    # the paper's record: "grasp vitaliscereal 1490757888 03/28/17 23:24:48.011"
    grasp = next(s for s in ep.objects if s.name == "vitaliscereal" and s.held_by)
    assert grasp.t == pytest.approx(1490757888.011, abs=1e-3)
    moved = simulate("pick_and_place", start_time=1.7e9)
    assert moved.t_start == 1.7e9
    assert [s.t_start - moved.t_start for s in moved.plan] == pytest.approx(
        [s.t_start - ep.t_start for s in ep.plan]
    )


# ---------------------------------------------------------------- navigation
@pytest.mark.parametrize("name", FIXED + ["day"])
def test_base_targets_are_reached_in_straight_lines(name: str) -> None:
    ep = episode_of(name)
    targets = ep.base_targets
    if not any(s.name == "move" for s in ep.plan):
        return
    assert targets
    times = [t.t for t in targets]
    assert times == sorted(times)
    ends = [*times[1:], ep.t_stop]
    aborted = [s for s in ep.plan if s.outcome == "aborted"]
    for tgt, t_next in zip(targets, ends, strict=True):
        if any(s.t_start <= tgt.t and t_next < s.t_stop for s in aborted):
            continue  # superseded by the braking target when the move was aborted
        k0, k1 = np.searchsorted(ep.t, [tgt.t, t_next])
        k1 = min(k1, ep.n_samples - 1)
        xy = ep.base_poses[k0 : k1 + 1, :2]
        # reached the target before the next one was set
        assert np.hypot(*(xy[-1] - [tgt.x, tgt.y])) < 0.01
        # and drove straight: every pose on the segment from start to target
        start, end = xy[0], np.array([tgt.x, tgt.y])
        d = end - start
        if np.hypot(*d) > 0.01:
            cross = np.abs(d[0] * (xy[:, 1] - start[1]) - d[1] * (xy[:, 0] - start[0])) / np.hypot(*d)
            assert cross.max() < 0.005


def test_base_stands_in_front_of_the_facility_not_at_its_map_point() -> None:
    ep = episode_of("table_setting")
    kitchen = kitchen_of(ep)
    fridge = kitchen.facility("fridge")
    # the map point is a landmark: a base standing there would be inside the fridge
    assert fridge.contains(*fridge.position, margin=BASE_HALF_EXTENT_M)
    step = next(s for s in ep.plan if s.name == "grasp")
    k = int(np.searchsorted(ep.t, step.t_start + 0.5))
    x, y, theta = ep.base_poses[k]
    assert not fridge.contains(x, y, margin=BASE_HALF_EXTENT_M)
    assert math.dist((x, y), fridge.position) > 0.1
    # facing the fridge's front
    assert abs(math.remainder(theta - (fridge.front + math.pi), 2 * math.pi)) < 0.05


def test_speed_profiles_stay_within_limits() -> None:
    ep = episode_of("green_cup")
    v = np.hypot(*np.diff(ep.base_poses[:, :2], axis=0).T) / 0.01
    w = np.abs(np.diff(np.unwrap(ep.base_poses[:, 2]))) / 0.01
    assert v.max() <= 0.56 and w.max() <= 1.11
    assert v.max() > 0.3  # it really drives


# ---------------------------------------------------------------- scenarios
def test_pick_and_place_is_the_papers_fig4_sequence() -> None:
    ep = episode_of("pick_and_place")
    assert [(s.name, s.parameters) for s in ep.plan] == [
        ("grasp", ("pr2", "right", "sideboard", "vitaliscereal")),
        ("move", ("pr2", "sideboard", "controltable")),
        ("put-down", ("pr2", "right", "controltable", "vitaliscereal")),
        ("move", ("pr2", "controltable", "sideboard")),
    ]
    last = [s for s in ep.objects if s.name == "vitaliscereal"][-1]
    assert last.facility == "controltable" and last.held_by == ""
    ct = kitchen_of(ep).facility("controltable")
    assert ct.contains(last.position[0], last.position[1])
    assert last.position[2] == pytest.approx(
        ct.height + kitchen_of(ep).objects["vitaliscereal"].size[2] / 2, abs=2e-3
    )


def test_green_cup_is_the_papers_example_2() -> None:
    ep = episode_of("green_cup")
    assert [(s.name, s.parameters[1:]) for s in ep.plan] == [
        ("move", ("sideboard2", "sink")),
        ("grasp", ("right", "sink", "greencup")),
        ("move", ("sink", "placesetting1")),
        ("put-down", ("right", "placesetting1", "greencup")),
    ]


def test_table_setting_uses_open_close_pour_wipe() -> None:
    names = {s.name for s in episode_of("table_setting").plan}
    assert {"open", "close", "pour", "wipe", "grasp", "put-down", "move"} <= names


def test_failed_grasp_closes_fully_then_retries() -> None:
    ep = episode_of("failed_grasp")
    robot = load_robot()
    grasps = [s for s in ep.plan if s.name == "grasp"]
    assert [g.outcome for g in grasps] == ["failure", "success"]
    assert grasps[0].parameters == grasps[1].parameters
    opening = robot.gripper_opening(ep.joint_names, ep.joint_positions, "right")
    k0, k1 = np.searchsorted(ep.t, [grasps[0].t_start, grasps[0].t_stop])
    assert opening[k0:k1].min() < 0.01  # closed on nothing
    assert opening[k1 - 1] > 0.99  # and opened again
    held = [s for s in ep.objects if s.name == "redcup" and s.held_by]
    assert held and held[0].t > grasps[1].t_start


def test_cortex_follow_has_the_papers_causal_chain() -> None:
    ep = episode_of("cortex_follow")
    events = {c.event: c for c in ep.causal}
    abort = events["Robot.task_abort = following"]
    assert set(abort.causes) == {"Robot.path = unsafe", "Robot.battery = low"}
    # paper, Example 2: the therapist's command, and the therapist being detected
    assert set(events["Robot.task = following"].causes) == {
        "Speech.command = follow",
        "Person_detected(therapist)",
    }
    assert events["Robot.path = unsafe"].causes == ("Persons_in_view = 3",)
    assert len(events["Persons_in_view = 3"].causes) == 3
    assert events["Robot.task = alarm"].causes == ("Robot.task_abort = following",)
    times = [c.t for c in ep.causal]
    assert times == sorted(times)
    for c in ep.causal:  # every cause that is an event happened before
        for cause in c.causes:
            if cause in events:
                assert events[cause].t <= c.t
    aborted = [s for s in ep.plan if s.outcome == "aborted"]
    assert len(aborted) == 1 and aborted[0].name == "move"
    assert aborted[0].t_start < abort.t <= aborted[0].t_stop < abort.t + 2.0
    # the base really stopped short of the sideboard
    k = int(np.searchsorted(ep.t, aborted[0].t_stop))
    sideboard = kitchen_of(ep).facility("sideboard")
    assert math.dist(ep.base_poses[k, :2], sideboard.center) > 1.0
    assert np.allclose(ep.base_poses[k:, :2], ep.base_poses[k, :2])
    following = [s for s in ep.plan if events["Robot.task = following"].t <= s.t_start < abort.t]
    assert following and all(s.name == "move" for s in following)


def test_second_kitchen_scenario_uses_other_names() -> None:
    ep = episode_of("loft_breakfast")
    assert ep.meta.map != "armar3"
    used = {p for s in ep.plan for p in s.parameters}
    assert not used & set(load_kitchen("armar3").facilities)
    assert {"pour", "stir"} <= {s.name for s in ep.plan}


def test_scenarios_listed_with_descriptions() -> None:
    listed = available_scenarios()
    for name in FIXED + ["day"]:
        assert listed[name], name


# ---------------------------------------------------------------- day generator
def test_generated_day_is_long_varied_and_deterministic() -> None:
    ep = episode_of("day")
    assert ep.duration_s >= 0.08 * 3600
    assert len({s.name for s in ep.plan}) >= 3
    again = simulate("day", seed=0, hours=0.08)
    assert again.plan == ep.plan
    other = simulate("day", seed=5, hours=0.08)
    assert other.plan != ep.plan


def test_generated_day_in_the_second_kitchen() -> None:
    ep = simulate("day", seed=2, hours=0.05, kitchen="loft")
    assert ep.meta.map == "loft" and ep.duration_s >= 0.05 * 3600
    scenario = generate_day(0.05, 2, "loft")
    assert all(s.action in SIMULATED_ACTIONS or s.action == "wait" for s in scenario.steps)


def test_generate_day_rejects_bad_hours() -> None:
    with pytest.raises(ScenarioError, match="hours must be a positive number"):
        generate_day(0, 1)


# ---------------------------------------------------------------- bad input
def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "s.toml"
    p.write_text(text)
    return p


_HEAD = 'kitchen = "armar3"\nstart = "sink"\nstart_time = 2017-01-01T00:00:00Z\n'


def test_unknown_scenario_lists_the_known_ones() -> None:
    with pytest.raises(UnknownNameError, match="known scenarios: .*green_cup"):
        simulate("no_such")


def test_unknown_action_lists_the_domain(tmp_path: Path) -> None:
    p = _write(tmp_path, _HEAD + '[[steps]]\naction = "fly"\n')
    with pytest.raises(UnknownNameError, match="unknown action 'fly'.*grasp.*wipe"):
        simulate(p)


def test_missing_field_names_step_and_field(tmp_path: Path) -> None:
    p = _write(tmp_path, _HEAD + '[[steps]]\naction = "grasp"\nhand = "right"\nlocation = "sink"\n')
    with pytest.raises(ScenarioError, match=r"step 1: missing field 'object'"):
        simulate(p)


def test_object_elsewhere_is_refused(tmp_path: Path) -> None:
    p = _write(
        tmp_path,
        _HEAD + '[[steps]]\naction = "grasp"\nhand = "right"\nlocation = "sink"\nobject = "redcup"\n',
    )
    with pytest.raises(ScenarioError, match=r"step 1 \(grasp\): 'redcup' is on 'stove', not 'sink'"):
        simulate(p)


def test_working_away_from_the_robot_is_refused(tmp_path: Path) -> None:
    p = _write(
        tmp_path,
        _HEAD + '[[steps]]\naction = "grasp"\nhand = "right"\nlocation = "stove"\nobject = "redcup"\n',
    )
    with pytest.raises(ScenarioError, match="robot is at sink; add a move step to 'stove'"):
        simulate(p)


def test_closed_container_and_unknown_names(tmp_path: Path) -> None:
    p = _write(
        tmp_path,
        _HEAD + '[[steps]]\naction = "move"\nto = "fridge"\n[[steps]]\naction = "grasp"\nhand = "right"\n'
        'location = "fridge"\nobject = "milk"\n',
    )
    with pytest.raises(ScenarioError, match="'fridge' is closed; add an open step first"):
        simulate(p)
    p = _write(tmp_path, _HEAD + '[[steps]]\naction = "move"\nto = "attic"\n')
    with pytest.raises(UnknownNameError, match="unknown facility 'attic'"):
        simulate(p)
    p = _write(
        tmp_path,
        _HEAD + '[[steps]]\naction = "grasp"\nhand = "third"\nlocation = "sink"\nobject = "sponge"\n',
    )
    with pytest.raises(UnknownNameError, match="unknown hand 'third'; known hands: left, right"):
        simulate(p)


def test_not_toml_and_no_steps(tmp_path: Path) -> None:
    p = _write(tmp_path, "this is [not toml")
    with pytest.raises(DataFileError, match="not valid TOML"):
        simulate(p)
    p = _write(tmp_path, _HEAD)
    with pytest.raises(ScenarioError, match=r"needs at least one \[\[steps\]\]"):
        simulate(p)
    with pytest.raises(ScenarioError, match="only to generated scenarios"):
        simulate("green_cup", hours=2)


def test_bad_start_pose_and_failure(tmp_path: Path) -> None:
    p = _write(
        tmp_path,
        'kitchen = "armar3"\nstart_pose = [2.6, 10.2, 0]\n[[steps]]\naction = "move"\nto = "sink"\n',
    )
    with pytest.raises(ScenarioError, match="start_pose .* too close to a facility"):
        simulate(p)
    p = _write(
        tmp_path, _HEAD + '[[steps]]\naction = "move"\nto = "stove"\n[[failures]]\nstep = 1\nkind = "miss"\n'
    )
    with pytest.raises(ScenarioError, match="needs a grasp step"):
        simulate(p)


def test_abort_needs_a_move(tmp_path: Path) -> None:
    p = _write(
        tmp_path,
        _HEAD + '[[steps]]\naction = "grasp"\nhand = "right"\nlocation = "sink"\nobject = "sponge"\n'
        '[[failures]]\nstep = 1\nkind = "abort"\nafter_s = 1.0\n',
    )
    with pytest.raises(ScenarioError, match="an? 'abort' failure needs a move step, step 1 is grasp"):
        simulate(p)


def test_start_from_a_free_pose(tmp_path: Path, robot: Robot) -> None:
    p = _write(
        tmp_path,
        'kitchen = "armar3"\nstart_pose = [1.5, 6.0, 90.0]\n[[steps]]\naction = "move"\nto = "sink"\n',
    )
    ep = simulate(p, robot=robot)
    assert ep.base_poses[0] == pytest.approx([1.5, 6.0, math.pi / 2])
    assert ep.plan[0].parameters[1] == "placesetting1"  # the nearest facility is where it starts from
    assert ep.meta.start_time == 0.0 and ep.meta.scene == "s"


def test_simulate_scenario_accepts_a_parsed_scenario() -> None:
    scenario = load_scenario("pick_and_place")
    ep = simulate_scenario(scenario, seed=0)
    assert ep.plan == episode_of("pick_and_place").plan


# ---------------------------------------------------------------- CLI, data, bench
def test_cli_scenarios_lists_every_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    from review_app.cli.program import main

    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    for name in FIXED + ["day"]:
        assert name in out
    assert "[loft]" in out and "[armar3]" in out


def test_cli_simulate_writes_an_episode_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from review_app.cli.program import main
    from review_app.episode.mcap import read_episode

    out = tmp_path / "pp.mcap"
    assert main(["simulate", "pick_and_place", "--out", str(out), "--seed", "0"]) == 0
    assert "wrote" in capsys.readouterr().out
    back = read_episode(out)
    ep = episode_of("pick_and_place")
    assert back.plan == ep.plan and back.objects == ep.objects and back.causal == ep.causal
    assert np.array_equal(back.joint_positions, ep.joint_positions)


def test_cli_simulate_bad_input_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from review_app.cli.program import main

    assert main(["simulate", "nope", "--out", str(tmp_path / "x.mcap")]) == 2
    err = capsys.readouterr().err
    assert "unknown scenario 'nope'; known scenarios:" in err and "Traceback" not in err
    assert main(["simulate", "green_cup", "--hours", "2", "--out", str(tmp_path / "x.mcap")]) == 2
    assert not (tmp_path / "x.mcap").exists()


def test_the_simulator_performs_actions_of_the_one_domain() -> None:
    from review_app.simulate.actions import _ACTIONS

    performed = set(_ACTIONS) - {"wait"}
    assert performed == set(SIMULATED_ACTIONS)
    assert set(SIMULATED_ACTIONS) <= set(load_domain().names)


def test_scenario_steps_take_the_fields_of_their_domain_action(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from review_app.simulate import scenario

    doc = {"kitchen": "armar3", "start": "sink", "steps": [{"action": "juggle"}]}
    with pytest.raises(
        UnknownNameError, match="unknown action 'juggle'; known actions: close, grasp, move, open"
    ):
        scenario.parse_scenario(doc, name="x")
    doc["steps"] = [{"action": "grasp", "hand": "left", "location": "sink"}]
    with pytest.raises(ScenarioError, match="^scenario 'x': step 1: missing field 'object'$"):
        scenario.parse_scenario(doc, name="x")
    doc["steps"] = [{"action": "move", "to": "sink", "hand": "left"}]
    with pytest.raises(ScenarioError, match=r"step 1 \(move\): unknown field\(s\) hand; move takes from, to"):
        scenario.parse_scenario(doc, name="x")
    # an action the domain file has but the simulator has no motions for
    domain = tmp_path / "domain.toml"
    text = (data_dir("data") / "domain.toml").read_text(encoding="utf-8")
    domain.write_text(text + '\n[actions.juggle]\nparameters = ["agent", "hand"]\n', encoding="utf-8")
    monkeypatch.setattr(scenario, "load_domain", lambda: load_domain(domain))
    doc["steps"] = [{"action": "juggle", "hand": "left"}]
    with pytest.raises(
        ScenarioError, match=f"step 1: the simulator cannot perform 'juggle' \\({domain} has it\\)"
    ):
        scenario.parse_scenario(doc, name="x")


def test_simulate_speed_benchmark_smoke() -> None:
    from benchmarks import BENCH_MODULES
    from benchmarks.simulate_speed import run

    assert "simulate_speed" in BENCH_MODULES
    figures = run(quick=True)
    assert figures["day_armar3_episode_s_per_wall_s"] > 1.0
    assert figures["day_hours"] == 0.05


@pytest.mark.parametrize("kitchen", ["armar3", "loft", "cafe"])
@pytest.mark.parametrize("seed", [1, 2])
def test_generated_days_keep_every_invariant(kitchen: str, seed: int, robot: Robot) -> None:
    ep = simulate("day", seed=seed, hours=0.06, kitchen=kitchen)
    key = ("day", 0)
    saved = _CACHE.get(key)
    _CACHE[key] = ep
    try:
        test_every_plan_step_has_start_before_stop_in_order("day")
        test_joint_limits_respected("day", robot)
        test_base_never_enters_a_facility_footprint("day")
        test_grasped_object_follows_tcp_within_1cm("day", robot)
        test_grasps_and_releases_match_the_plan_and_the_gripper("day", robot)
        test_hands_never_sink_into_a_table_top_or_a_closed_door("day", robot)
        test_base_targets_are_reached_in_straight_lines("day")
    finally:
        if saved is None:
            _CACHE.pop(key, None)
        else:
            _CACHE[key] = saved


# --------------------------------------------------------------------------- one world across episodes


def _last_states(ep: Episode) -> dict:
    last: dict = {}
    for s in ep.objects:  # in time order
        last[s.name] = s
    return last


def _first_states(ep: Episode) -> dict:
    first: dict = {}
    for s in ep.objects:
        first.setdefault(s.name, s)
    return first


@pytest.fixture(scope="module")
def continued(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Episode, Episode]:
    """Two generated days in armar3, the second simulated with --continue from a memory of the first."""
    from review_app.cli import main
    from review_app.episode import read_episode

    tmp = tmp_path_factory.mktemp("continue")
    memory, first, second = tmp / "m.sqlite", tmp / "d1.mcap", tmp / "d2.mcap"
    assert main(["simulate", "day", "--hours", "0.05", "--out", str(first)]) == 0
    assert main(["ingest", str(first), "--memory", str(memory)]) == 0
    assert (
        main(
            [
                "simulate",
                "day",
                "--hours",
                "0.05",
                "--seed",
                "1",
                "--continue",
                str(memory),
                "--out",
                str(second),
            ]
        )
        == 0
    )
    assert main(["ingest", str(second), "--memory", str(memory)]) == 0
    return memory, read_episode(first), read_episode(second)


def test_a_continued_episode_starts_in_the_world_the_memory_ends_in(continued) -> None:
    _, first, second = continued
    kitchen = kitchen_of(first)
    end, start = _last_states(first), _first_states(second)
    moved = [n for n, s in end.items() if s.facility != kitchen.objects[n].facility]
    assert moved, "the first day moved nothing; pick another seed"
    assert set(start) == set(kitchen.objects)
    for name, s in start.items():
        assert s.t == second.t[0]
        assert (s.facility, s.held_by) == (end[name].facility, "")
        assert s.position == pytest.approx(end[name].position, abs=1e-9), name
    np.testing.assert_allclose(second.base_poses[0], first.base_poses[-1], atol=1e-6)
    assert second.meta.start_time == math.ceil(first.t[-1] + 60.0)


def test_a_continued_episode_keeps_the_simulator_invariants(continued, robot: Robot) -> None:
    _, _, second = continued
    key = ("day", 0)
    saved = _CACHE.get(key)
    _CACHE[key] = second
    try:
        test_base_never_enters_a_facility_footprint("day")
        test_grasped_object_follows_tcp_within_1cm("day", robot)
        test_grasps_and_releases_match_the_plan_and_the_gripper("day", robot)
        test_base_targets_are_reached_in_straight_lines("day")
    finally:
        if saved is None:
            _CACHE.pop(key, None)
        else:
            _CACHE[key] = saved


def test_where_is_it_now_has_one_true_answer_across_continued_episodes(continued) -> None:
    from review_app.ask import ask
    from review_app.memory import Memory

    path, first, second = continued
    kitchen = kitchen_of(first)
    end = _last_states(second)  # the truth: the last state in the last episode file
    moved = sorted(
        n for n in kitchen.objects if _last_states(first)[n].facility != kitchen.objects[n].facility
    )
    with Memory.open(path, create=False) as memory:
        for name in moved:
            a = ask(memory, f"Where is the {name} now?", at=float(second.t[-1]) + 600.0)
            truth = end[name]
            assert f"is on the {truth.facility} (as of" in a.text, (name, a.text)
            assert f"last seen in episode {second.meta.episode_id}" in a.text, a.text


def test_continue_refuses_another_kitchen_and_an_earlier_start(continued, capsys, tmp_path: Path) -> None:
    from review_app.cli import main

    path, first, _ = continued
    out = tmp_path / "x.mcap"
    assert main(["simulate", "loft_breakfast", "--continue", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "no episode in kitchen 'loft' to continue; its episodes are in armar3" in err
    early = str(float(first.t[0]))
    assert (
        main(
            [
                "simulate",
                "day",
                "--hours",
                "0.02",
                "--continue",
                str(path),
                "--start-time",
                early,
                "--out",
                str(out),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert (
        "is not after the end of memory" in err
        and "a continued episode starts after the world it continues" in err
    )
    assert not out.exists()
