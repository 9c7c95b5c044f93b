"""In headless chromium on the generated 2-hour day: the timeline zooms, pans, seeks on a click,
shows an item's sentence on hover, selects a query range by dragging, and every keyboard
shortcut moves the clock as its help line says (issue 16 items 1 and 5).

Run one test at a time (``-k``).
"""

from __future__ import annotations

import numpy as np
import pytest
from test_app_review import _open, _type, _wait_for, browser, day, day_file, demo  # noqa: F401 - fixtures

from review_app.clock import shown_time
from review_app.viewer.plots import LANES
from review_app.viewer.timeline import STRIP_PAD
from review_app.viewer.timeline_lanes import CLUSTER_PX

pytestmark = pytest.mark.browser

LANES_JS = """() => {
  const tp = Object.values(window.__viserTestpoints?.uplots || {})
    .find(tp => tp.chart.series[1].label === 'plan steps');
  if (!tp) return null;
  const u = tp.chart;
  const r = u.over.getBoundingClientRect();
  return {x: [u.scales.x.min, u.scales.x.max], time: u.scales.x.time,
          labels: u.series.map(s => s.label), data: u.data.map(a => Array.from(a, v => v ?? null)),
          box: {left: r.left, top: r.top, width: r.width, height: r.height}};
}"""


def _lanes(page) -> dict | None:
    return page.evaluate(LANES_JS)


def _shows_window(page, x0: float, x1: float) -> bool:
    shown = _lanes(page)
    return shown is not None and abs(shown["x"][0] - x0) < 1e-3 and abs(shown["x"][1] - x1) < 1e-3


def _at(shown: dict, t: float, lane: int) -> tuple[float, float]:
    """Page coordinates of time ``t`` in lane ``lane`` of the lanes chart as drawn."""
    box, (x0, x1) = shown["box"], shown["x"]
    return (
        box["left"] + (t - x0) / (x1 - x0) * box["width"],
        box["top"] + (lane + 0.5) / len(LANES) * box["height"],
    )


def _clock_shows(page, session) -> None:
    """The clock in the page shows the playhead's time (to the millisecond)."""
    r = session.replay
    when = shown_time(session.t, session.app.timezone, t_start=r.t_start, milliseconds=True)
    page.get_by_text(when, exact=False).first.wait_for()


