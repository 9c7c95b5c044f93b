"""The Bookmarks panel in a real browser: made in one tab, seen in another, kept in the memory, clipped.

The app runs on the bundled demo episode ingested into a memory the test owns, so the
command line can read the same bookmarks back. Uses test_app's browser and helpers.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from app_clients import free_port
from test_app import _field, _open, _set_number, _wait_for, browser  # noqa: F401 - browser: a fixture

from review_app.paths import demo_episode_path
from review_app.viewer import load_review, serve

pytestmark = pytest.mark.browser

HOSTILE = "<b>bold</b> [grasp](http://x.y)"


def _cli(*args: str) -> bytes:
    done = subprocess.run(
        [sys.executable, "-m", "review_app.cli", *args], capture_output=True, check=True, timeout=300
    )
    return done.stdout


@pytest.fixture(scope="module")
def memory_path(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("bookmarks") / "memory.sqlite"
    _cli("ingest", "--quiet", str(demo_episode_path()), "--memory", str(path))
    return path


@pytest.fixture(scope="module")
def app(memory_path):
    (info,) = json.loads(_cli("episodes", "--memory", str(memory_path), "--format", "json"))
    inputs = load_review(episode_file=None, memory_path=memory_path, episode_id=info["episode_id"])
    running = serve(inputs, host="127.0.0.1", port=free_port())
    yield running
    running.stop()


def _type(page, label: str, text: str) -> None:
    box = _field(page, label)
    box.fill(text)
    box.press("Tab")
    # viser's page sends a panel's updates through one 50 ms throttle that keeps only the latest:
    # three fields filled within 50 ms (no person types that fast) would drop the middle one
    page.wait_for_timeout(150)


def test_a_bookmark_made_in_one_tab_is_seen_in_another_and_by_the_cli(browser, app, memory_path):  # noqa: F811
    page_a, tab_a = _open(browser, app)
    page_b, tab_b = _open(browser, app)
    duration = tab_a.replay.t_stop - tab_a.replay.t_start
    _type(page_a, "your name", "ada")
    _type(page_a, "bookmark name", HOSTILE)
    _type(page_a, "note", "look <here>")
    _wait_for(
        lambda: tab_a.bookmarks.name.value == HOSTILE and tab_a.bookmarks.by.value == "ada", "the fields"
    )
    page_a.get_by_role("button", name="Bookmark the query range").click()
    label = f"0.0–{duration:.1f} s · {HOSTILE}"
    # the other tab lists it (as text: no bold, no link) and its lane has it
    page_b.get_by_role("button", name=label).wait_for()
    assert page_b.locator("a[href='http://x.y']").count() == 0
    (made,) = tab_b.bookmarks.marks
    assert (made.name, made.note, made.by) == (HOSTILE, "look <here>", "ada")
    listed = _cli("bookmarks", "--memory", str(memory_path), "--format", "json")
    assert [(b["name"], b["by"]) for b in json.loads(listed)] == [(HOSTILE, "ada")]

    # choosing it in the other tab seeks there and shows its name and note as text
    tab_b.request_seek(tab_b.replay.t_start + 20.0)
    _wait_for(lambda: abs(tab_b.t - tab_b.replay.t_start - 20.0) < 0.02, "tab B at 20 s")
    page_b.get_by_role("button", name=label).click()
    _wait_for(
        lambda: abs(tab_b.t - made.t_from) < 0.02 and tab_b.bookmarks.chosen == made.id, "B at the bookmark"
    )
    shown = page_b.get_by_text(f" · 0.00 s to {duration:.2f} s · by ada", exact=False).first
    shown.wait_for()
    words = shown.inner_text().replace("\u2060", "")  # (a word joiner keeps a URL from linking)
    assert words.startswith(f"{HOSTILE} · 0.00 s") and shown.locator("b, a").count() == 0
    page_b.locator("p").filter(has_text="look <here>").first.wait_for()  # the note, as text

    # renamed in B, then deleted there: A follows
    _type(page_b, "bookmark name", "whole run")
    _wait_for(lambda: tab_b.bookmarks.name.value == "whole run", "the new name on the server")
    page_b.get_by_role("button", name="Save name and note").click()
    page_a.get_by_role("button", name=f"0.0–{duration:.1f} s · whole run").wait_for()
    page_b.get_by_role("button", name="Delete the bookmark").click()
    _wait_for(lambda: tab_a.bookmarks.marks == (), "tab A without it")
    page_a.get_by_text("No bookmarks yet", exact=False).wait_for()
    assert json.loads(_cli("bookmarks", "--memory", str(memory_path), "--format", "json")) == []
    page_a.close()
    page_b.close()


def test_a_bookmark_from_the_cli_appears_and_clips_to_a_download(browser, app, memory_path):  # noqa: F811
    page, tab = _open(browser, app)
    _cli(
        "bookmarks",
        "add",
        "--memory",
        str(memory_path),
        "--from",
        "6",
        "--to",
        "7.5",
        "--name",
        "lift",
        "--by",
        "bo",
    )
    page.get_by_role("button", name="6.0–7.5 s · lift").click()  # the poll brought it
    _wait_for(lambda: tab.bookmarks.chosen is not None, "it chosen")
    row = page.locator("div.mantine-Flex-root", has=page.get_by_text("clip", exact=True)).first
    row.locator("input:not([type=hidden])").first.click()
    page.get_by_role("option", name="the chosen bookmark", exact=True).click()
    _wait_for(lambda: tab.bookmarks.clip_what.value == "the chosen bookmark", "clip the bookmark")
    started = time.time()
    with page.expect_download(timeout=300_000) as info:
        page.get_by_role("button", name="Render the clip (MP4)").click()
    download = info.value
    assert download.suggested_filename == f"bookmark-{tab.bookmarks.chosen}.mp4"
    data = Path(download.path()).read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 10_000
    assert tab.bookmarks.clip.total == 30  # 1.5 s at 20 frames a second
    page.get_by_text("30 frames, 1.5 s", exact=False).wait_for()
    assert time.time() - started < 300
    page.close()


def test_drag_a_bookmark_on_the_timeline_reload_find_it_and_open_its_link(browser, app):  # noqa: F811
    """Issue 18's done-when: a bookmark made by dragging on the timeline, found after a reload,
    its link opened in a new tab lands on its time with the same levels."""
    from test_app_timeline import _at, _lanes

    for b in app.bookmarks.memory.bookmarks():
        app.bookmarks.memory.remove_bookmark(b.id)
    app.bookmarks.refresh()
    page, tab = _open(browser, app)
    r = tab.replay
    for label, value in (("semantic E", 3), ("abstraction A", 1), ("specificity S", 3)):
        _set_number(page, label, value)
    _wait_for(lambda: tab.query()[3] == (3, 1, 3), "levels 3 1 3")
    _type(page, "bookmark name", "dragged span")
    _wait_for(lambda: tab.bookmarks.name.value == "dragged span", "the name on the server")
    _wait_for(lambda: _lanes(page) is not None, "the lanes chart")
    shown = _lanes(page)
    x_from, y = _at(shown, r.t_start + 10.0, 2)
    x_to, _ = _at(shown, r.t_start + 16.0, 2)
    page.mouse.move(x_from, y)
    page.mouse.down()
    page.mouse.move(x_to, y, steps=6)
    page.mouse.up()
    _wait_for(lambda: tab.timeline.selection is not None, "the selection")
    page.get_by_role("button", name="bookmark this range").click()
    _wait_for(lambda: len(tab.bookmarks.marks) == 1, "the dragged bookmark")
    (made,) = tab.bookmarks.marks
    assert made.name == "dragged span"
    assert made.t_from == pytest.approx(r.t_start + 10.0, abs=0.3)
    assert made.t_to == pytest.approx(r.t_start + 16.0, abs=0.3)

    # reload: the page is new, its bookmark is still there; choose it, copy its link
    before = set(app.sessions)
    page.reload()
    _wait_for(lambda: set(app.sessions) - before, "the reloaded tab's session")
    (cid,) = set(app.sessions) - before
    tab = app.sessions[cid]
    button = page.get_by_role(
        "button", name=f"{made.t_from - r.t_start:.1f}–{made.t_to - r.t_start:.1f} s · dragged span"
    )
    button.click()
    _wait_for(lambda: tab.bookmarks.chosen == made.id, "the bookmark chosen after the reload")
    for label, value in (("abstraction A", 1), ("specificity S", 3)):  # the reloaded page's own levels
        _set_number(page, label, value)
    _wait_for(lambda: tab.query()[3] == (3, 1, 3), "levels 3 1 3 again")
    page.get_by_role("button", name="Copy the bookmark's link").click()
    said = page.locator("p").filter(has_text="Copied the link of").first
    said.wait_for()
    url = said.inner_text().replace("\u2060", "").split(": ", 1)[1].strip()
    assert url.endswith(f"levels=3-1-3&bookmark={made.id}") and url.startswith("http://127.0.0.1:")

    # the link in a new tab: on the bookmark's time, with the same levels, the bookmark chosen
    before = set(app.sessions)
    other = browser.new_page(viewport={"width": 1400, "height": 900})
    other.goto(url)
    _wait_for(lambda: set(app.sessions) - before, "the new tab's session")
    (cid,) = set(app.sessions) - before
    opened = app.sessions[cid]
    _wait_for(lambda: opened.links.opened.is_set(), "the link applied")
    _wait_for(lambda: abs(opened.t - made.t_from) < 1e-3, "the new tab on the bookmark's time")
    assert opened.query()[3] == (3, 1, 3) and opened.bookmarks.chosen == made.id
    expected = made.t_from - r.t_start
    _wait_for(
        lambda: abs(float(_field(other, "time (s)").input_value() or "nan") - expected) < 0.02,
        "the new page's timeline at the bookmark",
    )
    _wait_for(lambda: float(_field(other, "abstraction A").input_value() or 0) == 1, "A = 1 in the page")
    assert other.evaluate("location.search").endswith(f"bookmark={made.id}")
    page.close()
    other.close()
