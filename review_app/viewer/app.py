"""The 3D review app's server: one viser server, one episode, one :class:`Session` per browser tab.

The kitchen is drawn once for everyone (``server.scene``). Each tab gets its own robot,
objects, highlights and GUI in ``client.scene``/``client.gui``
(:mod:`review_app.viewer.session`), so one reviewer's scrubbing never moves another's
robot. What every tab shows alike (the replay, recent narrations) is held here once.
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import socket
import threading
import time
import warnings
from collections import OrderedDict
from dataclasses import dataclass, field

import viser

from review_app.errors import ReviewAppError
from review_app.viewer.bookmarks import BookmarkHub
from review_app.viewer.markup import md
from review_app.viewer.narrated import Narrated
from review_app.viewer.narration_bridge import NarrationSource
from review_app.viewer.playback import run_frames
from review_app.viewer.replay import Replay
from review_app.viewer.scene import NO_MAP, draw_kitchen, draw_paths
from review_app.viewer.session import Session
from review_app.world import Kitchen

__all__ = [
    "ReviewApp",
    "check_port",
    "start_app",
    "start_error_page",
]

#: Narrations kept for reuse by every tab (the default query is the same for all).
NARRATION_CACHE = 16
#: Seconds after a tab is built before the other levels of its query are narrated ahead
#: (the page's first frame and first narration come first).
NARRATE_AHEAD_AFTER_S = 2.0


def check_port(host: str, port: int) -> None:
    """Raise a clear error when ``host:port`` is taken, suggesting a free port."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((host, port))
            return
        except OSError:
            pass
    suggestion = None
    for candidate in range(port + 1, port + 50):
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            with contextlib.suppress(OSError):
                probe.bind((host, candidate))
                suggestion = candidate
                break
    hint = f"; try --port {suggestion}" if suggestion else ""
    raise ReviewAppError(f"port {port} on {host} is already in use{hint}")


def start_app(
    replay: Replay,
    kitchen: Kitchen,
    *,
    narration: NarrationSource,
    title: str,
    timezone: str = "UTC",
    host: str = "127.0.0.1",
    port: int = 8080,
    warnings: tuple[str, ...] = (),
    bookmarks: BookmarkHub | None = None,
) -> ReviewApp:
    """Check the port, start a viser server and the review app on it; ``warnings`` are shown on the page.

    ``bookmarks``: the episode's bookmarks in its memory (each tab then has a Bookmarks folder).
    """
    check_port(host, port)
    server = viser.ViserServer(host=host, port=port, verbose=False)
    app = ReviewApp(
        server=server,
        replay=replay,
        kitchen=kitchen,
        narration=narration,
        title=title,
        timezone=timezone,
        warnings=warnings,
        bookmarks=bookmarks,
    )
    app.start()
    return app


def start_error_page(host: str, port: int, title: str, message: str) -> viser.ViserServer:
    """Serve a page that shows why the episode could not be opened."""
    server = viser.ViserServer(host=host, port=port, verbose=False)
    server.gui.configure_theme(titlebar_content=None, control_width="large")
    server.gui.add_markdown(f"## Cannot open the episode\n\n**{md(title)}**\n\n{md(message)}")
    return server


def _give_back_freed_memory() -> None:
    """Collect cycles, then hand freed heap pages back to the OS (glibc; a no-op elsewhere)."""
    gc.collect()
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None).malloc_trim(0)


