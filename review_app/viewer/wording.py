"""Messages for the page: epoch seconds in an error read as clock times and seconds into the episode."""

from __future__ import annotations

import re
from datetime import datetime
from zoneinfo import ZoneInfo

__all__ = ["in_clock_times"]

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
