"""Playback timing: the frame clock every playing tab advances on, and a tab's coalesced seeks."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["FPS", "PendingSeeks", "SeekRequest", "run_frames"]

FPS = 30.0
#: While seeks stream in, the plot's playhead and the segment under the playhead are redrawn
#: at most this often (seconds); the last seek's are always drawn.
REFRESH_S = 0.2


def run_frames(stop: threading.Event, tick: Callable[[float], None], *, fps: float = FPS) -> None:
    """Call ``tick(dt)`` ``fps`` times a second on a fixed schedule until ``stop`` is set."""
    period = 1.0 / fps
    last = next_frame = time.perf_counter()
    while not stop.is_set():
        now = time.perf_counter()
        dt, last = now - last, now
        tick(dt)
        next_frame = max(next_frame + period, time.perf_counter())
        time.sleep(max(0.0, next_frame - time.perf_counter()))


@dataclass(frozen=True)
class SeekRequest:
    """What the seeks pending since the last frame add up to."""

    #: The newest absolute target (epoch s), or None when only steps came in.
    t: float | None
    #: Seconds the steps since that target add to it (or to the playhead).
    delta: float
    #: Whether the newest target came from the time slider (which then already shows it).
    from_slider: bool
    #: When each coalesced request arrived (``time.time()``).
    arrivals: tuple[float, ...]


class PendingSeeks:
    """Seeks from the page, coalesced: one worker draws only the newest.

    A fast drag never queues up frames the reviewer has already scrubbed past.
    A step (``delta``) adds to the pending target, so quick step presses all count.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._t: float | None = None
        self._delta = 0.0
        self._from_slider = False
        self._arrivals: list[float] = []
        self._working = False
        self._closed = False

    def add(self, t: float | None, *, delta: float, from_slider: bool) -> bool:
        """Note a request; True when no worker is running and the caller must start one."""
        with self._lock:
            if self._closed:
                return False
            if t is not None:
                self._t, self._delta, self._from_slider = t, 0.0, from_slider
            else:
                self._delta += delta
                self._from_slider = False  # a step moves the slider too
            self._arrivals.append(time.time())
            if self._working:
                return False  # the running worker picks it up
            self._working = True
            return True

    def take(self) -> SeekRequest | None:
        """The pending requests as one, emptied; None (and the worker is done) when there are none."""
        with self._lock:
            if not self._arrivals or self._closed:
                self._working = False
                self._arrivals = []
                return None
            request = SeekRequest(self._t, self._delta, self._from_slider, tuple(self._arrivals))
            self._t, self._delta, self._arrivals = None, 0.0, []
            return request

    def close(self) -> None:
        """Drop what is pending and refuse what comes later."""
        with self._lock:
            self._closed = True
            self._arrivals = []
