"""The episodic memory: many episodes over many days in one SQLite file.

The robot's lifelong memory (narration paper, section III). Each ingested
episode adds its memory records (the segmenter's output), its causal events
and its object states. Ingestion is one transaction: a bad file, a crash or
Ctrl-C leaves the memory exactly as it was. Queries select by day (in the
episode's own timezone), time window, episode, object and record type, and
return records in time order with their ids.

Schema version lives in ``PRAGMA user_version``; ``PRAGMA application_id``
marks the file as a review-app memory, so another program's SQLite file is
refused instead of being written into.
"""

from __future__ import annotations

import bisect
import datetime as dt
import functools
import inspect
import json
import shlex
import sqlite3
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from dataclasses import replace as replace_fields
from pathlib import Path
from types import TracebackType
from typing import Any
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from review_app.episode import CausalEvent, Episode, EpisodeMeta, ObjectState
from review_app.errors import MemoryDamagedError, MemoryStoreError, QueryError, UnknownNameError
from review_app.memory.records import (
    RECORD_TYPES,
    ActionRecord,
    EndEffectorRecord,
    GraspRecord,
    PlatformRecord,
    Record,
)
from review_app.robot import Robot
from review_app.world import Kitchen

__all__ = [
    "APPLICATION_ID",
    "SCHEMA_VERSION",
    "EpisodeInfo",
    "IngestReport",
    "Memory",
    "StoredCausalEvent",
    "object_links",
    "record_from_dict",
    "record_to_dict",
]

#: ``PRAGMA application_id`` of a review-app memory ("RAPM").
APPLICATION_ID = 0x5241504D
#: Current schema version (``PRAGMA user_version``).
SCHEMA_VERSION = 2

#: Progress callback: (stage, done, total).
Progress = Callable[[str, int, int], None]

_SCHEMA_V1 = """
CREATE TABLE episodes (
    episode_id TEXT PRIMARY KEY,
    robot TEXT NOT NULL, map TEXT NOT NULL, scene TEXT NOT NULL, task TEXT NOT NULL,
    start_time REAL NOT NULL, t_start REAL NOT NULL, t_stop REAL NOT NULL,
    timezone TEXT NOT NULL, source TEXT NOT NULL, source_path TEXT NOT NULL,
    n_samples INTEGER NOT NULL, max_record_s REAL NOT NULL, ingested_at REAL NOT NULL
);
CREATE TABLE records (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    episode_id TEXT NOT NULL REFERENCES episodes(episode_id) ON DELETE CASCADE,
    type TEXT NOT NULL, t_start REAL NOT NULL, t_stop REAL NOT NULL,
    name TEXT, hand TEXT, object TEXT, range TEXT, outcome TEXT,
    parameters TEXT, roles TEXT,
    p0 REAL, p1 REAL, p2 REAL, p3 REAL, p4 REAL, p5 REAL,
    p6 REAL, p7 REAL, p8 REAL, p9 REAL, p10 REAL, p11 REAL
);
CREATE INDEX records_time ON records(t_start, t_stop);
CREATE INDEX records_type_time ON records(type, t_start);
CREATE INDEX records_episode ON records(episode_id, t_start);
CREATE INDEX records_object ON records(object);
CREATE TABLE causal_events (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    episode_id TEXT NOT NULL REFERENCES episodes(episode_id) ON DELETE CASCADE,
    t REAL NOT NULL, event TEXT NOT NULL, causes TEXT NOT NULL
);
CREATE INDEX causal_time ON causal_events(t);
CREATE TABLE object_states (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    episode_id TEXT NOT NULL REFERENCES episodes(episode_id) ON DELETE CASCADE,
    t REAL NOT NULL, name TEXT NOT NULL, x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
    facility TEXT NOT NULL, characteristic TEXT NOT NULL, held_by TEXT NOT NULL, kind TEXT NOT NULL
);
CREATE INDEX object_states_name_time ON object_states(name, t);
CREATE INDEX object_states_time ON object_states(t);
"""

# v2: which records involve which object (the grasp, the carry, the approach and
# the retreat), so an object query is one index look-up.
_SCHEMA_V2 = """
CREATE TABLE record_objects (
    record_id INTEGER NOT NULL REFERENCES records(id) ON DELETE CASCADE,
    object TEXT NOT NULL,
    role TEXT NOT NULL,
    PRIMARY KEY (object, record_id)
) WITHOUT ROWID;
CREATE INDEX record_objects_record ON record_objects(record_id);
"""

_COLUMNS = (
    "id, episode_id, type, t_start, t_stop, name, hand, object, range, outcome, parameters, roles, "
    "p0, p1, p2, p3, p4, p5, p6, p7, p8, p9, p10, p11"
)

#: Record types whose rows leave the pose columns p0..p11 empty (``_row_record`` reads only the first 12).
_UNPOSED_TYPES = frozenset({"action", "grasp", "release"})


# ----------------------------------------------------------------- row types
@dataclass(frozen=True)
class EpisodeInfo:
    """One episode in the memory."""

    episode_id: str
    robot: str
    map: str
    scene: str
    task: str
    start_time: float
    t_start: float
    t_stop: float
    timezone: str
    source: str
    source_path: str
    n_samples: int
    #: Record counts by type.
    record_counts: dict[str, int]
    ingested_at: float

    @property
    def n_records(self) -> int:
        return sum(self.record_counts.values())

    @property
    def duration_s(self) -> float:
        return self.t_stop - self.t_start


@dataclass(frozen=True)
class StoredCausalEvent:
    """A causal-log entry as stored, with its id and episode."""

    id: int
    episode_id: str
    t: float
    event: str
    causes: tuple[str, ...] = ()

    def as_event(self) -> CausalEvent:
        return CausalEvent(self.t, self.event, self.causes)


