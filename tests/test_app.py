"""End-to-end: the review app in a real browser (Debian chromium driven by Playwright).

The app runs in this process on a free port, on the bundled demo episode
ingested into a memory the test owns, so the test can run the real CLI
against the same memory and compare. Screenshots go to tests/artifacts/app/.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from app_clients import CHROMIUM_ARGS, free_port

from review_app.paths import demo_episode_path
from review_app.viewer import load_review, serve

pytestmark = pytest.mark.browser

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARTIFACTS = Path(__file__).parent / "artifacts" / "app"
TIMEOUT_MS = 120_000

if not Path(CHROMIUM).exists():
    pytest.skip(
        "Debian chromium is not installed (make test installs it when run as root)", allow_module_level=True
    )

sync_api = pytest.importorskip("playwright.sync_api")


def _cli(*args: str) -> bytes:
    out = subprocess.run(
        [sys.executable, "-m", "review_app.cli", *args], capture_output=True, check=True, timeout=300
    )
    return out.stdout


@pytest.fixture(scope="module")
def memory_path(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("app") / "memory.sqlite"
    _cli("ingest", str(demo_episode_path()), "--memory", str(path))
    return path


@pytest.fixture(scope="module")
def app(memory_path):
    episode_id = json.loads(_cli("episodes", "--memory", str(memory_path), "--format", "json"))[0][
        "episode_id"
    ]
    inputs = load_review(episode_file=None, memory_path=memory_path, episode_id=episode_id)
    running = serve(inputs, host="127.0.0.1", port=free_port())
    yield running
    running.stop()


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


def _open(browser, app):
    before = set(app.sessions)
    page = browser.new_page(viewport={"width": 1400, "height": 900})
    page.set_default_timeout(TIMEOUT_MS)
    page.goto(f"http://127.0.0.1:{app.server.get_port()}")
    page.get_by_text("semantic E", exact=True).wait_for()
    deadline = time.time() + 60
    while time.time() < deadline and not (set(app.sessions) - before):
        time.sleep(0.1)
    (client_id,) = set(app.sessions) - before
    return page, app.sessions[client_id]


def _wait_for(predicate, what: str, timeout: float = 180.0) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def _field(page, label: str):
    """The input box in the GUI row labelled ``label``."""
    row = page.locator("div.mantine-Flex-root", has=page.get_by_text(label, exact=True)).first
    return row.locator("input:not([type=hidden]):not([type=checkbox]), textarea").first


def _set_number(page, label: str, value: float) -> None:
    """Type into the number box beside a slider, as a user would."""
    row = page.locator("div.mantine-Flex-root", has=page.get_by_text(label, exact=True)).first
    box = row.locator("input:not([type=hidden]):not([type=checkbox])").first
    box.fill(str(value))
    box.press("Enter")


def _choose(page, label: str, option: str) -> None:
    row = page.locator("div.mantine-Flex-root", has=page.get_by_text(label, exact=True)).first
    row.locator("input:not([type=hidden]):not([type=checkbox])").first.click()
    page.get_by_role("option", name=option, exact=True).click()


def _robot_shot(page, name: str) -> np.ndarray:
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


def _narration_lines(page) -> list[str]:
    """The narration panel's segment texts, without their time stamps."""
    items = page.locator("li").all_inner_texts()
    out = []
    for item in items:
        text = item.strip().lstrip("▶◆ ").strip()
        if " s " in text[:12]:
            out.append(text.split(" s ", 1)[1].strip())
    return out


def _cli_texts(memory_path: Path, session) -> list[str]:
    t_from, t_to, objects, (e, a, s) = session.query()
    args = ["narrate", "--memory", str(memory_path), "--episode", session.app.replay.overview.episode_id]
    args += ["--from", repr(t_from), "--to", repr(t_to), "--semantic", str(e), "--abstraction", str(a)]
    args += ["--specificity", str(s), "--format", "json"]
    for name in objects:
        args += ["--object", name]
    return [seg["text"] for seg in json.loads(_cli(*args))["segments"]]


def test_every_control_is_there_and_the_page_shows_the_robot(browser, app):
    page, session = _open(browser, app)
    for label in ("time (s)", "speed", "loop", "from / to (s)", "object", "semantic E", "abstraction A"):
        assert page.get_by_text(label, exact=True).count() >= 1, label
    for label in ("specificity S", "segment", "format"):
        assert page.get_by_text(label, exact=True).count() >= 1, label
    for button in ("Play", "◀ step back", "step forward ▶", "Download transcript", "next segment ▶"):
        assert page.get_by_role("button", name=button).count() == 1, button
    assert page.locator("canvas").count() >= 1
    assert session.segments, "the demo episode narrates"
    _robot_shot(page, "00_page_ready")
    page.close()