def test_zoom_click_hover_and_drag_on_the_timeline_of_a_2_hour_day(browser, day):  # noqa: F811
    page, session = _open(browser, day)
    r, tl = session.replay, session.timeline
    _wait_for(lambda: _lanes(page) is not None, "the lanes chart")
    assert _lanes(page)["time"] is True  # a wall-clock log: the axis is clock time
    assert _shows_window(page, r.t_start, r.t_stop)
    # every item is drawn at the whole day's zoom: each plan step within a few px of a drawn point
    shown = _lanes(page)
    x, steps_row = np.array(shown["data"][0]), np.array(shown["data"][1], dtype=float)
    drawn = x[~np.isnan(steps_row)]
    steps = np.array(sorted(m.t for m in r.timeline_marks() if m.kind == "action"))
    px = (r.t_stop - r.t_start) / shown["box"]["width"]
    assert steps.size > 50 and drawn.size < steps.size  # clustered
    assert all(np.min(np.abs(drawn - t)) <= 2 * CLUSTER_PX * px for t in steps)
    assert set(drawn.tolist()) <= set(steps.tolist())

    # zoom to one minute around the playhead, and back to the whole day
    session.seek(r.t_start + 3600.0)
    page.get_by_role("button", name="1 min").click()
    _wait_for(lambda: _shows_window(page, r.t_start + 3570.0, r.t_start + 3630.0), "a one-minute window")
    page.get_by_text("1 min 0 s", exact=False).first.wait_for()  # the window's length in words
    plot_x = """() => Object.values(window.__viserTestpoints?.uplots || {})
        .filter(tp => tp.chart.series[1].label === 'base m/s').map(tp => [tp.chart.scales.x.min, tp.chart.scales.x.max])[0]"""
    _wait_for(
        lambda: page.evaluate(plot_x) == pytest.approx([r.t_start + 3570.0, r.t_start + 3630.0]),
        "the plot showing the same minute",
    )
    page.get_by_role("button", name="all").click()
    _wait_for(lambda: _shows_window(page, r.t_start, r.t_stop), "the whole day again")
    # the wheel zooms in about the pointer: the time under it stays under it
    shown = _lanes(page)
    page.mouse.move(*_at(shown, r.t_start + 1800.0, 1))
    page.mouse.wheel(0, -400)
    _wait_for(lambda: tl.window.span < 0.5 * (r.t_stop - r.t_start), "the wheel's zoom")
    assert tl.window.x0 < r.t_start + 1800.0 < tl.window.x1
    _wait_for(lambda: _shows_window(page, tl.window.x0, tl.window.x1), "the zoomed window in the page")

    # a click on a plan step seeks to it; hovering it shows its sentence
    step = next(m for m in r.timeline_marks() if m.kind == "action" and m.t > r.t_start + 4000.0)
    tl.set_window(tl.window.around(step.t, 60.0))
    _wait_for(lambda: _shows_window(page, tl.window.x0, tl.window.x1), "a minute around the step")
    shown = _lanes(page)
    page.mouse.move(*_at(shown, step.t, 0))
    page.mouse.move(*(v + 1 for v in _at(shown, step.t, 0)))
    tip = page.locator("#review-app-tooltip")
    _wait_for(
        lambda: tip.count() and step.label in (tip.text_content() or ""), "the step's sentence on hover"
    )
    assert tip.is_visible()
    assert tl.chart_px == pytest.approx(shown["box"]["width"], rel=0.11)  # the page told its width
    page.mouse.click(*_at(shown, step.t, 0))
    _wait_for(lambda: session.t == step.t, f"the seek to the plan step at {step.t}")
    _clock_shows(page, session)
    # a click on a narration segment seeks to its start
    segment = next(s for s in session.segments if tl.window.x0 + 5 < s.t_start < tl.window.x1 - 5)
    page.mouse.click(*_at(shown, segment.t_start, 1))
    _wait_for(lambda: session.t == segment.t_start, "the seek to the narration segment")

    # a drag selects a range; "use as query range" narrates over it
    x_from, y = _at(shown, tl.window.x0 + 10.0, 2)
    x_to, _ = _at(shown, tl.window.x0 + 40.0, 2)
    page.mouse.move(x_from, y)
    page.mouse.down()
    page.mouse.move(x_to, y, steps=6)
    page.mouse.up()
    _wait_for(lambda: tl.selection is not None, "the selection")
    t0, t1 = tl.selection
    assert t0 == pytest.approx(tl.window.x0 + 10.0, abs=1.0) and t1 == pytest.approx(
        tl.window.x0 + 40.0, abs=1.0
    )
    assert _shows_window(page, tl.window.x0, tl.window.x1)  # a drag does not zoom
    page.get_by_role("button", name="Use as query range").click()
    _wait_for(
        lambda: (
            session.narrated_query[0] <= t0 + 1e-6
            and t1 - 1e-6 <= session.narrated_query[1] <= t1 + 0.1 + 1e-6
        ),
        "the query range set from the selection (to the slider's 0.1 s steps)",
    )
    q0, q1 = session.narrated_query[:2]
    assert q0 >= t0 - 0.1 - 1e-6
    assert session.segments and all(q0 - 1e-6 <= s.t_start <= q1 + 1e-6 for s in session.segments)
    page.get_by_role("button", name="Zoom to selection").click()
    _wait_for(lambda: _shows_window(page, t0, t1), "the window zoomed to the selection")
    page.close()


