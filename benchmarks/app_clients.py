"""Headless viser clients over the real websocket, for the app's load benchmark and tests.

A :class:`HeadlessClient` speaks viser's wire protocol the way the browser
does: it opens the websocket with viser's subprotocol, sends a camera message
(viser counts a client as connected from its first one), decodes every frame
the server sends (so the server's send path runs as for a browser), remembers
the GUI inputs by label, and sets their values as a drag would. No browser,
no rendering: many clients fit on one small machine.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import msgspec.msgpack
import viser
import websockets.sync.client
import zstandard

__all__ = ["HeadlessClient", "rss_mb"]


def rss_mb() -> float:
    """This process's resident set size in MB (Linux ``/proc``; 0.0 where unavailable)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return 0.0


def _camera_message() -> bytes:
    return msgspec.msgpack.encode(
        {
            "type": "ViewerCameraMessage",
            "wxyz": (1.0, 0.0, 0.0, 0.0),
            "position": (0.0, -3.0, 3.0),
            "fov": 1.0,
            "near": 0.01,
            "far": 1000.0,
            "image_height": 720,
            "image_width": 1280,
            "look_at": (0.0, 0.0, 0.0),
            "up_direction": (0.0, 0.0, 1.0),
        }
    )


class HeadlessClient:
    """One viser client without a browser.

    Args:
        port: the viser server's port on 127.0.0.1.
        on_message: called on the reading thread with each message the server sends
            (a dict with its ``type``) and the ``time.perf_counter()`` of its frame's arrival.
    """

    def __init__(
        self, port: int, *, on_message: Callable[[dict[str, Any], float], None] | None = None
    ) -> None:
        self._ws = websockets.sync.client.connect(
            f"ws://127.0.0.1:{port}",
            subprotocols=[f"viser-v{viser.__version__}"],  # type: ignore[list-item]
            max_size=None,
            open_timeout=30,
        )
        self._on_message = on_message
        self._lock = threading.Lock()
        self._uuid_from_label: dict[str, str] = {}
        self._closed = threading.Event()
        self._reader = threading.Thread(target=self._read, name="headless-viser-client", daemon=True)
        self._reader.start()
        self._ws.send(_camera_message())

    # ------------------------------------------------------------------ read
    def _read(self) -> None:
        zstd = zstandard.ZstdDecompressor()
        try:
            for frame in self._ws:
                assert isinstance(frame, bytes)
                arrived = time.perf_counter()
                inner_size = int.from_bytes(frame[0:8], "little")
                compressed_size = int.from_bytes(frame[8:16], "little")
                inner = zstd.decompress(frame[16 : 16 + compressed_size], max_output_size=inner_size)
                for message in msgspec.msgpack.decode(inner)["messages"]:
                    self._note(message)
                    if self._on_message is not None:
                        self._on_message(message, arrived)
        except websockets.exceptions.ConnectionClosed:
            pass
        finally:
            self._closed.set()

    def _note(self, message: dict[str, Any]) -> None:
        with self._lock:
            props = message.get("props")
            if message.get("type") != "GuiRemoveMessage" and isinstance(props, dict) and "label" in props:
                self._uuid_from_label.setdefault(str(props["label"]), str(message["uuid"]))

    def wait_for_input(self, label: str, *, timeout_s: float = 120.0) -> str:
        """Wait until the GUI input labelled ``label`` has arrived; return its uuid."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self._lock:
                uuid = self._uuid_from_label.get(label)
            if uuid is not None:
                return uuid
            if self._closed.is_set():
                raise RuntimeError(f"the server closed the connection before sending {label!r}")
            time.sleep(0.005)
        raise TimeoutError(f"no GUI input labelled {label!r} within {timeout_s:.0f} s")

    # ----------------------------------------------------------------- write
    def set_value(self, label: str, value: Any) -> None:
        """Set the GUI input ``label`` to ``value``, as the page does when the user moves it."""
        uuid = self.wait_for_input(label)
        self._ws.send(
            msgspec.msgpack.encode({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})
        )

    def close(self) -> None:
        """Close the websocket, as closing the tab does, and wait for the reader to stop."""
        self._ws.close()
        self._reader.join(timeout=30)
