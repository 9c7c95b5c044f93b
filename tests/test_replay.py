"""Replay data: what the viewer draws must agree with the robot model and the log."""

from __future__ import annotations

import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pinocchio as pin
import pytest

from review_app.episode.model import Episode, EpisodeMeta, ObjectState, PlanStep
from review_app.robot.model import Robot, load_robot
from review_app.viewer.replay import Replay, _wxyz_batch, wxyz_from_rotation


def demo_like_episode(robot: Robot, n: int) -> Episode:
    """A base drive then an arm reach, like the demo's pick (no simulator needed)."""
    names = robot.required_joints
    t = 1.7e9 + np.arange(n) / 100.0
    positions = np.zeros((n, len(names)))
    half = n // 2
    s = np.clip((np.arange(n) - half) / max(n - half, 1), 0.0, 1.0)
    for joint, target in (
        ("r_shoulder_lift_joint", 0.6),
        ("r_elbow_flex_joint", -1.2),
        ("r_wrist_flex_joint", -0.6),
    ):
        positions[:, names.index(joint)] = target * (3 * s**2 - 2 * s**3)
    drive = np.clip(np.arange(n) / max(half, 1), 0.0, 1.0)
    base = np.column_stack([1.5 + 1.9 * drive, np.full(n, 7.0), 0.3 * drive])
    meta = EpisodeMeta("replay", "pr2", "armar3", "", "", float(t[0]))
    return Episode(meta, t, names, positions, base)


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def replay(robot):
    return Replay(demo_like_episode(robot, 400), robot)


def test_link_poses_compose_to_world_fk(robot, replay):
    """Base pose times a link's pose relative to the base equals the link's world pose."""
    ep = replay.episode
    for i in (0, 150, 399):
        poses = replay.link_poses(float(ep.t[i]))
        q = robot.configurations(ep.joint_names, ep.joint_positions[i : i + 1], ep.base_poses[i : i + 1])[0]
        data = robot.model.createData()
        pin.forwardKinematics(robot.model, data, q)
        w, x, y, z = poses.base_wxyz
        t_world_base = pin.SE3(pin.Quaternion(w, x, y, z).matrix(), poses.base_position)
        for k, j in enumerate(replay.joint_ids):
            w, x, y, z = poses.wxyzs[k]
            t_base_joint = pin.SE3(pin.Quaternion(w, x, y, z).matrix(), poses.positions[k])
            composed = t_world_base * t_base_joint
            assert np.allclose(composed.translation, data.oMi[j].translation, atol=1e-9)
            assert np.allclose(composed.rotation, data.oMi[j].rotation, atol=1e-6)  # drawing precision


def test_link_poses_from_many_tabs_at_once_match_one_at_a_time(replay):
    """Every tab's seeks share one Replay; concurrent FK must not mix frames."""
    times = [float(t) for t in replay.t[::9]]
    expected = [replay.link_poses(t) for t in times]
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads as often as possible, to provoke a mix-up
    try:
        with ThreadPoolExecutor(max_workers=8) as pool:
            got = list(pool.map(replay.link_poses, times * 6))
    finally:
        sys.setswitchinterval(interval)
    for want, poses in zip(expected * 6, got, strict=True):
        assert np.array_equal(poses.positions, want.positions)
        assert np.array_equal(poses.wxyzs, want.wxyzs)
        assert np.array_equal(poses.base_position, want.base_position)


def test_shared_replay_arrays_are_read_only(replay):
    for name, array in {
        "base_path": replay.base_path,
        "path_t": replay.path_t,
        **{f"tcp_paths[{h}]": a for h, a in replay.tcp_paths.items()},
        **{f"speed_series[{k}]": a for k, a in replay.speed_series().items()},
    }.items():
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 0.0
        assert not array.flags.writeable, name
    assert replay.speed_series()["base"] is replay.speed_series()["base"], "computed once"


def test_quaternion_batch_matches_pinocchio():
    rng = np.random.default_rng(3)
    rotations = np.array([pin.Quaternion(*rng.normal(size=4)).normalized().matrix() for _ in range(200)])
    ours = _wxyz_batch(rotations)
    theirs = np.array([wxyz_from_rotation(r) for r in rotations])
    # q and -q are the same rotation
    assert np.allclose(np.abs(np.sum(ours * theirs, axis=1)), 1.0, atol=1e-9)


def test_index_at_clamps_and_picks_last_sample_before(replay):
    t = replay.t
    assert replay.index_at(t[0] - 10) == 0
    assert replay.index_at(t[-1] + 10) == len(t) - 1
    assert replay.index_at(t[10] + 0.001) == 10


def test_base_span_lies_on_the_logged_path(replay):
    ep = replay.episode
    span = replay.base_span(float(ep.t[50]), float(ep.t[120]))
    assert np.allclose(span[0, :2], ep.base_poses[50, :2])
    assert np.linalg.norm(span[-1, :2] - ep.base_poses[120, :2]) < 0.02


def test_speed_series_shows_the_base_stopping(replay):
    speeds = replay.speed_series()
    n = len(speeds["t"])
    assert speeds["base"][: n // 3].mean() > 0.5  # driving 1.9 m in 2 s
    assert speeds["base"][-n // 4 :].max() < 1e-6  # parked while the arm reaches
    assert speeds["tcp_right"][-n // 4 :].max() > 0.01


def test_objects_follow_their_states_and_timeline_marks(robot):
    names = robot.required_joints
    n = 101
    t = 100.0 + np.arange(n) / 10.0
    meta = EpisodeMeta("e", "pr2", "armar3", "", "", 100.0)
    states = (
        ObjectState(100.0, "cup", (1.0, 0.0, 1.0), "table", "green"),
        ObjectState(102.0, "cup", (1.0, 0.0, 1.0), "", "green", held_by="right"),
        ObjectState(104.0, "cup", (2.0, 0.0, 1.0), "", "green", held_by="right"),
        ObjectState(105.0, "cup", (2.0, 0.0, 0.9), "sink", "green"),
    )
    ep = Episode(
        meta,
        t,
        names,
        np.zeros((n, len(names))),
        np.zeros((n, 3)),
        plan=(PlanStep("grasp", ("robot", "right", "table", "cup"), 101.0, 102.0),),
        objects=states,
    )
    replay = Replay(ep, robot)
    assert np.allclose(replay.object_positions(101.0)["cup"], (1.0, 0.0, 1.0))
    assert np.allclose(replay.object_positions(103.0)["cup"], (1.5, 0.0, 1.0))  # carried: interpolated
    assert np.allclose(replay.object_positions(109.0)["cup"], (2.0, 0.0, 0.9))
    kinds = [(m.kind, round(m.t, 3)) for m in replay.timeline_marks()]
    assert kinds == [("action", 101.0), ("grasp", 102.0), ("release", 105.0)]
