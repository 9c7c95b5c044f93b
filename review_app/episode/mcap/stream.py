"""Reading an episode chunk by chunk through its MCAP index: random access by time, without reading the file.

:func:`open_episode_stream` reads the file's summary section (schemas,
channels, the metadata record, the chunk index) with a few seeks; a window or
a frame then loads only the chunks covering it, kept in a small LRU cache.
A chunk's messages are decoded by the same bulk decoder as
:func:`~review_app.episode.read_episode` (:class:`.walker._FileWalker`), so
every sample a stream hands out equals the full reader's.

A file without a usable summary (cut off by a crash, or written without a
chunk index) is indexed by walking its record headers, skipping each chunk's
body, and a half-written last chunk is recovered as the full reader recovers
it (:mod:`.recovery`). A file without chunks at all is read whole once.

The base yaw: in a file that keeps it wrapped, a window's yaw equals the full
reader's. A continuous yaw (whole turns) depends on every sample before the
window; :meth:`EpisodeStream.set_yaw_turns` takes the turns from the episode's
overview (computed at ingest), else a window's yaw is unwrapped from its own
first sample (the same heading, possibly whole turns apart).
"""

from __future__ import annotations

import os
import struct
import threading
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, NamedTuple

import numpy as np

from review_app.episode.model import EpisodeMeta, fill_nonfinite, readonly
from review_app.errors import EpisodeFileError

from .assembly import _episode_meta
from .format import (
    _MAGIC,
    _OP_CHANNEL,
    _OP_CHUNK,
    _OP_CHUNK_INDEX,
    _OP_FOOTER,
    _OP_METADATA,
    _OP_SCHEMA,
    _REC_HEAD,
    _YAW_TURN,
    REQUIRED_TOPICS,
    YAW_STEP_RAD,
)
from .recovery import _chunk_start
from .storage import EpisodeURL, is_url, open_binary
from .units import _unwrap_steps, _wrap_steps, _yaw_steps, ns_to_seconds
from .walker import _FileWalker, _Scan

if TYPE_CHECKING:
    from review_app.episode.model import Episode

__all__ = ["EpisodeStream", "EpisodeWindow", "Frame", "open_episode_stream"]

#: Decoded chunks an :class:`EpisodeStream` keeps by default (about 1 MB of arrays each).
CACHE_CHUNKS = 16
_MARGIN_NS = 1_000  # chunk selection is widened by 1 us, then samples are cut by their float times


@dataclass(frozen=True)
class _ChunkRef:
    start_ns: int
    end_ns: int
    #: Byte offset of the chunk record and its length (header included).
    offset: int
    length: int
    #: True for a half-written last chunk (recovered like the full reader does).
    partial: bool = False


class _Samples(NamedTuple):
    """One chunk's decoded samples."""

    ns: np.ndarray  # (n,) int64 joint-state stamps
    positions: np.ndarray  # (n, J)
    xy: np.ndarray  # (n, 2) base x, y on the joint-state clock
    yaw_steps: np.ndarray  # (n,) wrapped yaw steps, int64


class Frame(NamedTuple):
    """The robot at one time: the last sample at or before it."""

    t: float
    joint_positions: np.ndarray
    #: (3,) base x, y, theta in the map frame.
    base_pose: np.ndarray


class EpisodeWindow(NamedTuple):
    """The samples with ``t0 <= t <= t1``, as arrays like :class:`Episode`'s (read-only)."""

    t: np.ndarray
    joint_positions: np.ndarray
    base_poses: np.ndarray


