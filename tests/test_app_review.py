"""End-to-end, in headless chromium: the review page at real length (issue 16).

On the bundled demo and on a generated 2-hour day (simulated once, cached in pytest's
cache folder): the plots draw the episode on clock time with the playhead where the
robot is, the narration sits in its own pane beside the 3D view with only a page of
its segments rendered, the current one kept in view while playing, a search finds a
sentence, and the segment controls do what they say. Run one test at a time (``-k``).
"""

from __future__ import annotations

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
from review_app.viewer.narrated import PAGE_LINES
from review_app.viewer.plots import plot_series
from review_app.viewer.timeline_lanes import CLUSTER_PX

pytestmark = pytest.mark.browser

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
TIMEOUT_MS = 120_000

if not Path(CHROMIUM).exists():
    pytest.skip(
        "Debian chromium is not installed (make test installs it when run as root)", allow_module_level=True
    )

sync_api = pytest.importorskip("playwright.sync_api")


@pytest.fixture(scope="session")
def day_file(request) -> Path:
    """A generated 2-hour day, simulated once and kept in pytest's cache folder."""
    folder = Path(request.config.cache.mkdir("review_app_day_2h"))
    path = folder / "day2h.mcap"
    if not path.exists():
        partial = folder / "day2h.partial.mcap"
        subprocess.run(
            [
                sys.executable,
                "-m",
                "review_app.cli",
                "simulate",
                "day",
                "--hours",
                "2",
                "--out",
                str(partial),
            ],
            check=True,
            capture_output=True,
            timeout=600,
        )
        partial.rename(path)
    return path


def _serve(episode: Path):
    inputs = load_review(episode_file=episode, memory_path=None, episode_id=None)
    return serve(inputs, host="127.0.0.1", port=free_port())


@pytest.fixture(scope="module")
def demo():
    running = _serve(demo_episode_path())
    yield running
    running.stop()


@pytest.fixture(scope="module")
def day(day_file):
    running = _serve(day_file)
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
    # The plot's clock axis is in the browser's zone: open the page in the app's.
    page = browser.new_page(viewport={"width": 1400, "height": 900}, timezone_id=app.timezone)
    page.set_default_timeout(TIMEOUT_MS)
    page.goto(f"http://127.0.0.1:{app.server.get_port()}")
    page.get_by_text("semantic E", exact=True).wait_for()
    _wait_for(lambda: set(app.sessions) - before, "the tab's session")
    (client_id,) = set(app.sessions) - before
    session = app.sessions[client_id]
    _wait_for(lambda: session.narrated_query is not None, "the first narration")
    return page, session


def _wait_for(predicate, what: str, timeout: float = 180.0) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def _row(page, label: str):
    return page.locator("div.mantine-Flex-root", has=page.get_by_text(label, exact=True)).first


def _set_number(page, label: str, value: float) -> None:
    box = _row(page, label).locator("input:not([type=hidden]):not([type=checkbox])").first
    box.fill(str(value))
    box.press("Enter")


def _type(page, label: str, text: str) -> None:
    box = _row(page, label).locator("input:not([type=hidden]):not([type=checkbox]), textarea").first
    box.fill(text)
    box.press("Enter")


def _choose(page, label: str, option: str) -> None:
    _row(page, label).locator("input:not([type=hidden]):not([type=checkbox])").first.click()
    page.get_by_role("option", name=option, exact=True).click()


def _plot(page) -> dict:
    """What the page's uPlot chart holds: its x range, series labels and data."""
    return page.evaluate(
        """() => {
          const tp = Object.values(window.__viserTestpoints?.uplots || {})
            .find(tp => tp.chart.series[1].label === 'base m/s');
          if (!tp) return null;
          const u = tp.chart;
          return {x: [u.scales.x.min, u.scales.x.max], time: u.scales.x.time,
                  y: [u.scales.y.min, u.scales.y.max], labels: u.series.map(s => s.label),
                  data: u.data.map(a => Array.from(a))};
        }"""
    )


def _narration_items(page) -> list[str]:
    return [t.strip() for t in page.locator("li").all_inner_texts()]


def _pane_box(page):
    """The narration pane's box on screen (its tab header's panel)."""
    return page.get_by_role("tab", name="Narration").bounding_box()


