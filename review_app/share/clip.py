"""A narrated clip: an MP4 of the 3D replay of a time range, the narration burnt in, an .srt beside it.

Frames are drawn by :mod:`review_app.share.raster` without a GPU: the kitchen
(floor, facilities with their names, the base's path in the range) once, from a
fixed camera that frames where the robot goes in the range; then per frame the
robot's meshes at that time's forward kinematics and the objects. The narration
cues (:func:`review_app.share.narration.clip_cues`) and a title and clock line are
drawn on top; ffmpeg (the ``imageio-ffmpeg`` binary) encodes H.264 as frames come.

Frame ``k`` shows time ``t_from + k / fps``; a clip of ``d`` seconds has
``round(d * fps)`` frames and lasts exactly that many frame periods.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pinocchio as pin
from PIL import Image, ImageDraw

from review_app.episode import Episode
from review_app.errors import QueryError, ReviewAppError
from review_app.narrate import Segment
from review_app.robot import Robot
from review_app.share.geometry import (
    UNKNOWN_OBJECT_RGB,
    RobotGeometry,
    box_mesh,
    kitchen_boxes,
    rgb_of,
    robot_geometry,
    yaw_matrix,
)
from review_app.share.motion import EpisodeMotion
from review_app.share.narration import Cue, clip_cues, clip_srt
from review_app.share.raster import Camera, Canvas, shade
from review_app.share.subtitles import SubtitleDrawer, scalable_font
from review_app.world import Kitchen

__all__ = ["ClipReport", "ClipSettings", "ReplayRenderer", "clip_camera", "frame_times", "render_clip"]

Progress = Callable[[int, int], None]

#: How far around the base's path the camera frames (metres): the robot's size and reach.
FRAME_MARGIN_M = 0.9
ROBOT_HEIGHT_M = 1.5
PATH_RGB = (90, 90, 200)


@dataclass(frozen=True)
class ClipSettings:
    """Picture size, frame rate and encoder quality of a clip."""

    width: int = 848
    height: int = 480
    fps: float = 20.0
    #: x264 constant rate factor: lower is better and bigger (18 looks lossless, 28 is small).
    crf: int = 23

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < 64 or value > 4096 or value % 2:
                raise QueryError(
                    f"clip {name} must be an even number of pixels from 64 to 4096, got {value!r}"
                )
        if not (isinstance(self.fps, int | float) and math.isfinite(self.fps) and 1 <= self.fps <= 60):
            raise QueryError(f"clip frame rate must be from 1 to 60 frames a second, got {self.fps!r}")
        if not (isinstance(self.crf, int) and 0 <= self.crf <= 51):
            raise QueryError(f"clip quality (crf) must be a whole number from 0 to 51, got {self.crf!r}")


@dataclass(frozen=True)
class ClipReport:
    """What :func:`render_clip` wrote."""

    path: Path
    srt_path: Path
    n_frames: int
    fps: float
    duration_s: float
    width: int
    height: int
    cues: tuple[Cue, ...]
    #: Wall-clock seconds spent rendering and encoding.
    render_s: float
    skipped: tuple[str, ...] = ()


def frame_times(t_from: float, t_to: float, fps: float) -> np.ndarray:
    """The times the frames of a clip of ``[t_from, t_to]`` show: ``t_from + k / fps``."""
    n = max(1, round((t_to - t_from) * fps))
    return t_from + np.arange(n) / fps


def clip_camera(
    motion: EpisodeMotion, kitchen: Kitchen, t_from: float, t_to: float, *, width: int, height: int
) -> Camera:
    """A fixed camera that sees the robot wherever it goes in ``[t_from, t_to]``, from above at three quarters."""
    episode = motion.episode
    idx = motion.sample_indices(t_from=t_from, t_to=t_to)
    if idx.size == 0:
        idx = np.array([motion.index_at(t_from)])
    xy = episode.base_poses[idx, :2]
    lo, hi = xy.min(axis=0) - FRAME_MARGIN_M, xy.max(axis=0) + FRAME_MARGIN_M
    center = (lo + hi) / 2
    fx0, fy0, fx1, fy1 = kitchen.floor
    inward = np.array([(fx0 + fx1) / 2, (fy0 + fy1) / 2]) - center
    # look from the room's middle towards where the robot works, turned a little for depth
    azimuth = math.atan2(inward[1], inward[0]) if np.linalg.norm(inward) > 0.3 else -math.pi / 2
    azimuth += math.radians(35)
    elevation = math.radians(48)
    direction = np.array(
        [
            math.cos(azimuth) * math.cos(elevation),
            math.sin(azimuth) * math.cos(elevation),
            math.sin(elevation),
        ]
    )
    target = np.array([center[0], center[1], 0.55])
    corners = np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (0.0, ROBOT_HEIGHT_M)]
    )

    def fits(distance: float) -> bool:
        """Whether every corner is in the picture (below the header line) from ``distance``."""
        camera = Camera.look_at(target + distance * direction, target, width=width, height=height)
        x, y, z = camera.project(corners)
        inside_x = (x > 0.03 * width) & (x < 0.97 * width)
        inside_y = (y > 0.08 * height) & (y < 0.97 * height)
        return bool((z > 0.1).all() and inside_x.all() and inside_y.all())

    near, far = 0.5, 60.0
    for _ in range(30):
        mid = (near + far) / 2
        near, far = (near, mid) if fits(mid) else (mid, far)
    return Camera.look_at(target + far * direction, target, width=width, height=height)


class ReplayRenderer:
    """Draws frames of one episode from one camera: the kitchen once, the robot and objects per frame."""

    def __init__(
        self,
        motion: EpisodeMotion,
        kitchen: Kitchen,
        camera: Camera,
        *,
        geometry: RobotGeometry | None = None,
        path_span: tuple[float, float] | None = None,
    ) -> None:
        self.motion = motion
        self.kitchen = kitchen
        self.camera = camera
        self.geometry = geometry or robot_geometry(motion.robot)
        model = motion.robot.model
        self._model = model
        self._data = model.createData()
        self._geom_data = self.geometry.geometry_model.createData()
        self._background = self._draw_kitchen(path_span)
        meshes = self.geometry.meshes
        self._offsets = np.cumsum([0] + [m.vertices.shape[0] for m in meshes])
        self._faces = np.concatenate(
            [m.faces + off for m, off in zip(meshes, self._offsets[:-1], strict=True)]
        )
        self._vertices = np.empty((int(self._offsets[-1]), 3), dtype=np.float64)
        self._two_sided = np.concatenate([np.full(m.faces.shape[0], not m.closed) for m in meshes])
        self._object_boxes = {}
        for name in motion.object_names:
            spec = kitchen.objects.get(name)
            size = spec.size if spec else (0.08, 0.08, 0.1)
            v, f = box_mesh(size)
            rgb = rgb_of(spec.color) if spec else UNKNOWN_OBJECT_RGB
            normals = _normals(v, f)
            self._object_boxes[name] = (v.astype(np.float64), f, shade(np.tile(rgb, (len(f), 1)), normals))

    def _draw_kitchen(self, path_span: tuple[float, float] | None) -> Canvas:
        canvas = Canvas(self.camera)
        labels = []
        for box in kitchen_boxes(self.kitchen):
            v, f = box_mesh(box.size)
            world = v.astype(np.float64) @ yaw_matrix(box.yaw).T + np.asarray(box.center)
            normals = _normals(world, f)
            canvas.draw_triangles(world, f, shade(np.tile(box.rgb, (len(f), 1)), normals), two_sided=False)
            if box.labelled:
                labels.append((box.name, np.array([box.center[0], box.center[1], box.size[2] + 0.12])))
        if path_span is not None:
            e = self.motion.episode
            idx = self.motion.sample_indices(t_from=path_span[0], t_to=path_span[1])
            if idx.size > 1:
                path = np.column_stack([e.base_poses[idx, :2], np.full(idx.size, 0.01)])
                canvas.draw_polyline(path, PATH_RGB, width_px=2)
        if labels:
            image = Image.fromarray(canvas.color)
            draw = ImageDraw.Draw(image)
            font = scalable_font(max(10, round(self.camera.height / 36)))
            names = [name for name, _ in labels]
            x, y, z = self.camera.project(np.array([p for _, p in labels]))
            for name, px, py, pz in zip(names, x, y, z, strict=True):
                if pz > 0 and 0 <= px < self.camera.width and 0 <= py < self.camera.height:
                    draw.text(
                        (px, py),
                        name,
                        font=font,
                        fill=(40, 40, 40),
                        anchor="mb",
                        stroke_width=2,
                        stroke_fill=(255, 255, 255),
                    )
            canvas.color[:] = np.asarray(image)
        return canvas

    def render(self, t: float) -> np.ndarray:
        """The (H, W, 3) uint8 picture at time ``t``."""
        canvas = self._background.copy()
        q = self.motion.configuration(self.motion.index_at(t))
        pin.forwardKinematics(self._model, self._data, q)
        pin.updateGeometryPlacements(self._model, self._data, self.geometry.geometry_model, self._geom_data)
        colors = []
        for k, (mesh, gi) in enumerate(
            zip(self.geometry.meshes, self.geometry.geometry_indices, strict=True)
        ):
            placement = self._geom_data.oMg[gi]
            R, p = placement.rotation, placement.translation
            self._vertices[self._offsets[k] : self._offsets[k + 1]] = mesh.vertices @ R.T + p
            colors.append(shade(np.broadcast_to(mesh.rgb, (mesh.faces.shape[0], 3)), mesh.normals @ R.T))
        canvas.draw_triangles(self._vertices, self._faces, np.concatenate(colors), two_sided=self._two_sided)
        for name, position in self.motion.object_positions(t).items():
            v, f, rgb = self._object_boxes[name]
            canvas.draw_triangles(v + position, f, rgb, two_sided=False)
        return canvas.color


def _normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    v = np.asarray(vertices, dtype=np.float64)
    n = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def _clock(seconds: float) -> str:
    m, s = divmod(max(0.0, seconds), 60.0)
    return f"{int(m)}:{s:04.1f}"


def _active(cues: Sequence[Cue], t_rel: float) -> list[Cue]:
    return [c for c in cues if c.start_s <= t_rel + 1e-9 and t_rel < c.stop_s - 1e-9]


def render_clip(
    out: Path,
    *,
    episode: Episode,
    robot: Robot,
    kitchen: Kitchen,
    segments: list[Segment],
    t_from: float,
    t_to: float,
    settings: ClipSettings | None = None,
    title: str = "",
    progress: Progress | None = None,
) -> ClipReport:
    """Render ``[t_from, t_to]`` of ``episode`` to the MP4 ``out`` with ``segments`` as subtitles.

    The SubRip file goes beside it (``out`` with the suffix ``.srt``).

    Raises:
        QueryError: the range is empty or outside the episode.
        ReviewAppError: ``out`` is not an ``.mp4`` path, or the encoder fails.
    """
    settings = settings or ClipSettings()
    t0, t1 = float(episode.t[0]), float(episode.t[-1])
    if not (math.isfinite(t_from) and math.isfinite(t_to)) or t_to <= t_from:
        raise QueryError(f"the clip's end ({t_to - t0:.3f} s) must be after its start ({t_from - t0:.3f} s)")
    if t_from < t0 - 1e-6 or t_to > t1 + 1e-6:
        raise QueryError(
            f"the clip {t_from - t0:.3f} s to {t_to - t0:.3f} s is outside the episode, which lasts "
            f"{t1 - t0:.3f} s (0 to {t1 - t0:.3f} s from its start)"
        )
    if out.suffix.lower() != ".mp4":
        raise ReviewAppError(f"the clip is an MP4 file: give --out a name ending in .mp4, not {out.name!r}")
    started = time.perf_counter()
    motion = EpisodeMotion(episode, robot)
    geometry = robot_geometry(robot)
    camera = clip_camera(motion, kitchen, t_from, t_to, width=settings.width, height=settings.height)
    renderer = ReplayRenderer(motion, kitchen, camera, geometry=geometry, path_span=(t_from, t_to))
    times = frame_times(t_from, t_to, settings.fps)
    duration = times.size / settings.fps
    cues = clip_cues(segments, t_from, t_to)
    drawer = SubtitleDrawer(settings.width, settings.height)
    out.parent.mkdir(parents=True, exist_ok=True)
    srt_path = out.with_suffix(".srt")
    srt_path.write_bytes(clip_srt(segments, t_from, t_to))
    writer = imageio_ffmpeg.write_frames(
        str(out),
        (settings.width, settings.height),
        fps=settings.fps,
        codec="libx264",
        quality=None,
        macro_block_size=2,
        ffmpeg_log_level="error",
        output_params=["-preset", "veryfast", "-crf", str(settings.crf), "-movflags", "+faststart"],
    )
    try:
        writer.send(None)
        for k, t in enumerate(times):
            frame = renderer.render(float(t))
            rel = k / settings.fps
            drawer.draw(frame, _active(cues, rel), header=(title, f"{_clock(rel)} / {_clock(duration)}"))
            writer.send(frame)
            if progress is not None:
                progress(k + 1, times.size)
        writer.close()
    except (OSError, RuntimeError) as exc:  # ffmpeg gone or refusing the output
        raise ReviewAppError(f"could not encode {out}: {exc}") from None
    return ClipReport(
        path=out,
        srt_path=srt_path,
        n_frames=int(times.size),
        fps=settings.fps,
        duration_s=duration,
        width=settings.width,
        height=settings.height,
        cues=tuple(cues),
        render_s=time.perf_counter() - started,
        skipped=geometry.skipped,
    )
