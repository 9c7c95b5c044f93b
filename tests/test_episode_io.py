"""The native episode file: round trip, standard readers, bad files, truncation, info."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import SeekingReader, make_reader
from mcap.stream_reader import StreamReader
from mcap.well_known import SchemaEncoding
from mcap.writer import CompressionType
from mcap_ros2.decoder import DecoderFactory
from mcap_ros2.writer import Writer as Ros2Writer

from review_app.cli.program import main
from review_app.episode.mcap import (
    YAW_STEP_RAD,
    episode_summary,
    ns_to_seconds,
    read_episode,
    reader,
    seconds_to_ns,
    units,
    walker,
    write_episode,
    writer,
)
from review_app.episode.mcap.format import JOINT_STATE_MSGDEF, TF_MESSAGE_MSGDEF
from review_app.episode.model import (
    OUTCOMES,
    BaseTarget,
    CausalEvent,
    Episode,
    EpisodeMeta,
    ObjectState,
    PlanStep,
    fill_nonfinite,
)
from review_app.errors import EpisodeFileError
from review_app.robot.model import load_robot

T0 = 1_490_757_888.011  # the paper's grasp time, 2017-03-29 03:24:48 UTC


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def make_episode(robot, n: int = 300, *, seed: int = 0, t0: float = T0, theta0: float = 2.5) -> Episode:
    """A few seconds of smooth PR2 motion with plan steps, objects, causal events, targets."""
    names = robot.required_joints
    rng = np.random.default_rng(seed)
    t = t0 + np.arange(n) * 0.01
    positions = np.cumsum(rng.normal(scale=0.01, size=(n, len(names))), axis=0)
    # The base turns through +-pi (yaw must unwrap) and drives a curve.
    theta = theta0 + np.linspace(0.0, 1.5, n)
    base = np.column_stack([2.0 + np.cos(theta), 7.0 + np.sin(theta), theta])
    plan = (
        PlanStep("move", ("sideboard",), float(t[0]), float(t[n // 3])),
        PlanStep("grasp", ("vitaliscereal", "right"), float(t[n // 3]), float(t[n // 2]), "failure"),
        PlanStep("grasp", ("vitaliscereal", "right"), float(t[n // 2]), float(t[-1])),
    )
    objects = (
        ObjectState(float(t[0]), "vitaliscereal", (3.4, 7.0, 0.95), "sideboard", "vitalis", "", "cereal"),
        ObjectState(float(t[n // 2]), "vitaliscereal", (3.31, 7.02, 1.01), "", "vitalis", "right", "cereal"),
    )
    causal = (
        CausalEvent(float(t[n // 30]), "battery low", ("battery level 14 %",)),
        CausalEvent(float(t[n // 15]), "alarm"),
    )
    targets = (BaseTarget(float(t[0]), 3.0, 6.5, math.pi / 2), BaseTarget(float(t[n // 4]), 3.2, 6.6, -0.25))
    meta = EpisodeMeta(
        "ep-001", "pr2", "armar3", "pick_and_place", "bring the cereal", float(t[0]), "Europe/Berlin"
    )
    return Episode(meta, t, names, positions, base, plan, objects, causal, targets)


def on_yaw_grid(theta: np.ndarray) -> np.ndarray:
    return np.rint(theta / YAW_STEP_RAD) * YAW_STEP_RAD


def assert_same(a: Episode, b: Episode) -> None:
    assert a.meta == b.meta
    assert a.joint_names == b.joint_names
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.joint_positions, b.joint_positions)
    np.testing.assert_array_equal(a.base_poses, b.base_poses)
    assert a.plan == b.plan
    assert a.objects == b.objects
    assert a.causal == b.causal
    assert a.base_targets == b.base_targets


# ------------------------------------------------------------- round trip
def test_round_trip_is_exact_up_to_one_rounding_and_idempotent(robot, tmp_path):
    ep = make_episode(robot)
    write_episode(ep, tmp_path / "a.mcap")
    back = read_episode(tmp_path / "a.mcap", robot=robot)
    assert back.warnings == ()
    assert back.meta == ep.meta
    # Epoch times and joint values come back bit for bit.
    np.testing.assert_array_equal(back.t, ep.t)
    np.testing.assert_array_equal(back.joint_positions, ep.joint_positions)
    np.testing.assert_array_equal(back.base_poses[:, :2], ep.base_poses[:, :2])
    # Yaw goes through a quaternion: it comes back on the 2*pi/2**34 grid, still unwrapped past +pi.
    np.testing.assert_array_equal(back.base_poses[:, 2], on_yaw_grid(ep.base_poses[:, 2]))
    assert np.max(np.abs(back.base_poses[:, 2] - ep.base_poses[:, 2])) <= YAW_STEP_RAD / 2 + 1e-15
    assert back.base_poses[-1, 2] > math.pi
    assert back.plan == ep.plan
    assert back.objects == ep.objects
    assert back.causal == ep.causal
    assert back.base_targets == ep.base_targets
    # A second round trip changes nothing, down to the bytes of the file.
    write_episode(back, tmp_path / "b.mcap")
    assert (tmp_path / "a.mcap").read_bytes() == (tmp_path / "b.mcap").read_bytes()
    assert_same(read_episode(tmp_path / "b.mcap"), back)


def test_round_trip_of_small_times_and_yaw_outside_pi(robot, tmp_path):
    """Times near 0 (a relative clock) and a first yaw beyond pi still reach a fixed point."""
    ep = make_episode(robot, n=50, t0=0.123456789123, theta0=7.0)
    write_episode(ep, tmp_path / "a.mcap")
    once = read_episode(tmp_path / "a.mcap")
    assert np.max(np.abs(once.t - ep.t)) <= 0.5e-9
    # a continuous yaw keeps its whole turns
    np.testing.assert_array_equal(once.base_poses[:, 2], on_yaw_grid(ep.base_poses[:, 2]))
    write_episode(once, tmp_path / "b.mcap")
    assert (tmp_path / "a.mcap").read_bytes() == (tmp_path / "b.mcap").read_bytes()
    assert_same(read_episode(tmp_path / "b.mcap"), once)


def test_wrapped_yaw_stays_wrapped(robot, tmp_path):
    """The simulator keeps yaw in [-pi, pi): crossing pi must not come back unwrapped."""
    ep = make_episode(robot, n=100)
    theta = (ep.base_poses[:, 2] + math.pi) % (2 * math.pi) - math.pi
    assert np.any(np.diff(theta) < -6)  # it does cross
    base = np.column_stack([ep.base_poses[:, :2], theta])
    wrapped = Episode(ep.meta, ep.t, ep.joint_names, ep.joint_positions, base)
    write_episode(wrapped, tmp_path / "w.mcap")
    back = read_episode(tmp_path / "w.mcap")
    np.testing.assert_array_equal(back.base_poses[:, 2], on_yaw_grid(theta))
    write_episode(back, tmp_path / "w2.mcap")
    assert (tmp_path / "w.mcap").read_bytes() == (tmp_path / "w2.mcap").read_bytes()


@settings(max_examples=300, deadline=None)
@given(st.floats(min_value=-4e9, max_value=4e9, allow_nan=False))
def test_time_rounding_is_idempotent(t):
    ns = seconds_to_ns(t)
    assert units._ns(t) == ns and units._sec(int(ns)) == ns_to_seconds(ns)
    assert abs(int(ns) - t * 1e9) <= 0.5 + abs(t) * 1e9 * 2**-52
    assert seconds_to_ns(ns_to_seconds(ns)) == ns
    if abs(t) > 1e7:  # float64 spacing > 1 ns: epoch times come back exactly
        assert float(ns_to_seconds(ns)) == t


@settings(max_examples=200, deadline=None)
@given(
    st.floats(min_value=-50.0, max_value=50.0, allow_nan=False), st.floats(min_value=-1e-2, max_value=1e-2)
)
def test_yaw_grid_is_a_fixed_point(theta0, dtheta):
    theta = np.array([theta0, theta0 + dtheta, theta0 + 2 * dtheta])
    steps = units._wrap_steps(units._yaw_steps(theta))
    half = steps * (YAW_STEP_RAD / 2)
    yaw = units._yaw_from_quaternion(np.zeros(3), np.zeros(3), np.sin(half), np.cos(half))
    # read back: same heading on the grid, unwrapped, first sample in [-pi, pi)
    assert -math.pi <= yaw[0] < math.pi
    np.testing.assert_allclose(np.diff(yaw), np.diff(theta), atol=2 * YAW_STEP_RAD)
    assert abs(math.remainder(yaw[0] - theta0, 2 * math.pi)) <= YAW_STEP_RAD
    again = units._wrap_steps(units._yaw_steps(yaw))
    np.testing.assert_array_equal(again, steps)


_text = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=12)


@st.composite
def episodes(draw):
    n = draw(st.integers(1, 40))
    names = tuple(draw(st.lists(_text, max_size=4, unique=True)))
    t0 = draw(st.floats(1e9, 2e9))
    gaps = draw(st.lists(st.floats(1e-6, 5.0), min_size=n - 1, max_size=n - 1))
    t = t0 + np.concatenate([[0.0], np.cumsum(gaps)])
    finite = st.floats(-1e6, 1e6, allow_nan=False)
    positions = np.array(
        draw(st.lists(st.lists(finite, min_size=len(names), max_size=len(names)), min_size=n, max_size=n))
    )
    base = np.array(draw(st.lists(st.tuples(finite, finite, st.floats(-20.0, 20.0)), min_size=n, max_size=n)))
    times = st.floats(t0 - 100.0, float(t[-1]) + 100.0)
    plan = tuple(
        PlanStep(name, tuple(params), a, a + d, outcome)
        for name, params, a, d, outcome in draw(
            st.lists(
                st.tuples(
                    _text, st.lists(_text, max_size=3), times, st.floats(0.0, 50.0), st.sampled_from(OUTCOMES)
                ),
                max_size=4,
            )
        )
    )
    objects = tuple(
        ObjectState(tt, name, (x, y, z), fac, ch, held, kind)
        for tt, name, x, y, z, fac, ch, held, kind in draw(
            st.lists(st.tuples(times, _text, finite, finite, finite, _text, _text, _text, _text), max_size=4)
        )
    )
    causal = tuple(
        CausalEvent(tt, e, tuple(c))
        for tt, e, c in draw(st.lists(st.tuples(times, _text, st.lists(_text, max_size=2)), max_size=3))
    )
    targets = tuple(
        BaseTarget(tt, x, y, th)
        for tt, x, y, th in draw(st.lists(st.tuples(times, finite, finite, finite), max_size=3))
    )
    meta = EpisodeMeta(
        draw(_text), draw(_text), draw(_text), draw(_text), draw(_text), float(t[0]), "UTC", draw(_text)
    )
    return Episode(
        meta, t, names, positions.reshape(n, len(names)), base.reshape(n, 3), plan, objects, causal, targets
    )


@settings(max_examples=40, deadline=None)
@given(episodes())
def test_any_episode_reaches_a_fixed_point_after_one_round_trip(tmp_path_factory, ep):
    folder = tmp_path_factory.mktemp("rt")
    write_episode(ep, folder / "a.mcap")
    once = read_episode(folder / "a.mcap")
    np.testing.assert_array_equal(once.t, ep.t)  # epoch times: exact
    np.testing.assert_array_equal(once.joint_positions, ep.joint_positions)
    np.testing.assert_array_equal(once.base_poses[:, :2], ep.base_poses[:, :2])
    heading = np.angle(np.exp(1j * (once.base_poses[:, 2] - ep.base_poses[:, 2])))
    assert np.all(np.abs(heading) <= YAW_STEP_RAD)
    assert once.plan == ep.plan and once.objects == ep.objects
    assert once.causal == ep.causal and once.base_targets == ep.base_targets
    assert once.meta == ep.meta and once.joint_names == ep.joint_names
    write_episode(once, folder / "b.mcap")
    assert (folder / "a.mcap").read_bytes() == (folder / "b.mcap").read_bytes()


# ----------------------------------------------------- standard readers
def test_file_opens_with_the_plain_mcap_reader_and_standard_ros2_decoder(robot, tmp_path):
    ep = make_episode(robot)
    path = tmp_path / "ep.mcap"
    write_episode(ep, path)
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        assert header.profile == "ros2"
        summary = reader.get_summary()
        assert summary is not None
        topics = {c.topic: c for c in summary.channels.values()}
        assert set(topics) == {"/joint_states", "/tf", "/plan", "/objects", "/causal", "/base_target"}
        schemas = summary.schemas
        assert schemas[topics["/joint_states"].schema_id].name == "sensor_msgs/msg/JointState"
        assert schemas[topics["/joint_states"].schema_id].encoding == SchemaEncoding.ROS2
        assert schemas[topics["/tf"].schema_id].name == "tf2_msgs/msg/TFMessage"
        for topic in ("/plan", "/objects", "/causal", "/base_target"):
            schema = schemas[topics[topic].schema_id]
            assert schema.encoding == "jsonschema" and topics[topic].message_encoding == "json"
            assert json.loads(schema.data)["type"] == "object"
        counts = summary.statistics.channel_message_counts
        assert counts[topics["/joint_states"].id] == ep.n_samples
        assert counts[topics["/plan"].id] == len(ep.plan)
        (meta,) = list(reader.iter_metadata())
        assert meta.name == "review_app.episode"
        assert meta.metadata["robot"] == "pr2" and meta.metadata["map"] == "armar3"
        assert meta.metadata["format_version"] == "1"
        assert int(meta.metadata["start_time_ns"]) == seconds_to_ns(ep.meta.start_time)

        joints, tfs = [], []
        for _, channel, message, decoded in reader.iter_decoded_messages(topics=["/joint_states", "/tf"]):
            if channel.topic == "/joint_states":
                stamp = decoded.header.stamp.sec * 10**9 + decoded.header.stamp.nanosec
                assert stamp == message.log_time
                assert tuple(decoded.name) == ep.joint_names
                joints.append((stamp, list(decoded.position)))
            else:
                (tr,) = decoded.transforms
                assert tr.header.frame_id == "map" and tr.child_frame_id == "base_footprint"
                q = tr.transform.rotation
                tfs.append((tr.transform.translation.x, tr.transform.translation.y, 2 * math.atan2(q.z, q.w)))
        stamps = np.array([s for s, _ in joints])
        np.testing.assert_array_equal(stamps, seconds_to_ns(ep.t))
        np.testing.assert_array_equal(np.array([p for _, p in joints]), ep.joint_positions)
        tf = np.array(tfs)
        np.testing.assert_array_equal(tf[:, :2], ep.base_poses[:, :2])
        np.testing.assert_allclose(np.unwrap(tf[:, 2]), ep.base_poses[:, 2], atol=1e-9)

        plan = [json.loads(m.data) for _, _, m in reader.iter_messages(topics=["/plan"])]
        assert [p["name"] for p in plan] == ["move", "grasp", "grasp"]
        assert plan[1]["parameters"] == ["vitaliscereal", "right"] and plan[1]["outcome"] == "failure"
        assert plan[1]["t_stop_ns"] == seconds_to_ns(ep.plan[1].t_stop)
        objects = [json.loads(m.data) for _, _, m in reader.iter_messages(topics=["/objects"])]
        assert objects[1]["held_by"] == "right" and objects[1]["position"]["z"] == 1.01
        causal = [json.loads(m.data) for _, _, m in reader.iter_messages(topics=["/causal"])]
        assert causal[0] == {
            "t_ns": seconds_to_ns(ep.causal[0].t),
            "event": "battery low",
            "causes": ["battery level 14 %"],
        }


def test_file_validates_and_its_indexes_work(robot, tmp_path, monkeypatch):
    """CRCs check out, and a time-window query through the chunk and message indexes finds the samples."""
    monkeypatch.setattr(writer, "_CHUNK_BYTES", 16 * 1024)
    ep = make_episode(robot)
    path = tmp_path / "ep.mcap"
    write_episode(ep, path)
    with path.open("rb") as f:
        kinds = [type(r).__name__ for r in StreamReader(f, validate_crcs=True).records]
    assert kinds.count("Message") == 2 * ep.n_samples + 9 and kinds.count("Chunk") == 0
    assert kinds[-1] == "Footer" and "DataEnd" in kinds
    with path.open("rb") as f:
        reader = SeekingReader(f, validate_crcs=True)
        assert len(reader.get_summary().chunk_indexes) > 3
        lo, hi = (int(v) for v in seconds_to_ns(ep.t[[100, 150]]))
        got = [
            m.log_time
            for _, _, m in reader.iter_messages(topics=["/joint_states"], starting_at=lo, ending_before=hi)
        ]
    np.testing.assert_array_equal(got, seconds_to_ns(ep.t[100:150]))


def _ros2_file(
    path: Path,
    frames,
    *,
    compression=CompressionType.ZSTD,
    topics=("/joint_states", "/tf"),
    with_velocity=False,
    parent="map",
):
    """Write a file with the standard mcap_ros2 writer: frames = (stamp_ns, names, positions, tf_stamp, pose)."""
    with path.open("wb") as f:
        w = Ros2Writer(f, compression=compression)
        js = w.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE_MSGDEF)
        tf = w.register_msgdef("tf2_msgs/msg/TFMessage", TF_MESSAGE_MSGDEF)
        for stamp, names, positions, tf_stamp, pose in frames:
            if "/joint_states" in topics:
                msg = {
                    "header": {"stamp": {"sec": stamp // 10**9, "nanosec": stamp % 10**9}, "frame_id": ""},
                    "name": list(names),
                    "position": list(positions),
                    "velocity": [0.5] * len(names) if with_velocity else [],
                    "effort": [-1.0] * len(names) if with_velocity else [],
                }
                w.write_message("/joint_states", js, msg, log_time=stamp)
            if "/tf" in topics and tf_stamp is not None:
                x, y, th = pose
                tr = {
                    "header": {
                        "stamp": {"sec": tf_stamp // 10**9, "nanosec": tf_stamp % 10**9},
                        "frame_id": parent,
                    },
                    "child_frame_id": "base_footprint",
                    "transform": {
                        "translation": {"x": x, "y": y, "z": 0.0},
                        "rotation": {"x": 0.0, "y": 0.0, "z": math.sin(th / 2), "w": math.cos(th / 2)},
                    },
                }
                w.write_message("/tf", tf, {"transforms": [tr]}, log_time=tf_stamp)
        w.finish()


def _frames(robot, n=40, *, tf_offset_ns=0):
    names = robot.required_joints
    out = []
    for i in range(n):
        stamp = 1_700_000_000 * 10**9 + i * 10_000_000
        out.append((stamp, names, [0.01 * i] * len(names), stamp + tf_offset_ns, (0.1 * i, 0.0, 0.05 * i)))
    return out


def test_reads_a_file_written_by_the_standard_ros2_writer(robot, tmp_path):
    path = tmp_path / "ros2.mcap"
    _ros2_file(path, _frames(robot), compression=CompressionType.NONE)
    ep = read_episode(path, robot=robot)
    assert ep.n_samples == 40 and ep.joint_names == robot.required_joints
    np.testing.assert_allclose(ep.joint_positions[:, 0], 0.01 * np.arange(40))
    np.testing.assert_allclose(ep.base_poses[:, 2], 0.05 * np.arange(40), atol=1e-9)
    assert ep.meta.robot == "pr2" and ep.meta.source == "mcap" and ep.meta.episode_id == "ros2"
    assert ep.plan == ()


def test_joint_states_with_velocity_and_effort_decode_in_bulk(robot, tmp_path):
    path = tmp_path / "real.mcap"
    _ros2_file(path, _frames(robot), with_velocity=True)
    scan, ep = reader._scan(path, robot)
    assert {layout.kind for layout in scan.fast.values()} == {"js", "tf"}  # the bulk path took them
    np.testing.assert_array_equal(ep.joint_positions, np.array([f[2] for f in _frames(robot)]))


def test_base_pose_on_other_stamps_is_interpolated_onto_joint_times(robot, tmp_path):
    path = tmp_path / "offset.mcap"
    _ros2_file(path, _frames(robot, tf_offset_ns=5_000_000))  # tf 5 ms after each joint state
    ep = read_episode(path)
    # x = 10 m/s * (t - 5 ms) between tf samples; held at the first tf pose before it
    expected_x = np.maximum(0.0, 0.1 * np.arange(40) - 0.05)
    np.testing.assert_allclose(ep.base_poses[:, 0], expected_x, atol=1e-12)
    np.testing.assert_allclose(ep.base_poses[1:, 2], 0.05 * np.arange(1, 40) - 0.025, atol=1e-9)


def test_joint_states_naming_different_joints_are_merged(robot, tmp_path):
    names = robot.required_joints
    frames = []
    for i in range(10):
        stamp = 1_700_000_000 * 10**9 + i * 10_000_000
        sub = names[:10] if i % 2 == 0 else names[10:]
        frames.append((stamp, sub, [float(i)] * len(sub), stamp, (0.0, 0.0, 0.0)))
    path = tmp_path / "split.mcap"
    _ros2_file(path, frames)
    ep = read_episode(path)
    assert set(ep.joint_names) == set(names)
    # each joint holds its last published value; leading gaps take the first
    np.testing.assert_array_equal(ep.joint(names[0]), [0, 0, 2, 2, 4, 4, 6, 6, 8, 8])
    np.testing.assert_array_equal(ep.joint(names[15]), [1, 1, 1, 3, 3, 5, 5, 7, 7, 9])


# ------------------------------------------------------------- bad files
def test_not_mcap_is_refused(tmp_path):
    path = tmp_path / "notes.mcap"
    path.write_text("grasp vitaliscereal 1490757888 03/28/17 23:24:48.011\n")
    with pytest.raises(EpisodeFileError, match=r"notes\.mcap is not an MCAP file"):
        read_episode(path)


def test_empty_file_is_refused(tmp_path):
    path = tmp_path / "empty.mcap"
    path.write_bytes(b"")
    with pytest.raises(EpisodeFileError, match=r"empty\.mcap is empty \(0 bytes\)"):
        read_episode(path)


def test_missing_file_is_refused(tmp_path):
    with pytest.raises(EpisodeFileError, match="cannot open episode file .*nope.mcap"):
        read_episode(tmp_path / "nope.mcap")


def test_missing_required_channel_is_named(robot, tmp_path):
    path = tmp_path / "no_tf.mcap"
    _ros2_file(path, _frames(robot), topics=("/joint_states",))
    with pytest.raises(
        EpisodeFileError, match=r"required channels missing: /tf \(channels present: /joint_states\)"
    ):
        read_episode(path)


def test_base_pose_without_map_frame_is_refused_with_the_frames_found(robot, tmp_path):
    path = tmp_path / "odom.mcap"
    _ros2_file(path, _frames(robot), parent="odom_combined")
    with pytest.raises(
        EpisodeFileError,
        match=r"/tf has no transform map -> base_footprint \(into base_footprint: odom_combined -> base_footprint; "
        r"0 other transforms\); .*review-app import",
    ):
        read_episode(path)


def test_nan_and_inf_positions_are_filled_as_import_fills_them(robot, tmp_path):
    frames = _frames(robot)
    names = frames[0][1]
    for i, value in ((7, float("nan")), (8, float("inf"))):
        stamp, _, positions, tf_stamp, pose = frames[i]
        positions = list(positions)
        positions[3] = value
        frames[i] = (stamp, names, positions, tf_stamp, pose)
    path = tmp_path / "nan.mcap"
    _ros2_file(path, frames)
    ep = read_episode(path)
    # the neighbours were 0.06 and 0.09: linear in time between them, as `review-app import` fills
    np.testing.assert_allclose(ep.joint(names[3])[6:10], [0.06, 0.07, 0.08, 0.09])
    (warning,) = ep.warnings
    assert warning.startswith(
        f"nan.mcap: /joint_states: joint positions that were NaN or infinite, interpolated from their "
        f"neighbours: {names[3]} (2) (the first at message 7 "
    )


def test_shared_repair_fills_from_finite_neighbours_and_names_empty_columns():
    values = np.array(
        [[np.nan, 1.0, np.nan], [2.0, np.inf, np.nan], [np.nan, 3.0, np.nan], [4.0, 5.0, np.nan]]
    )
    repair = fill_nonfinite(np.array([0.0, 1.0, 2.0, 3.0]), values)
    np.testing.assert_array_equal(repair.values[:, :2], [[2.0, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 5.0]])
    assert repair.n_filled.tolist() == [2, 1, 0] and repair.empty.tolist() == [False, False, True]
    assert np.isnan(values[0, 0])  # a copy: the input is left as it was


def test_a_joint_without_one_finite_value_is_left_out(robot, tmp_path):
    frames = [(s, n, [float("nan")] + list(p[1:]), ts, pose) for s, n, p, ts, pose in _frames(robot)]
    path = tmp_path / "dead.mcap"
    _ros2_file(path, frames)
    ep = read_episode(path, robot=robot)
    gone = frames[0][1][0]
    assert gone not in ep.joint_names and len(ep.joint_names) == len(frames[0][1]) - 1
    assert (
        f"dead.mcap: /joint_states: not one finite position for {gone}: left out of the episode"
        in ep.warnings[0]
    )
    assert any(f"held at its default value: {gone} = 0" in w for w in ep.warnings)


def test_nan_base_poses_are_filled_and_an_all_nan_base_refused(robot, tmp_path):
    frames = _frames(robot)
    frames[5] = frames[5][:4] + ((float("nan"), 0.0, 0.25),)
    path = tmp_path / "base.mcap"
    _ros2_file(path, frames)
    ep = read_episode(path)
    np.testing.assert_allclose(ep.base_poses[4:7, 0], [0.4, 0.5, 0.6])
    np.testing.assert_allclose(ep.base_poses[4:7, 2], [0.2, 0.25, 0.3], atol=1e-9)
    assert (
        "base.mcap: /tf: base poses that were NaN or infinite, interpolated from their neighbours: "
        in ep.warnings[0]
    )
    frames = [f[:4] + ((0.0, float("inf"), 0.0),) for f in frames]
    _ros2_file(path, frames)
    with pytest.raises(
        EpisodeFileError, match=r"no usable base pose in /tf: all 40 transforms map -> base_footprint"
    ):
        read_episode(path)


def test_time_going_backwards_is_refused_and_located(robot, tmp_path):
    frames = _frames(robot)
    frames[12], frames[13] = frames[13], frames[12]
    path = tmp_path / "back.mcap"
    _ros2_file(path, frames)
    with pytest.raises(
        EpisodeFileError,
        match=r"time going backwards in /joint_states: message 13 \(.*\+0\.120 s.*\) goes back in time",
    ):
        read_episode(path)


def test_repeated_time_is_refused(robot, tmp_path):
    frames = _frames(robot)
    frames[5] = (frames[4][0],) + frames[5][1:]
    path = tmp_path / "repeat.mcap"
    _ros2_file(path, frames)
    with pytest.raises(EpisodeFileError, match=r"message 5 .* repeats the time of the message before"):
        read_episode(path)


def test_joint_names_the_urdf_lacks_are_named(robot, tmp_path):
    ep = make_episode(robot, n=20)
    names = ("torso_lift_joint", "wing_flap_joint", "tail_joint") + ep.joint_names[1:]
    odd = Episode(ep.meta, ep.t, names, np.zeros((20, len(names))), ep.base_poses)
    path = tmp_path / "odd.mcap"
    write_episode(odd, path)
    assert read_episode(path).warnings == ()  # without a robot there is nothing to check against
    warnings = read_episode(path, robot=robot).warnings
    assert (
        "odd.mcap: 2 joints in the log that the URDF pr2.urdf lacks, ignored: wing_flap_joint, tail_joint"
        in warnings
    )
    assert len(warnings) == 1  # every URDF joint is in the log (torso_lift_joint replaces the first)


def test_writer_refuses_what_the_reader_would_refuse(robot, tmp_path):
    ep = make_episode(robot, n=10)
    bad = np.array(ep.joint_positions)
    bad[4, 2] = np.nan
    with pytest.raises(EpisodeFileError, match="NaN"):
        write_episode(Episode(ep.meta, ep.t, ep.joint_names, bad, ep.base_poses), tmp_path / "x.mcap")
    t = np.array(ep.t)
    t[6] = t[5]
    with pytest.raises(EpisodeFileError, match="sample 6"):
        write_episode(
            Episode(ep.meta, t, ep.joint_names, ep.joint_positions, ep.base_poses), tmp_path / "x.mcap"
        )
    with pytest.raises(EpisodeFileError, match="without samples"):
        write_episode(
            Episode(ep.meta, t[:0], ep.joint_names, ep.joint_positions[:0], ep.base_poses[:0]),
            tmp_path / "x.mcap",
        )
    late = Episode(
        ep.meta, ep.t, ep.joint_names, ep.joint_positions, ep.base_poses, causal=(CausalEvent(math.nan, "x"),)
    )
    with pytest.raises(EpisodeFileError, match="cannot write the episode's events: time nan is not finite"):
        write_episode(late, tmp_path / "x.mcap")
    assert not list(tmp_path.iterdir())  # nothing half-written left behind


def test_corrupt_chunk_is_refused(robot, tmp_path):
    path = tmp_path / "ep.mcap"
    write_episode(make_episode(robot), path)
    data = bytearray(path.read_bytes())
    data[len(data) // 3] ^= 0xFF  # inside the compressed chunk
    path.write_bytes(bytes(data))
    with pytest.raises(
        EpisodeFileError, match=r"ep\.mcap: chunk at byte [\d,]+ (is corrupt|does not decompress)"
    ):
        read_episode(path)


# ------------------------------------------------------------ truncation
def test_every_prefix_opens_or_is_refused_cleanly(robot, tmp_path, monkeypatch):
    """A crash can cut the file anywhere: each prefix opens (with a warning) or raises EpisodeFileError."""
    monkeypatch.setattr(writer, "_CHUNK_BYTES", 16 * 1024)  # several chunks in 3 s
    ep = make_episode(robot)
    full = tmp_path / "full.mcap"
    write_episode(ep, full)
    data = full.read_bytes()
    cuts = sorted(set(np.linspace(0, len(data) - 1, 200).astype(int)) | set(range(0, 64)) | {len(data) - 8})
    cut = tmp_path / "cut.mcap"
    opened = refused = 0
    best = 0
    for n in cuts:
        cut.write_bytes(data[:n])
        try:
            got = read_episode(cut)
        except EpisodeFileError as exc:
            refused += 1
            assert "cut.mcap" in str(exc)
            continue
        opened += 1
        k = got.n_samples
        best = max(best, k)
        # what opens is a prefix of the recording, with an honest warning
        np.testing.assert_array_equal(got.t, ep.t[:k])
        np.testing.assert_array_equal(got.joint_positions, ep.joint_positions[:k])
        np.testing.assert_array_equal(got.base_poses[:, :2], ep.base_poses[:k, :2])
        assert got.plan == ep.plan[: len(got.plan)]
        assert got.objects == ep.objects[: len(got.objects)]
        assert got.causal == ep.causal[: len(got.causal)]
        assert got.meta == ep.meta
        (warning,) = got.warnings
        assert "cut.mcap is truncated" in warning and f"{k:,} joint-state samples" in warning
        assert "recovered" in warning and " s, up to 20" in warning
    assert opened > 100 and refused > 10
    assert best == ep.n_samples  # a file cut only in its summary loses no sample


def test_half_written_chunk_recovers_its_complete_messages(robot, tmp_path):
    ep = make_episode(robot)
    full = tmp_path / "full.mcap"
    write_episode(ep, full)
    data = full.read_bytes()
    # one chunk only: cut in its middle, there is no complete chunk at all
    cut = tmp_path / "crash.mcap"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    got = read_episode(cut)
    assert 0 < got.n_samples < ep.n_samples
    assert "its last chunk is cut off" in got.warnings[0]
    np.testing.assert_array_equal(got.joint_positions, ep.joint_positions[: got.n_samples])


def _check_prefixes(data: bytes, path: Path, full: Episode, cuts) -> tuple[int, int]:
    opened = refused = 0
    for n in cuts:
        path.write_bytes(data[:n])
        try:
            got = read_episode(path)
        except EpisodeFileError as exc:
            assert path.name in str(exc)
            refused += 1
            continue
        opened += 1
        k = got.n_samples
        np.testing.assert_array_equal(got.t, full.t[:k])
        np.testing.assert_array_equal(got.joint_positions, full.joint_positions[:k])
        np.testing.assert_array_equal(got.base_poses, full.base_poses[:k])
        assert n == len(data) or "is truncated" in got.warnings[0]
    return opened, refused


def _unchunked_file(path: Path, frames) -> None:
    """Messages at the top level of the file (no chunks), CDR from mcap_ros2's own encoder."""
    from mcap.writer import Writer
    from mcap_ros2._dynamic import serialize_dynamic

    enc_js = serialize_dynamic("sensor_msgs/msg/JointState", JOINT_STATE_MSGDEF)["sensor_msgs/msg/JointState"]
    enc_tf = serialize_dynamic("tf2_msgs/msg/TFMessage", TF_MESSAGE_MSGDEF)["tf2_msgs/msg/TFMessage"]
    with path.open("wb") as f:
        w = Writer(f, use_chunking=False)
        w.start(profile="ros2")
        sj = w.register_schema("sensor_msgs/msg/JointState", "ros2msg", JOINT_STATE_MSGDEF.encode())
        st = w.register_schema("tf2_msgs/msg/TFMessage", "ros2msg", TF_MESSAGE_MSGDEF.encode())
        cj = w.register_channel("/joint_states", "cdr", sj)
        ct = w.register_channel("/tf", "cdr", st)
        for stamp, names, positions, _, (x, y, th) in frames:
            header = {"stamp": {"sec": stamp // 10**9, "nanosec": stamp % 10**9}, "frame_id": ""}
            js = {
                "header": header,
                "name": list(names),
                "position": list(positions),
                "velocity": [],
                "effort": [],
            }
            w.add_message(cj, stamp, enc_js(js), stamp)
            q = {"x": 0.0, "y": 0.0, "z": math.sin(th / 2), "w": math.cos(th / 2)}
            tr = {
                "header": dict(header, frame_id="map"),
                "child_frame_id": "base_footprint",
                "transform": {"translation": {"x": x, "y": y, "z": 0.0}, "rotation": q},
            }
            w.add_message(ct, stamp, enc_tf({"transforms": [tr]}), stamp)
        w.finish()


@pytest.mark.parametrize("layout", ["unchunked", "uncompressed_chunks"])
def test_prefixes_of_files_from_other_writers(robot, tmp_path, layout):
    path = tmp_path / f"{layout}.mcap"
    if layout == "unchunked":
        _unchunked_file(path, _frames(robot, n=30))
    else:
        _ros2_file(path, _frames(robot, n=30), compression=CompressionType.NONE)
    full = read_episode(path)
    assert full.n_samples == 30 and full.warnings == ()
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    opened, refused = _check_prefixes(data, cut, full, np.linspace(0, len(data), 120).astype(int))
    assert opened > 60 and refused > 5


def test_standard_decoder_is_the_fallback_for_other_schemas(robot, tmp_path, monkeypatch):
    path = tmp_path / "ep.mcap"
    ep = make_episode(robot, n=30)
    write_episode(ep, path)
    monkeypatch.setattr(walker, "_is_standard", lambda schema, expected: False)
    back = read_episode(path)
    np.testing.assert_array_equal(back.joint_positions, ep.joint_positions)
    np.testing.assert_array_equal(back.t, ep.t)
    np.testing.assert_array_equal(back.base_poses[:, 2], on_yaw_grid(ep.base_poses[:, 2]))


@pytest.fixture(scope="module")
def small_file_bytes(robot, tmp_path_factory):
    path = tmp_path_factory.mktemp("fuzz") / "ep.mcap"
    write_episode(make_episode(robot, n=120), path)
    return path.read_bytes()


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_damaged_files_open_or_are_refused_never_crash(small_file_bytes, tmp_path_factory, data):
    """Random byte damage and cuts: an episode or an EpisodeFileError, no other exception, no warning."""
    raw = bytearray(small_file_bytes)
    for _ in range(data.draw(st.integers(1, 4))):
        raw[data.draw(st.integers(0, len(raw) - 1))] = data.draw(st.integers(0, 255))
    raw = raw[: data.draw(st.integers(0, len(raw)))]
    path = tmp_path_factory.mktemp("d") / "damaged.mcap"
    path.write_bytes(bytes(raw))
    try:
        got = read_episode(path)
    except EpisodeFileError as exc:
        assert "damaged.mcap" in str(exc)
    else:
        assert got.n_samples > 0


# ------------------------------------------------------------------ info
def test_summary_names_what_info_needs(robot, tmp_path):
    ep = make_episode(robot)
    path = tmp_path / "ep.mcap"
    write_episode(ep, path)
    info = episode_summary(path)
    assert info["robot"] == "pr2" and info["map"] == "armar3" and info["scene"] == "pick_and_place"
    assert info["samples"] == 300 and info["rate_hz"] == pytest.approx(100.0, rel=1e-6)
    assert info["duration_s"] == pytest.approx(2.99, abs=1e-6)
    assert info["start_time_iso"] == "2017-03-29T05:24:48.011+02:00"
    assert info["joints"] == list(robot.required_joints)
    counts = {c["topic"]: c["messages"] for c in info["channels"]}
    assert counts == {
        "/joint_states": 300,
        "/tf": 300,
        "/plan": 3,
        "/objects": 2,
        "/causal": 2,
        "/base_target": 2,
    }
    assert [s["name"] for s in info["plan"]] == ["move", "grasp", "grasp"]
    assert info["plan"][1]["t_start_s"] == pytest.approx(1.0, abs=1e-6)
    assert info["plan"][1]["outcome"] == "failure"
    assert info["warnings"] == [] and not info["truncated"]


def test_info_command_prints_the_episode(robot, tmp_path, capsys):
    path = tmp_path / "ep.mcap"
    write_episode(make_episode(robot), path)
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "robot       pr2" in out and "map         armar3" in out and "task        bring the cereal" in out
    assert "start       2017-03-29T05:24:48.011+02:00  (Europe/Berlin)" in out
    assert "samples     300 at 100.0 Hz" in out
    assert "duration    2.990 s" in out
    assert "/joint_states         300  sensor_msgs/msg/JointState [cdr]" in out
    assert "2. grasp(vitaliscereal, right)" in out and "failure" in out
    assert "warnings" not in out


def test_info_command_shows_truncation_and_refuses_bad_files(robot, tmp_path, capsys):
    path = tmp_path / "ep.mcap"
    write_episode(make_episode(robot), path)
    data = path.read_bytes()
    (tmp_path / "cut.mcap").write_bytes(data[: len(data) - 40])
    assert main(["info", str(tmp_path / "cut.mcap")]) == 0
    out = capsys.readouterr().out
    assert "warnings" in out and "cut.mcap is truncated" in out
    (tmp_path / "junk.mcap").write_bytes(b"not an episode")
    assert main(["info", str(tmp_path / "junk.mcap")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("review-app info: error: junk.mcap is not an MCAP file")
    assert main(["info", "--json", str(path)]) == 0
    assert json.loads(capsys.readouterr().out)["samples"] == 300


def test_benchmark_smoke():
    from benchmarks import mcap_read

    figures = mcap_read.run(quick=True)
    assert figures["read_samples_per_s"] > 0 and figures["write_samples_per_s"] > 0
    assert figures["file_bytes_per_sample"] > 0


def test_warnings_given_to_the_writer_survive_in_the_file(tmp_path):
    """An import's notes (joints ignored, derived, held neutral) are still there when the file is opened."""
    import dataclasses

    from review_app.paths import demo_episode_path

    episode = read_episode(demo_episode_path())
    noted = dataclasses.replace(episode, warnings=("3 joints the URDF lacks were ignored: a, b, c",))
    path = tmp_path / "noted.mcap"
    write_episode(noted, path)
    assert read_episode(path).warnings == noted.warnings
    write_episode(read_episode(path), tmp_path / "again.mcap")
    assert (tmp_path / "again.mcap").read_bytes() == path.read_bytes()
