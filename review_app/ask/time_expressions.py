"""Time expressions in questions ("yesterday before noon", "two days ago at 11:24", "this morning").

They are resolved against the time of asking, in the memory's time zone; the
window never reaches past the time of asking.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from datetime import datetime, timedelta
from typing import Any

from review_app.clock import zone as clock_zone
from review_app.number_words import load_number_words

__all__ = ["TimeWindow", "normalize_time_words", "resolve_time", "unclear_day_phrase"]


_WEEKDAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")
_MONTH_NAMES = (
    "january", "february", "march", "april", "may", "june",
    "july", "august", "september", "october", "november", "december",
)  # fmt: skip
_MONTHS = "|".join(n for name in _MONTH_NAMES for n in (name, name[:3])) + "|sept"


def _month(word: str) -> int:
    return next(i + 1 for i, name in enumerate(_MONTH_NAMES) if name.startswith(word[:3]))


#: Short weekday names ("Mon", "Thurs"); "sat" and "sun" only after "on"/"last"/"this"/"since" (they are words).
_WEEKDAY_ABBREVIATIONS = {
    "mon": "monday", "tue": "tuesday", "tues": "tuesday", "wed": "wednesday", "weds": "wednesday",
    "thu": "thursday", "thur": "thursday", "thurs": "thursday", "fri": "friday",
}  # fmt: skip
#: Words ending like a day name that are not one (never fuzzy-matched to a weekday).
_DAY_LIKE_WORDS = frozenset(
    "today yesterday day days weekday weekdays midday birthday holiday someday everyday workday "
    "tuesday monday wednesday thursday friday saturday sunday".split()
)
_QUARTERS = {"quarter past": 15, "half past": 30, "quarter to": -15}


def _weekday_of(word: str) -> str | None:
    """The weekday a misspelt word means ("tuesdy", "wendesday", "thrusday"), or None."""
    if word in _DAY_LIKE_WORDS or len(word) < 5 or not re.search(r"(day|dy|dai|das|days)$", word):
        return None
    close = difflib.get_close_matches(word, _WEEKDAYS, n=1, cutoff=0.8)
    return close[0] if close else None


def normalize_time_words(text: str) -> str:
    """``text`` lower-cased with its day and clock phrases in the words :func:`resolve_time` reads.

    Short and misspelt weekday names become the weekday ("Thu", "thrusday"
    -> "thursday"), "8.01 am" becomes "8:01 am", "quarter to 8" "7:45",
    "half past 9" "9:30", and "N days back" "N days ago". Clock times in
    words are digits: "ten past nine" "9:10", "twenty to ten" "9:40", "at
    nine thirty" "at 9:30", "nine o'clock" "9 o clock"; "midday" is noon.
    """
    s = _clock_words(re.sub(r"(?<=[a-z])-(?=[a-z])", " ", text.lower().replace("o'clock", "o clock")))
    s = re.sub(r"\b(\d{1,2})\.(\d{2}) ?(am|pm|a m|p m|in the|o clock)\b", r"\1:\2 \3", s)
    s = re.sub(r"\b(a\.m|p\.m)\.?", lambda m: m.group(1).replace(".", ""), s)

    def quarter(m: re.Match[str]) -> str:
        hour, minute = int(m.group(2)), _QUARTERS[m.group(1)]
        if minute < 0:
            hour, minute = (hour - 1) % 24, 60 + minute
        return f"at {hour}:{minute:02d}"

    s = re.sub(r"(?:\b(?:at|about|around) )?\b(quarter past|half past|quarter to) (\d{1,2})\b", quarter, s)
    s = re.sub(r"\b(days?) back\b", r"\1 ago", s)

    def day_word(m: re.Match[str]) -> str:
        word = m.group(0)
        if word in _WEEKDAY_ABBREVIATIONS:
            return _WEEKDAY_ABBREVIATIONS[word]
        return _weekday_of(word) or word

    s = re.sub(r"\b[a-z]+\b", day_word, s)
    return re.sub(
        r"\b(on|last|this|since|by) (sat|sun)\b",
        lambda m: f"{m.group(1)} {m.group(2)}urday" if m.group(2) == "sat" else f"{m.group(1)} sunday",
        s,
    )


def _word_number(word: str) -> int | None:
    """1..59 from digits or English number words ("nine", "twenty five"), else None."""
    if word.isdigit():
        return int(word)
    value = load_number_words("en").value(word)
    if value is None and " " in word:
        tens, _, ones = word.partition(" ")
        t, o = load_number_words("en").value(tens), load_number_words("en").value(ones)
        value = t + o if t is not None and o is not None and t % 10 == 0 and t >= 20 and 0 < o < 10 else None
    return value if value is not None and 0 <= value < 60 else None


def _clock_words(s: str) -> str:
    """Clock times said in words, as digits ("ten past nine" -> "at 9:10")."""
    numbers = load_number_words("en")
    word = "|".join(sorted((w for n, w in numbers.words.items() if 0 < n < 60), key=len, reverse=True))
    num = rf"(?:(?:twenty|thirty|forty|fifty) (?:one|two|three|four|five|six|seven|eight|nine)|{word}|\d{{1,2}})"
    hour = r"(?:one|two|three|four|five|six|seven|eight|nine|ten|eleven|twelve|\d{1,2})"

    def past_to(m: re.Match[str]) -> str:
        said = m.group(1)
        minute = {"quarter": 15, "a quarter": 15, "half": 30}.get(said, _word_number(said) or 0)
        before = m.string[: m.start()].split()[-1:]
        if before in (["from"], ["between"]) or (said.isdigit() and minute not in (5, 10, 15, 20, 25)):
            return m.group(0)  # "from 2 to 3 pm", "2 to 3": hours, not a clock time
        h = _word_number(m.group(3))
        if h is None or h > 23 or not 0 < minute < 60:
            return m.group(0)
        if m.group(2) == "to":
            h, minute = (h - 1) % 24, 60 - minute
        return f"at {h}:{minute:02d}"

    s = re.sub(
        rf"(?:\b(?:at|about|around) )?\b(a quarter|quarter|half|{num})(?: minutes?)? (past|after|to) ({hour})\b(?! (?:days?|hours?|minutes?|times?|steps?|tasks?)\b)",
        past_to,
        s,
    )

    def hour_minute(m: re.Match[str]) -> str:
        h, minute = _word_number(m.group(2)), _word_number(m.group(3).replace("oh ", ""))
        if h is None or minute is None or h > 23:
            return m.group(0)
        return f"{m.group(1)} {h}:{minute:02d}"

    s = re.sub(rf"\b(at|about|around) ({hour}) ((?:oh )?{num})\b(?= |$)", hour_minute, s)
    s = re.sub(
        rf"\b(at|about|around) ({hour})(?= (?:o clock|am|pm|a m|p m|in the (?:morning|afternoon|evening))\b)",
        lambda m: f"{m.group(1)} {_word_number(m.group(2))}",
        s,
    )
    s = re.sub(rf"\b({hour}) o clock\b", lambda m: f"{_word_number(m.group(1))} o clock", s)
    s = re.sub(
        rf"\b(at|about|around) ({hour})(?= (?:on|today|yesterday|this|last|[a-z]+day)\b)",
        lambda m: f"{m.group(1)} {_word_number(m.group(2))}",
        s,
    )
    s = re.sub(r"\b(at|about|around) (\d{1,2})(?:\.|h)(\d{2})\b", r"\1 \2:\3", s)  # "at 9.15", "at 09h15"
    s = re.sub(r"\bmidday\b|\bmid day\b", "noon", re.sub(r"\blunchtime\b|\blunch time\b", "lunch", s))
    s = re.sub(r"\b(at|around|about) lunch\b", r"\1 noon", s)
    return _ordinal_days(s)


_ORDINAL_WORDS = (
    "first second third fourth fifth sixth seventh eighth ninth tenth eleventh twelfth thirteenth "
    "fourteenth fifteenth sixteenth seventeenth eighteenth nineteenth twentieth"
).split()


def _ordinal_days(s: str) -> str:
    """A day of the month in words as digits where a day is meant: "the fifth of April", "April the
    fifth", "on the third" (not "the first thing", "the second try")."""
    ordinal = "|".join(_ORDINAL_WORDS + ["thirtieth"])

    def number(word: str) -> str:
        tens = {"twenty": 20, "thirty": 30}
        parts = word.split()
        n = tens.get(parts[0], 0) + (
            _ORDINAL_WORDS.index(parts[-1]) + 1 if parts[-1] in _ORDINAL_WORDS else 0
        )
        if parts[-1] == "twentieth":
            n = 20
        if parts[-1] == "thirtieth":
            n = 30
        suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
        return f"{n}{suffix}"

    day = rf"((?:twenty |thirty )?(?:{ordinal}))"
    s = re.sub(
        rf"\b(the )?{day} of ({_MONTHS})\b",
        lambda m: f"{m.group(1) or ''}{number(m.group(2))} of {m.group(3)}",
        s,
    )
    s = re.sub(rf"\b({_MONTHS}) (the )?{day}\b", lambda m: f"{m.group(1)} {number(m.group(3))}", s)
    return re.sub(
        rf"\b(on|since|by) the {day}\b(?! (?:time|try|attempt|go|step|task|thing|one|grasp|visit|trip)s?\b)",
        lambda m: f"{m.group(1)} the {number(m.group(2))}",
        s,
    )


