"""The 3D scene: the kitchen drawn once for every tab, and each tab's robot, objects and highlights.

The scene is a named tree: ``/kitchen/...`` (shared, in ``server.scene``), and per tab
``/robot/...``, ``/objects/...`` and ``/highlight/...`` (in ``client.scene``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import viser

from review_app.viewer.highlights import SegmentHighlight
from review_app.viewer.replay import Replay
from review_app.viewer.robot_drawing import RobotDrawing
from review_app.world import NO_MAP, Kitchen, no_map

__all__ = ["NO_MAP", "TabScene", "draw_kitchen", "draw_paths", "open_floor"]

#: Floor beyond the farthest point the robot's base or hands reached (metres), and the least floor edge.
FLOOR_MARGIN_M = 1.0
FLOOR_MIN_EDGE_M = 3.0
#: TCP trail colours by hand (the highlight's bold red is kept for spans).
TCP_TRAIL_COLORS = {"right": (200, 120, 120), "left": (120, 170, 120)}


def rgb(color: str) -> tuple[int, int, int]:
    """``#rrggbb`` as a (red, green, blue) tuple of 0-255 values."""
    color = color.lstrip("#")
    return int(color[0:2], 16), int(color[2:4], 16), int(color[4:6], 16)


def open_floor(replay: Replay) -> Kitchen:
    """A floor with nothing on it for a log without a map, sized to where the robot's base and hands went."""
    points = np.concatenate([replay.base_path[:, :2], *(p[:, :2] for p in replay.tcp_paths.values())])
    points = points[np.isfinite(points).all(axis=1)]
    lo, hi = (points.min(axis=0), points.max(axis=0)) if len(points) else (np.zeros(2), np.zeros(2))
    center = (lo + hi) / 2
    half = np.maximum((hi - lo) / 2 + FLOOR_MARGIN_M, FLOOR_MIN_EDGE_M / 2)
    x0, y0 = (float(v) for v in center - half)
    x1, y1 = (float(v) for v in center + half)
    return no_map((x0, y0, x1, y1))


def draw_paths(scene: viser.SceneApi, replay: Replay, *, tcp_trails: bool) -> None:
    """The base path on the floor, and (``tcp_trails``) each hand's TCP trail, each in one call."""
    path = replay.base_path
    scene.add_line_segments(
        "/kitchen/base_path",
        np.stack([path[:-1], path[1:]], axis=1),
        colors=(120, 120, 200),
        thickness=2.0,
        thickness_units="screen",
    )
    if not tcp_trails:
        return
    for hand, trail in replay.tcp_paths.items():
        trail = trail[np.isfinite(trail).all(axis=1)]
        if len(trail) >= 2:
            scene.add_line_segments(
                f"/kitchen/tcp_trails/{hand}",
                np.stack([trail[:-1], trail[1:]], axis=1),
                colors=TCP_TRAIL_COLORS.get(hand, (160, 160, 160)),
                thickness=1.5,
                thickness_units="screen",
            )


def draw_kitchen(scene: viser.SceneApi, kitchen: Kitchen) -> None:
    """Facilities as labelled boxes, static marks as small labelled spheres; without a map
    (:data:`NO_MAP`) the floor with a one-metre grid on it."""
    for f in kitchen.facilities.values():
        dx, dy, h = f.size
        scene.add_box(
            f"/kitchen/facilities/{f.name}",
            color=rgb(f.color),
            dimensions=(dx, dy, h),
            position=(f.center[0], f.center[1], h / 2),
            wxyz=(np.cos(f.yaw / 2), 0.0, 0.0, np.sin(f.yaw / 2)),
            opacity=0.85,
        )
        scene.add_label(
            f"/kitchen/labels/{f.name}",
            f.name,
            position=(f.center[0], f.center[1], h + 0.15),
            anchor="bottom-center",
        )
    for m in kitchen.marks.values():
        scene.add_icosphere(f"/kitchen/marks/{m.name}", radius=0.02, color=(240, 160, 0), position=m.position)
        scene.add_label(
            f"/kitchen/marks/{m.name}/label",
            m.name,
            position=(0.0, 0.0, 0.04),
            font_screen_scale=0.7,
            anchor="bottom-center",
        )
    x0, y0, x1, y1 = kitchen.floor
    scene.add_box(
        "/kitchen/floor",
        color=(235, 235, 228),
        dimensions=(x1 - x0, y1 - y0, 0.01),
        position=((x0 + x1) / 2, (y0 + y1) / 2, -0.006),
        receive_shadow=True,
    )
    if kitchen.name == NO_MAP:
        scene.add_grid(
            "/kitchen/grid",
            width=x1 - x0,
            height=y1 - y0,
            cell_size=1.0,
            section_size=5.0,
            position=((x0 + x1) / 2, (y0 + y1) / 2, 0.0),
        )


@dataclass
class TabScene:
    """One tab's robot, objects and highlights; poses sent only when they change."""

    replay: Replay
    robot: RobotDrawing
    objects: dict[str, viser.BoxHandle]
    #: The chosen or current segment's highlight (:mod:`review_app.viewer.highlights`).
    highlights: SegmentHighlight
    _object_positions_sent: dict[str, np.ndarray] = field(default_factory=dict)

    @classmethod
    def build(cls, scene: viser.SceneApi, replay: Replay, kitchen: Kitchen) -> TabScene:
        robot = RobotDrawing(scene, replay.robot, replay.joint_ids)
        objects = {}
        for name in replay.object_names:
            spec = kitchen.objects.get(name)
            size = spec.size if spec else (0.08, 0.08, 0.1)
            color = rgb(spec.color) if spec else (200, 200, 200)
            objects[name] = scene.add_box(f"/objects/{name}", color=color, dimensions=size)
        sizes = {name: objects[name].dimensions for name in objects}
        return cls(replay, robot, objects, SegmentHighlight(scene, replay, sizes))

    def show(self, t: float) -> None:
        """The robot and the objects at ``t``: only the poses that changed are sent."""
        self.robot.show(self.replay.link_poses(t))
        for name, position in self.replay.object_positions(t).items():
            sent = self._object_positions_sent.get(name)
            if sent is None or not np.array_equal(sent, position):
                self.objects[name].position = position
                self._object_positions_sent[name] = position

    def highlight(self, hl, t: float) -> None:
        """Draw a narrate.Highlight (base span, TCP trail, objects outlined and labelled), or clear it."""
        self.highlights.draw(hl, t)

    def forget(self) -> None:
        """Let go of what only this tab holds (the tab has gone)."""
        self._object_positions_sent = {}
