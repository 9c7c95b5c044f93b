"""Reading an episode file: the native MCAP format, or a ROS 2 MCAP recording, and its summary.

The file is mapped (or read) and walked from the start (:mod:`.walker`), then
assembled into an :class:`Episode` (:mod:`.assembly`); ``review-app info``
shows :func:`episode_summary`.
"""

from __future__ import annotations

import mmap
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from review_app.clock import has_wall_clock
from review_app.episode.model import Episode
from review_app.errors import EpisodeFileError

from .assembly import _assemble
from .format import _MAGIC
from .storage import EpisodeURL, is_url, open_binary
from .units import _iso
from .walker import _FileWalker, _Scan

if TYPE_CHECKING:
    from review_app.robot import Robot

__all__ = ["episode_summary", "read_episode", "read_episode_summary"]


def _scan(path: str | Path | EpisodeURL, robot: Robot | None) -> tuple[_Scan, Episode]:
    if is_url(path):  # object storage (fsspec): read the file once
        f, name, size = open_binary(path)
        with f:
            if size == 0:
                raise EpisodeFileError(f"{name} is empty (0 bytes): not an MCAP episode file")
            buf: Any = _Bytes(f.read())
        return _walk(buf, name, size, robot)
    path = Path(path)  # type: ignore[arg-type]
    name = path.name
    try:
        f = path.open("rb")
    except OSError as exc:
        raise EpisodeFileError(f"cannot open episode file {path}: {exc.strerror or exc}") from None
    with f:
        size = os.fstat(f.fileno()).st_size
        if size == 0:
            raise EpisodeFileError(f"{name} is empty (0 bytes): not an MCAP episode file")
        try:
            buf = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        except (OSError, ValueError):  # not mappable (a pipe, some network file systems)
            buf = _Bytes(f.read())
        return _walk(buf, name, size, robot)


def _walk(buf: Any, name: str, size: int, robot: Robot | None) -> tuple[_Scan, Episode]:
    try:
        head = bytes(buf[: len(_MAGIC)])
        if head != _MAGIC:
            if size < len(_MAGIC) and _MAGIC.startswith(head):
                raise EpisodeFileError(f"{name} is truncated inside its first 8 bytes: nothing to open")
            raise EpisodeFileError(
                f"{name} is not an MCAP file (it does not start with the MCAP magic bytes)"
            )
        scan = _Scan(name=name, base_frame=robot.base_frame if robot is not None else None)
        _FileWalker(buf, scan).walk()
    finally:
        buf.close()
    return scan, _assemble(scan, robot)


class _Bytes(bytes):
    """Bytes with the ``close`` of an mmap, so both read the same way."""

    def close(self) -> None:
        pass


def read_episode(path: str | Path | EpisodeURL, *, robot: Robot | None = None) -> Episode:
    """Read an episode file (the native MCAP format, or a ROS 2 MCAP recording).

    Args:
        path: the ``.mcap`` file.
        robot: when given, the joint names are checked against its URDF
            (joints it lacks, joints the log lacks: warnings).

    Returns:
        The episode. A truncated file opens up to its last complete message,
        with a warning in :attr:`Episode.warnings` saying how much was recovered.

    Raises:
        EpisodeFileError: not MCAP, empty, required channels missing, no
            finite base pose, time going backwards, or a corrupt record.
            NaN and infinite joint positions and base poses are filled from
            their neighbours as ``review-app import`` fills them, with a warning.
    """
    return _scan(path, robot)[1]


def episode_summary(path: str | Path | EpisodeURL) -> dict[str, Any]:
    """What ``review-app info`` shows: metadata, duration, joints, channels, plan, warnings."""
    return read_episode_summary(path)[1]


def read_episode_summary(path: str | Path | EpisodeURL) -> tuple[Episode, dict[str, Any]]:
    """The episode and its :func:`episode_summary`, from one read of the file."""
    scan, ep = _scan(path, None)
    return ep, _summary(path, scan, ep)


def _summary(path: str | Path | EpisodeURL, scan: _Scan, ep: Episode) -> dict[str, Any]:
    t0 = ep.t_start
    n = ep.n_samples
    rate = (n - 1) / ep.duration_s if n > 1 and ep.duration_s > 0 else 0.0
    channels = []
    for cid in sorted(scan.channels):
        c = scan.channels[cid]
        schema = scan.schemas.get(c.schema_id)
        channels.append(
            {
                "topic": c.topic,
                "schema": schema.name if schema else "",
                "message_encoding": c.message_encoding,
                "messages": scan.counts.get(cid, 0),
            }
        )
    return {
        "path": str(path),
        "format_version": (scan.meta or {}).get("format_version", ""),
        "episode_id": ep.meta.episode_id,
        "robot": ep.meta.robot,
        "map": ep.meta.map,
        "scene": ep.meta.scene,
        "task": ep.meta.task,
        "source": ep.meta.source,
        "timezone": ep.meta.timezone,
        "start_time": ep.meta.start_time,
        # A log without a wall clock (simulation time: it starts before 2000) has no dates to show.
        "wall_clock": has_wall_clock(ep.meta.start_time),
        "start_time_iso": _iso(ep.meta.start_time, ep.meta.timezone)
        if has_wall_clock(ep.meta.start_time)
        else None,
        "first_sample_iso": _iso(t0, ep.meta.timezone) if has_wall_clock(ep.meta.start_time) else None,
        "duration_s": ep.duration_s,
        "samples": n,
        "rate_hz": rate,
        "joints": list(ep.joint_names),
        "channels": channels,
        "plan": [
            {
                "name": s.name,
                "parameters": list(s.parameters),
                "t_start_s": s.t_start - t0,
                "t_stop_s": s.t_stop - t0,
                "outcome": s.outcome,
            }
            for s in ep.plan
        ],
        "objects": ep.object_names(),
        "causal_events": len(ep.causal),
        "base_targets": len(ep.base_targets),
        "truncated": scan.truncation is not None,
        "warnings": list(ep.warnings),
    }
