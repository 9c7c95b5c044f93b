"""The timeline's window, clusters and chart data (review_app/viewer/timeline_lanes.py), and a tab's
timeline and keys driven as the page bridge would, over a headless client (no browser)."""

from __future__ import annotations

import numpy as np
import pytest
from app_clients import HeadlessClient, serve_demo, wait_for
from hypothesis import given
from hypothesis import strategies as st

from review_app.viewer.plots import LANES
from review_app.viewer.timeline_lanes import (
    BAR_OFF,
    CHART_PX,
    CLUSTER_PX,
    MIN_SPAN_S,
    OVERLAYS,
    Cluster,
    LaneItem,
    Window,
    chart_data,
    clusters,
    lane_at,
    pick,
    pick_span,
)

DAY = Window.whole(1000.0, 1000.0 + 7200.0)


def test_zoom_goes_from_the_whole_day_down_to_a_second_and_keeps_the_pointer_in_place():
    w = DAY
    for _ in range(20):
        w = w.zoomed(0.5, about=1000.0 + 1800.0)
    assert w.span == pytest.approx(MIN_SPAN_S)
    assert w.holds(2800.0)
    w = DAY.zoomed(0.5, about=1000.0 + 1800.0)  # a quarter of the way in stays a quarter of the way in
    assert (w.x0, w.x1) == pytest.approx((1900.0, 5500.0))
    for _ in range(20):
        w = w.zoomed(2.0)
    assert (w.x0, w.x1) == (DAY.x0, DAY.x1) and w.is_whole


def test_pan_around_and_follow_stay_inside_the_episode():
    minute = DAY.around(1010.0, 60.0)
    assert (minute.x0, minute.x1) == pytest.approx((1000.0, 1060.0))  # moved inside, still a minute
    assert minute.panned(-0.5).x0 == 1000.0
    later = minute.panned(0.5)
    assert (later.x0, later.x1) == pytest.approx((1030.0, 1090.0))
    end = DAY.around(8199.0, 60.0)
    assert end.x1 == pytest.approx(8200.0) and end.span == pytest.approx(60.0)
    assert minute.following(1030.0) is minute  # inside: unchanged
    moved = minute.following(1100.0)  # playback left it: a window as long that starts just before
    assert moved.span == pytest.approx(60.0) and moved.x0 < 1100.0 < moved.x0 + 0.2 * 60.0


@given(
    st.lists(st.floats(0.0, 7200.0), min_size=0, max_size=300),
    st.floats(0.0, 7100.0),
    st.floats(MIN_SPAN_S, 7200.0),
)
def test_every_item_in_the_window_is_in_exactly_one_cluster_within_a_few_pixels(raw, start, span):
    times = np.sort(np.array(raw)) + 1000.0
    window = DAY.spanning(1000.0 + start, 1000.0 + start + span)
    radius = window.seconds_per_px() * CLUSTER_PX
    found = clusters(times, [f"item {k}" for k in range(times.size)], window, lane=2, radius_s=radius)
    inside = [t for t in times.tolist() if window.holds(t)]
    assert [item.t for c in found for item in c.items] == inside
    for c in found:
        assert c.lane == 2 and c.items[-1].t - c.t <= radius + 1e-9
    for a, b in zip(found, found[1:], strict=False):
        assert b.t - a.t > radius  # two points drawn are more than CLUSTER_PX apart


def test_a_dense_cluster_says_how_many_and_names_them():
    c = Cluster(0, tuple(LaneItem(float(k), f"step {k}") for k in range(9)))
    assert c.text.startswith("9 items: step 0; step 1;") and c.text.endswith("; …")
    assert Cluster(0, (LaneItem(3.0, "pick up the cup"),)).text == "pick up the cup"


def test_pick_takes_the_nearest_item_within_the_radius_and_spans_by_containment():
    found = [Cluster(0, (LaneItem(10.0, "a"),)), Cluster(0, (LaneItem(12.0, "b"),))]
    assert pick(found, 11.4, radius_s=1.0).text == "b"
    assert pick(found, 15.0, radius_s=1.0) is None
    spans = [LaneItem(10.0, "long", 30.0), LaneItem(12.0, "short", 14.0)]
    assert pick_span(spans, 13.0, radius_s=0.1).text == "short"
    assert pick_span(spans, 40.0, radius_s=0.1) is None
    assert [lane_at(r, 5) for r in (0.0, 0.19, 0.21, 0.99, 1.0)] == [0, 0, 1, 4, 4]


