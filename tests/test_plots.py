"""The Plots panel's data: never a NaN for uPlot, the playhead where the robot is, lanes per kind."""

import numpy as np

from review_app.viewer.plots import LANES, Lanes, PlotSeries, _finite


def test_a_gap_in_a_speed_is_bridged_not_sent_as_nan():
    t = np.arange(5.0)
    assert _finite(t, np.array([np.nan, 1.0, np.nan, 3.0, np.inf])).tolist() == [1.0, 1.0, 2.0, 3.0, 3.0]
    assert _finite(t, np.full(5, np.nan)).tolist() == [0.0] * 5


def test_the_playhead_is_one_vertical_stroke_at_its_time_and_the_series_read_through_it():
    t = np.array([100.0, 101.0, 102.0, 103.0])
    plot = PlotSeries(t=t, series=(("base m/s", np.array([0.0, 1.0, 2.0, 3.0]), "#000", "y"),))
    x, base, head = plot.data(101.5)
    assert not np.isnan(np.concatenate([x, base, head])).any()
    assert np.all(np.diff(x) >= 0)
    assert x[head >= 0].tolist() == [101.5, 101.5]  # from the bottom (0) to the top (1) of its scale
    assert sorted(head[head >= 0].tolist()) == [0.0, 1.0]
    assert base[x == 101.5].tolist() == [1.5] * 4  # the speed at the playhead, interpolated
    # a playhead past the end is drawn at the end
    x, _, head = plot.data(500.0)
    assert x[head >= 0].tolist() == [103.0, 103.0]


def test_a_log_without_a_wall_clock_gets_a_seconds_axis_not_1970():
    plot = PlotSeries(t=np.arange(3.0), series=(), wall_clock=False)
    assert plot.uplot_scales()["x"]["time"] is False
    assert plot.uplot_series()[0]["label"] == "simulation s"
    assert PlotSeries(t=np.arange(3.0), series=()).uplot_scales()["x"]["time"] is True


def test_lanes_put_each_item_in_its_row_and_nothing_else_there():
    lanes = Lanes(marks_t=np.array([10.0, 12.0]), marks_lane=np.array([0, 2]))
    x, *rows = lanes.data(np.array([11.0, 13.0]), 0.0, 20.0)
    assert x.tolist() == [0.0, 10.0, 11.0, 12.0, 13.0, 20.0]
    assert len(rows) == len(LANES)
    top = len(LANES) - 1
    assert [float(v) for v in x[~np.isnan(rows[0])]] == [10.0] and set(rows[0][~np.isnan(rows[0])]) == {top}
    assert x[~np.isnan(rows[1])].tolist() == [11.0, 13.0]  # the narration's segment starts
    assert x[~np.isnan(rows[2])].tolist() == [12.0]
    assert np.isnan(rows[3]).all()


def test_the_bookmarks_lane_is_a_bar_over_each_span():
    lanes = Lanes(marks_t=np.array([10.0, 12.0]), marks_lane=np.array([0, 2]))
    x, *rows = lanes.data(np.array([11.0]), 0.0, 20.0, bookmarks=[(9.0, 11.5), (15.0, 16.0)])
    assert x.tolist() == [0.0, 9.0, 10.0, 11.0, 11.5, 12.0, 15.0, 16.0, 20.0]
    marks = rows[LANES.index(("bookmarks", (), "#9020c0"))]
    assert x[~np.isnan(marks)].tolist() == [9.0, 10.0, 11.0, 11.5, 15.0, 16.0]  # every x inside a span
    assert set(marks[~np.isnan(marks)]) == {0}  # the bottom lane
    assert x[~np.isnan(rows[0])].tolist() == [10.0]  # the other lanes keep only their items
    series = lanes.uplot_series()
    assert series[-1]["label"] == "bookmarks" and series[-1]["points"] == {"show": False}
