"""The paper's one-line log format for memory records, written and read back.

Narration paper, section III.B: ``grasp vitaliscereal 1490757888 03/28/17 23:24:48.011``
is the record type, its fields, then the time as integer epoch seconds and as
a human date and time (``mm/dd/yy HH:MM:SS.mmm`` in the episode's timezone).
One line per record type, in the same spirit (positions in mm as the paper's
logs, angles in radians, strings quoted only when they hold spaces)::

    action grasp robot right sideboard vitaliscereal -- success <start> <stop>
    platform 3409.55 7100.15 -1.56999 2932.31 5618.54 2.32930 <start> <stop>
    endEffector sideboard right <x y z world> <x y z base> <x y z world> <x y z base> <start> <stop>
    grasp vitaliscereal <time>
    grasp vitaliscereal right <time>
    release vitaliscereal right <time>

where each ``<time>`` is ``EPOCH mm/dd/yy HH:MM:SS.mmm``. A record of an episode
without a wall clock (simulation time, see :func:`review_app.clock.has_wall_clock`)
never shows the 1970 dates of its epoch seconds: its ``<time>`` is
``SECONDS elapsed +H:MM:SS.mmm``, the seconds on the log's own clock (with
milliseconds) and the time elapsed since the episode's start, as ``info`` and the
page show it (``grasp cup 15.950 elapsed +0:00:03.000``). The action line ends
its parameter list with ``--`` and the outcome. Times keep milliseconds,
positions 0.01 mm, angles 1e-5 rad. An action's parameter meanings come from
the look-up table when read back.
"""

from __future__ import annotations

import datetime as dt
import shlex
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TextIO

from review_app.clock import elapsed_text, has_wall_clock, local_time, zone
from review_app.domain import Domain, load_domain
from review_app.errors import DataFileError, UnknownNameError
from review_app.memory.records import (
    RECORD_TYPES,
    ActionRecord,
    EndEffectorRecord,
    GraspRecord,
    PlatformRecord,
    Record,
)

__all__ = ["format_record", "format_time", "parse_record", "parse_time", "read_log", "write_log"]

_HUMAN = "%m/%d/%y %H:%M:%S"
#: The date token of a time on a log without a wall clock.
ELAPSED = "elapsed"


def format_time(t: float, tz: str | dt.tzinfo = "UTC", *, t_start: float | None = None) -> str:
    """``EPOCH mm/dd/yy HH:MM:SS.mmm``: integer epoch seconds, then local human time.

    On a log without a wall clock (its episode starts at ``t_start`` before 2000; with no
    ``t_start``, ``t`` itself does): ``SECONDS elapsed +H:MM:SS.mmm``, the seconds on the log's
    clock and the time since ``t_start`` (since the clock's zero when not given).
    """
    if not has_wall_clock(t if t_start is None else t_start):
        zone(tz)  # an unknown timezone is refused all the same
        since = 0.0 if t_start is None else t_start
        return f"{t:.3f} {ELAPSED} {elapsed_text(round(t - since, 3) + 0.0)}"  # + 0.0: never -0:00:00
    ms = int(round(t * 1000.0))
    seconds, milli = divmod(ms, 1000)
    local = local_time(seconds, tz)
    return f"{seconds} {local.strftime(_HUMAN)}.{milli:03d}"


def parse_time(
    epoch: str, date: str, clock: str, tz: str | dt.tzinfo = "UTC", *, t_start: float | None = None
) -> float:
    """Inverse of :func:`format_time` (the three tokens); checks they agree.

    An elapsed time (``15.950 elapsed +0:00:03.000``) is checked against ``t_start`` when given.
    """
    if date == ELAPSED:
        return _parse_elapsed(epoch, clock, t_start)
    try:
        seconds = int(epoch)
        whole, _, frac = clock.partition(".")
        local = dt.datetime.strptime(f"{date} {whole}", _HUMAN).replace(tzinfo=zone(tz))
        milli = int(frac.ljust(3, "0")[:3]) if frac else 0
    except ValueError as exc:
        raise DataFileError(f"bad time {epoch} {date} {clock!r}: {exc}") from None
    shown = int(local.timestamp())
    if shown != seconds:  # the repeated hour when clocks go back
        shown = int(local.replace(fold=1).timestamp())
    if shown != seconds:
        off_h = (seconds - shown) / 3600.0
        hint = (
            f"; written in another timezone ({off_h:+g} h)? give its timezone"
            if off_h == round(off_h * 4) / 4
            else ""
        )
        raise DataFileError(
            f"time {epoch} {date} {clock} disagrees with itself in timezone {tz}: "
            f"{date} {whole} is epoch {shown}{hint}"
        )
    return seconds + milli / 1000.0