class EpisodeStream:
    """An episode file opened for random access by time (see the module docs).

    Safe to share between threads. Attributes: ``meta``, ``joint_names``,
    ``t_start``/``t_stop`` (first and last sample), ``warnings`` and
    ``chunks_decoded`` (how many chunk decodes were done so far).
    """

    def __init__(self, path: Path | EpisodeURL, *, cache_chunks: int = CACHE_CHUNKS) -> None:
        if cache_chunks < 1:
            raise ValueError(f"cache_chunks must be at least 1, got {cache_chunks}")
        self.path = path
        self.name = path.name
        self._file: IO[bytes] | None = None  # a URL (fsspec): read by seek and read (range requests)
        self._file_lock = threading.Lock()
        self.cache_chunks = cache_chunks
        self.chunks_decoded = 0
        self.warnings: tuple[str, ...] = ()
        self._cache: OrderedDict[int, _Samples] = OrderedDict()
        self._lock = threading.RLock()
        self._whole: _Samples | None = None  # a file without chunks, read whole
        self._turn_ns = np.zeros(0, dtype=np.int64)
        self._turns = np.zeros(0, dtype=np.int64)
        self._fd = -1
        if isinstance(path, EpisodeURL):
            self._file, _, self._url_size = open_binary(path)
        else:
            try:
                self._fd = os.open(path, os.O_RDONLY)
            except OSError as exc:
                raise EpisodeFileError(f"cannot open episode file {path}: {exc.strerror or exc}") from None
        try:
            self._open()
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ open
    def _read(self, offset: int, size: int) -> bytes:
        if self._file is not None:
            with self._file_lock:
                self._file.seek(offset)
                return self._file.read(size)
        return os.pread(self._fd, size, offset)

    def _open(self) -> None:
        size = self._url_size if self._file is not None else os.fstat(self._fd).st_size
        self._size = size
        if size == 0:
            raise EpisodeFileError(f"{self.name} is empty (0 bytes): not an MCAP episode file")
        if self._read(0, len(_MAGIC)) != _MAGIC:
            raise EpisodeFileError(
                f"{self.name} is not an MCAP file (it does not start with the MCAP magic bytes)"
            )
        self._scan = _Scan(name=self.name, base_frame=None)
        self._walker = _FileWalker(b"", self._scan)
        chunks = self._from_summary(size)
        if chunks is None:
            chunks = self._from_headers(size)
        topics = {c.topic for c in self._scan.channels.values()}
        missing = [t for t in REQUIRED_TOPICS if t not in topics]
        if missing:
            present = ", ".join(sorted(topics)) or "none"
            raise EpisodeFileError(
                f"{self.name}: required channels missing: {', '.join(missing)} (channels present: {present})"
            )
        self._chunks = tuple(chunks)
        if not self._chunks:  # messages outside chunks: read the file once, keep it
            self._read_whole()
        self._starts = np.array([c.start_ns for c in self._chunks], dtype=np.int64)
        self._ends = np.array([c.end_ns for c in self._chunks], dtype=np.int64)
        items = self._scan.meta or {}
        self._wrapped = items.get("base_yaw") == "wrapped"
        first, last = self._first_sample_chunk(), self._last_sample_chunk()
        self.joint_names: tuple[str, ...] = self._joint_names
        self.t_start = float(ns_to_seconds(self._samples(first).ns[0]))
        self.t_stop = float(ns_to_seconds(self._samples(last).ns[-1]))
        self.meta: EpisodeMeta = _episode_meta(self.name, items, None, self.t_start)

    def _from_summary(self, size: int) -> list[_ChunkRef] | None:
        """The chunk index from the summary section (None: no usable summary)."""
        footer_at = size - len(_MAGIC) - 29
        if footer_at < len(_MAGIC) or self._read(size - len(_MAGIC), len(_MAGIC)) != _MAGIC:
            return None
        footer = self._read(footer_at, 29)
        op, length = _REC_HEAD.unpack_from(footer, 0)
        if op != _OP_FOOTER or length != 20:
            return None
        summary_start, _ = struct.unpack_from("<QQ", footer, 9)
        if summary_start == 0 or summary_start >= footer_at:
            return None
        summary = self._read(summary_start, footer_at - summary_start)
        chunks: list[_ChunkRef] = []
        metadata_at: tuple[int, int] | None = None
        p = 0
        try:
            while p + 9 <= len(summary):
                op, length = _REC_HEAD.unpack_from(summary, p)
                body, end = p + 9, p + 9 + length
                if op in (_OP_SCHEMA, _OP_CHANNEL):
                    self._walker._definition(op, summary, body)
                elif op == _OP_CHUNK_INDEX:
                    start, stop, offset, clen = struct.unpack_from("<QQQQ", summary, body)
                    chunks.append(_ChunkRef(start, stop, offset, clen))
                elif op == 0x0D:  # metadata index: offset, length, name
                    offset, mlen = struct.unpack_from("<QQ", summary, body)
                    metadata_at = (offset, mlen)
                p = end
        except (struct.error, ValueError, UnicodeDecodeError) as exc:
            raise EpisodeFileError(f"{self.name}: corrupt summary section: {exc}") from None
        if not chunks or metadata_at is None:
            return None  # no chunk index (or no metadata index): walk the headers instead
        self._top(*metadata_at)
        chunks.sort(key=lambda c: c.offset)
        return chunks

    def _top(self, offset: int, length: int) -> None:
        """Read and take in one top-level record (schema, channel, metadata)."""
        data = self._read(offset, length)
        walker = _FileWalker(data, self._scan)
        try:
            walker._top_record(data[0], 0, 9, length)
        except (struct.error, ValueError, UnicodeDecodeError, KeyError, IndexError) as exc:
            raise EpisodeFileError(f"{self.name}: corrupt MCAP record at byte {offset:,}: {exc}") from None

    def _from_headers(self, size: int) -> list[_ChunkRef]:
        """The chunk index from walking the record headers (a file without a usable summary)."""
        chunks: list[_ChunkRef] = []
        pos = len(_MAGIC)
        self._top_messages = False
        footer = False
        while pos + 9 <= size:
            op, length = _REC_HEAD.unpack_from(self._read(pos, 9), 0)
            end = pos + 9 + length
            if op == _OP_CHUNK:
                head = self._read(pos + 9, 16)
                if len(head) < 16:
                    break
                start, stop = struct.unpack_from("<QQ", head)
                if end > size:
                    chunks.append(_ChunkRef(start, 2**63 - 1, pos, size - pos, partial=True))
                    break
                chunks.append(_ChunkRef(start, stop, pos, end - pos))
            elif end > size:
                break
            elif op in (_OP_SCHEMA, _OP_CHANNEL, _OP_METADATA):
                self._top(pos, end - pos)
            elif op == 0x05:
                self._top_messages = True
            elif op == _OP_FOOTER:
                footer = True
                break
            pos = end
        if chunks and chunks[-1].partial:
            what = "its last chunk is cut off"
        elif not footer:
            what = "it ends without a footer"
        else:
            what = ""
        if what:
            self.warnings = (f"{self.name} is truncated ({what}); opened up to its last complete message",)
        if self._top_messages:
            return []  # messages outside chunks: read whole
        return chunks

    def _read_whole(self) -> None:
        from .reader import read_episode

        ep = read_episode(self.path)
        steps = _yaw_steps(ep.base_poses[:, 2])
        self._whole = _Samples(
            ns=np.rint(ep.t * 1e9).astype(np.int64),  # only for ordering; times come from ep.t
            positions=ep.joint_positions,
            xy=ep.base_poses[:, :2],
            yaw_steps=_wrap_steps(steps),
        )
        self._whole_episode: Episode = ep
        self._joint_names = ep.joint_names
        self.warnings = ep.warnings
        self._chunks = (_ChunkRef(int(self._whole.ns[0]), int(self._whole.ns[-1]), 0, 0),)

    # --------------------------------------------------------------- chunks
    def _decode(self, k: int) -> _Samples:
        ref = self._chunks[k]
        raw = self._read(ref.offset, ref.length)
        s = self._scan
        s.js_blocks, s.tf_blocks, s.json_msgs = [], [], {}
        walker = _FileWalker(raw, s)
        if ref.partial:
            data = _chunk_start(raw, 9, len(raw))
            if data is not None:
                walker._records(data, partial=True)
        else:
            try:
                walker._top_record(_OP_CHUNK, 0, 9, ref.length)
            except (struct.error, ValueError, UnicodeDecodeError, KeyError, IndexError) as exc:
                raise EpisodeFileError(f"{self.name}: corrupt chunk at byte {ref.offset:,}: {exc}") from None
        self.chunks_decoded += 1
        js, tf = s.js_blocks, s.tf_blocks
        s.js_blocks, s.tf_blocks, s.json_msgs = [], [], {}
        if not js or not tf:
            empty = np.zeros(0, dtype=np.int64)
            j = len(getattr(self, "_joint_names", ()))
            return _Samples(empty, np.zeros((0, j)), np.zeros((0, 2)), empty)
        names = js[0][2]
        if not hasattr(self, "_joint_names"):
            self._joint_names = names
        if any(b[2] != self._joint_names for b in js):
            raise EpisodeFileError(
                f"{self.name}: its joint-state messages name different joints; "
                "open it whole (review-app info, or read_episode) instead of streaming it"
            )
        keys = np.concatenate([b[0] for b in js])
        ns = np.concatenate([b[1] for b in js])
        positions = np.concatenate([b[3] for b in js], axis=0)
        order = np.argsort(keys, kind="stable")
        ns, positions = ns[order], positions[order]
        tf_keys = np.concatenate([b[0] for b in tf])
        tf_ns = np.concatenate([b[1] for b in tf])[np.argsort(tf_keys, kind="stable")]
        xf = np.concatenate([b[2] for b in tf], axis=0)[np.argsort(tf_keys, kind="stable")]
        if ref.partial:  # joint states after the last base pose are dropped, as the full reader does
            keep = int(np.searchsorted(ns, tf_ns[-1], side="right"))
            ns, positions = ns[:keep], positions[:keep]
        if not np.all(np.isfinite(positions)):
            positions = fill_nonfinite((ns - ns[0]).astype(np.float64), positions).values
        with np.errstate(over="ignore", invalid="ignore"):
            qx, qy, qz, qw = xf[:, 3], xf[:, 4], xf[:, 5], xf[:, 6]
            yaw = np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        pose = np.column_stack([xf[:, 0], xf[:, 1], yaw])
        if not np.all(np.isfinite(pose)):
            pose = fill_nonfinite((tf_ns - tf_ns[0]).astype(np.float64), pose).values
        steps = _wrap_steps(_yaw_steps(pose[:, 2]))
        if ns.shape == tf_ns.shape and np.array_equal(ns, tf_ns):
            xy = pose[:, :2]
        else:  # another clock (imports): onto the joint-state times, within the chunk
            tq, tp = (ns - ns[0]).astype(np.float64), (tf_ns - ns[0]).astype(np.float64)
            cont = _unwrap_steps(steps).astype(np.float64)
            xy = np.column_stack([np.interp(tq, tp, pose[:, 0]), np.interp(tq, tp, pose[:, 1])])
            steps = _wrap_steps(np.rint(np.interp(tq, tp, cont)).astype(np.int64))
        return _Samples(ns, np.ascontiguousarray(positions), np.ascontiguousarray(xy), steps)

    def _samples(self, k: int) -> _Samples:
        if self._whole is not None:
            return self._whole
        with self._lock:
            hit = self._cache.get(k)
            if hit is not None:
                self._cache.move_to_end(k)
                return hit
            samples = self._decode(k)
            self._cache[k] = samples
            while len(self._cache) > self.cache_chunks:
                self._cache.popitem(last=False)
            return samples

    @property
    def chunks_cached(self) -> int:
        return len(self._cache)

    @property
    def n_chunks(self) -> int:
        return len(self._chunks)

    def _first_sample_chunk(self) -> int:
        for k in range(len(self._chunks)):
            if self._samples(k).ns.size:
                return k
        raise EpisodeFileError(f"{self.name}: no messages on /joint_states with a base pose")

    def _last_sample_chunk(self) -> int:
        for k in range(len(self._chunks) - 1, -1, -1):
            if self._samples(k).ns.size:
                return k
        raise EpisodeFileError(f"{self.name}: no messages on /joint_states with a base pose")

    # ------------------------------------------------------------------ yaw
    def set_yaw_turns(self, t_ns: np.ndarray, turns: np.ndarray) -> None:
        """Whole turns of the continuous yaw from each time on (from the overview), for exact windows."""
        self._turn_ns = np.asarray(t_ns, dtype=np.int64)
        self._turns = np.asarray(turns, dtype=np.int64)

    def _yaw(self, ns: np.ndarray, steps: np.ndarray) -> np.ndarray:
        if self._wrapped or ns.size == 0:
            return steps.astype(np.float64) * YAW_STEP_RAD
        if self._turn_ns.size:
            k = np.searchsorted(self._turn_ns, ns, side="right") - 1
            turns = np.where(k >= 0, self._turns[np.maximum(k, 0)], 0)
            return (steps + turns * _YAW_TURN).astype(np.float64) * YAW_STEP_RAD
        return _unwrap_steps(steps).astype(np.float64) * YAW_STEP_RAD

    # --------------------------------------------------------------- access
    def chunks_covering(self, t0: float, t1: float) -> int:
        """How many chunks :meth:`window` decodes (at most) for ``t0 <= t <= t1`` (epoch s)."""
        return 1 if self._whole is not None else len(self._covering(t0, t1))

    def _covering(self, t0: float, t1: float) -> range:
        lo = int(np.floor(t0 * 1e9)) - _MARGIN_NS
        hi = int(np.ceil(t1 * 1e9)) + _MARGIN_NS
        k0 = int(np.searchsorted(self._ends, lo, side="left"))
        k1 = int(np.searchsorted(self._starts, hi, side="right"))
        return range(k0, max(k0, k1))

    def window(self, t0: float, t1: float) -> EpisodeWindow:
        """The samples with ``t0 <= t <= t1`` (epoch s), decoding only the chunks that cover them."""
        if not (np.isfinite(t0) and np.isfinite(t1)):
            raise ValueError(f"window times must be finite, got {t0} and {t1}")
        if self._whole is not None:
            ep = self._whole_episode
            keep = (ep.t >= t0) & (ep.t <= t1)
            return EpisodeWindow(
                readonly(ep.t[keep]), readonly(ep.joint_positions[keep]), readonly(ep.base_poses[keep])
            )
        parts = [self._samples(k) for k in self._covering(t0, t1)]
        parts = [p for p in parts if p.ns.size]
        if not parts:
            j = len(self.joint_names)
            return EpisodeWindow(
                readonly(np.zeros(0)), readonly(np.zeros((0, j))), readonly(np.zeros((0, 3)))
            )
        ns = np.concatenate([p.ns for p in parts])
        t = ns_to_seconds(ns)
        keep = (t >= t0) & (t <= t1)
        steps = np.concatenate([p.yaw_steps for p in parts])
        yaw = self._yaw(ns, steps)
        xy = np.concatenate([p.xy for p in parts])
        base = np.column_stack([xy, yaw])[keep]
        positions = np.concatenate([p.positions for p in parts])[keep]
        return EpisodeWindow(readonly(t[keep]), readonly(positions), readonly(base))

    def frame_at(self, t: float) -> Frame:
        """The last sample at or before ``t`` (clamped to the episode), from one chunk (or two)."""
        t = min(max(float(t), self.t_start), self.t_stop)
        if self._whole is not None:
            ep = self._whole_episode
            i = max(0, int(np.searchsorted(ep.t, t, side="right")) - 1)
            return Frame(float(ep.t[i]), readonly(ep.joint_positions[i]), readonly(ep.base_poses[i]))
        k = int(np.searchsorted(self._starts, int(np.ceil(t * 1e9)) + _MARGIN_NS, side="right")) - 1
        while k >= 0:
            s = self._samples(k)
            if s.ns.size:
                ts = ns_to_seconds(s.ns)
                i = int(np.searchsorted(ts, t, side="right")) - 1
                if i >= 0:
                    theta = self._yaw(s.ns[: i + 1], s.yaw_steps[: i + 1])[-1]
                    pose = np.array([s.xy[i, 0], s.xy[i, 1], theta])
                    return Frame(float(ts[i]), readonly(s.positions[i]), readonly(pose))
            k -= 1
        return self.frame_at(self.t_start)

    def close(self) -> None:
        with self._lock:
            if self._fd >= 0:
                os.close(self._fd)
                self._fd = -1
            if self._file is not None:
                self._file.close()
                self._file = None
            self._cache.clear()

    def __enter__(self) -> EpisodeStream:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self) -> None:
        fd = getattr(self, "_fd", -1)
        if fd >= 0:
            os.close(fd)


def open_episode_stream(path: str | Path | EpisodeURL, *, cache_chunks: int = CACHE_CHUNKS) -> EpisodeStream:
    """Open an episode file for random access by time (see :mod:`.stream`).

    Raises:
        EpisodeFileError: the file cannot be opened, is not MCAP, lacks the
            episode's channels or holds no joint state with a base pose.
    """
    location = EpisodeURL(str(path)) if is_url(path) else Path(path)  # type: ignore[arg-type]
    return EpisodeStream(location, cache_chunks=cache_chunks)
