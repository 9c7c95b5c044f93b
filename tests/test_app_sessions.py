"""The app's tabs over real websockets, without a browser: sessions freed on disconnect, seeks coalesced.

Clients are ``app_clients.HeadlessClient``: they
speak viser's protocol as the page does, so connects and disconnects go
through viser's real paths (also a tab that leaves while its session is still
being built, as a reload does). Memory is checked by live objects and by
tracemalloc, never by timing.
"""

from __future__ import annotations

import gc
import time
import tracemalloc

import numpy as np
import pytest
from app_clients import HeadlessClient, close_tabs, open_tab, serve_demo, wait_for

from review_app.viewer import Session


@pytest.fixture(scope="module")
def app():
    running = serve_demo()
    yield running
    running.stop()


def _live_sessions() -> list[Session]:
    gc.collect()
    return [o for o in gc.get_objects() if isinstance(o, Session)]


def test_sessions_are_closed_and_freed_when_tabs_leave_also_mid_build(app):
    kept = [open_tab(app) for _ in range(3)]
    assert len(app.sessions) == 3
    # Tabs that leave as soon as the page has its first controls (their session still being built).
    for _ in range(4):
        client = HeadlessClient(app.server.get_port())
        client.wait_for_input("time (s)")
        client.close()
    sessions = [session for _, session in kept]
    close_tabs(app, [client for client, _ in kept])
    assert all(session.closed for session in sessions)
    del sessions, kept
    time.sleep(1.0)  # a tab that left mid-build finishes building, sees it, and closes itself
    wait_for(lambda: not _live_sessions(), "no Session object left alive", timeout=60)
    assert app.sessions == {}


def test_memory_of_many_reconnects_is_given_back(app):
    close_tabs(app, [open_tab(app)[0]])  # warm up: the shared narration, meshes and caches
    gc.collect()
    tracemalloc.start()
    try:
        gc.collect()
        base = tracemalloc.get_traced_memory()[0]
        client = open_tab(app)[0]  # keep no reference to its session
        gc.collect()
        one_tab = tracemalloc.get_traced_memory()[0] - base
        close_tabs(app, [client])
        for k in range(12):
            client = HeadlessClient(app.server.get_port())
            client.wait_for_input("time (s)")
            if k % 2 == 0:
                wait_for(lambda: app.sessions, "the session built")
            close_tabs(app, [client])
        wait_for(lambda: not _live_sessions(), "no Session object left alive", timeout=60)
        gc.collect()
        growth = tracemalloc.get_traced_memory()[0] - base
    finally:
        tracemalloc.stop()
    assert one_tab > 100_000, f"one open tab holds {one_tab} bytes: the measurement missed it"
    assert growth < one_tab / 2, (
        f"after 13 tabs came and went the server holds {growth / 1e6:.2f} MB more; "
        f"one open tab holds {one_tab / 1e6:.2f} MB"
    )


def test_tabs_showing_the_same_query_share_one_narration(app):
    (a, session_a), (b, session_b) = open_tab(app), open_tab(app)
    try:
        assert session_a.segments, "the demo narrates"
        assert session_a.query() == session_b.query()
        assert session_a.segments is session_b.segments
        assert session_a._segment_options is session_b._segment_options
    finally:
        close_tabs(app, [a, b])


def test_a_burst_of_seeks_draws_only_the_newest_and_steps_add_up(app):
    client, session = open_tab(app)
    try:
        r = session.replay
        drawn = session.frames_drawn
        answered = len(session.seek_latencies_s)
        targets = np.linspace(r.t_start + 1.0, r.t_start + 20.0, 40)
        with session._lock:  # a frame in flight: the burst queues up behind it
            for t in targets:
                session.request_seek(float(t), from_slider=True)
            for _ in range(3):
                session.request_seek(delta=0.1)
        wait_for(lambda: len(session.seek_latencies_s) == answered + 43, "every request answered")
        assert session.frames_drawn - drawn == 1, "one frame for the whole burst"
        assert session.t == pytest.approx(targets[-1] + 0.3)
        assert session.panels.time_slider.value == pytest.approx(round(targets[-1] + 0.3 - r.t_start, 2))
    finally:
        close_tabs(app, [client])


def test_segment_under_playhead_is_the_last_segment_spanning_it(app):
    client, session = open_tab(app)
    try:
        segments = session.segments
        r = session.replay
        for t in np.linspace(r.t_start, r.t_stop, 157):
            session.seek(float(t))
            expected = None
            for k, seg in enumerate(segments):
                if seg.t_start <= session.t <= max(seg.t_stop, seg.t_start + 0.05):
                    expected = k
            assert session.segment_under_playhead() == expected
    finally:
        close_tabs(app, [client])


def test_a_question_that_picks_levels_moves_the_three_sliders_and_narrates_once(app):
    client, session = open_tab(app)
    try:
        assert session.query()[3] == (3, 2, 2), "the default levels"
        before = session.narrations
        # coordinates are the primitive level's (A = 1 applies at E = 3 only), exactly: S = 3
        session.ask("describe in coordinates exactly what you did")
        lv = session.last_answer.levels
        assert session.last_answer.kind == "narrate"
        assert (lv.semantic, lv.abstraction, lv.specificity) == (3, 1, 3), "two sliders move"
        assert session.query()[3] == (3, 1, 3)
        assert session.narrated_query[3] == (3, 1, 3), "the narration shown is of the new levels"
        assert session.panels.narration_status.content.startswith("E=3 A=1 S=3")
        assert session.narrations - before == 1, "one narration for the question, not one per slider"
        session.panels.e_slider.value = 1  # the reviewer's own slider move still re-narrates
        assert session.narrations - before == 2
        assert session.narrated_query[3] == (1, 1, 3)
    finally:
        close_tabs(app, [client])


def test_the_seek_load_benchmark_runs_and_leaves_no_session_behind(tmp_path, monkeypatch):
    from benchmarks import app_seek_load

    monkeypatch.setenv("REVIEW_APP_CACHE", str(tmp_path))  # the generated day goes here, not ~/.cache
    figures = app_seek_load.run(quick=True)
    assert figures["seek_server_count"] > 0 and figures["seek_client_count"] > 0
    assert figures["seeks_unanswered"] == 0, "every seek a client sent was answered"
    assert figures["live_sessions_after_clients_closed"] == 0
    assert figures["live_sessions_after_reconnects"] == 0
    assert list((tmp_path / "bench").glob("day-0.25h-seed1-*.mcap")), "the generated day is cached"
