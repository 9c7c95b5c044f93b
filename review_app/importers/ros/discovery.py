"""Finding the topics a log's joints, base pose, grippers and robot come from (:func:`discover`).

The topic config names topics (``/joint_states``); a real log may name them
without the leading slash (``joint_states``), under a namespace
(``/robot1/joint_states``), or carry the joints in another message type (an
industrial arm's ``trajectory_msgs/JointTrajectory``, the feedback of a
``control_msgs/FollowJointTrajectory`` action). Discovery matches names
loosely, chooses among candidates by message type, and says what it chose.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from review_app.errors import EpisodeFileError

from .bags import _Conn
from .topics import TopicConfig, default_topic_config_path

__all__: list[str] = []

#: Message types that carry joint positions, best first, with the words the report uses.
JOINT_KINDS = {
    "sensor_msgs/msg/JointState": "joint states",
    "control_msgs/msg/FollowJointTrajectoryActionFeedback": "FollowJointTrajectory feedback",
    "control_msgs/action/FollowJointTrajectory_FeedbackMessage": "FollowJointTrajectory feedback",
    "control_msgs/msg/JointTrajectoryControllerState": "trajectory controller state",
    "trajectory_msgs/msg/JointTrajectory": "joint trajectory commands",
}
ODOMETRY_TYPE = "nav_msgs/msg/Odometry"
AMCL_TYPES = ("geometry_msgs/msg/PoseWithCovarianceStamped", "geometry_msgs/msg/PoseStamped")
TF_TYPES = ("tf2_msgs/msg/TFMessage", "tf/msg/tfMessage")
GRIPPER_TYPES = (
    "control_msgs/msg/GripperCommandActionFeedback",
    "control_msgs/action/GripperCommand_FeedbackMessage",
)
#: ``control_msgs/GripperCommand`` goals and commands (the opening asked for), ROS 1 and ROS 2 names.
GRIPPER_COMMAND_TYPES = (
    "control_msgs/msg/GripperCommandActionGoal",
    "control_msgs/action/GripperCommand_Goal",
    "control_msgs/msg/GripperCommand",
)
#: ``control_msgs/GripperCommand`` results (the opening reached), ROS 1 and ROS 2 names.
GRIPPER_RESULT_TYPES = (
    "control_msgs/msg/GripperCommandActionResult",
    "control_msgs/action/GripperCommand_Result",
)
RESULT_TYPES = (
    "control_msgs/msg/FollowJointTrajectoryActionResult",
    "control_msgs/action/FollowJointTrajectory_GetResult_Response",
)
DESCRIPTION_TYPE = "std_msgs/msg/String"


@dataclass(frozen=True)
class TopicPlan:
    """The topics one import reads, as found in the log."""

    joint_topic: str
    #: Type of ``joint_topic`` (one of :data:`JOINT_KINDS`).
    joint_type: str
    tf_topics: tuple[str, ...] = ()
    odometry_topic: str = ""
    amcl_topic: str = ""
    #: hand -> GripperCommand feedback topic
    gripper_topics: dict[str, str] = field(default_factory=dict)
    #: hand -> GripperCommand goal/command topics and result topics (used where there is no feedback)
    gripper_command_topics: dict[str, tuple[str, ...]] = field(default_factory=dict)
    gripper_result_topics: dict[str, tuple[str, ...]] = field(default_factory=dict)
    pressure_topics: dict[str, str] = field(default_factory=dict)
    result_topics: tuple[str, ...] = ()
    description_topic: str = ""
    notes: tuple[str, ...] = ()

    @property
    def wanted_topics(self) -> set[str]:
        topics = {self.joint_topic, *self.tf_topics, *self.result_topics}
        topics.update(t for t in (self.odometry_topic, self.amcl_topic, self.description_topic) if t)
        topics.update(self.gripper_topics.values())
        for found in (*self.gripper_command_topics.values(), *self.gripper_result_topics.values()):
            topics.update(found)
        topics.update(self.pressure_topics)
        return topics

    @property
    def joint_kind(self) -> str:
        return JOINT_KINDS.get(self.joint_type, "joint states")


def _bare(topic: str) -> str:
    return topic.strip().strip("/")


def _matches(wanted: str, topic: str) -> int:
    """How well a log topic matches a configured name: 2 same name, 1 same under a namespace, 0 not."""
    w, t = _bare(wanted), _bare(topic)
    if not w:
        return 0
    if w == t:
        return 2
    if t.endswith("/" + w):
        return 1
    return 0


#: The last names of an action's topics (ROS 1 ``goal``, ROS 2 ``_action/feedback``), and of a command topic.
_ACTION_PARTS = ("goal", "result", "feedback", "status", "cancel", "_action", "command")


def _action_of(topic: str) -> str:
    """The action (or controller) a gripper topic belongs to: its name without the action's own parts."""
    parts = _bare(topic).split("/")
    while len(parts) > 1 and parts[-1] in _ACTION_PARTS:
        parts.pop()
    return "/".join(parts)


