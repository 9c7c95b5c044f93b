"""A segment's highlight in one tab's 3D view, and the camera that frames or follows it.

What a reviewer should see from any camera (issue 16 item 3):

- the base path over the whole segment as a thick deep-blue line just above the floor, and
  the hand's TCP trail over it as a thick orange line (screen-space widths, so they stay
  thick from afar and are not hidden by a thin line's antialiasing);
- each object the segment involves outlined by a yellow wireframe box a little larger than
  the object, drawn as the object's child so that it moves with the object while held, and
  labelled with its name; labels stand on leader lines of different heights, so two objects
  side by side never have their names drawn over each other; only involved objects are
  labelled;
- :func:`framing` puts the camera where it sees the segment's path and objects, and
  :func:`followed` moves it along with the base while the robot drives.

Only what changed is sent: drawing the same highlight again sends nothing, so that a
re-narration whose current segment lights up the same spans stays a GUI-only update (the
browser then shows it without waiting for a 3D frame).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import viser

from review_app.viewer.replay import Replay

__all__ = ["BASE_COLOR", "OBJECT_COLOR", "TCP_COLOR", "CameraView", "SegmentHighlight", "followed", "framing"]

#: Contrasting colours: the base path, the TCP trail, the involved objects' outlines and labels.
BASE_COLOR = (20, 60, 220)
TCP_COLOR = (255, 130, 0)
OBJECT_COLOR = (255, 215, 0)
BASE_WIDTH_PX = 9.0
TCP_WIDTH_PX = 7.0
#: The outline box is this much larger than the object on every side (metres).
OUTLINE_MARGIN_M = 0.025
#: Labels stand this far above an object's top, each further one a step higher (metres).
LABEL_RISE_M = 0.15
LABEL_STEP_M = 0.1
#: Objects nearer than this (metres) count as side by side: their labels take different heights.
LABEL_NEIGHBOUR_M = 0.5
#: A followed robot is looked at this high above its base (metres).
FOLLOW_HEIGHT_M = 0.6
#: A framed segment is seen as a sphere at least this large (metres): the robot's arm's reach.
FRAME_MIN_RADIUS_M = 1.0


@dataclass(frozen=True)
class CameraView:
    """Where the camera stands and what it looks at (world frame, metres)."""

    position: tuple[float, float, float]
    look_at: tuple[float, float, float]


def _xyz(v: np.ndarray) -> tuple[float, float, float]:
    return float(v[0]), float(v[1]), float(v[2])


def _segments(points: np.ndarray) -> np.ndarray:
    return np.stack([points[:-1], points[1:]], axis=1)


def label_heights(positions: Mapping[str, np.ndarray]) -> dict[str, float]:
    """Each labelled object's label height above its top: side by side objects get different steps."""
    heights: dict[str, float] = {}
    placed: list[tuple[np.ndarray, int]] = []
    for name in sorted(positions):
        xy = np.asarray(positions[name], dtype=float)[:2]
        taken = {step for other, step in placed if np.linalg.norm(other - xy) < LABEL_NEIGHBOUR_M}
        step = next(k for k in range(len(placed) + 1) if k not in taken)
        placed.append((xy, step))
        heights[name] = LABEL_RISE_M + step * LABEL_STEP_M
    return heights


class SegmentHighlight:
    """One tab's highlight: base span, TCP trail, and the involved objects outlined and labelled."""

    def __init__(
        self, scene: viser.SceneApi, replay: Replay, object_sizes: Mapping[str, tuple[float, float, float]]
    ) -> None:
        self.replay = replay
        self._sizes = dict(object_sizes)
        empty = np.zeros((1, 2, 3))
        self.base = scene.add_line_segments(
            "/highlight/base",
            empty,
            colors=BASE_COLOR,
            thickness=BASE_WIDTH_PX,
            thickness_units="screen",
            visible=False,
        )
        self.tcp = scene.add_line_segments(
            "/highlight/tcp",
            empty,
            colors=TCP_COLOR,
            thickness=TCP_WIDTH_PX,
            thickness_units="screen",
            visible=False,
        )
        self.outlines: dict[str, viser.BoxHandle] = {}
        self.labels: dict[str, viser.LabelHandle] = {}
        self.leaders: dict[str, viser.LineSegmentsHandle] = {}
        for name, (dx, dy, dz) in self._sizes.items():
            m = 2 * OUTLINE_MARGIN_M
            self.outlines[name] = scene.add_box(
                f"/objects/{name}/outline",
                color=OBJECT_COLOR,
                dimensions=(dx + m, dy + m, dz + m),
                wireframe=True,
                visible=False,
            )
            self.leaders[name] = scene.add_line_segments(
                f"/objects/{name}/leader",
                np.zeros((1, 2, 3)),
                colors=OBJECT_COLOR,
                thickness=2.0,
                thickness_units="screen",
                visible=False,
            )
            self.labels[name] = scene.add_label(
                f"/objects/{name}/label", name, position=(0.0, 0.0, dz), anchor="bottom-center", visible=False
            )
        #: What is drawn now (a narrate.Highlight, or None), and the label heights it was drawn with.
        self.shown = None
        self._heights: dict[str, float] = {}

    def draw(self, hl, t: float) -> None:
        """Draw a narrate.Highlight (None clears it); the same one again sends nothing."""
        objects = () if hl is None else tuple(name for name in hl.objects if name in self.outlines)
        heights = label_heights({k: v for k, v in self.replay.object_positions(t).items() if k in objects})
        if hl == self.shown and heights == self._heights:
            return
        base = tcp = None
        if hl is not None and hl.base_span is not None:
            pts = self.replay.base_span(*hl.base_span)
            base = _segments(pts) if len(pts) >= 2 else None
        if hl is not None and hl.tcp_span is not None and hl.hand in self.replay.tcp_paths:
            pts = self.replay.tcp_span(hl.hand, *hl.tcp_span)
            pts = pts[np.isfinite(pts).all(axis=1)]
            tcp = _segments(pts) if len(pts) >= 2 else None
        for handle, segments in ((self.base, base), (self.tcp, tcp)):
            if segments is not None:
                handle.points = segments
            handle.visible = segments is not None
        for name in self.outlines:
            on = name in objects
            if on:
                top = self._sizes[name][2] / 2 + OUTLINE_MARGIN_M
                rise = heights[name]
                self.labels[name].position = (0.0, 0.0, top + rise)
                self.leaders[name].points = np.array([[[0.0, 0.0, top], [0.0, 0.0, top + rise]]])
            self.outlines[name].visible = self.labels[name].visible = self.leaders[name].visible = on
        self.shown = hl
        self._heights = heights

    def points(self, t: float) -> np.ndarray:
        """The points to frame at ``t``: the highlight's path spans, its objects and the robot's base
        (at waist height), (N, 3); none when nothing is highlighted."""
        hl = self.shown
        if hl is None:
            return np.zeros((0, 3))
        x, y, _ = self.replay.frame_at(t)[1]
        parts = [np.array([[x, y, FOLLOW_HEIGHT_M]])]
        if hl.base_span is not None:
            parts.append(self.replay.base_span(*hl.base_span))
        if hl.tcp_span is not None and hl.hand in self.replay.tcp_paths:
            parts.append(self.replay.tcp_span(hl.hand, *hl.tcp_span))
        positions = self.replay.object_positions(t)
        parts += [np.asarray(positions[name])[None] for name in hl.objects if name in positions]
        pts = np.concatenate(parts)
        return pts[np.isfinite(pts).all(axis=1)]


