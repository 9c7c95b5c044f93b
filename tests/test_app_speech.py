"""Speech that queues (issue 16 item 7), in headless chromium on the bundled demo.

Two sentences said one after the other are read whole and in order by the page's one
player: the page reports each as spoken only after its own sound has had time to play, the
second no sooner than the first's end plus its own length (lengths read from the WAV data
the page was sent). The player is on screen with stop and replay; while sentences are still
to be read, playback waits. Run one test at a time (``-k``).
"""

from __future__ import annotations

import base64
import io
import shutil
import time
import wave
from pathlib import Path

import pytest
from app_clients import CHROMIUM_ARGS, free_port

from review_app.paths import demo_episode_path
from review_app.viewer import load_review, serve

pytestmark = pytest.mark.browser

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
TIMEOUT_MS = 120_000

if not Path(CHROMIUM).exists():
    pytest.skip(
        "Debian chromium is not installed (make test installs it when run as root)", allow_module_level=True
    )

sync_api = pytest.importorskip("playwright.sync_api")


@pytest.fixture(scope="module")
def demo():
    inputs = load_review(episode_file=demo_episode_path(), memory_path=None, episode_id=None)
    running = serve(inputs, host="127.0.0.1", port=free_port())
    yield running
    running.stop()


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        # A page plays sound once the reviewer has clicked in it; a test has not, so allow it.
        args = [*CHROMIUM_ARGS, "--autoplay-policy=no-user-gesture-required"]
        b = p.chromium.launch(executable_path=CHROMIUM, args=args)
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


def _seconds(src: str) -> float:
    assert src.startswith("data:audio/wav;base64,")
    with wave.open(io.BytesIO(base64.b64decode(src.split(",", 1)[1]))) as wav:
        return wav.getnframes() / wav.getframerate()


def test_two_sentences_are_read_whole_and_in_order_by_one_visible_player(browser, demo):
    page, session = _open(browser, demo)
    first = session.speech.say("I picked up the cereal from the sideboard.")
    second = session.speech.say("Then I put it down on the table.")
    _wait_for(lambda: first.spoken_at is not None and second.spoken_at is not None, "both sentences spoken")
    assert first.ok and second.ok, "the page played both"
    d1, d2 = _seconds(first.src), _seconds(second.src)
    assert d1 > 1.0 and d2 > 1.0
    # in order, each whole: the first ends no sooner than its length after it reached the page,
    # the second no sooner than its length after the first ended (one player, no overlap)
    assert first.spoken_at < second.spoken_at
    assert first.spoken_at - first.sent_at >= d1 - 0.1
    assert second.spoken_at - max(first.spoken_at, second.sent_at) >= d2 - 0.1
    spoken = [e["id"] for e in session.bridge.received if e["type"] == "spoken"]
    assert spoken == [first.id, second.id]
    assert session.speech.pending == ()

    # the player is on screen, says what it read last, and has one audio element
    player = page.locator("#review-app-speech")
    assert player.is_visible()
    assert "Then I put it down on the table." in page.locator("#review-app-speech-text").inner_text()
    assert page.locator("audio").count() == 1
    # replay reads the last sentence again; stop stops it and tells the server
    page.get_by_role("button", name="↻ replay last sentence").click()
    audio = page.locator("#review-app-speech-audio")
    _wait_for(lambda: audio.evaluate("a => !a.paused"), "the replay playing")
    assert audio.get_attribute("data-text") == "Then I put it down on the table."
    page.get_by_role("button", name="■ stop").click()
    _wait_for(lambda: audio.evaluate("a => a.paused"), "the replay stopped")
    _wait_for(
        lambda: {"type": "speech", "action": "stop"} in session.bridge.received,
        "the stop reaching the server",
    )
    assert "stopped" in page.locator("#review-app-speech-text").inner_text()
    page.close()


def test_playback_waits_for_the_reader_and_the_player_says_so(browser, demo):
    page, session = _open(browser, demo)
    item = session.speech.say("I am reading a sentence while the robot is meant to move on.")
    _wait_for(lambda: item.sent_at is not None, "the sentence synthesized")
    t_before = session.t
    session.toggle_play(True)
    _wait_for(
        lambda: "playback waits for the reader" in page.locator("#review-app-speech-note").inner_text(),
        "the player saying that playback waits",
    )
    assert item.spoken_at is None and session.t == t_before, "the playhead held while the sentence is read"
    _wait_for(lambda: item.spoken_at is not None, "the sentence spoken")
    _wait_for(lambda: session.t > t_before + 0.2, "playback going on after the sentence")
    session.toggle_play(False)
    assert item.ok
    page.close()
