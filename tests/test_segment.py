"""The log-file generator against synthetic PR2 episodes with known ground truth."""

from __future__ import annotations

import dataclasses
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from synthetic_episodes import EpisodeBuilder, synthetic_day

from review_app.domain import load_domain
from review_app.episode.model import Episode, PlanStep
from review_app.memory import UNKNOWN_OBJECT, SegmentParams, segment_episode
from review_app.memory.records import EndEffectorRecord, GraspRecord, PlatformRecord
from review_app.robot.model import Robot, load_robot
from review_app.world.kitchen import Kitchen, load_kitchen


@cache
def robot() -> Robot:
    return load_robot()


@cache
def kitchen() -> Kitchen:
    return load_kitchen("armar3")


def _pick_and_place(b: EpisodeBuilder, hand: str = "right", name: str = "vitaliscereal") -> None:
    side = hand[0]
    b.wait(1.0)
    t = b.t
    b.drive(3.0, 6.3, 0.5, 4.0)
    b.drive(3.4, 6.5, 0.0, 3.0)
    b.step("move", ("robot", "controltable", "sideboard"), t)
    b.wait(0.5)
    t = b.t
    b.move_arm(
        hand,
        {f"{side}_shoulder_pan_joint": -0.4 if side == "r" else 0.4, f"{side}_elbow_flex_joint": -0.5},
        2.5,
    )
    b.wait(0.3)
    b.put_object(name, b.tcp_now(hand))
    b.grasp(hand, name)
    b.wait(0.3)
    b.move_arm(hand, {f"{side}_shoulder_lift_joint": -0.2, f"{side}_elbow_flex_joint": -1.2}, 2.0)
    b.step("grasp", ("robot", hand, "sideboard", name), t)
    t = b.t
    b.drive(2.9, 6.1, -1.5, 4.0)
    b.step("move", ("robot", "sideboard", "controltable"), t)
    t = b.t
    b.move_arm(hand, {f"{side}_shoulder_lift_joint": 0.3, f"{side}_elbow_flex_joint": -0.6}, 2.0)
    b.wait(0.3)
    b.release(hand)
    b.wait(0.3)
    b.move_arm(hand, {f"{side}_shoulder_lift_joint": 0.3, f"{side}_elbow_flex_joint": -1.4}, 2.0)
    b.step("put-down", ("robot", hand, "controltable", name), t)
    b.wait(1.0)


@cache
def scenario() -> tuple[EpisodeBuilder, Episode]:
    b = EpisodeBuilder(robot())
    _pick_and_place(b)
    return b, b.build()


def _of(records, cls, **fields):
    return [r for r in records if isinstance(r, cls) and all(getattr(r, k) == v for k, v in fields.items())]


def _union(intervals: list[tuple[float, float]], gap: float = 1e-6) -> list[tuple[float, float]]:
    out: list[list[float]] = []
    for a, b in sorted(intervals):
        if out and a <= out[-1][1] + gap:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return [(a, b) for a, b in out]


# --------------------------------------------------------------- ground truth
def test_grasp_and_release_match_ground_truth() -> None:
    b, ep = scenario()
    records = segment_episode(ep, robot(), kitchen())
    found = _of(records, GraspRecord)
    assert [(g.kind, g.hand, g.object) for g in found] == [(e.kind, e.hand, e.object) for e in b.events]
    for g, e in zip(found, b.events, strict=True):
        assert abs(g.t_happen - e.t) <= 0.1
        assert g.episode_id == ep.meta.episode_id


def test_platform_segments_end_at_the_base_targets() -> None:
    b, ep = scenario()
    platform = _of(segment_episode(ep, robot(), kitchen()), PlatformRecord)
    assert len(platform) == len(b.base_targets)
    for rec, target in zip(platform, b.base_targets, strict=True):
        assert abs(rec.t_start - target.t) <= 0.011
        assert np.hypot(rec.pose_stop[0] - target.x, rec.pose_stop[1] - target.y) <= 0.05
    for prev, rec in zip(platform, platform[1:], strict=False):
        assert np.hypot(rec.pose_start[0] - prev.pose_stop[0], rec.pose_start[1] - prev.pose_stop[1]) <= 0.05


def test_platform_from_poses_alone_finds_the_same_straight_runs() -> None:
    b, _ = scenario()
    ep = b.build(with_targets=False)
    platform = _of(segment_episode(ep, robot(), kitchen()), PlatformRecord)
    assert len(platform) == len(b.base_targets)
    for rec, target in zip(platform, b.base_targets, strict=True):
        assert np.hypot(rec.pose_stop[0] - target.x, rec.pose_stop[1] - target.y) <= 0.05
        assert abs(rec.t_start - target.t) <= 0.15