def framing(
    points: np.ndarray, *, position: np.ndarray, look_at: np.ndarray, fov_rad: float
) -> CameraView | None:
    """A camera that sees every point, from the current camera's side, looking down 35-70 degrees.

    Returns None when there is nothing to frame.
    """
    if len(points) == 0:
        return None
    lo, hi = points.min(axis=0), points.max(axis=0)
    center = (lo + hi) / 2
    radius = max(float(np.linalg.norm(hi - lo)) / 2, FRAME_MIN_RADIUS_M)
    away = np.asarray(position, dtype=float) - np.asarray(look_at, dtype=float)
    azimuth = float(np.arctan2(away[1], away[0])) if np.linalg.norm(away[:2]) > 1e-6 else -np.pi / 2
    horizontal = float(np.linalg.norm(away[:2]))
    elevation = float(np.clip(np.arctan2(away[2], max(horizontal, 1e-6)), np.radians(35), np.radians(70)))
    distance = 1.3 * radius / np.sin(max(fov_rad, 0.2) / 2)
    direction = np.array(
        [np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)]
    )
    eye = center + distance * direction
    return CameraView(position=_xyz(eye), look_at=_xyz(center))


def followed(base_xy: np.ndarray, *, position: np.ndarray, look_at: np.ndarray) -> CameraView:
    """The camera looking at the base (at waist height), from where it stands relative to what it looks at."""
    target = np.array([float(base_xy[0]), float(base_xy[1]), FOLLOW_HEIGHT_M])
    offset = np.asarray(position, dtype=float) - np.asarray(look_at, dtype=float)
    return CameraView(position=_xyz(target + offset), look_at=_xyz(target))


class CameraMover:
    """Moves one tab's camera: to frame the highlight, or along with the base while it follows."""

    #: The base must move this far (metres) before a followed camera moves again.
    FOLLOW_STEP_M = 0.01
    #: Seconds before a follow the page has not applied is sent again.
    RESEND_S = 0.5

    def __init__(self) -> None:
        self._followed_xy: np.ndarray | None = None
        self._sent_at = 0.0

    def frame(self, camera: viser.CameraHandle, points: np.ndarray) -> bool:
        """Point ``camera`` at ``points`` from its own side; False when there is nothing to frame."""
        view = framing(points, position=camera.position, look_at=camera.look_at, fov_rad=camera.fov)
        if view is None:
            return False
        camera.position = view.position  # (viser moves look_at along with the position)
        camera.look_at = view.look_at
        self._followed_xy = None
        return True

    def follow(self, camera: viser.CameraHandle, base_xy: np.ndarray) -> None:
        """Keep ``camera`` on the base at ``base_xy``.

        Sent when the base has moved a centimetre, or when the camera the page reports looks
        elsewhere (the reviewer turned it, or the page had not applied the last move yet:
        then at most every :attr:`RESEND_S`).
        """
        xy = np.asarray(base_xy, dtype=float)[:2]
        now = time.monotonic()
        moved = self._followed_xy is None or np.linalg.norm(xy - self._followed_xy) >= self.FOLLOW_STEP_M
        look = np.asarray(camera.look_at, dtype=float)
        off = np.linalg.norm(look[:2] - xy) >= self.FOLLOW_STEP_M or abs(look[2] - FOLLOW_HEIGHT_M) >= 0.05
        if not moved and not (off and now - self._sent_at >= self.RESEND_S):
            return
        view = followed(xy, position=camera.position, look_at=camera.look_at)
        camera.position = view.position  # (viser moves look_at along with the position)
        camera.look_at = view.look_at
        self._followed_xy = xy
        self._sent_at = now

    def let_go(self) -> None:
        """Following stopped: the next follow starts from where the camera is then."""
        self._followed_xy = None
