"""Links to a moment: the page's URL carries the time, the query range, the levels, the object filter
and a bookmark; opening such a link restores them.

The state is the URL's query, ``?t=12.30&from=0.00&to=33.40&levels=3-2-2&object=greencup&bookmark=5``
(times in seconds from the episode's start); viser serves its page at any query. (Not the
fragment: viser's page opens its websocket at the page's URL, and a URL with a fragment is
no websocket URL, so a page opened with one never connects.) Other query parameters (viser's
own, e.g. ``websocket``) are kept as they are.
The page bridge (:mod:`review_app.viewer.bridge`) sends the URL the page was opened with (a
``url`` event) and keeps the address bar on the tab's state (``url`` state, at most once a
second while the playhead moves). :func:`parse_query` reads a query leniently: what it
cannot use it says in words (shown on the page) and leaves as it was. "Copy link" copies the
tab's link, "Copy the bookmark's link" the chosen bookmark's (its start, the tab's levels).
"""

from __future__ import annotations

import math
import threading
import time
import urllib.parse
from dataclasses import dataclass
from typing import Any

import viser

from review_app.viewer.markup import md

__all__ = ["LINK_KEYS", "PageLink", "PageLinks", "link_query", "parse_query"]

#: The query parameters a link sets (any other is left as the page had it).
LINK_KEYS = ("t", "from", "to", "levels", "object", "bookmark")

#: The least time between two updates of the address bar while the state changes (seconds).
FOLLOW_S = 1.0
#: How long a page's link waits for its tab to be built before it is applied anyway (seconds).
BUILD_WAIT_S = 120.0
ALL_OBJECTS = "(all objects)"


@dataclass(frozen=True)
class PageLink:
    """A tab's state as a link carries it (times in seconds from the episode's start)."""

    t_s: float | None = None
    from_s: float | None = None
    to_s: float | None = None
    levels: tuple[int, int, int] | None = None
    object: str | None = None
    bookmark: int | None = None


def link_query(link: PageLink, *, keep: tuple[tuple[str, str], ...] = ()) -> str:
    """The URL query (with its ``?``) that carries ``link``, after the parameters to ``keep``."""
    fields: list[tuple[str, str]] = list(keep)
    if link.t_s is not None:
        fields.append(("t", f"{link.t_s:.3f}"))
    if link.from_s is not None and link.to_s is not None:
        fields += [("from", f"{link.from_s:.2f}"), ("to", f"{link.to_s:.2f}")]
    if link.levels is not None:
        fields.append(("levels", "-".join(str(v) for v in link.levels)))
    if link.object:
        fields.append(("object", link.object))
    if link.bookmark is not None:
        fields.append(("bookmark", str(link.bookmark)))
    return "?" + urllib.parse.urlencode(fields, quote_via=urllib.parse.quote)


def _seconds(text: str, name: str, duration_s: float, problems: list[str]) -> float | None:
    try:
        value = float(text)
    except ValueError:
        problems.append(f"{name}={text!r} is not a number of seconds")
        return None
    if not math.isfinite(value):
        problems.append(f"{name}={text!r} is not a finite number of seconds")
        return None
    if not -1e-6 <= value <= duration_s + 1e-6:
        problems.append(
            f"{name}={text} is outside the episode (0 to {duration_s:.2f} s); the nearest end is used"
        )
    return min(max(value, 0.0), duration_s)


