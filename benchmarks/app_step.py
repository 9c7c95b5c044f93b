"""One server-side timeline step of the app vs ``ViserVisualizer.display(q)``.

Both run inside ``server.atomic()`` on the same PR2 frames of the same
episode, side by side in one run. Ours: FK relative to the base, then only the
poses that changed are sent. Theirs: FK and every geometry's world pose.
Also: playback frame budget (30 fps means 33 ms a frame).
"""

from __future__ import annotations

import time

import numpy as np

from review_app.episode import Episode, EpisodeMeta
from review_app.robot import Robot, load_robot


def demo_like_episode(robot: Robot, n: int) -> Episode:
    """A base drive then an arm reach, like the demo's pick (no simulator needed)."""
    names = robot.required_joints
    t = 1.7e9 + np.arange(n) / 100.0
    positions = np.zeros((n, len(names)))
    half = n // 2
    s = np.clip((np.arange(n) - half) / max(n - half, 1), 0.0, 1.0)
    for joint, target in (
        ("r_shoulder_lift_joint", 0.6),
        ("r_elbow_flex_joint", -1.2),
        ("r_wrist_flex_joint", -0.6),
    ):
        positions[:, names.index(joint)] = target * (3 * s**2 - 2 * s**3)
    drive = np.clip(np.arange(n) / max(half, 1), 0.0, 1.0)
    base = np.column_stack([1.5 + 1.9 * drive, np.full(n, 7.0), 0.3 * drive])
    meta = EpisodeMeta("bench", "pr2", "armar3", "", "", float(t[0]))
    return Episode(meta, t, names, positions, base)


def run(*, quick: bool = False) -> dict[str, float | str]:
    import pinocchio as pin
    import viser
    from pinocchio.visualize import ViserVisualizer

    from review_app.viewer import Replay, RobotDrawing

    robot = load_robot()
    n = 200 if quick else 2000
    episode = demo_like_episode(robot, n)
    replay = Replay(episode, robot)
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        drawing = RobotDrawing(server.scene, robot, replay.joint_ids, root="/ours")
        t0 = time.perf_counter()
        sent = 0
        for t in episode.t:
            with server.atomic():
                sent += drawing.show(replay.link_poses(float(t)))
        ours = (time.perf_counter() - t0) / n

        geom = pin.buildGeomFromUrdf(
            robot.model,
            str(robot.urdf_path),
            pin.GeometryType.VISUAL,
            package_dirs=[str(p) for p in robot.package_dirs],
        )
        viz = ViserVisualizer(robot.model, geom, geom)
        viz.initViewer(viewer=server)
        viz.loadViewerModel(rootNodeName="/theirs")
        qs = robot.configurations(episode.joint_names, episode.joint_positions, episode.base_poses)
        t0 = time.perf_counter()
        for q in qs:
            with server.atomic():
                viz.display(q)
        theirs = (time.perf_counter() - t0) / n
    finally:
        server.stop()
    return {
        "app_step_ms": ours * 1e3,
        "viservisualizer_display_ms": theirs * 1e3,
        "speedup_x": theirs / ours,
        "poses_sent_per_step": sent / n,
        "geometries_per_display": float(len(geom.geometryObjects)),
        "budget_app_step_ms": 5.0,
        "budget_speedup_x": 2.0,
        "playback_frame_budget_ms_at_30fps": 1000.0 / 30.0,
    }