def test_chart_data_spans_the_window_and_draws_items_playhead_query_and_selection():
    window = DAY.spanning(2000.0, 2600.0)
    lanes = [[Cluster(0, (LaneItem(2100.0, "x"),))], [], [Cluster(2, (LaneItem(2200.0, "y"),))], []]
    x, *rows = chart_data(lanes, window, playhead=2300.0, query=(1500.0, 2400.0), selection=(2450.0, 2500.0))
    assert len(rows) == 4 + len(OVERLAYS)
    assert x[0] == 2000.0 and x[-1] == 2600.0 and np.all(np.diff(x) >= 0)
    assert x[~np.isnan(rows[0])].tolist() == [2100.0] and set(rows[0][~np.isnan(rows[0])]) == {3.0}
    assert x[~np.isnan(rows[2])].tolist() == [2200.0] and set(rows[2][~np.isnan(rows[2])]) == {1.0}
    head, query, selection = rows[4], rows[5], rows[6]
    assert x[~np.isnan(head)].tolist() == [2300.0, 2300.0] and head[~np.isnan(head)].tolist() == [0.0, 1.0]
    # the query band cut to the window: it starts at the window's left edge
    assert x[~np.isnan(query)].tolist() == [2000.0, 2000.0, 2400.0, 2400.0]
    assert query[~np.isnan(query)].tolist() == [0.0, 1.0, 1.0, 0.0]
    assert x[~np.isnan(selection)].tolist() == [2450.0, 2450.0, 2500.0, 2500.0]
    # a playhead outside the window is not drawn
    _, *rows = chart_data(lanes, window, playhead=3000.0)
    assert np.isnan(rows[4]).all()


def test_bookmark_bars_run_through_every_x_inside_them_cut_to_the_window():
    window = DAY.spanning(2000.0, 2600.0)
    lanes = [[Cluster(0, (LaneItem(2100.0, "x"),))], [], [], [], []]
    x, *rows = chart_data(lanes, window, bars=[LaneItem(1900.0, "b", 2150.0)], bar_lane=4)
    bar = rows[4]
    assert x[bar == 0.0].tolist() == [2000.0, 2000.0, 2100.0, 2150.0]
    # the line drops off the chart at each end (a NaN would be skipped, joining it to the next bar)
    assert x[bar == BAR_OFF].tolist() == [2000.0, 2150.0]
    assert np.flatnonzero(bar == BAR_OFF).tolist() == [1, 5]  # before the bar's first point, after its last
    assert bar[0] == 0.0 and np.isnan(bar[6])  # the window's start is inside the bar, its end is not


def test_two_bookmark_bars_stay_apart():
    window = DAY.spanning(2000.0, 2600.0)
    lanes = [[Cluster(0, (LaneItem(2300.0, "x"),))], [], [], [], []]
    bars = [LaneItem(2100.0, "a", 2200.0), LaneItem(2400.0, "b", 2500.0)]
    x, *rows = chart_data(lanes, window, bars=bars, bar_lane=4)
    drawn = [(t, v) for t, v in zip(x.tolist(), rows[4].tolist(), strict=True) if not np.isnan(v)]
    assert drawn == [
        (2100.0, BAR_OFF), (2100.0, 0.0), (2200.0, 0.0), (2200.0, BAR_OFF),
        (2400.0, BAR_OFF), (2400.0, 0.0), (2500.0, 0.0), (2500.0, BAR_OFF),
    ]  # fmt: skip


# ------------------------------------------------------------------ a tab, without a browser
@pytest.fixture(scope="module")
def app():
    running = serve_demo()
    yield running
    running.stop()


@pytest.fixture
def tab(app):
    before = set(app.sessions)
    client = HeadlessClient(app.server.get_port())
    wait_for(lambda: set(app.sessions) - before, "the tab's session")
    (cid,) = set(app.sessions) - before
    session = app.sessions[cid]
    wait_for(lambda: session.narrated_query is not None, "the first narration")
    yield session
    client.close()


