"""The robot model: FK against hand-checked poses and an independent URDF chain; bad files."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from review_app.errors import RobotModelError, UnknownNameError
from review_app.robot.model import default_robot_path, load_robot

URDF = default_robot_path().parent / "urdf" / "pr2.urdf"


@pytest.fixture(scope="module")
def robot():
    return load_robot()


# ------------------------------------------------- an independent FK in numpy
def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


@cache
def _joints_by_child() -> dict[str, ET.Element]:
    root = ET.parse(URDF).getroot()
    return {j.find("child").get("link"): j for j in root.findall("joint")}  # type: ignore[union-attr,misc]


def _chain_fk(link: str, joints: dict[str, float], base: tuple[float, float, float]) -> np.ndarray:
    """World pose of ``link`` by chaining the URDF's joint origins (no Pinocchio)."""
    by_child = _joints_by_child()
    chain = []
    while link in by_child:
        j = by_child[link]
        chain.append(j)
        link = j.find("parent").get("link")  # type: ignore[union-attr]
    x, y, theta = base
    t = np.eye(4)
    t[:3, :3] = _rpy(0, 0, theta)
    t[:3, 3] = [x, y, 0]
    for j in reversed(chain):
        origin = j.find("origin")
        xyz = [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()]
        rpy = [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()]
        step = np.eye(4)
        step[:3, :3] = _rpy(*rpy)
        step[:3, 3] = xyz
        kind = j.get("type")
        axis_el = j.find("axis")
        axis = (
            np.array([float(v) for v in axis_el.get("xyz").split()])
            if axis_el is not None
            else np.array([1.0, 0, 0])
        )
        q = joints.get(j.get("name"), 0.0)
        motion = np.eye(4)
        if kind in ("revolute", "continuous"):
            motion[:3, :3] = _axis_angle(axis, q)
        elif kind == "prismatic":
            motion[:3, 3] = axis * q
        t = t @ step @ motion
    return t


def test_tcp_at_neutral_is_the_hand_checked_pose(robot) -> None:
    q = robot.configuration({}, (0.0, 0.0, 0.0))
    # base_footprint -> base_link z 0.051, torso (-0.05, 0, 0.739675), shoulder y -0.188,
    # then 0.1 + 0.4 + 0.321 + 0.18 m straight ahead to the tool frame.
    right = robot.frame_pose(q, "r_gripper_tool_frame")
    assert right[:3, 3] == pytest.approx([0.951, -0.188, 0.790675], abs=1e-6)
    assert right[:3, :3] == pytest.approx(np.eye(3), abs=1e-9)
    left = robot.tcp_positions(q[None], "left")[0]
    assert left == pytest.approx([0.951, 0.188, 0.790675], abs=1e-6)


def test_torso_lift_and_base_pose_move_the_tcp(robot) -> None:
    q = robot.configuration({"torso_lift_joint": 0.2}, (1.0, 2.0, math.pi / 2))
    # rotated 90 degrees: forward is +y, the right hand is at +x
    assert robot.frame_pose(q, "r_gripper_tool_frame")[:3, 3] == pytest.approx(
        [1.188, 2.951, 0.990675], abs=1e-6
    )
    assert robot.base_pose(q) == pytest.approx((1.0, 2.0, math.pi / 2))


@settings(max_examples=15, deadline=None)
@given(
    values=st.lists(st.floats(-1.0, 1.0), min_size=20, max_size=20),
    base=st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-3.1, 3.1)),
)
def test_fk_matches_an_independent_urdf_chain(robot, values, base) -> None:
    joints = {}
    for name, v in zip(robot.required_joints, values, strict=True):
        lo, hi = robot.joint_limits(name)
        lo, hi = max(lo, -3.0), min(hi, 3.0)
        joints[name] = lo + (v + 1) / 2 * (hi - lo)
    q = robot.configuration(joints, base)
    for frame in (
        "r_gripper_tool_frame",
        "l_gripper_tool_frame",
        "head_tilt_link",
        "r_gripper_r_finger_tip_link",
    ):
        full = dict(joints)
        for mimic in robot.mimics.values():
            full[mimic.joint] = mimic.multiplier * joints.get(mimic.source, 0.0) + mimic.offset
        expected = _chain_fk(frame, full, base)
        assert robot.frame_pose(q, frame) == pytest.approx(expected, abs=1e-9), frame


