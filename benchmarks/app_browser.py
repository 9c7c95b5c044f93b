"""The app in a real browser: page ready, slider-to-narration latency, playback rate.

Needs Debian chromium and Playwright; without them it reports why and skips.
- page ready: from navigation to the browser's first rendered frame with the
  robot (``client.get_render`` returns once the page has drawn the scene);
- slider change to the new narration shown: typing a new E level into the
  slider box until the narration panel's DOM holds the new first sentence;
- playback: frames drawn per second while playing at 1x (target 30).
"""

from __future__ import annotations

import shutil
import socket
import statistics
import tempfile
import time
from pathlib import Path

#: Flags for Debian chromium headless on this kind of machine (software WebGL, no network chatter).
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--use-angle=swiftshader",
]


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(*, quick: bool = False, episode: Path | None = None) -> dict[str, float | str]:
    """Figures on the bundled demo, or on ``episode`` (e.g. a generated day: budget 300 ms at E = 3)."""
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(chromium).exists():
        return {"skipped": "Debian chromium is not installed"}
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        return {"skipped": "playwright is not installed"}

    from review_app.paths import demo_episode_path
    from review_app.viewer import load_review, serve

    workdir = Path(tempfile.mkdtemp(prefix="review-app-bench-"))
    episode_file = demo_episode_path() if episode is None else Path(episode)
    # The episode file is ingested into the scratch memory load_review makes for it (removed at exit).
    inputs = load_review(episode_file=episode_file, memory_path=None, episode_id=None)
    app = serve(inputs, host="127.0.0.1", port=free_port())
    figures: dict[str, float | str] = {}
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.set_default_timeout(120_000)
            before = set(app.sessions)
            t0 = time.perf_counter()
            page.goto(f"http://127.0.0.1:{app.server.get_port()}")
            while not set(app.sessions) - before:
                time.sleep(0.005)
            (cid,) = set(app.sessions) - before
            session = app.sessions[cid]
            session.client.get_render(height=240, width=320)
            figures["page_ready_robot_drawn_s"] = time.perf_counter() - t0
            page.get_by_text("semantic E", exact=True).wait_for()

            box = (
                page.locator("div.mantine-Flex-root", has=page.get_by_text("semantic E", exact=True))
                .first.locator("input:not([type=hidden]):not([type=checkbox])")
                .first
            )
            latencies, server_side, at_e3 = [], [], []
            levels = [2, 3, 1, 3] * (1 if quick else 3)
            for level in levels:
                box.fill(str(level))
                t0 = time.perf_counter()
                box.press("Enter")
                deadline = time.time() + 30
                while (session.narrated_query or (0, 0, 0, (0,)))[3][0] != level and time.time() < deadline:
                    time.sleep(0.001)
                first = session.segments[0].text if session.segments else ""
                page.wait_for_function(
                    "t => [...document.querySelectorAll('li')].some(li => li.innerText.includes(t))",
                    arg=first,
                    polling=5,
                )
                latencies.append(time.perf_counter() - t0)
                if level == 3:
                    at_e3.append(latencies[-1])
                server_side.append(session.last_narrate_s)
            figures["slider_to_narration_shown_ms_median"] = statistics.median(latencies) * 1e3
            figures["slider_to_narration_shown_ms_max"] = max(latencies) * 1e3
            figures["slider_to_narration_E3_ms_median"] = statistics.median(at_e3) * 1e3
            figures["renarrate_server_side_ms_median"] = statistics.median(server_side) * 1e3

            session.frames_drawn = 0
            session.toggle_play(True)
            t0 = time.perf_counter()
            time.sleep(1.5 if quick else 4.0)
            elapsed = time.perf_counter() - t0
            session.toggle_play(False)
            figures["playback_frames_per_s"] = session.frames_drawn / elapsed
            browser.close()
    finally:
        app.stop()
        shutil.rmtree(workdir, ignore_errors=True)
    figures["budget_page_ready_s"] = 3.0
    figures["budget_slider_to_narration_ms"] = 150.0 if episode is None else 300.0
    figures["budget_playback_frames_per_s"] = 30.0
    return figures
