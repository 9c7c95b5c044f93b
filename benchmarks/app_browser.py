"""The app in a real browser: page ready, slider-to-narration latency, playback rate.

Needs Debian chromium and Playwright; without them it reports why and skips.
Runs on the bundled demo and (full runs) on a generated 2-hour day (``day2h_`` keys,
simulated once and cached, see :func:`benchmarks.app_seek_load.day_file`).

- page ready: from navigation to the browser's first rendered frame with the
  robot (``client.get_render`` returns once the page has drawn the scene);
- slider change to the new narration shown, timed inside the page: the E box's
  text is selected, then one key press types the new level (the first event that
  changes the value; the box sends it on that change). The clock starts at that
  keydown's timestamp and stops when a MutationObserver on the narration pane
  sees the pane hold the whole new narration: the status line of the new levels
  and every line of its page, each segment's time and text as the server's
  narration for those levels has them (``_painted`` keys: the next frame after
  that). Python only reads the page's log afterwards, so its polling times nothing;
- playback: frames drawn per second while playing at 1x (target 30).
"""

from __future__ import annotations

import shutil
import socket
import statistics
import time
from pathlib import Path
from typing import Any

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

#: The E levels typed, in order (each differs from the one before); repeated per round.
LEVELS = (2, 3, 1, 3)
ROUNDS, QUICK_ROUNDS = 5, 1
DAY_HOURS = 2.0

#: In the page: find the narration pane, and log what it shows after each change.
_ARM_JS = """() => {
  const norm = s => s.replace(/\\s+/g, ' ').trim();
  let pane = window.__benchPane;
  if (!pane) {
    const button = [...document.querySelectorAll('button')]
      .find(b => b.textContent.trim() === 'frame this segment');
    pane = button;
    while (pane && !pane.querySelector('ul')) pane = pane.parentElement;
    if (!pane) throw new Error('no narration pane (the frame button with a list near it)');
    window.__benchPane = pane;
  }
  if (window.__benchObserver) window.__benchObserver.disconnect();
  const bench = window.__bench = {t0: null, log: []};
  const snap = () => {
    const entry = {t: performance.now(), frame: null, text: norm(pane.textContent),
                   items: [...pane.querySelectorAll('li')].map(li => norm(li.textContent))};
    const last = bench.log[bench.log.length - 1];
    if (last && last.text === entry.text) return;
    bench.log.push(entry);
    requestAnimationFrame(() => { entry.frame = performance.now(); });
  };
  window.__benchObserver = new MutationObserver(snap);
  window.__benchObserver.observe(pane, {subtree: true, childList: true, characterData: true});
  document.addEventListener('keydown', e => { if (bench.t0 === null) bench.t0 = e.timeStamp; },
                            {capture: true, once: true});
}"""

_MATCH_JS = """({status, header, items}) => {
  const bench = window.__bench;
  const strip = s => s.replace(/^[▶◆] /, '');
  for (const entry of bench.log) {
    if (!entry.text.includes(status) || (header && !entry.text.includes(header))) continue;
    if (entry.items.length !== items.length) continue;
    if (entry.items.every((got, k) => strip(got) === items[k]))
      return entry.frame === null ? null : {shown: entry.t - bench.t0, painted: entry.frame - bench.t0};
  }
  return null;
}"""


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def expected_pane(app, session, query) -> dict[str, Any]:
    """What the narration pane holds once ``query`` is shown: its status, page header and lines.

    From the server's narration of ``query`` (its segments' times and texts, as the
    narrator gives them); the page is the one around the playhead (no search).
    """
    from review_app.viewer.narrated import CONTEXT_LINES, PAGE_LINES

    segments = app.narrated(query).segments
    levels = query[3]
    t0 = session.replay.t_start
    inside = [
        k for k, seg in enumerate(segments) if seg.t_start <= session.t <= max(seg.t_stop, seg.t_start + 0.05)
    ]
    first = max(0, inside[-1] - CONTEXT_LINES) if inside else 0
    picked = segments[first : first + PAGE_LINES]
    items = [" ".join(f"{seg.t_start - t0:.1f} s {seg.text}".split()) for seg in picked]
    n = len(segments)
    header = f"segments {first + 1}–{first + len(picked)} of {n:,} shown" if n > len(picked) else ""
    status = f"E={levels[0]} A={levels[1]} S={levels[2]} · {n} segments"
    return {"status": status, "header": header, "items": items}


