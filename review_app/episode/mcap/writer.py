"""Writing an episode: one MCAP file, its samples built in bulk, with a summary and an index.

The layout is the package's (:mod:`review_app.episode.mcap`): per sample one
``/joint_states`` and one ``/tf`` message in our CDR layout, the JSON events
interleaved at their times, chunks of about a megabyte (zstd), the metadata
record, and the summary section standard readers seek to.
"""

from __future__ import annotations

import json
import os
import struct
import tomllib
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from review_app.episode.model import Episode, EpisodeMeta
from review_app.errors import EpisodeFileError
from review_app.paths import data_dir

from .codec import _joint_state_layout, _tf_layout
from .format import (
    _CHUNK_BYTES,
    _LIBRARY,
    _MAGIC,
    _MSG_HEAD_SIZE,
    _NS,
    _OP_CHANNEL,
    _OP_CHUNK,
    _OP_CHUNK_INDEX,
    _OP_DATA_END,
    _OP_FOOTER,
    _OP_HEADER,
    _OP_MESSAGE_INDEX,
    _OP_METADATA,
    _OP_METADATA_INDEX,
    _OP_SCHEMA,
    _OP_STATISTICS,
    _OP_SUMMARY_OFFSET,
    _REC_HEAD,
    _U16,
    _U32,
    _U64,
    DEFAULT_BASE_FRAME,
    FORMAT_VERSION,
    JOINT_STATE_MSGDEF,
    JSON_SCHEMAS,
    MAP_FRAME,
    METADATA_NAME,
    PROFILE,
    TF_MESSAGE_MSGDEF,
    TOPIC_BASE_TARGET,
    TOPIC_CAUSAL,
    TOPIC_OBJECTS,
    TOPIC_PLAN,
    TOPICS,
    YAW_STEP_RAD,
)
from .records import _message_record, _pack_map, _pack_string, _record
from .units import _ns, _wrap_steps, _yaw_mode, _yaw_steps, seconds_to_ns

__all__ = ["write_episode"]


def _base_frame_for(robot: str) -> str:
    """The base frame the robot description names (cheap: reads only the TOML)."""
    candidates = []
    if robot.endswith(".toml"):
        candidates.append(Path(robot))
    elif robot.endswith(".urdf"):
        candidates.append(Path(robot).with_suffix(".toml"))
    elif robot:
        candidates.append(data_dir("robots") / f"{robot}.toml")
    for path in candidates:
        try:
            with path.open("rb") as f:
                frame = tomllib.load(f).get("base_frame")
        except (OSError, ValueError, tomllib.TOMLDecodeError):
            continue
        if isinstance(frame, str) and frame:
            return frame
    return DEFAULT_BASE_FRAME


def _json_bytes(obj: dict[str, Any], what: str) -> bytes:
    try:
        return json.dumps(obj, separators=(",", ":"), allow_nan=False, ensure_ascii=False).encode()
    except ValueError as exc:
        raise EpisodeFileError(f"cannot write {what}: {exc} (NaN or infinity)") from None


def _events(episode: Episode) -> list[tuple[int, int, int, bytes]]:
    """JSON messages as (log_time_ns, channel_id, sequence, data), in write order."""
    try:
        return _event_records(episode)
    except ValueError as exc:  # a time that is NaN or infinite
        raise EpisodeFileError(f"cannot write the episode's events: {exc}") from None


def _event_records(episode: Episode) -> list[tuple[int, int, int, bytes]]:
    ch = {topic: i + 1 for i, topic in enumerate(TOPICS)}
    out: list[tuple[int, int, int, bytes]] = []
    for i, s in enumerate(episode.plan):
        t0, t1 = _ns(s.t_start), _ns(s.t_stop)
        payload = {
            "name": s.name,
            "parameters": list(s.parameters),
            "t_start_ns": t0,
            "t_stop_ns": t1,
            "outcome": s.outcome,
        }
        out.append((t1, ch[TOPIC_PLAN], i, _json_bytes(payload, f"plan step {i} ({s.name})")))
    for i, o in enumerate(episode.objects):
        t = _ns(o.t)
        x, y, z = (float(v) for v in o.position)
        payload = {
            "t_ns": t,
            "name": o.name,
            "position": {"x": x, "y": y, "z": z},
            "facility": o.facility,
            "characteristic": o.characteristic,
            "held_by": o.held_by,
            "kind": o.kind,
        }
        out.append((t, ch[TOPIC_OBJECTS], i, _json_bytes(payload, f"object state {i} ({o.name})")))
    for i, c in enumerate(episode.causal):
        t = _ns(c.t)
        payload = {"t_ns": t, "event": c.event, "causes": list(c.causes)}
        out.append((t, ch[TOPIC_CAUSAL], i, _json_bytes(payload, f"causal event {i} ({c.event})")))
    for i, b in enumerate(episode.base_targets):
        t = _ns(b.t)
        payload = {"t_ns": t, "x": float(b.x), "y": float(b.y), "theta": float(b.theta)}
        out.append((t, ch[TOPIC_BASE_TARGET], i, _json_bytes(payload, f"base target {i}")))
    out.sort(key=lambda e: (e[0], e[1], e[2]))
    return out


