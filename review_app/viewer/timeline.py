"""A tab's timeline: the lanes chart's window (zoom, pan, follow), its clicks, hovers and drags.

The lanes chart (plan steps, narration segments, grasps/releases, causal events, and
bookmarks where the app keeps them) shows a :class:`~review_app.viewer.timeline_lanes.Window`
of the episode, from all of it down to one second. Its x range is the server's: the
chart's x scale is fixed to the window (uPlot's own drag zoom is off) and the page bridge
(:mod:`review_app.viewer.bridge`) sends pointer events with times computed from the same
range. So:

- the zoom buttons, the wheel over the chart (about the pointer), the pan buttons and the
  keys (:mod:`review_app.viewer.keys`) set the window; playback moves it on when the
  playhead leaves it;
- a click on an item (the nearest of the clicked lane within a few px) seeks to it, a click
  on empty space seeks to that time; hovering shows the item's sentence;
- a drag selects a time range, drawn as a band, and shows the Selection row: "zoom to
  selection", "use as query range" (the narration then covers it), "clear".

Other features add to the Selection row with :meth:`Timeline.add_selection_action`::

    session.timeline.add_selection_action("bookmark this range", lambda t0, t1: ...)

The callback gets the selection's ends (epoch s); :attr:`Timeline.selection` is the current
one (None when nothing is selected). Whatever changes what the lanes show (the narration,
bookmarks) calls :meth:`Timeline.redraw`: the Timeline is the one writer of the lanes
chart's data, cut to its window and clustered.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import viser
import viser.uplot

from review_app.clock import has_wall_clock, shown_time
from review_app.viewer.plots import LANES, Lanes, PlotSeries, plot_series
from review_app.viewer.replay import Replay
from review_app.viewer.timeline_lanes import (
    CHART_PX,
    CLUSTER_PX,
    OVERLAYS,
    PICK_PX,
    Cluster,
    LaneItem,
    Window,
    chart_data,
    clusters,
    lane_at,
    pick,
    pick_span,
)

__all__ = [
    "LANES_TITLE",
    "PLOTS_TITLE",
    "ONE_MINUTE_S",
    "STRIP_PAD",
    "STRIP_WIDTH",
    "Timeline",
    "TimelineControls",
    "add_lanes_chart",
    "add_timeline_controls",
]

#: The lanes chart's uPlot title (the page bridge finds the chart by it).
LANES_TITLE = "Timeline"
#: The speeds-and-grippers chart's uPlot title; it shows the same window as the lanes.
PLOTS_TITLE = "Speeds and grippers"
#: The charts whose pointer events the page sends: the name in events, and the uPlot title.
_CHARTS = {"lanes": LANES_TITLE, "plot": PLOTS_TITLE}
ONE_MINUTE_S = 60.0
#: Zoom factor of a button or key press (and of 200 px of wheel).
ZOOM_STEP = 2.0
#: Pan step of a button or key press (fraction of the window).
PAN_STEP = 0.5
#: The shortest drag that selects (s); shorter ones are taken as clicks.
MIN_SELECTION_S = 0.05
#: The timeline's strip floats across the bottom of the 3D view (viser docks panels to the left
#: and right edges only), this far (px) from the view's edges, as wide as the view once the page
#: has told its width (:data:`STRIP_WIDTH` until then), never narrower than :data:`MIN_STRIP_PX`.
STRIP_PAD = 15
STRIP_WIDTH = 590
MIN_STRIP_PX = 320
_KIND_WORDS = {"action": "plan step", "grasp": "", "release": "", "causal": "event"}
_BOOKMARK_LANE = next((k for k, (label, _, _) in enumerate(LANES) if label == "bookmarks"), None)

SelectionAction = Callable[[float, float], object]


@dataclass(frozen=True)
class TimelineControls:
    """The window's controls above the lanes chart and the Selection row (hidden until a drag)."""

    window_md: viser.GuiMarkdownHandle
    zoom: viser.GuiButtonGroupHandle
    pan: viser.GuiButtonGroupHandle
    selection_folder: viser.GuiFolderHandle
    selection_md: viser.GuiMarkdownHandle
    zoom_to_selection: viser.GuiButtonHandle
    use_as_query: viser.GuiButtonHandle
    clear_selection: viser.GuiButtonHandle
    #: Shows the keyboard shortcuts' help overlay (as "?" does).
    help: viser.GuiButtonHandle