def parse_query(query: str, *, duration_s: float, objects: tuple[str, ...]) -> tuple[PageLink, list[str]]:
    """The state a URL query carries, and what in it could not be used (in words).

    Unknown fields, times that are not numbers, levels outside 1..3, an object the episode
    does not have and a range whose end is before its start are left out, each said.
    """
    problems: list[str] = []
    pairs = urllib.parse.parse_qsl(query.lstrip("?"), keep_blank_values=True)
    got: dict[str, Any] = {}
    for key, value in pairs:
        if key in ("t", "from", "to"):
            got[key] = _seconds(value, key, duration_s, problems)
        elif key == "levels":
            parts = value.replace(",", "-").split("-")
            if len(parts) == 3 and all(p.strip() in ("1", "2", "3") for p in parts):
                got["levels"] = tuple(int(p) for p in parts)
            else:
                problems.append(f"levels={value!r} is not three levels 1 to 3 (E-A-S, e.g. 3-2-2)")
        elif key == "object":
            if value in objects:
                got["object"] = value
            else:
                shown = ", ".join(objects) or "none"
                problems.append(f"object={value!r} is not an object of this episode (its objects: {shown})")
        elif key == "bookmark":
            try:
                got["bookmark"] = int(value)
            except ValueError:
                problems.append(f"bookmark={value!r} is not a bookmark id (a whole number)")
    t_from, t_to = got.get("from"), got.get("to")
    if (t_from is None) != (t_to is None):
        problems.append("a query range needs both from and to")
        t_from = t_to = None
    elif t_from is not None and t_to is not None and t_to < t_from:
        problems.append(f"the query range ends ({t_to:.2f} s) before it starts ({t_from:.2f} s)")
        t_from = t_to = None
    link = PageLink(
        t_s=got.get("t"),
        from_s=t_from,
        to_s=t_to,
        levels=got.get("levels"),
        object=got.get("object"),
        bookmark=got.get("bookmark"),
    )
    return link, problems


