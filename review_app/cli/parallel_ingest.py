"""``review-app ingest --jobs N``: ingest many episode files in worker processes, with progress.

Reading and segmenting an episode takes most of an ingest's time and needs no
memory, so it runs in N worker processes. Who writes depends on the memory:
a PostgreSQL memory takes many writers, so each worker stores its own episode
(one transaction each); an SQLite file serialises writers on its lock, so the
workers hand their segmented episodes back and the parent stores them one by
one. Either way each episode is atomic and a failing file leaves the others.
"""

from __future__ import annotations

import argparse
import multiprocessing
import sys
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from review_app.errors import ReviewAppError

__all__ = ["ingest_in_parallel"]


@dataclass(frozen=True)
class _Options:
    memory: str | None  # a PostgreSQL URL when the worker stores the episode itself
    robot: str | None
    map: str | None
    force: bool
    replace: bool
    robot_id: str


def _work(path: Path, options: _Options) -> tuple[str, Any]:
    """In a worker: read and segment ``path``; store it too when ``options.memory`` is set.

    Returns ``("stored", IngestReport)``, ``("prepared", PreparedEpisode)`` or ``("error", message)``.
    """
    from review_app.episode import read_episode
    from review_app.memory import Memory, prepare_episode, store_prepared
    from review_app.robot import load_robot
    from review_app.world import load_kitchen

    try:
        episode = read_episode(path)
        prepared = prepare_episode(
            episode,
            robot=load_robot(options.robot) if options.robot else None,
            kitchen=load_kitchen(options.map) if options.map else None,
            source_path=path.resolve(),
            force=options.force,
        )
        if options.memory is None:
            return "prepared", prepared
        with Memory.open(options.memory) as memory:
            report = store_prepared(
                memory,
                prepared,
                replace=options.replace,
                source_path=path.resolve(),
                robot_id=options.robot_id,
            )
        return "stored", report
    except ReviewAppError as exc:
        return "error", str(exc)


def ingest_in_parallel(
    args: argparse.Namespace,
    paths: list[Path],
    *,
    report_stored: Any,
    report_failed: Any,
) -> int:
    """Ingest ``paths`` with ``args.jobs`` processes; the number of files that failed.

    ``report_stored(path, report)`` and ``report_failed(path, message)`` print each outcome.
    """
    from tqdm import tqdm

    from review_app.memory import Memory, is_memory_url, store_prepared

    server = is_memory_url(args.memory)
    options = _Options(
        memory=str(args.memory) if server else None,
        robot=args.robot,
        map=args.map,
        force=args.force,
        replace=args.replace,
        robot_id=args.robot_id,
    )
    failed = 0
    memory = None if server else Memory.open(args.memory)  # opened first: a bad file fails before any work
    bar = tqdm(total=len(paths), desc="ingest", unit="episode", file=sys.stderr, disable=args.quiet)
    # spawn: no worker inherits the parent's open memory or connection pool
    context = multiprocessing.get_context("spawn")
    try:
        with ProcessPoolExecutor(max_workers=args.jobs, mp_context=context) as pool:
            pending: dict[Future[tuple[str, Any]], Path] = {
                pool.submit(_work, path, options): path for path in paths
            }
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    path = pending.pop(future)
                    kind, value = future.result()
                    if kind == "prepared":
                        assert memory is not None
                        try:
                            value = store_prepared(
                                memory,
                                value,
                                replace=args.replace,
                                source_path=path.resolve(),
                                robot_id=args.robot_id,
                            )
                            kind = "stored"
                        except ReviewAppError as exc:
                            kind, value = "error", str(exc)
                    if kind == "stored":
                        bar.clear()
                        report_stored(path, value)
                    else:
                        bar.clear()
                        report_failed(path, value)
                        failed += 1
                    bar.update(1)
    finally:
        bar.close()
        if memory is not None:
            memory.close()
    return failed
