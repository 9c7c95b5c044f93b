"""One browser tab: its timeline, query, levels, robot and highlights, and what its controls do.

Callbacks are glue: each control calls a method here, which calls the replay, the
narration source or the voice and sets handles. viser renders markdown with raw HTML,
so every string from a log, a map, a memory or a question goes through
:mod:`review_app.viewer.markup` on its way into the page.
"""

from __future__ import annotations

import threading
import time
import weakref
from collections import deque
from typing import Protocol

import numpy as np
import viser

from review_app.errors import ReviewAppError
from review_app.viewer.bookmarks import BookmarksPanel, attach_bookmarks, lanes_data
from review_app.viewer.bridge import PageBridge
from review_app.viewer.highlights import CameraMover
from review_app.viewer.keys import KeyMap, session_keys
from review_app.viewer.links import PageLinks
from review_app.viewer.markup import html_text, md
from review_app.viewer.narrated import CHOOSE, MAX_OPTIONS, NOTHING_NARRATED, Narrated
from review_app.viewer.narration_bridge import NarrationSource
from review_app.viewer.panels import (
    ALL_OBJECTS,
    ASK_STYLES,
    NO_SEGMENTS,
    build_panels,
    clock_text,
)
from review_app.viewer.playback import REFRESH_S, PendingSeeks
from review_app.viewer.replay import Replay
from review_app.viewer.scene import TabScene
from review_app.viewer.speech import SpeechQueue
from review_app.viewer.timeline import Timeline
from review_app.viewer.wording import in_clock_times, parse_time
from review_app.world import Kitchen

__all__ = ["Session", "SessionHost"]

#: Seconds between a re-narration's GUI batch and its highlight's batch: long enough for the
#: page to show the narration before it renders the 3D frame the highlight asks for.
HIGHLIGHT_AFTER_S = 0.3


def _level(value: float) -> int:
    """A narration level as the narrator takes it: a whole number from 1 to 3."""
    return int(min(max(round(float(value)), 1), 3))


class SessionHost(Protocol):
    """What a tab needs of the app (:class:`~review_app.viewer.app.ReviewApp`): what every tab shares."""

    replay: Replay
    kitchen: Kitchen
    narration: NarrationSource
    title: str
    timezone: str

    def departed(self, client_id: int) -> bool:
        """Whether this client has left."""
        ...

    def narrated(self, query: tuple[float, float, tuple[str, ...], tuple[int, int, int]]) -> Narrated:
        """The shared narration of ``query``."""
        ...

    def narrate_ahead(self, query: tuple[float, float, tuple[str, ...], tuple[int, int, int]]) -> None:
        """Narrate the query's other levels in the background (returns at once)."""
        ...