def test_tcp_segments_cover_exactly_the_arm_motions() -> None:
    b, ep = scenario()
    records = segment_episode(ep, robot(), kitchen())
    moves = _of(records, EndEffectorRecord, hand="right")
    covered = _union([(r.t_start, r.t_stop) for r in moves])
    truth = _union(b.arm_motions["right"])
    assert len(covered) == len(truth)
    for (a, c), (ta, tc) in zip(covered, truth, strict=True):
        assert abs(a - ta) <= 0.1 and abs(c - tc) <= 0.1
    # segments of one motion touch: the TCP is sampled, not lost
    assert len(moves) > len(truth)
    for r in moves:
        assert r.range == "sideboard" or r.range == "controltable"
        assert len(r.position_start_world) == 3 and len(r.position_stop_base) == 3


def test_tcp_positions_are_forward_kinematics() -> None:
    _, ep = scenario()
    moves = _of(segment_episode(ep, robot(), kitchen()), EndEffectorRecord, hand="right")
    r = robot()
    for rec in moves[:3]:
        k = int(np.searchsorted(ep.t, rec.t_start))
        q = r.configurations(ep.joint_names, ep.joint_positions[k : k + 1], ep.base_poses[k : k + 1])
        assert np.allclose(r.tcp_positions(q, "right")[0], rec.position_start_world, atol=1e-9)
        assert np.allclose(r.tcp_in_arm_base(q, "right")[0], rec.position_start_base, atol=1e-9)


def test_segments_adapt_to_tcp_velocity() -> None:
    """A fast and a slow reach of the same path give about the same segments."""
    params = SegmentParams()
    counts = []
    for duration in (1.5, 6.0):
        b = EpisodeBuilder(robot())
        b.wait(0.5)
        b.move_arm("left", {"l_shoulder_pan_joint": 0.9, "l_elbow_flex_joint": -0.3}, duration)
        b.wait(0.5)
        moves = _of(segment_episode(b.build(), robot(), kitchen(), params=params), EndEffectorRecord)
        lengths = [np.linalg.norm(np.subtract(m.position_stop_base, m.position_start_base)) for m in moves]
        assert max(lengths) <= 2.5 * params.tcp_segment_distance_m
        counts.append(len(moves))
    assert counts[0] >= 2 and abs(counts[0] - counts[1]) <= 1


# ------------------------------------------------------------------ bad input
def test_empty_episode_gives_only_its_plan() -> None:
    _, ep = scenario()
    empty = dataclasses.replace(
        ep,
        t=np.zeros(0),
        joint_positions=np.zeros((0, len(ep.joint_names))),
        base_poses=np.zeros((0, 3)),
        base_targets=(),
        plan=(PlanStep("move", ("robot", "a", "b"), ep.t_start, ep.t_start + 1),),
    )
    records = segment_episode(empty, robot(), kitchen())
    assert [r.type for r in records] == ["action"]
    one = dataclasses.replace(
        empty, t=ep.t[:1], joint_positions=ep.joint_positions[:1], base_poses=ep.base_poses[:1]
    )
    assert [r.type for r in segment_episode(one, robot(), kitchen())] == ["action"]


def test_a_hand_that_never_moves_has_no_records() -> None:
    _, ep = scenario()
    records = segment_episode(ep, robot(), kitchen())
    assert _of(records, EndEffectorRecord, hand="left") == []
    assert _of(records, GraspRecord, hand="left") == []


def test_grasped_object_missing_from_the_map_is_unknown_not_dropped() -> None:
    b, ep = scenario()
    bare = dataclasses.replace(ep, objects=())
    records = segment_episode(bare, robot(), None)
    grasps = _of(records, GraspRecord)
    assert [(g.kind, g.object) for g in grasps] == [("grasp", UNKNOWN_OBJECT), ("release", UNKNOWN_OBJECT)]
    assert abs(grasps[0].t_happen - b.events[0].t) <= 0.1
    # the kitchen's first instance is the fallback, but it is far from this hand: still unknown
    records = segment_episode(bare, robot(), kitchen())
    assert {g.object for g in _of(records, GraspRecord)} == {UNKNOWN_OBJECT}


def test_kitchen_map_is_the_fallback_for_objects_the_episode_does_not_list() -> None:
    b, ep = scenario()
    grasp_t = b.events[0].t
    where = next(s.position for s in ep.objects if s.name == "vitaliscereal")
    k = kitchen()
    spec = dataclasses.replace(k.objects["vitaliscereal"], position=where)
    moved = dataclasses.replace(k, objects={**k.objects, "vitaliscereal": spec})
    records = segment_episode(dataclasses.replace(ep, objects=()), robot(), moved)
    grasp = _of(records, GraspRecord, kind="grasp")
    assert [g.object for g in grasp] == ["vitaliscereal"] and abs(grasp[0].t_happen - grasp_t) <= 0.1


