"""Ingesting an episode: check it, segment it, store its rows in one transaction.

Above the store and the segmenter: :func:`ingest_episode` validates the
episode (:mod:`review_app.memory.validation`), segments it
(:mod:`review_app.memory.segment`) and hands the records to
:func:`ingest_records`, which writes them with the episode's causal events,
object states and object links in one transaction: a bad file, a crash or
Ctrl-C leaves the memory exactly as it was. The store itself knows nothing of
segmentation.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import json
import sqlite3
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from dataclasses import replace as replace_fields
from pathlib import Path

from review_app.episode import (
    CausalEvent,
    Episode,
    EpisodeMeta,
    EpisodeOverview,
    ObjectState,
    episode_overview,
    overview_path,
    write_overview,
)
from review_app.errors import EpisodeFileError, MemoryStoreError
from review_app.robot import Robot
from review_app.world import Kitchen

from .damage import damage_detail, damaged, guard, is_damage
from .links import object_links
from .records import RECORD_TYPES, Record
from .schema import record_row
from .segment import segment_episode
from .store import Memory
from .validation import kitchen_for, robot_for, validate_for_ingest

__all__ = [
    "IngestReport",
    "PreparedEpisode",
    "ingest_episode",
    "ingest_records",
    "prepare_episode",
    "store_prepared",
]

#: Progress callback: (stage, done, total).
Progress = Callable[[str, int, int], None]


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


@dataclass(frozen=True)
class PreparedEpisode:
    """An episode checked and segmented, ready to store (:func:`store_prepared`); picklable.

    Parallel ingest makes these in worker processes and stores them in the
    parent, since an SQLite file takes one writer at a time.
    """

    meta: EpisodeMeta
    records: tuple[Record, ...]
    causal: tuple[CausalEvent, ...]
    objects: tuple[ObjectState, ...]
    t_start: float
    t_stop: float
    n_samples: int
    segment_s: float
    warnings: tuple[str, ...] = ()
    #: What the viewer shows of the whole episode, stored beside the memory with the episode.
    overview: EpisodeOverview | None = None


def prepare_episode(
    episode: Episode,
    *,
    robot: Robot | None = None,
    kitchen: Kitchen | None = None,
    source_path: str | Path | None = None,
    progress: Progress | None = None,
    force: bool = False,
) -> PreparedEpisode:
    """Check and segment ``episode`` (no memory needed); see :func:`ingest_episode`.

    Raises:
        EpisodeFileError: the episode is refused (plan outside its samples,
            outcome outside the enum, facility the map lacks, no hand placeable).
    """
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
    return PreparedEpisode(
        meta=meta,
        records=tuple(records),
        causal=tuple(episode.causal),
        objects=tuple(episode.objects),
        t_start=episode.t_start,
        t_stop=episode.t_stop,
        n_samples=episode.n_samples,
        segment_s=segment_s,
        warnings=(*episode.warnings, *(w for w in checked if w not in episode.warnings)),
        overview=episode_overview(episode) if episode.n_samples else None,
    )


@guard
def store_prepared(
    memory: Memory,
    prepared: PreparedEpisode,
    *,
    replace: bool = False,
    source_path: str | Path | None = None,
    progress: Progress | None = None,
    robot_id: str = "",
) -> IngestReport:
    """Store a :class:`PreparedEpisode` in one transaction (see :func:`ingest_records`).

    Then its overview is written where :func:`~review_app.episode.overview_path` puts it for
    this memory (the viewer opens a long episode through it); one that cannot be written is a
    warning in the report (the episode is stored; the viewer then reads the whole file).
    """
    report = ingest_records(
        memory,
        prepared.meta,
        prepared.records,
        causal=prepared.causal,
        objects=prepared.objects,
        t_start=prepared.t_start,
        t_stop=prepared.t_stop,
        n_samples=prepared.n_samples,
        replace=replace,
        source_path=source_path,
        progress=progress,
        robot_id=robot_id,
    )
    warnings = prepared.warnings
    if prepared.overview is not None:
        try:
            write_overview(prepared.overview, overview_path(memory.path, report.episode_id))
        except EpisodeFileError as exc:
            warnings = (*warnings, f"{exc}; the viewer will read the whole episode file to show it")
    return replace_fields(report, segment_s=prepared.segment_s, warnings=warnings)


@guard
def ingest_episode(
    memory: Memory,
    episode: Episode,
    *,
    robot: Robot | None = None,
    kitchen: Kitchen | None = None,
    replace: bool = False,
    source_path: str | Path | None = None,
    progress: Progress | None = None,
    force: bool = False,
    robot_id: str = "",
) -> IngestReport:
    """Segment ``episode`` and store it with its causal events and object states.

    The robot and kitchen default to those the episode's metadata names;
    the memory records the map it was segmented with. The episode is
    checked first (:func:`~review_app.memory.validate_for_ingest`);
    ``force`` stores it even when its hands cannot be placed.
    One transaction: on any error or interrupt the memory stays as it was.
    ``robot_id`` tells the robots of a fleet's memory apart.

    Raises:
        MemoryStoreError: the episode is already stored and ``replace`` is False.
        EpisodeFileError: the episode is refused (plan outside its samples,
            outcome outside the enum, facility the map lacks, no hand placeable).
    """
    eid = episode.meta.episode_id
    if not replace and memory._has_episode(eid):
        raise _already(memory, eid)
    prepared = prepare_episode(
        episode, robot=robot, kitchen=kitchen, source_path=source_path, progress=progress, force=force
    )
    return store_prepared(
        memory, prepared, replace=replace, source_path=source_path, progress=progress, robot_id=robot_id
    )


@guard
def ingest_records(
    memory: Memory,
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
    robot_id: str = "",
) -> IngestReport:
    """Store already segmented records of one episode (one transaction).

    Use for records read back from a paper-format log file, or made elsewhere.
    ``robot_id`` tells the robots of a fleet's memory apart (two PR2s: ``pr2-lab``, ``pr2-kitchen``).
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
    conn = memory._conn
    t0 = time.perf_counter()
    replaced = False
    try:
        conn.execute("BEGIN IMMEDIATE")
        if memory._has_episode(eid):
            if not replace:
                raise _already(memory, eid)
            conn.execute("DELETE FROM episodes WHERE episode_id = ?", (eid,))
            replaced = True
        conn.execute(
            "INSERT INTO episodes(episode_id, robot, map, scene, task, start_time, t_start, t_stop, timezone, "
            "source, source_path, n_samples, max_record_s, ingested_at, robot_id) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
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
                robot_id,
            ),
        )
        ids = memory._write_records([record_row(r) for r in ordered], progress)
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
        if is_damage(exc):
            raise damaged(memory.path, damage_detail(memory.path, exc), conn) from None
        raise MemoryStoreError(
            f"storing episode {eid!r} in {memory.path} failed, memory unchanged: {exc}"
        ) from None
    except BaseException:
        if conn.in_transaction:
            conn.execute("ROLLBACK")
        raise
    if replaced:  # the old episode's overview, if any, shows another episode
        with contextlib.suppress(OSError):
            overview_path(memory.path, eid).unlink(missing_ok=True)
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


def _already(memory: Memory, episode_id: str) -> MemoryStoreError:
    row = memory._conn.execute(
        "SELECT source_path, ingested_at FROM episodes WHERE episode_id = ?", (episode_id,)
    ).fetchone()
    when = dt.datetime.fromtimestamp(row[1], dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC") if row else "?"
    source = f" from {row[0]}" if row and row[0] else ""
    return MemoryStoreError(
        f"episode {episode_id!r} is already in the memory {memory.path} (ingested {when}{source}); "
        "use --replace (replace=True) to replace it"
    )


def _with_episode(r: Record, episode_id: str) -> Record:
    if r.episode_id == episode_id:
        return r
    return replace_fields(r, episode_id=episode_id)
