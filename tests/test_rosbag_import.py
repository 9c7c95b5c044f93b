"""Importing ROS logs: the real PR2 bag, synthetic ROS 1 / ROS 2 / MCAP picks, and bad input."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from review_app.errors import DataFileError, EpisodeFileError
from review_app.importers import ImportResult
from review_app.importers.ros import (
    detect_format,
    import_rosbag,
    load_topic_config,
)
from review_app.robot.model import load_robot

# The 45 joints the real PR2 publishes (19 of them are not in the URDF).
PR2_LOG_JOINTS = (
    "fl_caster_rotation_joint fl_caster_l_wheel_joint fl_caster_r_wheel_joint fr_caster_rotation_joint "
    "fr_caster_l_wheel_joint fr_caster_r_wheel_joint bl_caster_rotation_joint bl_caster_l_wheel_joint "
    "bl_caster_r_wheel_joint br_caster_rotation_joint br_caster_l_wheel_joint br_caster_r_wheel_joint "
    "torso_lift_joint torso_lift_motor_screw_joint head_pan_joint head_tilt_joint laser_tilt_mount_joint "
    "r_upper_arm_roll_joint r_shoulder_pan_joint r_shoulder_lift_joint r_forearm_roll_joint r_elbow_flex_joint "
    "r_wrist_flex_joint r_wrist_roll_joint r_gripper_joint r_gripper_l_finger_joint r_gripper_r_finger_joint "
    "r_gripper_r_finger_tip_joint r_gripper_l_finger_tip_joint r_gripper_motor_screw_joint "
    "r_gripper_motor_slider_joint l_upper_arm_roll_joint l_shoulder_pan_joint l_shoulder_lift_joint "
    "l_forearm_roll_joint l_elbow_flex_joint l_wrist_flex_joint l_wrist_roll_joint l_gripper_joint "
    "l_gripper_l_finger_joint l_gripper_r_finger_joint l_gripper_r_finger_tip_joint l_gripper_l_finger_tip_joint "
    "l_gripper_motor_screw_joint l_gripper_motor_slider_joint"
).split()

T0 = 1_700_000_000.0
RATE_HZ = 50.0
DURATION_S = 8.0
MAP_TO_ODOM = (1.0, 2.0, math.pi / 2)  # static: odom frame at (1, 2) facing +y


def ros1_store():
    """The ROS 1 Noetic type store plus tf2_msgs/TFMessage (rosbags' Noetic store lacks tf2_msgs)."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    store.register(
        get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage")
    )
    return store


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def real(robot, pr2_bag):
    """The real PR2 bag imported once for the tests that only look at the result."""
    return import_rosbag(pr2_bag, robot=robot)


# ----------------------------------------------------------------- the pick
def pick_trajectory(names: tuple[str, ...] = tuple(PR2_LOG_JOINTS)) -> dict[str, np.ndarray]:
    """A PR2 pick: drive 1 m, reach with the right arm, close the gripper on an object, lift."""
    t = np.arange(0.0, DURATION_S, 1.0 / RATE_HZ)
    ramp = lambda a, b: np.clip((t - a) / (b - a), 0.0, 1.0)  # noqa: E731
    q = {n: np.zeros_like(t) for n in names}
    reach = ramp(3.0, 4.5) - ramp(6.0, 7.5)
    q["r_shoulder_lift_joint"] = 0.2 + 0.3 * reach
    q["r_elbow_flex_joint"] = -1.8 + 1.2 * reach
    q["r_wrist_flex_joint"] = -0.8 + 0.3 * reach
    q["torso_lift_joint"] = np.full_like(t, 0.15)
    finger = 0.5 - 0.3 * ramp(4.6, 5.4)  # closes on an object: stops at 0.2 rad, not 0
    for side in ("r", "l"):
        f = finger if side == "r" else np.full_like(t, 0.5)
        for j in ("l_finger_joint", "r_finger_joint", "l_finger_tip_joint", "r_finger_tip_joint"):
            q[f"{side}_gripper_{j}"] = f
        q[f"{side}_gripper_joint"] = f / 0.548 * 0.088
    base_x = 1.0 * ramp(0.5, 2.5)
    return {"t": t, "q": np.column_stack([q[n] for n in names]), "base_x": base_x}


def _ros_time(store, t_s: float):
    sec = int(math.floor(t_s))
    return store.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=int(round((t_s - sec) * 1e9)))


def _header(store, t_s: float, frame: str, ros1: bool):
    Header = store.types["std_msgs/msg/Header"]
    if ros1:
        return Header(seq=0, stamp=_ros_time(store, t_s), frame_id=frame)
    return Header(stamp=_ros_time(store, t_s), frame_id=frame)


