"""An episode as a Rerun recording (``.rrd``): the robot from its URDF, moving, with its narration.

Entities, on the timestamp timeline ``time`` (the episode's own clock, so a Rerun
user's data of the same moments lines up):

* ``/<robot>``: the URDF (visual and collision geometry, by Rerun's URDF loader);
  ``/tf_static/<joint>``: its fixed joints; ``/transforms/<joint>``: each moving joint's
  transform over time (parent link to child link frame);
  ``/transforms/base``: the base pose, ``map`` to the root link.
* ``/world``: the map frame (``map``); ``/world/base_path``: the path the base drove;
  ``/world/kitchen/floor`` and ``/world/kitchen/facilities``: the kitchen's boxes;
  ``/world/objects/<name>``: each object's box, moving when carried.
* ``/narration``: each narration segment as a ``TextLog`` at its start;
  ``/narration/segments``: the same segments with their span (``t_start``, ``t_stop``),
  levels and record ids as ``AnyValues``, so a query reads them back.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import rerun as rr

from review_app.episode import Episode
from review_app.narrate import Levels, Segment
from review_app.robot import Robot
from review_app.share.export_report import MAP_FRAME, ExportReport
from review_app.share.geometry import UNKNOWN_OBJECT_RGB, kitchen_boxes, rgb_of
from review_app.share.motion import EpisodeMotion, yaw_quaternion_xyzw
from review_app.share.narration import levels_text
from review_app.world import Kitchen

__all__ = ["RERUN_TIMELINE", "rerun_entities", "write_rerun_recording"]

RERUN_TIMELINE = "time"
APPLICATION_ID = "review_app"

Progress = Callable[[int, int], None]


def rerun_entities(robot_name: str, joints: list[str], objects: list[str]) -> list[str]:
    """The entity paths an export writes (besides the URDF's own geometry)."""
    return [
        f"/{robot_name}",
        *(f"/transforms/{j}" for j in joints),
        "/transforms/base",
        "/world",
        "/world/base_path",
        "/world/kitchen/floor",
        "/world/kitchen/facilities",
        *(f"/world/objects/{o}" for o in objects),
        "/narration",
        "/narration/segments",
    ]


def _resolved_urdf(robot: Robot, folder: Path) -> Path:
    """A copy of the robot's URDF with ``package://`` mesh URIs made absolute paths."""
    text = robot.urdf_path.read_text()

    def resolve(match: re.Match[str]) -> str:
        package, rest = match.group(1), match.group(2)
        for base in robot.package_dirs:
            candidate = Path(base) / package / rest
            if candidate.is_file():
                return str(candidate)
        return match.group(0)

    text = re.sub(r"package://([^/\"']+)/([^\"']+)", resolve, text)
    out = folder / robot.urdf_path.name
    out.write_text(text)
    return out


def _times(t: np.ndarray) -> rr.TimeColumn:
    return rr.TimeColumn(RERUN_TIMELINE, timestamp=np.round(np.asarray(t) * 1e9).astype("datetime64[ns]"))


def write_rerun_recording(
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
) -> ExportReport:
    """Write ``episode`` with its narration ``segments`` as a Rerun recording at ``path``.

    Args:
        rate_hz: joint transforms at most this often (0: every sample).
        progress: called with (joints done, joints in all) as the transforms are written.
    """
    motion = EpisodeMotion(episode, robot)
    idx = motion.sample_indices(rate_hz=rate_hz)
    times = _times(episode.t[idx])
    counts: dict[str, int] = {}
    path.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=episode.meta.episode_id)
    rec.save(path)
    try:
        if title:
            rec.send_recording_name(title)
        meta = episode.meta
        rec.send_property(
            "episode",
            rr.AnyValues(
                episode_id=meta.episode_id,
                robot=robot.name,
                map=kitchen.name,
                task=meta.task,
                scene=meta.scene,
                levels=levels_text(levels),
            ),
        )
        with tempfile.TemporaryDirectory(prefix="review-app-urdf-") as tmp:
            tree = rr.urdf.UrdfTree.from_file_path(_resolved_urdf(robot, Path(tmp)))
            rec.send_chunks(tree.stream(include_joint_transforms=False))
            rec.flush()
        counts[f"/{tree.name}"] = 1
        values = motion.joint_values(motion.configurations(idx))
        static = [j for j in tree.joints() if j.name not in values]
        for fixed in static:
            transform = fixed.compute_transform(np.zeros(fixed.num_values), clamp=False)
            rec.log(f"/tf_static/{fixed.name}", transform, static=True)
        counts["/tf_static"] = len(static)
        total = len(values)
        for done, (name, value) in enumerate(values.items()):
            joint = tree.get_joint_by_name(name)
            if joint is None:  # the same URDF: cannot happen unless Rerun reads it differently
                raise RuntimeError(f"Rerun's URDF loader has no joint {name!r} of {robot.urdf_path}")
            rec.send_columns(
                f"/transforms/{name}",
                indexes=[times],
                columns=joint.compute_transform_columns(value, clamp=False),
            )
            counts[f"/transforms/{name}"] = int(idx.size)
            if progress is not None:
                progress(done + 1, total)
        _log_world(rec, motion, kitchen, idx, tree.root_link().name, counts)
        _log_narration(rec, segments, levels, counts)
        rec.flush()
    finally:
        rec.disconnect()
    return ExportReport(path, "rerun", path.stat().st_size, counts)


