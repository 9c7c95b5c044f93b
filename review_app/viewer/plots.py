"""The Plots panel's data: base and TCP speeds, gripper openings and the playhead, on clock time.

uPlot (viser's ``add_uplot``) reads its x axis as epoch seconds on a time scale, so the
x values are the episode's own clock (not seconds from its start, which uPlot shows as
1 January 1970); a log without a wall clock (simulation time) gets a plain seconds axis. uPlot takes NaN for a number: one NaN anywhere makes a series' range
NaN and nothing is drawn, so no NaN is ever sent: a gap in a speed is bridged by
straight-line interpolation, and the playhead is a series of its own on a fixed 0-1
scale that sits below the plot (-1) except for one vertical stroke at the playhead.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import viser.uplot

from review_app.clock import has_wall_clock
from review_app.errors import ReviewAppError
from review_app.viewer.replay import Replay

__all__ = ["LANES", "MAX_POINTS", "Lanes", "PlotSeries", "plot_series"]

#: The most samples a plot is sent (the path grid is thinned to this).
MAX_POINTS = 1200
#: Where the playhead series sits when it is not the playhead: below its 0-1 scale, off the plot.
_OFF = -1.0

_SPEED_COLOURS = ("#3050e0", "#e03030", "#20a040", "#c06000")
_GRIPPER_COLOURS = ("#a040c0", "#00a0a0")


def _finite(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``y`` with NaN and infinities bridged by straight lines (all zero when nothing is known)."""
    y = np.asarray(y, dtype=float)
    known = np.isfinite(y)
    if known.all():
        return y
    if not known.any():
        return np.zeros_like(y)
    return np.interp(t, t[known], y[known])


@dataclass(frozen=True)
class PlotSeries:
    """What the Plots panel draws: one time grid (epoch s) and named series on it."""

    t: np.ndarray
    #: (label, values, colour, scale) per series: scale "y" is m/s, "open" is 0 (closed) to 1 (open).
    series: tuple[tuple[str, np.ndarray, str, str], ...]
    #: Whether ``t`` is wall-clock time (a time axis); else a log's own seconds (simulation time).
    wall_clock: bool = True
    #: The x range the chart shows (the timeline's window), or None: the data's.
    x_range: tuple[float, float] | None = None

    @cached_property
    def _top(self) -> float:
        return max((float(np.max(y)) for _, y, _, s in self.series if s == "y" and y.size), default=1.0)

    def uplot_series(self) -> tuple[viser.uplot.Series, ...]:
        """uPlot's series options, in the order :meth:`data` gives the arrays."""
        out = [viser.uplot.Series(label="clock" if self.wall_clock else "simulation s")]
        for label, _, colour, scale in self.series:
            out.append(viser.uplot.Series(label=label, stroke=colour, width=1.5, scale=scale))
        out.append(viser.uplot.Series(label="playhead", stroke="#000000", width=2, scale="playhead"))
        return tuple(out)

    def uplot_scales(self) -> dict[str, viser.uplot.Scale]:
        """A time x axis, m/s on the left, the 0-1 gripper opening on the right, the fixed playhead."""
        return {
            "x": viser.uplot.Scale(time=self.wall_clock)
            if self.x_range is None
            else viser.uplot.Scale(time=self.wall_clock, auto=False, range=self.x_range),
            "y": viser.uplot.Scale(auto=True),
            "open": viser.uplot.Scale(auto=False, range=(0.0, 1.05)),
            "playhead": viser.uplot.Scale(auto=False, range=(0.0, 1.0)),
        }

    def uplot_axes(self) -> tuple[viser.uplot.Axis, ...]:
        axes = [viser.uplot.Axis(), viser.uplot.Axis(scale="y", label="m/s")]
        if any(scale == "open" for *_, scale in self.series):
            axes.append(viser.uplot.Axis(scale="open", side=1, label="gripper open", grid={"show": False}))
        return tuple(axes)

    def data(self, t_playhead: float) -> tuple[np.ndarray, ...]:
        """The arrays for uPlot: x, each series, then the playhead's vertical stroke at ``t_playhead``."""
        t = self.t
        head_t = float(np.clip(t_playhead, t[0], t[-1])) if t.size else float(t_playhead)
        k = int(np.searchsorted(t, head_t))
        inserted = np.full(4, head_t)
        t_out = np.insert(t, k, inserted)
        out = [t_out]
        for _, y, _, _ in self.series:
            at = float(np.interp(head_t, t, y)) if t.size else 0.0
            out.append(np.insert(y, k, np.full(4, at)))
        head = np.full(t_out.shape, _OFF)
        head[k : k + 4] = (_OFF, 0.0, 1.0, _OFF)
        out.append(head)
        return tuple(out)


