"""Real robot logs served in a real browser (issue 17): the robot drawn and moving, on an open floor.

Each log of tests/data is imported by the CLI without --map and served as ``review-app serve FILE``
does (a scratch memory, forced when its hands cannot be placed). Run one test at a time (``-k``):
each starts chromium. Screenshots go to tests/artifacts/app_real_logs/.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from app_clients import free_port
from test_app import TIMEOUT_MS, _open, _set_number, _wait_for, browser  # noqa: F401 - browser: a fixture

from review_app.viewer import load_review, serve

pytestmark = pytest.mark.browser

ARTIFACTS = Path(__file__).parent / "artifacts" / "app_real_logs"
DATA = Path(__file__).resolve().parent / "data"


def _served(tmp_path: Path, bag: str, *extra: str):
    episode = tmp_path / "episode.mcap"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "review_app.cli",
            "import",
            str(DATA / bag),
            "--out",
            str(episode),
            "--quiet",
            *extra,
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    inputs = load_review(episode_file=episode, memory_path=None, episode_id=None)
    return serve(inputs, host="127.0.0.1", port=free_port())


def _shot(page, name: str) -> np.ndarray:
    """Screenshot of the 3D view once it has settled (viser fades the scene in)."""
    from PIL import Image

    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    previous = None
    for _ in range(10):
        page.wait_for_timeout(1000)
        page.screenshot(
            path=str(path), clip={"x": 0, "y": 0, "width": 980, "height": 900}, timeout=TIMEOUT_MS
        )
        shot = np.asarray(Image.open(path).convert("L"), dtype=float)
        if previous is not None and np.mean(np.abs(shot - previous) > 25) < 0.0005:
            return shot
        previous = shot
    return previous


def test_the_panda_replays_its_own_urdf_on_an_open_floor(browser, tmp_path):  # noqa: F811
    app = _served(tmp_path, "panda_sim_arm.bag")
    try:
        page, session = _open(browser, app)
        assert "panda_joint1" in app.replay.robot.joint_names  # the URDF of the bag's /robot_description
        page.get_by_text("no map: the episode names none", exact=False).first.wait_for()
        # simulation time: the clock shows elapsed time, never a 1970 date
        page.get_by_text("elapsed (simulation time, no wall clock)", exact=False).first.wait_for()
        assert page.get_by_text("1970", exact=False).count() == 0
        start = _shot(page, "panda_t0")
        before = session.scene.robot.shown_positions.copy()
        _set_number(page, "time (s)", 2.9)
        _wait_for(lambda: abs(session.t - session.replay.t_start - 2.9) < 0.02, "the playhead at 2.9 s")
        _wait_for(
            lambda: np.nanmax(np.linalg.norm(session.scene.robot.shown_positions - before, axis=1)) > 0.1,
            "the Panda's links to move in the scene",
        )
        later = _shot(page, "panda_t2.9")
        changed = np.mean(np.abs(start - later) > 25)
        assert changed > 0.002, f"only {changed:.4%} of the scene's pixels changed"
        page.close()
    finally:
        app.stop()


def test_the_real_pr2_with_its_jsk_urdf_is_drawn_with_the_missing_mesh_said(browser, tmp_path):  # noqa: F811
    app = _served(tmp_path, "pr2_pr1012_sensors.bag", "--robot", str(DATA / "pr1012_jsk.urdf"))
    try:
        page, session = _open(browser, app)
        page.get_by_text("1 meshes of pr1012_jsk not found", exact=False).first.wait_for()
        warning = page.get_by_text("1 meshes of pr1012_jsk not found", exact=False).first.inner_text()
        assert "kinect_link" in warning and "turtlebot_description/meshes/kinect.dae" in warning, warning
        assert page.get_by_text("2012-10-02 11:10:10", exact=False).count() >= 1  # a wall clock of 2012
        assert page.locator("canvas").count() >= 1
        assert np.isfinite(session.scene.robot.shown_positions).all(), "every joint frame of the PR2 is posed"
        _shot(page, "pr2_jsk")
        page.close()
    finally:
        app.stop()


def test_the_gazebo_pr2_is_posed_as_in_the_bag_in_elapsed_time(browser, tmp_path):  # noqa: F811
    app = _served(tmp_path, "rsp_pr2_joint_states_6s.bag")
    try:
        page, session = _open(browser, app)
        page.get_by_text("elapsed (simulation time, no wall clock)", exact=False).first.wait_for()
        assert page.get_by_text("1970", exact=False).count() == 0
        before = session.scene.robot.shown_positions.copy()
        _set_number(page, "time (s)", 5.9)
        _wait_for(lambda: abs(session.t - session.replay.t_start - 5.9) < 0.02, "the playhead at 5.9 s")
        page.get_by_text("+0:00:05.900 elapsed", exact=False).first.wait_for()
        # the simulated PR2 stands still but for Gazebo's jitter: the drawing follows it exactly
        expected = session.replay.link_poses(session.t).positions
        _wait_for(
            lambda: np.allclose(session.scene.robot.shown_positions, expected, atol=1e-6), "poses at 5.9 s"
        )
        moved = np.nanmax(np.linalg.norm(session.scene.robot.shown_positions - before, axis=1))
        assert 0.0 < moved < 0.01, f"the PR2's joint frames moved {moved:.4f} m"
        _shot(page, "gazebo_pr2_t5.9")
        page.close()
    finally:
        app.stop()


def test_a_page_without_a_map_narrates_at_the_levels_its_sliders_set(tmp_path):
    """The level sliders of a page for an import without a map change its narration (a headless tab)."""
    from app_clients import HeadlessClient

    app = _served(tmp_path, "panda_sim_arm.bag")
    client = None
    try:
        before = set(app.sessions)
        client = HeadlessClient(app.server.get_port())
        _wait_for(lambda: set(app.sessions) - before, "the tab's session")
        (cid,) = set(app.sessions) - before
        session = app.sessions[cid]
        told = {}
        for levels in ((1, 2, 2), (2, 2, 2), (3, 1, 2), (3, 2, 2), (3, 3, 2), (3, 3, 1)):
            session.set_levels(*levels)
            assert session.narrated_query[3] == levels
            told[levels] = " ".join(s.text for s in session.segments)
        assert told[(1, 2, 2)] == "I moved my right hand. I picked up an unknown object."  # the task level
        assert "I moved. It took 2.7 seconds." in told[(2, 2, 2)]  # the plan level: a drive, no places
        assert "I moved my right hand from (1307, 2000, 487) mm to (1625, 2140, 499) mm" in told[(3, 1, 2)]
        assert told[(3, 2, 2)] == told[(3, 1, 2)]  # no landmarks: the nearest ones are the coordinates
        assert "I moved my right hand leftwards and forwards for a total of 350 mm" in told[(3, 3, 2)]
        assert "I moved forwards. I moved a total of 0.74 metres" in told[(3, 3, 2)]
        assert "mm" not in told[(3, 3, 1)] and "It took 2.7 seconds." in told[(3, 3, 1)]  # S = 1: times only
        assert len(set(told.values())) == len(told) - 1
        for text in told.values():
            for wrong in ("kitchen", "nearest to", " to .", "of the .", "1970"):
                assert wrong not in text, (wrong, text)
    finally:
        if client is not None:
            client.close()
        app.stop()