def test_tcp_in_arm_base_ignores_the_base_pose(robot) -> None:
    a = robot.configuration({"r_elbow_flex_joint": -1.0}, (0.0, 0.0, 0.0))
    b = robot.configuration({"r_elbow_flex_joint": -1.0}, (3.0, -2.0, 1.2))
    assert robot.tcp_in_arm_base(a[None], "right") == pytest.approx(robot.tcp_in_arm_base(b[None], "right"))


# ------------------------------------------------- joints, mimics, grippers
def test_required_joints_leave_out_mimics(robot) -> None:
    assert len(robot.required_joints) == 20
    assert "r_gripper_l_finger_joint" in robot.required_joints
    assert not any("parallel_root" in j for j in robot.required_joints)
    assert set(robot.mimics) & set(robot.joint_names) == set(robot.mimics)


def test_mimic_joints_are_derived(robot) -> None:
    q = robot.configurations(["r_gripper_l_finger_joint"], np.array([[0.4]]), np.zeros((1, 3)))[0]
    model = robot.model
    jid = model.getJointId("r_gripper_r_finger_joint")
    m = robot.mimics["r_gripper_r_finger_joint"]
    assert q[model.idx_qs[jid]] == pytest.approx(m.multiplier * 0.4 + m.offset)


def test_continuous_joints_are_cos_sin(robot) -> None:
    q = robot.configurations(["r_forearm_roll_joint"], np.array([[0.7]]), np.zeros((1, 3)))[0]
    jid = robot.model.getJointId("r_forearm_roll_joint")
    iq = robot.model.idx_qs[jid]
    assert q[iq : iq + 2] == pytest.approx([math.cos(0.7), math.sin(0.7)])
    assert robot.joint_limits("r_forearm_roll_joint") == (-math.inf, math.inf)


def test_gripper_opening_fraction(robot) -> None:
    lo, hi = robot.joint_limits("r_gripper_l_finger_joint")
    values = np.array([[lo], [(lo + hi) / 2], [hi], [hi + 1]])
    opening = robot.gripper_opening(["r_gripper_l_finger_joint"], values, "right")
    assert opening == pytest.approx([0.0, 0.5, 1.0, 1.0])
    with pytest.raises(RobotModelError, match="no 'l_gripper_l_finger_joint', the left gripper joint"):
        robot.gripper_opening(["r_gripper_l_finger_joint"], values, "left")


def test_neutral_joints_within_limits(robot) -> None:
    for name, value in robot.neutral_joints().items():
        lo, hi = robot.joint_limits(name)
        assert lo <= value <= hi


# ------------------------------------------------- names the robot lacks
def test_unknown_names_list_the_known_ones(robot) -> None:
    with pytest.raises(RobotModelError, match="joints not in the URDF pr2.urdf: elbow_of_doom"):
        robot.configurations(["elbow_of_doom"], np.zeros((1, 1)), np.zeros((1, 3)))
    with pytest.raises(UnknownNameError, match="unknown hand 'middle'; known hands: left, right"):
        robot.hand("middle")
    with pytest.raises(UnknownNameError, match="unknown frame 'nose'"):
        robot.frame_pose(robot.configuration({}, (0, 0, 0)), "nose")
    with pytest.raises(UnknownNameError, match="unknown joint 'root_joint'"):
        robot.joint_limits("root_joint")
    with pytest.raises(ValueError, match="base_poses must be"):
        robot.configurations(["torso_lift_joint"], np.zeros((2, 1)), np.zeros((1, 3)))


# ------------------------------------------------- bad files
def test_missing_description(tmp_path: Path) -> None:
    with pytest.raises(RobotModelError, match="robot description not found"):
        load_robot(tmp_path / "nope.toml")


def test_not_xml(tmp_path: Path) -> None:
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(RobotModelError, match="not valid URDF XML"):
        load_robot(bad)


def test_not_a_robot_pinocchio_can_load(tmp_path: Path) -> None:
    bad = tmp_path / "bad.urdf"
    bad.write_text(
        "<robot name='x'><joint name='j' type='revolute'><parent link='a'/><child link='b'/></joint></robot>"
    )
    with pytest.raises(RobotModelError, match="Pinocchio cannot load it"):
        load_robot(bad)