@dataclass
class ReviewApp:
    """The server side: one episode, its replay data, and the sessions.

    What every tab shows alike is held once here and shared read-only: the
    replay (episode arrays, paths, speeds) and the narrations of recent
    queries. A tab's own state lives in its :class:`Session`, which is
    closed and dropped when the tab disconnects, also when it leaves while
    its session is still being built.
    """

    server: viser.ViserServer
    replay: Replay
    kitchen: Kitchen
    narration: NarrationSource
    title: str
    timezone: str = "UTC"
    #: What the page says above every tab's panels (meshes stood in for, no map, hands not computed).
    warnings: tuple[str, ...] = ()
    #: The episode's bookmarks, shared by every tab (None: the page shows no Bookmarks folder).
    bookmarks: BookmarkHub | None = None
    sessions: dict[int, Session] = field(default_factory=dict)
    _stop: threading.Event = field(default_factory=threading.Event)
    _sessions_lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    _narrated: OrderedDict[tuple, Narrated] = field(default_factory=OrderedDict, repr=False)
    _narrate_lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    _narrating_lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    #: Queries whose levels are being (or have been) narrated ahead.
    _ahead: set[tuple] = field(default_factory=set, repr=False)
    _collect_timer: threading.Timer | None = field(default=None, repr=False)

    def start(self) -> None:
        """Draw the shared scene, accept clients, and run playback."""
        self.server.gui.configure_theme(titlebar_content=None, control_width="large")
        # Shadows cost the browser most of its frame time in software rendering; the
        # kitchen reads fine without them.
        self.server.scene.configure_default_lights(cast_shadow=False)
        # The image-based light (viser's default HDRI) costs a software-rendered frame three to
        # four times as much as the direct lights (0.9 s against 0.25 s on a loaded 2-core
        # machine), and every frame holds up the page's other updates: a hemisphere light
        # stands in for it.
        self.server.scene.configure_environment_map(None)
        self.server.scene.add_light_hemisphere(
            "/lights/sky", sky_color=(255, 255, 255), ground_color=(150, 140, 130), intensity=1.4
        )
        draw_kitchen(self.server.scene, self.kitchen)
        x0, y0, x1, y1 = self.kitchen.floor
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        span = max(x1 - x0, y1 - y0)
        self.server.initial_camera.position = (cx - 0.15 * span, y0 - 0.25 * span, 0.6 * span)
        self.server.initial_camera.look_at = (cx, cy + 0.05 * span, 0.3)
        self.server.initial_camera.up = (0.0, 0.0, 1.0)
        draw_paths(self.server.scene, self.replay, tcp_trails=self.kitchen.name == NO_MAP)
        if self.warnings:  # shown to every tab, above its panels: meshes stood in for, no map, ...
            self.server.gui.add_markdown("\n\n".join(f"⚠ {md(w)}" for w in self.warnings))
        # A tab that reloads while its session is still being built gets a few of that build's
        # messages queued to its closed connection (the session is closed as soon as its build
        # sees the client gone); viser warns about each such connection, which is expected here.
        warnings.filterwarnings("ignore", r"Queued a \w+ on a closed connection", UserWarning, "viser")
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        threading.Thread(target=self._playback_loop, name="review-app-playback", daemon=True).start()
        if self.bookmarks is not None:
            self.bookmarks.start()  # looks for bookmarks other processes add or remove
        _give_back_freed_memory()  # what loading and ingesting the episode used and let go

    def stop(self) -> None:
        self._stop.set()
        if self.bookmarks is not None:
            self.bookmarks.stop()
        for session in list(self.sessions.values()):
            session.close()
        self.sessions.clear()
        self.server.stop()

    def _connect(self, client: viser.ClientHandle) -> None:
        # viser runs this on a worker thread, and the tab may leave (a reload does) before its
        # session is built: viser forgets the client before it calls _disconnect, so a session
        # is kept only if its client is still connected once built, checked under the same lock
        # that _disconnect takes.
        try:
            session = Session(self, client)
        except Exception as exc:
            if self.departed(client.client_id) or _sent_to_a_closed_tab(exc):
                return  # what failed was the build writing to a tab that had already gone
            raise
        with self._sessions_lock:
            kept = not self.departed(client.client_id)
            if kept:
                self.sessions[client.client_id] = session
        if not kept:
            session.close()
            self._collect_soon()

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._sessions_lock:
            session = self.sessions.pop(client.client_id, None)
        if session is not None:
            session.close()
            self._collect_soon()

    def departed(self, client_id: int) -> bool:
        """Whether this client has left (its session, if any, is being or has been closed)."""
        return client_id not in self.server.get_clients()

    def _collect_soon(self) -> None:
        """Give a closed session's memory back a second from now (once for a burst of disconnects)."""
        with self._sessions_lock:
            if self._collect_timer is not None or self._stop.is_set():
                return
            self._collect_timer = threading.Timer(1.0, self._collect)
            self._collect_timer.daemon = True
            self._collect_timer.start()

    def _collect(self) -> None:
        with self._sessions_lock:
            self._collect_timer = None
        _give_back_freed_memory()

    def narrated(self, query: tuple[float, float, tuple[str, ...], tuple[int, int, int]]) -> Narrated:
        """The narration of ``query``, computed once and shared by every tab that asks for it.

        Narrating runs outside the cache's lock (one narration at a time), so that a tab
        asking for a narration already made never waits behind one being made (by another
        tab, or ahead).

        Raises:
            ReviewAppError: the narrator's error (not kept, so a retry narrates again).
        """
        with self._narrate_lock:
            hit = self._narrated.get(query)
            if hit is not None:
                self._narrated.move_to_end(query)
                return hit
        t_from, t_to, objects, levels = query
        with self._narrating_lock:  # one narration at a time (they share the memory's reader)
            with self._narrate_lock:
                hit = self._narrated.get(query)  # made while this one waited for its turn
            if hit is not None:
                return hit
            segments = self.narration.narrate(t_from, t_to, objects, levels)
        narrated = Narrated.of(segments, levels, self.replay.t_start)
        with self._narrate_lock:
            self._narrated[query] = narrated
            while len(self._narrated) > NARRATION_CACHE:
                self._narrated.popitem(last=False)
        return narrated

    def has_narrated(self, query: tuple[float, float, tuple[str, ...], tuple[int, int, int]]) -> bool:
        """Whether the narration of ``query`` is made and kept (asking for it then costs nothing)."""
        with self._narrate_lock:
            return query in self._narrated

    def narrate_ahead(self, query: tuple[float, float, tuple[str, ...], tuple[int, int, int]]) -> None:
        """Narrate the other E levels of ``query`` (same range, objects, A and S) on a background
        thread, nearest level first, from :data:`NARRATE_AHEAD_AFTER_S` on: moving the E slider
        then finds its narration made. It waits while any tab plays, so playback keeps its rate.
        """
        t_from, t_to, objects, (e, a, s) = query
        key = (t_from, t_to, objects, a, s)
        with self._narrate_lock:
            if key in self._ahead:
                return
            self._ahead.add(key)
        order = sorted((level for level in (1, 2, 3) if level != e), key=lambda level: abs(level - e))

        def run() -> None:
            time.sleep(NARRATE_AHEAD_AFTER_S)
            for level in order:
                while any(session.playing for session in list(self.sessions.values())):
                    if self._stop.wait(0.2):
                        return
                if self._stop.is_set():
                    return
                with contextlib.suppress(ReviewAppError):
                    self.narrated((t_from, t_to, objects, (level, a, s)))

        threading.Thread(target=run, name="review-app-narrate-ahead", daemon=True).start()

    def _tick(self, dt: float) -> None:
        # A function of its own, so that no loop variable outlives the tick and keeps a closed
        # session alive.
        for session in list(self.sessions.values()):
            if session.playing:
                session.advance(dt)
            session.refresh_pending()

    def _playback_loop(self) -> None:
        """Advance every playing session, FPS frames a second."""
        run_frames(self._stop, self._tick)


def _sent_to_a_closed_tab(exc: BaseException) -> bool:
    """Whether ``exc`` is viser's warning (raised where warnings are errors) that a message went to a
    connection already closed: the tab left while its session was being built, before viser
    forgot its client."""
    return isinstance(exc, UserWarning) and "on a closed connection" in str(exc)
