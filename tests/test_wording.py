"""Errors for the page: epoch seconds read as clock times."""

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