def _parse_elapsed(seconds: str, clock: str, t_start: float | None) -> float:
    try:
        t = float(seconds)
        sign, body = clock[:1], clock[1:]
        if sign not in "+-" or not sign:
            raise ValueError("the elapsed time starts with + or -")
        h, m, s = body.split(":")
        since = (int(h) * 3600 + int(m) * 60 + float(s)) * (-1.0 if sign == "-" else 1.0)
    except ValueError as exc:
        raise DataFileError(
            f"bad time {seconds} {ELAPSED} {clock!r}: expected SECONDS elapsed +H:MM:SS.mmm ({exc})"
        ) from None
    if t_start is not None and abs((t - t_start) - since) > 0.0011:
        raise DataFileError(
            f"time {seconds} {ELAPSED} {clock} disagrees with the episode's start at {t_start:.3f} s: "
            f"{seconds} is {elapsed_text(t - t_start)} after it"
        )
    return t


def _time(tokens: Sequence[str], tz: str | dt.tzinfo, t_start: float | None = None) -> float:
    return parse_time(tokens[0], tokens[1], tokens[2], tz, t_start=t_start)


def _q(text: str) -> str:
    return shlex.quote(text) if text == "" or any(c.isspace() or c in "'\"\\" for c in text) else text


def _num(values: Iterable[float], digits: int) -> str:
    return " ".join(f"{v:.{digits}f}" for v in values)


def _mm(values: Iterable[float]) -> str:
    return _num((v * 1000.0 for v in values), 2)


def format_record(record: Record, *, tz: str | dt.tzinfo = "UTC", t_start: float | None = None) -> str:
    """One record as one log line (see the module docstring).

    ``t_start``: the start of the record's episode; a log without a wall clock (before 2000)
    shows its times as elapsed since then.
    """
    start = format_time(record.t_start, tz, t_start=t_start)
    stop = format_time(record.t_stop, tz, t_start=t_start)
    if isinstance(record, ActionRecord):
        fields = ["action", _q(record.name), *(_q(p) for p in record.parameters), "--", _q(record.outcome)]
        return f"{' '.join(fields)} {start} {stop}"
    if isinstance(record, PlatformRecord):
        x0, y0, th0 = record.pose_start
        x1, y1, th1 = record.pose_stop
        return f"platform {_mm((x0, y0))} {th0:.5f} {_mm((x1, y1))} {th1:.5f} {start} {stop}"
    if isinstance(record, EndEffectorRecord):
        points = " ".join(
            _mm(p)
            for p in (
                record.position_start_world,
                record.position_start_base,
                record.position_stop_world,
                record.position_stop_base,
            )
        )
        return f"endEffector {_q(record.range)} {_q(record.hand)} {points} {start} {stop}"
    if isinstance(record, GraspRecord):
        hand = f" {_q(record.hand)}" if record.hand else ""
        return f"{record.kind} {_q(record.object)}{hand} {start}"
    raise TypeError(f"not a record: {record!r}")  # pragma: no cover


def _floats(tokens: Sequence[str], where: str) -> list[float]:
    try:
        return [float(t) for t in tokens]
    except ValueError:
        raise DataFileError(f"{where}: expected numbers, got {' '.join(tokens)!r}") from None


