"""Write the two arm bags of tests/data (see README.md): real ROS 1 message formats, robots of example-robot-data.

Run from the repository root: ``.venv/bin/python tests/data/make_arm_bags.py``. The message
definitions are those of ROS Noetic (control_msgs 1.5, actionlib_msgs, trajectory_msgs,
nav_msgs, geometry_msgs, std_msgs); the bag stores them, as ``rosbag record`` does.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from review_app.robot.description import example_robot_data_dir

HERE = Path(__file__).resolve().parent

CONTROL_MSGS = {
    "control_msgs/msg/FollowJointTrajectoryFeedback": """Header header
string[] joint_names
trajectory_msgs/JointTrajectoryPoint desired
trajectory_msgs/JointTrajectoryPoint actual
trajectory_msgs/JointTrajectoryPoint error
""",
    "control_msgs/msg/FollowJointTrajectoryActionFeedback": """Header header
actionlib_msgs/GoalStatus status
control_msgs/FollowJointTrajectoryFeedback feedback
""",
    "control_msgs/msg/FollowJointTrajectoryResult": """int32 error_code
int32 SUCCESSFUL = 0
int32 INVALID_GOAL = -1
int32 INVALID_JOINTS = -2
int32 OLD_HEADER_TIMESTAMP = -3
int32 PATH_TOLERANCE_VIOLATED = -4
int32 GOAL_TOLERANCE_VIOLATED = -5
string error_string
""",
    "control_msgs/msg/FollowJointTrajectoryActionResult": """Header header
actionlib_msgs/GoalStatus status
control_msgs/FollowJointTrajectoryResult result
""",
    "control_msgs/msg/GripperCommandFeedback": """float64 position
float64 effort
bool stalled
bool reached_goal
""",
    "control_msgs/msg/GripperCommandActionFeedback": """Header header
actionlib_msgs/GoalStatus status
control_msgs/GripperCommandFeedback feedback
""",
    "control_msgs/msg/GripperCommand": """float64 position
float64 max_effort
""",
    "control_msgs/msg/GripperCommandGoal": """control_msgs/GripperCommand command
""",
    "control_msgs/msg/GripperCommandActionGoal": """Header header
actionlib_msgs/GoalID goal_id
control_msgs/GripperCommandGoal goal
""",
    "control_msgs/msg/GripperCommandResult": """float64 position
float64 effort
bool stalled
bool reached_goal
""",
    "control_msgs/msg/GripperCommandActionResult": """Header header
