"""In headless chromium: the page bridge carries keys and the URL to the server and shows
what the server sends back as text (review_app/viewer/bridge.py, assets/bridge.js).

Run one test at a time (``-k``).
"""

from __future__ import annotations

import pytest
from test_app_review import TIMEOUT_MS, _wait_for, browser, demo  # noqa: F401 - fixtures

pytestmark = pytest.mark.browser

#: Whether the page has the server's list of shortcut keys (before it, keys are the browser's).
KEYS_ARRIVED = """(() => {
  const el = document.getElementById('review-app-state');
  return !!el && (JSON.parse(el.dataset.state).keys || []).length > 0;
})()"""


def _open_at(browser, app, query: str):  # noqa: F811 - the fixture imported above
    before = set(app.sessions)
    page = browser.new_page(viewport={"width": 1400, "height": 900})
    page.set_default_timeout(TIMEOUT_MS)
    page.goto(f"http://127.0.0.1:{app.server.get_port()}/{query}")
    page.get_by_text("semantic E", exact=True).wait_for()
    _wait_for(lambda: set(app.sessions) - before, "the tab's session")
    (client_id,) = set(app.sessions) - before
    session = app.sessions[client_id]
    _wait_for(lambda: session.narrated_query is not None, "the first narration")
    return page, session


def test_the_page_tells_the_server_its_url_and_hides_the_bridge(browser, demo):  # noqa: F811
    page, session = _open_at(browser, demo, "?t=12.5&levels=2-1-1")
    _wait_for(lambda: any(e["type"] == "url" for e in session.bridge.received), "the page's URL")
    (url,) = [e for e in session.bridge.received if e["type"] == "url"]
    assert url["search"] == "?t=12.5&levels=2-1-1"
    assert url["origin"] == f"http://127.0.0.1:{demo.server.get_port()}"  # what a copied link starts with
    bridge = page.get_by_text("review_app bridge", exact=True)  # its input, and the tab of its own panel
    _wait_for(
        lambda: bridge.count() > 0 and not any(bridge.nth(i).is_visible() for i in range(bridge.count())),
        "the bridge out of sight",
    )
    page.close()


def test_space_plays_and_pauses_but_not_while_typing(browser, demo):  # noqa: F811
    page, session = _open_at(browser, demo, "")
    page.mouse.click(700, 450)  # the 3D view: nothing focused that takes text
    _wait_for(lambda: page.evaluate(KEYS_ARRIVED), "the page to learn its shortcut keys")
    page.keyboard.press("Space")
    _wait_for(lambda: session.playing, "Space to start playback")
    page.keyboard.press("Space")
    _wait_for(lambda: not session.playing, "Space to pause playback")
    box = page.locator("div.mantine-Flex-root", has=page.get_by_text("find", exact=True)).first
    box.locator("input").first.click()
    page.keyboard.press("Space")  # a space typed into a text box is text, not a shortcut
    page.wait_for_timeout(500)
    assert not session.playing
    page.close()


def test_what_the_server_pushes_is_shown_as_text(browser, demo):  # noqa: F811
    page, session = _open_at(browser, demo, "")
    # (the address bar is the links' business: tests/test_viewer_links.py, tests/test_app_bookmarks.py)
    session.bridge.push(tooltip='<img src=x onerror="document.title=1"> step 3')
    tip = page.locator("#review-app-tooltip")
    tip.wait_for()
    assert tip.text_content() == '<img src=x onerror="document.title=1"> step 3'
    assert page.locator("#review-app-tooltip img").count() == 0
    session.bridge.push(overlay=["Space  play / pause", "?  this help"])
    page.locator("#review-app-overlay").wait_for()
    assert "Space  play / pause" in page.locator("#review-app-overlay").text_content()
    page.close()