def test_config_errors(tmp_path: Path) -> None:
    cfg = tmp_path / "r.toml"
    cfg.write_text("name = [unclosed")
    with pytest.raises(RobotModelError, match="not valid TOML"):
        load_robot(cfg)
    cfg.write_text('name = "x"\n')
    with pytest.raises(RobotModelError, match="missing field 'urdf'"):
        load_robot(cfg)
    cfg.write_text('urdf = "missing.urdf"\n')
    with pytest.raises(RobotModelError, match="URDF not found: .*missing.urdf"):
        load_robot(cfg)
    cfg.write_text(f'urdf = "{URDF}"\n[hands.right]\ntcp_frame = "r_gripper_tool_frame"\n')
    with pytest.raises(RobotModelError, match="hand 'right' lacks field 'gripper_joint'"):
        load_robot(cfg)
    cfg.write_text(
        f'urdf = "{URDF}"\n[hands.right]\ntcp_frame = "claw"\ngripper_joint = "r_gripper_l_finger_joint"\n'
    )
    with pytest.raises(UnknownNameError, match="unknown frame 'claw'"):
        load_robot(cfg)


def test_bare_urdf_without_config_has_no_hands(tmp_path: Path) -> None:
    copy = tmp_path / "robot.urdf"
    copy.write_text(URDF.read_text())
    robot = load_robot(copy)
    assert robot.hands == {}
    q = robot.configuration({}, (0.0, 0.0, 0.0))
    assert robot.frame_pose(q, "r_gripper_tool_frame")[:3, 3] == pytest.approx(
        [0.951, -0.188, 0.790675], abs=1e-6
    )


# ------------------------------------------------- URDFs from elsewhere (issue 17)
_DATA = Path(__file__).resolve().parent / "data"


def test_real_pr2_urdf_with_double_dash_in_a_comment_loads():
    from review_app.robot import load_robot, visual_geometry

    robot = load_robot(_DATA / "pr1012_jsk.urdf")
    assert "1 XML comments held '--'" in robot.notes[0]
    assert len(robot.joint_names) == 45
    visuals = visual_geometry(robot)
    # package://pr2_description/... resolve through the bundled description; the kinect of another package does not
    assert len(visuals.warnings) == 1
    assert "kinect_link (package://turtlebot_description/meshes/kinect.dae)" in visuals.warnings[0]
    assert "drawn from the link's collision shape" in visuals.warnings[0]


def test_bundled_robots_by_name():
    from review_app.errors import UnknownNameError
    from review_app.robot import load_robot, visual_geometry

    for name, joints in (("ur5", 6), ("panda", 9), ("tiago", 48)):
        robot = load_robot(name)
        assert len(robot.joint_names) == joints
        assert visual_geometry(robot).warnings == ()
    assert load_robot("panda").hands["right"].gripper_joint == "panda_finger_joint1"
    with pytest.raises(UnknownNameError, match="unknown robot 'r2d2'; known robots: .*panda.*pr2.*ur5"):
        load_robot("r2d2")


def test_missing_meshes_fall_back_to_collision_or_a_box(tmp_path):
    from review_app.robot import load_robot, visual_geometry

    urdf = tmp_path / "arm.urdf"
    urdf.write_text(
        """<robot name="arm">
  <link name="base"><visual><geometry><mesh filename="package://nowhere_description/base.dae"/></geometry></visual>
    <collision><geometry><cylinder radius="0.1" length="0.2"/></geometry></collision></link>
  <link name="tip"><visual><geometry><mesh filename="meshes/tip.stl"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""
    )
    robot = load_robot(urdf)
    visuals = visual_geometry(robot)
    assert len(visuals.model.geometryObjects) == 2
    assert (
        "1 meshes of arm not found" in visuals.warnings[0]
        and "base (package://nowhere_description/base.dae)" in visuals.warnings[0]
    )
    assert "drawn as 5 cm boxes: tip (meshes/tip.stl)" in visuals.warnings[1]
    (tmp_path / "pkgs" / "nowhere_description").mkdir(parents=True)
    import trimesh

    trimesh.creation.box(extents=(0.1, 0.1, 0.1)).export(
        tmp_path / "pkgs" / "nowhere_description" / "base.stl"
    )
    robot = load_robot(urdf, package_path=(tmp_path / "pkgs",))
    assert len(visual_geometry(robot).warnings) == 1  # base.dae found as base.stl through --package-path