ZOOM_LABELS = ("− out", "+ in", "1 min", "all")
PAN_LABELS = ("◀ earlier", "later ▶")


def add_timeline_controls(
    gui: viser.GuiApi, replay: Replay, lanes: Lanes
) -> tuple[TimelineControls, viser.GuiUplotHandle]:
    """Add the window's controls, the lanes chart and the Selection row under it (call inside
    the container that is to hold them)."""
    window_md = gui.add_markdown("")
    zoom = gui.add_button_group("zoom", ZOOM_LABELS)
    pan = gui.add_button_group("pan", PAN_LABELS)
    chart = add_lanes_chart(gui, replay, lanes)
    help_button = gui.add_button("Keyboard shortcuts (?)", icon=viser.Icon.KEYBOARD)
    with gui.add_folder("Selection", visible=False) as folder:
        selection_md = gui.add_markdown("")
        zoom_to = gui.add_button("Zoom to selection", icon=viser.Icon.ZOOM_IN)
        use = gui.add_button("Use as query range", icon=viser.Icon.FILTER)
        clear = gui.add_button("Clear selection", icon=viser.Icon.X)
    controls = TimelineControls(window_md, zoom, pan, folder, selection_md, zoom_to, use, clear, help_button)
    return controls, chart


def lanes_scales(lanes: Lanes, window: Window) -> dict[str, viser.uplot.Scale]:
    """The lanes chart's scales: x fixed to the window, the lanes' rows, the overlays' 0-1."""
    return {
        **lanes.uplot_scales(),
        "x": viser.uplot.Scale(time=lanes.wall_clock, auto=False, range=(window.x0, window.x1)),
        "mark": viser.uplot.Scale(auto=False, range=(0.0, 1.0)),
    }


def lanes_series(lanes: Lanes) -> tuple[viser.uplot.Series, ...]:
    """The lanes' series, then the playhead, the query range and the selection."""
    out = list(lanes.uplot_series())
    for label, colour, fill in OVERLAYS:
        if fill is None:
            out.append(
                viser.uplot.Series(label=label, stroke=colour, width=2, scale="mark", points={"show": False})
            )
        else:
            out.append(
                viser.uplot.Series(
                    label=label,
                    stroke=colour,
                    width=1,
                    fill=fill,
                    fillTo=0.0,
                    spanGaps=True,
                    scale="mark",
                    points={"show": False},
                )
            )
    return tuple(out)


def add_lanes_chart(gui: viser.GuiApi, replay: Replay, lanes: Lanes) -> viser.GuiUplotHandle:
    """The lanes chart over the whole episode, its x range the server's (no drag zoom)."""
    window = Window.whole(replay.t_start, replay.t_stop)
    return gui.add_uplot(
        chart_data([() for _ in LANES], window),
        series=lanes_series(lanes),
        scales=lanes_scales(lanes, window),
        axes=(viser.uplot.Axis(), viser.uplot.Axis(scale="lane", show=False)),
        cursor={"drag": {"x": False, "y": False, "setScale": False}, "sync": {"key": "review-timeline"}},
        legend={"live": False},
        title=LANES_TITLE,
        height=130,
    )


class TimelineSession(Protocol):
    """What the timeline needs of its tab (:class:`~review_app.viewer.session.Session`)."""

    replay: Replay
    client: viser.ClientHandle
    t: float
    playing: bool
    chosen: int | None
    segments: tuple
    panels: Any
    bridge: Any
    app: Any

    def request_seek(
        self, t: float | None = None, *, delta: float = 0.0, from_slider: bool = False
    ) -> None: ...

    def query(self) -> tuple[float, float, tuple[str, ...], tuple[int, int, int]]: ...


def _lane_items(replay: Replay) -> list[tuple[np.ndarray, tuple[str, ...]]]:
    """Each lane's marks from the replay: times (sorted) and sentences (the narration lane empty)."""
    lane_of = {kind: k for k, (_, kinds, _) in enumerate(LANES) for kind in kinds}
    found: list[list[tuple[float, str]]] = [[] for _ in LANES]
    for m in replay.timeline_marks():
        if m.kind in lane_of:
            words = _KIND_WORDS.get(m.kind, "")
            found[lane_of[m.kind]].append((m.t, f"{words}: {m.label}" if words else m.label))
    out = []
    for items in found:
        items.sort(key=lambda item: item[0])
        out.append((np.array([t for t, _ in items], dtype=float), tuple(text for _, text in items)))
    return out


