"""The episodic memory: many episodes over many days in one SQLite file.

The robot's lifelong memory (narration paper, section III). Each ingested
episode (:mod:`review_app.memory.ingest`) adds its memory records, its causal
events and its object states. Queries select by day (in the episode's own
timezone), time window, episode, object and record type, and return records
in time order with their ids. The tables and their versions are
:mod:`review_app.memory.schema`'s; a damaged file gives the message of
:mod:`review_app.memory.damage`, from every public method.
"""

from __future__ import annotations

import datetime as dt
import json
import sqlite3
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any, cast

from review_app.clock import day_bounds
from review_app.episode import CausalEvent, EpisodeMeta, ObjectState
from review_app.errors import MemoryStoreError, QueryError, UnknownNameError

from .bookmarks import BookmarkStore
from .damage import damage_detail, damaged, guard_public_methods, is_damage, unusable
from .postgres import PgConnection, is_memory_url, open_url
from .records import RECORD_TYPES, ActionRecord, Record
from .schema import (
    APPLICATION_ID,
    COLUMNS,
    SCHEMA_VERSION,
    TABLES_OF_VERSION,
    UNPOSED_TYPES,
    migrate,
    row_record,
)

__all__ = ["EpisodeInfo", "Memory", "StoredCausalEvent"]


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
    #: Which robot of a fleet the episode is from ("" when the ingest named none).
    robot_id: str = ""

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


def _quoted(name: str) -> str:
    """An SQL identifier in double quotes (the memory's own table and column names)."""
    return '"' + name.replace('"', '""') + '"'


