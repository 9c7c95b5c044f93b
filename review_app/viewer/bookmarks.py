"""The page's bookmarks: every reviewer's named spans of the episode, kept in the memory, and clips.

:class:`BookmarkHub` is the app's (one per episode, shared by every tab): it adds, edits and
removes bookmarks in the memory and tells every tab when they change, also when another
process (another ``serve`` of the same memory, the command line) changed them: it polls the
memory's :meth:`~review_app.memory.Memory.bookmarks_version`. :class:`BookmarksPanel` is a
tab's: the list (a button per bookmark: seek to it and choose it), the reviewer's name, the
bookmark's name and note, "bookmark the query range" and "bookmark the current segment",
save and delete, and a clip of the query range or the chosen bookmark to MP4, rendered by
:func:`review_app.share.render_clip` on a worker thread with its progress shown, then offered
for download. Names and notes reach markdown through :func:`~review_app.viewer.markup.md`.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import functools
import shutil
import tempfile
import threading
import time
import weakref
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import viser

from review_app.errors import ReviewAppError
from review_app.memory import Bookmark, Memory, reviewer_name
from review_app.viewer.markup import md

if TYPE_CHECKING:
    from review_app.episode import Episode

__all__ = ["BookmarkHub", "BookmarksPanel", "attach_bookmarks", "lanes_data"]

#: How often the hub looks for bookmarks other processes changed (seconds).
POLL_S = 1.0
#: The most bookmarks a tab lists as buttons (the lane shows every one).
MAX_LISTED = 60
#: An instant (a grasp) bookmarked as a segment: this span around it (seconds).
INSTANT_SPAN_S = 1.0
CLIP_WHAT = ("the query range", "the chosen bookmark")

Listener = Callable[[tuple[Bookmark, ...]], None]


class Session(Protocol):
    """What the panel uses of its tab (:class:`~review_app.viewer.session.Session`)."""

    app: Any
    client: viser.ClientHandle
    replay: Any
    panels: Any
    closed: bool
    chosen: int | None
    current: int | None
    segments: tuple
    _narrated: Any

    def query(self) -> tuple[float, float, tuple[str, ...], tuple[int, int, int]]: ...

    def request_seek(
        self, t: float | None = None, *, delta: float = 0.0, from_slider: bool = False
    ) -> None: ...


class BookmarkHub:
    """The bookmarks of one episode in one memory, shared by every tab of the app.

    Args:
        memory: the memory they live in (the app's own, also used for narration).
        episode_id: the episode the app shows.
        load_episode: the whole episode, read when a clip is first asked for.
        poll_s: how often to look for changes made elsewhere (0: never, only on :meth:`refresh`).
    """

    def __init__(
        self, memory: Memory, episode_id: str, *, load_episode: Callable[[], Episode], poll_s: float = POLL_S
    ) -> None:
        self.memory = memory
        self.episode_id = episode_id
        self._load_episode = load_episode
        self._episode: Episode | None = None
        self._poll_s = poll_s
        self._lock = threading.RLock()
        self._episode_lock = threading.Lock()
        self._refresh_lock = threading.RLock()
        #: The tabs' panels' ``changed`` methods, held weakly: a tab that left while its page was
        #: being built (and so was never closed) is not kept alive by the hub.
        self._listeners: list[weakref.WeakMethod] = []
        self._version: tuple[int, int, float] | None = None
        self.marks: tuple[Bookmark, ...] = ()
        self._stop = threading.Event()
        self.refresh()

    def start(self) -> None:
        if self._poll_s > 0:
            threading.Thread(target=self._poll, name="review-app-bookmarks", daemon=True).start()

    def stop(self) -> None:
        self._stop.set()
        with self._lock:
            self._listeners.clear()

    def _poll(self) -> None:
        while not self._stop.wait(self._poll_s):
            with contextlib.suppress(ReviewAppError):  # a busy memory: look again next time
                self.refresh()

    # -------------------------------------------------------------- listening
    def subscribe(self, listener: Listener) -> None:
        """Call ``listener`` (a bound method, held weakly) with the bookmarks after every change."""
        with self._lock:
            self._listeners.append(weakref.WeakMethod(listener))

    def unsubscribe(self, listener: Listener) -> None:
        with self._lock:
            self._listeners = [ref for ref in self._listeners if ref() not in (None, listener)]

    def listening(self) -> list[Listener]:
        """The listeners still alive."""
        with self._lock:
            return [f for f in (ref() for ref in self._listeners) if f is not None]

    def refresh(self) -> bool:
        """Read the bookmarks again if they changed; tell every tab. Whether they had changed.

        One refresh at a time, its tabs told before the next starts: when :meth:`add` returns,
        every tab has been told, also if the poll saw the change first.
        """
        with self._refresh_lock:
            with self._lock:
                version = self.memory.bookmarks_version()
                if version == self._version:
                    return False
                self._version = version
                self.marks = tuple(self.memory.bookmarks(episode_id=self.episode_id))
                marks = self.marks
            for listener in self.listening():
                listener(marks)
            return True

    # ---------------------------------------------------------------- writing
    def add(self, *, t_from: float, t_to: float, name: str, note: str, by: str) -> Bookmark:
        made = self.memory.add_bookmark(
            self.episode_id, t_from=t_from, t_to=t_to, name=name, note=note, by=by
        )
        self.refresh()
        return made

    def update(self, bookmark_id: int, *, name: str, note: str) -> Bookmark:
        changed = self.memory.update_bookmark(bookmark_id, name=name, note=note)
        self.refresh()
        return changed

    def remove(self, bookmark_id: int) -> Bookmark:
        removed = self.memory.remove_bookmark(bookmark_id)
        self.refresh()
        return removed

    def get(self, bookmark_id: int) -> Bookmark | None:
        return next((b for b in self.marks if b.id == bookmark_id), None)

    def episode(self) -> Episode:
        """The whole episode, for clips (read once)."""
        with self._episode_lock:
            if self._episode is None:
                self._episode = self._load_episode()
            return self._episode


def lanes_data(session: Session) -> tuple[Any, ...]:
    """The lanes chart's data for a tab: its narration's segment starts and the episode's bookmarks."""
    r, p = session.replay, session.panels
    panel: BookmarksPanel | None = getattr(session, "bookmarks", None)
    spans = [(b.t_from, b.t_to) for b in panel.marks] if panel is not None else []
    return p.lanes_data.data(session._narrated.starts, r.t_start, r.t_stop, bookmarks=spans)


def _clicked(action: Callable[[], object]) -> Callable[[Any], None]:
    """A click handler that does ``action`` (what it returns is for tests)."""

    def handler(_event: Any) -> None:
        action()

    return handler


@dataclass
class ClipState:
    """A tab's clip in the making (one at a time)."""

    running: bool = False
    done: int = 0
    total: int = 0
    #: The last clip's name and bytes (MP4, SubRip), once made.
    filename: str = ""
    mp4: bytes = b""
    srt: bytes = b""


class BookmarksPanel:
    """A tab's Bookmarks folder, wired to the app's :class:`BookmarkHub`."""

    def __init__(self, session: Session, hub: BookmarkHub) -> None:
        self.session = session
        self.hub = hub
        self.marks: tuple[Bookmark, ...] = ()
        #: The bookmark chosen in the list (its id), which save, delete and clip act on.
        self.chosen: int | None = None
        self.clip = ClipState()
        self._buttons: list[viser.GuiButtonHandle] = []
        self._lock = threading.RLock()
        gui = session.client.gui
        with gui.add_folder("Bookmarks") as self.folder:
            self.by = gui.add_text(
                "your name", reviewer_name(), hint="who makes the bookmarks (as each shows)"
            )
            self.name = gui.add_text("bookmark name", "", hint="a few words: what happens in the span")
            self.note = gui.add_text("note", "", multiline=True, hint="a longer note (optional)")
            self.add_range = gui.add_button("Bookmark the query range", icon=viser.Icon.BOOKMARK)
            self.add_segment = gui.add_button("Bookmark the current segment", icon=viser.Icon.BOOKMARK)
            self.status = gui.add_markdown("")
            self.list_md = gui.add_markdown("")
            self.list_folder = gui.add_folder("go to a bookmark", expand_by_default=True)
            self.chosen_md = gui.add_markdown("_Choose a bookmark in the list to edit, delete or clip it._")
            self.save = gui.add_button("Save name and note", icon=viser.Icon.DEVICE_FLOPPY, disabled=True)
            self.copy_link = gui.add_button("Copy the bookmark's link", icon=viser.Icon.LINK, disabled=True)
            self.delete = gui.add_button(
                "Delete the bookmark", icon=viser.Icon.TRASH, color="red", disabled=True
            )
            self.clip_what = gui.add_dropdown("clip", CLIP_WHAT, initial_value=CLIP_WHAT[0])
            self.clip_button = gui.add_button("Render the clip (MP4)", icon=viser.Icon.MOVIE)
            self.clip_bar = gui.add_progress_bar(0.0, visible=False)
            self.clip_md = gui.add_markdown("")
            self.download = gui.add_button("Download the clip", icon=viser.Icon.DOWNLOAD, visible=False)
        self.add_range.on_click(_clicked(self.bookmark_range))
        self.add_segment.on_click(_clicked(self.bookmark_segment))
        self.save.on_click(_clicked(self.save_chosen))
        self.delete.on_click(_clicked(self.delete_chosen))
        self.copy_link.on_click(_clicked(self.copy_chosen_link))
        self.clip_button.on_click(_clicked(self.start_clip))
        self.download.on_click(_clicked(self.send_clip))
        hub.subscribe(self.changed)
        self.changed(hub.marks, lanes=False)  # the session draws the lanes when it narrates

    def close(self) -> None:
        self.hub.unsubscribe(self.changed)

    # ------------------------------------------------------------------ list
    def changed(self, marks: tuple[Bookmark, ...], *, lanes: bool = True) -> None:
        """Show ``marks`` (the hub's, after any change): the list, the lane, the chosen one."""
        s = self.session
        if s.closed:
            return
        with self._lock, s.client.atomic():
            self.marks = marks
            if self.chosen is not None and self.hub.get(self.chosen) is None:
                self._choose(None)  # deleted, here or elsewhere
            elif self.chosen is not None:
                self._show_chosen()
            for button in self._buttons:
                button.remove()
            self._buttons = []
            with self.list_folder:
                for b in marks[:MAX_LISTED]:
                    button = s.client.gui.add_button(self._label(b), icon=viser.Icon.PLAYER_TRACK_NEXT)
                    button.on_click(_clicked(functools.partial(self.go_to, b.id)))
                    self._buttons.append(button)
            self.list_md.content = self._list_markdown()
        if lanes:
            timeline = getattr(s, "timeline", None)
            if timeline is not None:
                timeline.redraw()  # the one writer of the lanes chart, where the tab has one
            else:
                s.panels.lanes.data = lanes_data(s)

    def _label(self, b: Bookmark) -> str:
        """A bookmark's button (plain text: viser shows labels as text)."""
        t0 = self.session.replay.t_start
        return f"{b.t_from - t0:.1f}–{b.t_to - t0:.1f} s · {b.name}"

    def _list_markdown(self) -> str:
        if not self.marks:
            return "_No bookmarks yet: name the query range or the current segment and bookmark it._"
        more = len(self.marks) - MAX_LISTED
        tail = f"\n\n_and {more} more (on the lane above the plots)_" if more > 0 else ""
        return f"{len(self.marks)} bookmark{'s' if len(self.marks) != 1 else ''} of this episode{tail}"

    def go_to(self, bookmark_id: int) -> None:
        """Seek to a bookmark's start and choose it (its name and note fill the fields)."""
        b = self.hub.get(bookmark_id)
        if b is None:
            return
        with self._lock:
            self._choose(b.id)
            self.name.value = b.name  # type: ignore[misc]  # viser's handles do set values at run time
            self.note.value = b.note  # type: ignore[misc]
        self.session.chosen = None
        self.session.request_seek(b.t_from)

    def _choose(self, bookmark_id: int | None) -> None:
        self.chosen = bookmark_id
        self.save.disabled = self.delete.disabled = self.copy_link.disabled = bookmark_id is None
        self._show_chosen()

    def _show_chosen(self) -> None:
        b = None if self.chosen is None else self.hub.get(self.chosen)
        if b is None:
            self.chosen_md.content = "_Choose a bookmark in the list to edit, delete or clip it._"
            return
        t0 = self.session.replay.t_start
        made = dt.datetime.fromtimestamp(b.made_at).strftime("%Y-%m-%d %H:%M")
        lines = [
            f"**{md(b.name)}** · {b.t_from - t0:.2f} s to {b.t_to - t0:.2f} s · by {md(b.by)}, {md(made)}",
        ]
        if b.note:
            lines += ["", md(b.note)]
        self.chosen_md.content = "\n".join(lines)

    # ---------------------------------------------------------------- making
    def _say(self, text: str, *, error: bool = False) -> None:
        self.status.content = f"**{md(text)}**" if error else md(text)

    def _make(self, t_from: float, t_to: float, default_name: str) -> Bookmark | None:
        name = self.name.value.strip() or default_name
        try:
            made = self.hub.add(t_from=t_from, t_to=t_to, name=name, note=self.note.value, by=self.by.value)
        except ReviewAppError as exc:
            self._say(f"Not bookmarked: {exc}", error=True)
            return None
        t0 = self.session.replay.t_start
        self._say(f"Bookmarked {made.name!r}, {made.t_from - t0:.2f} s to {made.t_to - t0:.2f} s.")
        with self._lock:
            self._choose(made.id)
        return made

    def tab_built(self) -> None:
        """The tab is built: offer "bookmark this range" on its timeline's selection, where it has one."""
        timeline = getattr(self.session, "timeline", None)
        if timeline is not None:
            timeline.add_selection_action("bookmark this range", self.bookmark_span)

    def bookmark_span(self, t_from: float, t_to: float) -> Bookmark | None:
        """Bookmark a span (a drag on the timeline), named from the name field, else after the span."""
        t0 = self.session.replay.t_start
        return self._make(t_from, t_to, f"{t_from - t0:.1f} to {t_to - t0:.1f} s")

    def copy_chosen_link(self) -> str | None:
        """Copy the chosen bookmark's link (its start, this tab's levels and filter); the URL."""
        b = None if self.chosen is None else self.hub.get(self.chosen)
        links = getattr(self.session, "links", None)
        if b is None or links is None:
            return None
        url: str = links.copy(links.current(bookmark=b))
        self._say(f"Copied the link of {b.name!r}: {url}")
        return url

    def bookmark_range(self) -> Bookmark | None:
        """Bookmark the query's from/to range (named from the name field, else after the range)."""
        t_from, t_to, _objects, _levels = self.session.query()
        t0 = self.session.replay.t_start
        return self._make(t_from, t_to, f"{t_from - t0:.1f} to {t_to - t0:.1f} s")

    def bookmark_segment(self) -> Bookmark | None:
        """Bookmark the chosen segment, else the one under the playhead (an instant: a second around it)."""
        s = self.session
        index = s.chosen if s.chosen is not None else s.current
        if index is None or index >= len(s.segments):
            self._say(
                "No segment here: choose one in the narration, or move the playhead onto one.", error=True
            )
            return None
        seg = s.segments[index]
        t_from, t_to = float(seg.t_start), float(seg.t_stop)
        r = s.replay
        if t_to - t_from < INSTANT_SPAN_S / 10:
            t_from = max(r.t_start, t_from - INSTANT_SPAN_S / 2)
            t_to = min(r.t_stop, t_from + INSTANT_SPAN_S)
        text = " ".join(seg.text.split())
        return self._make(t_from, t_to, text if len(text) <= 80 else text[:79] + "…")

    def save_chosen(self) -> Bookmark | None:
        """Give the chosen bookmark the name and note in the fields."""
        if self.chosen is None:
            return None
        try:
            changed = self.hub.update(self.chosen, name=self.name.value, note=self.note.value)
        except ReviewAppError as exc:
            self._say(f"Not saved: {exc}", error=True)
            return None
        self._say(f"Saved {changed.name!r}.")
        return changed

    def delete_chosen(self) -> Bookmark | None:
        if self.chosen is None:
            return None
        try:
            removed = self.hub.remove(self.chosen)
        except ReviewAppError as exc:
            self._say(f"Not deleted: {exc}", error=True)
            return None
        with self._lock:
            self._choose(None)
            self.name.value = ""  # type: ignore[misc]
            self.note.value = ""  # type: ignore[misc]
        self._say(f"Deleted {removed.name!r}.")
        return removed

    # ------------------------------------------------------------------ clip
    def clip_span(self) -> tuple[float, float, str]:
        """What the clip shows: the query range or the chosen bookmark (from, to, a file name)."""
        s = self.session
        if self.clip_what.value == CLIP_WHAT[1]:
            b = None if self.chosen is None else self.hub.get(self.chosen)
            if b is None:
                raise ReviewAppError("choose a bookmark in the list first, or clip the query range")
            return b.t_from, b.t_to, f"bookmark-{b.id}"
        t_from, t_to, _objects, _levels = s.query()
        t0 = s.replay.t_start
        return t_from, t_to, f"clip-{t_from - t0:.1f}-{t_to - t0:.1f}s"

    def start_clip(self) -> threading.Thread | None:
        """Render the clip on a worker thread; the returned thread ends when it is made (or failed)."""
        with self._lock:
            if self.clip.running:
                return None
            try:
                t_from, t_to, stem = self.clip_span()
            except ReviewAppError as exc:
                self.clip_md.content = f"**{md(exc)}**"
                return None
            self.clip = ClipState(running=True)
            self.clip_button.disabled = True
            self.download.visible = False
            self.clip_bar.value = 0.0  # type: ignore[misc]
            self.clip_bar.visible = True
            self.clip_md.content = "_reading the episode…_"
        _e, _a, _s = self.session.query()[3]
        worker = threading.Thread(
            target=self._render, args=(t_from, t_to, stem, (_e, _a, _s)), name="review-app-clip", daemon=True
        )
        worker.start()
        return worker

    def _progress(self, done: int, total: int) -> None:
        self.clip.done, self.clip.total = done, total
        if self.session.closed or (done % 5 and done != total):
            return
        self.clip_bar.value = round(100.0 * done / max(total, 1), 1)  # type: ignore[misc]
        self.clip_md.content = f"_rendering frame {done} of {total}…_"

    def _render(self, t_from: float, t_to: float, stem: str, levels: tuple[int, int, int]) -> None:
        from review_app.narrate import Levels
        from review_app.share import episode_segments, levels_text, render_clip

        s, hub = self.session, self.hub
        folder = Path(tempfile.mkdtemp(prefix="review-app-clip-"))
        started = time.perf_counter()
        try:
            episode = hub.episode()
            segments = episode_segments(hub.memory, hub.episode_id, Levels(*levels), t_from=t_from, t_to=t_to)
            report = render_clip(
                folder / f"{stem}.mp4",
                episode=episode,
                robot=s.replay.robot,
                kitchen=s.app.kitchen,
                segments=segments,
                t_from=t_from,
                t_to=t_to,
                title=f"{s.app.title} · {levels_text(Levels(*levels))}",
                progress=self._progress,
            )
            mp4, srt = report.path.read_bytes(), report.srt_path.read_bytes()
        except (ReviewAppError, OSError) as exc:
            self.clip = ClipState()
            if not s.closed:
                self.clip_md.content = f"**Clip failed: {md(exc)}**"
                self.clip_bar.visible = False
                self.clip_button.disabled = False
            return
        finally:
            shutil.rmtree(folder, ignore_errors=True)
        self.clip = ClipState(
            done=report.n_frames, total=report.n_frames, filename=f"{stem}.mp4", mp4=mp4, srt=srt
        )
        if s.closed:
            return
        self.clip_bar.value = 100.0  # type: ignore[misc]
        self.clip_md.content = (  # (our own words and numbers: no log string in it)
            f"`{stem}.mp4`: {report.n_frames} frames, {report.duration_s:.1f} s, {len(report.cues)} subtitles, "
            f"made in {time.perf_counter() - started:.1f} s"
        )
        self.clip_button.disabled = False
        self.download.visible = True
        self.send_clip()

    def send_clip(self) -> None:
        """Offer the last clip (and its .srt) for download."""
        clip = self.clip
        if not clip.mp4 or self.session.closed:
            return
        client = self.session.client
        client.send_file_download(clip.filename, clip.mp4, save_immediately=True)
        client.send_file_download(
            clip.filename.removesuffix(".mp4") + ".srt", clip.srt, save_immediately=True
        )


def attach_bookmarks(session: Session) -> BookmarksPanel | None:
    """The tab's Bookmarks folder, when the app keeps bookmarks (it has a :class:`BookmarkHub`)."""
    hub: BookmarkHub | None = getattr(session.app, "bookmarks", None)
    return None if hub is None else BookmarksPanel(session, hub)
