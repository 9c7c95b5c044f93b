"""A hostile episode in a real browser: names from the log show as text, nothing in them runs.

The episode is the bundled demo with its objects renamed (in /plan and
/objects) to script, iframe, style and markdown link/image markup, causal
events that carry the same strings, and a scene name that is an HTML image
with an error handler. viser renders markdown with raw HTML on, so unescaped,
the iframe's script calls ``alert`` in the app's origin and the style hides the
page. The test watches for dialogs, looks for the injected elements in the
DOM, and reads the names back as literal text.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import pytest
from app_clients import free_port
from test_app import TIMEOUT_MS, _choose, _field, _narration_lines, _wait_for, browser  # noqa: F401

from review_app.episode.mcap import read_episode, write_episode
from review_app.episode.model import CausalEvent
from review_app.paths import demo_episode_path
from review_app.viewer import load_review, serve

pytestmark = pytest.mark.browser

IFRAME = '<iframe srcdoc="<script>parent.alert(document.domain)</script>">'
#: Demo object -> hostile name. The cereal is the one the plan moves, so its name is narrated.
RENAMED = {
    "vitaliscereal": IFRAME,
    "greencup": "<script>alert('script tag')</script>",
    "redcup": "<b id=pwned>bold</b>",
    "milk": "<style>body{display:none}</style>",
    "plate": "[click me](http://evil.example/x)",
    "sponge": "![pixel](http://evil.example/i.png)",
}
HOSTILE_EVENT = '<img src=x onerror="alert(1)"> **loud** [more](http://evil.example/e)'
HOSTILE_SCENE = "<img src=y onerror=alert(2)>"
#: What must not be in the page once it has shown all of the above (CSS selectors).
INJECTED = ("iframe", "#pwned", "img[src='x']", "img[src='y']", "img[src*='evil']", "a[href*='evil']")
#: GFM links bare URLs even when their punctuation is escaped; the app keeps a zero-width
#: word joiner in them, which a reader does not see.
WORD_JOINER = "\u2060"


def _hostile_episode(path: Path) -> Path:
    episode = read_episode(demo_episode_path())
    rename = lambda name: RENAMED.get(name, name)  # noqa: E731
    plan = tuple(dataclasses.replace(s, parameters=tuple(map(rename, s.parameters))) for s in episode.plan)
    objects = tuple(dataclasses.replace(o, name=rename(o.name)) for o in episode.objects)
    t0 = float(episode.t[0])
    causal = tuple(
        CausalEvent(t0 + 2.0 + k, text, ()) for k, text in enumerate((HOSTILE_EVENT, *RENAMED.values()))
    )
    meta = dataclasses.replace(episode.meta, scene=HOSTILE_SCENE, task="")
    write_episode(dataclasses.replace(episode, meta=meta, plan=plan, objects=objects, causal=causal), path)
    return path


@pytest.fixture(scope="module")
def hostile_app(tmp_path_factory):
    path = _hostile_episode(tmp_path_factory.mktemp("hostile") / "hostile.mcap")
    running = serve(
        load_review(episode_file=path, memory_path=None, episode_id=None), host="127.0.0.1", port=free_port()
    )
    yield running
    running.stop()


def _open_watched(chromium, app, dialogs: list[str]):
    """Open the app in a new tab that records every dialog (alert, confirm, prompt) it raises."""
    before = set(app.sessions)
    page = chromium.new_page(viewport={"width": 1400, "height": 900})
    page.set_default_timeout(TIMEOUT_MS)
    page.on("dialog", lambda dialog: (dialogs.append(dialog.message), dialog.dismiss()))
    page.goto(f"http://127.0.0.1:{app.server.get_port()}")
    page.get_by_text("semantic E", exact=True).wait_for()
    _wait_for(lambda: set(app.sessions) - before, "the tab's session on the server", timeout=60)
    (client_id,) = set(app.sessions) - before
    return page, app.sessions[client_id]


def _page_text(page) -> str:
    return page.evaluate("document.body.innerText").replace(WORD_JOINER, "")


def _assert_nothing_injected(page, dialogs: list[str]) -> None:
    page.wait_for_timeout(1500)  # time for an injected iframe's script or image to load and fire
    assert dialogs == [], f"the page raised dialogs: {dialogs}"
    for selector in INJECTED:
        assert page.locator(selector).count() == 0, f"{selector} was injected into the page"
    styles = page.evaluate("[...document.querySelectorAll('style')].map(s => s.textContent).join('\\n')")
    assert "body{display:none}" not in styles, "the episode's <style> reached the page"
    assert page.evaluate("getComputedStyle(document.body).display") != "none"


def test_hostile_names_show_as_text_and_nothing_in_them_runs(browser, hostile_app):  # noqa: F811
    dialogs: list[str] = []
    page, session = _open_watched(browser, hostile_app, dialogs)
    _wait_for(lambda: session.segments, "the narration")
    page.get_by_text("Events", exact=True).wait_for()
    _assert_nothing_injected(page, dialogs)
    text = _page_text(page)
    # the title, the events table (causal events, grasp and release of the renamed cereal)
    assert HOSTILE_SCENE in text
    for name in (HOSTILE_EVENT, *RENAMED.values(), f"grasp {IFRAME}", f"release {IFRAME}"):
        assert name in text, f"{name!r} is not shown as text"
    # the narration names the renamed cereal, verbatim, as the server narrated it
    _wait_for(lambda: _narration_lines(page) == [s.text for s in session.segments], "the narration shown")
    assert any(IFRAME in line for line in _narration_lines(page))

    # every hostile name is an option of the object filter, and choosing one filters by it
    _choose(page, "object", IFRAME)
    _wait_for(lambda: session.query()[2] == (IFRAME,), "the object filter on the renamed cereal")
    _wait_for(lambda: _narration_lines(page) == [s.text for s in session.segments], "the filtered narration")
    # the page shows what the server narrates for the raw name (the option is not an escaped copy)
    assert [s.text for s in session.segments] == [
        s.text for s in hostile_app.narration.narrate(*session.query())
    ]
    assert any(IFRAME in line for line in _narration_lines(page))
    row = page.locator("div.mantine-Flex-root", has=page.get_by_text("object", exact=True)).first
    row.locator("input:not([type=hidden]):not([type=checkbox])").first.click()
    # only the object the robot held is offered (the renamed cereal); the others were not involved
    for name in RENAMED.values():
        expected = 1 if name == IFRAME else 0
        assert page.get_by_role("option", name=name, exact=True).count() == expected, name
    page.keyboard.press("Escape")

    # the ask box answers with the names in it
    _field(page, "question").fill("What did you do?")
    page.get_by_role("button", name="Ask").click()
    _wait_for(lambda: session.last_answer is not None, "the answer")
    assert IFRAME in session.last_answer.text
    _wait_for(lambda: session.last_answer.text in _page_text(page), "the answer shown as text")
    _assert_nothing_injected(page, dialogs)
    page.close()


def test_the_error_page_shows_a_hostile_message_as_text(browser):  # noqa: F811
    from review_app.viewer.app import start_error_page

    title = "<b id=pwned>ep.mcap</b>"
    message = f"unknown object {IFRAME} in /plan; see [the docs](http://evil.example/d)"
    server = start_error_page("127.0.0.1", free_port(), title, message)
    dialogs: list[str] = []
    try:
        page = browser.new_page()
        page.set_default_timeout(TIMEOUT_MS)
        page.on("dialog", lambda dialog: (dialogs.append(dialog.message), dialog.dismiss()))
        page.goto(f"http://127.0.0.1:{server.get_port()}")
        page.get_by_text("Cannot open the episode").wait_for()
        deadline = time.time() + 30
        while time.time() < deadline and message not in _page_text(page):
            time.sleep(0.1)
        assert title in _page_text(page) and message in _page_text(page)
        _assert_nothing_injected(page, dialogs)
        page.close()
    finally:
        server.stop()
