"""Errors for the page: epoch seconds read as clock times."""

import pytest

from review_app.viewer.wording import in_clock_times

T0 = 1490757883.401  # 2017-03-28 23:24:43.401 in America/New_York


def test_epoch_seconds_in_an_error_read_as_clock_times_and_seconds_in():
    message = (
        "no records in the queried window (episode x-1490757883, from 1490757888.401, to 1490757916.801)"
    )
    said = in_clock_times(message, t_start=T0, t_stop=T0 + 33.4, timezone="America/New_York")
    assert said == (
        "no records in the queried window (episode x-1490757883, from 23:24:48.401 (5.0 s in), "
        "to 23:25:16.801 (33.4 s in))"
    )


def test_numbers_far_from_the_episode_stay_as_they_are():
    said = in_clock_times("got 5, id 1234567890, 1490757883.401", t_start=T0, t_stop=T0 + 10, timezone="UTC")
    assert said == "got 5, id 1234567890, 03:24:43.401 (0.0 s in)"


def test_a_typed_time_reads_as_seconds_offsets_or_clock_times():
    from review_app.viewer.wording import parse_time

    kw = {"t_start": T0, "t_stop": T0 + 33.39, "timezone": "America/New_York"}
    assert parse_time("12.5", **kw) == T0 + 12.5
    assert parse_time("+0:12", **kw) == T0 + 12
    assert parse_time("+0:00:20.5", **kw) == T0 + 20.5
    assert parse_time("23:24:50", **kw) == pytest.approx(T0 + 6.599, abs=1e-6)
    # an episode that crosses midnight: a clock time after it is on the next day
    day = {"t_start": T0, "t_stop": T0 + 7200, "timezone": "America/New_York"}
    assert parse_time("00:30", **day) == pytest.approx(T0 + 65 * 60 + 16.599, abs=1e-6)


def test_a_time_that_cannot_be_read_or_lies_outside_says_what_is_accepted():
    from review_app.errors import ReviewAppError
    from review_app.viewer.wording import parse_time

    kw = {"t_start": T0, "t_stop": T0 + 33.39, "timezone": "America/New_York"}
    with pytest.raises(
        ReviewAppError, match=r"cannot read 'soon' as a time: give seconds .* between 23:24:43 and"
    ):
        parse_time("soon", **kw)
    with pytest.raises(
        ReviewAppError, match=r"'12:00' is outside the episode, which runs from 23:24:43 to 23:25:16"
    ):
        parse_time("12:00", **kw)


def test_a_log_without_a_wall_clock_reads_h_mm_ss_as_time_into_it_and_says_so():
    from review_app.errors import ReviewAppError
    from review_app.viewer.wording import parse_time

    kw = {"t_start": 13.0, "t_stop": 13.0 + 95.0, "timezone": "UTC"}  # simulation seconds
    assert parse_time("1:05", **kw) == 13.0 + 65.0
    assert parse_time("0:01:05.5", **kw) == 13.0 + 65.5
    assert parse_time("+1:05", **kw) == 13.0 + 65.0
    with pytest.raises(
        ReviewAppError,
        match=r"'0:05:00' is outside the episode, which runs from \+0:00:00 to \+0:01:35 \(simulation",
    ):
        parse_time("0:05:00", **kw)
    with pytest.raises(
        ReviewAppError, match=r"cannot read 'noon' as a time: .* or h:mm:ss into it, between \+0:00:00"
    ):
        parse_time("noon", **kw)
