"""A damaged, busy, full or read-only memory file as one clear message, never a traceback.

:func:`damaged` names what is wrong with the file (from its size and SQLite's
header when they tell more than the error) and what can be done; :func:`guard`
wraps a function of the memory so SQLite's errors become these messages.
"""

from __future__ import annotations

import functools
import inspect
import json
import shlex
import sqlite3
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol, TypeVar, cast

from review_app.errors import MemoryDamagedError, MemoryStoreError

__all__: list[str] = []

_Function = TypeVar("_Function", bound=Callable[..., Any])
_Class = TypeVar("_Class", bound=type)


class _MemoryFile(Protocol):
    """What :func:`guard` reads of the memory it guards: the file and its connection."""

    path: Path
    _conn: sqlite3.Connection


#: The first bytes of every SQLite database file.
_SQLITE_MAGIC = b"SQLite format 3\0"


def is_damage(exc: BaseException) -> bool:
    """Whether an error reading the file means the file itself is damaged (not busy, full or read-only)."""
    if isinstance(exc, json.JSONDecodeError):  # a stored list that no longer parses
        return True
    if not isinstance(exc, sqlite3.DatabaseError):
        return False
    name = getattr(exc, "sqlite_errorname", None) or ""
    text = str(exc)
    return (
        name.startswith(("SQLITE_CORRUPT", "SQLITE_NOTADB"))
        or "malformed" in text
        or text.startswith(("Could not decode to UTF-8", "no such table", "no such column"))
    )


def damage_detail(path: Path, exc: BaseException | None) -> str:
    """What is wrong with a damaged file, from its size and SQLite's header when they tell more than ``exc``."""
    try:
        size = path.stat().st_size
        with path.open("rb") as f:
            header = f.read(100)
    except OSError:
        size, header = -1, b""
    if size == 0:
        return "it is empty (0 bytes), and even a new memory holds its schema"
    if size > 0 and not header.startswith(_SQLITE_MAGIC):
        return (
            "it is not an SQLite database: its first bytes are not SQLite's header "
            "(they were overwritten, or it never was a review-app memory)"
        )
    if 0 < size < 100:
        return f"it is truncated: {size} bytes, shorter than SQLite's 100-byte header"
    if size > 0:
        page_size = int.from_bytes(header[16:18], "big")
        page_size = 65536 if page_size == 1 else page_size
        n_pages = int.from_bytes(header[28:32], "big")
        in_header_size_valid = header[24:28] == header[92:96]
        if in_header_size_valid and n_pages and size < n_pages * page_size:
            return (
                f"it is truncated: its header says {n_pages} pages of {page_size} bytes "
                f"({n_pages * page_size:,} bytes), the file has {size:,} bytes"
            )
    if isinstance(exc, json.JSONDecodeError):
        return f"a stored list of a record or causal event does not parse ({exc})"
    return f"SQLite reports {str(exc)!r}" if exc is not None else "it cannot be read"


def _episode_sources(conn: sqlite3.Connection | None) -> list[str]:
    """The episode files of a (damaged) memory that still exist, when its episodes table can still be read."""
    if conn is None:
        return []
    try:
        rows = conn.execute("SELECT source_path FROM episodes ORDER BY t_start").fetchall()
    except (sqlite3.Error, ValueError):
        return []
    return [str(r[0]) for r in rows if r[0] and Path(str(r[0])).is_file()]


def damaged(path: Path, detail: str, conn: sqlite3.Connection | None = None) -> MemoryDamagedError:
    """The one message for a damaged memory file: what is wrong and what can be done."""
    sources = _episode_sources(conn)
    shown = " ".join(shlex.quote(s) for s in sources[:4]) + (" ..." if len(sources) > 4 else "")
    files = shown if sources else "FILE.mcap ..."
    advice = (
        f"restore it from a backup; or re-ingest its episodes into a new memory "
        f"(review-app ingest {files} --memory NEW.sqlite)"
    )
    try:
        with path.open("rb") as f:
            header = f.read(100)
    except OSError:
        header = b""
    if len(header) == 100 and header.startswith(_SQLITE_MAGIC):  # SQLite's own recovery needs SQLite's header
        advice += (
            f"; or, as a last resort, copy out what SQLite can still read "
            f"(sqlite3 {shlex.quote(str(path))} .recover | sqlite3 NEW.sqlite; rows may be missing or wrong)"
        )
    return MemoryDamagedError(f"the memory file {path} is damaged: {detail}. What can be done: {advice}")


def unusable(path: Path, exc: sqlite3.Error) -> MemoryStoreError | None:
    """A clear error for SQLite failures the user can act on that are not damage (busy, full, read-only, I/O)."""
    name = getattr(exc, "sqlite_errorname", None) or ""
    if name.startswith(("SQLITE_BUSY", "SQLITE_LOCKED")):
        return MemoryStoreError(
            f"the memory file {path} is busy: another process holds it ({exc}); try again when it has finished"
        )
    if name.startswith("SQLITE_FULL"):
        return MemoryStoreError(f"the memory file {path} cannot grow: the disk is full ({exc})")
    if name.startswith("SQLITE_READONLY"):
        return MemoryStoreError(f"the memory file {path} cannot be written: it is read-only ({exc})")
    if name.startswith(("SQLITE_IOERR", "SQLITE_CANTOPEN")):
        return MemoryStoreError(f"the memory file {path} cannot be read or written: {exc}")
    return None


def _server_errors() -> tuple[type[BaseException], ...]:
    """The database server's error classes, once psycopg is loaded (a PostgreSQL memory is open)."""
    psycopg = sys.modules.get("psycopg")
    return (psycopg.Error,) if psycopg is not None else ()


def guard(method: _Function) -> _Function:
    """``method`` with SQLite's errors from a damaged (busy, full, read-only) file as clear messages.

    Its first argument is the memory (a method of :class:`~review_app.memory.Memory`,
    or a function of one): its ``path`` and connection name the file.
    """

    @functools.wraps(method)
    def guarded(memory: _MemoryFile, *args: Any, **kwargs: Any) -> Any:
        caught: tuple[type[BaseException], ...] = (sqlite3.DatabaseError, json.JSONDecodeError)
        try:
            return method(memory, *args, **kwargs)
        except caught + _server_errors() as exc:
            if not isinstance(exc, caught):
                raise MemoryStoreError(f"the memory {memory.path} failed: {str(exc).strip()}") from None
            if is_damage(exc):
                raise damaged(memory.path, damage_detail(memory.path, exc), memory._conn) from None
            plain = unusable(memory.path, exc) if isinstance(exc, sqlite3.Error) else None
            if plain is not None:
                raise plain from None
            raise

    return cast(_Function, guarded)


def guard_public_methods(cls: _Class) -> _Class:
    """Guard every public method of the memory, so no query anywhere shows a damaged file as a traceback."""
    for name, value in list(vars(cls).items()):
        if not name.startswith("_") and inspect.isfunction(value):
            setattr(cls, name, guard(value))
    return cls
