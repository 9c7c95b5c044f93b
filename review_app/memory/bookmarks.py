"""Reviewers' bookmarks: a named time span of an episode with a note, who made it and when.

Kept in the memory's ``bookmarks`` table (schema 5, :mod:`review_app.memory.schema`), so every
reviewer of a memory, on a file or on PostgreSQL, sees the same ones. :class:`BookmarkStore` is
the part of :class:`~review_app.memory.Memory` that adds, lists, edits and removes them; every
value is checked first, with a message that names what is wrong and what is valid.
"""

from __future__ import annotations

import getpass
import math
import sqlite3
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from review_app.errors import QueryError, UnknownNameError

from .damage import guard_public_methods

__all__ = ["Bookmark", "BookmarkStore", "UnknownBookmarkError", "reviewer_name"]

#: Longest bookmark name and note (characters).
NAME_MAX = 120
NOTE_MAX = 4000
#: Slack at the episode's ends (seconds): a span ending at the episode's last sample is inside it.
_EDGE_S = 1e-6

_COLUMNS = "id, episode_id, t_from, t_to, name, note, made_by, made_at, updated_at"


@dataclass(frozen=True)
class Bookmark:
    """One bookmark: a named span ``t_from``..``t_to`` (epoch seconds) of one episode."""

    id: int
    episode_id: str
    t_from: float
    t_to: float
    name: str
    note: str
    #: The reviewer who made it.
    by: str
    #: Wall time it was made and last changed (epoch seconds).
    made_at: float
    updated_at: float

    @property
    def duration_s(self) -> float:
        return self.t_to - self.t_from

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "episode_id": self.episode_id,
            "t_from": self.t_from,
            "t_to": self.t_to,
            "name": self.name,
            "note": self.note,
            "by": self.by,
            "made_at": self.made_at,
            "updated_at": self.updated_at,
        }


class UnknownBookmarkError(UnknownNameError):
    """A bookmark id the memory does not hold; the message lists those it does (id and name)."""

    def __init__(self, bookmark_id: object, where: object, known: list[Bookmark]) -> None:
        self.kind, self.name = "bookmark", str(bookmark_id)
        self.known = tuple(str(b.id) for b in known)
        shown = ", ".join(f"{b.id} {b.name!r}" for b in known[:20])
        if len(known) > 20:
            shown += f", ... ({len(known)} in all)"
        Exception.__init__(
            self, f"no bookmark {bookmark_id} in the memory {where}; its bookmarks: {shown or '(none)'}"
        )


def reviewer_name() -> str:
    """Who is reviewing, when nobody says: the operating system's user name (``reviewer`` if it has none)."""
    try:
        return getpass.getuser() or "reviewer"
    except (KeyError, OSError):  # no login name and no user database entry (a bare container)
        return "reviewer"


def _text(value: str, what: str, limit: int, *, one_line: bool) -> str:
    if not isinstance(value, str):
        raise QueryError(f"the bookmark's {what} must be text, not {type(value).__name__}")
    text = value.strip()
    if one_line and any(c in text for c in "\r\n\t"):
        raise QueryError(f"the bookmark's {what} {text[:40]!r} must be one line (no line breaks or tabs)")
    if len(text) > limit:
        raise QueryError(f"the bookmark's {what} is {len(text)} characters long: give at most {limit}")
    return text


def _name(value: str) -> str:
    name = _text(value, "name", NAME_MAX, one_line=True)
    if not name:
        raise QueryError("the bookmark's name is empty: give it a few words (what happens in the span)")
    return name


def _by(value: str | None) -> str:
    by = _text(reviewer_name() if value is None else value, "reviewer name (by)", NAME_MAX, one_line=True)
    if not by:
        raise QueryError("the bookmark's reviewer name (by) is empty: give who made it")
    return by


