"""Highlights a reviewer sees from any camera (issue 16 item 3), in headless chromium on the demo.

A chosen segment lights up its base path and TCP trail in contrasting thick lines and
outlines and labels the object it involves; "frame this segment" puts the camera where
every lit-up point is in view (checked against the camera the page reports back, with the
page's own field of view and aspect); "follow the robot" keeps the camera on the base while
playing; leaving the segment clears it all. Run one test at a time (``-k``).
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from app_clients import CHROMIUM_ARGS, free_port

from review_app.paths import demo_episode_path
from review_app.viewer import load_review, serve
from review_app.viewer.highlights import BASE_COLOR, OBJECT_COLOR, TCP_COLOR, label_heights

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
TIMEOUT_MS = 120_000
ARTIFACTS = Path(__file__).parent / "artifacts" / "app"

sync_api = pytest.importorskip("playwright.sync_api")


@pytest.fixture(scope="module")
def demo():
    inputs = load_review(episode_file=demo_episode_path(), memory_path=None, episode_id=None)
    running = serve(inputs, host="127.0.0.1", port=free_port())
    yield running
    running.stop()


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).exists():
        pytest.skip("Debian chromium is not installed (make test installs it when run as root)")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


def _wait_for(predicate, what: str, timeout: float = 180.0) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def _open(browser, app):
    before = set(app.sessions)
    page = browser.new_page(viewport={"width": 1400, "height": 900})
    page.set_default_timeout(TIMEOUT_MS)
    page.goto(f"http://127.0.0.1:{app.server.get_port()}")
    page.get_by_text("semantic E", exact=True).wait_for()
    _wait_for(lambda: set(app.sessions) - before, "the tab's session")
    (client_id,) = set(app.sessions) - before
    session = app.sessions[client_id]
    _wait_for(lambda: session.narrated_query is not None, "the first narration")
    return page, session


def _in_view(camera, points: np.ndarray) -> np.ndarray:
    """Whether each point is inside the camera's view (pinhole, the page's fov and aspect)."""
    position, look_at = np.asarray(camera.position), np.asarray(camera.look_at)
    forward = (look_at - position) / np.linalg.norm(look_at - position)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = points - position
    depth = d @ forward
    half = np.tan(camera.fov / 2)
    return (
        (depth > 0) & (np.abs(d @ up) <= half * depth) & (np.abs(d @ right) <= half * camera.aspect * depth)
    )


def test_labels_of_objects_side_by_side_stand_at_different_heights():
    heights = label_heights({"cup": np.array([1.0, 1.0, 0.8]), "bowl": np.array([1.1, 1.0, 0.8])})
    assert heights["cup"] != heights["bowl"]
    apart = label_heights({"cup": np.array([1.0, 1.0, 0.8]), "bowl": np.array([3.0, 1.0, 0.8])})
    assert apart["cup"] == apart["bowl"]  # far apart: no need to step


def test_a_chosen_segment_is_lit_framed_and_followed(browser, demo):
    page, session = _open(browser, demo)
    r = session.replay
    # a segment that carries an object: at E = 3 the hand's moves with the cereal in it
    k = next(
        i
        for i, seg in enumerate(session.segments)
        if seg.highlight
        and seg.highlight.objects
        and seg.highlight.tcp_span
        and seg.highlight.tcp_span[1] - seg.highlight.tcp_span[0] > 0.5
    )
    seg = session.segments[k]
    session.choose(k)
    hl = session.scene.highlights
    (name, *_) = seg.highlight.objects
    _wait_for(lambda: hl.outlines[name].visible, "the object outlined")
    assert hl.labels[name].visible and hl.labels[name].text == name
    assert hl.leaders[name].visible
    # only the involved objects are outlined and labelled
    others = [n for n in hl.outlines if n not in seg.highlight.objects]
    assert not any(hl.outlines[n].visible or hl.labels[n].visible for n in others)
    # contrasting colours, lines several pixels wide
    assert len({BASE_COLOR, TCP_COLOR, OBJECT_COLOR}) == 3
    drawn = [h for h in (hl.base, hl.tcp) if h.visible]
    assert drawn and all(h.thickness >= 5.0 for h in drawn)
    # the TCP line starts and ends at the drawn robot's hand at the span's first and last moments
    t0, t1 = seg.highlight.tcp_span
    for t, end in ((t0, hl.tcp.points[0, 0]), (t1, hl.tcp.points[-1, 1])):
        session.seek(t)
        assert np.min(np.linalg.norm(_drawn_joints(session, t) - end, axis=1)) < 0.25
    session.seek(seg.t_start)

    # frame this segment: every lit-up point in the camera's view as the page reports it
    points = hl.points(session.t)
    assert len(points) >= 2
    before = np.asarray(session.client.camera.look_at).copy()
    page.get_by_role("button", name="frame this segment").click()
    _wait_for(
        lambda: np.linalg.norm(np.asarray(session.client.camera.look_at) - before) > 0.05,
        "the page's camera moved",
    )
    _wait_for(lambda: _in_view(session.client.camera, points).all(), "every lit-up point in view")
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.wait_for_timeout(1500)
    page.screenshot(path=str(ARTIFACTS / "10_segment_framed.png"), timeout=TIMEOUT_MS)

    # follow the robot: while playing, the camera looks at the base
    page.get_by_text("follow the robot", exact=True).click()
    _wait_for(lambda: session.panels.follow_checkbox.value, "follow on")
    session.toggle_play(True)
    _wait_for(lambda: session.t > seg.t_start + 1.0, "playing on")
    session.toggle_play(False)

    def looks_at_base() -> bool:
        x, y, _ = r.frame_at(session.t)[1]
        look = np.asarray(session.client.camera.look_at)
        return bool(np.hypot(look[0] - x, look[1] - y) < 0.05)

    _wait_for(looks_at_base, "the camera on the base", timeout=60)

    # playback leaving the segment clears its highlight
    session.seek(max(seg.t_stop, seg.t_start) + 0.5)
    if session.current is None or session.segments[session.current].highlight != seg.highlight:
        _wait_for(lambda: not hl.outlines[name].visible or name in _current_objects(session), "cleared")
    page.close()


def _drawn_joints(session, t: float) -> np.ndarray:
    """The robot's joint frames as drawn in the page (sent relative to the base), in the world."""
    x, y, theta = session.replay.frame_at(t)[1]
    c, s = np.cos(theta), np.sin(theta)
    rel = session.scene.robot.shown_positions
    return rel @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) + [x, y, 0.0]


def _current_objects(session) -> tuple[str, ...]:
    if session.current is None or session.segments[session.current].highlight is None:
        return ()
    return session.segments[session.current].highlight.objects