def _dateparser_day(phrase: str, now: datetime, tz: str) -> datetime | None:
    """The day a date phrase names ("4th of april", "apr 4", "3 april 2017"), by :mod:`dateparser`.

    Resolved relative to ``now`` preferring the past, in the memory's zone; the
    day of the month the phrase says is checked against dateparser's answer
    (it may fill a missing part from ``now``), so a wrong reading is None.
    """
    import dateparser  # a maintained parser of date phrases; imported only when a date is asked about

    settings: dict[str, Any] = {
        "RELATIVE_BASE": now.replace(tzinfo=None),
        "PREFER_DATES_FROM": "past",
        "TIMEZONE": tz,
        "RETURN_AS_TIMEZONE_AWARE": False,
        "PREFER_DAY_OF_MONTH": "first",
    }
    parsed = dateparser.parse(phrase, languages=["en"], settings=settings)
    if parsed is None:
        return None
    said = re.search(r"\d{1,2}(?!\d)", phrase)
    if said and int(said.group(0)) != parsed.day and not re.search(r"\d{4}", phrase):
        return None
    return now.replace(
        year=parsed.year, month=parsed.month, day=parsed.day, hour=0, minute=0, second=0, microsecond=0
    )


def _day_of_month(today: datetime, dom: int) -> datetime | None:
    """The last day numbered ``dom`` on or before ``today`` (within a year), or None where none is."""
    year, month = today.year, today.month
    for _ in range(12):
        try:
            day = today.replace(year=year, month=month, day=dom)
        except ValueError:
            day = None
        if day is not None and day <= today:
            return day
        year, month = (year, month - 1) if month > 1 else (year - 1, 12)
    return None