def _messages(store, *, ros1: bool, names=tuple(PR2_LOG_JOINTS), traj=None):
    """(topic, msgtype, t_s, message) of the pick, in time order."""
    traj = traj or pick_trajectory(names)
    T = store.types
    out = []
    for k, t_rel in enumerate(traj["t"]):
        ts = T0 + float(t_rel)
        js = T["sensor_msgs/msg/JointState"](
            header=_header(store, ts, "", ros1),
            name=list(names),
            position=traj["q"][k].astype(np.float64),
            velocity=np.zeros(0),
            effort=np.zeros(0),
        )
        out.append(("/joint_states", "sensor_msgs/msg/JointState", ts, js))
        if k % 2 == 0:
            x = float(traj["base_x"][k])
            tf = T["geometry_msgs/msg/TransformStamped"](
                header=_header(store, ts, "odom_combined", ros1),
                child_frame_id="base_footprint",
                transform=T["geometry_msgs/msg/Transform"](
                    translation=T["geometry_msgs/msg/Vector3"](x=x, y=0.0, z=0.0),
                    rotation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                ),
            )
            mx, my, mth = MAP_TO_ODOM
            tf_map = T["geometry_msgs/msg/TransformStamped"](
                header=_header(store, ts, "/map", ros1),  # old-style leading slash
                child_frame_id="/odom_combined",
                transform=T["geometry_msgs/msg/Transform"](
                    translation=T["geometry_msgs/msg/Vector3"](x=mx, y=my, z=0.0),
                    rotation=T["geometry_msgs/msg/Quaternion"](
                        x=0.0, y=0.0, z=math.sin(mth / 2), w=math.cos(mth / 2)
                    ),
                ),
            )
            out.append(
                ("/tf", "tf2_msgs/msg/TFMessage", ts, T["tf2_msgs/msg/TFMessage"](transforms=[tf, tf_map]))
            )
    return out


def write_ros1_bag(
    path: Path,
    messages=None,
    *,
    msgdefs: dict[str, tuple[str, str]] | None = None,
    store=None,
    compression: str = "",
    chunk_bytes: int = 0,
) -> Path:
    from rosbags.rosbag1 import Writer

    store = store or ros1_store()
    messages = messages if messages is not None else _messages(store, ros1=True)
    writer = Writer(path)
    if compression:
        writer.set_compression(getattr(Writer.CompressionFormat, compression.upper()))
    if chunk_bytes:
        writer.chunk_threshold = chunk_bytes
    with writer:
        conns = {}
        for topic, typ, ts, msg in messages:
            if topic not in conns:
                if msgdefs and topic in msgdefs:
                    wtype, msgdef = msgdefs[topic]
                    md5 = store.generate_msgdef(typ)[1] if typ in store.types else "0" * 32
                    conns[topic] = writer.add_connection(topic, wtype, msgdef=msgdef, md5sum=md5)
                else:
                    conns[topic] = writer.add_connection(topic, typ, typestore=store)
            writer.write(conns[topic], int(round(ts * 1e9)), store.serialize_ros1(msg, typ))
    return path


def write_ros2_bag(path: Path, storage: str) -> Path:
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.LATEST)
    plugin = StoragePlugin.SQLITE3 if storage == "sqlite3" else StoragePlugin.MCAP
    with Writer(path, version=9, storage_plugin=plugin) as writer:
        conns = {}
        for topic, typ, ts, msg in _messages(store, ros1=False):
            if topic not in conns:
                conns[topic] = writer.add_connection(topic, typ, typestore=store)
            writer.write(conns[topic], int(round(ts * 1e9)), store.serialize_cdr(msg, typ))
    return path


def write_plain_mcap(path: Path) -> Path:
    """An MCAP file as another tool writes it: no ROS 2 profile, ros2msg schemas, CDR."""
    from mcap.writer import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.LATEST)
    with path.open("wb") as f:
        writer = Writer(f)
        writer.start(profile="", library="some-other-tool")
        channels = {}
        for topic, typ, ts, msg in _messages(store, ros1=False):
            if topic not in channels:
                msgdef, _ = store.generate_msgdef(typ, ros_version=2)
                sid = writer.register_schema(name=typ, encoding="ros2msg", data=msgdef.encode())
                channels[topic] = writer.register_channel(topic=topic, message_encoding="cdr", schema_id=sid)
            ns = int(round(ts * 1e9))
            writer.add_message(
                channels[topic], log_time=ns, data=bytes(store.serialize_cdr(msg, typ)), publish_time=ns
            )
        writer.finish()
    return path


def assert_pick(result: ImportResult, robot) -> None:
    ep = result.episode
    assert ep.n_samples == int(DURATION_S * RATE_HZ)
    assert ep.t[0] == pytest.approx(T0)
    assert np.all(np.diff(ep.t) > 0)
    # the base: 1 m forward in odom, odom rotated 90 deg and shifted to (1, 2) in the map
    mx, my, mth = MAP_TO_ODOM
    assert ep.base_poses[0] == pytest.approx([mx, my, mth], abs=1e-6)
    assert ep.base_poses[-1] == pytest.approx([mx, my + 1.0, mth], abs=1e-6)
    opening = robot.gripper_opening(ep.joint_names, ep.joint_positions, "right")
    assert opening[0] > 0.85 and 0.3 < opening[-1] < 0.45
    assert robot.gripper_opening(ep.joint_names, ep.joint_positions, "left").min() > 0.85
    assert set(result.report.joints_imported) | set(result.report.joints_unknown) >= set(PR2_LOG_JOINTS) - {
        n for n in PR2_LOG_JOINTS if n not in robot.joint_names and n not in result.report.joints_unknown
    }
    assert len(result.report.joints_imported) + len(result.report.joints_unknown) == 45


def segment_grasps(episode, robot):
    from review_app.memory import segment_episode

    records = segment_episode(episode, robot)
    return records, [r for r in records if r.type == "grasp"]


def narrate_grasp(records):
    from review_app.narrate import Levels, narrate_records
    from review_app.world import load_kitchen

    return narrate_records(records, load_kitchen("armar3"), Levels(3, 2, 2))