def test_closing_on_nothing_is_no_grasp() -> None:
    b = EpisodeBuilder(robot())
    b.wait(0.5)
    b.grasp("left", "", close_to=0.0)
    b.wait(0.5)
    b.gripper("left", 1.0, 0.5)
    b.wait(0.5)
    assert _of(segment_episode(b.build(), robot(), kitchen()), GraspRecord) == []


def test_small_gripper_twitches_are_no_grasps() -> None:
    b = EpisodeBuilder(robot())
    b.wait(0.5)
    b.gripper("right", 0.97, 0.3)
    b.gripper("right", 1.0, 0.3)
    b.wait(0.5)
    assert _of(segment_episode(b.build(), robot(), kitchen()), GraspRecord) == []


def test_action_records_name_their_parameters() -> None:
    _, ep = scenario()
    plan = ep.plan + (PlanStep("juggle", ("robot", "balls"), ep.t_stop - 1, ep.t_stop, "failure"),)
    actions = [
        r
        for r in segment_episode(dataclasses.replace(ep, plan=plan), robot(), kitchen())
        if r.type == "action"
    ]
    grasp = next(a for a in actions if a.name == "grasp")
    assert grasp.parameter("object") == "vitaliscereal" and grasp.parameter("hand") == "right"
    assert grasp.parameter("location") == "sideboard"
    juggle = next(a for a in actions if a.name == "juggle")
    assert juggle.parameter_roles == ("parameter1", "parameter2") and juggle.outcome == "failure"


def test_action_records_take_their_parameter_meanings_from_the_domain(tmp_path: Path) -> None:
    """The look-up table is the action domain: another domain file names the parameters otherwise."""
    domain = tmp_path / "domain.toml"
    domain.write_text(
        '[roles]\nwho = { kind = "agent" }\nwith = { kind = "hand" }\nwhere = { kind = "facility" }\n'
        'what = { kind = "object" }\n[actions.grasp]\nparameters = ["who", "with", "where", "what"]\n',
        encoding="utf-8",
    )
    _, ep = scenario()
    records = segment_episode(ep, robot(), kitchen(), domain=load_domain(domain))
    grasp = next(r for r in records if r.type == "action" and r.name == "grasp")
    assert (
        grasp.parameter_roles == ("who", "with", "where", "what")
        and grasp.parameter("what") == "vitaliscereal"
    )
    move = next(r for r in records if r.type == "action" and r.name == "move")
    assert move.parameter_roles == ("parameter1", "parameter2", "parameter3")  # not in that domain


def test_real_pr2_bag_invents_no_grasps(pr2_bag: Path) -> None:
    from review_app.importers import import_rosbag

    episode = import_rosbag(pr2_bag, robot=robot()).episode
    records = segment_episode(episode, robot(), kitchen())
    assert _of(records, GraspRecord) == []
    for r in records:
        assert episode.t_start <= r.t_start <= r.t_stop <= episode.t_stop


# ----------------------------------------------------------------- properties
@st.composite
def scripts(draw: st.DrawFn) -> Episode:
    b = EpisodeBuilder(robot())
    b.wait(0.2)
    for _ in range(draw(st.integers(1, 5))):
        action = draw(st.sampled_from(["drive", "arm", "grip", "wait"]))
        hand = draw(st.sampled_from(["left", "right"]))
        if action == "drive":
            b.drive(
                draw(st.floats(2.0, 4.0)),
                draw(st.floats(5.0, 8.0)),
                draw(st.floats(-3, 3)),
                draw(st.floats(0.5, 3)),
            )
        elif action == "arm":
            side = hand[0]
            goal = {
                f"{side}_shoulder_pan_joint": draw(st.floats(-0.6, 0.6)),
                f"{side}_elbow_flex_joint": draw(st.floats(-1.8, -0.2)),
            }
            b.move_arm(hand, goal, draw(st.floats(0.3, 3)))
        elif action == "grip":
            b.gripper(hand, draw(st.floats(0.0, 1.0)), draw(st.floats(0.1, 1.0)))
        else:
            b.wait(draw(st.floats(0.05, 1.0)))
    b.wait(0.2)
    return b.build(with_targets=draw(st.booleans()))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scripts())
