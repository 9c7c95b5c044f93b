"""A real PostgreSQL server for the tests: Debian's binaries, ``initdb`` and ``pg_ctl`` into a temporary folder.

:func:`start_server` makes a cluster owned by a non-root user (PostgreSQL refuses to
run as root; as root the tests use ``nobody``), listening on 127.0.0.1 at a free
port with ``trust`` authentication, and :meth:`PgServer.new_database` gives each
test its own empty database. A server that cannot start fails the tests loudly
(``scripts/bootstrap.sh`` installs Debian's ``postgresql``): they never skip.
"""

from __future__ import annotations

import itertools
import os
import shutil
import socket
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import pytest

PG_BIN_DIRS = sorted(Path("/usr/lib/postgresql").glob("*/bin"), reverse=True)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class PgServer:
    """One running test cluster."""

    bin_dir: Path
    data_dir: Path
    port: int
    user: str | None
    _names: itertools.count = field(default_factory=lambda: itertools.count(1))

    def url(self, database: str = "postgres") -> str:
        return f"postgresql://postgres@127.0.0.1:{self.port}/{database}"

    def new_database(self, prefix: str = "memory") -> str:
        """A new empty database; its URL."""
        import psycopg

        name = f"{prefix}_{os.getpid()}_{next(self._names)}"
        with psycopg.connect(self.url(), autocommit=True) as conn:
            conn.execute(f'CREATE DATABASE "{name}"')
        return self.url(name)

    def stop(self) -> None:
        _run(self, "pg_ctl", "stop", "-D", str(self.data_dir), "-m", "fast", "-w")


def _run(server: PgServer, tool: str, *args: str) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(
        [str(server.bin_dir / tool), *args],
        user=server.user,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    if done.returncode != 0:
        log = server.data_dir.parent / "server.log"
        tail = log.read_text(errors="replace")[-2000:] if log.is_file() else ""
        pytest.fail(
            f"PostgreSQL test server: {tool} {' '.join(args)} failed (exit {done.returncode}):\n"
            f"{done.stdout}{done.stderr}{tail}\n(install Debian's postgresql: scripts/bootstrap.sh)",
            pytrace=False,
        )
    return done


def start_server() -> PgServer:
    """Start a fresh cluster; fails the test session (never skips) when it cannot."""
    if not PG_BIN_DIRS or not (PG_BIN_DIRS[0] / "initdb").is_file():
        pytest.fail(
            "PostgreSQL's server binaries are not installed (no /usr/lib/postgresql/*/bin/initdb): "
            "apt-get install -y postgresql (scripts/bootstrap.sh does it as root)",
            pytrace=False,
        )
    user = "nobody" if os.geteuid() == 0 else None
    root = Path(tempfile.mkdtemp(prefix="review-app-pg-"))
    data_dir = root / "data"
    data_dir.mkdir()
    if user is not None:
        shutil.chown(root, user)
        shutil.chown(data_dir, user)
    server = PgServer(PG_BIN_DIRS[0], data_dir, _free_port(), user)
    _run(server, "initdb", "-D", str(data_dir), "-U", "postgres", "-A", "trust", "--no-locale", "-E", "UTF8")
    options = f"-h 127.0.0.1 -p {server.port} -k {root} -c fsync=off -c max_connections=100"
    _run(server, "pg_ctl", "start", "-D", str(data_dir), "-l", str(root / "server.log"), "-o", options, "-w")
    return server