def test_the_plots_draw_speeds_and_grippers_on_clock_time_with_the_playhead(browser, demo):
    page, session = _open(browser, demo)
    r = session.replay
    _wait_for(lambda: _plot(page) is not None, "the plot in the page")
    shown = _plot(page)
    assert shown["time"] is True
    # the x axis is the episode's clock (epoch seconds), not seconds from 1970's first second
    assert abs(shown["x"][0] - r.t_start) < 0.5 and abs(shown["x"][1] - r.t_stop) < 0.5
    assert shown["labels"][1:4] == ["base m/s", "TCP right m/s", "TCP left m/s"]
    assert "right gripper open" in shown["labels"] and shown["labels"][-1] == "playhead"
    # no NaN reaches uPlot (one NaN made every series' range NaN: nothing was drawn)
    for label, values in zip(shown["labels"], shown["data"], strict=True):
        assert all(v == v for v in values), f"{label} has NaN"
    assert 0.0 <= shown["y"][0] < shown["y"][1] < 10.0, shown["y"]
    # the values plotted are the episode's: base speed read back at 10 s, against the replay
    expected = plot_series(r)
    x = np.array(shown["data"][0])
    for t_rel in (5.0, 10.0, 20.0):
        t = r.t_start + t_rel
        k = int(np.argmin(np.abs(expected.t - t)))
        j = int(np.argmin(np.abs(x - expected.t[k])))
        assert shown["data"][1][j] == pytest.approx(float(expected.series[0][1][k]), abs=1e-9)
    # the base does move in the demo and a hand does open and close
    assert max(shown["data"][1]) > 0.1
    gripper = shown["data"][shown["labels"].index("right gripper open")]
    assert min(gripper) < 0.8 < max(gripper)

    # the playhead: one vertical stroke (0 to 1 on its scale) at the robot's time
    _set_number(page, "time (s)", 12.0)
    _wait_for(lambda: abs(session.t - r.t_start - 12.0) < 0.02, "the playhead at 12 s")

    def head_at():
        data = _plot(page)["data"]
        head = np.array(data[-1])
        return np.array(data[0])[head >= 0.0]

    _wait_for(lambda: np.allclose(head_at(), r.t_start + 12.0, atol=0.02), "the plot's playhead at 12 s")
    page.close()


def test_the_narration_pane_sits_beside_the_3d_view_and_renders_one_page(browser, day):
    page, session = _open(browser, day)
    _set_number(page, "semantic E", 3)
    _wait_for(lambda: session.narrated_query[3][0] == 3, "E=3")
    n = len(session.segments)
    assert n > 5 * PAGE_LINES, f"the 2-hour day narrates only {n} segments"
    pane = _pane_box(page)
    canvas = page.locator("canvas").first.bounding_box()
    assert pane["x"] > 900 and pane["y"] < 100, f"the narration pane is not at the right, top: {pane}"
    assert canvas["width"] > 500
    # only one page of the segments is in the page's DOM, and it says which
    _wait_for(lambda: 0 < len(_narration_items(page)) <= PAGE_LINES, "one page of segments")
    assert page.get_by_text(f"of {n:,} shown", exact=False).count() == 1
    # the events table is not above the controls any more: the query sits high on the page
    assert _row(page, "semantic E").bounding_box()["y"] < 900

    # playing: the current line is in view
    session.seek(session.replay.t_start + 3600.0)
    session.toggle_play(True)
    _wait_for(lambda: session.current is not None, "a current segment while playing")
    current_text = session.segments[session.current].text

    def current_line_in_view() -> bool:
        line = page.locator("li", has=page.locator("strong")).first
        if line.count() == 0 or current_text[:40] not in line.inner_text():
            return False
        box = line.bounding_box()
        return box is not None and 0 <= box["y"] and box["y"] + min(box["height"], 40) <= 900

    _wait_for(current_line_in_view, "the current narration line on screen")
    session.toggle_play(False)
    page.close()