def _check_writable(episode: Episode, ns: np.ndarray) -> None:
    if episode.n_samples == 0:
        raise EpisodeFileError("cannot write an episode without samples")
    if not np.all(np.isfinite(episode.t)):
        raise EpisodeFileError("cannot write an episode whose sample times are not finite")
    if episode.n_samples > 1 and not np.all(np.diff(ns) > 0):
        i = int(np.flatnonzero(np.diff(ns) <= 0)[0]) + 1
        raise EpisodeFileError(f"cannot write: sample times must increase (sample {i} does not)")
    if not np.all(np.isfinite(episode.joint_positions)):
        raise EpisodeFileError("cannot write: joint positions contain NaN or infinity")
    if not np.all(np.isfinite(episode.base_poses)):
        raise EpisodeFileError("cannot write: base poses contain NaN or infinity")
    if len(set(episode.joint_names)) != len(episode.joint_names):
        raise EpisodeFileError("cannot write: joint names repeat")


def _meta_record(
    meta: EpisodeMeta, base_frame: str, yaw_mode: dict[str, str], warnings: tuple[str, ...] = ()
) -> dict[str, str]:
    extra = {"warnings": json.dumps(list(warnings))} if warnings else {}
    return {
        "format_version": FORMAT_VERSION,
        "episode_id": meta.episode_id,
        "robot": meta.robot,
        "map": meta.map,
        "scene": meta.scene,
        "task": meta.task,
        "start_time_ns": str(_ns(meta.start_time)),
        "timezone": meta.timezone,
        "source": meta.source,
        "base_frame": base_frame,
        **yaw_mode,
        **extra,
    }


def write_episode(episode: Episode, path: str | Path) -> None:
    """Write ``episode`` as one MCAP file (the layout: :mod:`review_app.episode.mcap`).

    The file is written beside ``path`` and renamed into place when complete.

    Raises:
        EpisodeFileError: the episode cannot be stored (no samples, NaN, times
            not increasing, repeated joint names).
    """
    path = Path(path)
    ns = seconds_to_ns(episode.t)
    _check_writable(episode, ns)
    base_frame = _base_frame_for(episode.meta.robot)
    part = path.with_name(path.name + ".part")
    try:
        with part.open("wb") as f:
            _write(f, episode, ns, base_frame)
        os.replace(part, path)
    except OSError as exc:
        part.unlink(missing_ok=True)
        raise EpisodeFileError(f"cannot write {path}: {exc.strerror or exc}") from None
    except BaseException:
        part.unlink(missing_ok=True)
        raise


def _compressor() -> tuple[str, Callable[[bytes], bytes]]:
    try:
        import zstandard
    except ImportError:  # pragma: no cover - zstandard is a dependency
        return "", bytes
    return "zstd", zstandard.ZstdCompressor(level=1).compress


