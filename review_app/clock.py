"""One clock: time zones, the memory's zone, time options and clock-time text.

Times inside review_app are epoch seconds; people see them on a wall clock of an IANA
timezone (``Europe/Berlin``). This module is the one place that turns one into the other:

- :func:`zone` looks a timezone name up; an unknown name is a :class:`TimezoneError`
  with one message, wherever the name came from (an episode, a log, a memory, a caller).
- :func:`memory_zone` is the zone of a memory, by one policy: **the zone of its latest
  episode** (the one that began last), UTC for an empty memory. That is the clock the
  robot lives on now, so a naive time a user types (``--at 2017-03-29T10:15``, ``--from``,
  ``--to``) or says ("yesterday", "at 11:24") means what the robot's own clock showed;
  a memory whose episodes all share a zone simply uses it. Each record and episode is
  still shown in its own episode's zone.
- :func:`parse_time_option` reads every time option of the command line: epoch seconds
  or an ISO date-time (naive: in the memory's zone), finite and inside
  :data:`TIME_RANGE_S` (``nan``, ``inf``, ``1e20`` are refused naming the option).
- :func:`local_time`, :func:`clock_text` and :func:`day_bounds` show and bound times on a
  zone's clock.
- :func:`shown_time` is how every view (``info``, the page's clock, ``narrate`` and ``records``
  headers) shows a time of a log: on the wall clock when the log has one, else as time
  elapsed since its start. The rule (:func:`has_wall_clock`): a log that starts before
  :data:`WALL_CLOCK_FROM_S` (2000-01-01 UTC) runs on simulation time (Gazebo starts near 0)
  or a clock never set, so its dates would be 1970's and mean nothing.
"""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Iterable
from typing import Protocol
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from review_app.errors import QueryError, TimezoneError

__all__ = [
    "TIME_RANGE_S",
    "ELAPSED_NOTE",
    "WALL_CLOCK_FROM_S",
    "ZonedEpisode",
    "clock_text",
    "day_bounds",
    "elapsed_text",
    "has_wall_clock",
    "local_time",
    "memory_zone",
    "parse_time_option",
    "shown_time",
    "zone",
]

#: The epoch seconds a time option accepts: the days every timezone can show (0001-01-02 to 9999-12-31 UTC).
TIME_RANGE_S = (
    dt.datetime(1, 1, 2, tzinfo=dt.UTC).timestamp(),
    dt.datetime(9999, 12, 31, tzinfo=dt.UTC).timestamp(),
)


def zone(name: str | dt.tzinfo) -> dt.tzinfo:
    """The timezone called ``name`` (an IANA name such as ``Europe/Berlin`` or ``UTC``); a tzinfo passes through.

    Raises:
        TimezoneError: ``name`` is not a timezone this machine knows.
    """
    if isinstance(name, dt.tzinfo):
        return name
    try:
        return ZoneInfo(name)
    except (ZoneInfoNotFoundError, ValueError, TypeError):
        raise TimezoneError(
            f"unknown timezone {name!r} (use an IANA name such as Europe/Berlin or UTC)"
        ) from None


class ZonedEpisode(Protocol):
    """What :func:`memory_zone` reads of an episode (a memory's ``EpisodeInfo``)."""

    @property
    def t_start(self) -> float: ...

    @property
    def timezone(self) -> str: ...


def memory_zone(episodes: Iterable[ZonedEpisode]) -> str:
    """The zone of a memory holding ``episodes``: its latest episode's (the one that began last), else UTC.

    Episodes that name no zone are passed over; of episodes that begin together, the later
    one listed wins.
    """
    latest: ZonedEpisode | None = None
    for e in episodes:
        if e.timezone and (latest is None or e.t_start >= latest.t_start):
            latest = e
    return latest.timezone if latest is not None else "UTC"