actionlib_msgs/GoalStatus status
control_msgs/GripperCommandResult result
""",
}

#: The ROS 2 names of the GripperCommand action's goal and result (control_msgs/action/GripperCommand).
CONTROL_MSGS_ROS2 = {
    "control_msgs/msg/GripperCommand": CONTROL_MSGS["control_msgs/msg/GripperCommand"],
    "control_msgs/action/GripperCommand_Goal": "control_msgs/GripperCommand command\n",
    "control_msgs/action/GripperCommand_Result": CONTROL_MSGS["control_msgs/msg/GripperCommandResult"],
}


def _store():
    store = get_typestore(Stores.ROS1_NOETIC)
    for name, text in CONTROL_MSGS.items():
        store.register(get_types_from_msg(text, name))
    return store


def _store_ros2():
    store = get_typestore(Stores.LATEST)
    for name, text in CONTROL_MSGS_ROS2.items():
        store.register(get_types_from_msg(text, name))
    return store


def _time(store, t: float):
    sec = int(t)
    return store.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=int(round((t - sec) * 1e9)))


def _header(store, t: float, frame: str = "", seq: int = 0):
    return store.types["std_msgs/msg/Header"](seq=seq, stamp=_time(store, t), frame_id=frame)


def _point(store, positions, t_from_start: float = 0.0):
    n = len(positions)
    dur = store.types["builtin_interfaces/msg/Duration"](
        sec=int(t_from_start), nanosec=int(round((t_from_start % 1) * 1e9))
    )
    return store.types["trajectory_msgs/msg/JointTrajectoryPoint"](
        positions=np.asarray(positions, dtype=float),
        velocities=np.zeros(n),
        accelerations=np.zeros(0),
        effort=np.zeros(0),
        time_from_start=dur,
    )


def _status(store, t: float, status: int):
    goal_id = store.types["actionlib_msgs/msg/GoalID"](stamp=_time(store, t), id="/move_group-1-1.0")
    return store.types["actionlib_msgs/msg/GoalStatus"](goal_id=goal_id, status=status, text="")


def _pose(store, x: float, y: float, yaw: float):
    t = store.types
    return t["geometry_msgs/msg/Pose"](
        position=t["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
        orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)),
    )


def _write(path: Path, store, messages: list[tuple[str, str, float, object]]) -> None:
    path.unlink(missing_ok=True)
    writer = Writer(path)
    writer.set_compression(Writer.CompressionFormat.BZ2)
    with writer:
        conns = {}
        for topic, typ, _, _ in messages:
            if topic not in conns:
                msgdef, md5 = store.generate_msgdef(typ)
                conns[topic] = writer.add_connection(topic, typ, msgdef=msgdef, md5sum=md5)
        for topic, typ, t, msg in sorted(messages, key=lambda m: m[2]):
            writer.write(conns[topic], int(t * 1e9), store.serialize_ros1(msg, typ))


PANDA_JOINTS = [f"panda_joint{k}" for k in range(1, 8)]
UR5_JOINTS = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
]
#: Simulation time (Gazebo starts at 0): the Panda bag's clock starts here.
SIM_T0 = 12.5


def panda_bag(path: Path) -> None:
    """A Panda on a mobile base (sim time): FollowJointTrajectory feedback, result, gripper action, odom, amcl."""
    store = _store()
    urdf = (example_robot_data_dir() / "panda_description/urdf/panda.urdf").read_text()
    t = store.types
    msgs: list[tuple[str, str, float, object]] = [
        ("/robot_description", "std_msgs/msg/String", SIM_T0, t["std_msgs/msg/String"](data=urdf))
    ]
    start = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    goal = np.array([0.6, -0.2, 0.1, -1.9, 0.0, 1.8, 0.9])
    for k in range(60):  # 3 s at 20 Hz
        s = k / 59
        ts = SIM_T0 + 0.5 + k * 0.05
        q = start + (goal - start) * (3 * s * s - 2 * s * s * s)
        fb = t["control_msgs/msg/FollowJointTrajectoryFeedback"](
            header=_header(store, ts, "", k),
            joint_names=PANDA_JOINTS,
            desired=_point(store, q),
            actual=_point(store, q),
            error=_point(store, np.zeros(7)),
        )
        msgs.append(
            (
                "/position_joint_trajectory_controller/follow_joint_trajectory/feedback",
                "control_msgs/msg/FollowJointTrajectoryActionFeedback",
                ts,
                t["control_msgs/msg/FollowJointTrajectoryActionFeedback"](
                    header=_header(store, ts, "", k), status=_status(store, ts, 1), feedback=fb
                ),
            )
        )
    end = SIM_T0 + 0.5 + 59 * 0.05
    msgs.append(
        (
            "/position_joint_trajectory_controller/follow_joint_trajectory/result",
            "control_msgs/msg/FollowJointTrajectoryActionResult",
            end + 0.01,
            t["control_msgs/msg/FollowJointTrajectoryActionResult"](
                header=_header(store, end + 0.01),
                status=_status(store, end, 3),
                result=t["control_msgs/msg/FollowJointTrajectoryResult"](error_code=0, error_string=""),
            ),
        )
    )
    for k in range(36):  # the gripper closes from 0.04 m to 0.01 m per finger
        ts = SIM_T0 + 0.5 + k * 0.1
        width = 0.04 - 0.03 * min(1.0, max(0.0, (k - 20) / 10))
        msgs.append(
            (
                "/franka_gripper/gripper_action/feedback",
                "control_msgs/msg/GripperCommandActionFeedback",
                ts,
                t["control_msgs/msg/GripperCommandActionFeedback"](
                    header=_header(store, ts),
                    status=_status(store, ts, 1),
                    feedback=t["control_msgs/msg/GripperCommandFeedback"](
                        position=width, effort=0.0, stalled=False, reached_goal=False
                    ),
                ),
            )
        )
    cov = np.zeros(36)
    for k in range(40):  # the base drives 0.8 m along x and turns 30 degrees
        ts = SIM_T0 + 0.5 + k * 0.075
        s = k / 39
        x, yaw = 1.0 + 0.8 * s, math.radians(30) * s
        odom = t["nav_msgs/msg/Odometry"](
            header=_header(store, ts, "odom"),
            child_frame_id="base_footprint",
            pose=t["geometry_msgs/msg/PoseWithCovariance"](
                pose=_pose(store, 0.8 * s, 0.0, yaw), covariance=cov
            ),
            twist=t["geometry_msgs/msg/TwistWithCovariance"](
                twist=t["geometry_msgs/msg/Twist"](
                    linear=t["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                    angular=t["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                ),
                covariance=cov,
            ),
        )
        msgs.append(("/odom", "nav_msgs/msg/Odometry", ts, odom))
        if k % 4 == 0:
            amcl = t["geometry_msgs/msg/PoseWithCovarianceStamped"](
                header=_header(store, ts, "map"),
                pose=t["geometry_msgs/msg/PoseWithCovariance"](
                    pose=_pose(store, x, 2.0, yaw), covariance=cov
                ),
            )
            msgs.append(("/amcl_pose", "geometry_msgs/msg/PoseWithCovarianceStamped", ts, amcl))
    _write(path, store, msgs)


def ur5_bag(path: Path) -> None:
    """A UR5 driven by trajectory commands (``joint_path_command``, no leading slash), wall clock."""
    store = _store()
    t = store.types
    t0 = 1_700_000_000.0
    msgs: list[tuple[str, str, float, object]] = []
    targets = [
        np.zeros(6),
        np.array([0.5, -1.2, 1.0, -1.4, -1.57, 0.0]),
        np.array([-0.4, -1.0, 1.4, -2.0, -1.57, 0.3]),
    ]
    for k in range(2):
        ts = t0 + 2.0 * k
        a, b = targets[k], targets[k + 1]
        points = [_point(store, a + (b - a) * (j / 20), 0.1 * j) for j in range(21)]
        msgs.append(
            (
                "joint_path_command",
                "trajectory_msgs/msg/JointTrajectory",
                ts,
                t["trajectory_msgs/msg/JointTrajectory"](
                    header=_header(store, ts), joint_names=UR5_JOINTS, points=points
                ),
            )
        )
    _write(path, store, msgs)


#: The gripper of :func:`gripper_command_bags`: asked to close at 1.0 s, asked to open at 2.2 s (3 s log).
GRIPPER_CLOSE_S, GRIPPER_CLOSED_M, GRIPPER_OPEN_S, GRIPPER_OPEN_M = 1.0, 0.01, 2.2, 0.04
#: ... and the opening its first result says it reached at 1.6 s (the fingers stopped on an object).
GRIPPER_REACHED_S, GRIPPER_REACHED_M = 1.6, 0.015


def _panda_joint_states(store, t0: float, *, ros1: bool) -> list[tuple[str, str, float, object]]:
    """3 s of /joint_states at 20 Hz for the Panda's arm joints only (no finger joint: the gripper is elsewhere)."""
    t = store.types
    start = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    out: list[tuple[str, str, float, object]] = []
    for k in range(61):
        ts = t0 + k * 0.05
        header = (
            _header(store, ts, "", k)
            if ros1
            else t["std_msgs/msg/Header"](stamp=_time(store, ts), frame_id="")
        )
        q = start + 0.2 * math.sin(k / 60 * math.pi)
        js = t["sensor_msgs/msg/JointState"](
            header=header, name=PANDA_JOINTS, position=q, velocity=np.zeros(0), effort=np.zeros(0)
        )
        out.append(("/joint_states", "sensor_msgs/msg/JointState", ts, js))
    return out