@dataclass(frozen=True)
class IngestReport:
    """What one ingest did."""

    episode_id: str
    record_counts: dict[str, int]
    n_causal: int
    n_object_states: int
    replaced: bool
    segment_s: float
    write_s: float
    warnings: tuple[str, ...] = field(default=())

    @property
    def n_records(self) -> int:
        return sum(self.record_counts.values())


# ------------------------------------------------------------ record <-> row
def _record_row(r: Record) -> tuple[Any, ...]:
    p: list[float | None] = [None] * 12
    name = hand = obj = rng = outcome = parameters = roles = None
    if isinstance(r, ActionRecord):
        name, outcome = r.name, r.outcome
        parameters, roles = json.dumps(list(r.parameters)), json.dumps(list(r.parameter_roles))
        hand, obj = r.parameter("hand"), r.parameter("object")
    elif isinstance(r, PlatformRecord):
        p[0:6] = [*r.pose_start, *r.pose_stop]
    elif isinstance(r, EndEffectorRecord):
        rng, hand = r.range, r.hand
        p[0:12] = [
            *r.position_start_world,
            *r.position_start_base,
            *r.position_stop_world,
            *r.position_stop_base,
        ]
    elif isinstance(r, GraspRecord):
        obj, hand = r.object, r.hand
    else:  # pragma: no cover - the Record union is closed
        raise TypeError(f"not a record: {r!r}")
    return (r.episode_id, r.type, r.t_start, r.t_stop, name, hand, obj, rng, outcome, parameters, roles, *p)


def _fast(cls: type, fields: dict[str, Any]) -> Any:
    """Build a frozen record without its ``__init__`` (query hot path: ~3x faster).

    Safe for these plain dataclasses: every field is given, and the
    ``init=False`` ``type`` field keeps its class-level default.
    """
    made: Any = object.__new__(cls)
    made.__dict__.update(fields)
    return made


@functools.lru_cache(maxsize=8192)
def _json_tuple(text: str) -> tuple[Any, ...]:
    """A stored JSON list as a tuple (cached: a day's plan repeats a few parameter lists)."""
    return tuple(json.loads(text))


def _row_record(row: tuple[Any, ...]) -> Record:
    rid, eid, rtype, t0, t1, name, hand, obj, rng, outcome, parameters, roles = row[:12]
    if rtype == "endEffector":
        p = row[12:]
        return _fast(
            EndEffectorRecord,
            {
                "range": rng or "",
                "hand": hand or "",
                "position_start_world": (p[0], p[1], p[2]),
                "position_start_base": (p[3], p[4], p[5]),
                "position_stop_world": (p[6], p[7], p[8]),
                "position_stop_base": (p[9], p[10], p[11]),
                "t_start": t0,
                "t_stop": t1,
                "episode_id": eid,
                "id": rid,
            },
        )
    if rtype == "platform":
        p = row[12:18]
        return _fast(
            PlatformRecord,
            {
                "pose_start": (p[0], p[1], p[2]),
                "pose_stop": (p[3], p[4], p[5]),
                "t_start": t0,
                "t_stop": t1,
                "episode_id": eid,
                "id": rid,
            },
        )
    if rtype == "action":
        return _fast(
            ActionRecord,
            {
                "name": name,
                "parameters": _json_tuple(parameters),
                "parameter_roles": _json_tuple(roles),
                "t_start": t0,
                "t_stop": t1,
                "outcome": outcome,
                "episode_id": eid,
                "id": rid,
            },
        )
    return _fast(
        GraspRecord,
        {"kind": rtype, "object": obj, "t_happen": t0, "hand": hand or "", "episode_id": eid, "id": rid},
    )


def record_to_dict(r: Record) -> dict[str, Any]:
    """A record as a JSON-ready dict (``type`` first, tuples as lists)."""
    out: dict[str, Any] = {"type": r.type, "id": r.id, "episode_id": r.episode_id}
    if isinstance(r, GraspRecord):
        out.update(object=r.object, hand=r.hand, t_happen=r.t_happen)
        return out
    for key, value in vars(r).items():
        if key in out:
            continue
        out[key] = list(value) if isinstance(value, tuple) else value
    return out


def record_from_dict(d: dict[str, Any]) -> Record:
    """Inverse of :func:`record_to_dict`."""
    try:
        rtype = d["type"]
        common = {"episode_id": d.get("episode_id", ""), "id": int(d.get("id", 0))}
        if rtype == "action":
            return ActionRecord(
                name=d["name"],
                parameters=tuple(d["parameters"]),
                parameter_roles=tuple(d["parameter_roles"]),
                t_start=float(d["t_start"]),
                t_stop=float(d["t_stop"]),
                outcome=d.get("outcome", "success"),
                **common,
            )
        if rtype == "platform":
            return PlatformRecord(
                tuple(d["pose_start"]),
                tuple(d["pose_stop"]),
                float(d["t_start"]),
                float(d["t_stop"]),
                **common,
            )
        if rtype == "endEffector":
            return EndEffectorRecord(
                range=d["range"],
                hand=d["hand"],
                position_start_world=tuple(d["position_start_world"]),
                position_start_base=tuple(d["position_start_base"]),
                position_stop_world=tuple(d["position_stop_world"]),
                position_stop_base=tuple(d["position_stop_base"]),
                t_start=float(d["t_start"]),
                t_stop=float(d["t_stop"]),
                **common,
            )
        if rtype in ("grasp", "release"):
            return GraspRecord(rtype, d["object"], float(d["t_happen"]), d.get("hand", ""), **common)
    except (KeyError, TypeError, ValueError) as exc:
        raise QueryError(f"not a record: {d!r} ({exc})") from None
    raise UnknownNameError("record type", str(d.get("type")), RECORD_TYPES)


