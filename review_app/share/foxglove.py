"""An episode as an MCAP file that Foxglove opens: the robot moving in the kitchen, with its narration.

Channels (times are the episode's own clock, epoch nanoseconds):

* ``/joint_states``: ``sensor_msgs/msg/JointState`` (ROS 2 CDR), the logged joints.
* ``/tf``: ``tf2_msgs/msg/TFMessage``: ``map`` to the robot's root link (the base pose)
  and every moving joint's parent link to child link, from forward kinematics;
  ``/tf_static``: the fixed joints, once. Foxglove's 3D panel places each link with them.
* ``/robot``: ``foxglove.SceneUpdate`` with the robot's visual meshes, each locked to its
  link frame (embedded STL), so the 3D panel draws the robot without its URDF files.
* ``/kitchen``: ``foxglove.SceneUpdate``: floor and facilities as labelled boxes in ``map``;
  ``/objects``: the objects' boxes, updated when they move.
* ``/narration``: ``foxglove.Log``, one line per narration segment at its start;
  ``/narration/segments``: ``foxglove.Event``, each segment's time span with its text,
  levels, record ids, objects and hand as metadata (``kind`` ``segment``).
* ``/bookmarks``: ``foxglove.Event``, each reviewer's bookmark of the episode (its span, with
  ``kind`` ``bookmark``, name, note, who made it and when as metadata).

The Foxglove messages use the official schemas (``foxglove-schemas-protobuf``),
written as protobuf with their file descriptor sets, so any MCAP reader decodes them.
"""

from __future__ import annotations

import datetime as dt
import heapq
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import numpy as np
from foxglove_schemas_protobuf.Color_pb2 import Color
from foxglove_schemas_protobuf.CubePrimitive_pb2 import CubePrimitive
from foxglove_schemas_protobuf.Event_pb2 import Event
from foxglove_schemas_protobuf.KeyValuePair_pb2 import KeyValuePair
from foxglove_schemas_protobuf.Log_pb2 import Log
from foxglove_schemas_protobuf.ModelPrimitive_pb2 import ModelPrimitive
from foxglove_schemas_protobuf.Pose_pb2 import Pose
from foxglove_schemas_protobuf.Quaternion_pb2 import Quaternion
from foxglove_schemas_protobuf.SceneEntity_pb2 import SceneEntity
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from foxglove_schemas_protobuf.TextPrimitive_pb2 import TextPrimitive
from foxglove_schemas_protobuf.Vector3_pb2 import Vector3
from google.protobuf import descriptor_pb2
from google.protobuf.message import Message
from google.protobuf.timestamp_pb2 import Timestamp
from mcap.writer import CompressionType, Writer

from review_app.episode import Episode
from review_app.memory import Bookmark
from review_app.narrate import Levels, Segment
from review_app.robot import Robot
from review_app.share.export_report import MAP_FRAME, ExportReport
from review_app.share.geometry import (
    UNKNOWN_OBJECT_RGB,
    RobotGeometry,
    kitchen_boxes,
    rgb_of,
    robot_geometry,
    stl_bytes,
)
from review_app.share.motion import EpisodeMotion, quaternions_xyzw, yaw_quaternion_xyzw
from review_app.share.narration import levels_text
from review_app.share.ros2 import (
    JOINT_STATE,
    JOINT_STATE_MSGDEF,
    TF_MESSAGE,
    TF_MESSAGE_MSGDEF,
    joint_state_cdr,
    tf_message_cdr,
)
from review_app.world import Kitchen

__all__ = ["FOXGLOVE_TOPICS", "bookmark_metadata", "segment_metadata", "write_foxglove_mcap"]

#: Topic -> schema name of every channel the export writes.
FOXGLOVE_TOPICS = {
    "/joint_states": JOINT_STATE,
    "/tf": TF_MESSAGE,
    "/tf_static": TF_MESSAGE,
    "/robot": "foxglove.SceneUpdate",
    "/kitchen": "foxglove.SceneUpdate",
    "/objects": "foxglove.SceneUpdate",
    "/narration": "foxglove.Log",
    "/narration/segments": "foxglove.Event",
    "/bookmarks": "foxglove.Event",
}
METADATA_NAME = "review_app.export"

