"""Copying a whole memory between backends (SQLite file <-> PostgreSQL), ids kept, in one transaction."""

from __future__ import annotations

from collections.abc import Callable

from review_app.errors import MemoryStoreError

from .store import Memory

__all__ = ["copy_memory"]

#: Each table with its columns, parents first (the order rows can be inserted in).
_TABLES: tuple[tuple[str, str, str], ...] = (
    (
        "episodes",
        "episode_id, robot, map, scene, task, start_time, t_start, t_stop, timezone, source, source_path, "
        "n_samples, max_record_s, ingested_at, robot_id",
        "episode_id",
    ),
    (
        "records",
        "id, episode_id, type, t_start, t_stop, name, hand, object, range, outcome, parameters, roles, "
        "p0, p1, p2, p3, p4, p5, p6, p7, p8, p9, p10, p11, path_m",
        "id",
    ),
    ("record_objects", "record_id, object, role", "record_id, object"),
    ("causal_events", "id, episode_id, t, event, causes", "id"),
    (
        "object_states",
        "id, episode_id, t, name, x, y, z, facility, characteristic, held_by, kind",
        "id",
    ),
    ("bookmarks", "id, episode_id, t_from, t_to, name, note, made_by, made_at, updated_at", "id"),
)

_CHUNK = 20_000


def copy_memory(
    source: Memory, target: Memory, *, progress: Callable[[str, int, int], None] | None = None
) -> dict[str, int]:
    """Copy every row of ``source`` into the empty memory ``target``, ids kept; rows copied by table.

    One transaction on the target: an error or interrupt leaves it empty.

    Raises:
        MemoryStoreError: the target already holds episodes.
    """
    held = target._conn.execute("SELECT count(*) FROM episodes").fetchone()[0]
    if held:
        raise MemoryStoreError(
            f"the memory {target.path} already holds {held} episode(s); copy into a new, empty memory"
        )
    copied: dict[str, int] = {}
    conn = target._conn
    try:
        conn.execute("BEGIN IMMEDIATE")
        for table, columns, key in _TABLES:
            total = int(source._conn.execute(f"SELECT count(*) FROM {table}").fetchone()[0])
            rows = source._conn.execute(f"SELECT {columns} FROM {table} ORDER BY {key}")
            done = 0
            while True:
                chunk = rows.fetchmany(_CHUNK)
                if not chunk:
                    break
                target._insert_rows(table, columns, chunk)
                done += len(chunk)
                if progress:
                    progress(table, done, total)
            copied[table] = done
        if target._server is not None:
            target._server.advance_sequences(("records", "causal_events", "object_states", "bookmarks"))
        conn.execute("COMMIT")
    except BaseException:
        if conn.in_transaction:
            conn.execute("ROLLBACK")
        raise
    return copied