# ---------------------------------------------------------------- object links
def object_links(records: Sequence[Record], *, t_end: float | None = None) -> list[tuple[int, str, str]]:
    """Which records involve which object: ``(index into records, object, role)``.

    Roles: ``direct`` (its grasp and release, plan steps naming it),
    ``approach`` (the hand's motion that ends at the grasp and the platform
    move before it), ``carry`` (platform and holding-hand motions between grasp
    and release), ``retreat`` (the hand's motion after the release and the
    platform move that leaves) and ``during`` (the hand's motions during a plan
    step that names the object and the hand, e.g. a failed grasp). ``records``
    must be one episode, in time order. A record keeps its first role.
    """
    links: dict[tuple[int, str], str] = {}

    def add(k: int, obj: str, role: str) -> None:
        links.setdefault((k, obj), role)

    hand_moves: dict[str, list[int]] = {}
    platform: list[int] = []
    for k, r in enumerate(records):
        if isinstance(r, EndEffectorRecord):
            hand_moves.setdefault(r.hand, []).append(k)
        elif isinstance(r, PlatformRecord):
            platform.append(k)
        elif isinstance(r, ActionRecord):
            for role, value in zip(r.parameter_roles, r.parameters, strict=False):
                if role in ("object", "target") and value:
                    add(k, value, "direct")
    end = t_end if t_end is not None else max((r.t_stop for r in records), default=0.0)
    eps = 1e-6

    class _Track:
        """Moves of one kind (a hand's, or the platform's), which never overlap: bisectable."""

        def __init__(self, ks: list[int]) -> None:
            self.ks = sorted(ks, key=lambda k: (records[k].t_start, records[k].t_stop))
            self.starts = [records[k].t_start for k in self.ks]
            self.stops = [records[k].t_stop for k in self.ks]

        def overlapping(self, t0: float, t1: float) -> list[int]:
            return self.ks[bisect.bisect_right(self.stops, t0) : bisect.bisect_left(self.starts, t1)]

        def chain_before(self, t: float, whole: bool) -> list[int]:
            i = bisect.bisect_right(self.stops, t + eps) - 1
            out = []
            while i >= 0:
                out.append(self.ks[i])
                if not whole or i == 0 or self.starts[i] - self.stops[i - 1] > eps:
                    break
                i -= 1
            return out

        def chain_after(self, t: float, whole: bool) -> list[int]:
            i = bisect.bisect_left(self.starts, t - eps)
            out = []
            while i < len(self.ks):
                out.append(self.ks[i])
                if not whole or i + 1 == len(self.ks) or self.starts[i + 1] - self.stops[i] > eps:
                    break
                i += 1
            return out

    tracks = {hand: _Track(ks) for hand, ks in hand_moves.items()}
    base = _Track(platform)
    open_grasps: dict[str, tuple[str, float]] = {}  # hand -> (object, t)
    spans: list[tuple[str, str, float, float]] = []  # object, hand, grasp t, release t
    first_t = records[0].t_start if records else 0.0
    for k, r in enumerate(records):
        if isinstance(r, GraspRecord):
            add(k, r.object, "direct")
            if r.kind == "grasp":
                open_grasps[r.hand] = (r.object, r.t_happen)
            else:
                obj, t0 = open_grasps.pop(r.hand, (r.object, first_t))
                spans.append((obj, r.hand, t0, r.t_happen))
    for hand, (obj, t0) in open_grasps.items():
        spans.append((obj, hand, t0, end))
    empty = _Track([])
    for obj, hand, t0, t1 in spans:
        # a hand's approach and retreat are whole motions (touching segments); the platform's one move
        for track, whole in ((tracks.get(hand, empty), True), (base, False)):
            for k in track.overlapping(t0, t1):
                add(k, obj, "carry")
            for k in track.chain_before(t0, whole):
                add(k, obj, "approach")
            for k in track.chain_after(t1, whole):
                add(k, obj, "retreat")
    # the hand's moves during a plan step that names the object (a failed grasp has no grasp record)
    for r in records:
        if isinstance(r, ActionRecord):
            obj_name, hand_name = r.parameter("object"), r.parameter("hand")
            if obj_name and hand_name in tracks:
                for j in tracks[hand_name].overlapping(r.t_start, r.t_stop):
                    add(j, obj_name, "during")
    return sorted((k, obj, role) for (k, obj), role in links.items())


# ----------------------------------------------------------------- migrations
def _run_script(conn: sqlite3.Connection, script: str) -> None:
    """Run DDL statements one by one (``executescript`` would commit the open transaction)."""
    for statement in script.split(";"):
        if statement.strip():
            conn.execute(statement)


def _migrate_to_1(conn: sqlite3.Connection) -> None:
    _run_script(conn, _SCHEMA_V1)


def _migrate_to_2(conn: sqlite3.Connection) -> None:
    _run_script(conn, _SCHEMA_V2)
    # backfill the links of episodes stored by version 1
    for (eid,) in conn.execute("SELECT episode_id FROM episodes").fetchall():
        rows = conn.execute(
            f"SELECT {_COLUMNS} FROM records WHERE episode_id = ? ORDER BY t_start, id", (eid,)
        )
        recs = [_row_record(row) for row in rows.fetchall()]
        t_stop = conn.execute("SELECT t_stop FROM episodes WHERE episode_id = ?", (eid,)).fetchone()[0]
        conn.executemany(
            "INSERT OR IGNORE INTO record_objects(record_id, object, role) VALUES (?, ?, ?)",
            [(recs[k].id, obj, role) for k, obj, role in object_links(recs, t_end=t_stop)],
        )