def unclear_day_phrase(text: str, *, at: float, tz: str = "UTC") -> str | None:
    """The words of a day phrase in ``text`` that :func:`resolve_time` could not place, else None.

    A month name, an ordinal ("the 31st"), a date with slashes or a word that
    looks like a weekday name but is none ("fryday" is Friday; "blursday" is
    unclear): the answer must say it does not know which day is meant rather
    than search the whole memory.
    """
    s = " " + re.sub(r"[^\w:\-/ ]+", " ", normalize_time_words(text)) + " "
    window = resolve_time(text, at=at, tz=tz)
    if window is not None and window.day_known:
        return None
    m = (
        re.search(
            rf" ((?:the )?\d{{1,2}}(?:st|nd|rd|th)?(?: of)? (?:{_MONTHS})|(?:{_MONTHS}) (?:the )?\d{{1,2}}(?:st|nd|rd|th)?) ",
            s,
        )
        or re.search(r" ((?:the )?\d{1,2}(?:st|nd|rd|th)(?: of [a-z]+)?) ", s)
        or re.search(r" (\d{1,4}[/-]\d{1,2}(?:[/-]\d{1,4})?) ", s)
        or re.search(r" (" + _MONTHS + r") ", s)
    )
    if m:
        return m.group(1)
    for word in s.split():
        if word not in _DAY_LIKE_WORDS and re.fullmatch(r"[a-z]{4,}(day|dy|days)", word):
            return word
    return None


