"""Headless viser clients over the real websocket, a free port, and the browser's flags, for the app's tests.

A :class:`HeadlessClient` speaks viser's wire protocol the way the browser
does: it opens the websocket with viser's subprotocol, sends a camera message
(viser counts a client as connected from its first one), decodes every frame
the server sends (so the server's send path runs as for a browser), remembers
the GUI inputs by label, and closes as a tab does. No browser,
no rendering: many clients fit on one small machine. The load benchmark keeps its own
copy (``benchmarks/app_clients.py``).
"""

from __future__ import annotations

import importlib.metadata
import socket
import threading
import time
from typing import Any

import msgspec.msgpack
import websockets.sync.client
import zstandard

__all__ = ["CHROMIUM_ARGS", "HeadlessClient", "close_tabs", "free_port", "open_tab", "serve_demo", "wait_for"]

#: Flags for Debian chromium headless on this kind of machine (software WebGL, no network chatter).
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--use-angle=swiftshader",
]


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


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
    """

    def __init__(self, port: int) -> None:
        self._ws = websockets.sync.client.connect(
            f"ws://127.0.0.1:{port}",
            subprotocols=[f"viser-v{importlib.metadata.version('viser')}"],  # type: ignore[list-item]
            max_size=None,
            open_timeout=30,
        )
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
                inner_size = int.from_bytes(frame[0:8], "little")
                compressed_size = int.from_bytes(frame[8:16], "little")
                inner = zstd.decompress(frame[16 : 16 + compressed_size], max_output_size=inner_size)
                for message in msgspec.msgpack.decode(inner)["messages"]:
                    self._note(message)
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

    # ----------------------------------------------------------------- close
    def close(self) -> None:
        """Close the websocket, as closing the tab does, and wait for the reader to stop."""
        self._ws.close()
        self._reader.join(timeout=30)


# ---------------------------------------------------------------- tabs of a served app, without a browser
def wait_for(predicate, what: str, timeout: float = 120.0) -> None:
    """Poll ``predicate`` until it holds; fail naming ``what`` after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


def serve_demo():
    """The review app serving the bundled demo on a free port of 127.0.0.1 (stop it with ``.stop()``)."""
    from review_app.paths import demo_episode_path
    from review_app.viewer import load_review, serve

    inputs = load_review(episode_file=demo_episode_path(), memory_path=None, episode_id=None)
    return serve(inputs, host="127.0.0.1", port=free_port())


def open_tab(app) -> tuple[HeadlessClient, Any]:
    """A new headless tab of ``app`` and its :class:`~review_app.viewer.Session`, once built."""
    before = set(app.sessions)
    client = HeadlessClient(app.server.get_port())
    wait_for(lambda: set(app.sessions) - before, "the new tab's session")
    (cid,) = set(app.sessions) - before
    return client, app.sessions[cid]


def close_tabs(app, clients) -> None:
    """Close ``clients`` and wait until the app has dropped every session."""
    for client in clients:
        client.close()
    wait_for(lambda: not app.sessions, "every session dropped")