def _of_hand(hand: str, action_topic: str, topic: str) -> bool:
    """Whether a gripper topic is ``hand``'s: under its configured action, else named after the hand
    (``right`` anywhere, or a name part starting ``r_`` as the PR2's ``r_gripper_controller``)."""
    if action_topic:
        return bool(_matches(action_topic, topic) or _matches(_action_of(action_topic), _action_of(topic)))
    parts = _bare(topic).split("/")
    return hand in topic or (bool(hand) and any(p.startswith(hand[0] + "_") for p in parts))


def _gripper_sources(
    config: TopicConfig, topics: dict[str, tuple[str, int]], types: tuple[str, ...]
) -> dict[str, tuple[str, ...]]:
    """hand -> the topics of ``types`` that are its gripper's; the robot's one gripper ("") when no hand
    claims them and they are all under one controller (the first part of their names)."""
    found = sorted(tp for tp, (ty, _) in topics.items() if ty in types)
    out: dict[str, tuple[str, ...]] = {}
    for g in config.grippers:
        mine = tuple(tp for tp in found if _of_hand(g.hand, g.action_topic, tp))
        if mine:
            out[g.hand] = mine
    if not out and found and len({_bare(tp).split("/")[0] for tp in found}) == 1:
        out[""] = tuple(found)
    return out


def config_name(config: TopicConfig) -> str:
    """How a message names the topic config: the bundled one by its place in the project, not an install path."""
    if Path(config.path).resolve() == default_topic_config_path().resolve():
        return "the bundled topic config data/topics/pr2.toml"
    return f"the topic config {config.path}"


def _pick(wanted: str, types: tuple[str, ...], topics: dict[str, tuple[str, int]]) -> tuple[str, list[str]]:
    """The best log topic for a configured name among ``types``; and the other candidates.

    Ranked by name match (same name, namespaced, any), then by type order, then message count.
    """
    candidates = [(tp, ty, n) for tp, (ty, n) in topics.items() if ty in types]
    if not candidates:
        return "", []
    ranked = sorted(candidates, key=lambda c: (-_matches(wanted, c[0]), types.index(c[1]), -c[2], c[0]))
    best = ranked[0][0]
    return best, [c[0] for c in ranked[1:]]