def test_moving_the_timeline_moves_the_robot(browser, app):
    page, session = _open(browser, app)
    start = _robot_shot(page, "01_t0")
    _set_number(page, "time (s)", 12.0)
    _wait_for(lambda: abs(session.t - session.replay.t_start - 12.0) < 0.02, "the playhead at 12 s")
    later = _robot_shot(page, "02_t12")
    changed = np.mean(np.abs(start - later) > 25)
    assert changed > 0.002, f"only {changed:.4%} of the scene's pixels changed"
    page.close()


def test_levels_change_the_narration_to_what_the_cli_prints(browser, app, memory_path):
    page, session = _open(browser, app)
    for e, a, s in ((2, 2, 2), (3, 1, 1), (1, 2, 2)):
        _set_number(page, "semantic E", e)
        _set_number(page, "abstraction A", a)
        _set_number(page, "specificity S", s)
        _wait_for(
            lambda e=e, a=a, s=s: (
                session.narrated_query is not None and session.narrated_query[3] == (e, a, s)
            ),
            f"narration at levels {(e, a, s)} on the server",
        )
        expected = _cli_texts(memory_path, session)
        _wait_for(lambda expected=expected: _narration_lines(page) == expected, f"narration at {(e, a, s)}")
    _robot_shot(page, "03_levels_1_2_2")
    page.close()


def test_object_filter_narrows_the_narration(browser, app, memory_path):
    page, session = _open(browser, app)
    _set_number(page, "semantic E", 3)
    _wait_for(lambda: session.query()[3][0] == 3, "E=3")
    everything = _narration_lines(page)
    _choose(page, "object", "vitaliscereal")
    _wait_for(lambda: session.query()[2] == ("vitaliscereal",), "the object filter")
    expected = _cli_texts(memory_path, session)
    _wait_for(lambda: _narration_lines(page) == expected, "the filtered narration")
    assert 0 < len(expected) < len(everything)
    page.close()


def test_choosing_a_segment_seeks_and_highlights(browser, app):
    page, session = _open(browser, app)
    _set_number(page, "semantic E", 2)
    _wait_for(lambda: session.query()[3][0] == 2 and len(session.segments) >= 2, "E=2 narration")
    target = session.segments[1]
    _choose(page, "segment", session._narrated.labels[1])
    _wait_for(lambda: session.chosen == 1, "segment 2 chosen")
    assert abs(session.t - target.t_start) < 0.02
    expected = target.t_start - session.replay.t_start
    _wait_for(
        lambda: abs(float(_field(page, "time (s)").input_value() or "nan") - expected) < 0.02,
        "the page's timeline at the segment's start",
    )
    assert session.scene.highlights.base.visible, "a base move is drawn bold"
    _robot_shot(page, "04_segment_2_highlighted")
    page.get_by_role("button", name="next segment ▶").click()
    _wait_for(lambda: session.chosen == 2, "the next segment chosen")
    assert abs(session.t - session.segments[2].t_start) < 0.02
    page.close()


def test_export_downloads_the_same_bytes_as_the_cli(browser, app, memory_path):
    page, session = _open(browser, app)
    for fmt in ("txt", "srt"):
        _choose(page, "format", fmt)
        _wait_for(lambda fmt=fmt: session.panels.format_dropdown.value == fmt, f"format {fmt}")
        with page.expect_download() as info:
            page.get_by_role("button", name="Download transcript").click()
        downloaded = Path(info.value.path()).read_bytes()
        t_from, t_to, objects, (e, a, s) = session.query()
        cli = _cli(
            "narrate",
            "--memory",
            str(memory_path),
            "--episode",
            session.replay.overview.episode_id,
            "--from",
            repr(t_from),
            "--to",
            repr(t_to),
            "--semantic",
            str(e),
            "--abstraction",
            str(a),
            "--specificity",
            str(s),
            "--format",
            fmt,
        )
        assert downloaded == cli
    page.close()


