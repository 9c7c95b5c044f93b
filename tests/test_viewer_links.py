"""Links to a moment: the URL query a tab keeps, read back, and opened in a tab (no browser).

A tab is an ``app_clients.HeadlessClient``; the page's ``url`` event is handed to the tab's
:class:`~review_app.viewer.links.PageLinks` as the page bridge would hand it.
"""

from __future__ import annotations

import time
import urllib.parse

import pytest
from app_clients import close_tabs, open_tab, serve_demo, wait_for

from review_app.viewer.links import PageLink, link_query, parse_query

OBJECTS = ("greencup", "vitaliscereal")


def test_a_query_carries_the_state_and_reads_back() -> None:
    link = PageLink(t_s=12.345, from_s=2.0, to_s=20.5, levels=(2, 1, 3), object="vitaliscereal", bookmark=7)
    query = link_query(link)
    assert query == "?t=12.345&from=2.00&to=20.50&levels=2-1-3&object=vitaliscereal&bookmark=7"
    back, problems = parse_query(query, duration_s=33.4, objects=OBJECTS)
    assert problems == [] and back == PageLink(12.345, 2.0, 20.5, (2, 1, 3), "vitaliscereal", 7)
    odd = PageLink(t_s=1.0, object="the cup & saucer")  # quoted, and back
    assert parse_query(link_query(odd), duration_s=9, objects=("the cup & saucer",)) == (odd, [])
    assert parse_query("", duration_s=9, objects=()) == (PageLink(), [])


def test_what_a_query_cannot_say_is_said_and_left_out() -> None:
    link, problems = parse_query(
        "?t=soon&from=5&to=2&levels=4-2-2&object=sofa&bookmark=x&websocket=ws://h:1",
        duration_s=33.4,
        objects=OBJECTS,
    )
    assert link == PageLink()
    assert problems == [
        "t='soon' is not a number of seconds",
        "levels='4-2-2' is not three levels 1 to 3 (E-A-S, e.g. 3-2-2)",
        "object='sofa' is not an object of this episode (its objects: greencup, vitaliscereal)",
        "bookmark='x' is not a bookmark id (a whole number)",
        "the query range ends (2.00 s) before it starts (5.00 s)",
    ]
    clamped, problems = parse_query("?t=99&from=-3&to=nan", duration_s=33.4, objects=OBJECTS)
    assert clamped.t_s == 33.4 and clamped.from_s is None
    assert problems[0] == "t=99 is outside the episode (0 to 33.40 s); the nearest end is used"
    assert "to='nan' is not a finite number of seconds" in problems
    assert "a query range needs both from and to" in problems


# ------------------------------------------------------------------ in a tab
@pytest.fixture(scope="module")
def app():
    running = serve_demo()
    yield running
    running.stop()


def _event(url: str) -> dict:
    parts = urllib.parse.urlsplit(url)
    return {"type": "url", "path": parts.path, "search": "?" + parts.query, "hash": ""}


def test_a_tab_opened_with_a_link_lands_on_its_moment_and_keeps_the_address_bar(app):
    client, tab = open_tab(app)
    try:
        t0 = tab.replay.t_start
        narrations = tab.narrations
        problems = tab.links.open(_event("http://h:1/?t=12.5&from=2&to=20&levels=2-1-3&object=vitaliscereal"))
        assert problems == []
        assert tab.query() == (t0 + 2.0, t0 + 20.0, ("vitaliscereal",), (2, 1, 3))
        assert tab.narrations == narrations + 1, "the link's query and levels narrate once"
        wait_for(lambda: abs(tab.t - t0 - 12.5) < 1e-6, "the playhead at 12.5 s")
        assert (
            tab.links.bridge.state["url"] == "/?t=12.500&from=2.00&to=20.00&levels=2-1-3&object=vitaliscereal"
        )
        # the address bar follows the tab (at most once a second)
        tab.request_seek(t0 + 3.0)
        wait_for(lambda: "?t=3.000&" in tab.links.bridge.state["url"], "the address bar at 3 s", 10)
        # copy link: the tab's link, on the server's address
        url = tab.links.copy()
        server = app.server
        assert url.startswith(f"http://{server.get_host()}:{server.get_port()}/?t=3.000&from=2.00&to=20.00")
        assert tab.links.bridge.state["copy"]["text"] == url
        assert "Copied" in tab.links.link_md.content
        # viser's own query parameters stay in the links the tab makes
        assert tab.links.open(_event("http://h:1/?websocket=ws%3A%2F%2Fh%3A1&t=1")) == []
        assert tab.links.bridge.state["url"].startswith("/?websocket=ws%3A%2F%2Fh%3A1&t=1.000&from=")
        time.sleep(1.1)  # (the address bar's last update is done before the tab closes)
    finally:
        close_tabs(app, [client])


def test_a_bookmarks_link_opens_on_it_with_the_same_levels_in_another_tab(app):
    (a, tab_a), (b, tab_b) = open_tab(app), open_tab(app)
    try:
        t0 = tab_a.replay.t_start
        tab_a.set_levels(3, 1, 3)
        tab_a.bookmarks.name.value = "place"
        made = tab_a.bookmarks.bookmark_span(t0 + 20.0, t0 + 24.0)
        assert made is not None
        url = tab_a.bookmarks.copy_chosen_link()
        assert url is not None and url.endswith(f"&levels=3-1-3&bookmark={made.id}") and "?t=20.000&" in url
        assert tab_b.links.open(_event(url)) == []
        wait_for(lambda: abs(tab_b.t - made.t_from) < 1e-6, "tab B at the bookmark")
        assert tab_b.bookmarks.chosen == made.id and tab_b.query()[3] == (3, 1, 3)
        assert tab_b.bookmarks.name.value == "place"
        assert f"bookmark={made.id}" in tab_b.links.bridge.state["url"]
        # a link to a bookmark that is gone says so and still lands on its time
        tab_a.bookmarks.delete_chosen()
        problems = tab_b.links.open(_event(url))
        assert problems == [f"bookmark {made.id} is not a bookmark of this episode (its bookmarks: none)"]
        assert "Part of the link was not used" in tab_b.links.link_md.content
        wait_for(lambda: abs(tab_b.t - t0 - 20.0) < 1e-6, "tab B at the link's time")
        wait_for(lambda: "?t=20.000&" in tab_b.links.bridge.state["url"], "B's address bar at it", 10)
        time.sleep(1.1)  # (the address bar's last update is done before the tabs close)
    finally:
        close_tabs(app, [a, b])
