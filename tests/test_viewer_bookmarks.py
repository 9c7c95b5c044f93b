"""The page's bookmarks through the session object, over real websockets without a browser.

Tabs are ``app_clients.HeadlessClient``s; what a button does is called on the tab's
:class:`~review_app.viewer.bookmarks.BookmarksPanel`, as the button's handler does. Another
process is a second connection to the same memory file.
"""

from __future__ import annotations

import gc
import subprocess

import imageio_ffmpeg
import numpy as np
import pytest
import srt
from app_clients import close_tabs, open_tab, serve_demo, wait_for

from review_app.memory import Memory
from review_app.viewer.markup import md
from review_app.viewer.plots import LANES


@pytest.fixture(scope="module")
def app():
    running = serve_demo()
    yield running
    running.stop()


def _clear(app) -> None:
    hub = app.bookmarks
    for b in hub.memory.bookmarks():
        hub.memory.remove_bookmark(b.id)
    hub.refresh()


def _bookmark_row(session) -> tuple[np.ndarray, np.ndarray]:
    x, *rows = session.panels.lanes.data
    lane = [label for label, _, _ in LANES].index("bookmarks")
    return np.asarray(x), np.asarray(rows[lane], dtype=float)


def test_a_bookmark_made_in_one_tab_shows_in_every_tab_and_its_lane(app):
    _clear(app)
    (a, tab_a), (b, tab_b) = open_tab(app), open_tab(app)
    try:
        r = tab_a.replay
        panel = tab_a.bookmarks
        assert panel is not None and panel.marks == () and "No bookmarks yet" in panel.list_md.content
        tab_a.panels.range_slider.value = (4.0, 9.5)
        wait_for(lambda: tab_a.query()[:2] == (r.t_start + 4.0, r.t_start + 9.5), "the query range")
        panel.by.value = "ada"
        panel.name.value = "  the grasp  "
        panel.note.value = "slips?"
        made = panel.bookmark_range()
        assert made is not None and (made.name, made.note, made.by) == ("the grasp", "slips?", "ada")
        assert (made.t_from, made.t_to) == pytest.approx((r.t_start + 4.0, r.t_start + 9.5))
        assert panel.chosen == made.id and not panel.save.disabled
        # the other tab, at once (same process): its list, its lane
        other = tab_b.bookmarks
        assert other is not None and [m.id for m in other.marks] == [made.id]
        assert [button.label for button in other._buttons] == ["4.0–9.5 s · the grasp"]
        x, row = _bookmark_row(tab_b)
        inside = x[~np.isnan(row)]
        assert inside.min() == pytest.approx(made.t_from) and inside.max() == pytest.approx(made.t_to)
        # kept in the memory, as the command line sees it
        with Memory.open(app.bookmarks.memory.path, create=False) as mem:
            assert mem.bookmarks() == [made]

        # choosing it in the other tab seeks there and fills the fields
        other.go_to(made.id)
        wait_for(lambda: abs(tab_b.t - made.t_from) < 1e-6, "tab B at the bookmark")
        assert (other.name.value, other.note.value, other.chosen) == ("the grasp", "slips?", made.id)
        assert "**the grasp** · 4.00 s to 9.50 s · by ada" in other.chosen_md.content
        other.name.value = "grasp slips"
        assert other.save_chosen() is not None
        assert [m.name for m in panel.marks] == ["grasp slips"]
        assert other.delete_chosen() is not None
        assert panel.marks == () and panel.chosen is None and panel.save.disabled
        assert np.isnan(_bookmark_row(tab_a)[1]).all()
    finally:
        close_tabs(app, [a, b])


def test_bookmarks_another_process_makes_or_removes_reach_open_tabs(app):
    _clear(app)
    client, tab = open_tab(app)
    try:
        t0 = tab.replay.t_start
        with Memory.open(
            app.bookmarks.memory.path, create=False
        ) as elsewhere:  # e.g. review-app bookmarks add
            far = elsewhere.add_bookmark(
                app.bookmarks.episode_id, t_from=t0 + 1, t_to=t0 + 3, name="drive", by="bo"
            )
            wait_for(lambda: [m.id for m in tab.bookmarks.marks] == [far.id], "the poll to bring it", 30)
            elsewhere.remove_bookmark(far.id)
            wait_for(lambda: tab.bookmarks.marks == (), "the poll to take it away", 30)
    finally:
        close_tabs(app, [client])