@guard_public_methods
class BookmarkStore:
    """The bookmark methods of :class:`~review_app.memory.Memory` (its connection, path and episodes)."""

    _conn: sqlite3.Connection
    path: Path
    _episode_ids: Callable[[], list[str]]

    # ------------------------------------------------------------- checking
    def _episode_span(self, episode_id: str) -> tuple[float, float]:
        row = self._conn.execute(
            "SELECT t_start, t_stop FROM episodes WHERE episode_id = ?", (episode_id,)
        ).fetchone()
        if row is None:
            raise UnknownNameError("episode", episode_id, self._episode_ids())
        return float(row[0]), float(row[1])

    def _check_span(self, episode_id: str, t_from: float, t_to: float) -> tuple[float, float]:
        start, stop = self._episode_span(episode_id)
        for what, value in (("start", t_from), ("end", t_to)):
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise QueryError(f"the bookmark's {what} {value!r} is not a finite time (epoch seconds)")
        t_from, t_to = float(t_from), float(t_to)
        if not t_from < t_to:
            raise QueryError(
                f"the bookmark's end ({t_to - start:.3f} s from the start of episode {episode_id!r}) must be "
                f"after its start ({t_from - start:.3f} s)"
            )
        if t_from < start - _EDGE_S or t_to > stop + _EDGE_S:
            raise QueryError(
                f"the bookmark {t_from - start:.3f} s to {t_to - start:.3f} s is outside episode "
                f"{episode_id!r}, which lasts {stop - start:.3f} s: give a span between 0 and "
                f"{stop - start:.3f} s from its start"
            )
        return max(t_from, start), min(t_to, stop)

    def _row(self, bookmark_id: int) -> tuple[Any, ...] | None:
        if isinstance(bookmark_id, bool) or not isinstance(bookmark_id, int):
            try:
                bookmark_id = int(str(bookmark_id).strip())
            except ValueError:
                return None
        return self._conn.execute(f"SELECT {_COLUMNS} FROM bookmarks WHERE id = ?", (bookmark_id,)).fetchone()

    # --------------------------------------------------------------- public
    def bookmarks(self, *, episode_id: str | None = None) -> list[Bookmark]:
        """The bookmarks of one episode (or of all), in time order.

        Raises:
            UnknownNameError: an unknown episode (lists the known ones).
        """
        if episode_id is None:
            rows = self._conn.execute(f"SELECT {_COLUMNS} FROM bookmarks ORDER BY t_from, t_to, id")
        else:
            self._episode_span(episode_id)
            rows = self._conn.execute(
                f"SELECT {_COLUMNS} FROM bookmarks WHERE episode_id = ? ORDER BY t_from, t_to, id",
                (episode_id,),
            )
        return [Bookmark(*row) for row in rows.fetchall()]

    def bookmark(self, bookmark_id: int) -> Bookmark:
        """One bookmark by id.

        Raises:
            UnknownBookmarkError: no such bookmark (lists the memory's: id and name).
        """
        row = self._row(bookmark_id)
        if row is None:
            raise UnknownBookmarkError(bookmark_id, self.path, self.bookmarks())
        return Bookmark(*row)

    def bookmarks_version(self) -> tuple[int, int, float]:
        """A token that changes whenever a bookmark is added, changed or removed (pages poll it)."""
        n, last_id, last_change = self._conn.execute(
            "SELECT count(*), COALESCE(MAX(id), 0), COALESCE(MAX(updated_at), 0) FROM bookmarks"
        ).fetchone()
        return int(n), int(last_id), float(last_change)

    def add_bookmark(
        self,
        episode_id: str,
        *,
        t_from: float,
        t_to: float,
        name: str,
        note: str = "",
        by: str | None = None,
    ) -> Bookmark:
        """Bookmark ``t_from``..``t_to`` (epoch seconds) of an episode; the new bookmark, with its id.

        Args:
            by: the reviewer's name (default: the operating system's user, :func:`reviewer_name`).

        Raises:
            UnknownNameError: an unknown episode (lists the known ones).
            QueryError: an empty or over-long name, a span that is empty, reversed or outside the episode.
        """
        t_from, t_to = self._check_span(episode_id, t_from, t_to)
        name, text, who = _name(name), _text(note, "note", NOTE_MAX, one_line=False), _by(by)
        now = time.time()
        row = self._conn.execute(
            "INSERT INTO bookmarks(episode_id, t_from, t_to, name, note, made_by, made_at, updated_at) "
            f"VALUES (?, ?, ?, ?, ?, ?, ?, ?) RETURNING {_COLUMNS}",
            (episode_id, t_from, t_to, name, text, who, now, now),
        ).fetchone()
        return Bookmark(*row)

    def update_bookmark(
        self,
        bookmark_id: int,
        *,
        name: str | None = None,
        note: str | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
    ) -> Bookmark:
        """Rename a bookmark, change its note or its span (what is given); the bookmark as it is now.

        Raises:
            UnknownBookmarkError: no such bookmark (lists the memory's).
            QueryError: as :meth:`add_bookmark`, or nothing to change.
        """
        if name is None and note is None and t_from is None and t_to is None:
            raise QueryError("nothing to change: give a new name, note or span of the bookmark")
        old = self.bookmark(bookmark_id)
        span = self._check_span(
            old.episode_id, old.t_from if t_from is None else t_from, old.t_to if t_to is None else t_to
        )
        new_name = old.name if name is None else _name(name)
        new_note = old.note if note is None else _text(note, "note", NOTE_MAX, one_line=False)
        now = max(time.time(), old.updated_at + 1e-6)  # (the version token moves even within a clock tick)
        row = self._conn.execute(
            "UPDATE bookmarks SET t_from = ?, t_to = ?, name = ?, note = ?, updated_at = ? WHERE id = ? "
            f"RETURNING {_COLUMNS}",
            (*span, new_name, new_note, now, old.id),
        ).fetchone()
        if row is None:  # removed by another reviewer meanwhile
            raise UnknownBookmarkError(old.id, self.path, self.bookmarks())
        return Bookmark(*row)

    def remove_bookmark(self, bookmark_id: int) -> Bookmark:
        """Remove a bookmark; the bookmark that was removed.

        Raises:
            UnknownBookmarkError: no such bookmark (lists the memory's).
        """
        old = self.bookmark(bookmark_id)
        row = self._conn.execute(
            f"DELETE FROM bookmarks WHERE id = ? RETURNING {_COLUMNS}", (old.id,)
        ).fetchone()
        if row is None:
            raise UnknownBookmarkError(old.id, self.path, self.bookmarks())
        return Bookmark(*row)
