"""The memory file's schema: tables, the record <-> row codec, schema versions and migrations.

Schema version lives in ``PRAGMA user_version``; ``PRAGMA application_id``
marks the file as a review-app memory, so another program's SQLite file is
refused instead of being written into. Each version adds tables
(:data:`TABLES_OF_VERSION`) and has one migration step from the version before.
"""

from __future__ import annotations

import functools
import json
import sqlite3
from collections.abc import Callable
from pathlib import Path
from typing import Any

from review_app.errors import MemoryStoreError

from .damage import damage_detail, damaged, is_damage
from .links import object_links
from .records import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record

__all__ = ["APPLICATION_ID", "SCHEMA_VERSION"]

#: ``PRAGMA application_id`` of a review-app memory ("RAPM").
APPLICATION_ID = 0x5241504D
#: Current schema version (``PRAGMA user_version``).
SCHEMA_VERSION = 5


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

# v3: which robot of a fleet an episode is from (a shared memory holds many robots of one kind).
_SCHEMA_V3 = """
ALTER TABLE episodes ADD COLUMN robot_id TEXT NOT NULL DEFAULT '';
CREATE INDEX episodes_robot ON episodes(robot_id);
"""

# v4: the path a platform or TCP move travelled (its straight distance is in the poses); a
# platform row also keeps its drive's direction, its net turn and its driving time in p6..p8,
# a grasp or release row the TCP's world position in p0..p2.
_SCHEMA_V4 = """
ALTER TABLE records ADD COLUMN path_m REAL
"""

# v5: reviewers' bookmarks: a named time span of an episode with a note, who made it and when
# (wall time). Keyed by episode id without a foreign key: re-ingesting an episode (--replace)
# keeps its bookmarks; removing the episode removes them (Memory.remove finds the column).
SCHEMA_V5 = """
CREATE TABLE IF NOT EXISTS bookmarks (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    episode_id TEXT NOT NULL,
    t_from REAL NOT NULL, t_to REAL NOT NULL,
    name TEXT NOT NULL, note TEXT NOT NULL, made_by TEXT NOT NULL,
    made_at REAL NOT NULL, updated_at REAL NOT NULL
);
CREATE INDEX IF NOT EXISTS bookmarks_episode ON bookmarks(episode_id, t_from)
"""

COLUMNS = (
    "id, episode_id, type, t_start, t_stop, name, hand, object, range, outcome, parameters, roles, "
    "p0, p1, p2, p3, p4, p5, p6, p7, p8, p9, p10, p11, path_m"
)

#: Record types whose rows leave the pose columns empty (``row_record`` reads only the first 12).
#: Grasps and releases are not (schema 4 keeps the TCP's position in p0..p2).
UNPOSED_TYPES = frozenset({"action"})


# ------------------------------------------------------------ record <-> row
def record_row(r: Record) -> tuple[Any, ...]:
    p: list[float | None] = [None] * 12
    name = hand = obj = rng = outcome = parameters = roles = None
    path_m: float | None = None
    if isinstance(r, ActionRecord):
        name, outcome = r.name, r.outcome
        parameters, roles = json.dumps(list(r.parameters)), json.dumps(list(r.parameter_roles))
        hand, obj = r.parameter("hand"), r.parameter("object")
    elif isinstance(r, PlatformRecord):
        p[0:9] = [*r.pose_start, *r.pose_stop, r.drive_direction_rad, r.turn_rad, r.moving_s]
        path_m = r.path_m
    elif isinstance(r, EndEffectorRecord):
        rng, hand = r.range, r.hand
        p[0:12] = [
            *r.position_start_world,
            *r.position_start_base,
            *r.position_stop_world,
            *r.position_stop_base,
        ]
        path_m = r.path_m
    elif isinstance(r, GraspRecord):
        obj, hand = r.object, r.hand
        if r.position_world is not None:
            p[0:3] = list(r.position_world)
    else:  # pragma: no cover - the Record union is closed
        raise TypeError(f"not a record: {r!r}")
    return (
        r.episode_id,
        r.type,
        r.t_start,
        r.t_stop,
        name,
        hand,
        obj,
        rng,
        outcome,
        parameters,
        roles,
        *p,
        path_m,
    )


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


def row_record(row: tuple[Any, ...]) -> Record:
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
                "path_m": p[12],
            },
        )
    if rtype == "platform":
        p = row[12:]
        return _fast(
            PlatformRecord,
            {
                "pose_start": (p[0], p[1], p[2]),
                "pose_stop": (p[3], p[4], p[5]),
                "t_start": t0,
                "t_stop": t1,
                "episode_id": eid,
                "id": rid,
                "drive_direction_rad": p[6],
                "turn_rad": p[7],
                "moving_s": p[8],
                "path_m": p[12],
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
    at = row[12:15] if row[12] is not None else None
    return _fast(
        GraspRecord,
        {
            "kind": rtype,
            "object": obj,
            "t_happen": t0,
            "hand": hand or "",
            "episode_id": eid,
            "id": rid,
            "position_world": None if at is None else (at[0], at[1], at[2]),
        },
    )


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
            f"SELECT {COLUMNS} FROM records WHERE episode_id = ? ORDER BY t_start, id", (eid,)
        )
        recs = [row_record(row) for row in rows.fetchall()]
        t_stop = conn.execute("SELECT t_stop FROM episodes WHERE episode_id = ?", (eid,)).fetchone()[0]
        conn.executemany(
            "INSERT OR IGNORE INTO record_objects(record_id, object, role) VALUES (?, ?, ?)",
            [(recs[k].id, obj, role) for k, obj, role in object_links(recs, t_end=t_stop)],
        )


def _migrate_to_3(conn: sqlite3.Connection) -> None:
    columns = {d[0] for d in conn.execute("SELECT * FROM episodes LIMIT 0").description}
    if "robot_id" not in columns:  # (a memory made older by hand may have it already)
        _run_script(conn, _SCHEMA_V3)


def _migrate_to_4(conn: sqlite3.Connection) -> None:
    # records stored before keep path_m NULL: the narrator then says their straight distance
    columns = {d[0] for d in conn.execute("SELECT * FROM records LIMIT 0").description}
    if "path_m" not in columns:  # (a memory made older by hand may have it already)
        _run_script(conn, _SCHEMA_V4)


def _migrate_to_5(conn: sqlite3.Connection) -> None:
    _run_script(conn, SCHEMA_V5)


#: version -> step that brings a memory from version - 1 to it.
_MIGRATIONS: dict[int, Callable[[sqlite3.Connection], None]] = {
    1: _migrate_to_1,
    2: _migrate_to_2,
    3: _migrate_to_3,
    4: _migrate_to_4,
    5: _migrate_to_5,
}


#: Tables each schema version adds (a memory of version v holds those of every version up to v).
TABLES_OF_VERSION: dict[int, tuple[str, ...]] = {
    1: ("episodes", "records", "causal_events", "object_states"),
    2: ("record_objects",),
    3: (),
    4: (),
    5: ("bookmarks",),
}


def migrate(conn: sqlite3.Connection, path: Path, version: int, target: int) -> None:
    """Bring the memory at ``path`` from schema ``version`` to ``target`` in one transaction."""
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
        if is_damage(exc):
            raise damaged(path, damage_detail(path, exc), conn) from None
        raise MemoryStoreError(
            f"{path}: migrating memory schema {version} -> {target} failed: {exc}"
        ) from None
    except BaseException:
        conn.execute("ROLLBACK")
        raise