def test_the_current_segment_is_bookmarked_and_names_are_escaped(app):
    _clear(app)
    client, tab = open_tab(app)
    try:
        panel = tab.bookmarks
        index = next(k for k, s in enumerate(tab.segments) if s.t_stop - s.t_start > 0.5)
        seg = tab.segments[index]
        tab.choose(index)
        made = panel.bookmark_segment()  # the name field is empty: named after the segment's text
        assert made is not None and (made.t_from, made.t_to) == pytest.approx((seg.t_start, seg.t_stop))
        assert made.name == seg.text[:80] or made.name.endswith("…")
        instant = next(k for k, s in enumerate(tab.segments) if s.t_stop == s.t_start)
        tab.choose(instant)
        panel.name.value = "<img src=x onerror=alert(1)> [link](http://x.y)"
        panel.note.value = "**bold** <script>alert(2)</script>"
        grasp = panel.bookmark_segment()
        assert grasp is not None and grasp.duration_s == pytest.approx(1.0)  # an instant: a second around it
        shown = panel.chosen_md.content
        assert md(grasp.name) in shown and md(grasp.note) in shown
        assert "<img" not in shown and "<script" not in shown and "](" not in shown
        # nothing under the playhead and nothing chosen: said, nothing made
        tab.chosen = tab.current = None
        assert panel.bookmark_segment() is None and "No segment here" in panel.status.content
        panel.name.value = " "
        tab.panels.range_slider.value = (2.0, 2.0)
        wait_for(lambda: tab.query()[0] == tab.query()[1], "an empty range")
        assert panel.bookmark_range() is None
        assert "Not bookmarked" in panel.status.content and "must be after its start" in panel.status.content
        assert len(panel.marks) == 2
    finally:
        close_tabs(app, [client])


def _frames(mp4: bytes, tmp_path) -> int:
    path = tmp_path / "clip.mp4"
    path.write_bytes(mp4)
    out = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-i", str(path), "-map", "0:v:0", "-f", "null", "-"],
        capture_output=True,
        text=True,
        check=True,
    ).stderr
    return int(out.rsplit("frame=", 1)[1].split()[0])


def test_the_clip_button_renders_the_chosen_bookmark_with_progress_and_offers_it(app, tmp_path):
    _clear(app)
    client, tab = open_tab(app)
    try:
        panel = tab.bookmarks
        t0 = tab.replay.t_start
        panel.clip_what.value = "the chosen bookmark"
        assert panel.start_clip() is None and "choose a bookmark" in panel.clip_md.content
        panel.name.value = "lift"
        tab.panels.range_slider.value = (6.0, 8.0)
        wait_for(lambda: tab.query()[:2] == (t0 + 6.0, t0 + 8.0), "the query range")
        made = panel.bookmark_range()
        assert made is not None
        worker = panel.start_clip()
        assert worker is not None and panel.clip_button.disabled and panel.clip_bar.visible
        worker.join(timeout=300)
        clip = panel.clip
        assert not clip.running and clip.filename == f"bookmark-{made.id}.mp4"
        assert clip.done == clip.total == 40  # 2 s at 20 frames a second
        assert panel.clip_bar.value == 100.0 and panel.download.visible and not panel.clip_button.disabled
        assert "40 frames, 2.0 s" in panel.clip_md.content
        assert _frames(clip.mp4, tmp_path) == 40
        cues = list(srt.parse(clip.srt.decode()))
        assert cues and all(0 <= c.start.total_seconds() <= 2.0 for c in cues)
    finally:
        close_tabs(app, [client])


def test_a_closed_tab_leaves_the_hub_and_the_hub_keeps_no_tab_alive(app):
    client, tab = open_tab(app)
    hub = app.bookmarks
    assert tab.bookmarks.changed in hub.listening()
    close_tabs(app, [client])
    assert tab.bookmarks.changed not in hub.listening()

    # a tab that left mid-build is never closed: the hub holds its panel only weakly
    class Panel:
        def changed(self, marks) -> None: ...

    panel = Panel()
    hub.subscribe(panel.changed)
    assert panel.changed in hub.listening()
    del panel
    gc.collect()
    assert all(not isinstance(f.__self__, Panel) for f in hub.listening())