# ----------------------------------------------------------------- real bag
def test_real_pr2_bag_accounts_for_all_45_joints(robot, real):
    result = real
    rep, ep = result.report, result.episode
    assert len(rep.joints_imported) + len(rep.joints_unknown) == 45
    assert len(rep.joints_unknown) == 19 and "fl_caster_rotation_joint" in rep.joints_unknown
    assert set(rep.joints_derived) == {n for n in robot.joint_names if "parallel_root" in n}
    assert rep.joints_neutral == ()
    assert any(
        "19 joints in the log are not in the URDF" in w and "r_gripper_joint" in w for w in ep.warnings
    )
    assert ep.n_samples == 1325 and ep.duration_s == pytest.approx(13.43, abs=0.01)
    assert ep.meta.source == "rosbag1" and ep.meta.start_time == pytest.approx(1349176210.2, abs=0.01)
    # base pose: /tf map -> odom_combined -> base_footprint; the robot stands still near the origin
    assert rep.base_source.startswith("/tf chain map -> odom_combined -> base_footprint")
    assert np.abs(ep.base_poses[:, :2] - ep.base_poses[0, :2]).max() < 0.01
    # custom type from the bag's own definition, old tf type
    used = {topic: typ for topic, typ, _ in rep.topics_used}
    assert used["/pressure/r_gripper_motor"] == "pr2_msgs/msg/PressureState"
    assert used["/tf"] == "tf/msg/tfMessage"
    assert any("right fingertip pressure: 319 readings" in n for n in rep.notes)


def test_real_pr2_bag_invents_no_grasp(robot, real):
    ep = real.episode
    for hand in ("left", "right"):
        opening = robot.gripper_opening(ep.joint_names, ep.joint_positions, hand)
        assert opening.min() > 0.85  # open all the time
    _, grasps = segment_grasps(ep, robot)
    assert grasps == []


def test_real_bag_odometry_source(robot, pr2_bag, tmp_path):
    cfg = tmp_path / "odom.toml"
    text = load_topic_config().path
    cfg.write_text(
        Path(text)
        .read_text()
        .replace('sources = ["tf", "amcl", "odometry", "tf_odom"]', 'sources = ["odometry"]')
    )
    result = import_rosbag(pr2_bag, robot=robot, topics=cfg)
    assert result.report.base_source == "odometry /base_odometry/odom (nav_msgs/msg/Odometry, frame odom)"
    assert any(
        "frame 'odom' of /base_odometry/odom, taken as the map frame" in w for w in result.episode.warnings
    )
    assert np.abs(result.episode.base_poses[:, :2]).max() < 0.01


def test_real_bag_cut_off_opens_up_to_last_message(robot, real, pr2_bag, tmp_path):
    data = pr2_bag.read_bytes()
    cut = tmp_path / "cut.bag"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    full = real.episode
    result = import_rosbag(cut, robot=robot)
    ep = result.episode
    assert 0.4 * full.n_samples < ep.n_samples < 0.7 * full.n_samples
    assert np.array_equal(ep.t, full.t[: ep.n_samples])
    assert np.allclose(ep.joint_positions, full.joint_positions[: ep.n_samples])
    assert any("cut off" in w for w in ep.warnings)
    assert any(w.startswith("recovered ") for w in ep.warnings)


# ----------------------------------------------------------------- synthetic picks
@pytest.mark.parametrize("kind", ["ros1", "ros2-sqlite3", "ros2-mcap", "plain-mcap"])
def test_synthetic_pick_imports_and_segments_with_the_grasp(kind, robot, tmp_path):
    if kind == "ros1":
        src = write_ros1_bag(tmp_path / "pick.bag")
        expected_format = "rosbag1"
    elif kind == "plain-mcap":
        src = write_plain_mcap(tmp_path / "pick.mcap")
        expected_format = "mcap"
    else:
        storage = kind.split("-")[1]
        src = write_ros2_bag(tmp_path / "pick", storage)
        expected_format = f"rosbag2-{storage}"
    assert detect_format(src) == expected_format
    result = import_rosbag(src, robot=robot)
    assert result.report.source_format == expected_format
    assert_pick(result, robot)
    records, grasps = segment_grasps(result.episode, robot)
    assert len(grasps) == 1 and grasps[0].hand == "right"
    assert T0 + 4.6 <= grasps[0].t_happen <= T0 + 5.8
    segments = narrate_grasp(records)
    assert any("grasp" in s.text.lower() for s in segments), [s.text for s in segments]