def _write(f: Any, episode: Episode, ns: np.ndarray, base_frame: str) -> None:
    n = episode.n_samples
    js = _joint_state_layout(tuple(episode.joint_names))
    tf = _tf_layout(MAP_FRAME, base_frame)
    ch_js, ch_tf = 1, 2
    compression, compress = _compressor()

    # One record pair (joint state, transform) per sample, built in bulk.
    rec_js = _MSG_HEAD_SIZE + js.size
    rec_tf = _MSG_HEAD_SIZE + tf.size
    pair = rec_js + rec_tf
    row = np.zeros(pair, dtype=np.uint8)
    row[:rec_js] = np.frombuffer(_message_record(ch_js, 0, 0, js.template), dtype=np.uint8)
    row[rec_js:] = np.frombuffer(_message_record(ch_tf, 0, 0, tf.template), dtype=np.uint8)

    steps = _wrap_steps(_yaw_steps(episode.base_poses[:, 2]))
    half_yaw = steps.astype(np.float64) * (YAW_STEP_RAD / 2.0)
    quat_z = np.sin(half_yaw)
    quat_w = np.cos(half_yaw)
    sec = np.floor_divide(ns, _NS)
    nanosec = ns - sec * _NS
    if np.any(sec > 2**31 - 1) or np.any(sec < -(2**31)):
        raise EpisodeFileError("cannot write: sample times do not fit a ROS 2 stamp (int32 seconds)")

    events = _events(episode)
    event_ns = np.array([e[0] for e in events], dtype=np.int64)
    if ns[0] < 0 or (events and int(event_ns.min()) < 0):
        raise EpisodeFileError("cannot write times before 1970: MCAP log times are unsigned nanoseconds")
    # An event goes before the first sample whose time is later than its own.
    event_slot = np.searchsorted(ns, event_ns, side="right")

    pos = 0

    def put(data: bytes) -> None:
        nonlocal pos
        f.write(data)
        pos += len(data)

    schemas = [
        (1, "sensor_msgs/msg/JointState", "ros2msg", JOINT_STATE_MSGDEF.encode()),
        (2, "tf2_msgs/msg/TFMessage", "ros2msg", TF_MESSAGE_MSGDEF.encode()),
    ]
    for topic in TOPICS[2:]:
        name, schema = JSON_SCHEMAS[topic]
        schemas.append((len(schemas) + 1, name, "jsonschema", json.dumps(schema, indent=1).encode()))
    channels: list[tuple[int, int, str, str, dict[str, str]]] = [
        (i + 1, i + 1, topic, "cdr" if i < 2 else "json", {}) for i, topic in enumerate(TOPICS)
    ]
    schema_records = [
        _record(_OP_SCHEMA, _U16.pack(sid) + _pack_string(name) + _pack_string(enc) + _U32.pack(len(d)) + d)
        for sid, name, enc, d in schemas
    ]
    channel_records = [
        _record(
            _OP_CHANNEL,
            _U16.pack(cid) + _U16.pack(sid) + _pack_string(topic) + _pack_string(enc) + _pack_map(md),
        )
        for cid, sid, topic, enc, md in channels
    ]

    put(_MAGIC)
    put(_record(_OP_HEADER, _pack_string(PROFILE) + _pack_string(_LIBRARY)))
    for r in schema_records + channel_records:
        put(r)
    metadata_offset = pos
    metadata_record = _record(
        _OP_METADATA,
        _pack_string(METADATA_NAME)
        + _pack_map(
            _meta_record(episode.meta, base_frame, _yaw_mode(episode.base_poses[:, 2]), episode.warnings)
        ),
    )
    put(metadata_record)

    per_chunk = max(1, _CHUNK_BYTES // pair)
    chunk_indexes: list[bytes] = []
    counts = dict.fromkeys(range(1, len(TOPICS) + 1), 0)
    counts[ch_js] = counts[ch_tf] = n
    for e in events:
        counts[e[1]] += 1
    t_all = [int(ns[0]), int(ns[-1])] + ([int(event_ns.min()), int(event_ns.max())] if events else [])
    n_chunks = 0
    e_next = 0
    for i0 in range(0, n, per_chunk):
        i1 = min(n, i0 + per_chunk)
        k = i1 - i0
        block = np.repeat(row[None, :], k, axis=0)
        seq = (np.arange(i0, i1, dtype=np.int64) & 0xFFFFFFFF).astype("<u4").view(np.uint8).reshape(k, 4)
        stamp = ns[i0:i1].astype("<u8").view(np.uint8).reshape(k, 8)
        stamp_cdr = np.empty((k, 8), dtype=np.uint8)
        stamp_cdr[:, :4] = sec[i0:i1].astype("<i4").view(np.uint8).reshape(k, 4)
        stamp_cdr[:, 4:] = nanosec[i0:i1].astype("<u4").view(np.uint8).reshape(k, 4)
        for base in (0, rec_js):
            block[:, base + 11 : base + 15] = seq
            block[:, base + 15 : base + 23] = stamp
            block[:, base + 23 : base + 31] = stamp
        block[:, _MSG_HEAD_SIZE + 4 : _MSG_HEAD_SIZE + 12] = stamp_cdr
        jpos = np.ascontiguousarray(episode.joint_positions[i0:i1], dtype="<f8").view(np.uint8)
        off = _MSG_HEAD_SIZE + js.position_offset
        block[:, off : off + jpos.shape[1]] = jpos
        t0 = rec_js + _MSG_HEAD_SIZE
        block[:, t0 + 8 : t0 + 16] = stamp_cdr
        xf = np.zeros((k, 7), dtype="<f8")
        xf[:, 0] = episode.base_poses[i0:i1, 0]
        xf[:, 1] = episode.base_poses[i0:i1, 1]
        xf[:, 5] = quat_z[i0:i1]
        xf[:, 6] = quat_w[i0:i1]
        off = t0 + tf.transform_offset
        block[:, off : off + 56] = xf.view(np.uint8)

        # Interleave this chunk's events, keeping the byte offset of every message.
        last = i1 == n
        e_stop = len(events) if last else int(np.searchsorted(event_slot, i1, side="left"))
        pieces: list[bytes] = []
        index_js = np.arange(k, dtype=np.int64) * pair
        event_index: dict[int, list[tuple[int, int]]] = {}
        size = 0
        cursor = 0  # samples of the block emitted so far
        shift = np.zeros(k, dtype=np.int64)
        for ei in range(e_next, e_stop):
            slot = int(event_slot[ei]) - i0
            slot = max(slot, 0)
            if slot > cursor:
                pieces.append(block[cursor:slot].tobytes())
                size += (slot - cursor) * pair
                cursor = slot
            log_time, cid, sequence, data = events[ei]
            rec = _message_record(cid, sequence, log_time, data)
            event_index.setdefault(cid, []).append((log_time, size))
            pieces.append(rec)
            size += len(rec)
            if cursor < k:
                shift[cursor:] += len(rec)
        if cursor < k:
            pieces.append(block[cursor:].tobytes())
            size += (k - cursor) * pair
        e_next = e_stop
        chunk_data = b"".join(pieces)
        offsets_js = index_js + shift

        chunk_ns = ns[i0:i1]
        ev_times = [t for v in event_index.values() for t, _ in v]
        start = min([int(chunk_ns[0])] + ev_times)
        end = max([int(chunk_ns[-1])] + ev_times)
        compressed = compress(chunk_data)
        chunk_start = pos
        put(
            _REC_HEAD.pack(_OP_CHUNK, 8 + 8 + 8 + 4 + 4 + len(compression) + 8 + len(compressed))
            + struct.pack("<QQQI", start, end, len(chunk_data), zlib.crc32(chunk_data))
            + _pack_string(compression)
            + _U64.pack(len(compressed))
        )
        put(compressed)
        chunk_length = pos - chunk_start
        index_start = pos
        index_offsets: dict[int, int] = {}
        entries = {
            ch_js: np.stack([chunk_ns, offsets_js], axis=1),
            ch_tf: np.stack([chunk_ns, offsets_js + rec_js], axis=1),
        }
        for cid, lst in event_index.items():
            entries[cid] = np.array(lst, dtype=np.int64)
        for cid in sorted(entries):
            arr = entries[cid]
            if cid > ch_tf:  # events: sort by log time, stable
                arr = arr[np.argsort(arr[:, 0], kind="stable")]
            body = arr.astype("<u8").tobytes()
            index_offsets[cid] = pos
            put(
                _REC_HEAD.pack(_OP_MESSAGE_INDEX, 2 + 4 + len(body))
                + _U16.pack(cid)
                + _U32.pack(len(body))
                + body
            )
        offsets_body = b"".join(_U16.pack(c) + _U64.pack(o) for c, o in index_offsets.items())
        chunk_indexes.append(
            _record(
                _OP_CHUNK_INDEX,
                struct.pack("<QQQQ", start, end, chunk_start, chunk_length)
                + _U32.pack(len(offsets_body))
                + offsets_body
                + _U64.pack(pos - index_start)
                + _pack_string(compression)
                + struct.pack("<QQ", len(compressed), len(chunk_data)),
            )
        )
        n_chunks += 1

    put(_record(_OP_DATA_END, _U32.pack(0)))
    summary_start = pos
    groups: list[tuple[int, list[bytes]]] = [
        (_OP_SCHEMA, schema_records),
        (_OP_CHANNEL, channel_records),
    ]
    counts_body = b"".join(_U16.pack(c) + _U64.pack(v) for c, v in counts.items())
    statistics = _record(
        _OP_STATISTICS,
        struct.pack("<QHIIII", sum(counts.values()), len(schemas), len(channels), 0, 1, n_chunks)
        + struct.pack("<QQ", min(t_all), max(t_all))
        + _U32.pack(len(counts_body))
        + counts_body,
    )
    groups.append((_OP_STATISTICS, [statistics]))
    groups.append((_OP_CHUNK_INDEX, chunk_indexes))
    groups.append(
        (
            _OP_METADATA_INDEX,
            [
                _record(
                    _OP_METADATA_INDEX,
                    struct.pack("<QQ", metadata_offset, len(metadata_record)) + _pack_string(METADATA_NAME),
                )
            ],
        )
    )
    summary = bytearray()
    offsets = []
    for opcode, records in groups:
        start = summary_start + len(summary)
        for r in records:
            summary += r
        offsets.append(
            _record(
                _OP_SUMMARY_OFFSET, struct.pack("<BQQ", opcode, start, summary_start + len(summary) - start)
            )
        )
    summary_offset_start = summary_start + len(summary)
    for r in offsets:
        summary += r
    footer_head = _REC_HEAD.pack(_OP_FOOTER, 20) + struct.pack("<QQ", summary_start, summary_offset_start)
    crc = zlib.crc32(footer_head, zlib.crc32(bytes(summary)))
    put(bytes(summary))
    put(footer_head + _U32.pack(crc))
    put(_MAGIC)