class Timeline:
    """One tab's timeline window, selection and lanes chart (see the module's docstring)."""

    def __init__(self, session: TimelineSession, controls: TimelineControls) -> None:
        self.session = session
        self.controls = controls
        r = session.replay
        self.window = Window.whole(r.t_start, r.t_stop)
        #: The selected range (epoch s) from the last drag, or None.
        self.selection: tuple[float, float] | None = None
        self._lock = threading.RLock()
        self._marks = _lane_items(r)
        self._drawn_window: Window | None = None
        self._clusters: list[list[Cluster]] = [[] for _ in LANES]
        self._clusters_key: tuple | None = None
        self._actions: list[tuple[str, SelectionAction]] = []
        #: The lanes chart's width in CSS px, as the page's last pointer event gave it.
        self.chart_px = CHART_PX
        #: The strip's width (px) last set from the page's 3D view width (None: not yet).
        self.strip_px: float | None = None
        #: The Plots chart's series over the window (recomputed when the window changes).
        self.plot_data: PlotSeries = session.panels.plot_data
        c = controls
        c.zoom.on_click(lambda event: self._zoom_pressed(event.target.value))
        c.pan.on_click(lambda event: self.pan(-1 if "earlier" in event.target.value else 1))
        c.zoom_to_selection.on_click(lambda _: self.zoom_to_selection())
        c.use_as_query.on_click(lambda _: self.use_selection_as_query())
        c.clear_selection.on_click(lambda _: self.select(None))
        b = session.bridge
        b.on("click", self.clicked)
        b.on("hover", self.hovered)
        b.on("drag", self.dragged)
        b.on("wheel", self.wheeled)
        b.on("viewport", self.viewport_changed)
        panel = getattr(session, "bookmarks", None)
        if panel is not None:  # told after the Bookmarks folder (subscribed first), so its marks are new
            panel.hub.subscribe(self.bookmarks_changed)
        self.redraw()

    def bookmarks_changed(self, _marks: object) -> None:
        """The app's bookmarks changed: draw their bars in the window."""
        self.redraw()

    # ------------------------------------------------------------------ window
    def set_window(self, window: Window) -> None:
        with self._lock:
            self.window = window
        self.redraw()

    def zoom(self, factor: float, *, about: float | None = None) -> None:
        """Zoom by ``factor`` (< 1: in) about ``about``, by default the playhead when it is in view."""
        with self._lock:
            w = self.window
            if about is None and w.holds(self.session.t):
                about = self.session.t
            self.set_window(w.zoomed(factor, about=about))

    def zoom_in(self) -> None:
        self.zoom(1 / ZOOM_STEP)

    def zoom_out(self) -> None:
        self.zoom(ZOOM_STEP)

    def minute(self) -> None:
        """One minute around the playhead."""
        self.set_window(self.window.around(self.session.t, ONE_MINUTE_S))

    def whole(self) -> None:
        r = self.session.replay
        self.set_window(Window.whole(r.t_start, r.t_stop))

    def pan(self, direction: int) -> None:
        """Move the window half its span earlier (-1) or later (1)."""
        self.set_window(self.window.panned(direction * PAN_STEP))

    def _zoom_pressed(self, label: str) -> None:
        {
            ZOOM_LABELS[0]: self.zoom_out,
            ZOOM_LABELS[1]: self.zoom_in,
            ZOOM_LABELS[2]: self.minute,
            ZOOM_LABELS[3]: self.whole,
        }[label]()

    def show(self, t: float) -> None:
        """The playhead at ``t``: the window moves on when ``t`` has left it, then the chart is redrawn."""
        with self._lock:
            self.window = self.window.following(t)
        self.redraw()

    # --------------------------------------------------------------- selection
    def select(self, span: tuple[float, float] | None) -> None:
        """Select ``span`` (epoch s, cut to the episode), or nothing; show or hide the Selection row."""
        r, c = self.session.replay, self.controls
        if span is not None:
            t0, t1 = max(min(span), r.t_start), min(max(span), r.t_stop)
            span = (t0, t1) if t1 - t0 >= MIN_SELECTION_S else None
        with self._lock:
            self.selection = span
            if span is not None:
                c.selection_md.content = (
                    f"{self._clock(span[0])} – {self._clock(span[1])} · {_duration(span[1] - span[0])}"
                )
            c.selection_folder.visible = span is not None
        self.redraw()

    def zoom_to_selection(self) -> None:
        if self.selection is not None:
            self.set_window(self.window.spanning(*self.selection))

    def use_selection_as_query(self) -> None:
        """Set the query's from/to to the selection (the narration then covers it)."""
        if self.selection is None:
            return
        r, slider = self.session.replay, self.session.panels.range_slider
        t0, t1 = self.selection
        lo = max(
            np.floor((t0 - r.t_start) * 10) / 10, 0.0
        )  # the slider's 0.1 s steps, covering the selection
        hi = min(np.ceil((t1 - r.t_start) * 10) / 10, float(slider.max))
        slider.value = (float(lo), float(hi))  # narrates (its on_update)

    def add_selection_action(self, label: str, action: SelectionAction) -> viser.GuiButtonHandle:
        """A button in the Selection row that calls ``action(t0, t1)`` with the selection's ends."""
        with self.controls.selection_folder:
            button = self.session.client.gui.add_button(label)

        def clicked(_event: Any) -> None:
            if self.selection is not None:
                action(*self.selection)

        button.on_click(clicked)
        self._actions.append((label, action))
        return button

    # ----------------------------------------------------------- page events
    def _radius_s(self, px: float) -> float:
        return px * self.window.seconds_per_px(self.chart_px)

    def _measured(self, event: dict) -> None:
        """Take the lanes chart's width from a pointer event; re-cluster when it changed by a tenth."""
        width = event.get("width")
        if event.get("plot") != "lanes" or not isinstance(width, (int, float)) or not 50 <= width <= 20_000:
            return
        if abs(width - self.chart_px) > 0.1 * self.chart_px:
            with self._lock:
                self.chart_px = float(width)
                self._clusters_key = None
            self.redraw()

    def viewport_changed(self, event: dict) -> None:
        """The page's 3D view or charts changed size: the strip as wide as the view, the lanes
        chart re-measured."""
        strip = max(MIN_STRIP_PX, float(event["width"]) - 2 * STRIP_PAD)
        if self.strip_px is None or abs(strip - self.strip_px) >= 4:
            self.strip_px = strip
            self.session.panels.timeline_panel.set_width(strip)
        lanes = event.get("plots", {}).get("lanes")
        if lanes is not None:
            self._measured({"plot": "lanes", "width": lanes})

    def item_at(self, t: float, row: float) -> tuple[int, Cluster | LaneItem | None]:
        """The lane under ``row`` and its item nearest ``t`` within :data:`PICK_PX`, if any."""
        lane = lane_at(row, len(LANES))
        radius = self._radius_s(PICK_PX)
        if lane == _BOOKMARK_LANE:
            return lane, pick_span(self._bookmarks(), t, radius_s=radius)
        with self._lock:
            found = self._clusters[lane]
        return lane, pick(found, t, radius_s=radius)

    def clicked(self, event: dict) -> None:
        """A click on the lanes: seek to the item clicked, else to the time clicked (on the plot: that time)."""
        if event.get("plot") not in _CHARTS:
            return
        self._measured(event)
        item = None
        if event["plot"] == "lanes":
            _, item = self.item_at(float(event["t"]), float(event.get("row") or 0.0))
        t = float(event["t"]) if item is None else item.t
        self.session.chosen = None
        self.session.request_seek(t)

    def hovered(self, event: dict) -> None:
        """The sentence of the item under the pointer as a tooltip (the time over empty space)."""
        if event.get("plot") != "lanes":
            return
        if event.get("t") is None:
            self.session.bridge.push(tooltip="")
            return
        self._measured(event)
        t = float(event["t"])
        lane, item = self.item_at(t, float(event.get("row") or 0.0))
        if item is None:
            text = self._clock(t)
        else:
            text = f"{self._clock(item.t)} · {LANES[lane][0]}\n{item.text}"
        self.session.bridge.push(tooltip=text)

    def dragged(self, event: dict) -> None:
        if event.get("plot") in _CHARTS:
            self.select((float(event["t0"]), float(event["t1"])))

    def wheeled(self, event: dict) -> None:
        """Scrolling over the lanes or the plot zooms about the pointer (down: out)."""
        if event.get("plot") not in _CHARTS:
            return
        dy = float(np.clip(float(event.get("dy", 0.0)), -400.0, 400.0))
        if dy:
            self.zoom(ZOOM_STEP ** (dy / 200.0), about=float(event["t"]))

    # ---------------------------------------------------------------- drawing
    def _bookmarks(self) -> list[LaneItem]:
        panel = getattr(self.session, "bookmarks", None)
        marks = getattr(panel, "marks", None) or ()
        return [
            LaneItem(
                b.t_from, f"bookmark: {b.name}" + (f" — {b.note}" if getattr(b, "note", "") else ""), b.t_to
            )
            for b in marks
        ]

    def lane_clusters(self, window: Window) -> list[list[Cluster]]:
        """Each lane's items inside ``window``, clustered at the chart's width (cached per window and narration)."""
        s = self.session
        narrated = getattr(s, "_narrated", None)
        if (
            self._clusters_key is not None
            and self._clusters_key[0] == window
            and self._clusters_key[1] is narrated
        ):
            return self._clusters
        radius = window.seconds_per_px(self.chart_px) * CLUSTER_PX
        out = []
        for k, (times, texts) in enumerate(self._marks):
            if LANES[k][0] == "narration" and narrated is not None:
                times, texts = narrated.starts, tuple(seg.text for seg in narrated.segments)
            out.append(clusters(times, texts, window, lane=k, radius_s=radius) if times.size else [])
        self._clusters, self._clusters_key = out, (window, narrated)
        return out

    def redraw(self) -> None:
        """Draw the lanes chart: the window's items clustered, the bookmarks, playhead, query and selection."""
        s = self.session
        if getattr(s, "closed", False):
            return
        p = s.panels
        t_from, t_to, _, _ = s.query()
        whole_query = t_from <= s.replay.t_start + 1e-6 and t_to >= s.replay.t_stop - 1e-6
        with self._lock:
            window = self.window
            found = self.lane_clusters(window)
            data = chart_data(
                found,
                window,
                bars=self._bookmarks(),
                bar_lane=_BOOKMARK_LANE,
                playhead=s.t,
                query=None if whole_query else (t_from, t_to),  # drawn once it is narrower
                selection=self.selection,
            )
            moved = window != self._drawn_window
            if moved:
                self.plot_data = plot_series(s.replay, t_from=window.x0, t_to=window.x1)
            plot = self.plot_data.data(s.t)
            with s.client.atomic():
                if moved:
                    self._drawn_window = window
                    p.lanes.scales = lanes_scales(p.lanes_data, window)
                    p.plot.scales = self.plot_data.uplot_scales()
                    s.bridge.push(
                        plots={
                            name: {"title": title, "x0": window.x0, "x1": window.x1}
                            for name, title in _CHARTS.items()
                        }
                    )
                    self.controls.window_md.content = self._window_text(window)
                p.lanes.data = data
                p.plot.data = plot

    def _clock(self, t: float) -> str:
        r = self.session.replay
        return shown_time(t, self.session.app.timezone, t_start=r.t_start, date=False)

    def _window_text(self, w: Window) -> str:
        r = self.session.replay
        zone = f" {self.session.app.timezone}" if has_wall_clock(r.t_start) else ""
        whole = " (whole episode)" if w.is_whole else ""
        return f"window `{self._clock(w.x0)}` – `{self._clock(w.x1)}`{zone} · {_duration(w.span)}{whole}"


def _duration(seconds: float) -> str:
    """``2 h 5 min``, ``3 min 20 s``, ``12.5 s``."""
    if seconds >= 3600:
        return f"{int(seconds // 3600)} h {int(seconds % 3600 // 60)} min"
    if seconds >= 60:
        return f"{int(seconds // 60)} min {int(seconds % 60)} s"
    return f"{seconds:.1f} s"