class PageLinks:
    """A tab's link: restored from the URL it was opened with, kept in its address bar, copied on request.

    ``session`` is the tab (:class:`~review_app.viewer.session.Session`): its bridge, replay,
    panels, query, playhead and Bookmarks folder.
    """

    def __init__(self, session: Any) -> None:
        self.session = session
        self.bridge = session.bridge
        #: The page's path, from its ``url`` event, and the query parameters it had that are not a link's.
        self.path = "/"
        self.keep: tuple[tuple[str, str], ...] = ()
        #: Set once the page's own link has been applied (the address bar follows the tab after that).
        self.opened = threading.Event()
        #: What the last opened link could not use, in words.
        self.problems: list[str] = []
        self._pushed_at = 0.0
        self._timer: threading.Timer | None = None
        self._timer_lock = threading.Lock()
        #: The page's origin (scheme, host, port) when the page says it; else the server's address is used.
        self.origin = ""
        gui = session.client.gui
        with gui.add_folder("Link", expand_by_default=False):
            self.copy_button = gui.add_button("Copy link", icon=viser.Icon.LINK)
            self.link_md = gui.add_markdown("")
        self.copy_button.on_click(lambda _: self.copy())
        self.bridge.on("url", self._url_event)

    # ---------------------------------------------------------------- the link
    def current(self, *, bookmark: Any = None) -> PageLink:
        """The tab's state as a link (``bookmark``: that bookmark's, at its start)."""
        s = self.session
        t0 = s.replay.t_start
        t_from, t_to, objects, levels = s.query()
        return PageLink(
            t_s=(bookmark.t_from if bookmark is not None else s.t) - t0,
            from_s=t_from - t0,
            to_s=t_to - t0,
            levels=levels,
            object=objects[0] if objects else None,
            bookmark=None if bookmark is None else bookmark.id,
        )

    def url(self, link: PageLink | None = None) -> str:
        """An absolute URL of ``link`` (default: the tab's), on the server as the page reached it."""
        server = self.session.app.server
        host = self.origin or f"http://{server.get_host()}:{server.get_port()}"
        return host + self.path + link_query(link or self.current(), keep=self.keep)

    def copy(self, link: PageLink | None = None) -> str:
        """Copy the tab's link (or ``link``) to the page's clipboard and show it; the URL."""
        url = self.url(link)
        self.bridge.copy(url)
        self.link_md.content = f"Copied: `{url.replace('`', '%60')}`"
        return url

    def follow(self, *, force: bool = False) -> None:
        """Keep the address bar on the tab's state (at most once a second unless ``force``)."""
        s = self.session
        if not self.opened.is_set() or s.closed or s.app.departed(s.client.client_id):
            return
        now = time.monotonic()
        if not force and now - self._pushed_at < FOLLOW_S:
            with self._timer_lock:  # the last change shows too: push once the second is up
                if self._timer is None:
                    self._timer = threading.Timer(FOLLOW_S - (now - self._pushed_at) + 0.01, self._trailing)
                    self._timer.daemon = True
                    self._timer.start()
            return
        self._pushed_at = now
        bookmarks = getattr(self.session, "bookmarks", None)
        chosen = (
            None if bookmarks is None or bookmarks.chosen is None else bookmarks.hub.get(bookmarks.chosen)
        )
        link = self.current()
        if chosen is not None:
            link = PageLink(link.t_s, link.from_s, link.to_s, link.levels, link.object, chosen.id)
        self.bridge.push(url=self.path + link_query(link, keep=self.keep))

    def _trailing(self) -> None:
        with self._timer_lock:
            self._timer = None
        self.follow(force=True)

    # ------------------------------------------------------------------ opening
    def _url_event(self, event: dict) -> None:
        """The page has loaded: restore what its URL says once the tab is built (on a worker thread)."""
        threading.Thread(
            target=self._open_when_built, args=(event,), name="review-app-link", daemon=True
        ).start()

    def _open_when_built(self, event: dict) -> None:
        s = self.session
        deadline = time.monotonic() + BUILD_WAIT_S
        while s.app.sessions.get(s.client.client_id) is not s and time.monotonic() < deadline:
            if s.closed:
                return
            time.sleep(0.05)
        self.open(event)

    def open(self, event: dict) -> list[str]:
        """Apply the link of a ``url`` event (``path``, ``search``, ``hash``); what it could not use."""
        self.path = str(event.get("path") or "/")
        search = str(event.get("search") or "")
        pairs = urllib.parse.parse_qsl(search.lstrip("?"), keep_blank_values=True)
        self.keep = tuple((k, v) for k, v in pairs if k not in LINK_KEYS)
        origin = event.get("origin")
        if isinstance(origin, str) and origin.startswith(("http://", "https://")):
            self.origin = origin
        s = self.session
        r = s.replay
        objects = tuple(o for o in s.panels.object_dropdown.options if o != ALL_OBJECTS)
        link, problems = parse_query(search, duration_s=r.t_stop - r.t_start, objects=objects)
        bookmarks = getattr(s, "bookmarks", None)
        chosen = None
        if link.bookmark is not None:
            chosen = None if bookmarks is None else bookmarks.hub.get(link.bookmark)
            if chosen is None:
                known = (
                    ", ".join(f"{b.id} {b.name!r}" for b in (bookmarks.marks if bookmarks else ())) or "none"
                )
                problems.append(
                    f"bookmark {link.bookmark} is not a bookmark of this episode (its bookmarks: {known})"
                )
        self.apply(link)
        if chosen is not None and bookmarks is not None:
            bookmarks.go_to(chosen.id)
            if link.t_s is not None and abs(link.t_s - (chosen.t_from - r.t_start)) > 0.0006:  # (to its ms)
                s.request_seek(r.t_start + link.t_s)
        self.problems = problems
        if problems:
            s.client.add_notification("Part of the link was not used", "; ".join(problems), color="yellow")
            self.link_md.content = "**" + md("Part of the link was not used: " + "; ".join(problems)) + "**"
        self.opened.set()
        self.follow(force=True)
        return problems

    def apply(self, link: PageLink) -> None:
        """Set the query range, object filter and levels the link gives (one narration), then seek."""
        s = self.session
        p, r = s.panels, s.replay
        if link.from_s is not None or link.object is not None or link.levels is not None:
            s._setting_levels = True  # the sliders below narrate once, at the end
            try:
                if link.from_s is not None and link.to_s is not None:
                    p.range_slider.value = (round(link.from_s, 2), round(link.to_s, 2))
                if link.object is not None:
                    p.object_dropdown.value = link.object
                if link.levels is not None:
                    for slider, value in zip((p.e_slider, p.a_slider, p.s_slider), link.levels, strict=True):
                        slider.value = value
            finally:
                s._setting_levels = False
            s._query_changed()
        if link.t_s is not None:
            s.chosen = None
            s.request_seek(r.t_start + link.t_s)
