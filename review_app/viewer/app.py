"""The 3D review app: a viser server, one :class:`Session` per browser tab.

The kitchen is drawn once for everyone (``server.scene``). Each tab gets its
own robot, objects, highlights and GUI in ``client.scene``/``client.gui``, so
one reviewer's scrubbing never moves another's robot. Callbacks are glue:
they call :mod:`review_app.viewer.replay`, :mod:`review_app.narrate.narrator` and friends, and
set handles. Only this module (and :mod:`review_app.viewer.robot_drawing`) imports viser.
viser renders markdown with raw HTML, so every string from a log, a map, a
memory or a question passes through :mod:`review_app.viewer.markup` on its way into
markdown or HTML here.
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import socket
import threading
import time
import warnings
from collections import OrderedDict, deque
from dataclasses import dataclass, field
from datetime import datetime
from zoneinfo import ZoneInfo

import numpy as np
import viser
import viser.uplot

from review_app.errors import ReviewAppError
from review_app.viewer.markup import html_text, md
from review_app.viewer.narration_bridge import NarrationSource
from review_app.viewer.replay import Replay
from review_app.viewer.robot_drawing import RobotDrawing
from review_app.world import Kitchen

__all__ = [
    "EPISODE_STATE_FORMATS",
    "PLAY_SPEEDS",
    "ReviewApp",
    "Session",
    "check_port",
    "start_app",
    "start_error_page",
]

PLAY_SPEEDS = ("0.25x", "0.5x", "1x", "2x", "4x", "8x")
EPISODE_STATE_FORMATS = ("txt", "md", "json", "srt", "vtt")
ALL_OBJECTS = "(all objects)"
NO_SEGMENTS = "(no segments)"
#: Answer styles of the ask box: template facts, or rephrased by the bundled local LLM.
ASK_STYLES = ("as the facts say", "rephrased by the local LLM")
FPS = 30.0
#: While seeks stream in, the plot's playhead and the segment under the playhead are redrawn
#: at most this often (seconds); the last seek's are always drawn.
REFRESH_S = 0.2
#: Narrations kept for reuse by every tab (the default query is the same for all).
NARRATION_CACHE = 8


def _rgb(color: str) -> tuple[int, int, int]:
    color = color.lstrip("#")
    return int(color[0:2], 16), int(color[2:4], 16), int(color[4:6], 16)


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
    narration: NarrationSource | None,
    title: str,
    timezone: str = "UTC",
    host: str = "127.0.0.1",
    port: int = 8080,
) -> ReviewApp:
    """Check the port, start a viser server and the review app on it."""
    check_port(host, port)
    server = viser.ViserServer(host=host, port=port, verbose=False)
    app = ReviewApp(
        server=server, replay=replay, kitchen=kitchen, narration=narration, title=title, timezone=timezone
    )
    app.start()
    return app


def start_error_page(host: str, port: int, title: str, message: str) -> viser.ViserServer:
    """Serve a page that shows why the episode could not be opened."""
    server = viser.ViserServer(host=host, port=port, verbose=False)
    server.gui.configure_theme(titlebar_content=None, control_width="large")
    server.gui.add_markdown(f"## Cannot open the episode\n\n**{md(title)}**\n\n{md(message)}")
    return server


def _segment_label(k: int, seg, t_start: float) -> str:
    text = seg.text if len(seg.text) <= 70 else seg.text[:69] + "…"
    return f"{k + 1}. {seg.t_start - t_start:.1f} s · {text}"


@dataclass(frozen=True)
class Narrated:
    """One query's narration, shared read-only by every tab that shows it."""

    segments: tuple
    #: The segment dropdown's options.
    labels: tuple[str, ...]
    #: Each segment's start as the narration panel shows it, its text escaped for markdown,
    #: and its line in the panel when it is neither current nor chosen.
    whens: tuple[str, ...]
    texts_md: tuple[str, ...]
    lines: tuple[str, ...]
    #: Spans under which the playhead counts as inside a segment (epoch s).
    starts: np.ndarray
    ends: np.ndarray
    status: str

    @classmethod
    def of(cls, segments, levels: tuple[int, int, int], t_start: float) -> Narrated:
        starts = np.array([seg.t_start for seg in segments], dtype=float)
        ends = np.array([max(seg.t_stop, seg.t_start + 0.05) for seg in segments], dtype=float)
        starts.setflags(write=False)
        ends.setflags(write=False)
        whens = tuple(f"{seg.t_start - t_start:6.1f} s" for seg in segments)
        texts_md = tuple(md(seg.text) for seg in segments)
        return cls(
            segments=tuple(segments),
            labels=tuple(_segment_label(k, seg, t_start) for k, seg in enumerate(segments)),
            whens=whens,
            texts_md=texts_md,
            lines=tuple(f"- `{when}` {text}" for when, text in zip(whens, texts_md, strict=True)),
            starts=starts,
            ends=ends,
            status=f"E={levels[0]} A={levels[1]} S={levels[2]} · {len(segments)} segments",
        )