#: Parts of the day, local hours [from, to).
_PARTS = {"morning": (6, 12), "afternoon": (12, 18), "evening": (18, 24), "night": (0, 6)}


@dataclass(frozen=True)
class TimeWindow:
    """A resolved time expression: [t_from, t_to) epoch seconds, and its words."""

    t_from: float
    t_to: float
    #: What the expression said, as resolved ("yesterday before noon (2026-12-12 00:00-12:00)").
    label: str
    #: A clock time the question named ("at 11:24"), else None.
    point: float | None = None
    #: Whether the expression named a day (a date, weekday, "yesterday"), not only a part of one.
    day_known: bool = False


def _number_pattern() -> str:
    """Digits or a number word of the questions' language (``templates/en/lang.toml``: "two", "an")."""
    words = sorted(load_number_words("en").values(), key=len, reverse=True)
    return r"(\d+|" + "|".join(re.escape(w) for w in words) + r")"


def _number(word: str) -> int:
    value = load_number_words("en").value(word)
    assert value is not None, word  # matched by _number_pattern
    return value


def resolve_time(text: str, *, at: float, tz: str = "UTC") -> TimeWindow | None:
    """Resolve the time expression in ``text`` relative to ``at`` (epoch s), or None.

    Understands days (today, yesterday, the day before yesterday, N days ago,
    on <weekday>, on YYYY-MM-DD), parts of days (this morning, in the afternoon,
    last night, before/after noon), clock times (at 11:24, at 9 am), spans back
    from now (in the last N hours/minutes, this week) and "since <expr>". The
    window never reaches past ``at``: the robot only knows its past.
    """
    s = " " + re.sub(r"[^\w:\-/ ]+|(?<!\d):|:(?!\d)", " ", normalize_time_words(text)) + " "  # "Monday: ..."
    zone = clock_zone(tz)
    num = _number_pattern()
    now = datetime.fromtimestamp(at, zone)
    today = now.replace(hour=0, minute=0, second=0, microsecond=0)
    words: list[str] = []

    # Spans back from now.
    m = re.search(rf" (?:in|during|over) the (?:last|past) (?:{num} )?(minute|hour|day|week)s? ", s)
    if m:
        n = _number(m.group(1)) if m.group(1) else 1
        unit = {"minute": 60.0, "hour": 3600.0, "day": 86400.0, "week": 7 * 86400.0}[m.group(2)]
        return TimeWindow(at - n * unit, at, m.group(0).strip(), day_known=True)
    if re.search(r"(?<! of) this week ", s):
        start = today - timedelta(days=today.weekday())
        return TimeWindow(start.timestamp(), at, "this week", day_known=True)

    since = " since " in s
    # The day.
    day: datetime | None = None
    if m := re.search(r" (\d{4})-(\d{2})-(\d{2}) ", s):
        day = today.replace(year=int(m.group(1)), month=int(m.group(2)), day=int(m.group(3)))
        words.append(m.group(0).strip())
    elif m := re.search(
        rf" ({_MONTHS}) (\d{{1,2}})(?:st|nd|rd|th)? | (\d{{1,2}})(?:st|nd|rd|th)? (?:of )?({_MONTHS}) ", s
    ):
        day = _dateparser_day(m.group(0).strip(), now, tz)
        if day is not None:
            words.append(m.group(0).strip())
    elif m := re.search(r" the (\d{1,2})(?:st|nd|rd|th) (?!of )", s):  # "of Fooary": not this
        # "the 3rd": that day of this month, or of the last month that has it when it is still to come
        day = _day_of_month(today, int(m.group(1)))
        if day is not None:
            words.append(m.group(0).strip())
    elif re.search(r" (?:at |in )?the (?:start|beginning) of (?:the|this) week ", s):
        day = today - timedelta(days=today.weekday())
        words.append("the start of the week")
    elif " day before yesterday " in s:
        day = today - timedelta(days=2)
        words.append("the day before yesterday")
    elif m := re.search(rf" {num} days? ago ", s):
        day = today - timedelta(days=_number(m.group(1)))
        words.append(m.group(0).strip())
    elif " yesterday " in s or " last night " in s:
        day = today - timedelta(days=1)
        words.append("yesterday" if " yesterday " in s else "last night")
    elif m := re.search(r" (?:on |last )?(" + "|".join(_WEEKDAYS) + ") ", s):
        back = (today.weekday() - _WEEKDAYS.index(m.group(1))) % 7
        day = today - timedelta(days=back or (7 if " last " in m.group(0) else 0))
        words.append(m.group(1))
    elif re.search(
        r" (today|this (morning|afternoon|evening)|tonight|now) ",
        re.sub(r" (up to|until|till|by) now ", " ", s),
    ):
        day = today
        words.append("today")

    # A clock time.
    point: datetime | None = None
    m = (
        re.search(r" (?:at|about|around) (\d{1,2}):(\d{2})(?: ?(am|pm))? ", s)
        or re.search(r" at (\d{1,2}) ?(am|pm) ", s)
        or re.search(r" (?:at|about|around) (\d{1,2}) o clock(?: (am|pm))? ", s)
        or re.search(
            r" (?:at |about |around )?(\d{1,2})(?: o clock)? (?=in the (?:morning|afternoon|evening) )", s
        )
        # a bare hour before its day ("at 9 on Tuesday", "around 4 yesterday"): a working hour, 1-6 after noon
        or re.search(r" (?:at|about|around) (\d{1,2}) (?=(?:on|today|yesterday|this|last|[a-z]+day) )", s)
    )
    if m:
        hour = int(m.group(1))
        minute = int(m.group(2)) if m.lastindex and m.lastindex >= 2 and m.group(2).isdigit() else 0
        ampm = m.group(m.lastindex) if m.lastindex and m.group(m.lastindex) in ("am", "pm") else None
        if ampm == "pm" and hour < 12:
            hour += 12
        if ampm == "am" and hour == 12:
            hour = 0
        # "2:30 in the afternoon", "9 in the evening": a twelve-hour clock the part of the day places
        if ampm is None and hour < 12 and re.search(r" (in the )?(afternoon|evening|tonight) ", s):
            hour += 12
        elif ampm is None and m.lastindex == 1 and 1 <= hour <= 6 and ":" not in m.group(0):
            hour += 12  # "at 4 on Monday": four in the afternoon, not at night
        if hour < 24 and minute < 60:
            base = day or today
            point = base.replace(hour=hour, minute=minute)
            if day is None and point > now:  # "at 11:24" later than now: yesterday's
                point -= timedelta(days=1)
            words.append(m.group(0).strip())
    if m := re.search(r" at noon ", s):
        point = (day or today).replace(hour=12)
        words.append("at noon")

    # A part of the day.
    part: tuple[float, float] | None = None
    span = re.search(
        r" (?:between|from) (\d{1,2})(?::(\d{2}))? ?(am|pm)? (?:and|to|till|until) (\d{1,2})(?::(\d{2}))? ?(am|pm)? ",
        s,
    )
    if span and point is None:  # "between 9 and 10", "from 9 to 9:30": that span of the day
        h0, h1 = int(span.group(1)), int(span.group(4))
        h0 += 12 if span.group(3) == "pm" and h0 < 12 else 0
        h1 += 12 if (span.group(6) or span.group(3)) == "pm" and h1 < 12 else 0
        if span.group(3) is None and span.group(6) == "pm" and h0 + 12 < h1:
            h0 += 12  # "from 2 to 3 pm": both in the afternoon
        f0, f1 = h0 + int(span.group(2) or 0) / 60, h1 + int(span.group(5) or 0) / 60
        if 0 <= f0 < f1 <= 24:
            part = (f0, f1)
            words.append(span.group(0).strip())
    if part is not None:
        pass
    elif " before noon " in s or " before lunch " in s:
        part = (0, 12)
        words.append("before noon")
    elif " after noon " in s or " after lunch " in s:
        part = (12, 24)
        words.append("after noon")
    elif " last night " in s:
        part = (18, 30)  # into the next morning
        words.append("night")
    elif " tonight " in s:
        part = (18, 24)
        words.append("tonight")
    else:
        for name, hours in _PARTS.items():
            if f" {name} " in s:
                part = hours
                words.append(name)
                break

    bound = re.search(
        r" (before|after|until|till|since|from) (\d{1,2})(?::(\d{2}))? ?(am|pm)? (?!and |to |till |until |minutes? |hours? |seconds? |days? |times? |steps? |tasks? )",
        s,
    )
    if (
        point is None
        and bound
        and not re.search(r" (?:between|from) \d{1,2} ?(?:am|pm)? (?:and|to|till|until) ", s)
    ):
        # "after 10:15 on Thursday", "before 9 am": from or up to that time, within the day
        hour, minute = int(bound.group(2)), int(bound.group(3) or 0)
        hour += 12 if bound.group(4) == "pm" and hour < 12 else 0
        hour = 0 if bound.group(4) == "am" and hour == 12 else hour
        hour += 12 if not bound.group(4) and not bound.group(3) and 1 <= hour <= 6 else 0  # "after 5": 17:00
        if hour < 24 and minute < 60:
            base = day or today
            edge = base.replace(hour=hour, minute=minute)
            upto = bound.group(1) in ("before", "until", "till")
            lo, hi = (base, edge) if upto else (edge, base + timedelta(days=1))
            words.append(bound.group(0).strip())
            shown = "24:00" if hi.date() > lo.date() else f"{hi:%H:%M}"
            label = " ".join(words) + f" ({lo:%Y-%m-%d %H:%M}-{shown} {tz})"
            return TimeWindow(lo.timestamp(), min(hi.timestamp(), at), label, day_known=day is not None)
    if point is not None:
        width = timedelta(minutes=1) if ":" in " ".join(words) else timedelta(hours=1)
        t0 = point.timestamp()
        label = " ".join(words) + f" ({point:%Y-%m-%d %H:%M} {tz})"
        return TimeWindow(
            t0, min((point + width).timestamp(), at), label, point=t0, day_known=day is not None
        )
    if day is None and part is None:
        return None
    base = day or today
    if part is not None:
        start, stop = base + timedelta(hours=part[0]), base + timedelta(hours=part[1])
        if day is None and start > now:  # "in the evening" asked in the morning: yesterday's
            start, stop = start - timedelta(days=1), stop - timedelta(days=1)
    else:
        start, stop = base, base + timedelta(days=1)
    if since:
        stop = now
    t_from, t_to = start.timestamp(), min(stop.timestamp(), at)
    label = ("since " if since else "") + " ".join(words)
    end = datetime.fromtimestamp(t_to, zone)
    shown_end = "24:00" if end.date() > start.date() and end.hour == 0 and end.minute == 0 else f"{end:%H:%M}"
    label += f" ({start:%Y-%m-%d %H:%M}-{shown_end} {tz})"
    return TimeWindow(t_from, t_to, label, day_known=day is not None)
