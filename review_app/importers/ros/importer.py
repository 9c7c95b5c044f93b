"""``review-app import`` of a ROS log: the joint states, base pose and grippers into an Episode, with a report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from review_app.episode import Episode, EpisodeMeta
from review_app.errors import EpisodeFileError
from review_app.importers.report import ImportReport, ImportResult
from review_app.robot import Robot, load_robot, robot_from_description

from .bags import _open_source
from .decode import _collect, _Collected
from .discovery import TopicPlan, config_name, discover
from .series import _base_pose, _joint_clock, _joint_columns, _log_columns
from .topics import TopicConfig, load_topic_config

__all__ = ["import_rosbag"]


def import_rosbag(
    source: str | Path,
    *,
    robot: Robot | None = None,
    robot_ref: str = "pr2",
    topics: TopicConfig | str | Path | None = None,
    map_ref: str = "",
    progress: bool = False,
) -> ImportResult:
    """Read a ROS 1 bag, ROS 2 bag folder or MCAP file into an Episode.

    Args:
        source: the log.
        robot: the robot the log is of (default: the bundled PR2).
        robot_ref: what the episode's metadata names as its robot (bundled name or path).
        topics: topic-mapping config or its path (default ``data/topics/pr2.toml``).
        map_ref: the kitchen map the episode's metadata names ("" for none).
        progress: show a progress bar on stderr.

    Raises:
        EpisodeFileError: the log cannot be read or lacks the joint states.
    """
    path = Path(source)
    config = topics if isinstance(topics, TopicConfig) else load_topic_config(topics)
    src = _open_source(path)
    if not src.connections:  # MCAP, or a bag without index: its topics are known only once walked
        before = len(src.warnings)
        for _ in src.messages(set()):
            pass
        del src.warnings[before:]  # the reading pass says them again
        for conn in src.connections.values():
            conn.count = 0
    try:
        plan = discover(src.connections, config, source=path)
    except EpisodeFileError:
        src.close()
        raise
    col = _collect(src, plan, progress=progress, base_frame=config.base_frame)
    warnings: list[str] = list(src.warnings)
    notes: list[str] = list(plan.notes)
    if robot is None and col.robot_description:
        robot = robot_from_description(col.robot_description, name=path.stem)
        robot_ref = robot_ref if robot_ref != "pr2" else ""
        notes.append(f"robot: the URDF of the log's {plan.description_topic} topic ({robot.name})")
    robot = robot or load_robot()

    by_topic: dict[str, tuple[str, int]] = {}
    for c in src.connections.values():
        typ, n = by_topic.get(c.topic, (c.msgtype, 0))
        by_topic[c.topic] = (typ, n + c.count)
    wanted = plan.wanted_topics
    used = tuple((tp, ty, n) for tp, (ty, n) in sorted(by_topic.items()) if tp in wanted)
    ignored = tuple((tp, ty, n) for tp, (ty, n) in sorted(by_topic.items()) if tp not in wanted)
    for topic, err in sorted(col.undecodable.items()):
        warnings.append(f"topic {topic} cannot be decoded: {err}")
    for topic, n in sorted(col.decode_errors.items()):
        warnings.append(f"{n} messages on {topic} did not decode (cut short or another layout); skipped")

    if not col.js_groups:
        if plan.joint_topic in col.undecodable:
            raise EpisodeFileError(
                f"{path}: the joint-state topic {plan.joint_topic} cannot be decoded: "
                f"{col.undecodable[plan.joint_topic]}"
            )
        known = ", ".join(f"{tp} ({ty})" for tp, (ty, _) in sorted(by_topic.items())) or "(none)"
        raise EpisodeFileError(
            f"{path}: no joint positions in the messages on {plan.joint_topic} (read as {plan.joint_kind}; "
            f"{config_name(config)} names {config.joint_state_topic}); topics in the log: {known}. "
            "Name another joint topic with --topics FILE"
        )
    notes.insert(0, f"joints from {plan.joint_topic} ({plan.joint_type}, {plan.joint_kind})")

    t = _joint_clock(col, config, warnings)
    columns, unknown = _joint_columns(col, t, robot, config, warnings)
    if unknown:
        warnings.append(
            f"{len(unknown)} joints in the log are not in the URDF {robot.urdf_path.name}, ignored: {', '.join(unknown)}"
        )
    imported = tuple(n for n in robot.joint_names if n in columns)
    derived: list[str] = []
    # Grippers the log gives only as a gap width.
    log_columns = _log_columns(col, t)
    for g in config.grippers:
        if g.joint in columns or g.joint not in robot.joint_names:
            continue
        if g.gap_joint and g.gap_joint in log_columns:
            lo, hi = robot.joint_limits(g.joint)
            frac = np.clip(log_columns[g.gap_joint] / g.gap_open_m, 0.0, 1.0)
            columns[g.joint] = lo + frac * (hi - lo)
            derived.append(g.joint)
            notes.append(f"{g.hand} gripper: {g.joint} derived from the gap width {g.gap_joint}")
    _gripper_actions(col, t, robot, plan, columns, derived, notes)
    for name, mimic in robot.mimics.items():
        if name not in columns and mimic.source in columns:
            columns[name] = mimic.multiplier * columns[mimic.source] + mimic.offset
            derived.append(name)
    neutral_values = robot.neutral_joints()
    neutral = [n for n in robot.joint_names if n not in columns]
    for name in neutral:
        columns[name] = np.full(len(t), neutral_values[name])
    if derived:
        warnings.append(f"URDF joints the log lacks, derived: {', '.join(derived)}")
    if neutral:
        warnings.append(f"URDF joints the log lacks, held at their neutral value: {', '.join(neutral)}")
    if col.stock_types:
        warnings.append(
            "the log stores no definition of "
            f"{', '.join(sorted(col.stock_types))}: decoded with the standard ROS definitions"
        )
    for hand, values in sorted(col.pressure.items()):
        arr = np.asarray(values)
        notes.append(
            f"{hand} fingertip pressure: {len(arr)} readings, highest {arr.max():.0f}, "
            f"largest rise over the first reading {arr.max() - arr[0]:.0f} (raw units)"
        )

    for stamp, code, text in col.results:
        outcome = "succeeded" if code == 0 else f"failed with error code {code}"
        notes.append(
            f"trajectory goal {outcome} at {stamp - t[0]:.2f} s" + (f": {text}" if text and code else "")
        )
    base_poses, base_what = _base_pose(
        col,
        t,
        config,
        warnings,
        odometry_topic=plan.odometry_topic,
        amcl_topic=plan.amcl_topic,
        tf_topics=plan.tf_topics,
        type_of={tp: ty for tp, (ty, _) in by_topic.items()},
    )
    joint_names = tuple(robot.joint_names)
    positions = np.column_stack([columns[n] for n in joint_names])
    meta = EpisodeMeta(
        episode_id=path.stem if path.is_file() else path.name,
        robot=robot_ref,
        map=map_ref,
        scene="",
        task="",
        start_time=float(t[0]),
        timezone="UTC",
        source=src.format.split("-")[0],
    )
    episode = Episode(
        meta=meta,
        t=t,
        joint_names=joint_names,
        joint_positions=positions,
        base_poses=base_poses,
        warnings=tuple(warnings),
    )
    report = ImportReport(
        source=str(path),
        source_format=src.format,
        messages_read=col.messages,
        topics_used=used,
        topics_ignored=ignored,
        joints_imported=imported,
        joints_unknown=tuple(unknown),
        joints_derived=tuple(derived),
        joints_neutral=tuple(neutral),
        base_source=base_what,
        notes=tuple(notes),
        warnings=tuple(warnings),
    )
    description = robot.urdf_text if robot.urdf_path.name.endswith(".robot_description.urdf") else ""
    config_text = _robot_config(robot) if description and robot.hands else ""
    return ImportResult(episode, report, robot_description=description, robot_config=config_text)


def _robot_config(robot: Robot) -> str:
    """The ``.toml`` beside a URDF that gives ``robot`` its name, base frame and hands."""

    def q(text: str) -> str:
        return json.dumps(text)  # a JSON string is a TOML basic string

    lines = [f"name = {q(robot.name)}", f"base_frame = {q(robot.base_frame)}"]
    for hand, spec in robot.hands.items():
        lines += [
            "",
            f"[hands.{q(hand)}]",
            f"tcp_frame = {q(spec.tcp_frame)}",
            f"gripper_joint = {q(spec.gripper_joint)}",
            f"arm_base_frame = {q(spec.arm_base_frame)}",
        ]
    return "\n".join(lines) + "\n"


def _gripper_actions(
    col: _Collected,
    t: np.ndarray,
    robot: Robot,
    plan: TopicPlan,
    columns: dict[str, np.ndarray],
    derived: list[str],
    notes: list[str],
) -> None:
    """Gripper joints the log lacks, from ``control_msgs/GripperCommand`` feedback (opening in metres)."""
    for hand, rows in sorted(col.gripper.items()):
        spec = robot.hands.get(hand) or (next(iter(robot.hands.values())) if len(robot.hands) == 1 else None)
        topic = plan.gripper_topics[hand]
        if spec is None:
            notes.append(
                f"gripper: {topic} ({len(rows)} feedback messages) is not tied to a hand: the robot "
                f"{robot.name} names no hands (give its .toml with [hands.*])"
            )
            continue
        if spec.gripper_joint in columns:
            notes.append(f"{spec.name} gripper: from the joint {spec.gripper_joint}; {topic} not needed")
            continue
        arr = np.asarray(sorted(rows), dtype=float)
        opening_m = np.interp(t, arr[:, 0], arr[:, 1])
        lo, hi = robot.joint_limits(spec.gripper_joint)
        columns[spec.gripper_joint] = np.clip(opening_m, lo, hi)
        derived.append(spec.gripper_joint)
        notes.append(f"{spec.name} gripper: {spec.gripper_joint} from the GripperCommand feedback on {topic}")
    for hand, goals in sorted(col.gripper_goals.items()):
        spec = robot.hands.get(hand) or (next(iter(robot.hands.values())) if len(robot.hands) == 1 else None)
        topics = ", ".join(plan.gripper_command_topics[hand])
        if spec is None:
            notes.append(
                f"gripper: {topics} ({len(goals)} GripperCommand goals) is not tied to a hand: the robot "
                f"{robot.name} names no hands (give its .toml with [hands.*])"
            )
            continue
        if spec.gripper_joint in columns:
            notes.append(
                f"{spec.name} gripper: from {spec.gripper_joint}; the GripperCommand goals on {topics} not needed"
            )
            continue
        lo, hi = robot.joint_limits(spec.gripper_joint)
        results = col.gripper_results.get(hand, [])
        columns[spec.gripper_joint] = np.clip(_commanded_opening(t, goals, results, open_m=hi), lo, hi)
        derived.append(spec.gripper_joint)
        reached = (
            f"; where a result on {', '.join(plan.gripper_result_topics[hand])} follows, the fingers move "
            "from the goal to the opening it reached"
            if results
            else ""
        )
        notes.append(
            f"{spec.name} gripper: {spec.gripper_joint} from {len(goals)} GripperCommand goals on {topics} "
            f"(the opening asked for, taken as reached when asked{reached}; open before the first goal)"
        )


def _commanded_opening(
    t: np.ndarray, goals: list[tuple[float, float]], results: list[tuple[float, float]], *, open_m: float
) -> np.ndarray:
    """The gripper opening on clock ``t`` from its goals (stamp, opening) and results (stamp, opening reached).

    Open (``open_m``) before the first goal; each goal's opening from its stamp on, or, where a result
    comes before the next goal, a straight move from the opening before the goal to the result's.
    """
    goals, results = sorted(goals), sorted(results)
    knots_t: list[float] = [-np.inf]
    knots_v: list[float] = [open_m]
    for k, (stamp, asked) in enumerate(goals):
        until = goals[k + 1][0] if k + 1 < len(goals) else np.inf
        done = [r for r in results if stamp < r[0] < until]
        knots_t.append(stamp)
        knots_v.append(knots_v[-1])  # where the fingers were when asked
        if done:
            knots_t.append(done[0][0])
            knots_v.append(done[0][1])
        else:
            knots_t.append(np.nextafter(stamp, np.inf))
            knots_v.append(asked)
    knot_t = np.asarray(knots_t[1:], dtype=float)
    knot_v = np.asarray(knots_v[1:], dtype=float)
    return np.interp(t, knot_t, knot_v, left=open_m)