def test_a_search_finds_a_sentence_and_choosing_it_seeks(browser, day):
    page, session = _open(browser, day)
    _set_number(page, "semantic E", 2)
    _wait_for(lambda: session.narrated_query[3][0] == 2, "E=2")
    late = [k for k, s in enumerate(session.segments) if s.t_start > session.replay.t_start + 5400]
    target = late[len(late) // 2]
    words = " ".join(session.segments[target].text.split()[:6])
    _type(page, "find", words)
    _wait_for(lambda: session.found is not None and target in session.found, "the search's matches")
    found = session.found
    # every listed segment holds every word searched for, and not every segment does
    for k in found:
        text = session.segments[k].text.casefold()
        assert all(w in text for w in words.casefold().split()), session.segments[k].text
    assert len(found) < len(session.segments)
    _wait_for(
        lambda: 0 < len(_narration_items(page)) <= min(len(found), PAGE_LINES), "only the matches listed"
    )
    assert page.get_by_text(f"{len(found):,} hold", exact=False).count() == 1
    _choose(page, "segment", session._narrated.labels[target])
    _wait_for(lambda: session.chosen == target, "the found segment chosen")
    assert abs(session.t - session.segments[target].t_start) < 0.02
    _wait_for(
        lambda: any(session.segments[target].text[:40] in t for t in _narration_items(page)),
        "the chosen segment listed",
    )
    # clearing the search lists every segment again (one page of them)
    _type(page, "find", "")
    _wait_for(lambda: session.found is None, "the search cleared")
    page.close()


def test_segment_controls_choose_the_first_step_forward_from_a_gap_and_let_go(browser, demo):
    page, session = _open(browser, demo)
    _set_number(page, "semantic E", 1)
    _wait_for(lambda: session.narrated_query[3][0] == 1 and len(session.segments) >= 2, "E=1 narration")
    n = session._narrated
    # segment 1 can be chosen (it is not the dropdown's starting value)
    _choose(page, "segment", n.labels[0])
    _wait_for(lambda: session.chosen == 0, "segment 1 chosen")
    assert abs(session.t - session.segments[0].t_start) < 0.02
    # from a gap between segments, next goes forward to the one after it
    gaps = [
        (a.t_stop, b.t_start)
        for a, b in zip(session.segments, session.segments[1:], strict=False)
        if b.t_start - a.t_stop > 0.5
    ]
    if gaps:
        lo, hi = gaps[len(gaps) // 2]
        session.chosen = None
        session.seek((lo + hi) / 2)
        _wait_for(lambda: session.current is None, "the playhead in a gap")
        page.get_by_role("button", name="next segment ▶").click()
        _wait_for(lambda: session.chosen is not None, "the next segment chosen")
        assert session.segments[session.chosen].t_start >= hi - 1e-6
    # playback leaving the chosen segment lets go of it (and of its highlight)
    session.choose(0)
    session.seek(session.segments[0].t_stop + 0.5 if len(session.segments) > 1 else session.replay.t_stop)
    _wait_for(lambda: session.chosen is None, "the chosen segment let go")
    page.close()


def test_controls_tell_the_truth_about_levels_objects_and_the_time_box(browser, demo):
    page, session = _open(browser, demo)
    r = session.replay

    def box(label: str) -> str:
        return _row(page, label).locator("input:not([type=hidden]):not([type=checkbox])").first.input_value()

    # a level typed past 3 is used, and shown, as 3: the narration stays
    _set_number(page, "semantic E", 5)
    _wait_for(lambda: box("semantic E") == "3", "the E box back at 3")
    _wait_for(lambda: session.narrated_query[3][0] == 3 and session.segments, "a narration at E=3")
    assert "semantic level" not in page.evaluate("document.body.innerText")
    # below E = 3, A and S are disabled and the page says why
    _set_number(page, "semantic E", 2)
    _wait_for(lambda: session.panels.a_slider.disabled, "A disabled at E=2")
    assert session.panels.s_slider.disabled
    page.get_by_text("shape the narration at E = 3 only", exact=False).wait_for()
    _set_number(page, "semantic E", 3)
    _wait_for(lambda: not session.panels.a_slider.disabled, "A enabled at E=3")
    _wait_for(
        lambda: page.get_by_text("shape the narration at E = 3 only", exact=False).is_hidden(),
        "the note hidden",
    )
    # the object filter offers the one object the robot held, not all seven in the kitchen
    _row(page, "object").locator("input:not([type=hidden]):not([type=checkbox])").first.click()
    options = page.get_by_role("option").all_inner_texts()
    page.keyboard.press("Escape")
    assert sorted(options) == sorted(["(all objects)", "vitaliscereal"]), options
    # a time typed past the end shows where the playhead went, in the box and the clock
    _set_number(page, "time (s)", 100)
    _wait_for(lambda: abs(session.t - r.t_stop) < 1e-6, "the playhead at the end")
    _wait_for(lambda: abs(float(box("time (s)")) - round(r.t_stop - r.t_start, 2)) < 0.011, "the box clamped")
    page.close()


def test_the_timeline_lanes_hold_every_item_and_a_drag_selects(browser, demo):
    page, session = _open(browser, demo)
    r = session.replay

    def lanes() -> dict:
        return page.evaluate(
            """() => {
              const tp = Object.values(window.__viserTestpoints?.uplots || {})
                .find(tp => tp.chart.series[1].label === 'plan steps');
              if (!tp) return null;
              const u = tp.chart;
              return {x: [u.scales.x.min, u.scales.x.max], width: u.over.getBoundingClientRect().width,
                      data: u.data.map(a => Array.from(a, v => v ?? NaN))};
            }"""
        )

    _wait_for(lambda: lanes() is not None, "the lanes chart")

    def drawn(lane: int) -> list[float]:
        data = lanes()["data"]
        return sorted(t for t, v in zip(data[0], data[lane + 1], strict=True) if v == v)

    def all_drawn(lane: int, times: list[float]) -> bool:
        """Each item is a point or in a cluster drawn within a few px of it (at its first item)."""
        shown = lanes()
        px = (shown["x"][1] - shown["x"][0]) / shown["width"]
        points = drawn(lane)
        return all(min(abs(p - t) for t in times) < 1e-6 for p in points) and all(
            any(0 <= t - p <= 2 * CLUSTER_PX * px for p in points) for t in times
        )

    steps = sorted(m.t for m in r.timeline_marks() if m.kind == "action")
    grasps = sorted(m.t for m in r.timeline_marks() if m.kind in ("grasp", "release"))
    assert grasps and all_drawn(0, steps) and all_drawn(2, grasps)
    _wait_for(lambda: all_drawn(1, [s.t_start for s in session.segments]), "the narration lane at E=3")
    _set_number(page, "semantic E", 1)
    _wait_for(lambda: session.narrated_query[3][0] == 1, "E=1")
    _wait_for(lambda: all_drawn(1, [s.t_start for s in session.segments]), "the narration lane at E=1")
    # dragging across a fifth of the lanes selects that fifth; the window stays (tests/test_app_timeline.py)
    over = page.locator(".u-over").first
    box = over.bounding_box()
    y = box["y"] + box["height"] / 2
    page.mouse.move(box["x"] + box["width"] * 0.4, y)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.6, y, steps=5)
    page.mouse.up()
    _wait_for(lambda: session.timeline.selection is not None, "the selection")
    t0, t1 = session.timeline.selection
    duration = r.t_stop - r.t_start
    assert t0 == pytest.approx(r.t_start + 0.4 * duration, abs=0.02 * duration)
    assert t1 == pytest.approx(r.t_start + 0.6 * duration, abs=0.02 * duration)
    assert lanes()["x"] == pytest.approx([r.t_start, r.t_stop])
    page.get_by_role("button", name="Clear selection").click()
    _wait_for(lambda: session.timeline.selection is None, "the selection cleared")
    page.close()


def test_next_and_previous_event_and_a_typed_clock_time_seek(browser, demo):
    page, session = _open(browser, demo)
    r = session.replay
    events = sorted(m.t for m in r.timeline_marks())
    page.get_by_role("button", name="next event ▶").click()
    _wait_for(
        lambda: abs(session.t - next(t for t in events if t > r.t_start + 1e-3)) < 1e-6, "the first event"
    )
    first = session.t
    page.get_by_role("button", name="next event ▶").click()
    _wait_for(lambda: abs(session.t - next(t for t in events if t > first + 1e-3)) < 1e-6, "the second event")
    page.get_by_role("button", name="◀ previous event").click()
    _wait_for(lambda: abs(session.t - first) < 1e-6, "back at the first event")
    # a clock time typed in the episode's zone, then seconds into it
    from datetime import datetime
    from zoneinfo import ZoneInfo

    clock = datetime.fromtimestamp(r.t_start + 20, ZoneInfo(demo.timezone)).strftime("%H:%M:%S")
    _type(page, "go to", clock)
    page.get_by_role("button", name="Go to this time").click()
    _wait_for(lambda: abs(session.t - (r.t_start + 20)) < 1.0, f"the playhead at {clock}")
    _type(page, "go to", "+0:05")
    page.get_by_role("button", name="Go to this time").click()
    _wait_for(lambda: abs(session.t - (r.t_start + 5)) < 1e-6, "the playhead at 5 s")
    # a time outside the episode is refused in words, with the episode's clock range
    _type(page, "go to", "12:00")
    page.get_by_role("button", name="Go to this time").click()
    page.get_by_text("is outside the episode, which runs from", exact=False).wait_for()
    assert abs(session.t - (r.t_start + 5)) < 1e-6
    page.close()