def parse_time_option(text: str | None, tz: str, what: str) -> float | None:
    """Epoch seconds or an ISO date-time (naive: in ``tz``); the one parser of every time option.

    Args:
        text: the option's value, or None when it was not given (None comes back).
        tz: the zone of a naive date-time, normally :func:`memory_zone` of the memory asked.
        what: the option's name, for the message (``--at``).

    Raises:
        QueryError: ``text`` is neither, or is not a finite time in :data:`TIME_RANGE_S`
            (``nan``, ``inf``, ``1e20``); the message names the option ``what`` and what is valid.
        TimezoneError: ``tz`` is unknown and ``text`` is a naive date-time.
    """
    if text is None:
        return None
    lo, hi = TIME_RANGE_S
    valid = (
        f"give epoch seconds from {lo:.0f} (0001-01-02T00:00Z) to {hi:.0f} (9999-12-31T00:00Z) "
        "or an ISO date-time (2017-03-28T23:24:48)"
    )
    try:
        value = float(text)
    except ValueError:
        try:
            when = dt.datetime.fromisoformat(text)
        except ValueError:
            raise QueryError(
                f"{what} {text!r} is neither epoch seconds nor an ISO date-time: {valid}"
            ) from None
        if when.tzinfo is None:
            when = when.replace(tzinfo=zone(tz))
        try:
            value = when.timestamp()
        except (OverflowError, ValueError):  # a date at the very edge of the calendar
            value = float("inf")
    if math.isnan(value):
        raise QueryError(f"{what} {text!r} is not a number: {valid}")
    if math.isinf(value):
        raise QueryError(f"{what} {text!r} is infinite: {valid}")
    if not lo <= value <= hi:
        raise QueryError(f"{what} {text!r} is out of range: {valid}")
    return value


def local_time(t: float, tz: str | dt.tzinfo) -> dt.datetime:
    """Epoch seconds ``t`` on the clock of ``tz``."""
    return dt.datetime.fromtimestamp(t, zone(tz))


def clock_text(t: float, tz: str | dt.tzinfo, *, date: bool = True, milliseconds: bool = False) -> str:
    """``2017-03-29 10:15:00`` (``date=False``: ``10:15:00``; ``milliseconds``: ``.250`` after, truncated)."""
    when = local_time(t, tz)
    text = when.strftime("%Y-%m-%d %H:%M:%S" if date else "%H:%M:%S")
    return text + (f".{when.microsecond // 1000:03d}" if milliseconds else "")


def day_bounds(day: dt.date, tz: str | dt.tzinfo) -> tuple[float, float]:
    """Epoch seconds of the start of ``day`` and of the next day, on the clock of ``tz``."""
    z = zone(tz)
    start = dt.datetime.combine(day, dt.time(), z).timestamp()
    return start, dt.datetime.combine(day + dt.timedelta(days=1), dt.time(), z).timestamp()


#: Epoch seconds from which a log's times are taken as a wall clock (2000-01-01T00:00:00Z); earlier
#: starts are simulation time or an unset clock and are shown as elapsed time.
WALL_CLOCK_FROM_S = dt.datetime(2000, 1, 1, tzinfo=dt.UTC).timestamp()

#: What a view says once about a log without a wall clock.
ELAPSED_NOTE = "no wall clock (simulation time): times are elapsed since the start"


def has_wall_clock(t_start: float) -> bool:
    """Whether a log starting at epoch seconds ``t_start`` has a wall clock (starts in 2000 or later)."""
    return math.isfinite(t_start) and t_start >= WALL_CLOCK_FROM_S


def elapsed_text(seconds: float, *, milliseconds: bool = True) -> str:
    """``+0:00:12.345``: seconds since a log's start as hours, minutes and seconds (``-`` before it)."""
    sign = "-" if seconds < 0 else "+"
    whole_ms = round(abs(seconds) * 1000)
    h, rest = divmod(whole_ms, 3_600_000)
    m, rest = divmod(rest, 60_000)
    s, ms = divmod(rest, 1000)
    return f"{sign}{h}:{m:02d}:{s:02d}" + (f".{ms:03d}" if milliseconds else "")


def shown_time(
    t: float, tz: str | dt.tzinfo, *, t_start: float, date: bool = True, milliseconds: bool = False
) -> str:
    """A log's time ``t`` as people see it: :func:`clock_text` on ``tz``'s clock when the log (which starts
    at ``t_start``) has a wall clock, else :func:`elapsed_text` since ``t_start`` with ``elapsed`` after it.
    """
    if has_wall_clock(t_start):
        return clock_text(t, tz, date=date, milliseconds=milliseconds)
    return f"{elapsed_text(t - t_start, milliseconds=milliseconds)} elapsed"