def test_a_tab_zooms_clicks_hovers_and_drags_on_its_lanes(tab):
    s, r = tab, tab.replay
    tl = s.timeline
    assert tl.window.is_whole
    assert s.bridge.state["plots"]["lanes"] == {"title": "Timeline", "x0": r.t_start, "x1": r.t_stop}
    tl.minute()
    assert tl.window.span == pytest.approx(60.0) or tl.window.is_whole  # the demo is 33 s long
    tl.set_window(tl.window.spanning(r.t_start + 5.0, r.t_start + 15.0))
    assert s.panels.lanes.scales["x"]["range"] == (tl.window.x0, tl.window.x1)
    assert s.bridge.state["plots"]["lanes"]["x0"] == tl.window.x0
    assert s.panels.lanes.data[0][0] == tl.window.x0 and s.panels.lanes.data[0][-1] == tl.window.x1
    # the plot shows the same window, from the path's own samples there (at least 10 s: all of them)
    assert s.panels.plot.scales["x"]["range"] == (tl.window.x0, tl.window.x1)
    x, base = np.asarray(s.panels.plot.data[0]), np.asarray(s.panels.plot.data[1])
    inside = (r.path_t >= tl.window.x0) & (r.path_t <= tl.window.x1)
    assert set(r.path_t[inside].tolist()) <= set(x.tolist())
    assert x.min() >= r.path_t[inside].min() - 0.5 and x.max() <= r.path_t[inside].max() + 0.5
    k = int(np.flatnonzero(inside)[len(np.flatnonzero(inside)) // 2])
    step = np.linalg.norm(r.base_path[k, :2] - r.base_path[k - 1, :2]) / (r.path_t[k] - r.path_t[k - 1])
    assert base[np.flatnonzero(x == r.path_t[k])[0]] == pytest.approx(step)
    tl.clicked({"type": "click", "plot": "plot", "t": r.t_start + 7.25, "row": 0.5})
    wait_for(lambda: s.t == r.t_start + 7.25, "a click on the plot seeking there")
    # a click near a plan step of the top lane seeks to it
    step = next(m for m in r.timeline_marks() if m.kind == "action" and tl.window.holds(m.t))
    tl.clicked({"type": "click", "plot": "lanes", "t": step.t + 2 * tl.window.seconds_per_px(), "row": 0.05})
    wait_for(lambda: s.t == step.t, "the seek to the plan step")
    tl.hovered({"type": "hover", "plot": "lanes", "t": step.t, "row": 0.05})
    assert step.label in s.bridge.state["tooltip"]
    tl.hovered({"type": "hover", "plot": "lanes", "t": None, "row": None})
    assert s.bridge.state["tooltip"] == ""
    # the page says how wide the chart is: "a few px" are the page's
    tl.whole()
    coarse = sum(len(c) for c in tl.lane_clusters(tl.window))
    tl.hovered({"type": "hover", "plot": "lanes", "t": r.t_start + 1.0, "row": 0.05, "width": 1280.0})
    assert tl.chart_px == 1280.0
    assert sum(len(c) for c in tl.lane_clusters(tl.window)) > coarse  # finer clusters on a wider chart
    tl.set_window(tl.window.spanning(r.t_start + 5.0, r.t_start + 15.0))
    # a drag selects; "use as query range" narrates over it
    tl.dragged({"type": "drag", "plot": "lanes", "t0": r.t_start + 6.0, "t1": r.t_start + 12.0})
    assert tl.selection == (r.t_start + 6.0, r.t_start + 12.0) and s.panels.timeline.selection_folder.visible
    tl.use_selection_as_query()
    wait_for(
        lambda: s.narrated_query[:2] == pytest.approx((r.t_start + 6.0, r.t_start + 12.0)), "the query range"
    )
    called = []
    tl.add_selection_action("bookmark this range", lambda t0, t1: called.append((t0, t1)))
    tl.zoom_to_selection()
    assert (tl.window.x0, tl.window.x1) == pytest.approx((r.t_start + 6.0, r.t_start + 12.0))
    # the wheel zooms out about the pointer
    before = tl.window
    tl.wheeled({"type": "wheel", "plot": "lanes", "t": before.x0, "dy": 200.0})
    assert tl.window.span == pytest.approx(2 * before.span) and tl.window.x0 == pytest.approx(before.x0)


def test_every_shortcut_does_what_the_help_says(tab):
    s, r = tab, tab.replay
    k = s.keys

    def press(key: str, shift: bool = False) -> None:
        k.pressed({"type": "key", "key": key, "shift": shift})

    assert {" ", "ArrowLeft", "ArrowRight", "Home", "End", "+", "-", "?"} <= set(s.bridge.state["keys"])
    press("End")
    wait_for(lambda: s.t == r.t_stop, "End")
    press("Home")
    wait_for(lambda: s.t == r.t_start, "Home")
    press("ArrowRight")
    wait_for(lambda: abs(s.t - (r.t_start + 0.1)) < 1e-6, "a step forward")
    press("ArrowLeft")
    wait_for(lambda: abs(s.t - r.t_start) < 1e-6, "a step back")
    press("ArrowRight", shift=True)
    wait_for(lambda: s.t in (s.segments[0].t_start, s.segments[1].t_start), "the next segment")
    press("+")
    assert s.timeline.window.span == pytest.approx((r.t_stop - r.t_start) / 2)
    press("-")
    assert s.timeline.window.is_whole
    press("?")
    assert s.bridge.state["overlay"][0] == "Keyboard shortcuts"
    assert any("Shift+→" in line and "next narration segment" in line for line in s.bridge.state["overlay"])
    press("?")
    assert s.bridge.state["overlay"] is None
    press(" ")
    assert s.playing
    press(" ")
    assert not s.playing
    assert len(LANES) >= 4
    assert CHART_PX > 0


def test_bookmarks_are_bars_in_the_window_and_hover_names_them(tab):
    s, r = tab, tab.replay
    hub = s.app.bookmarks
    for b in hub.memory.bookmarks():
        hub.memory.remove_bookmark(b.id)
    hub.refresh()
    lane = [label for label, _, _ in LANES].index("bookmarks")
    s.timeline.set_window(s.timeline.window.spanning(r.t_start + 10.0, r.t_start + 20.0))
    made = hub.add(t_from=r.t_start + 5.0, t_to=r.t_start + 12.0, name="the long reach", note="", by="ada")
    try:
        x, *rows = s.panels.lanes.data
        bar = np.asarray(x)[~np.isnan(np.asarray(rows[lane], dtype=float))]
        assert bar.min() == r.t_start + 10.0 and bar.max() == r.t_start + 12.0  # cut to the window
        s.timeline.hovered(
            {"type": "hover", "plot": "lanes", "t": r.t_start + 11.0, "row": (lane + 0.5) / len(LANES)}
        )
        assert "bookmark: the long reach" in s.bridge.state["tooltip"]
    finally:
        hub.remove(made.id)
