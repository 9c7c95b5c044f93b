"""What ``serve`` and ``demo`` share: the server options, the URL people open, serving until Ctrl-C."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from review_app.viewer import ReviewInputs

__all__ = ["PORT_RANGE", "add_server_arguments", "port_number", "serve_until_interrupted", "url", "wait"]

#: Ports a server can bind; 0 asks the system for a free one.
PORT_RANGE = (0, 65535)


def port_number(text: str) -> int:
    """``--port``'s value as a port number; argparse shows the message of a bad one."""
    lo, hi = PORT_RANGE
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not lo <= port <= hi:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a port: give a whole number from {lo} to {hi} (0 picks a free port)"
        )
    return port


def url(host: str, port: int) -> str:
    """The address people open: ``http://host:port`` (IPv6 hosts in brackets)."""
    return f"http://[{host}]:{port}" if ":" in host else f"http://{host}:{port}"


def add_server_arguments(p: argparse.ArgumentParser) -> None:
    """``--host``, ``--port`` and the data-folder options of a command that serves the app."""
    p.add_argument(
        "--host", default="127.0.0.1", help="address to serve on (default: 127.0.0.1, this machine only)"
    )
    p.add_argument(
        "--port",
        type=port_number,
        default=8080,
        help="port to serve on, 0 for any free one (default: 8080)",
    )
    p.add_argument(
        "--robot", type=Path, help="robot description (.toml or .urdf); default: the episode's own"
    )
    p.add_argument("--maps", type=Path, help="folder of kitchen maps (default: the bundled maps/)")
    p.add_argument("--scenes", type=Path, help="folder of scene geometry (default: the bundled scenes/)")


def serve_until_interrupted(inputs: ReviewInputs, *, host: str, port: int, what: str) -> int:
    """Serve ``inputs``, print the URL, and stop cleanly on Ctrl-C."""
    from review_app.viewer import serve

    app = serve(inputs, host=host, port=port)
    print(f"Review app for {what}: {url(host, app.server.get_port())}  (Ctrl-C to stop)", flush=True)
    try:
        wait()
    finally:
        app.stop()
    return 0


def wait() -> None:
    """Sleep until Ctrl-C."""
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
