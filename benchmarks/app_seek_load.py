"""Seeks under load and memory per client: several tabs scrub a generated 4-hour day (issue 12, item 7).

The server runs in this process on a generated day (simulated once, then kept
in the cache folder). Five headless viser clients (:mod:`.app_clients`, real
websockets, no browser) run in a child process so their decoding does not
hold this process's interpreter, and scrub at once: drags at 30 updates a
second, jumps anywhere on the timeline, and presses of the step buttons.

- ``seek_server_ms_*``: server-side, from the moment the server received a
  seek (a slider update or a step press) to the moment the poses answering it
  (or a newer seek of the same tab, which replaces it) were queued to that
  tab; recorded by each session.
- ``seek_client_ms_*``: as the clients see it, from sending a seek to the
  frame whose clock shows it (or a newer seek) arriving.
- ``rss_mb_*``: this process's resident memory with the day loaded, with five
  clients, and after many connects and disconnects (half of them while the
  tab is still being built, as a reload does) once all have gone.
"""

from __future__ import annotations

import gc
import hashlib
import multiprocessing
import os
import re
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["day_file", "run"]

HOURS = 4.0
CLIENTS = 5
SCRUB_S = 20.0
UPDATES_PER_S = 30.0
RECONNECTS = 75

_CLOCK = re.compile(r"`\s*(-?\d+\.\d\d) s`")


def cache_root() -> Path:
    """The benchmarks' cache folder ($REVIEW_APP_CACHE, else ~/.cache/review_app), ``bench/`` in it."""
    root = os.environ.get("REVIEW_APP_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "review_app"
    )
    return Path(root) / "bench"


def day_file(hours: float, *, seed: int = 1) -> Path:
    """A generated day of ``hours`` as an episode file, simulated once and cached.

    The cache key hashes the simulator's modules and the day scenario, so a changed
    generator makes a new file instead of reusing a stale one.
    """
    from review_app import simulate as simulate_module
    from review_app.episode import write_episode
    from review_app.simulate import scenario_dir, simulate

    digest = hashlib.sha256()
    for source in sorted(Path(simulate_module.__file__).parent.glob("*.py")):  # the whole package
        digest.update(source.read_bytes())
    digest.update((scenario_dir() / "day.toml").read_bytes())
    path = cache_root() / f"day-{hours:g}h-seed{seed}-{digest.hexdigest()[:16]}.mcap"
    if not path.is_file():
        path.parent.mkdir(parents=True, exist_ok=True)
        write_episode(simulate("day", hours=hours, seed=seed), path)  # written beside, renamed into place
    return path


# --------------------------------------------------------------- the clients
class _Scrubber:
    """One tab's scrubbing, with the client-side latency of each seek."""

    def __init__(self, port: int, duration_s: float) -> None:
        from benchmarks.app_clients import HeadlessClient

        self.duration_s = duration_s
        self._lock = threading.Lock()
        #: Seeks sent and not yet answered: (sent at, clock text or None for a step).
        self._pending: list[tuple[float, str | None]] = []
        self.latencies_s: list[float] = []
        self.sent = 0
        self.client = HeadlessClient(port, on_message=self._on_message)

    def _on_message(self, message: dict[str, Any], arrived: float) -> None:
        if message.get("type") != "GuiUpdateMessage":
            return
        # A markdown element's text travels as its "_markdown" property.
        content = message.get("updates", {}).get("_markdown")
        match = _CLOCK.match(content) if isinstance(content, str) else None
        if match is None:
            return
        shown = match.group(1)
        with self._lock:
            answered = next(
                (k for k in range(len(self._pending) - 1, -1, -1) if self._pending[k][1] == shown), None
            )
            if answered is None:  # a step's answer: the oldest step still waiting
                answered = next((k for k, (_, value) in enumerate(self._pending) if value is None), None)
            if answered is None:
                return
            self.latencies_s += [arrived - sent for sent, _ in self._pending[: answered + 1]]
            del self._pending[: answered + 1]

    def scrub(self, seconds: float, seed: int) -> None:
        """Drags, jumps and steps for ``seconds`` at :data:`UPDATES_PER_S`."""
        rng = np.random.default_rng(seed)
        value = float(rng.uniform(0, self.duration_s))
        period = 1.0 / UPDATES_PER_S
        stop = time.perf_counter() + seconds
        next_send = time.perf_counter()
        velocity = 0.0
        last = -1.0
        while time.perf_counter() < stop:
            roll = rng.random()
            if roll < 0.05:
                self._send_step(forward=bool(rng.random() < 0.7))
            else:
                if roll < 0.10:  # a click somewhere on the timeline
                    value = float(rng.uniform(0, self.duration_s))
                else:  # dragging: a wandering speed, up to a few percent of the day per update
                    velocity = 0.8 * velocity + 0.2 * float(rng.normal(0, 0.01 * self.duration_s))
                    if not 0.0 <= value + velocity <= self.duration_s:
                        velocity = -velocity  # bounce off the ends of the timeline
                    value = float(np.clip(value + velocity, 0.0, self.duration_s))
                shown = round(value, 2)
                if shown == last:  # the page sends only changes
                    shown = round(shown + (0.01 if shown + 0.01 <= self.duration_s else -0.01), 2)
                self._send_value(shown)
                last = shown
            next_send += period
            time.sleep(max(0.0, next_send - time.perf_counter()))

    def _send_value(self, value: float) -> None:
        with self._lock:
            self._pending.append((time.perf_counter(), f"{value:.2f}"))
            self.sent += 1
        self.client.set_value("time (s)", value)

    def _send_step(self, *, forward: bool) -> None:
        with self._lock:
            self._pending.append((time.perf_counter(), None))
            self.sent += 1
        self.client.set_value("step", "step forward ▶" if forward else "◀ step back")

    def unanswered(self) -> int:
        with self._lock:
            return len(self._pending)