def plot_series(
    replay: Replay,
    *,
    max_points: int = MAX_POINTS,
    t_from: float | None = None,
    t_to: float | None = None,
) -> PlotSeries:
    """Base speed, each hand's TCP speed and gripper opening, on the replay's path grid (thinned).

    With ``t_from`` and ``t_to`` (the timeline's window), only the samples from one before
    ``t_from`` to one after ``t_to``, thinned to ``max_points``, and the chart's x range is the window.
    """
    r = replay
    speeds = r.speed_series()
    k0, k1 = 0, r.path_t.size
    if t_from is not None and t_to is not None:
        k0 = max(int(np.searchsorted(r.path_t, t_from, side="right")) - 1, 0)
        k1 = min(int(np.searchsorted(r.path_t, t_to, side="left")) + 1, r.path_t.size)
    picked = slice(k0, k1, max(1, int(np.ceil((k1 - k0) / max_points))))
    t = np.asarray(r.path_t[picked], dtype=float)
    series: list[tuple[str, np.ndarray, str, str]] = [
        ("base m/s", _finite(t, speeds["base"][picked]), _SPEED_COLOURS[0], "y")
    ]
    for k, hand in enumerate(r.tcp_paths):
        colour = _SPEED_COLOURS[(k + 1) % len(_SPEED_COLOURS)]
        series.append((f"TCP {hand} m/s", _finite(t, speeds[f"tcp_{hand}"][picked]), colour, "y"))
    overview = r.overview
    for k, hand in enumerate(r.robot.hands):
        try:
            opening = r.robot.gripper_opening(overview.joint_names, overview.path_joints[picked], hand)
        except ReviewAppError:
            continue  # the log lacks this gripper's joint: nothing to draw for it
        colour = _GRIPPER_COLOURS[k % len(_GRIPPER_COLOURS)]
        series.append((f"{hand} gripper open", _finite(t, opening), colour, "open"))
    for _, y, _, _ in series:
        y.setflags(write=False)
    t.setflags(write=False)
    x_range = (float(t_from), float(t_to)) if t_from is not None and t_to is not None else None
    return PlotSeries(t=t, series=tuple(series), wall_clock=has_wall_clock(r.t_start), x_range=x_range)


#: The timeline's lanes, top to bottom: (label, kinds of timeline marks drawn in it, colour).
LANES = (
    ("plan steps", ("action",), "#3050e0"),
    ("narration", (), "#202020"),
    ("grasps / releases", ("grasp", "release"), "#e03030"),
    ("causal events", ("causal",), "#c06000"),
    ("bookmarks", (), "#9020c0"),
)
_NARRATION_LANE = 1
#: Reviewers' bookmarks: each a bar over its span (a line through every x inside it), not points.
_BOOKMARK_LANE = 4


@dataclass(frozen=True)
class Lanes:
    """The timeline's lanes chart: one row of points per lane, on clock time (uPlot, zoom by dragging).

    Every item is a point at its time in its lane's row; a lane has no value (NaN, not
    drawn) at the other lanes' times. The y scale is fixed, so NaN never reaches a range.
    """

    marks_t: np.ndarray
    marks_lane: np.ndarray
    #: Whether the times are wall-clock time (a time axis); else a log's own seconds.
    wall_clock: bool = True
    #: Rows of NaN :meth:`data` adds after the lanes, for series drawn over them (the timeline's playhead).
    overlays: int = 0

    @classmethod
    def of(cls, replay: Replay) -> Lanes:
        lane_of = {kind: k for k, (_, kinds, _) in enumerate(LANES) for kind in kinds}
        marks = [(m.t, lane_of[m.kind]) for m in replay.timeline_marks() if m.kind in lane_of]
        return cls(
            np.array([t for t, _ in marks], dtype=float),
            np.array([k for _, k in marks], dtype=int),
            wall_clock=has_wall_clock(replay.t_start),
        )

    def uplot_series(self) -> tuple[viser.uplot.Series, ...]:
        out = [viser.uplot.Series(label="clock" if self.wall_clock else "simulation s")]
        for k, (label, _, colour) in enumerate(LANES):
            if k == _BOOKMARK_LANE:
                out.append(
                    viser.uplot.Series(
                        label=label, stroke=colour, width=6, points={"show": False}, scale="lane"
                    )
                )
                continue
            out.append(
                viser.uplot.Series(
                    label=label,
                    stroke="rgba(0,0,0,0)",
                    points={"show": True, "size": 7, "fill": colour, "stroke": colour},
                    scale="lane",
                )
            )
        return tuple(out)

    def uplot_scales(self) -> dict[str, viser.uplot.Scale]:
        return {
            "x": viser.uplot.Scale(time=self.wall_clock),
            "lane": viser.uplot.Scale(auto=False, range=(-0.5, len(LANES) - 0.5)),
        }

    def data(
        self,
        segment_starts: np.ndarray,
        t_start: float,
        t_stop: float,
        bookmarks: Sequence[tuple[float, float]] = (),
    ) -> tuple[np.ndarray, ...]:
        """x (the episode's ends and every item's time, sorted) and each lane's row (NaN off its items).

        ``bookmarks`` are (from, to) spans: their lane has a value at every x inside one.
        """
        ends = np.array([t for span in bookmarks for t in span], dtype=float)
        times = np.concatenate([[t_start, t_stop], self.marks_t, segment_starts, ends])
        lanes = np.concatenate(
            [[-1, -1], self.marks_lane, np.full(len(segment_starts), _NARRATION_LANE), np.full(ends.size, -1)]
        ).astype(int)
        order = np.argsort(times, kind="stable")
        times, lanes = times[order], lanes[order]
        rows = []
        for k in range(len(LANES)):
            row = np.full(times.shape, np.nan)
            row[lanes == k] = len(LANES) - 1 - k  # the first lane on top
            if k == _BOOKMARK_LANE:
                for t0, t1 in bookmarks:
                    row[(times >= t0) & (times <= t1)] = len(LANES) - 1 - k
            rows.append(row)
        rows += [np.full(times.shape, np.nan) for _ in range(self.overlays)]
        return (times, *rows)