def test_records_are_ordered_and_segments_never_overlap(ep: Episode) -> None:
    records = segment_episode(ep, robot(), kitchen())
    keys = [(r.t_start, r.t_stop) for r in records]
    assert keys == sorted(keys)
    for r in records:
        assert r.t_start <= r.t_stop
        if r.type != "action":
            assert ep.t_start <= r.t_start and r.t_stop <= ep.t_stop
    groups = [_of(records, PlatformRecord)] + [
        _of(records, EndEffectorRecord, hand=h) for h in ("left", "right")
    ]
    for group in groups:
        for a, b in zip(group, group[1:], strict=False):
            assert b.t_start >= a.t_stop
    for hand in ("left", "right"):
        kinds = [g.kind for g in _of(records, GraspRecord, hand=hand)]
        assert all(k1 != k2 for k1, k2 in zip(kinds, kinds[1:], strict=False))  # grasp and release alternate


def test_a_synthetic_hour_is_segmented_consistently() -> None:
    b = synthetic_day(robot(), duration_s=240.0, seed=3)
    ep = b.build()
    records = segment_episode(ep, robot(), kitchen())
    found = _of(records, GraspRecord)
    assert [(g.kind, g.hand, g.object) for g in found] == [(e.kind, e.hand, e.object) for e in b.events]
    assert all(abs(g.t_happen - e.t) <= 0.1 for g, e in zip(found, b.events, strict=True))


# ------------------------------------------------------- against the simulator
SCENARIOS = ("pick_and_place", "green_cup", "failed_grasp", "table_setting", "cortex_follow", "day")


@cache
def simulated(name: str) -> Episode:
    from review_app.simulate import simulate

    if name == "day":  # a quarter of an hour of the generated day: pour, wipe, stir, shift, ...
        return simulate("day", seed=0, hours=0.25)
    return simulate(name, seed=0)


def _held_changes(ep: Episode) -> list[tuple[str, float, str, str]]:
    """Ground truth: (kind, t, hand, object) wherever an object's held_by changes."""
    out, last = [], {}
    for s in sorted(ep.objects, key=lambda s: s.t):
        before = last.get(s.name, "")
        if s.held_by != before:
            out.append(("grasp", s.t, s.held_by, s.name) if s.held_by else ("release", s.t, before, s.name))
        last[s.name] = s.held_by
    return sorted(out, key=lambda e: e[1])


@pytest.mark.parametrize("name", SCENARIOS)
def test_simulated_grasps_and_releases(name: str) -> None:
    ep = simulated(name)
    records = segment_episode(ep, robot(), load_kitchen(ep.meta.map))
    found = [(g.kind, g.t_happen, g.hand, g.object) for g in _of(records, GraspRecord)]
    truth = _held_changes(ep)
    assert [(k, h, o) for k, _, h, o in found] == [(k, h, o) for k, _, h, o in truth]
    keys = [(r.t_start, r.t_stop) for r in records]
    assert keys == sorted(keys)
    for group in [_of(records, PlatformRecord)] + [
        _of(records, EndEffectorRecord, hand=h) for h in ("left", "right")
    ]:
        assert all(b.t_start >= a.t_stop for a, b in zip(group, group[1:], strict=False))
    assert all(abs(a[1] - b[1]) <= 0.1 for a, b in zip(found, truth, strict=True))


@pytest.mark.parametrize("name", SCENARIOS)
def test_simulated_platform_segments_reach_their_targets(name: str) -> None:
    ep = simulated(name)
    platform = _of(segment_episode(ep, robot(), load_kitchen(ep.meta.map)), PlatformRecord)
    targets = sorted(ep.base_targets, key=lambda b: b.t)
    assert len(platform) == len(targets)
    aborted = [(s.t_start, s.t_stop) for s in ep.plan if s.name == "move" and s.outcome != "success"]
    for rec, target, nxt in zip(platform, targets, [*targets[1:], None], strict=True):
        assert abs(rec.t_start - target.t) <= 0.011
        superseded = nxt is not None and any(a <= nxt.t <= b + 0.011 for a, b in aborted)
        if not superseded:  # an aborted move never reaches its target
            assert np.hypot(rec.pose_stop[0] - target.x, rec.pose_stop[1] - target.y) <= 0.05