def discover(connections: dict[int, _Conn], config: TopicConfig, *, source: Path) -> TopicPlan:
    """Which topics of the log to read, for ``config``; raise naming the candidates when there are no joints."""
    topics: dict[str, tuple[str, int]] = {}
    for c in connections.values():
        typ, n = topics.get(c.topic, (c.msgtype, 0))
        topics[c.topic] = (typ, n + c.count)
    notes: list[str] = []
    joint_types = tuple(JOINT_KINDS)
    joint_topic, others = _pick(config.joint_state_topic, joint_types, topics)
    if not joint_topic and config.joint_state_topic in topics:
        joint_topic = (
            config.joint_state_topic
        )  # a type of its own: decoded as joint states, or refused saying why
    if not joint_topic:
        known = ", ".join(f"{tp} ({ty})" for tp, (ty, _) in sorted(topics.items())) or "(none)"
        kinds = ", ".join(sorted({t.replace("/msg/", "/").replace("/action/", "/") for t in JOINT_KINDS}))
        raise EpisodeFileError(
            f"{source.name}: no joint states on {config.joint_state_topic} (named by {config_name(config)}) "
            f"nor on any other topic of a joint type ({kinds}); topics in the log: {known}. "
            "If the joints are on one of them, name it as [joint_states] topic in a copy of "
            "data/topics/pr2.toml and pass it with --topics FILE"
        )
    joint_type = topics[joint_topic][0]
    if joint_topic != config.joint_state_topic or others:
        why = (
            f"{config.joint_state_topic} (named by {config_name(config)}) is not in the log"
            if config.joint_state_topic not in topics
            else f"it is named by {config_name(config)}"
        )
        line = (
            f"joints: read {joint_topic} ({joint_type}, {JOINT_KINDS.get(joint_type, 'joint states')}): {why}"
        )
        if others:
            shown = ", ".join(f"{tp} ({topics[tp][0]})" for tp in others)
            line += f"; other candidates: {shown} (choose one with --topics FILE)"
        notes.append(line)
    tf_topics = tuple(
        sorted(
            tp
            for tp, (ty, _) in topics.items()
            if ty in TF_TYPES and any(_matches(w, tp) for w in config.tf_topics)
        )
    )
    odometry_topic, odom_others = _pick(config.odometry_topic or "odom", (ODOMETRY_TYPE,), topics)
    if odometry_topic and odometry_topic != config.odometry_topic and config.odometry_topic:
        notes.append(
            f"base: {config.odometry_topic} is not in the log; using the odometry topic {odometry_topic}"
            + (f" (other candidates: {', '.join(odom_others)})" if odom_others else "")
        )
    amcl_topic, _ = _pick("amcl_pose", AMCL_TYPES, topics)
    if amcl_topic and _matches("amcl_pose", amcl_topic) == 0:
        amcl_topic = ""  # a PoseStamped of something else (a goal, a detected object) is no base pose
    gripper_topics: dict[str, str] = {}
    gripper_candidates = sorted(tp for tp, (ty, _) in topics.items() if ty in GRIPPER_TYPES)
    for g in config.grippers:
        for tp in gripper_candidates:
            if g.action_topic and _matches(g.action_topic, tp) or (not g.action_topic and g.hand in tp):
                gripper_topics[g.hand] = tp
                break
    if len(gripper_candidates) == 1 and not gripper_topics:
        gripper_topics[""] = gripper_candidates[0]  # the robot's one gripper
    gripper_commands = _gripper_sources(config, topics, GRIPPER_COMMAND_TYPES)
    gripper_results = _gripper_sources(config, topics, GRIPPER_RESULT_TYPES)
    pressure_topics = {}
    for g in config.grippers:
        if g.pressure_topic:
            found, _ = _pick(g.pressure_topic, tuple({topics[tp][0] for tp in topics}), topics)
            if found and _matches(g.pressure_topic, found):
                pressure_topics[found] = g.hand
    result_topics = tuple(sorted(tp for tp, (ty, _) in topics.items() if ty in RESULT_TYPES))
    description = ""
    for tp, (ty, _) in sorted(topics.items()):
        if ty == DESCRIPTION_TYPE and _matches("robot_description", tp):
            description = tp
            break
    return TopicPlan(
        joint_topic=joint_topic,
        joint_type=joint_type,
        tf_topics=tf_topics,
        odometry_topic=odometry_topic,
        amcl_topic=amcl_topic,
        gripper_topics=gripper_topics,
        gripper_command_topics=gripper_commands,
        gripper_result_topics=gripper_results,
        pressure_topics=pressure_topics,
        result_topics=result_topics,
        description_topic=description,
        notes=tuple(notes),
    )