class Session:
    """One browser tab: its own timeline, query, levels, robot and highlights."""

    def __init__(self, app: SessionHost, client: viser.ClientHandle) -> None:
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
        #: Narrations shown (each re-narration of the query and levels).
        self.narrations = 0
        #: The query the shown narration answers (None before the first).
        self.narrated_query: tuple | None = None
        #: Server-side seconds the last re-narration took (narrate + GUI updates).
        self.last_narrate_s = 0.0
        #: The last answer of the ask box (an ask.Answer).
        self.last_answer = None
        #: Texts said in this page (queued to its reader, review_app/viewer/speech.py), oldest first.
        self.spoken: list[str] = []
        #: Camera moves (frame this segment, follow the robot); a re-narration's highlight,
        #: drawn just after its GUI updates so that they need not wait for a 3D frame.
        self.camera = CameraMover()
        self._highlight_later = False
        self._highlight_due = False
        self._slider_sent = 0.0
        self._segment_options: tuple[str, ...] = (NO_SEGMENTS,)
        #: The segment each dropdown option stands for.
        self._option_segment: dict[str, int] = {}
        #: The segments a search in the narration pane found (None: no search, all shown).
        self.found: tuple[int, ...] | None = None
        self._updating_dropdown = False
        #: Set while the ask box moves the level sliders, which then narrate once, not per slider.
        self._setting_levels = False
        self._lock = threading.RLock()
        #: The shared narration on show (segments, labels, escaped texts, spans).
        self._narrated = NOTHING_NARRATED
        self._status = ""
        #: Plot playhead and segment under the playhead: when last drawn, and whether a later
        #: seek still has to draw them.
        self._last_refresh = 0.0
        self._refresh_due = False
        self._seeks = PendingSeeks()
        self._event_times = np.sort([m.t for m in self.replay.timeline_marks()])
        #: Server-side seconds from each seek request's arrival to its poses queued (recent ones).
        self.seek_latencies_s: deque[float] = deque(maxlen=10_000)
        #: The Bookmarks folder (None when the app keeps no bookmarks).
        self.bookmarks: BookmarksPanel | None = None
        #: The tab's link (its URL query), restored on opening, kept in the address bar.
        self.links: PageLinks | None = None
        # Building takes a while on a long day; stop early if the tab has already left.
        for stage in (self._build_scene, self._build_gui, self.renarrate):
            if self.app.departed(client.client_id):
                return
            stage()
        self.seek(self.replay.t_start)
        if self.bookmarks is not None:
            self.bookmarks.tab_built()  # "bookmark this range" on the timeline's selection

    def close(self) -> None:
        """The tab has gone: stop its work and let go of what only it holds.

        Pending seeks are dropped and nothing more is drawn; a frame or
        narration in flight finishes first. The GUI and scene handles go with
        viser's client; the app collects the cycles they form soon after.
        """
        self.closed = True
        if self.bookmarks is not None:
            self.bookmarks.close()
        self._seeks.close()
        self.playing = False
        if hasattr(self, "speech"):
            self.speech.close()
        with self._lock:
            self._narrated = NOTHING_NARRATED
            self.segments = ()
            self._segment_options = (NO_SEGMENTS,)
            self._option_segment = {}
            self.last_answer = None
            self.spoken = []
            if hasattr(self, "scene"):
                self.scene.forget()
            self.seek_latencies_s.clear()

    # ------------------------------------------------------------- building
    def _build_scene(self) -> None:
        self.scene = TabScene.build(self.client.scene, self.replay, self.app.kitchen)

    def _build_gui(self) -> None:
        self.panels = p = build_panels(self.client.gui, self.replay, title=self.app.title)
        p.ask.button.on_click(lambda _: self.ask(p.ask.question.value))
        p.time_slider.on_update(self._slider_moved)
        p.play_button.on_click(lambda _: self.toggle_play())
        p.step_buttons.on_click(self._step_pressed)
        p.event_steps.on_click(lambda event: self.step_event(-1 if "previous" in event.target.value else 1))
        p.go_button.on_click(lambda _: self.go_to(p.go_to.value))
        p.speed_dropdown.on_update(lambda _: self._set_speed(p.speed_dropdown.value))
        for handle in (p.range_slider, p.object_dropdown, p.e_slider, p.a_slider, p.s_slider):
            handle.on_update(lambda _: self._query_changed())
        p.export_button.on_click(lambda _: self.export(p.format_dropdown.value))
        self.bookmarks = attach_bookmarks(self)
        p.segment_dropdown.on_update(lambda _: self._on_segment_dropdown())
        p.find_text.on_update(lambda _: self.find(p.find_text.value))
        p.segment_steps.on_click(
            lambda event: self._step_segment(-1 if "previous" in event.target.value else 1)
        )
        #: Keys, pointer events on the plots, the page's URL (see :mod:`review_app.viewer.bridge`).
        self.bridge = PageBridge(self.client.gui)
        self.bridge.on("key", self._key_pressed)
        self.links = PageLinks(self)
        #: Sentences read whole, in order, by the page's player (review_app/viewer/speech.py).
        self.speech = SpeechQueue(self.bridge, on_error=lambda m: setattr(p.audio, "content", html_text(m)))
        p.speak_checkbox.on_update(lambda _: None if p.speak_checkbox.value else self.speech.stop())
        p.frame_button.on_click(lambda _: self.frame_segment())
        p.follow_checkbox.on_update(lambda _: self.camera.let_go())
        #: The lanes chart's window, its clicks, hovers and drags (review_app/viewer/timeline.py).
        self.timeline = Timeline(self, p.timeline)
        #: The keyboard shortcuts and their help overlay (review_app/viewer/keys.py).
        self.keys: KeyMap = session_keys(self)

    def _key_pressed(self, event: dict) -> None:
        self.keys.pressed(event)

    # -------------------------------------------------------------- timeline
    async def _slider_moved(self, _event) -> None:
        # On viser's event loop, as the update arrives: note it; a worker thread draws it.
        value = float(self.panels.time_slider.value)
        if value == self._slider_sent:
            return  # our own update coming back, not the reviewer's
        self.request_seek(self.replay.t_start + value, from_slider=True)

    async def _step_pressed(self, event) -> None:
        self.request_seek(delta=(-1 if "back" in event.target.value else 1) * 0.1 * self.speed)

    def request_seek(self, t: float | None = None, *, delta: float = 0.0, from_slider: bool = False) -> None:
        """Ask for a seek to ``t`` (epoch s), or by ``delta`` seconds; returns at once.

        Seeks are coalesced per tab (:class:`~review_app.viewer.playback.PendingSeeks`):
        one worker draws the newest pending request, and steps add up.
        """
        if self._seeks.add(t, delta=delta, from_slider=from_slider):
            threading.Thread(target=self._draw_pending_seeks, name="review-app-seek", daemon=True).start()

    def _draw_pending_seeks(self) -> None:
        while True:
            # Take the pending request only once this tab's lock is ours, so that requests
            # arriving while another frame or a narration holds it still coalesce into one.
            with self._lock:
                request = self._seeks.take()
                if request is None:
                    return
                target = (self.t if request.t is None else request.t) + request.delta
                if abs(target - self.t) > 1e-6:
                    self._draw_frame(target, from_slider=request.from_slider)
                queued = time.time()
                self.seek_latencies_s.extend(queued - arrived for arrived in request.arrivals)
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
            self.scene.show(self.t)
            self.frames_drawn += 1
            if self.panels.follow_checkbox.value:
                self.camera.follow(self.client.camera, self.replay.frame_at(self.t)[1])
            if not from_slider or abs(self.t - t) > 1e-9:  # a typed time past the ends shows clamped
                self._slider_sent = round(self.t - r.t_start, 2)
                self.panels.time_slider.value = self._slider_sent  # type: ignore[misc]  # viser's handles do set values at run time
            self.panels.clock.content = clock_text(r, self.t, self.app.timezone)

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
        self.timeline.show(self.t)  # the lanes' and plots' playhead; the window follows it
        self._mark_current()

    def refresh_pending(self) -> None:
        """Draw a plot playhead and segment mark that a recent seek left for later (playback loop)."""
        if self._refresh_due and time.perf_counter() - self._last_refresh >= REFRESH_S:
            with self._lock:
                self._refresh()

    def advance(self, dt: float) -> None:
        if self.speech.holding():
            return  # playback waits for the reader (the page's player says so)
        r = self.replay
        t = self.t + dt * self.speed
        if t >= r.t_stop:
            if self.panels.loop_checkbox.value:
                t = r.t_start
            else:
                t = r.t_stop
                self.toggle_play(False)
        self.seek(t)

    def toggle_play(self, playing: bool | None = None) -> None:
        self.playing = (not self.playing) if playing is None else playing
        if self.playing and self.t >= self.replay.t_stop:
            self.t = self.replay.t_start
        button = self.panels.play_button
        button.label = "Pause" if self.playing else "Play"
        button.icon = viser.Icon.PLAYER_PAUSE if self.playing else viser.Icon.PLAYER_PLAY

    def step_event(self, direction: int) -> None:
        """Seek to the next (1) or previous (-1) plan step, grasp, release or causal event."""
        times = self._event_times
        if direction > 0:
            k = int(np.searchsorted(times, self.t + 1e-3, side="left"))
            target = float(times[k]) if k < times.size else None
        else:
            k = int(np.searchsorted(times, self.t - 1e-3, side="left")) - 1
            target = float(times[k]) if k >= 0 else None
        if target is not None:
            self.chosen = None
            self.request_seek(target)

    def go_to(self, text: str) -> None:
        """Seek to a typed time (seconds, +h:mm:ss or a clock time); say in words what is wrong with it."""
        if not text.strip():
            return
        r = self.replay
        try:
            t = parse_time(text, t_start=r.t_start, t_stop=r.t_stop, timezone=self.app.timezone)
        except ReviewAppError as exc:
            self.client.add_notification("Cannot go to that time", str(exc), color="red")
            return
        self.chosen = None
        self.request_seek(t)

    def step(self, direction: int) -> None:
        """Step one tenth of a second (at 1x) back or forward."""
        self.seek(self.t + direction * 0.1 * self.speed)

    def _set_speed(self, label: str) -> None:
        self.speed = float(label.rstrip("x"))

    # ------------------------------------------------------------- narration
    def query(self) -> tuple[float, float, tuple[str, ...], tuple[int, int, int]]:
        r, p = self.replay, self.panels
        lo, hi = p.range_slider.value
        obj = p.object_dropdown.value
        objects = () if obj == ALL_OBJECTS else (obj,)
        levels = (_level(p.e_slider.value), _level(p.a_slider.value), _level(p.s_slider.value))
        return r.t_start + float(lo), r.t_start + float(hi), objects, levels

    def _query_changed(self) -> None:
        p = self.panels
        for slider in (p.e_slider, p.a_slider, p.s_slider):
            if slider.value != _level(slider.value):  # typed out of 1-3: the box shows what is used
                slider.value = _level(slider.value)  # type: ignore[misc]  # viser's handles do set values at run time
                return  # that update narrates
        semantic_only = _level(p.e_slider.value) < 3
        p.a_slider.disabled = p.s_slider.disabled = semantic_only
        p.levels_note.visible = semantic_only
        if not self._setting_levels:
            self.renarrate()

    def renarrate(self) -> None:
        """Narrate the current query and levels and show the segments."""
        p = self.panels
        started = time.perf_counter()
        self.narrations += 1
        t_from, t_to, objects, levels = query = self.query()
        try:
            narrated = self.app.narrated(query)  # shared with every tab showing this query
            status = narrated.status
        except ReviewAppError as exc:
            r = self.replay
            said = in_clock_times(str(exc), t_start=r.t_start, t_stop=r.t_stop, timezone=self.app.timezone)
            narrated, status = NOTHING_NARRATED, f"**{md(said)}**"
        with self._lock, self.client.atomic():
            if self.closed:
                return
            self._narrated = narrated
            self.segments = narrated.segments
            self.chosen = None
            self.current = None
            self._status = status
            self._apply_find(p.find_text.value)
            self._highlight_later = True
            try:
                self._mark_current(force=True)
            finally:
                self._highlight_later = False
        # The lanes in a batch of their own after the narration's: redrawing the wide chart
        # would hold the new narration back in the browser.
        self.client.flush()
        with self._lock:
            if not self.closed:
                p.lanes.data = lanes_data(self)  # the narration's segments and the bookmarks
                self.timeline.redraw()  # the lanes in the timeline's window
        self._draw_highlight_soon()
        self.narrated_query = (t_from, t_to, objects, levels)
        self.last_narrate_s = time.perf_counter() - started
        if narrated is not NOTHING_NARRATED:
            self.app.narrate_ahead(query)  # the E slider's other levels, made before they are asked for

    def find(self, words: str) -> None:
        """Show only the segments whose text holds ``words`` (all of them when blank)."""
        with self._lock, self.client.atomic():
            if self.closed:
                return
            self._apply_find(words)
            self._mark_current(force=True)

    def _apply_find(self, words: str) -> None:
        """Set the found segments, the status line and the dropdown's options (under the lock)."""
        n = self._narrated
        self.found = n.find(words) if words.strip() else None
        status = self._status
        if self.found is not None:
            status += f" · {len(self.found):,} hold “{md(words.strip())}”"
        self.panels.narration_status.content = status
        if not n.labels:
            self._segment_options, self._option_segment = (NO_SEGMENTS,), {}
        elif self.found is None:
            self._segment_options, self._option_segment = n.options, n.option_segment
        else:
            self._segment_options = (CHOOSE, *(n.labels[k] for k in self.found[:MAX_OPTIONS]))
            self._option_segment = {n.labels[k]: k for k in self.found[:MAX_OPTIONS]}
        self._updating_dropdown = True
        self.panels.segment_dropdown.options = self._segment_options
        self.panels.segment_dropdown.value = self._segment_options[0]  # type: ignore[misc]  # viser's handles do set values at run time
        self._updating_dropdown = False

    def _on_segment_dropdown(self) -> None:
        if self._updating_dropdown or not self.segments:
            return
        index = self._option_segment.get(self.panels.segment_dropdown.value)
        if index is not None:
            self.choose(index)

    def _step_segment(self, direction: int) -> None:
        if not self.segments:
            return
        base = self.chosen if self.chosen is not None else self.current
        if base is None:  # in a gap between segments: the next one after it, or the last one before
            index = self._narrated.next_after(self.t) if direction > 0 else self._narrated.last_before(self.t)
            if index is None:
                return
        else:
            index = min(max(base + direction, 0), len(self.segments) - 1)
        self.choose(index)

    def choose(self, index: int) -> None:
        """Choose narration segment ``index``: seek to its start and highlight it."""
        self.chosen = index
        self.seek(self.segments[index].t_start)
        self._show_highlight(index)
        self._mark_current(force=True)
        dropdown = self.panels.segment_dropdown
        label = self._narrated.labels[index]
        if dropdown.value != label and label in self._option_segment:
            self._updating_dropdown = True
            dropdown.value = label  # type: ignore[misc]  # viser's handles do set values at run time
            self._updating_dropdown = False

    def segment_under_playhead(self) -> int | None:
        """Index of the last segment whose span holds the playhead, or None."""
        return self._narrated.segment_at(self.t)

    def _mark_current(self, *, force: bool = False) -> None:
        if self.links is not None:
            self.links.follow()  # the address bar on the tab's state
        current = self.segment_under_playhead()
        left = self.chosen is not None and not self._narrated.holds(self.chosen, self.t)
        if left:
            self.chosen = None  # playback has left the chosen segment: its highlight goes with it
        if current == self.current and not force and not left:
            return
        self.current = current
        self.panels.narration_md.content = self._narrated.page(
            chosen=self.chosen, current=current, only=self.found
        )
        if current is not None and self.panels.speak_checkbox.value:
            self.say(self.segments[current].text)
        if self.chosen is None:
            self._show_highlight(current)

    def _show_highlight(self, index: int | None) -> None:
        hl = None if index is None else self.segments[index].highlight
        if self._highlight_later:
            self._highlight_due = hl != self.scene.highlights.shown
        else:
            self.scene.highlight(hl, self.t)

    def _draw_highlight_soon(self) -> None:
        """The highlight a re-narration changed, in a batch of its own a moment after the GUI's.

        A batch with any 3D change waits in the browser for the next frame (hundreds of ms
        with software rendering); the narration's own batch is then shown at once.
        """
        if not self._highlight_due:
            return
        self._highlight_due = False
        self.client.flush()

        tab = weakref.ref(self)  # the timer must not keep a tab that has gone alive

        def draw() -> None:
            session = tab()
            if session is None or session.closed or session.app.departed(session.client.client_id):
                return
            with session._lock:
                if not session.closed:
                    session._show_highlight(session.chosen if session.chosen is not None else session.current)

        timer = threading.Timer(HIGHLIGHT_AFTER_S, draw)
        timer.daemon = True
        timer.start()

    def frame_segment(self) -> None:
        """Move the camera to see the highlighted segment's path and objects (says so when none is)."""
        with self._lock:
            points = self.scene.highlights.points(self.t)
        with self.client.atomic():
            framed = self.camera.frame(self.client.camera, points)
        if not framed:
            self.client.add_notification(
                "Nothing to frame", "choose a segment, or play to one", color="yellow"
            )

    # ----------------------------------------------------------------- voice
    def say(self, text: str) -> None:
        """Speak ``text`` in this page after what it is reading (synthesized here, played there)."""
        if self.closed:
            return
        self.spoken.append(text)
        self.speech.say(text)

    # ---------------------------------------------------------------- export
    def transcript(self, fmt: str) -> bytes:
        t_from, t_to, objects, levels = self.query()
        return self.app.narration.transcript(list(self.segments), fmt, t_from, t_to, objects, levels)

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
        panel = self.panels.ask
        if not question.strip():
            return
        llm = "default" if panel.style.value == ASK_STYLES[1] else "none"
        panel.answer.content = "_thinking…_"
        try:
            answer = narration.ask(question, llm)
        except ReviewAppError as exc:
            panel.answer.content = f"**{md(exc)}**"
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
        panel.answer.content = "\n".join(lines)
        if panel.speak.value:
            self.say(answer.text)
        if answer.levels is not None:
            self.set_levels(answer.levels.semantic, answer.levels.abstraction, answer.levels.specificity)
        highlight = narration.answer_highlight(answer)
        if spans:
            self.chosen = None
            self.seek(min(p.t_start for p in spans))
        self.scene.highlight(highlight, self.t)

    def set_levels(self, semantic: int, abstraction: int, specificity: int) -> None:
        """Move the three level sliders together, then narrate once."""
        p = self.panels
        self._setting_levels = True
        try:
            for slider, value in (
                (p.e_slider, semantic),
                (p.a_slider, abstraction),
                (p.s_slider, specificity),
            ):
                slider.value = int(value)  # type: ignore[misc]  # viser's handles do set values at run time
        finally:
            self._setting_levels = False
        self.renarrate()