Progress = Callable[[int, int], None]


def _file_descriptor_set(message: type[Message]) -> bytes:
    fds = descriptor_pb2.FileDescriptorSet()
    seen: set[str] = set()

    def add(fd) -> None:
        if fd.name in seen:
            return
        seen.add(fd.name)
        for dep in fd.dependencies:
            add(dep)
        fd.CopyToProto(fds.file.add())

    add(message.DESCRIPTOR.file)
    return fds.SerializeToString()


def _stamp(ns: int) -> Timestamp:
    return Timestamp(seconds=ns // 1_000_000_000, nanos=ns % 1_000_000_000)


def _ns(t: float) -> int:
    return max(0, int(round(t * 1e9)))


def _pose(T: np.ndarray) -> Pose:
    x, y, z, w = quaternions_xyzw(T[:3, :3][None])[0]
    p = T[:3, 3]
    return Pose(
        position=Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
        orientation=Quaternion(x=float(x), y=float(y), z=float(z), w=float(w)),
    )


def _color(rgb: tuple[int, int, int], alpha: float = 1.0) -> Color:
    return Color(r=rgb[0] / 255, g=rgb[1] / 255, b=rgb[2] / 255, a=alpha)


def segment_metadata(segment: Segment, levels: Levels, episode_id: str) -> list[tuple[str, str]]:
    """The key-value metadata of a segment's ``foxglove.Event`` (keys unique)."""
    h = segment.highlight
    return [
        ("kind", "segment"),
        ("text", segment.text),
        ("levels", levels_text(levels)),
        ("semantic", str(levels.semantic)),
        ("abstraction", str(levels.abstraction)),
        ("specificity", str(levels.specificity)),
        ("episode_id", episode_id),
        ("record_ids", ",".join(str(i) for i in segment.record_ids)),
        ("objects", ",".join(h.objects)),
        ("hand", h.hand or ""),
    ]


def bookmark_metadata(bookmark: Bookmark) -> list[tuple[str, str]]:
    """The key-value metadata of a bookmark's ``foxglove.Event`` (keys unique)."""
    made = dt.datetime.fromtimestamp(bookmark.made_at, dt.UTC).isoformat(timespec="seconds")
    return [
        ("kind", "bookmark"),
        ("name", bookmark.name),
        ("note", bookmark.note),
        ("by", bookmark.by),
        ("made_at", made),
        ("bookmark_id", str(bookmark.id)),
        ("episode_id", bookmark.episode_id),
    ]


# A message to write: (log time ns, order within that time, topic, bytes).
_Item = tuple[int, int, str, bytes]


def write_foxglove_mcap(
    path: Path,
    *,
    episode: Episode,
    robot: Robot,
    kitchen: Kitchen,
    segments: list[Segment],
    levels: Levels,
    rate_hz: float = 30.0,
    title: str = "",
    progress: Progress | None = None,
    bookmarks: Sequence[Bookmark] = (),
) -> ExportReport:
    """Write ``episode`` with its narration ``segments`` as a Foxglove MCAP file at ``path``.

    Args:
        rate_hz: joint states and TF at most this often (0: every sample).
        bookmarks: the reviewers' bookmarks of the episode, written as events on ``/bookmarks``.
        progress: called with (samples done, samples in all) as the samples are written.
    """
    motion = EpisodeMotion(episode, robot)
    geometry = robot_geometry(robot)
    idx = motion.sample_indices(rate_hz=rate_hz)
    t0 = _ns(float(episode.t[0]))
    counts: dict[str, int] = dict.fromkeys(FOXGLOVE_TOPICS, 0)
    streams: list[Iterator[_Item]] = [
        iter(_static_items(motion, geometry, kitchen, t0)),
        _sample_items(motion, idx, progress),
        _object_items(motion, kitchen, idx),
        iter(_narration_items(segments, levels, episode.meta.episode_id)),
        iter(_bookmark_items(bookmarks)),
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("wb") as out:
        writer = Writer(out, compression=CompressionType.ZSTD)
        writer.start(profile="", library="review_app export")
        schema_ids = {
            JOINT_STATE: writer.register_schema(JOINT_STATE, "ros2msg", JOINT_STATE_MSGDEF.encode()),
            TF_MESSAGE: writer.register_schema(TF_MESSAGE, "ros2msg", TF_MESSAGE_MSGDEF.encode()),
        }
        for message in (SceneUpdate, Log, Event):
            name = message.DESCRIPTOR.full_name
            schema_ids[name] = writer.register_schema(name, "protobuf", _file_descriptor_set(message))
        channels = {
            topic: writer.register_channel(
                topic,
                message_encoding="cdr" if schema.startswith(("sensor_msgs", "tf2_msgs")) else "protobuf",
                schema_id=schema_ids[schema],
            )
            for topic, schema in FOXGLOVE_TOPICS.items()
        }
        meta = episode.meta
        writer.add_metadata(
            METADATA_NAME,
            {
                "episode_id": meta.episode_id,
                "title": title,
                "levels": levels_text(levels),
                "robot": robot.name,
                "map": kitchen.name,
                "start_time": repr(float(episode.t[0])),
                "stop_time": repr(float(episode.t[-1])),
            },
        )
        for ns, _order, topic, data in heapq.merge(*streams, key=lambda item: (item[0], item[1])):
            writer.add_message(
                channel_id=channels[topic], log_time=ns, publish_time=ns, sequence=counts[topic], data=data
            )
            counts[topic] += 1
        writer.finish()
    return ExportReport(path, "foxglove", path.stat().st_size, counts, geometry.skipped)


def _static_items(motion: EpisodeMotion, geometry: RobotGeometry, kitchen: Kitchen, t0: int) -> list[_Item]:
    tree = motion.tree
    fixed = tree.fixed
    transforms = [e.fixed_transform() for e in fixed]
    tf_static = tf_message_cdr(
        t0,
        [(e.parent_link, e.child_link) for e in fixed],
        np.array([T[:3, 3] for T in transforms]).reshape(-1, 3),
        quaternions_xyzw(np.array([T[:3, :3] for T in transforms]).reshape(-1, 3, 3)),
    )
    robot_entities = [
        SceneEntity(
            timestamp=_stamp(t0),
            frame_id=mesh.link,
            id=f"robot/{mesh.name}",
            frame_locked=True,
            models=[
                ModelPrimitive(
                    pose=_pose(mesh.T_link_mesh),
                    scale=Vector3(x=1.0, y=1.0, z=1.0),
                    color=_color(mesh.rgb),
                    override_color=True,
                    media_type="model/stl",
                    data=stl_bytes(mesh.vertices, mesh.faces, mesh.normals, name=mesh.name),
                )
            ],
        )
        for mesh in geometry.meshes
    ]
    kitchen_entities = []
    for box in kitchen_boxes(kitchen):
        x, y, z, w = yaw_quaternion_xyzw(box.yaw)
        cx, cy, cz = box.center
        texts = []
        if box.labelled:
            texts.append(
                TextPrimitive(
                    pose=Pose(position=Vector3(x=cx, y=cy, z=cz + box.size[2] / 2 + 0.15)),
                    billboard=True,
                    font_size=14.0,
                    scale_invariant=True,
                    color=_color((20, 20, 20)),
                    text=box.name,
                )
            )
        kitchen_entities.append(
            SceneEntity(
                timestamp=_stamp(t0),
                frame_id=MAP_FRAME,
                id=f"kitchen/{box.name}",
                cubes=[
                    CubePrimitive(
                        pose=Pose(
                            position=Vector3(x=cx, y=cy, z=cz), orientation=Quaternion(x=x, y=y, z=z, w=w)
                        ),
                        size=Vector3(x=box.size[0], y=box.size[1], z=box.size[2]),
                        color=_color(box.rgb, 1.0 if box.name == "floor" else 0.85),
                    )
                ],
                texts=texts,
            )
        )
    return [
        (t0, 0, "/tf_static", tf_static),
        (t0, 1, "/robot", SceneUpdate(entities=robot_entities).SerializeToString()),
        (t0, 2, "/kitchen", SceneUpdate(entities=kitchen_entities).SerializeToString()),
    ]


def _sample_items(motion: EpisodeMotion, idx: np.ndarray, progress: Progress | None) -> Iterator[_Item]:
    episode = motion.episode
    tree = motion.tree
    names = list(episode.joint_names)
    frames = [("map", tree.root_link)] + [(e.parent_link, e.child_link) for e in tree.moving]
    total = int(idx.size)
    for done, i in enumerate(idx):
        ns = _ns(float(episode.t[i]))
        q = motion.configuration(int(i))
        transforms = [motion.root_in_map(int(i)), *motion.moving_transforms(q)]
        T = np.array(transforms)
        yield ns, 3, "/joint_states", joint_state_cdr(ns, names, episode.joint_positions[i])
        yield ns, 4, "/tf", tf_message_cdr(ns, frames, T[:, :3, 3], quaternions_xyzw(T[:, :3, :3]))
        if progress is not None and (done % 100 == 0 or done + 1 == total):
            progress(done + 1, total)


def _object_items(motion: EpisodeMotion, kitchen: Kitchen, idx: np.ndarray) -> Iterator[_Item]:
    if not motion.object_names:
        return
    t = motion.episode.t[idx]
    spans = motion.object_held_spans()
    carried = np.zeros(t.size, dtype=bool)
    for a, b in spans:
        carried |= (t > a) & (t < b)
    times = np.unique(np.concatenate([motion.object_change_times(), t[carried]]))
    times = times[(times >= motion.episode.t[0]) & (times <= motion.episode.t[-1])]
    if times.size == 0 or times[0] > motion.episode.t[0]:
        times = np.concatenate([[motion.episode.t[0]], times])
    sent: dict[str, np.ndarray] = {}
    for when in times:
        ns = _ns(float(when))
        entities = []
        for name, position in motion.object_positions(float(when)).items():
            last = sent.get(name)
            if last is not None and np.abs(last - position).max() < 5e-4:
                continue
            sent[name] = position
            spec = kitchen.objects.get(name)
            size = spec.size if spec else (0.08, 0.08, 0.1)
            rgb = rgb_of(spec.color) if spec else UNKNOWN_OBJECT_RGB
            entities.append(
                SceneEntity(
                    timestamp=_stamp(ns),
                    frame_id=MAP_FRAME,
                    id=f"objects/{name}",
                    cubes=[
                        CubePrimitive(
                            pose=Pose(
                                position=Vector3(
                                    x=float(position[0]), y=float(position[1]), z=float(position[2])
                                ),
                                orientation=Quaternion(w=1.0),
                            ),
                            size=Vector3(x=size[0], y=size[1], z=size[2]),
                            color=_color(rgb),
                        )
                    ],
                )
            )
        if entities:
            yield ns, 5, "/objects", SceneUpdate(entities=entities).SerializeToString()


def _narration_items(segments: list[Segment], levels: Levels, episode_id: str) -> list[_Item]:
    items: list[_Item] = []
    for seg in sorted(segments, key=lambda s: (s.t_start, s.t_stop)):
        start, stop = _ns(seg.t_start), _ns(max(seg.t_stop, seg.t_start))
        log = Log(timestamp=_stamp(start), level=Log.INFO, message=seg.text, name="narrator", file="")
        event = Event(
            start_time=_stamp(start),
            end_time=_stamp(stop),
            metadata=[KeyValuePair(key=k, value=v) for k, v in segment_metadata(seg, levels, episode_id)],
        )
        items.append((start, 6, "/narration", log.SerializeToString()))
        items.append((start, 7, "/narration/segments", event.SerializeToString()))
    return items


def _bookmark_items(bookmarks: Sequence[Bookmark]) -> list[_Item]:
    items: list[_Item] = []
    for b in sorted(bookmarks, key=lambda b: (b.t_from, b.t_to, b.id)):
        start, stop = _ns(b.t_from), _ns(b.t_to)
        event = Event(
            start_time=_stamp(start),
            end_time=_stamp(stop),
            metadata=[KeyValuePair(key=k, value=v) for k, v in bookmark_metadata(b)],
        )
        items.append((start, 8, "/bookmarks", event.SerializeToString()))
    return items
