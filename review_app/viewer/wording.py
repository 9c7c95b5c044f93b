"""Messages for the page: epoch seconds in an error read as clock times and seconds into the episode."""

from __future__ import annotations

import re
from datetime import datetime
from zoneinfo import ZoneInfo

from review_app.clock import elapsed_text, has_wall_clock

__all__ = ["in_clock_times", "parse_time"]

_NUMBER = re.compile(r"(?<![\w.-])\d{9,11}(?:\.\d+)?(?![\w.])")
#: How far outside the episode an epoch-seconds number may lie and still be read as a time.
_MARGIN_S = 86_400.0


def in_clock_times(message: str, *, t_start: float, t_stop: float, timezone: str) -> str:
    """``message`` with each epoch-seconds number near the episode written as a clock time.

    ``1490757888.401`` in an episode that starts at ``1490757883.401`` in
    America/New_York reads ``23:24:48.401 (5.0 s in)``; other numbers stay as they are.
    """
    zone = ZoneInfo(timezone)

    def clock(match: re.Match[str]) -> str:
        t = float(match.group())
        if not t_start - _MARGIN_S <= t <= t_stop + _MARGIN_S:
            return match.group()
        wall = datetime.fromtimestamp(t, zone).strftime("%H:%M:%S.%f")[:-3]
        return f"{wall} ({t - t_start:.1f} s in)"

    return _NUMBER.sub(clock, message)


_OFFSET = re.compile(r"^\+?(?:(\d+):)?(\d{1,2}):(\d{1,2}(?:\.\d+)?)$")
_CLOCK = re.compile(r"^(\d{1,2}):(\d{2})(?::(\d{2}(?:\.\d+)?))?$")


def parse_time(text: str, *, t_start: float, t_stop: float, timezone: str) -> float:
    """A time the reviewer typed, as epoch seconds inside the episode.

    Accepted: seconds into the episode (``12.5``), ``+h:mm:ss`` or ``+mm:ss`` into it,
    or a clock time ``HH:MM`` / ``HH:MM:SS(.f)`` of the episode's day(s) in ``timezone``.
    A log without a wall clock (simulation time) has no clock times: there ``h:mm:ss``
    and ``mm:ss`` (with or without ``+``) are time into the episode.

    Raises:
        ReviewAppError: what was typed, the accepted forms and the episode's clock range.
    """
    from review_app.errors import ReviewAppError

    typed = text.strip()
    zone = ZoneInfo(timezone)
    t: float | None = None
    try:
        t = t_start + float(typed)
    except ValueError:
        pass
    wall_clock = has_wall_clock(t_start)
    # A log without a wall clock (simulation time) has no clock times: h:mm:ss is time into it.
    if t is None and (typed.startswith("+") or not wall_clock) and (m := _OFFSET.match(typed)):
        t = t_start + int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
    if t is None and wall_clock and (m := _CLOCK.match(typed)):
        hours, minutes, seconds = int(m.group(1)), int(m.group(2)), float(m.group(3) or 0)
        if hours < 24 and minutes < 60 and seconds < 60:
            day = datetime.fromtimestamp(t_start, zone).date()
            while t is None or t < t_start - 1.0:
                midnight = datetime(day.year, day.month, day.day, tzinfo=zone).timestamp()
                t = midnight + hours * 3600 + minutes * 60 + seconds
                if t > t_stop + 1.0:
                    break
                day = day.fromordinal(day.toordinal() + 1)
    if wall_clock:
        first = datetime.fromtimestamp(t_start, zone).strftime("%H:%M:%S")
        last = datetime.fromtimestamp(t_stop, zone).strftime("%H:%M:%S")
        forms = f"+h:mm:ss into it, or a clock time HH:MM[:SS] between {first} and {last} ({timezone})"
        runs = f"from {first} to {last} ({timezone})"
    else:
        last = elapsed_text(t_stop - t_start, milliseconds=False)
        forms = f"or h:mm:ss into it, between +0:00:00 and {last} (simulation time, no wall clock)"
        runs = f"from +0:00:00 to {last} (simulation time, no wall clock)"
    if t is None:
        raise ReviewAppError(
            f"cannot read {typed!r} as a time: give seconds into the episode (12.5), {forms}"
        )
    if not t_start - 1.0 <= t <= t_stop + 1.0:
        raise ReviewAppError(f"{typed!r} is outside the episode, which runs {runs}")
    return min(max(t, t_start), t_stop)