def gripper_command_bags(folder: Path) -> dict[str, Path]:
    """Two small logs of a Panda whose gripper state is only in control_msgs/GripperCommand (no gripper joint,
    no feedback), one with ROS 1 names, one with ROS 2 names (wall clock, 3 s each):

    * ``ros1``: a ROS 1 bag, ``/franka_gripper/gripper_action/goal`` (control_msgs/GripperCommandActionGoal)
      closing, its ``result`` (GripperCommandActionResult) at the opening reached, a second goal opening.
    * ``ros2``: a ROS 2 bag (mcap), ``/gripper_controller/gripper_cmd/goal``
      (control_msgs/action/GripperCommand_Goal) closing, ``.../result`` (control_msgs/action/GripperCommand_Result),
      then a ``/gripper_controller/command`` (control_msgs/msg/GripperCommand) opening.
    """
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as Writer2

    t0 = 1_700_000_100.0
    out = {}
    store = _store()
    t = store.types
    msgs = _panda_joint_states(store, t0, ros1=True)
    for at, width in ((GRIPPER_CLOSE_S, GRIPPER_CLOSED_M), (GRIPPER_OPEN_S, GRIPPER_OPEN_M)):
        goal = t["control_msgs/msg/GripperCommandActionGoal"](
            header=_header(store, t0 + at),
            goal_id=t["actionlib_msgs/msg/GoalID"](stamp=_time(store, t0 + at), id=f"goal-{at}"),
            goal=t["control_msgs/msg/GripperCommandGoal"](
                command=t["control_msgs/msg/GripperCommand"](position=width, max_effort=20.0)
            ),
        )
        msgs.append(
            (
                "/franka_gripper/gripper_action/goal",
                "control_msgs/msg/GripperCommandActionGoal",
                t0 + at,
                goal,
            )
        )
    result = t["control_msgs/msg/GripperCommandActionResult"](
        header=_header(store, t0 + GRIPPER_REACHED_S),
        status=_status(store, t0 + GRIPPER_REACHED_S, 3),
        result=t["control_msgs/msg/GripperCommandResult"](
            position=GRIPPER_REACHED_M, effort=20.0, stalled=True, reached_goal=False
        ),
    )
    msgs.append(
        (
            "/franka_gripper/gripper_action/result",
            "control_msgs/msg/GripperCommandActionResult",
            t0 + GRIPPER_REACHED_S,
            result,
        )
    )
    out["ros1"] = folder / "panda_gripper_goals.bag"
    _write(out["ros1"], store, msgs)

    store2 = _store_ros2()
    t2 = store2.types
    msgs = _panda_joint_states(store2, t0, ros1=False)
    cmd = t2["control_msgs/msg/GripperCommand"]
    msgs.append(
        (
            "/gripper_controller/gripper_cmd/goal",
            "control_msgs/action/GripperCommand_Goal",
            t0 + GRIPPER_CLOSE_S,
            t2["control_msgs/action/GripperCommand_Goal"](
                command=cmd(position=GRIPPER_CLOSED_M, max_effort=20.0)
            ),
        )
    )
    msgs.append(
        (
            "/gripper_controller/gripper_cmd/result",
            "control_msgs/action/GripperCommand_Result",
            t0 + GRIPPER_REACHED_S,
            t2["control_msgs/action/GripperCommand_Result"](
                position=GRIPPER_REACHED_M, effort=20.0, stalled=True, reached_goal=False
            ),
        )
    )
    msgs.append(
        (
            "/gripper_controller/command",
            "control_msgs/msg/GripperCommand",
            t0 + GRIPPER_OPEN_S,
            cmd(position=GRIPPER_OPEN_M, max_effort=20.0),
        )
    )
    out["ros2"] = folder / "panda_gripper_goals_ros2"
    with Writer2(out["ros2"], version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conns = {}
        for topic, typ, ts, msg in sorted(msgs, key=lambda m: m[2]):
            if topic not in conns:
                conns[topic] = writer.add_connection(topic, typ, typestore=store2)
            writer.write(conns[topic], int(round(ts * 1e9)), store2.serialize_cdr(msg, typ))
    return out


if __name__ == "__main__":
    panda_bag(HERE / "panda_sim_arm.bag")
    ur5_bag(HERE / "ur5_trajectory.bag")