def parse_record(
    line: str,
    *,
    tz: str | dt.tzinfo = "UTC",
    domain: Domain | None = None,
    episode_id: str = "",
    where: str = "log line",
    t_start: float | None = None,
) -> Record:
    """Read one log line back into a record (ids are 0: not stored yet).

    An action's parameters are named by ``domain`` (default: ``data/domain.toml``). Elapsed
    times are checked against the episode's start ``t_start`` when given.
    """
    try:
        tokens = shlex.split(line)
    except ValueError as exc:
        raise DataFileError(f"{where}: {exc}: {line!r}") from None
    if not tokens:
        raise DataFileError(f"{where}: empty line")
    kind = tokens[0]
    if kind not in RECORD_TYPES:
        raise UnknownNameError("record type", kind, RECORD_TYPES)

    def need(n: int) -> None:
        if len(tokens) != n:
            raise DataFileError(f"{where}: a {kind} line has {n} fields, this one {len(tokens)}: {line!r}")

    if kind in ("grasp", "release"):
        if len(tokens) not in (5, 6):
            raise DataFileError(f"{where}: a {kind} line is '{kind} OBJECT [HAND] TIME', got {line!r}")
        t = _time(tokens[-3:], tz, t_start)
        hand = tokens[2] if len(tokens) == 6 else ""
        return GraspRecord(kind, tokens[1], t, hand, episode_id=episode_id)
    if len(tokens) < 7:
        raise DataFileError(f"{where}: a {kind} line ends with a start and a stop time, got {line!r}")
    t0 = _time(tokens[-6:-3], tz, t_start)
    t1 = _time(tokens[-3:], tz, t_start)
    body = tokens[1:-6]
    if kind == "action":
        if "--" not in body or len(body) < 3:
            raise DataFileError(
                f"{where}: an action line is 'action NAME PARAMS... -- OUTCOME START STOP': {line!r}"
            )
        cut = len(body) - 1 - body[::-1].index("--")
        name, params, rest = body[0], tuple(body[1:cut]), body[cut + 1 :]
        if len(rest) != 1:
            raise DataFileError(f"{where}: an action line has one outcome after '--': {line!r}")
        table = domain if domain is not None else load_domain()
        return ActionRecord(
            name, params, table.roles(name, len(params)), t0, t1, outcome=rest[0], episode_id=episode_id
        )
    if kind == "platform":
        need(13)
        v = _floats(body, where)
        return PlatformRecord(
            (v[0] / 1000, v[1] / 1000, v[2]), (v[3] / 1000, v[4] / 1000, v[5]), t0, t1, episode_id=episode_id
        )
    need(21)  # endEffector
    v = [x / 1000 for x in _floats(body[2:], where)]
    return EndEffectorRecord(
        range=body[0],
        hand=body[1],
        position_start_world=(v[0], v[1], v[2]),
        position_start_base=(v[3], v[4], v[5]),
        position_stop_world=(v[6], v[7], v[8]),
        position_stop_base=(v[9], v[10], v[11]),
        t_start=t0,
        t_stop=t1,
        episode_id=episode_id,
    )


def write_log(
    records: Iterable[Record],
    out: TextIO | str | Path,
    *,
    tz: str | dt.tzinfo = "UTC",
    t_start: float | None = None,
) -> int:
    """Write records one per line; returns the number written (``t_start``: see :func:`format_record`)."""
    if isinstance(out, str | Path):
        with open(out, "w", encoding="utf-8") as fh:
            return write_log(records, fh, tz=tz, t_start=t_start)
    n = 0
    for r in records:
        out.write(format_record(r, tz=tz, t_start=t_start) + "\n")
        n += 1
    return n


def read_log(
    source: TextIO | str | Path,
    *,
    tz: str | dt.tzinfo = "UTC",
    domain: Domain | None = None,
    episode_id: str = "",
    t_start: float | None = None,
) -> list[Record]:
    """Read a log file (blank lines and ``#`` comments skipped; ``t_start``: see :func:`parse_record`)."""
    if isinstance(source, str | Path):
        path = Path(source)
        if not path.is_file():
            raise DataFileError(f"log file not found: {path}")
        with open(path, encoding="utf-8") as fh:
            return read_log(fh, tz=tz, domain=domain, episode_id=episode_id, t_start=t_start)
    table = domain if domain is not None else load_domain()
    name = getattr(source, "name", "log")
    out = []
    for n, line in enumerate(source, 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        out.append(
            parse_record(
                text, tz=tz, domain=table, episode_id=episode_id, where=f"{name}:{n}", t_start=t_start
            )
        )
    return out