#: version -> step that brings a memory from version - 1 to it.
_MIGRATIONS: dict[int, Callable[[sqlite3.Connection], None]] = {1: _migrate_to_1, 2: _migrate_to_2}


def _zone(name: str) -> dt.tzinfo:
    try:
        return ZoneInfo(name)
    except (ZoneInfoNotFoundError, ValueError):
        return dt.UTC


#: Tables each schema version adds (a memory of version v holds those of every version up to v).
_TABLES_OF_VERSION: dict[int, tuple[str, ...]] = {
    1: ("episodes", "records", "causal_events", "object_states"),
    2: ("record_objects",),
}


# --------------------------------------------------------------------- damage
#: The first bytes of every SQLite database file.
_SQLITE_MAGIC = b"SQLite format 3\0"


def _is_damage(exc: BaseException) -> bool:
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


def _damage_detail(path: Path, exc: BaseException | None) -> str:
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


def _damaged(path: Path, detail: str, conn: sqlite3.Connection | None = None) -> MemoryDamagedError:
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


def _unusable(path: Path, exc: sqlite3.Error) -> MemoryStoreError | None:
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


def _guard(method: Callable[..., Any]) -> Callable[..., Any]:
    """``method`` with SQLite's errors from a damaged (busy, full, read-only) file as clear messages."""

    @functools.wraps(method)
    def guarded(self: Memory, *args: Any, **kwargs: Any) -> Any:
        try:
            return method(self, *args, **kwargs)
        except (sqlite3.DatabaseError, json.JSONDecodeError) as exc:
            if _is_damage(exc):
                raise _damaged(self.path, _damage_detail(self.path, exc), self._conn) from None
            plain = _unusable(self.path, exc) if isinstance(exc, sqlite3.Error) else None
            if plain is not None:
                raise plain from None
            raise

    return guarded


def _guard_public_methods(cls: type[Memory]) -> type[Memory]:
    """Guard every public method of the memory, so no query anywhere shows a damaged file as a traceback."""
    for name, value in list(vars(cls).items()):
        if not name.startswith("_") and inspect.isfunction(value):
            setattr(cls, name, _guard(value))
    return cls


def _quoted(name: str) -> str:
    """An SQL identifier in double quotes (the memory's own table and column names)."""
    return '"' + name.replace('"', '""') + '"'