def _log_world(
    rec: rr.RecordingStream,
    motion: EpisodeMotion,
    kitchen: Kitchen,
    idx: np.ndarray,
    root_link: str,
    counts: dict[str, int],
) -> None:
    episode = motion.episode
    # the map frame is the /world entity's own frame, so the robot sits among the world's entities
    rec.log("/world", rr.Transform3D(parent_frame="tf#/world", child_frame=MAP_FRAME), static=True)
    counts["/world"] = 1
    poses = episode.base_poses[idx]
    half = poses[:, 2] / 2
    rec.send_columns(
        "/transforms/base",
        indexes=[_times(episode.t[idx])],
        columns=rr.Transform3D.columns(
            translation=np.column_stack([poses[:, 0], poses[:, 1], np.zeros(len(poses))]),
            quaternion=np.column_stack(
                [np.zeros(len(poses)), np.zeros(len(poses)), np.sin(half), np.cos(half)]
            ),
            parent_frame=[MAP_FRAME] * len(poses),
            child_frame=[root_link] * len(poses),
        ),
    )
    counts["/transforms/base"] = int(idx.size)
    path = np.column_stack([poses[:, 0], poses[:, 1], np.full(len(poses), 0.02)])
    rec.log("/world/base_path", rr.LineStrips3D([path], colors=[(120, 120, 200)], radii=[0.01]), static=True)
    counts["/world/base_path"] = 1
    boxes = kitchen_boxes(kitchen)
    floor, facilities = boxes[0], boxes[1:]
    rec.log(
        "/world/kitchen/floor",
        rr.Boxes3D(
            centers=[floor.center],
            half_sizes=[tuple(s / 2 for s in floor.size)],
            colors=[floor.rgb],
            fill_mode="solid",
        ),
        static=True,
    )
    rec.log(
        "/world/kitchen/facilities",
        rr.Boxes3D(
            centers=[b.center for b in facilities],
            half_sizes=[tuple(s / 2 for s in b.size) for b in facilities],
            quaternions=[rr.Quaternion(xyzw=yaw_quaternion_xyzw(b.yaw)) for b in facilities],
            colors=[b.rgb for b in facilities],
            labels=[b.name for b in facilities],
            fill_mode="solid",
        ),
        static=True,
    )
    counts["/world/kitchen/floor"] = 1
    counts["/world/kitchen/facilities"] = len(facilities)
    t = episode.t[idx]
    change = motion.object_change_times()
    when = np.unique(np.concatenate([t, change[(change >= t[0]) & (change <= t[-1])]])) if t.size else t
    for name in motion.object_names:
        spec = kitchen.objects.get(name)
        size = spec.size if spec else (0.08, 0.08, 0.1)
        rgb = rgb_of(spec.color) if spec else UNKNOWN_OBJECT_RGB
        entity = f"/world/objects/{name}"
        rec.log(
            entity,
            rr.Boxes3D(
                half_sizes=[tuple(s / 2 for s in size)], colors=[rgb], labels=[name], fill_mode="solid"
            ),
            static=True,
        )
        centers = np.array([motion.object_positions(float(w))[name] for w in when])
        moved = np.concatenate([[True], np.abs(np.diff(centers, axis=0)).max(axis=1) > 5e-4])
        rec.send_columns(
            entity,
            indexes=[_times(when[moved])],
            columns=rr.Boxes3D.columns(centers=centers[moved]),
        )
        counts[entity] = int(moved.sum())


def _log_narration(
    rec: rr.RecordingStream, segments: list[Segment], levels: Levels, counts: dict[str, int]
) -> None:
    ordered = sorted(segments, key=lambda s: (s.t_start, s.t_stop))
    counts["/narration"] = len(ordered)
    counts["/narration/segments"] = len(ordered)
    if not ordered:
        return
    starts = np.array([s.t_start for s in ordered])
    rec.send_columns(
        "/narration",
        indexes=[_times(starts)],
        columns=rr.TextLog.columns(text=[s.text for s in ordered], level=["INFO"] * len(ordered)),
    )
    rec.send_columns(
        "/narration/segments",
        indexes=[_times(starts)],
        columns=rr.AnyValues.columns(
            text=[s.text for s in ordered],
            t_start=starts,
            t_stop=np.array([s.t_stop for s in ordered]),
            levels=[levels_text(levels)] * len(ordered),
            record_ids=[",".join(str(i) for i in s.record_ids) for s in ordered],
        ),
    )
