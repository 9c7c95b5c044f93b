"""The timeline's window and what its lanes chart draws in it: pure functions, no viser.

A :class:`Window` is the span of the episode the lanes chart shows, from the whole
episode down to :data:`MIN_SPAN_S`. Each lane's items inside it are grouped into
:class:`Cluster` s: items closer than :data:`CLUSTER_PX` (on a chart
:data:`CHART_PX` wide) become one point whose text says how many and which, so every
item is drawn at every zoom. :func:`chart_data` turns the clusters, the bookmark bars,
the playhead, the query's range and the selection into uPlot's arrays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "CHART_PX",
    "CLUSTER_PX",
    "MIN_SPAN_S",
    "OVERLAYS",
    "PICK_PX",
    "Cluster",
    "LaneItem",
    "Window",
    "chart_data",
    "clusters",
    "lane_at",
    "pick",
    "pick_span",
]

#: The shortest window (s).
MIN_SPAN_S = 1.0
#: The lanes chart's width in CSS px until the page says (each pointer event carries it):
#: the docked Plots panel is about this wide. Cluster and pick radii are in these px.
CHART_PX = 320.0
#: Items closer than this (px) are drawn as one point.
CLUSTER_PX = 6.0
#: A click this close (px) to an item of the clicked lane seeks to the item.
PICK_PX = 6.0
#: Where a window moved to follow the playhead puts it (fraction of the span from the left).
FOLLOW_AT = 0.1
#: The series drawn over the lanes, after them, on the 0-1 ``mark`` scale: label, colour, fill.
OVERLAYS = (
    ("playhead", "#000000", None),
    ("query range", "#20a040", "rgba(32,160,64,0.10)"),
    ("selection", "#3050e0", "rgba(48,80,224,0.18)"),
)
#: How many items a cluster's text names before it says "…".
NAMED_IN_CLUSTER = 6


@dataclass(frozen=True)
class Window:
    """The span the lanes chart shows (epoch s), inside the episode's ``t_start``..``t_stop``."""

    x0: float
    x1: float
    t_start: float
    t_stop: float

    @classmethod
    def whole(cls, t_start: float, t_stop: float) -> Window:
        return cls(t_start, max(t_stop, t_start + 1e-3), t_start, t_stop)

    @property
    def span(self) -> float:
        return self.x1 - self.x0

    @property
    def is_whole(self) -> bool:
        return self.x0 <= self.t_start + 1e-9 and self.x1 >= self.t_stop - 1e-9

    def spanning(self, x0: float, x1: float) -> Window:
        """The window ``x0``..``x1``, made at least :data:`MIN_SPAN_S` long (or the whole
        episode when it is shorter), at most the episode, and moved inside it."""
        whole = max(self.t_stop - self.t_start, 1e-3)
        span = min(max(x1 - x0, min(MIN_SPAN_S, whole)), whole)
        middle = 0.5 * (x0 + x1)
        start = min(max(middle - 0.5 * span, self.t_start), self.t_start + whole - span)
        return Window(start, start + span, self.t_start, self.t_stop)

    def zoomed(self, factor: float, *, about: float | None = None) -> Window:
        """The span times ``factor`` (< 1 zooms in), keeping ``about`` (default the middle) where it is."""
        at = 0.5 * (self.x0 + self.x1) if about is None else min(max(about, self.x0), self.x1)
        fraction = (at - self.x0) / self.span if self.span > 0 else 0.5
        whole = max(self.t_stop - self.t_start, 1e-3)
        span = min(max(self.span * factor, min(MIN_SPAN_S, whole)), whole)
        x0 = at - fraction * span
        x0 = min(max(x0, self.t_start), self.t_start + whole - span)
        return Window(x0, x0 + span, self.t_start, self.t_stop)

    def panned(self, fraction: float) -> Window:
        """Moved by ``fraction`` of its span (negative: earlier), stopping at the episode's ends."""
        shift = fraction * self.span
        return self.spanning(self.x0 + shift, self.x1 + shift)

    def around(self, t: float, span: float) -> Window:
        """``span`` seconds centred on ``t`` (moved inside the episode)."""
        return self.spanning(t - 0.5 * span, t + 0.5 * span)

    def holds(self, t: float) -> bool:
        return self.x0 - 1e-9 <= t <= self.x1 + 1e-9

    def following(self, t: float) -> Window:
        """This window when it holds ``t``; else one as long that starts just before ``t``."""
        if self.holds(t):
            return self
        x0 = t - FOLLOW_AT * self.span
        return self.spanning(x0, x0 + self.span)

    def seconds_per_px(self, chart_px: float = CHART_PX) -> float:
        """Seconds per CSS px on a chart ``chart_px`` wide showing this window."""
        return self.span / max(chart_px, 1.0)


@dataclass(frozen=True)
class LaneItem:
    """One thing drawn on a lane: its time (epoch s), its sentence, and its end for a span."""

    t: float
    text: str
    t_to: float | None = None


@dataclass(frozen=True)
class Cluster:
    """Items of one lane drawn as one point, at the first one's time."""

    lane: int
    items: tuple[LaneItem, ...]

    @property
    def t(self) -> float:
        return self.items[0].t

    @property
    def text(self) -> str:
        """The item's sentence, or ``N items: a; b; …`` for several."""
        if len(self.items) == 1:
            return self.items[0].text
        named = "; ".join(item.text for item in self.items[:NAMED_IN_CLUSTER])
        more = "; …" if len(self.items) > NAMED_IN_CLUSTER else ""
        return f"{len(self.items)} items: {named}{more}"


