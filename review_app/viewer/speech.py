"""Speech that queues: each sentence is spoken whole, in order, by one player in the page.

The server synthesizes the sentences one after another (one worker per tab, in the order
they were said) and pushes those ready to the page as the bridge's ``speech`` state
(:mod:`review_app.viewer.bridge`); ``assets/bridge.js`` plays them one after another with a
single ``<audio>`` element, in a small player box that shows the sentence being read with
a stop and a replay-the-last-sentence button, and sends a ``spoken`` event as each one
ends. A spoken sentence leaves the queue.

Playback waits for the reader: while sentences are still to be read, :meth:`SpeechQueue.holding`
is true and the tab's playhead does not advance (the player says "playback waits for the
reader"). So that a page that cannot play sound (the browser blocked it, no audio device)
never stops playback for good, each sentence holds it at most for its own length and a few
seconds more; a sentence the page could not play is reported (``ok: false``) and shown.
"""

from __future__ import annotations

import base64
import io
import logging
import queue
import threading
import time
import wave
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from review_app.errors import ReviewAppError
from review_app.viewer.bridge import PageBridge

__all__ = ["SpeechItem", "SpeechQueue", "wav_duration_s"]

#: Seconds a sentence may hold playback beyond its own length (the page may be slow to start it).
HOLD_SLACK_S = 4.0
#: Seconds a sentence still being synthesized may hold playback.
SYNTHESIS_HOLD_S = 20.0
#: The most sentences waiting to be read; an older unread one is dropped (and said so) past it.
MAX_QUEUED = 6

log = logging.getLogger(__name__)


def wav_duration_s(data_url: str) -> float:
    """The length in seconds of a ``data:audio/wav;base64,...`` URL's sound."""
    raw = base64.b64decode(data_url.split(",", 1)[1])
    with wave.open(io.BytesIO(raw)) as wav:
        return wav.getnframes() / float(wav.getframerate())


@dataclass
class SpeechItem:
    """One sentence on its way to the page."""

    id: int
    text: str
    said_at: float
    src: str | None = None
    duration_s: float = 0.0
    #: When it was pushed to the page (None: still being synthesized).
    sent_at: float | None = None
    #: When the page said it had ended, and whether it played.
    spoken_at: float | None = None
    ok: bool | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def _default_synthesize(text: str) -> str:
    from review_app.voice import speech_data_url

    return speech_data_url(text)


class SpeechQueue:
    """One tab's reader: :meth:`say` queues a sentence; the page reads them in order."""

    def __init__(
        self,
        bridge: PageBridge,
        *,
        on_error: Callable[[str], None] = lambda message: None,
        synthesize: Callable[[str], str] = _default_synthesize,
    ) -> None:
        self._bridge = bridge
        self._on_error = on_error
        self._synthesize = synthesize
        self._lock = threading.Lock()
        self._items: list[SpeechItem] = []
        self._next_id = 1
        self._stop_seq = 0
        self._waiting = False
        self._hold_until = 0.0
        self._work: queue.Queue[SpeechItem | None] = queue.Queue()
        self._worker: threading.Thread | None = None
        self.closed = False
        #: Every sentence said, oldest first (the last 200), with when it was sent and spoken.
        self.log: list[SpeechItem] = []
        bridge.on("spoken", self._spoken)
        bridge.on("speech", self._page_action)

    # ------------------------------------------------------------- the server
    def say(self, text: str) -> SpeechItem:
        """Queue ``text`` to be read after what is queued already; returns at once."""
        with self._lock:
            item = SpeechItem(id=self._next_id, text=text, said_at=time.time())
            self._next_id += 1
            self._items.append(item)
            self.log = [*self.log[-199:], item]
            dropped = [it for it in self._items[:-MAX_QUEUED]]
            for it in dropped:
                it.ok, it.extra["dropped"] = False, True
                self._items.remove(it)
            if self._worker is None:
                self._worker = threading.Thread(target=self._run, name="review-app-speech", daemon=True)
                self._worker.start()
        self._work.put(item)
        if dropped:
            self._on_error(f"{len(dropped)} sentence(s) not read: the reader fell behind")
        self._push()
        return item

    def stop(self) -> None:
        """Stop reading: the page stops the sentence it reads and forgets the queue."""
        with self._lock:
            for it in self._items:
                it.ok = False
                it.extra["stopped"] = True
            self._items = []
            self._stop_seq += 1
            self._hold_until = 0.0
        self._push()

    def holding(self) -> bool:
        """Whether playback should wait: sentences are still to be read (and have not overstayed)."""
        now = time.time()
        with self._lock:
            synthesizing = any(it.src is None and now - it.said_at < SYNTHESIS_HOLD_S for it in self._items)
            reading = any(it.src is not None for it in self._items) and now < self._hold_until
            waiting = synthesizing or reading
            changed = waiting != self._waiting
            self._waiting = waiting
        if changed:
            self._push()
        return waiting

    @property
    def pending(self) -> tuple[SpeechItem, ...]:
        """The sentences still to be read, in order."""
        with self._lock:
            return tuple(self._items)

    def close(self) -> None:
        """The tab has gone: drop the queue and end the worker."""
        self.closed = True
        with self._lock:
            self._items = []
        self._work.put(None)

    # ---------------------------------------------------------------- worker
    def _run(self) -> None:
        while True:
            item = self._work.get()
            if item is None or self.closed:
                return
            with self._lock:
                wanted = item in self._items
            if not wanted:
                continue  # stopped or dropped before its turn
            try:
                src = self._synthesize(item.text)
                duration = wav_duration_s(src)
            except (ReviewAppError, ValueError, EOFError, wave.Error) as exc:
                with self._lock:
                    item.ok = False
                    if item in self._items:
                        self._items.remove(item)
                self._on_error(f"no speech: {exc}")
                self._push()
                continue
            now = time.time()
            with self._lock:
                if item not in self._items:
                    continue
                item.src, item.duration_s, item.sent_at = src, duration, now
                self._hold_until = max(self._hold_until, now) + duration + HOLD_SLACK_S
            self._push()

    # ------------------------------------------------------------------ page
    def _spoken(self, event: dict) -> None:
        with self._lock:
            for it in self._items:
                if it.id == event["id"]:
                    it.spoken_at = time.time()
                    it.ok = bool(event.get("ok", True))
                    self._items.remove(it)
                    break
            else:
                return
        self._push()

    def _page_action(self, event: dict) -> None:
        if event.get("action") == "stop":
            self.stop()

    def _push(self) -> None:
        if self.closed:
            return
        with self._lock:
            state = {
                "items": [{"id": it.id, "text": it.text, "src": it.src} for it in self._items if it.src],
                "reading": [it.text for it in self._items],
                "waiting": self._waiting,
                "stop": self._stop_seq,
            }
        self._bridge.push(speech=state)