def _clients_process(port: int, n: int, duration_s: float, scrub_s: float, ready, go, out) -> None:
    """Child process: connect ``n`` tabs, scrub them all at once, report their latencies."""
    scrubbers = [_Scrubber(port, duration_s) for _ in range(n)]
    for s in scrubbers:
        s.client.wait_for_input("time (s)")
        s.client.wait_for_input("step")
    ready.set()
    go.wait()
    threads = [
        threading.Thread(target=s.scrub, args=(scrub_s, 100 + k), daemon=True)
        for k, s in enumerate(scrubbers)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    deadline = time.perf_counter() + 15.0
    while any(s.unanswered() for s in scrubbers) and time.perf_counter() < deadline:
        time.sleep(0.05)
    out.put(
        {
            "latencies_s": [x for s in scrubbers for x in s.latencies_s],
            "sent": sum(s.sent for s in scrubbers),
            "unanswered": sum(s.unanswered() for s in scrubbers),
        }
    )
    for s in scrubbers:
        s.client.close()


# --------------------------------------------------------------------- run
def _percentiles(prefix: str, values_s: list[float], out: dict[str, float | str]) -> None:
    if not values_s:
        out[f"{prefix}_ms_p95"] = "no seeks measured"
        return
    ms = np.asarray(values_s) * 1e3
    out[f"{prefix}_ms_p50"] = float(np.percentile(ms, 50))
    out[f"{prefix}_ms_p95"] = float(np.percentile(ms, 95))
    out[f"{prefix}_ms_max"] = float(ms.max())
    out[f"{prefix}_count"] = float(ms.size)


def _wait(predicate, what: str, timeout_s: float = 300.0) -> None:
    if not _settles(predicate, timeout_s):
        raise TimeoutError(f"benchmark: {what} not reached in {timeout_s:.0f} s")


def _settles(predicate, timeout_s: float) -> bool:
    """Whether ``predicate()`` becomes true within ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


def run(*, quick: bool = False) -> dict[str, float | str]:
    from benchmarks.app_browser import free_port
    from benchmarks.app_clients import HeadlessClient, rss_mb
    from review_app.viewer import load_review, serve

    hours, scrub_s, reconnects = (0.25, 4.0, 6) if quick else (HOURS, SCRUB_S, RECONNECTS)
    path = day_file(hours)
    out: dict[str, float | str] = {"day_hours": hours, "clients": float(CLIENTS)}
    inputs = load_review(episode_file=path, memory_path=None, episode_id=None)
    replay = inputs.replay
    assert replay is not None, "load_review always builds the replay"
    out["day_samples"] = float(replay.overview.n_samples)
    app = serve(inputs, host="127.0.0.1", port=free_port())
    try:
        port = app.server.get_port()
        gc.collect()
        out["rss_mb_served_no_clients"] = rss_mb()

        ctx = multiprocessing.get_context("spawn")
        ready, go, results = ctx.Event(), ctx.Event(), ctx.Queue()
        duration = replay.t_stop - replay.t_start
        child = ctx.Process(
            target=_clients_process, args=(port, CLIENTS, duration, scrub_s, ready, go, results)
        )
        t0 = time.perf_counter()
        child.start()
        _wait(ready.is_set, "clients connected")
        _wait(lambda: len(app.sessions) == CLIENTS, f"{CLIENTS} sessions built")
        out["five_tabs_ready_s"] = time.perf_counter() - t0
        gc.collect()
        out["rss_mb_with_5_clients"] = rss_mb()
        for session in app.sessions.values():
            getattr(session, "seek_latencies_s", []).clear()
        go.set()
        client_side = results.get(timeout=scrub_s + 120)
        server_side = [x for s in app.sessions.values() for x in getattr(s, "seek_latencies_s", [])]
        child.join(timeout=60)
        _percentiles("seek_server", server_side, out)
        _percentiles("seek_client", client_side["latencies_s"], out)
        out["seeks_sent"] = float(client_side["sent"])
        out["seeks_unanswered"] = float(client_side["unanswered"])
        _settles(lambda: not app.sessions, 30.0)
        out["live_sessions_after_clients_closed"] = float(len(app.sessions))
        time.sleep(1.5)  # the app gives a closed tab's memory back a second after it leaves
        gc.collect()
        out["rss_mb_after_clients_closed"] = rss_mb()

        for k in range(reconnects):
            known = set(app.sessions)
            client = HeadlessClient(port)
            client.wait_for_input("time (s)")
            if k % 2 == 0:  # a tab that stays until it is built; the others reload mid-build
                _wait(lambda known=known: bool(set(app.sessions) - known), "a session built")
            client.close()
        _settles(lambda: len(app.sessions) == 0, 120.0)
        time.sleep(1.0)
        gc.collect()
        out["reconnects"] = float(reconnects)
        out["rss_mb_after_reconnects_all_gone"] = rss_mb()
        out["live_sessions_after_reconnects"] = float(len(app.sessions))
    finally:
        app.stop()
    out["budget_seek_server_ms_p95"] = 50.0
    out["note"] = (
        f"{CLIENTS} headless clients scrub at once ({UPDATES_PER_S:g} updates/s each, drags, jumps, steps) "
        f"for {scrub_s:g} s; every seek counted"
    )
    return out