def clusters(
    times: np.ndarray, texts: Sequence[str], window: Window, *, lane: int, radius_s: float
) -> list[Cluster]:
    """The items of one lane inside ``window`` (``times`` sorted), grouped while each lies
    within ``radius_s`` of its group's first item."""
    k0 = int(np.searchsorted(times, window.x0 - 1e-9, side="left"))
    k1 = int(np.searchsorted(times, window.x1 + 1e-9, side="right"))
    out: list[Cluster] = []
    group: list[LaneItem] = []
    for k in range(k0, k1):
        t = float(times[k])
        if group and t - group[0].t > radius_s:
            out.append(Cluster(lane, tuple(group)))
            group = []
        group.append(LaneItem(t, texts[k]))
    if group:
        out.append(Cluster(lane, tuple(group)))
    return out


def pick(found: Sequence[Cluster], t: float, *, radius_s: float) -> Cluster | None:
    """The cluster nearest ``t`` within ``radius_s``, or None."""
    best = min(found, key=lambda c: abs(c.t - t), default=None)
    return best if best is not None and abs(best.t - t) <= radius_s else None


def pick_span(spans: Sequence[LaneItem], t: float, *, radius_s: float) -> LaneItem | None:
    """The span (an item with ``t_to``) holding ``t``, or whose start is within ``radius_s``; the
    shortest such one."""
    hits = [s for s in spans if s.t - radius_s <= t <= (s.t_to if s.t_to is not None else s.t) + radius_s]
    return min(hits, key=lambda s: (s.t_to or s.t) - s.t, default=None)


#: Where a bar's line goes at each of its ends: far below the lanes' fixed scale, off the chart.
BAR_OFF = -1.0e3


def chart_data(
    lanes: Sequence[Sequence[Cluster]],
    window: Window,
    *,
    bars: Sequence[LaneItem] = (),
    bar_lane: int | None = None,
    playhead: float | None = None,
    query: tuple[float, float] | None = None,
    selection: tuple[float, float] | None = None,
) -> tuple[np.ndarray, ...]:
    """uPlot's arrays: x, a row per lane (its row number where it has a point, NaN elsewhere),
    then the :data:`OVERLAYS` on a 0-1 scale.

    Lane ``k`` of ``n`` sits at ``n - 1 - k`` (the first on top). ``bars`` (spans, e.g. bookmarks)
    are drawn in ``bar_lane`` as a line through every x inside them, dropping off the chart
    (:data:`BAR_OFF`) at each end: the browser skips a NaN, so the line would otherwise run on
    from one bar to the next. The playhead is a
    vertical stroke; the query range and the selection are filled bands, each cut to the window.
    The window's ends are always in x, so uPlot's x range is exactly the window.
    """
    n = len(lanes)
    series_playhead, series_query, series_selection = n + 1, n + 2, n + 3
    entries: list[tuple[float, int, float]] = [(window.x0, 0, math.nan), (window.x1, 0, math.nan)]
    for k, found in enumerate(lanes):
        entries += [(c.t, k + 1, float(n - 1 - k)) for c in found]
    cut_bars = []
    if bar_lane is not None:
        for bar in bars:
            a0, a1 = max(bar.t, window.x0), min(bar.t_to if bar.t_to is not None else bar.t, window.x1)
            if a0 <= a1:
                cut_bars.append((a0, a1))
                entries += [
                    (a0, -(bar_lane + 1), BAR_OFF),  # (sorted before the bar's first point)
                    (a0, bar_lane + 1, float(n - 1 - bar_lane)),
                    (a1, bar_lane + 1, float(n - 1 - bar_lane)),
                    (a1, -(bar_lane + 1), BAR_OFF),
                ]
    if playhead is not None and window.holds(playhead):
        entries += [(playhead, series_playhead, 0.0), (playhead, series_playhead, 1.0)]
    for series, span in ((series_query, query), (series_selection, selection)):
        if span is None:
            continue
        a0, a1 = max(span[0], window.x0), min(span[1], window.x1)
        if a0 < a1:
            entries += [(a0, series, 0.0), (a0, series, 1.0), (a1, series, 1.0), (a1, series, 0.0)]
    x = np.array([e[0] for e in entries], dtype=float)
    order = np.argsort(x, kind="stable")
    x = x[order]
    rows = np.full((n + len(OVERLAYS), x.size), np.nan)
    for column, k in enumerate(order.tolist()):
        _, series, value = entries[k]
        if series > 0:
            rows[series - 1, column] = value
    if bar_lane is not None:
        for a0, a1 in cut_bars:
            rows[bar_lane, (x >= a0) & (x <= a1)] = float(n - 1 - bar_lane)
        for column, k in enumerate(order.tolist()):
            if entries[k][1] < 0:  # each bar's ends: off the chart, so that bars stay apart
                rows[bar_lane, column] = BAR_OFF
    return (x, *rows)


def lane_at(row: float, n_lanes: int) -> int:
    """The lane under a pointer ``row`` of the way down the chart (0 top, 1 bottom)."""
    return min(max(int(row * n_lanes), 0), n_lanes - 1)