# --------------------------------------------------------------------- memory
@guard_public_methods
class Memory(BookmarkStore):
    """One memory file. Open with :meth:`open`; use as a context manager.

    Its reviewers' bookmarks: :class:`~review_app.memory.bookmarks.BookmarkStore`'s methods.
    """

    def __init__(self, conn: sqlite3.Connection, path: Path, *, server: PgConnection | None = None) -> None:
        self._conn = conn
        #: The file, or a PostgreSQL memory's URL (password hidden).
        self.path = path
        #: A PostgreSQL memory's connection (``_conn`` is it too, taking the same SQL); None for a file.
        self._server = server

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
        if is_memory_url(path):
            server = open_url(str(path), create=create, target_version=target_version)
            return cls(cast(sqlite3.Connection, server), cast(Path, server.shown), server=server)
        path = Path(path)
        if not path.exists() and not create:
            raise MemoryStoreError(
                f"no memory at {path} (ingest an episode first: review-app ingest FILE --memory {path})"
            )
        if path.is_dir():
            raise MemoryStoreError(f"{path} is a folder, not a memory file")
        if path.is_file() and path.stat().st_size == 0:
            # SQLite would take it for a new database; a memory, even a new one, never is empty
            raise damaged(path, damage_detail(path, None) + " (to start a new memory there, delete it first)")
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
            raise (unusable(path, exc) or damaged(path, damage_detail(path, exc))) from None
        try:
            if version == 0 and n_tables == 0:
                conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            elif app_id != APPLICATION_ID:
                if set(TABLES_OF_VERSION[1]) <= tables:
                    raise damaged(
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
                raise damaged(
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
                {t for v, names in TABLES_OF_VERSION.items() if v <= version for t in names} - tables
            )
            if missing:
                raise damaged(
                    path, f"its schema (version {version}) lacks the table(s) {', '.join(missing)}", conn
                )
            if version < target_version:
                migrate(conn, path, version, target_version)
            # read the episode list once: a damaged page there would fail every command
            conn.execute("SELECT count(*), max(t_stop), max(max_record_s) FROM episodes").fetchone()
        except sqlite3.DatabaseError as exc:
            error = unusable(path, exc) or (
                damaged(path, damage_detail(path, exc), conn) if is_damage(exc) else None
            )
            conn.close()
            if error is None:
                raise
            raise error from None
        except BaseException:
            conn.close()
            raise
        return cls(conn, path)

    @property
    def schema_version(self) -> int:
        return int(self._conn.execute("PRAGMA user_version").fetchone()[0])

    def close(self) -> None:
        (self._server or self._conn).close()

    def __enter__(self) -> Memory:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    # ------------------------------------------------------------- removing
    def _has_episode(self, episode_id: str) -> bool:
        row = self._conn.execute("SELECT 1 FROM episodes WHERE episode_id = ?", (episode_id,)).fetchone()
        return row is not None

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
            if is_damage(exc) or unusable(self.path, exc) is not None:
                raise  # the guard names the damage
            raise MemoryStoreError(
                f"removing episode {episode_id!r} from {self.path} failed, memory unchanged: {exc}"
            ) from None
        return removed

    def _keys_of_episode_rows(self) -> tuple[list[tuple[str, str]], list[tuple[str, str]]]:
        """``(table, column)`` pairs whose column holds a record id, and those holding an episode id."""
        if self._server is not None:
            return self._server.keys_of_episode_rows()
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

    def _write_records(
        self, rows: Sequence[tuple[Any, ...]], progress: Callable[[str, int, int], None] | None
    ) -> list[int]:
        """Insert record rows (inside the caller's transaction); their ids, in order."""
        if self._server is not None:
            return self._server.write_records(rows, progress)
        conn = self._conn
        total = len(rows)
        chunk = 5000
        insert = (
            "INSERT INTO records(episode_id, type, t_start, t_stop, name, hand, object, range, outcome, "
            "parameters, roles, p0, p1, p2, p3, p4, p5, p6, p7, p8, p9, p10, p11, path_m) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"
        )
        for k in range(0, total, chunk):
            conn.executemany(insert, rows[k : k + chunk])
            if progress:
                progress("write", min(k + chunk, total), total)
        if not total:
            return []
        # ids are consecutive: one writer (the file's lock) inside the transaction, AUTOINCREMENT
        first, last, count = conn.execute(
            "SELECT MIN(id), MAX(id), COUNT(*) FROM records WHERE episode_id = ?", (rows[0][0],)
        ).fetchone()
        if count != total or last - first + 1 != total:
            raise sqlite3.IntegrityError(f"record ids of {rows[0][0]!r} are not consecutive")
        return list(range(int(first), int(first) + total))

    def _insert_rows(self, table: str, columns: str, rows: Sequence[Sequence[Any]]) -> None:
        """Insert rows of ``columns`` into one of the memory's tables (in bulk; the caller's transaction)."""
        if self._server is not None:
            self._server.copy_rows(table, columns, rows)
            return
        marks = ", ".join("?" * len(columns.split(",")))
        self._conn.executemany(f"INSERT INTO {table}({columns}) VALUES ({marks})", rows)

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
            "source_path, n_samples, ingested_at, robot_id FROM episodes ORDER BY t_start, episode_id"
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
                robot_id=r[13],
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
            start, stop = day_bounds(day, tz)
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
            where.append("(" + (" OR ".join(parts) or "1 = 0") + ")")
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
        names = [c.strip() for c in COLUMNS.split(",")]
        if types and all(t in UNPOSED_TYPES for t in types):
            names = names[:12]  # their records have no pose columns: fetch less (day queries: ~30% faster)
        columns = ", ".join(f"r.{c}" for c in names)
        sql = f"SELECT {columns} FROM records r"
        if where:
            sql += " WHERE " + " AND ".join(where)
        sql += " ORDER BY r.t_start, r.t_stop, r.id"
        return [row_record(row) for row in self._conn.execute(sql, args)]

    def record(self, record_id: int) -> Record:
        """One record by id."""
        row = self._conn.execute(f"SELECT {COLUMNS} FROM records WHERE id = ?", (int(record_id),)).fetchone()
        if row is None:
            raise MemoryStoreError(f"no record with id {record_id} in {self.path}")
        return row_record(row)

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
            base = " AND ".join(where) if where else "1 = 1"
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