def test_cli_import_writes_an_episode_file(tmp_path):
    from review_app.episode import read_episode

    bag = write_ros1_bag(tmp_path / "pick.bag")
    out = tmp_path / "pick.mcap"
    proc = subprocess.run(
        [sys.executable, "-m", "review_app.cli", "import", str(bag), "--out", str(out), "--map", "armar3"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "19 joints in the log are not in the URDF" in proc.stdout
    assert f"wrote {out}: 400 samples" in proc.stdout
    ep = read_episode(out)
    assert ep.n_samples == 400 and ep.meta.map == "armar3" and ep.meta.source == "rosbag1"


def test_cli_bad_input_is_one_line(tmp_path):
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"hello, not a bag at all")
    proc = subprocess.run(
        [sys.executable, "-m", "review_app.cli", "import", str(junk), "--out", str(tmp_path / "x.mcap")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "not a ROS 1 bag, a ROS 2 bag or an MCAP file" in proc.stderr
    assert "Traceback" not in proc.stderr
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "review_app.cli",
            "import",
            str(junk),
            "--out",
            str(tmp_path / "x.mcap"),
            "--map",
            "nowhere",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and "unknown kitchen 'nowhere'; known kitchens: armar3" in proc.stderr


# ----------------------------------------------------------------- real-world mess
OLD_TF_DEF = """geometry_msgs/TransformStamped[] transforms

================================================================================
MSG: geometry_msgs/TransformStamped
Header header
string child_frame_id # the frame id of the child frame
Transform transform

================================================================================
MSG: std_msgs/Header
uint32 seq
time stamp
string frame_id

================================================================================
MSG: geometry_msgs/Transform
Vector3 translation
Quaternion rotation

================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
"""

# A very old bag: the header type is roslib/Header (before std_msgs/Header existed).
ROSLIB_JS_DEF = """Header header

string[] name
float64[] position
float64[] velocity
float64[] effort

================================================================================
MSG: roslib/Header
uint32 seq
time stamp
string frame_id
"""

ROSLIB_EXPLICIT_JS_DEF = ROSLIB_JS_DEF.replace("Header header\n", "roslib/Header header\n", 1)


@pytest.mark.parametrize("js_def", [ROSLIB_JS_DEF, ROSLIB_EXPLICIT_JS_DEF])
def test_old_message_types_decode(js_def, robot, tmp_path):
    bag = write_ros1_bag(
        tmp_path / "old.bag",
        msgdefs={
            "/tf": ("tf/msg/tfMessage", OLD_TF_DEF),
            "/joint_states": ("sensor_msgs/msg/JointState", js_def),
        },
    )
    result = import_rosbag(bag, robot=robot)
    used = {topic: typ for topic, typ, _ in result.report.topics_used}
    assert used["/tf"] == "tf/msg/tfMessage"
    assert_pick(result, robot)


def test_custom_type_defined_only_in_the_bag(robot, tmp_path):
    """A message type no ROS distribution has decodes from the bag's definition."""
    from rosbags.typesys import get_types_from_msg

    store = ros1_store()
    custom = "Header header\nint16[] l_finger_tip\nint16[] r_finger_tip\n"
    store.register(get_types_from_msg(custom, "acme_msgs/msg/FingerPressure"))
    msgs = _messages(store, ros1=True)
    Pressure = store.types["acme_msgs/msg/FingerPressure"]
    for k, ts in enumerate(np.arange(T0, T0 + 8.0, 0.25)):
        value = 0 if k < 20 else 900
        msg = Pressure(
            header=_header(store, float(ts), "", True),
            l_finger_tip=np.full(22, value, np.int16),
            r_finger_tip=np.full(22, value, np.int16),
        )
        msgs.append(("/pressure/r_gripper_motor", "acme_msgs/msg/FingerPressure", float(ts), msg))
    msgs.sort(key=lambda m: m[2])
    full_def = custom + "\n" + "=" * 80 + "\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n"
    bag = write_ros1_bag(
        tmp_path / "custom.bag",
        msgs,
        msgdefs={"/pressure/r_gripper_motor": ("acme_msgs/msg/FingerPressure", full_def)},
        store=store,
    )
    result = import_rosbag(bag, robot=robot)
    assert any(
        "right fingertip pressure: 32 readings, highest 900, largest rise over the first reading 900" in n
        for n in result.report.notes
    )


def test_joint_name_mismatches_are_listed_and_resolved(robot, tmp_path):
    """Log lacks the head and the finger joints (gap joint only) and has an extra joint."""
    names = tuple(n for n in PR2_LOG_JOINTS if not n.startswith("head_") and "finger" not in n) + (
        "acme_camera_tilt_joint",
    )
    store = ros1_store()
    bag = write_ros1_bag(tmp_path / "m.bag", _messages(store, ros1=True, names=names))
    result = import_rosbag(bag, robot=robot)
    rep, ep = result.report, result.episode
    assert "acme_camera_tilt_joint" in rep.joints_unknown
    assert set(rep.joints_neutral) == {"head_pan_joint", "head_tilt_joint"}
    assert "r_gripper_l_finger_joint" in rep.joints_derived  # from the gap width r_gripper_joint
    assert "r_gripper_r_finger_joint" in rep.joints_derived  # mimic of it
    assert any("held at their neutral value: head_pan_joint, head_tilt_joint" in w for w in ep.warnings)
    assert any("derived from the gap width r_gripper_joint" in n for n in rep.notes)
    assert np.all(ep.joint("head_tilt_joint") == robot.neutral_joints()["head_tilt_joint"])
    opening = robot.gripper_opening(ep.joint_names, ep.joint_positions, "right")
    assert opening[0] > 0.85 and 0.3 < opening[-1] < 0.45  # the grasp survives
    _, grasps = segment_grasps(ep, robot)
    assert len(grasps) == 1


def test_gaps_duplicates_out_of_order_and_nan(robot, tmp_path):
    store = ros1_store()
    msgs = _messages(store, ros1=True)
    js = [m for m in msgs if m[0] == "/joint_states"]
    other = [m for m in msgs if m[0] != "/joint_states"]
    # a 1 s gap (drop 50 messages), 3 repeated stamps, 2 header stamps swapped, one NaN
    kept = js[:100] + js[150:]
    kept = kept[:200] + [kept[200]] * 3 + [kept[201]] * 2 + kept[202:]
    a, b = kept[250], kept[251]
    kept[250], kept[251] = (a[0], a[1], a[2], b[3]), (b[0], b[1], b[2], a[3])
    topic, typ, ts, bad = kept[300]
    pos = np.array(bad.position)
    pos[PR2_LOG_JOINTS.index("r_elbow_flex_joint")] = np.nan
    nan_msg = type(bad)(
        header=bad.header, name=bad.name, position=pos, velocity=bad.velocity, effort=bad.effort
    )
    kept[300] = (topic, typ, ts, nan_msg)
    bag = write_ros1_bag(tmp_path / "mess.bag", sorted(kept + other, key=lambda m: m[2]))
    ep = import_rosbag(bag, robot=robot).episode
    assert ep.n_samples == 350
    assert np.all(np.diff(ep.t) > 0)
    text = "\n".join(ep.warnings)
    assert "1 gaps in the joint states longer than" in text and "1.02 s after 1.98 s" in text
    assert "3 joint-state messages repeated a stamp already seen; kept the last of each" in text
    assert "arrived with a stamp older than the one before; sorted by stamp" in text
    assert "NaN or infinite, interpolated from their neighbours: r_elbow_flex_joint (1)" in text
    assert np.all(np.isfinite(ep.joint_positions))


def test_zero_header_stamps_fall_back_to_record_time(robot, tmp_path):
    store = ros1_store()
    msgs = []
    for topic, typ, ts, msg in _messages(store, ros1=True):
        if topic == "/joint_states":
            msg = type(msg)(
                header=_header(store, 0.0, "", True),
                name=msg.name,
                position=msg.position,
                velocity=msg.velocity,
                effort=msg.effort,
            )
        msgs.append((topic, typ, ts, msg))
    ep = import_rosbag(write_ros1_bag(tmp_path / "z.bag", msgs), robot=robot).episode
    assert ep.t[0] == pytest.approx(T0, abs=1e-6) and ep.n_samples == 400
    assert any("400 joint-state messages had no header stamp" in w for w in ep.warnings)


@pytest.mark.parametrize("compression", ["", "bz2", "lz4"])
def test_synthetic_bag_cut_off_mid_chunk(compression, robot, tmp_path):
    bag = write_ros1_bag(tmp_path / "pick.bag", compression=compression, chunk_bytes=64 * 1024)
    full = import_rosbag(bag, robot=robot).episode
    data = bag.read_bytes()
    cut = tmp_path / "cut.bag"
    cut.write_bytes(data[: len(data) // 2])
    ep = import_rosbag(cut, robot=robot).episode
    assert 100 < ep.n_samples < 400
    assert np.array_equal(ep.t, full.t[: ep.n_samples])
    assert np.allclose(ep.joint_positions, full.joint_positions[: ep.n_samples])
    assert any("cut off" in w for w in ep.warnings)
    assert any("the file ends inside a record" in w for w in ep.warnings)


def test_ros2_mcap_bag_cut_off(robot, tmp_path):
    folder = write_ros2_bag(tmp_path / "pick", "mcap")
    mcap_file = next(folder.glob("*.mcap"))
    data = mcap_file.read_bytes()
    mcap_file.write_bytes(data[: int(len(data) * 0.7)])
    ep = import_rosbag(folder, robot=robot).episode
    assert 50 < ep.n_samples < 400
    assert any("cut off" in w for w in ep.warnings)


def test_bag_without_index_is_read(robot, tmp_path):
    """A recording that crashed before writing its index: index_pos = 0 in the bag header."""
    bag = write_ros1_bag(tmp_path / "pick.bag")
    data = bytearray(bag.read_bytes())
    at = data.index(b"index_pos=") + len(b"index_pos=")
    data[at : at + 8] = bytes(8)
    bag.write_bytes(bytes(data))
    result = import_rosbag(bag, robot=robot)
    assert result.episode.n_samples == 400
    assert any("Bag is not indexed" in w for w in result.episode.warnings)


# ----------------------------------------------------------------- refusals
def test_old_bag_format_is_refused(tmp_path):
    old = tmp_path / "old.bag"
    old.write_bytes(b"#ROSBAG V1.2\n" + bytes(100))
    with pytest.raises(EpisodeFileError, match="Only bag format 2.0"):
        import_rosbag(old)


def test_not_a_log_is_refused(tmp_path):
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"\x00\x01 hello")
    with pytest.raises(EpisodeFileError, match="not a ROS 1 bag, a ROS 2 bag or an MCAP file"):
        import_rosbag(junk)
    with pytest.raises(EpisodeFileError, match="no such file or folder"):
        import_rosbag(tmp_path / "missing.bag")
    empty = tmp_path / "emptydir"
    empty.mkdir()
    with pytest.raises(EpisodeFileError, match="without metadata.yaml"):
        import_rosbag(empty)


def test_missing_joint_state_topic_lists_the_topics(robot, tmp_path):
    store = ros1_store()
    msgs = [m for m in _messages(store, ros1=True) if m[0] != "/joint_states"]
    bag = write_ros1_bag(tmp_path / "nojs.bag", msgs)
    with pytest.raises(
        EpisodeFileError,
        match=r"no joint states on /joint_states .*topics in the log: /tf \(tf2_msgs/msg/TFMessage\)",
    ):
        import_rosbag(bag, robot=robot)


def test_undecodable_joint_states_are_refused(robot, tmp_path):
    bag = write_ros1_bag(
        tmp_path / "bad.bag",
        msgdefs={
            "/joint_states": ("acme_msgs/msg/Weird", "Header header\nstring[] name\nfloat64[ position\n")
        },
    )
    with pytest.raises(
        EpisodeFileError,
        match="cannot be decoded: its stored definition of acme_msgs/msg/Weird does not parse",
    ):
        import_rosbag(bag, robot=robot)


def test_bad_topic_config_is_refused(tmp_path):
    cfg = tmp_path / "t.toml"
    cfg.write_text('[base]\nsources = ["gps"]\n')
    with pytest.raises(DataFileError, match=r"sources has 'gps'; valid: tf, amcl, odometry, tf_odom"):
        load_topic_config(cfg)
    cfg.write_text("[joint_state]\ntopic = '/js'\n")
    with pytest.raises(DataFileError, match="unknown sections joint_state"):
        load_topic_config(cfg)
    cfg.write_text("not toml [")
    with pytest.raises(DataFileError, match="not valid TOML"):
        load_topic_config(cfg)


def test_default_config_names_the_pr2_topics():
    cfg = load_topic_config()
    assert cfg.joint_state_topic == "/joint_states"
    assert cfg.odometry_topic == "/base_odometry/odom"
    assert (cfg.map_frame, cfg.odom_frame, cfg.base_frame) == ("map", "odom_combined", "base_footprint")
    assert {g.hand for g in cfg.grippers} == {"left", "right"}


def test_no_base_pose_is_held_at_origin_with_a_warning(robot, tmp_path):
    store = ros1_store()
    msgs = [m for m in _messages(store, ros1=True) if m[0] == "/joint_states"]
    ep = import_rosbag(write_ros1_bag(tmp_path / "nobase.bag", msgs), robot=robot).episode
    assert np.all(ep.base_poses == 0.0)
    assert any("no base pose in the log" in w and "held at the map origin" in w for w in ep.warnings)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(0.0, 5.0, allow_nan=False), min_size=2, max_size=40))
def test_clock_is_strictly_increasing_whatever_the_stamps(stamps):
    """Any stamps (repeated, unordered) give a strictly increasing sample clock."""
    from review_app.importers.ros import TopicConfig
    from review_app.importers.ros.decode import _Collected
    from review_app.importers.ros.series import _joint_clock

    col = _Collected()
    ns = [int(T0 * 1e9) + int(s * 1e9) for s in stamps]
    col.js_groups[("a",)] = (ns, [np.zeros(1) for _ in ns])
    col.js_receive_order = list(ns)
    warnings: list[str] = []
    t = _joint_clock(col, TopicConfig(path="x"), warnings)
    assert np.all(np.diff(t) > 0)
    # every stamp is a sample (to float64's resolution at epoch scale)
    assert np.abs(np.array(ns) * 1e-9 - t[np.searchsorted(t, np.array(ns) * 1e-9 - 1e-6)]).max() < 1e-6


def test_the_source_is_never_written(robot, tmp_path):
    bag = write_ros1_bag(tmp_path / "pick.bag")
    before = bag.read_bytes()
    import_rosbag(bag, robot=robot)
    assert bag.read_bytes() == before


def test_ros2_bag_without_stored_definitions_uses_standard_types(robot, tmp_path):
    """Bags from before ROS 2 Iron store no message definitions."""
    import sqlite3

    folder = write_ros2_bag(tmp_path / "pick", "sqlite3")
    db = next(folder.glob("*.db3"))
    with sqlite3.connect(db) as conn:
        conn.execute("DELETE FROM message_definitions")
    result = import_rosbag(folder, robot=robot)
    assert_pick(result, robot)
    assert any(
        "stores no definition of sensor_msgs/msg/JointState, tf2_msgs/msg/TFMessage: decoded with the standard"
        in w
        for w in result.episode.warnings
    )


def test_benchmark_smoke():
    from benchmarks import import_speed

    figures = import_speed.run(quick=True)
    assert figures["import_source"] == "real PR2 bag pr2_pr1012_sensors.bag"  # it ships in tests/data
    assert "alfred_note" not in figures
    assert figures["import_msgs_per_s"] > 0 and figures["rosbags_alone_msgs_per_s"] > 0
    assert figures["import_to_rosbags_ratio"] > 0


def test_real_bag_round_trips_and_replays(robot, real, tmp_path):
    from review_app.episode import read_episode, write_episode
    from review_app.viewer import Replay

    ep = real.episode
    path = tmp_path / "pr2.mcap"
    write_episode(ep, path)
    back = read_episode(path, robot=robot)
    assert back.joint_names == ep.joint_names and back.n_samples == ep.n_samples
    assert np.allclose(back.joint_positions, ep.joint_positions)
    assert np.allclose(back.base_poses, ep.base_poses, atol=1e-8)
    Replay(back, robot)


def test_joint_states_split_over_two_publishers(robot, tmp_path):
    """Arms and grippers published in separate messages at different times: one merged clock."""
    store = ros1_store()
    gripper = tuple(n for n in PR2_LOG_JOINTS if "gripper" in n)
    body = tuple(n for n in PR2_LOG_JOINTS if n not in gripper)
    a = [m for m in _messages(store, ros1=True, names=body)]
    traj = pick_trajectory(gripper)
    traj["t"] = traj["t"] + 0.005  # the gripper controller publishes 5 ms later
    b = [m for m in _messages(store, ros1=True, names=gripper, traj=traj) if m[0] == "/joint_states"]
    ep = import_rosbag(
        write_ros1_bag(tmp_path / "split.bag", sorted(a + b, key=lambda m: m[2])), robot=robot
    ).episode
    assert ep.n_samples == 800
    assert not any("repeated a stamp" in w for w in ep.warnings)
    opening = robot.gripper_opening(ep.joint_names, ep.joint_positions, "right")
    assert opening[0] > 0.85 and 0.3 < opening[-1] < 0.45
    _, grasps = segment_grasps(ep, robot)
    assert len(grasps) == 1


def test_non_ros_encoded_joint_states_are_refused(robot, tmp_path):
    """An MCAP whose joint states are JSON (say, from a web tool): refused, naming the encoding."""
    from mcap.writer import Writer

    path = tmp_path / "json.mcap"
    with path.open("wb") as f:
        writer = Writer(f)
        writer.start(profile="", library="web-tool")
        sid = writer.register_schema(name="JointState", encoding="jsonschema", data=b"{}")
        cid = writer.register_channel(topic="/joint_states", message_encoding="json", schema_id=sid)
        writer.add_message(cid, log_time=1, data=b'{"name": ["a"], "position": [0]}', publish_time=1)
        writer.finish()
    with pytest.raises(EpisodeFileError, match="message encoding 'json' is not ROS"):
        import_rosbag(path, robot=robot)


def test_rename_maps_log_names_onto_the_urdf(robot, tmp_path):
    """A log that calls the head tilt joint differently: [joint_states.rename] maps it."""
    names = tuple("acme_head_tilt" if n == "head_tilt_joint" else n for n in PR2_LOG_JOINTS)
    traj = pick_trajectory(names)
    traj["q"][:, names.index("acme_head_tilt")] = 0.4
    bag = write_ros1_bag(tmp_path / "r.bag", _messages(ros1_store(), ros1=True, names=names, traj=traj))
    cfg = tmp_path / "topics.toml"
    text = Path(load_topic_config().path).read_text()
    cfg.write_text(
        text.replace("[joint_states.rename]\n", '[joint_states.rename]\nacme_head_tilt = "head_tilt_joint"\n')
    )
    rep = import_rosbag(bag, robot=robot, topics=cfg)
    assert (
        "head_tilt_joint" in rep.report.joints_imported and "acme_head_tilt" not in rep.report.joints_unknown
    )
    assert np.allclose(rep.episode.joint("head_tilt_joint"), 0.4)
    plain = import_rosbag(bag, robot=robot)
    assert (
        "acme_head_tilt" in plain.report.joints_unknown and "head_tilt_joint" in plain.report.joints_neutral
    )


# ------------------------------------------------------------ real logs of other robots (issue 17)
DATA = Path(__file__).resolve().parent / "data"


def test_gazebo_pr2_bag_topic_without_slash_is_found_and_said(robot):
    result = import_rosbag(DATA / "rsp_pr2_joint_states_6s.bag", robot=robot)
    lines = result.report.lines()
    assert "joints from joint_states (sensor_msgs/msg/JointState, joint states)" in lines
    assert any(
        "/joint_states (named by the bundled topic config data/topics/pr2.toml) is not in the log" in ln
        for ln in lines
    )
    assert result.episode.n_samples == 598
    assert len(result.report.joints_imported) == 26


def test_no_joint_topic_lists_candidates_and_topics_option_without_install_path(robot, tmp_path):
    store = ros1_store()
    msgs = [m for m in _messages(store, ros1=True) if m[0] != "/joint_states"]
    bag = write_ros1_bag(tmp_path / "nojs.bag", msgs)
    with pytest.raises(EpisodeFileError) as err:
        import_rosbag(bag, robot=robot)
    text = str(err.value)
    assert "--topics FILE" in text and "trajectory_msgs/JointTrajectory" in text
    assert "the bundled topic config data/topics/pr2.toml" in text
    assert str(Path(__file__).resolve().parent.parent) not in text  # no install path


def test_namespaced_joint_states_chosen_by_type_among_candidates(robot, tmp_path):
    store = ros1_store()
    msgs = [
        (("/robot1/joint_states",) + m[1:]) if m[0] == "/joint_states" else m
        for m in _messages(store, ros1=True)
    ]
    bag = write_ros1_bag(tmp_path / "ns.bag", msgs)
    result = import_rosbag(bag, robot=robot)
    assert (
        "joints from /robot1/joint_states (sensor_msgs/msg/JointState, joint states)" in result.report.lines()
    )


def test_follow_joint_trajectory_feedback_gripper_action_amcl_and_robot_description():
    result = import_rosbag(DATA / "panda_sim_arm.bag")
    lines = result.report.lines()
    ep = result.episode
    assert any(
        ln.startswith("joints from /position_joint_trajectory_controller/follow_joint_trajectory/feedback")
        for ln in lines
    )
    assert "robot: the URDF of the log's /robot_description topic (panda)" in lines
    assert (
        "right gripper: panda_finger_joint1 from the GripperCommand feedback on /franka_gripper/gripper_action/feedback"
        in lines
    )
    assert "trajectory goal succeeded at 2.96 s" in lines
    assert (
        result.report.base_source
        == "localisation /amcl_pose (geometry_msgs/msg/PoseWithCovarianceStamped, frame map)"
    )
    assert ep.n_samples == 60 and ep.meta.start_time == pytest.approx(13.0)
    finger = ep.joint_positions[:, list(ep.joint_names).index("panda_finger_joint1")]
    assert finger[0] == pytest.approx(0.04) and finger[-1] < 0.015  # the gripper closed
    assert ep.base_poses[-1, 0] == pytest.approx(1.74, abs=0.01)  # 0.8 m along x from x = 1 (amcl, 10 poses)
    assert result.robot_description.startswith("<?xml") or "<robot" in result.robot_description[:400]


def test_joint_trajectory_commands_of_a_ur5(tmp_path):
    robot = load_robot("ur5")
    result = import_rosbag(DATA / "ur5_trajectory.bag", robot=robot, robot_ref="ur5")
    ep = result.episode
    assert (
        "joints from joint_path_command (trajectory_msgs/msg/JointTrajectory, joint trajectory commands)"
        in result.report.lines()
    )
    assert ep.n_samples == 41  # the first command until the second starts, then all of the second
    assert ep.joint_positions[-1] == pytest.approx([-0.4, -1.0, 1.4, -2.0, -1.57, 0.3])
    assert ep.duration_s == pytest.approx(4.0)


def test_cli_import_of_a_bag_with_its_robot_description_writes_the_urdf(tmp_path):
    out = tmp_path / "panda.mcap"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "review_app.cli",
            "import",
            str(DATA / "panda_sim_arm.bag"),
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert f"robot: wrote the log's URDF to {out.with_suffix('.urdf')}" in done.stdout
    from review_app.episode import read_episode

    assert read_episode(out).meta.robot == "panda.urdf"
    assert load_robot(out.with_suffix(".urdf")).name == "panda"


# ----------------------------------------------------------------- gripper state from GripperCommand
def _arm_bags():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_arm_bags", DATA / "make_arm_bags.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("names", ["ros1", "ros2"])
def test_gripper_state_from_gripper_command_goals_and_results(names, tmp_path):
    """A Panda whose gripper is only in control_msgs/GripperCommand goals, results and commands
    (no finger joint, no feedback), by their ROS 1 and ROS 2 names (generated by make_arm_bags.py)."""
    from review_app.memory import segment_episode

    bags = _arm_bags()
    path = bags.gripper_command_bags(tmp_path)[names]
    assert sum(f.stat().st_size for f in ([path] if path.is_file() else path.iterdir())) < 50_000
    robot = load_robot("panda")
    result = import_rosbag(path, robot=robot, robot_ref="panda")
    lines = result.report.lines()
    goals, results = {
        "ros1": ("/franka_gripper/gripper_action/goal", "/franka_gripper/gripper_action/result"),
        "ros2": (
            "/gripper_controller/command, /gripper_controller/gripper_cmd/goal",
            "/gripper_controller/gripper_cmd/result",
        ),
    }[names]
    assert (
        f"right gripper: panda_finger_joint1 from 2 GripperCommand goals on {goals} (the opening asked for, "
        f"taken as reached when asked; where a result on {results} follows, the fingers move from the goal "
        "to the opening it reached; open before the first goal)"
    ) in lines
    used = {topic for topic, _, _ in result.report.topics_used}
    assert set(goals.split(", ")) | {results} <= used
    assert "panda_finger_joint1" in result.report.joints_derived
    ep = result.episode
    finger = ep.joint_positions[:, list(ep.joint_names).index("panda_finger_joint1")]
    since = ep.t - ep.t[0]

    def at(s: float) -> float:
        return float(finger[int(np.argmin(np.abs(since - s)))])

    assert at(0.0) == at(0.95) == pytest.approx(0.04)  # open before the first goal
    assert at(1.3) == pytest.approx(0.0275)  # half way from the goal at 1.0 s to its result at 1.6 s
    assert at(1.6) == pytest.approx(bags.GRIPPER_REACHED_M) == at(2.15)  # stopped on something
    assert at(2.25) == pytest.approx(bags.GRIPPER_OPEN_M)  # the second goal (no result): at once
    records = segment_episode(ep, robot)
    (grasp,) = [r for r in records if r.type == "grasp"]
    (release,) = [r for r in records if r.type == "release"]
    assert grasp.hand == release.hand == "right"
    assert 1.5 <= grasp.t_happen - ep.t[0] <= 1.65 and 2.15 <= release.t_happen - ep.t[0] <= 2.3


def test_tf_of_the_robots_links_in_any_order_leaves_the_base_pose_as_it_was(robot, tmp_path):
    """The import keeps no rows for the edges below the base frame (the robot's own links, most of a real
    /tf); in whatever order they and the base's chain arrive, the base pose is the chain's."""
    store = ros1_store()
    T = store.types

    def edge(parent: str, child: str, ts: float, z: float):
        return T["geometry_msgs/msg/TransformStamped"](
            header=_header(store, ts, parent, True),
            child_frame_id=child,
            transform=T["geometry_msgs/msg/Transform"](
                translation=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=z),
                rotation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
            ),
        )

    msgs = []
    for topic, typ, ts, msg in _messages(store, ros1=True):
        if topic == "/tf":
            base, chain_map = msg.transforms
            links = [
                edge("torso_lift_link", "head_pan_link", ts, 0.7),  # before the edge that puts it below
                edge("base_link", "torso_lift_link", ts, 0.5),
                edge("base_footprint", "base_link", ts, 0.05),
            ]
            msg = T["tf2_msgs/msg/TFMessage"](transforms=[*links, chain_map, base])  # map -> odom first
        msgs.append((topic, typ, ts, msg))
    result = import_rosbag(write_ros1_bag(tmp_path / "links.bag", msgs), robot=robot)
    assert_pick(result, robot)
    assert result.report.base_source.startswith("/tf chain map -> odom_combined -> base_footprint")