_NOTHING_NARRATED = Narrated((), (), (), (), (), np.zeros(0), np.zeros(0), "")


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
    narration: NarrationSource | None
    title: str
    timezone: str = "UTC"
    sessions: dict[int, Session] = field(default_factory=dict)
    _stop: threading.Event = field(default_factory=threading.Event)
    _sessions_lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    _narrated: OrderedDict[tuple, Narrated] = field(default_factory=OrderedDict, repr=False)
    _narrate_lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    _collect_timer: threading.Timer | None = field(default=None, repr=False)

    def start(self) -> None:
        """Draw the shared scene, accept clients, and run playback."""
        self.server.gui.configure_theme(titlebar_content=None, control_width="large")
        # Shadows cost the browser most of its frame time in software rendering; the
        # kitchen reads fine without them.
        self.server.scene.configure_default_lights(cast_shadow=False)
        draw_kitchen(self.server.scene, self.kitchen)
        x0, y0, x1, y1 = self.kitchen.floor
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        span = max(x1 - x0, y1 - y0)
        self.server.initial_camera.position = (cx - 0.15 * span, y0 - 0.25 * span, 0.6 * span)
        self.server.initial_camera.look_at = (cx, cy + 0.05 * span, 0.3)
        self.server.initial_camera.up = (0.0, 0.0, 1.0)
        path = self.replay.base_path
        self.server.scene.add_line_segments(
            "/kitchen/base_path",
            np.stack([path[:-1], path[1:]], axis=1),
            colors=(120, 120, 200),
            thickness=2.0,
            thickness_units="screen",
        )
        # A tab that reloads while its session is still being built gets a few of that build's
        # messages queued to its closed connection (the session is closed as soon as its build
        # sees the client gone); viser warns about each such connection, which is expected here.
        warnings.filterwarnings("ignore", r"Queued a \w+ on a closed connection", UserWarning, "viser")
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        threading.Thread(target=self._playback_loop, name="review-app-playback", daemon=True).start()
        _give_back_freed_memory()  # what loading and ingesting the episode used and let go

    def stop(self) -> None:
        self._stop.set()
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
        except Exception:
            if self.departed(client.client_id):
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

        Raises:
            ReviewAppError: the narrator's error (not kept, so a retry narrates again).
        """
        assert self.narration is not None
        with self._narrate_lock:
            hit = self._narrated.get(query)
            if hit is not None:
                self._narrated.move_to_end(query)
                return hit
            t_from, t_to, objects, levels = query
            narrated = Narrated.of(
                self.narration.narrate(t_from, t_to, objects, levels), levels, self.replay.t_start
            )
            self._narrated[query] = narrated
            while len(self._narrated) > NARRATION_CACHE:
                self._narrated.popitem(last=False)
            return narrated

    def _tick(self, dt: float) -> None:
        # A function of its own, so that no loop variable outlives the tick and keeps a closed
        # session alive.
        for session in list(self.sessions.values()):
            if session.playing:
                session.advance(dt)
            session.refresh_pending()

    def _playback_loop(self) -> None:
        """Advance every playing session at FPS frames a second, on a fixed schedule."""
        period = 1.0 / FPS
        last = next_frame = time.perf_counter()
        while not self._stop.is_set():
            now = time.perf_counter()
            dt, last = now - last, now
            self._tick(dt)
            next_frame = max(next_frame + period, time.perf_counter())
            time.sleep(max(0.0, next_frame - time.perf_counter()))


def draw_kitchen(scene: viser.SceneApi, kitchen: Kitchen) -> None:
    """Facilities as labelled boxes, static marks as small labelled spheres."""
    for f in kitchen.facilities.values():
        dx, dy, h = f.size
        scene.add_box(
            f"/kitchen/facilities/{f.name}",
            color=_rgb(f.color),
            dimensions=(dx, dy, h),
            position=(f.center[0], f.center[1], h / 2),
            wxyz=(np.cos(f.yaw / 2), 0.0, 0.0, np.sin(f.yaw / 2)),
            opacity=0.85,
        )
        scene.add_label(
            f"/kitchen/labels/{f.name}",
            f.name,
            position=(f.center[0], f.center[1], h + 0.15),
            anchor="bottom-center",
        )
    for m in kitchen.marks.values():
        scene.add_icosphere(f"/kitchen/marks/{m.name}", radius=0.02, color=(240, 160, 0), position=m.position)
        scene.add_label(
            f"/kitchen/marks/{m.name}/label",
            m.name,
            position=(0.0, 0.0, 0.04),
            font_screen_scale=0.7,
            anchor="bottom-center",
        )
    x0, y0, x1, y1 = kitchen.floor
    scene.add_box(
        "/kitchen/floor",
        color=(235, 235, 228),
        dimensions=(x1 - x0, y1 - y0, 0.01),
        position=((x0 + x1) / 2, (y0 + y1) / 2, -0.006),
        receive_shadow=True,
    )


class Session:
    """One browser tab: its own timeline, query, levels, robot and highlights."""

    def __init__(self, app: ReviewApp, client: viser.ClientHandle) -> None:
        self.app = app
        self.client = client
        self.replay = app.replay
        self.t = self.replay.t_start
        self.playing = False
        self.speed = 1.0
        #: The segments on show (shared read-only with other tabs showing the same query).
        self.segments: tuple = ()
        self.chosen: int | None = None
        self.current: int | None = None
        #: Set when the tab has disconnected: nothing more is drawn or sent.
        self.closed = False
        #: Frames drawn (seeks), for the playback-rate benchmark.
        self.frames_drawn = 0
        #: The query the shown narration answers (None before the first).
        self.narrated_query: tuple | None = None
        #: Server-side seconds the last re-narration took (narrate + GUI updates).
        self.last_narrate_s = 0.0
        self.last_narrate_started = 0.0
        #: The last answer of the ask box (an explain.Answer).
        self.last_answer = None
        #: Texts sent to this page as speech, oldest first.
        self.spoken: list[str] = []
        self._speech_request = ""
        self._slider_sent = 0.0
        self._segment_options: tuple[str, ...] = (NO_SEGMENTS,)
        self._updating_dropdown = False
        self._lock = threading.RLock()
        #: The shared narration on show (segments, labels, escaped texts, spans).
        self._narrated = _NOTHING_NARRATED
        self._object_positions_sent: dict[str, np.ndarray] = {}
        #: Plot playhead and segment under the playhead: when last drawn, and whether a later
        #: seek still has to draw them.
        self._last_refresh = 0.0
        self._refresh_due = False
        #: Seeks from the page, coalesced: only the newest is drawn (see request_seek).
        self._pending_lock = threading.Lock()
        self._pending_t: float | None = None
        self._pending_delta = 0.0
        self._pending_from_slider = False
        self._pending_arrivals: list[float] = []
        self._seeking = False
        #: Server-side seconds from each seek request's arrival to its poses queued (recent ones).
        self.seek_latencies_s: deque[float] = deque(maxlen=10_000)
        # Building takes a while on a long day; stop early if the tab has already left.
        for stage in (self._build_scene, self._build_gui, self.renarrate):
            if self.app.departed(client.client_id):
                return
            stage()
        self.seek(self.replay.t_start)

    def close(self) -> None:
        """The tab has gone: stop its work and let go of what only it holds.

        Pending seeks are dropped and nothing more is drawn; a frame or
        narration in flight finishes first. The GUI and scene handles go with
        viser's client; the app collects the cycles they form soon after.
        """
        with self._pending_lock:
            self.closed = True
            self._pending_arrivals = []
        self.playing = False
        self._speech_request = ""
        with self._lock:
            self._narrated = _NOTHING_NARRATED
            self.segments = ()
            self._segment_options = (NO_SEGMENTS,)
            self.last_answer = None
            self.spoken = []
            self._object_positions_sent = {}
            self.seek_latencies_s.clear()

    # ----------------------------------------------------------------- scene
    def _build_scene(self) -> None:
        scene = self.client.scene
        self.robot = RobotDrawing(scene, self.replay.robot, self.replay.joint_ids)
        self.objects = {}
        for name in self.replay.object_names:
            spec = self.app.kitchen.objects.get(name)
            size = spec.size if spec else (0.08, 0.08, 0.1)
            color = _rgb(spec.color) if spec else (200, 200, 200)
            self.objects[name] = scene.add_box(f"/objects/{name}", color=color, dimensions=size)
        self.object_marks = {
            name: scene.add_icosphere(
                f"/highlight/objects/{name}", radius=0.12, color=(255, 200, 0), opacity=0.35, visible=False
            )
            for name in self.replay.object_names
        }
        empty = np.zeros((1, 2, 3))
        self.hl_base = scene.add_line_segments(
            "/highlight/base",
            empty,
            colors=(30, 60, 230),
            thickness=7.0,
            thickness_units="screen",
            visible=False,
        )
        self.hl_tcp = scene.add_line_segments(
            "/highlight/tcp",
            empty,
            colors=(230, 40, 40),
            thickness=5.0,
            thickness_units="screen",
            visible=False,
        )

    # ------------------------------------------------------------------- gui
    def _build_gui(self) -> None:
        gui = self.client.gui
        r = self.replay
        duration = r.t_stop - r.t_start
        gui.add_markdown(f"**{md(self.app.title)}**")
        with gui.add_folder("Timeline"):
            marks = tuple((round(m.t - r.t_start, 2), m.label) for m in r.timeline_marks()[:40])
            self.time_slider = gui.add_slider(
                "time (s)", min=0.0, max=round(duration, 2), step=0.01, initial_value=0.0, marks=marks or None
            )
            self.clock = gui.add_markdown("")
            self.play_button = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
            self.step_buttons = gui.add_button_group("step", ("◀ step back", "step forward ▶"))
            self.speed_dropdown = gui.add_dropdown("speed", PLAY_SPEEDS, initial_value="1x")
            self.loop_checkbox = gui.add_checkbox("loop", False)
            self.events_md = gui.add_markdown(self._events_markdown())
        with gui.add_folder("Query"):
            self.range_slider = gui.add_multi_slider(
                "from / to (s)",
                min=0.0,
                max=round(duration, 2),
                step=0.1,
                initial_value=(0.0, round(duration, 2)),
            )
            self.object_dropdown = gui.add_dropdown(
                "object", (ALL_OBJECTS, *r.object_names), initial_value=ALL_OBJECTS
            )
            self.e_slider = gui.add_slider("semantic E", min=1, max=3, step=1, initial_value=3)
            self.a_slider = gui.add_slider("abstraction A", min=1, max=3, step=1, initial_value=2)
            self.s_slider = gui.add_slider("specificity S", min=1, max=3, step=1, initial_value=2)
        with gui.add_folder("Narration"):
            self.narration_status = gui.add_markdown("")
            self.segment_dropdown = gui.add_dropdown("segment", (NO_SEGMENTS,), initial_value=NO_SEGMENTS)
            self.segment_steps = gui.add_button_group("go to", ("◀ previous segment", "next segment ▶"))
            self.speak_checkbox = gui.add_checkbox(
                "speak",
                False,
                hint="read each segment aloud as the playhead reaches it (audio plays in this page)",
            )
            self.narration_md = gui.add_markdown("")
            self.audio = gui.add_html("")
        with gui.add_folder("Plots", expand_by_default=False):
            self.plot = gui.add_uplot(
                self._plot_data(),
                series=(
                    viser.uplot.Series(label="t (s)"),
                    viser.uplot.Series(label="base m/s", stroke="#3050e0", width=1.5, spanGaps=True),
                    *(
                        viser.uplot.Series(label=f"TCP {h} m/s", stroke=c, width=1.5, spanGaps=True)
                        for h, c in zip(r.tcp_paths, ("#e03030", "#20a040"), strict=False)
                    ),
                    viser.uplot.Series(label="playhead", stroke="#000000", width=2),
                ),
                aspect=2.0,
            )
        with gui.add_folder("Export"):
            self.format_dropdown = gui.add_dropdown("format", EPISODE_STATE_FORMATS, initial_value="txt")
            self.export_button = gui.add_button("Download transcript", icon=viser.Icon.DOWNLOAD)
        if self.app.narration is not None and self.app.narration.ask is not None:
            with gui.add_folder("Ask"):
                self.ask_text = gui.add_text("question", "", hint='e.g. "Why did you stop following me?"')
                self.ask_style = gui.add_dropdown("answer", ASK_STYLES, initial_value=ASK_STYLES[0])
                self.ask_button = gui.add_button("Ask", icon=viser.Icon.MESSAGE_QUESTION)
                self.ask_speak = gui.add_checkbox("speak the answer", False)
                self.ask_answer = gui.add_markdown("")
                self.ask_button.on_click(lambda _: self.ask(self.ask_text.value))

        self.time_slider.on_update(self._slider_moved)
        self.play_button.on_click(lambda _: self.toggle_play())
        self.step_buttons.on_click(self._step_pressed)
        self.speed_dropdown.on_update(lambda _: self._set_speed(self.speed_dropdown.value))
        for handle in (self.range_slider, self.object_dropdown, self.e_slider, self.a_slider, self.s_slider):
            handle.on_update(lambda _: self.renarrate())
        self.export_button.on_click(lambda _: self.export(self.format_dropdown.value))
        self.segment_dropdown.on_update(lambda _: self._on_segment_dropdown())
        self.segment_steps.on_click(
            lambda event: self._step_segment(-1 if "previous" in event.target.value else 1)
        )

    def _events_markdown(self) -> str:
        r = self.replay
        rows = [f"| {m.t - r.t_start:.2f} s | {md(m.kind)} | {md(m.label)} |" for m in r.timeline_marks()]
        if not rows:
            return "**Events**: none"
        return "**Events**\n\n| time | kind | event |\n|---:|---|---|\n" + "\n".join(rows)

    # -------------------------------------------------------------- timeline
    async def _slider_moved(self, _event) -> None:
        # On viser's event loop, as the update arrives: note it; a worker thread draws it.
        value = float(self.time_slider.value)
        if value == self._slider_sent:
            return  # our own update coming back, not the reviewer's
        self.request_seek(self.replay.t_start + value, from_slider=True)

    async def _step_pressed(self, event) -> None:
        self.request_seek(delta=(-1 if "back" in event.target.value else 1) * 0.1 * self.speed)

    def request_seek(self, t: float | None = None, *, delta: float = 0.0, from_slider: bool = False) -> None:
        """Ask for a seek to ``t`` (epoch s), or by ``delta`` seconds; returns at once.

        Seeks are coalesced per tab: one worker draws the newest pending
        request, so a fast drag never queues up frames the reviewer has
        already scrubbed past. A ``delta`` adds to the pending target (or
        the playhead), so quick step presses all count.
        """
        with self._pending_lock:
            if self.closed:
                return
            if t is not None:
                self._pending_t, self._pending_delta, self._pending_from_slider = t, 0.0, from_slider
            else:
                self._pending_delta += delta
                self._pending_from_slider = False  # a step moves the slider too
            self._pending_arrivals.append(time.time())
            if self._seeking:
                return  # the running worker picks it up
            self._seeking = True
        threading.Thread(target=self._draw_pending_seeks, name="review-app-seek", daemon=True).start()

    def _draw_pending_seeks(self) -> None:
        while True:
            # Take the pending request only once this tab's lock is ours, so that requests
            # arriving while another frame or a narration holds it still coalesce into one.
            with self._lock:
                with self._pending_lock:
                    arrivals = self._pending_arrivals
                    if not arrivals or self.closed:
                        self._seeking = False
                        self._pending_arrivals = []
                        return
                    t, delta, from_slider = self._pending_t, self._pending_delta, self._pending_from_slider
                    self._pending_t, self._pending_delta, self._pending_arrivals = None, 0.0, []
                target = (self.t if t is None else t) + delta
                if abs(target - self.t) > 1e-6:
                    self._draw_frame(target, from_slider=from_slider)
                queued = time.time()
                self.seek_latencies_s.extend(queued - arrived for arrived in arrivals)
                self._refresh()

    def seek(self, t: float, *, from_slider: bool = False) -> None:
        """Move this tab's playhead to ``t`` (epoch s) and redraw."""
        with self._lock:
            self._draw_frame(t, from_slider=from_slider)
            self._refresh()

    def _draw_frame(self, t: float, *, from_slider: bool) -> None:
        """Robot, objects, slider and clock at ``t``: one frame, only the poses that changed."""
        r = self.replay
        if self.closed:
            return
        self.t = min(max(t, r.t_start), r.t_stop)
        with self.client.atomic():
            self.robot.show(r.link_poses(self.t))
            self.frames_drawn += 1
            for name, position in r.object_positions(self.t).items():
                sent = self._object_positions_sent.get(name)
                if sent is None or not np.array_equal(sent, position):
                    self.objects[name].position = position
                    self._object_positions_sent[name] = position
            if not from_slider:
                self._slider_sent = round(self.t - r.t_start, 2)
                self.time_slider.value = self._slider_sent  # type: ignore[misc]  # viser's handles do set values at run time
            self.clock.content = self._clock_text()

    def _refresh(self) -> None:
        """Plot playhead and segment under the playhead, at most every REFRESH_S while seeks stream in."""
        if self.closed:
            return
        now = time.perf_counter()
        if now - self._last_refresh < REFRESH_S:
            self._refresh_due = True  # the playback loop draws it once REFRESH_S has passed
            return
        self._refresh_due = False
        self._last_refresh = now
        self.plot.data = self._plot_data()
        self._mark_current()

    def refresh_pending(self) -> None:
        """Draw a plot playhead and segment mark that a recent seek left for later (playback loop)."""
        if self._refresh_due and time.perf_counter() - self._last_refresh >= REFRESH_S:
            with self._lock:
                self._refresh()

    def advance(self, dt: float) -> None:
        r = self.replay
        t = self.t + dt * self.speed
        if t >= r.t_stop:
            if self.loop_checkbox.value:
                t = r.t_start
            else:
                t = r.t_stop
                self.toggle_play(False)
        self.seek(t)

    def toggle_play(self, playing: bool | None = None) -> None:
        self.playing = (not self.playing) if playing is None else playing
        if self.playing and self.t >= self.replay.t_stop:
            self.t = self.replay.t_start
        self.play_button.label = "Pause" if self.playing else "Play"
        self.play_button.icon = viser.Icon.PLAYER_PAUSE if self.playing else viser.Icon.PLAYER_PLAY

    def step(self, direction: int) -> None:
        """Step one tenth of a second (at 1x) back or forward."""
        self.seek(self.t + direction * 0.1 * self.speed)

    def _set_speed(self, label: str) -> None:
        self.speed = float(label.rstrip("x"))

    def _clock_text(self) -> str:
        tz = ZoneInfo(self.app.timezone)
        wall = datetime.fromtimestamp(self.t, tz).strftime("%Y-%m-%d %H:%M:%S.%f")[:-3]
        return f"`{self.t - self.replay.t_start:8.2f} s` · {wall} {md(self.app.timezone)}"

    def _plot_data(self) -> tuple[np.ndarray, ...]:
        series = self.replay.speed_series()
        t = series["t"]
        stride = max(1, len(t) // 600)
        t = t[::stride]
        ys = [series["base"][::stride]] + [series[f"tcp_{h}"][::stride] for h in self.replay.tcp_paths]
        top = max(float(np.nanmax(y)) if y.size else 0.0 for y in ys) or 1.0
        playhead_t = self.t - self.replay.t_start
        k = int(np.searchsorted(t, playhead_t))
        t_out = np.insert(t, [k, k], [playhead_t, playhead_t])
        ys_out = [np.insert(y.astype(float), [k, k], [np.nan, np.nan]) for y in ys]
        head = np.full(t_out.shape, np.nan)
        head[k], head[k + 1] = 0.0, top
        return (t_out, *ys_out, head)

    # ------------------------------------------------------------- narration
    def query(self) -> tuple[float, float, tuple[str, ...], tuple[int, int, int]]:
        r = self.replay
        lo, hi = self.range_slider.value
        obj = self.object_dropdown.value
        objects = () if obj == ALL_OBJECTS else (obj,)
        levels = (int(self.e_slider.value), int(self.a_slider.value), int(self.s_slider.value))
        return r.t_start + float(lo), r.t_start + float(hi), objects, levels

    def renarrate(self) -> None:
        """Narrate the current query and levels and show the segments."""
        narration = self.app.narration
        if narration is None:
            self.narration_status.content = "_Narration is unavailable for this episode._"
            return
        started = self.last_narrate_started = time.perf_counter()
        t_from, t_to, objects, levels = query = self.query()
        try:
            narrated = self.app.narrated(query)  # shared with every tab showing this query
            status = narrated.status
        except ReviewAppError as exc:
            narrated, status = _NOTHING_NARRATED, f"**{md(exc)}**"
        with self._lock, self.client.atomic():
            if self.closed:
                return
            self._narrated = narrated
            self.segments = narrated.segments
            self.chosen = None
            self.current = None
            self.narration_status.content = status
            self._segment_options = narrated.labels or (NO_SEGMENTS,)
            self._updating_dropdown = True
            self.segment_dropdown.options = self._segment_options
            self.segment_dropdown.value = self._segment_options[0]  # type: ignore[misc]  # viser's handles do set values at run time
            self._updating_dropdown = False
            self._show_highlight(None)
            self._mark_current(force=True)
        self.narrated_query = (t_from, t_to, objects, levels)
        self.last_narrate_s = time.perf_counter() - started

    def _on_segment_dropdown(self) -> None:
        if self._updating_dropdown or not self.segments:
            return
        value = self.segment_dropdown.value
        if value in self._segment_options:
            self.choose(self._segment_options.index(value))

    def _step_segment(self, direction: int) -> None:
        if not self.segments:
            return
        base = self.chosen if self.chosen is not None else (self.current if self.current is not None else -1)
        self.choose(min(max(base + direction, 0), len(self.segments) - 1))

    def choose(self, index: int) -> None:
        """Choose narration segment ``index``: seek to its start and highlight it."""
        self.chosen = index
        self.seek(self.segments[index].t_start)
        self._show_highlight(index)
        self._mark_current(force=True)
        if self.segment_dropdown.value != self._segment_options[index]:
            self._updating_dropdown = True
            self.segment_dropdown.value = self._segment_options[index]  # type: ignore[misc]  # viser's handles do set values at run time
            self._updating_dropdown = False

    def segment_under_playhead(self) -> int | None:
        """Index of the last segment whose span holds the playhead, or None."""
        n = self._narrated
        inside = np.flatnonzero((n.starts <= self.t) & (self.t <= n.ends))
        return int(inside[-1]) if inside.size else None

    def _mark_current(self, *, force: bool = False) -> None:
        current = self.segment_under_playhead()
        if current == self.current and not force:
            return
        self.current = current
        self.narration_md.content = self._narration_markdown()
        if current is not None and self.speak_checkbox.value:
            self.say(self.segments[current].text)
        if self.chosen is None:
            self._show_highlight(current)

    def _narration_markdown(self) -> str:
        # The shared narration holds every segment's line ready; only the chosen and the
        # current one are written here.
        n = self._narrated
        lines = list(n.lines)
        if self.chosen is not None and self.chosen < len(lines):
            lines[self.chosen] = f"- ◆ _`{n.whens[self.chosen]}` {n.texts_md[self.chosen]}_"
        if self.current is not None and self.current < len(lines):
            lines[self.current] = f"- ▶ **`{n.whens[self.current]}` {n.texts_md[self.current]}**"
        return "\n".join(lines)

    def _show_highlight(self, index: int | None) -> None:
        self._draw_highlight(None if index is None else self.segments[index].highlight)

    def _draw_highlight(self, hl) -> None:
        """Draw a narrate.Highlight (base span bold, TCP span, objects marked), or clear."""
        for mark in self.object_marks.values():
            mark.visible = False
        self.hl_base.visible = False
        self.hl_tcp.visible = False
        if hl is None:
            return
        if hl.base_span is not None:
            pts = self.replay.base_span(*hl.base_span)
            if len(pts) >= 2:
                self.hl_base.points = np.stack([pts[:-1], pts[1:]], axis=1)
                self.hl_base.visible = True
        if hl.tcp_span is not None and hl.hand in self.replay.tcp_paths:
            pts = self.replay.tcp_span(hl.hand, *hl.tcp_span)
            if len(pts) >= 2:
                self.hl_tcp.points = np.stack([pts[:-1], pts[1:]], axis=1)
                self.hl_tcp.visible = True
        positions = self.replay.object_positions(self.t)
        for name in hl.objects:
            if name in self.object_marks:
                self.object_marks[name].position = positions[name]
                self.object_marks[name].visible = True

    # ----------------------------------------------------------------- voice
    def say(self, text: str) -> None:
        """Speak ``text`` in this page: synthesized on the server, played by the browser."""
        self._speech_request = text
        threading.Thread(target=self._synthesize, args=(text,), name="review-app-speech", daemon=True).start()

    def _synthesize(self, text: str) -> None:
        from review_app.voice import speech_data_url

        try:
            url = speech_data_url(text)
        except ReviewAppError as exc:
            self.audio.content = f"<p>no speech: {html_text(exc)}</p>"
            return
        if self._speech_request != text or self.closed:
            return  # a newer sentence is already on its way, or the tab has gone
        self.spoken.append(text)
        self.audio.content = f'<audio autoplay src="{html_text(url)}" data-text="{html_text(text)}"></audio>'

    # ---------------------------------------------------------------- export
    def transcript(self, fmt: str) -> bytes:
        narration = self.app.narration
        if narration is None:
            raise ReviewAppError("narration is unavailable for this episode")
        t_from, t_to, objects, levels = self.query()
        return narration.transcript(list(self.segments), fmt, t_from, t_to, objects, levels)

    def export(self, fmt: str) -> None:
        try:
            content = self.transcript(fmt)
        except ReviewAppError as exc:
            self.client.add_notification("Export failed", str(exc), color="red")
            return
        self.client.send_file_download(f"narration.{fmt}", content, save_immediately=True)

    # ------------------------------------------------------------------- ask
    def ask(self, question: str) -> None:
        """Answer ``question``; show it, light up its provenance, move the sliders it chose."""
        narration = self.app.narration
        if narration is None or narration.ask is None or not question.strip():
            return
        llm = "default" if self.ask_style.value == ASK_STYLES[1] else "none"
        self.ask_answer.content = "_thinking…_"
        try:
            answer = narration.ask(question, llm)
        except ReviewAppError as exc:
            self.ask_answer.content = f"**{md(exc)}**"
            return
        self.last_answer = answer
        r = self.replay
        spans = [p for p in answer.provenance if r.t_start - 1e-6 <= p.t_start <= r.t_stop + 1e-6]
        lines = [
            md(answer.text),
            "",
            f"_{md(answer.kind)} · event: {md(answer.event)} · role: {md(answer.role)} · {md(answer.refined_by)}_",
        ]
        if spans:
            rests = ", ".join(f"{md(p.label or p.kind)} at {p.t_start - r.t_start:.1f} s" for p in spans[:8])
            lines += ["", f"Rests on: {rests}"]
        self.ask_answer.content = "\n".join(lines)
        if self.ask_speak.value:
            self.say(answer.text)
        if answer.levels is not None:
            lv = answer.levels
            for slider, value in (
                (self.e_slider, lv.semantic),
                (self.a_slider, lv.abstraction),
                (self.s_slider, lv.specificity),
            ):
                slider.value = int(value)  # type: ignore[misc]  # viser's handles do set values at run time
            self.renarrate()
        highlight = narration.answer_highlight(answer) if narration.answer_highlight else None
        if spans:
            self.chosen = None
            self.seek(min(p.t_start for p in spans))
        self._draw_highlight(highlight)
