"""``review-app import`` of a ROS log: the joint states, base pose and grippers into an Episode, with a report."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from review_app.episode import Episode, EpisodeMeta
from review_app.errors import EpisodeFileError
from review_app.importers.report import ImportReport, ImportResult
from review_app.robot import Robot, load_robot

from .bags import _open_source
from .decode import _collect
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
    robot = robot or load_robot()
    config = topics if isinstance(topics, TopicConfig) else load_topic_config(topics)
    src = _open_source(path)
    col = _collect(src, config, progress=progress)
    warnings: list[str] = list(src.warnings)

    by_topic: dict[str, tuple[str, int]] = {}
    for c in src.connections.values():
        typ, n = by_topic.get(c.topic, (c.msgtype, 0))
        by_topic[c.topic] = (typ, n + c.count)
    used = tuple((tp, ty, n) for tp, (ty, n) in sorted(by_topic.items()) if tp in config.wanted_topics)
    ignored = tuple((tp, ty, n) for tp, (ty, n) in sorted(by_topic.items()) if tp not in config.wanted_topics)
    for topic, err in sorted(col.undecodable.items()):
        warnings.append(f"topic {topic} cannot be decoded: {err}")
    for topic, n in sorted(col.decode_errors.items()):
        warnings.append(f"{n} messages on {topic} did not decode (cut short or another layout); skipped")

    if not col.js_groups:
        if config.joint_state_topic in col.undecodable:
            raise EpisodeFileError(
                f"{path}: the joint-state topic {config.joint_state_topic} cannot be decoded: "
                f"{col.undecodable[config.joint_state_topic]}"
            )
        known = ", ".join(f"{tp} ({ty})" for tp, (ty, _) in sorted(by_topic.items())) or "(none)"
        raise EpisodeFileError(
            f"{path}: no joint states on {config.joint_state_topic} (named by {config.path}); "
            f"topics in the log: {known}"
        )

    t = _joint_clock(col, config, warnings)
    columns, unknown = _joint_columns(col, t, robot, config, warnings)
    if unknown:
        warnings.append(
            f"{len(unknown)} joints in the log are not in the URDF {robot.urdf_path.name}, ignored: {', '.join(unknown)}"
        )
    imported = tuple(n for n in robot.joint_names if n in columns)
    derived: list[str] = []
    notes: list[str] = []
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

    base_poses, base_what = _base_pose(col, t, config, warnings)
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
    return ImportResult(episode, report)