def test_every_keyboard_shortcut_moves_the_clock_as_its_help_says(browser, day):  # noqa: F811
    page, session = _open(browser, day)
    r, tl = session.replay, session.timeline
    page.mouse.click(700, 450)  # the 3D view: nothing that takes text has the focus
    _wait_for(
        lambda: page.evaluate(
            "(() => (JSON.parse(document.getElementById('review-app-state').dataset.state).keys || []).length > 5)()"
        ),
        "the page to learn the shortcut keys",
    )
    page.wait_for_timeout(300)  # the bridge script reads the state it polls every 80 ms

    def press(key: str, expect, what: str) -> None:
        page.keyboard.press(key)
        _wait_for(lambda: expect(), what)

    press("End", lambda: session.t == r.t_stop, "End at the end of the day")
    _clock_shows(page, session)
    press("Home", lambda: session.t == r.t_start, "Home at the start")
    _clock_shows(page, session)
    press("ArrowRight", lambda: abs(session.t - (r.t_start + 0.1)) < 1e-6, "a step forward")
    _clock_shows(page, session)
    press("ArrowLeft", lambda: abs(session.t - r.t_start) < 1e-6, "a step back")
    starts = [s.t_start for s in session.segments]
    press("Shift+ArrowRight", lambda: session.t > r.t_start and session.t in starts, "the next segment")
    first = session.t
    press("Shift+ArrowRight", lambda: session.t > first and session.t in starts, "the segment after it")
    _clock_shows(page, session)
    press("Shift+ArrowLeft", lambda: session.t == first, "back to the previous segment")
    events = sorted(m.t for m in r.timeline_marks())
    after = next(t for t in events if t > session.t + 1e-3)
    press(".", lambda: session.t == after, "the next event")
    press(",", lambda: session.t < after, "the previous event")
    # zoom keys: the window halves and doubles about the playhead, in the page too
    whole = r.t_stop - r.t_start
    press("+", lambda: abs(tl.window.span - whole / 2) < 1e-6, "zoomed in")
    _wait_for(lambda: _shows_window(page, tl.window.x0, tl.window.x1), "the zoomed-in window in the page")
    press("=", lambda: abs(tl.window.span - whole / 4) < 1e-6, "zoomed in again")
    x0 = tl.window.x0
    press("]", lambda: tl.window.x0 > x0, "panned later")
    press("[", lambda: abs(tl.window.x0 - x0) < 1e-6, "panned back")
    press("-", lambda: abs(tl.window.span - whole / 2) < 1e-6, "zoomed out")
    press("0", lambda: tl.window.is_whole, "the whole day")
    # the help overlay lists the shortcuts
    press("?", lambda: session.keys.help_shown, "the help")
    overlay = page.locator("#review-app-overlay")
    overlay.wait_for()
    text = overlay.text_content()
    for words in (
        "Keyboard shortcuts",
        "Space",
        "play / pause",
        "Shift+←",
        "next narration segment",
        "Home",
        "End",
    ):
        assert words in text
    press("?", lambda: not session.keys.help_shown, "the help hidden")
    _wait_for(lambda: not overlay.is_visible(), "the overlay gone")
    page.get_by_role("button", name="Keyboard shortcuts (?)").click()  # the same help from a button
    _wait_for(lambda: overlay.is_visible(), "the overlay from the button")
    page.mouse.click(700, 450)  # the button keeps no focus that takes keys
    press("Escape", lambda: not session.keys.help_shown, "Esc hides the help")
    _wait_for(lambda: not overlay.is_visible(), "the overlay gone again")
    # Space plays and pauses; while playing the window follows the playhead out of it
    tl.set_window(tl.window.around(r.t_start + 10.0, 20.0))
    session.seek(r.t_start + 19.0)
    session.speed = 8.0
    press(" ", lambda: session.playing, "playing")
    _wait_for(lambda: tl.window.x0 > r.t_start + 15.0, "the window following the playhead")
    press(" ", lambda: not session.playing, "paused")
    assert tl.window.holds(session.t)
    # keys are text while typing in a box
    t = session.t
    _type(page, "go to", "")
    page.keyboard.press("End")
    page.wait_for_timeout(500)
    assert session.t == t
    page.close()


VIEW_JS = """() => {
  const box = r => ({left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width});
  const views = [...document.querySelectorAll('canvas')].filter(c => !c.closest('.uplot'))
    .map(c => c.getBoundingClientRect()).sort((a, b) => b.width * b.height - a.width * a.height);
  const tp = Object.values(window.__viserTestpoints?.uplots || {})
    .find(tp => tp.chart.series[1].label === 'plan steps');
  return views.length && tp ? {view: box(views[0]), lanes: box(tp.chart.over.getBoundingClientRect())} : null;
}"""


def test_the_timeline_is_a_strip_as_wide_as_the_3d_view_across_its_bottom(browser, demo):  # noqa: F811
    page, session = _open(browser, demo)
    tl = session.timeline

    def spans_the_view() -> bool:
        shown = page.evaluate(VIEW_JS)
        if shown is None:
            return False
        view, lanes = shown["view"], shown["lanes"]
        return (
            lanes["width"] > 0.85 * (view["width"] - 2 * STRIP_PAD)
            and view["left"] <= lanes["left"] < lanes["right"] <= view["right"]
            and view["top"] + 0.5 * (view["bottom"] - view["top"]) < lanes["top"] < view["bottom"]
            and abs(tl.chart_px - lanes["width"]) < 0.11 * lanes["width"]  # told without a pointer event
        )

    _wait_for(spans_the_view, "the lanes across the bottom of the 3D view, as wide as it")
    narrow = page.evaluate(VIEW_JS)["lanes"]["width"]
    page.set_viewport_size({"width": 1900, "height": 900})  # a wider window: the strip follows
    _wait_for(
        lambda: spans_the_view() and page.evaluate(VIEW_JS)["lanes"]["width"] > narrow + 400, "a wider strip"
    )
    page.close()