def _wait(predicate, what: str, timeout_s: float = 120.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError(f"timed out waiting for {what}")
        time.sleep(0.02)


def type_level(page, app, session, label: str, level: int) -> dict[str, Any]:
    """Type ``level`` into the level box ``label`` with one key press; the page's timings (ms).

    Returns ``shown`` (the keydown to the pane holding the whole new narration),
    ``painted`` (to the next frame after it) and ``narrated_before`` (whether the
    app had that narration made when the key went down).
    """
    t_from, t_to, objects, levels = session.query()
    which = {"semantic E": 0, "abstraction A": 1, "specificity S": 2}[label]
    query = (t_from, t_to, objects, tuple(level if k == which else v for k, v in enumerate(levels)))
    assert query != session.query(), f"{label} = {level} changes nothing"
    box = (
        page.locator("div.mantine-Flex-root", has=page.get_by_text(label, exact=True))
        .first.locator("input:not([type=hidden]):not([type=checkbox])")
        .first
    )
    narrated_before = app.has_narrated(query)
    box.evaluate("el => { el.focus(); el.select(); }")  # selecting changes no value
    page.evaluate(_ARM_JS)
    page.keyboard.press(str(level))  # the one event that changes the value
    _wait(lambda: session.narrated_query == query, f"the server's narration at {label} = {level}")
    times = page.wait_for_function(_MATCH_JS, arg=expected_pane(app, session, query), polling=50).json_value()
    return {
        "shown": float(times["shown"]),
        "painted": float(times["painted"]),
        "narrated_before": narrated_before,
    }


def _ms_figures(prefix: str, name: str, values_ms: list[float], out: dict[str, float | str]) -> None:
    if values_ms:
        out[f"{prefix}{name}_ms_median"] = statistics.median(values_ms)
        out[f"{prefix}{name}_ms_max"] = max(values_ms)


def measure(episode_file: Path, *, quick: bool, prefix: str = "") -> dict[str, float | str]:
    """Figures for one episode, keys prefixed with ``prefix``."""
    from playwright.sync_api import sync_playwright

    from review_app.viewer import load_review, serve

    chromium = shutil.which("chromium") or "/usr/bin/chromium"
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
            _wait(lambda: set(app.sessions) - before, "the tab's session")
            (cid,) = set(app.sessions) - before
            session = app.sessions[cid]
            session.client.get_render(height=240, width=320)
            figures[f"{prefix}page_ready_robot_drawn_s"] = time.perf_counter() - t0
            page.get_by_text("semantic E", exact=True).wait_for()
            _wait(lambda: session.narrated_query is not None, "the first narration")
            first_query = session.query()
            page.wait_for_function(
                "s => document.body.textContent.includes(s)",
                arg=expected_pane(app, session, first_query)["status"],
            )

            shown: dict[int, list[float]] = {1: [], 2: [], 3: []}
            painted: list[float] = []
            server_side: list[float] = []
            warm: list[bool] = []
            level_before = first_query[3][0]
            for level in LEVELS * (QUICK_ROUNDS if quick else ROUNDS):
                assert level != level_before, "each level typed must change the value"
                times = type_level(page, app, session, "semantic E", level)
                shown[level].append(times["shown"])
                painted.append(times["painted"])
                warm.append(times["narrated_before"])
                server_side.append(session.last_narrate_s * 1e3)
                level_before = level
            everything = [ms for values in shown.values() for ms in values]
            _ms_figures(prefix, "slider_to_narration_shown", everything, figures)
            _ms_figures(prefix, "slider_to_narration_E3", shown[3], figures)
            _ms_figures(prefix, "slider_to_narration_E2", shown[2], figures)
            _ms_figures(prefix, "slider_to_narration_E1", shown[1], figures)
            _ms_figures(prefix, "slider_to_narration_painted", painted, figures)
            figures[f"{prefix}slider_changes"] = float(len(everything))
            figures[f"{prefix}slider_changes_narrated_before"] = float(sum(warm))
            figures[f"{prefix}renarrate_server_side_ms_median"] = statistics.median(server_side)
            # The A slider at E = 3: levels nobody narrated ahead, so the narrator runs while timed.
            assert session.query()[3][0] == 3
            cold = []
            for a in (1, 3, 2):
                times = type_level(page, app, session, "abstraction A", a)
                if not times["narrated_before"]:
                    cold.append(times["shown"])
            _ms_figures(prefix, "slider_A_cold_to_narration", cold, figures)

            session.frames_drawn = 0
            session.toggle_play(True)
            t0 = time.perf_counter()
            time.sleep(1.5 if quick else 4.0)
            elapsed = time.perf_counter() - t0
            session.toggle_play(False)
            figures[f"{prefix}playback_frames_per_s"] = session.frames_drawn / elapsed
            browser.close()
    finally:
        app.stop()
    return figures


def run(*, quick: bool = False, episode: Path | None = None) -> dict[str, float | str]:
    """Figures on the bundled demo and a generated 2-hour day, or on ``episode`` alone (budget 300 ms)."""
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(chromium).exists():
        return {"skipped": "Debian chromium is not installed"}
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return {"skipped": "playwright is not installed"}

    from review_app.paths import demo_episode_path

    if episode is not None:
        figures = measure(Path(episode), quick=quick)
    else:
        figures = measure(demo_episode_path(), quick=quick)
        if not quick:
            from benchmarks.app_seek_load import day_file

            figures["day2h_hours"] = DAY_HOURS
            figures.update(measure(day_file(DAY_HOURS), quick=quick, prefix="day2h_"))
    figures["budget_page_ready_s"] = 3.0
    figures["budget_slider_to_narration_ms"] = 150.0 if episode is None else 300.0
    if episode is None and not quick:
        figures["budget_day2h_slider_to_narration_ms"] = 300.0
    figures["budget_playback_frames_per_s"] = 30.0
    return figures