def test_two_tabs_scrub_independently(browser, app):
    page_a, session_a = _open(browser, app)
    page_b, session_b = _open(browser, app)
    before_b = _robot_shot(page_b, "05_tab_b_before")
    _set_number(page_a, "time (s)", 15.0)
    _wait_for(lambda: abs(session_a.t - session_a.replay.t_start - 15.0) < 0.02, "tab A at 15 s")
    assert session_b.t == session_b.replay.t_start
    after_b = _robot_shot(page_b, "06_tab_b_after_a_scrubbed")
    assert np.mean(np.abs(before_b - after_b) > 25) < 0.001
    _robot_shot(page_a, "07_tab_a_at_15s")
    page_a.close()
    page_b.close()


def test_an_episode_that_cannot_open_shows_why_in_the_page(browser):
    from review_app.viewer.app import start_error_page

    server = start_error_page("127.0.0.1", free_port(), "ep.mcap", "URDF not found: /gone/robot.urdf")
    try:
        page = browser.new_page()
        page.set_default_timeout(TIMEOUT_MS)
        page.goto(f"http://127.0.0.1:{server.get_port()}")
        page.get_by_text("Cannot open the episode").wait_for()
        assert page.get_by_text("URDF not found: /gone/robot.urdf").count() == 1
        page.close()
    finally:
        server.stop()


@pytest.fixture(scope="module")
def cortex(tmp_path_factory):
    """The CORTEX-style run (follow, battery low, path unsafe), served from its own memory."""
    folder = tmp_path_factory.mktemp("cortex")
    episode, memory = folder / "cortex.mcap", folder / "memory.sqlite"
    _cli("simulate", "cortex_follow", "--out", str(episode))
    _cli("ingest", str(episode), "--memory", str(memory))
    episode_id = json.loads(_cli("episodes", "--memory", str(memory), "--format", "json"))[0]["episode_id"]
    running = serve(
        load_review(episode_file=None, memory_path=memory, episode_id=episode_id),
        host="127.0.0.1",
        port=free_port(),
    )
    yield running, memory
    running.stop()


def test_the_ask_box_answers_like_the_cli_and_lights_up_the_causes(browser, cortex):
    app, memory = cortex
    page, session = _open(browser, app)
    question = "Why did you stop following me?"
    _field(page, "question").fill(question)
    page.get_by_role("button", name="Ask").click()
    _wait_for(lambda: session.last_answer is not None, "the answer")
    cli = json.loads(_cli("ask", "--memory", str(memory), question, "--format", "json"))
    assert session.last_answer.text == cli["text"]
    assert "battery" in cli["raw"].lower() and "unsafe" in cli["raw"].lower()
    page.get_by_text(cli["text"][:40], exact=False).first.wait_for()
    causes = [p.t_start for p in session.last_answer.provenance]
    assert abs(session.t - min(causes)) < 0.02, "the timeline seeks to what the answer rests on"
    _robot_shot(page, "08_ask_why_stop_following")

    _field(page, "question").fill("briefly, what did you do?")
    page.get_by_role("button", name="Ask").click()
    _wait_for(lambda: session.last_answer.kind == "narrate", "the narration request")
    lv = session.last_answer.levels
    _wait_for(
        lambda: session.query()[3] == (lv.semantic, lv.abstraction, lv.specificity),
        "the sliders moved to the levels the answer chose",
    )
    page.close()


def test_the_speak_toggle_sends_the_segment_as_audio_to_the_page(browser, app):
    import base64
    import io
    import wave

    page, session = _open(browser, app)
    _set_number(page, "semantic E", 2)
    _wait_for(lambda: session.narrated_query is not None and session.narrated_query[3][0] == 2, "E=2")
    page.get_by_text("speak", exact=True).first.click()
    _wait_for(lambda: session.panels.speak_checkbox.value, "speak on")
    _choose(page, "segment", session._narrated.labels[1])
    _wait_for(lambda: session.segments[1].text in session.spoken, "the segment spoken")
    audio = page.locator("#review-app-speech-audio")  # the page's one player (tests/test_app_speech.py)
    _wait_for(
        lambda: audio.get_attribute("data-text") == session.segments[1].text,
        "the segment in the page's player",
    )
    src = audio.get_attribute("src")
    assert src.startswith("data:audio/wav;base64,")
    with wave.open(io.BytesIO(base64.b64decode(src.split(",", 1)[1]))) as wav:
        assert wav.getframerate() >= 16000 and wav.getnframes() / wav.getframerate() > 1.0
    page.close()