@pytest.mark.parametrize("name", SCENARIOS)
def test_simulated_tcp_segments_cover_exactly_the_arm_motion(name: str) -> None:
    ep = simulated(name)
    r = robot()
    records = segment_episode(ep, r, load_kitchen(ep.meta.map))
    model = r.model
    for hand in r.hands:
        joint = model.frames[model.getFrameId(r.hand(hand).tcp_frame)].parentJoint
        chain = set()
        while joint > 1:
            chain.add(model.names[joint])
            joint = model.parents[joint]
        cols = [k for k, n in enumerate(ep.joint_names) if n in chain]
        speed = np.max(np.abs(np.diff(ep.joint_positions[:, cols], axis=0)), axis=1) / np.diff(ep.t)
        # the TCP point's own motion (relative to the base): a wrist roll while pouring does not move it
        q = r.configurations(ep.joint_names, ep.joint_positions, ep.base_poses)
        tcp = r.tcp_in_arm_base(q, hand)
        tcp_speed = np.linalg.norm(np.diff(tcp, axis=0), axis=1) / np.diff(ep.t)
        moves = _of(records, EndEffectorRecord, hand=hand)
        spans = np.array([(m.t_start, m.t_stop) for m in moves]).reshape(-1, 2)
        mid = (ep.t[1:] + ep.t[:-1]) / 2
        inside = np.zeros(mid.shape, dtype=bool)
        for a, b in spans:
            inside |= (mid >= a - 0.1) & (mid <= b + 0.1)
        # every step where the TCP moves noticeably lies in a segment ...
        assert inside[tcp_speed > 0.005].all(), f"{hand}: TCP motion outside the TCP segments"
        # ... and no segment holds a still stretch longer than 0.3 s
        for a, b in spans:
            still = (mid > a) & (mid < b) & (speed < 1e-4)
            run_starts, run_stops = (
                np.flatnonzero(np.diff(np.r_[0, still.astype(int), 0]) == 1),
                np.flatnonzero(np.diff(np.r_[0, still.astype(int), 0]) == -1),
            )
            assert all(ep.t[e] - ep.t[s] <= 0.3 for s, e in zip(run_starts, run_stops, strict=True))


def test_segmentation_benchmark_smoke() -> None:
    from benchmarks import segmentation

    figures = segmentation.run(quick=True)
    assert figures["samples"] > 10_000 and figures["records"] > 0
    assert figures["segment_samples_per_s_cpu"] > 0 and figures["peak_memory_mb_per_hour_episode"] > 0


def test_tightening_a_grip_is_no_second_grasp_and_a_slip_is_a_release() -> None:
    b = EpisodeBuilder(robot())
    b.wait(0.5)
    b.put_object("greencup", b.tcp_now("right"))
    b.grasp("right", "greencup", close_to=0.6)
    b.wait(0.3)
    b.gripper("right", 0.4, 0.3)  # tighter
    b.wait(0.3)
    b.gripper("right", 0.0, 0.3)  # the cup slips out: the fingers meet
    b.wait(0.5)
    grasps = _of(segment_episode(b.build(), robot(), kitchen()), GraspRecord)
    assert [(g.kind, g.object) for g in grasps] == [("grasp", "greencup"), ("release", "greencup")]
    assert abs(grasps[1].t_happen - b.t + 0.5) <= 0.1


def test_sensor_noise_does_not_merge_motions_or_invent_events() -> None:
    b, ep = scenario()
    rng = np.random.default_rng(7)
    noisy = dataclasses.replace(
        ep,
        joint_positions=ep.joint_positions + rng.normal(0.0, 1e-4, ep.joint_positions.shape),
        base_poses=ep.base_poses + rng.normal(0.0, 1e-4, ep.base_poses.shape),
    )
    for with_targets in (True, False):
        records = segment_episode(
            noisy if with_targets else dataclasses.replace(noisy, base_targets=()), robot(), kitchen()
        )
        found = _of(records, GraspRecord)
        assert [(g.kind, g.object) for g in found] == [(e.kind, e.object) for e in b.events]
        assert all(abs(g.t_happen - e.t) <= 0.1 for g, e in zip(found, b.events, strict=True))
        assert _of(records, EndEffectorRecord, hand="left") == []
        covered = _union([(r.t_start, r.t_stop) for r in _of(records, EndEffectorRecord, hand="right")])
        truth = b.arm_motions["right"]
        assert len(covered) == len(truth)
        for (a, c), (ta, tc) in zip(covered, truth, strict=True):
            assert ta - 0.05 <= a <= ta + 0.4 and tc - 0.4 <= c <= tc + 0.05
        assert len(_of(records, PlatformRecord)) == len(b.base_targets)


def test_progress_reaches_its_total() -> None:
    _, ep = scenario()
    calls: list[tuple[str, int, int]] = []
    segment_episode(
        ep, robot(), kitchen(), progress=lambda stage, done, total: calls.append((stage, done, total))
    )
    assert calls and calls[-1][1] == calls[-1][2] and all(stage == "segment" for stage, _, _ in calls)
    assert [done for _, done, _ in calls] == sorted(done for _, done, _ in calls)