# --------------------------------------------------------------------- memory
@_guard_public_methods
class Memory:
    """One memory file. Open with :meth:`open`; use as a context manager."""

    def __init__(self, conn: sqlite3.Connection, path: Path) -> None:
        self._conn = conn
        self.path = path

    # --------------------------------------------------------------- opening
    @classmethod
    def open(cls, path: str | Path, *, create: bool = True, target_version: int = SCHEMA_VERSION) -> Memory:
        """Open (or create) the memory at ``path``, migrating an older schema.

        ``target_version`` is for tests of the migration path only.

        Raises:
            MemoryStoreError: the file is missing (with ``create=False``), is
                another program's database, or is from a newer version.
            MemoryDamagedError: the file is damaged: empty, truncated, not SQLite,
                corrupt pages, its header or schema overwritten (the message
                says what can be done).
        """
        path = Path(path)
        if not path.exists() and not create:
            raise MemoryStoreError(
                f"no memory at {path} (ingest an episode first: review-app ingest FILE --memory {path})"
            )
        if path.is_dir():
            raise MemoryStoreError(f"{path} is a folder, not a memory file")
        if path.is_file() and path.stat().st_size == 0:
            # SQLite would take it for a new database; a memory, even a new one, never is empty
            raise _damaged(
                path, _damage_detail(path, None) + " (to start a new memory there, delete it first)"
            )
        try:
            conn = sqlite3.connect(str(path), isolation_level=None, check_same_thread=False)
        except sqlite3.Error as exc:
            raise MemoryStoreError(f"cannot open memory {path}: {exc}") from None
        try:
            conn.execute("PRAGMA foreign_keys = ON")
            conn.execute("PRAGMA busy_timeout = 10000")  # wait for another process's ingest to commit
            version = int(conn.execute("PRAGMA user_version").fetchone()[0])
            app_id = int(conn.execute("PRAGMA application_id").fetchone()[0])
            n_tables = conn.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]
            tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        except sqlite3.DatabaseError as exc:
            conn.close()
            raise (_unusable(path, exc) or _damaged(path, _damage_detail(path, exc))) from None
        try:
            if version == 0 and n_tables == 0:
                conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            elif app_id != APPLICATION_ID:
                if set(_TABLES_OF_VERSION[1]) <= tables:
                    raise _damaged(
                        path,
                        f"its header is overwritten: it holds a memory's tables, but its application id is "
                        f"{app_id:#x}, not review-app's {APPLICATION_ID:#x}",
                        conn,
                    )
                raise MemoryStoreError(
                    f"{path} is an SQLite database of another program (application_id {app_id:#x}), "
                    "not a review-app memory; give a new file name"
                )
            if version < 0 or (version == 0 and n_tables > 0):
                raise _damaged(
                    path,
                    f"its header is overwritten: it holds tables, but its schema version is {version}",
                    conn,
                )
            if version > SCHEMA_VERSION:
                raise MemoryStoreError(
                    f"{path} was written by a newer review-app (memory schema {version}); "
                    f"this one reads schema {SCHEMA_VERSION} and older: upgrade review-app"
                )
            missing = sorted(
                {t for v, names in _TABLES_OF_VERSION.items() if v <= version for t in names} - tables
            )
            if missing:
                raise _damaged(
                    path, f"its schema (version {version}) lacks the table(s) {', '.join(missing)}", conn
                )
            if version < target_version:
                cls._migrate(conn, path, version, target_version)
            # read the episode list once: a damaged page there would fail every command
            conn.execute("SELECT count(*), max(t_stop), max(max_record_s) FROM episodes").fetchone()
        except sqlite3.DatabaseError as exc:
            error = _unusable(path, exc) or (
                _damaged(path, _damage_detail(path, exc), conn) if _is_damage(exc) else None
            )
            conn.close()
            if error is None:
                raise
            raise error from None
        except BaseException:
            conn.close()
            raise
        return cls(conn, path)

    @staticmethod
    def _migrate(conn: sqlite3.Connection, path: Path, version: int, target: int) -> None:
        missing = [v for v in range(version + 1, target + 1) if v not in _MIGRATIONS]
        if missing:
            raise MemoryStoreError(f"{path}: no migration from memory schema {version} to {target}")
        try:
            conn.execute("BEGIN IMMEDIATE")
            for v in range(version + 1, target + 1):
                _MIGRATIONS[v](conn)
                conn.execute(f"PRAGMA user_version = {v}")
            conn.execute("COMMIT")
        except sqlite3.Error as exc:
            conn.execute("ROLLBACK")
            if _is_damage(exc):
                raise _damaged(path, _damage_detail(path, exc), conn) from None
            raise MemoryStoreError(
                f"{path}: migrating memory schema {version} -> {target} failed: {exc}"
            ) from None
        except BaseException:
            conn.execute("ROLLBACK")
            raise

    @property
    def schema_version(self) -> int:
        return int(self._conn.execute("PRAGMA user_version").fetchone()[0])

    def close(self) -> None:
        self._conn.close()

    def __enter__(self) -> Memory:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    # ------------------------------------------------------------- ingesting
    def ingest(
        self,
        episode: Episode,
        *,
        robot: Robot | None = None,
        kitchen: Kitchen | None = None,
        replace: bool = False,
        source_path: str | Path | None = None,
        progress: Progress | None = None,
        force: bool = False,
    ) -> IngestReport:
        """Segment ``episode`` and store it with its causal events and object states.

        The robot and kitchen default to those the episode's metadata names;
        the memory records the map it was segmented with. The episode is
        checked first (:func:`review_app.memory.validation.validate_for_ingest`);
        ``force`` stores it even when its hands cannot be placed.
        One transaction: on any error or interrupt the memory stays as it was.

        Raises:
            MemoryStoreError: the episode is already stored and ``replace`` is False.
            EpisodeFileError: the episode is refused (plan outside its samples,
                outcome outside the enum, facility the map lacks, no hand placeable).
        """
        from review_app.memory.segment import segment_episode
        from review_app.memory.validation import kitchen_for, robot_for, validate_for_ingest

        eid = episode.meta.episode_id
        if not replace and self._has_episode(eid):
            raise self._already(eid)
        if robot is None:
            robot = robot_for(episode.meta, source_path)
        if kitchen is None:
            kitchen = kitchen_for(episode.meta, source_path)
        checked = validate_for_ingest(episode, robot, kitchen, force=force)
        # One value: the map segmentation uses is the map the memory records.
        meta = replace_fields(episode.meta, map=kitchen.reference if kitchen is not None else "")
        if progress:
            progress("segment", 0, 1)
        t0 = time.perf_counter()
        records = segment_episode(episode, robot, kitchen, progress=progress)
        segment_s = time.perf_counter() - t0
        if progress:
            progress("segment", 1, 1)
        report = self.ingest_records(
            meta,
            records,
            causal=episode.causal,
            objects=episode.objects,
            t_start=episode.t_start,
            t_stop=episode.t_stop,
            n_samples=episode.n_samples,
            replace=replace,
            source_path=source_path,
            progress=progress,
        )
        return IngestReport(
            episode_id=eid,
            record_counts=report.record_counts,
            n_causal=report.n_causal,
            n_object_states=report.n_object_states,
            replaced=report.replaced,
            segment_s=segment_s,
            write_s=report.write_s,
            warnings=(*episode.warnings, *(w for w in checked if w not in episode.warnings)),
        )

    def _has_episode(self, episode_id: str) -> bool:
        row = self._conn.execute("SELECT 1 FROM episodes WHERE episode_id = ?", (episode_id,)).fetchone()
        return row is not None

    def _already(self, episode_id: str) -> MemoryStoreError:
        row = self._conn.execute(
            "SELECT source_path, ingested_at FROM episodes WHERE episode_id = ?", (episode_id,)
        ).fetchone()
        when = dt.datetime.fromtimestamp(row[1], dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC") if row else "?"
        source = f" from {row[0]}" if row and row[0] else ""
        return MemoryStoreError(
            f"episode {episode_id!r} is already in the memory {self.path} (ingested {when}{source}); "
            "use --replace (replace=True) to replace it"
        )

    def ingest_records(
        self,
        meta: EpisodeMeta,
        records: Sequence[Record],
        *,
        causal: Iterable[CausalEvent] = (),
        objects: Iterable[ObjectState] = (),
        t_start: float | None = None,
        t_stop: float | None = None,
        n_samples: int = 0,
        replace: bool = False,
        source_path: str | Path | None = None,
        progress: Progress | None = None,
    ) -> IngestReport:
        """Store already segmented records of one episode (one transaction).

        Use for records read back from a paper-format log file, or made elsewhere.
        """
        eid = meta.episode_id
        if not eid:
            raise MemoryStoreError("the episode has no episode_id; cannot store it")
        ordered = sorted(records, key=lambda r: (r.t_start, r.t_stop, RECORD_TYPES.index(r.type)))
        ordered = [_with_episode(r, eid) for r in ordered]
        causal = list(causal)
        objects = list(objects)
        times = [r.t_start for r in ordered] + [r.t_stop for r in ordered]
        lo = t_start if t_start is not None else min(times, default=meta.start_time)
        hi = t_stop if t_stop is not None else max(times, default=meta.start_time)
        max_record_s = max((r.t_stop - r.t_start for r in ordered), default=0.0)
        links = object_links(ordered, t_end=hi)
        conn = self._conn
        t0 = time.perf_counter()
        replaced = False
        total = len(ordered)
        try:
            conn.execute("BEGIN IMMEDIATE")
            if self._has_episode(eid):
                if not replace:
                    raise self._already(eid)
                conn.execute("DELETE FROM episodes WHERE episode_id = ?", (eid,))
                replaced = True
            conn.execute(
                "INSERT INTO episodes VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    eid,
                    meta.robot,
                    meta.map,
                    meta.scene,
                    meta.task,
                    meta.start_time,
                    lo,
                    hi,
                    meta.timezone,
                    meta.source,
                    str(source_path or ""),
                    int(n_samples),
                    max_record_s,
                    time.time(),
                ),
            )
            chunk = 5000
            insert = (
                "INSERT INTO records(episode_id, type, t_start, t_stop, name, hand, object, range, outcome, "
                "parameters, roles, p0, p1, p2, p3, p4, p5, p6, p7, p8, p9, p10, p11) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"
            )
            for k in range(0, total, chunk):
                rows = [_record_row(r) for r in ordered[k : k + chunk]]
                conn.executemany(insert, rows)
                if progress:
                    progress("write", min(k + chunk, total), total)
            # ids are consecutive: one connection, AUTOINCREMENT, no concurrent writer inside the transaction
            first, last, count = conn.execute(
                "SELECT MIN(id), MAX(id), COUNT(*) FROM records WHERE episode_id = ?", (eid,)
            ).fetchone()
            if total and (count != total or last - first + 1 != total):
                raise sqlite3.IntegrityError(f"record ids of {eid!r} are not consecutive")
            ids = list(range(int(first or 0), int(first or 0) + total))
            conn.executemany(
                "INSERT INTO record_objects(record_id, object, role) VALUES (?, ?, ?)",
                [(ids[k], obj, role) for k, obj, role in links],
            )
            conn.executemany(
                "INSERT INTO causal_events(episode_id, t, event, causes) VALUES (?, ?, ?, ?)",
                [(eid, c.t, c.event, json.dumps(list(c.causes))) for c in causal],
            )
            conn.executemany(
                "INSERT INTO object_states(episode_id, t, name, x, y, z, facility, characteristic, held_by, kind) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                [
                    (eid, s.t, s.name, *s.position, s.facility, s.characteristic, s.held_by, s.kind)
                    for s in objects
                ],
            )
            conn.execute("COMMIT")
        except sqlite3.Error as exc:
            if conn.in_transaction:
                conn.execute("ROLLBACK")
            if _is_damage(exc):
                raise _damaged(self.path, _damage_detail(self.path, exc), conn) from None
            raise MemoryStoreError(
                f"storing episode {eid!r} in {self.path} failed, memory unchanged: {exc}"
            ) from None
        except BaseException:
            if conn.in_transaction:
                conn.execute("ROLLBACK")
            raise
        counts: dict[str, int] = {}
        for r in ordered:
            counts[r.type] = counts.get(r.type, 0) + 1
        return IngestReport(
            episode_id=eid,
            record_counts=counts,
            n_causal=len(causal),
            n_object_states=len(objects),
            replaced=replaced,
            segment_s=0.0,
            write_s=time.perf_counter() - t0,
        )

    def remove(self, episode_id: str) -> dict[str, int]:
        """Forget one episode: its row and every row keyed by it, in one transaction.

        Every table with the episode's id (records, causal events, object
        states, ...) and every table keyed by its records (their object links)
        loses those rows, found from the schema, so a table a later version
        adds goes too. On any error the memory stays as it was.

        Returns:
            Rows removed, by table (``records``, ``causal_events``, ``object_states``, ...).

        Raises:
            UnknownNameError: no such episode (lists the known ones).
            MemoryStoreError: the removal failed; the memory is unchanged.
        """
        conn = self._conn
        removed: dict[str, int] = {}
        try:
            with self._transaction():
                if not self._has_episode(episode_id):
                    raise UnknownNameError("episode", episode_id, self._episode_ids())
                by_record, by_episode = self._keys_of_episode_rows()
                for table, column in by_record:
                    removed[table] = conn.execute(
                        f"DELETE FROM {_quoted(table)} WHERE {_quoted(column)} IN "
                        "(SELECT id FROM records WHERE episode_id = ?)",
                        (episode_id,),
                    ).rowcount
                for table, column in by_episode:
                    removed[table] = conn.execute(
                        f"DELETE FROM {_quoted(table)} WHERE {_quoted(column)} = ?", (episode_id,)
                    ).rowcount
                conn.execute("DELETE FROM episodes WHERE episode_id = ?", (episode_id,))
        except sqlite3.Error as exc:
            if _is_damage(exc) or _unusable(self.path, exc) is not None:
                raise  # the guard names the damage
            raise MemoryStoreError(
                f"removing episode {episode_id!r} from {self.path} failed, memory unchanged: {exc}"
            ) from None
        return removed

    def _keys_of_episode_rows(self) -> tuple[list[tuple[str, str]], list[tuple[str, str]]]:
        """``(table, column)`` pairs whose column holds a record id, and those holding an episode id."""
        conn = self._conn
        by_record: list[tuple[str, str]] = []
        by_episode: list[tuple[str, str]] = []
        tables = conn.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name"
        ).fetchall()
        for (table,) in tables:
            if table == "episodes":
                continue
            # foreign_key_list rows: id, seq, referenced table, from column, to column, ...
            refs = [(fk[2], fk[3]) for fk in conn.execute(f"PRAGMA foreign_key_list({_quoted(table)})")]
            columns = {c[1] for c in conn.execute(f"PRAGMA table_info({_quoted(table)})")}
            by_record += [(table, col) for target, col in refs if target == "records"]
            episode_columns = {col for target, col in refs if target == "episodes"}
            if "episode_id" in columns:
                episode_columns.add("episode_id")
            by_episode += [(table, col) for col in sorted(episode_columns)]
        return by_record, by_episode

    def _transaction(self) -> _Transaction:
        return _Transaction(self._conn)

    # -------------------------------------------------------------- episodes
    def episodes(self) -> list[EpisodeInfo]:
        """Every stored episode, by start time."""
        counts: dict[str, dict[str, int]] = {}
        for eid, rtype, n in self._conn.execute(
            "SELECT episode_id, type, count(*) FROM records GROUP BY episode_id, type"
        ):
            counts.setdefault(eid, {})[rtype] = n
        rows = self._conn.execute(
            "SELECT episode_id, robot, map, scene, task, start_time, t_start, t_stop, timezone, source, "
            "source_path, n_samples, ingested_at FROM episodes ORDER BY t_start, episode_id"
        ).fetchall()
        return [
            EpisodeInfo(
                episode_id=r[0],
                robot=r[1],
                map=r[2],
                scene=r[3],
                task=r[4],
                start_time=r[5],
                t_start=r[6],
                t_stop=r[7],
                timezone=r[8],
                source=r[9],
                source_path=r[10],
                n_samples=r[11],
                record_counts=counts.get(r[0], {}),
                ingested_at=r[12],
            )
            for r in rows
        ]

    def episode_meta(self, episode_id: str) -> EpisodeMeta:
        """The metadata the episode was stored with."""
        row = self._conn.execute(
            "SELECT episode_id, robot, map, scene, task, start_time, timezone, source FROM episodes "
            "WHERE episode_id = ?",
            (episode_id,),
        ).fetchone()
        if row is None:
            raise UnknownNameError("episode", episode_id, self._episode_ids())
        return EpisodeMeta(*row)

    def _episode_ids(self) -> list[str]:
        return [r[0] for r in self._conn.execute("SELECT episode_id FROM episodes")]

    def timezones(self) -> list[str]:
        """Timezones of the stored episodes."""
        return sorted(r[0] for r in self._conn.execute("SELECT DISTINCT timezone FROM episodes"))

    # --------------------------------------------------------------- queries
    def _day_windows(self, day: dt.date) -> list[tuple[str, float, float]]:
        """(timezone, start, stop) of ``day`` in each timezone the memory uses."""
        out = []
        for tz in self.timezones():
            zone = _zone(tz)
            start = dt.datetime.combine(day, dt.time(), zone).timestamp()
            stop = dt.datetime.combine(day + dt.timedelta(days=1), dt.time(), zone).timestamp()
            out.append((tz, start, stop))
        return out

    def _window_clause(
        self,
        *,
        day: dt.date | None,
        t_from: float | None,
        t_to: float | None,
        episode_id: str | None,
        t_start_col: str,
        t_stop_col: str,
        prefix: str = "",
    ) -> tuple[list[str], list[Any]]:
        where: list[str] = []
        args: list[Any] = []
        if t_from is not None and t_to is not None and t_to < t_from:
            raise QueryError(f"empty time window: --to ({t_to}) is before --from ({t_from})")
        if episode_id is not None:
            if not self._has_episode(episode_id):
                raise UnknownNameError("episode", episode_id, self._episode_ids())
            where.append(f"{prefix}episode_id = ?")
            args.append(episode_id)
        if t_to is not None:
            where.append(f"{t_start_col} <= ?")
            args.append(float(t_to))
        if t_from is not None:
            where.append(f"{t_stop_col} >= ?")
            args.append(float(t_from))
            # bound the index scan: no record lasts longer than the longest stored one
            where.append(f"{t_start_col} >= ?")
            args.append(float(t_from) - self._max_record_s())
        if day is not None:
            parts = []
            for tz, start, stop in self._day_windows(day):
                parts.append(
                    f"({t_start_col} < ? AND {t_stop_col} >= ? AND {t_start_col} >= ? AND "
                    f"{prefix}episode_id IN (SELECT episode_id FROM episodes WHERE timezone = ?))"
                )
                args.extend([stop, start, start - self._max_record_s(), tz])
            where.append("(" + (" OR ".join(parts) or "0") + ")")
        return where, args

    def _max_record_s(self) -> float:
        row = self._conn.execute("SELECT MAX(max_record_s) FROM episodes").fetchone()
        return float(row[0] or 0.0)

    def query(
        self,
        *,
        day: dt.date | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
        objects: Sequence[str] = (),
        types: Sequence[str] = (),
    ) -> list[Record]:
        """Records matching every given filter, in time order, each with its id.

        Args:
            day: a calendar date in each episode's own timezone; records that
                intersect it.
            t_from, t_to: a window in epoch seconds; records that intersect it
                (touching counts).
            episode_id: one episode only.
            objects: records that involve any of these objects, plus the moves
                that lead to and away from them.
            types: record types (``action``, ``platform``, ``endEffector``,
                ``grasp``, ``release``).

        Raises:
            UnknownNameError: an unknown object, type or episode (lists the known ones).
            QueryError: a window whose end is before its start.
        """
        for t in types:
            if t not in RECORD_TYPES:
                raise UnknownNameError("record type", t, RECORD_TYPES)
        for o in objects:
            self._check_object(o)
        where, args = self._window_clause(
            day=day,
            t_from=t_from,
            t_to=t_to,
            episode_id=episode_id,
            t_start_col="r.t_start",
            t_stop_col="r.t_stop",
            prefix="r.",
        )
        if types:
            where.append(f"r.type IN ({', '.join('?' * len(types))})")
            args.extend(types)
        if objects:
            where.append(
                f"r.id IN (SELECT record_id FROM record_objects WHERE object IN ({', '.join('?' * len(objects))}))"
            )
            args.extend(objects)
        names = [c.strip() for c in _COLUMNS.split(",")]
        if types and all(t in _UNPOSED_TYPES for t in types):
            names = names[:12]  # their records have no pose columns: fetch less (day queries: ~30% faster)
        columns = ", ".join(f"r.{c}" for c in names)
        sql = f"SELECT {columns} FROM records r"
        if where:
            sql += " WHERE " + " AND ".join(where)
        sql += " ORDER BY r.t_start, r.t_stop, r.id"
        return [_row_record(row) for row in self._conn.execute(sql, args)]

    def record(self, record_id: int) -> Record:
        """One record by id."""
        row = self._conn.execute(f"SELECT {_COLUMNS} FROM records WHERE id = ?", (int(record_id),)).fetchone()
        if row is None:
            raise MemoryStoreError(f"no record with id {record_id} in {self.path}")
        return _row_record(row)

    def object_roles(self, record_ids: Sequence[int]) -> dict[int, list[tuple[str, str]]]:
        """For each record id, the (object, role) pairs that link it to objects."""
        out: dict[int, list[tuple[str, str]]] = {}
        ids = list(record_ids)
        for k in range(0, len(ids), 900):
            part = ids[k : k + 900]
            for rid, obj, role in self._conn.execute(
                f"SELECT record_id, object, role FROM record_objects WHERE record_id IN ({', '.join('?' * len(part))})",
                part,
            ):
                out.setdefault(rid, []).append((obj, role))
        return out

    def _check_object(self, name: str) -> None:
        conn = self._conn
        if conn.execute("SELECT 1 FROM record_objects WHERE object = ? LIMIT 1", (name,)).fetchone():
            return
        if conn.execute("SELECT 1 FROM object_states WHERE name = ? LIMIT 1", (name,)).fetchone():
            return
        raise UnknownNameError("object", name, self.object_names())

    def object_names(self) -> list[str]:
        """Every object the memory knows: from records and from object states."""
        names = {r[0] for r in self._conn.execute("SELECT DISTINCT object FROM record_objects")}
        names |= {r[0] for r in self._conn.execute("SELECT DISTINCT name FROM object_states")}
        return sorted(n for n in names if n)

    def causal_events(
        self,
        *,
        day: dt.date | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
    ) -> list[StoredCausalEvent]:
        """Causal-log entries in time order, each with its id."""
        where, args = self._window_clause(
            day=day, t_from=t_from, t_to=t_to, episode_id=episode_id, t_start_col="t", t_stop_col="t"
        )
        sql = "SELECT id, episode_id, t, event, causes FROM causal_events"
        if where:
            sql += " WHERE " + " AND ".join(where)
        sql += " ORDER BY t, id"
        return [
            StoredCausalEvent(r[0], r[1], r[2], r[3], tuple(json.loads(r[4])))
            for r in self._conn.execute(sql, args)
        ]

    def object_states(
        self,
        *,
        name: str | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
    ) -> list[ObjectState]:
        """Instances of the dynamic objects map, in time order.

        With ``t_from``, the instance in force at ``t_from`` (the latest
        earlier one of each object in the episode) is included too.
        """
        if name is not None:
            self._check_object(name)
        where: list[str] = []
        args: list[Any] = []
        if name is not None:
            where.append("name = ?")
            args.append(name)
        if episode_id is not None:
            if not self._has_episode(episode_id):
                raise UnknownNameError("episode", episode_id, self._episode_ids())
            where.append("episode_id = ?")
            args.append(episode_id)
        if t_to is not None:
            where.append("t <= ?")
            args.append(float(t_to))
        cols = "t, name, x, y, z, facility, characteristic, held_by, kind"
        rows = []
        if t_from is not None:
            base = " AND ".join(where) if where else "1"
            rows += self._conn.execute(
                f"SELECT {cols} FROM object_states o WHERE {base} AND t < ? AND t = "
                "(SELECT MAX(t) FROM object_states p WHERE p.name = o.name AND p.episode_id = o.episode_id "
                "AND p.t < ?)",
                [*args, float(t_from), float(t_from)],
            ).fetchall()
            where.append("t >= ?")
            args.append(float(t_from))
        sql = f"SELECT {cols} FROM object_states"
        if where:
            sql += " WHERE " + " AND ".join(where)
        rows += self._conn.execute(sql, args).fetchall()
        rows.sort(key=lambda r: (r[0], r[1]))
        return [ObjectState(r[0], r[1], (r[2], r[3], r[4]), r[5], r[6], r[7], r[8]) for r in rows]

    def plan_steps(
        self,
        *,
        day: dt.date | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
    ) -> list[ActionRecord]:
        """The executed plan steps (action records) in time order."""
        out = self.query(day=day, t_from=t_from, t_to=t_to, episode_id=episode_id, types=("action",))
        return [r for r in out if isinstance(r, ActionRecord)]

    def count(self) -> int:
        """Number of records in the memory."""
        return int(self._conn.execute("SELECT count(*) FROM records").fetchone()[0])


class _Transaction:
    def __init__(self, conn: sqlite3.Connection) -> None:
        self._conn = conn

    def __enter__(self) -> None:
        self._conn.execute("BEGIN IMMEDIATE")

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: object) -> None:
        self._conn.execute("COMMIT" if exc_type is None else "ROLLBACK")


def _with_episode(r: Record, episode_id: str) -> Record:
    if r.episode_id == episode_id:
        return r
    import dataclasses

    return dataclasses.replace(r, episode_id=episode_id)
