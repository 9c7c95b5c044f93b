"""Walking an episode file record by record, front to back, into a :class:`_Scan` (no index needed).

Joint states and transforms in our own CDR layout are learned from a
channel's first message and decoded in bulk with numpy (:class:`_Batch`,
:meth:`_FileWalker._run`); other layouts fall back to a per-message decoder
(the standard ``mcap_ros2`` one when the schema is not the standard
definition). A cut-off end is noted in :attr:`_Scan.truncation` and what
decodes of it is kept (:mod:`.recovery`).
"""

from __future__ import annotations

import contextlib
import io
import struct
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from review_app.errors import EpisodeFileError

from .codec import (
    _decode_joint_state,
    _decode_tf,
    _is_standard,
    _joint_state_layout,
    _joint_state_shape,
    _tf_layout,
)
from .format import (
    _MAGIC,
    _MSG_HEAD_SIZE,
    _NS,
    _OP_CHANNEL,
    _OP_CHUNK,
    _OP_DATA_END,
    _OP_FOOTER,
    _OP_HEADER,
    _OP_MESSAGE,
    _OP_METADATA,
    _OP_SCHEMA,
    _REC_HEAD,
    _STD_JOINT_STATE,
    _STD_TF,
    _U16,
    _U32,
    _U64,
    DEFAULT_BASE_FRAME,
    JSON_SCHEMAS,
    MAP_FRAME,
    METADATA_NAME,
    TOPIC_JOINT_STATES,
    TOPIC_TF,
)
from .records import _Channel, _read_map, _read_string, _Schema
from .recovery import _chunk_start

__all__: list[str] = []


@dataclass
class _FastLayout:
    """A layout learned from a channel's first message; later ones are decoded in bulk."""

    kind: str  # "js" or "tf"
    record_length: int  # the MCAP message record's length field
    template: np.ndarray
    #: (start, stop) byte ranges of the payload that must equal the template
    fixed: tuple[tuple[int, int], ...]
    value_offset: int
    names: tuple[str, ...] = ()


@dataclass
class _Scan:
    """Everything collected while walking one file."""

    name: str
    base_frame: str | None
    profile: str = ""
    library: str = ""
    schemas: dict[int, _Schema] = field(default_factory=dict)
    channels: dict[int, _Channel] = field(default_factory=dict)
    counts: dict[int, int] = field(default_factory=dict)
    meta: dict[str, str] | None = None
    kinds: dict[int, str] = field(default_factory=dict)
    fast: dict[int, _FastLayout] = field(default_factory=dict)
    fast_length: dict[int, int] = field(default_factory=dict)
    std_decoders: dict[int, Callable[[bytes], Any] | None] = field(default_factory=dict)
    js_blocks: list[tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray]] = field(default_factory=list)
    tf_blocks: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=list)
    tf_pairs: dict[tuple[str, str], int] = field(default_factory=dict)
    json_msgs: dict[str, list[tuple[int, int, int, bytes]]] = field(default_factory=dict)
    truncation: str | None = None
    data_end: bool = False
    footer: bool = False
    unit: int = 0  # counts chunks (and top-level messages) for ordering keys
    #: the base frame in use: the file's metadata, else the robot's, else base_footprint
    frame: str | None = None


_KEY_SHIFT = 36


class _Batch:
    """Fast-layout messages of one chunk waiting for bulk decoding, in file order."""

    def __init__(self, data: bytes, arr: np.ndarray) -> None:
        self.data = data
        self.arr = arr
        self._singles: dict[int, list[int]] = {}
        self._pieces: list[tuple[int, np.ndarray, np.ndarray]] = []

    def single(self, ch: int, offset: int) -> None:
        lst = self._singles.get(ch)
        if lst is None:
            lst = self._singles[ch] = []
        lst.append(offset)

    def _close(self, ch: int) -> None:
        offsets = self._singles.pop(ch, None)
        if not offsets:
            return
        (length,) = _U64.unpack_from(self.data, offsets[0] + 1)
        size = 9 + length
        view = memoryview(self.data)
        joined = b"".join([view[o : o + size] for o in offsets])
        rows = np.frombuffer(joined, dtype=np.uint8).reshape(-1, size)
        self._pieces.append((ch, rows, np.asarray(offsets, dtype=np.int64)))

    def run(self, ch: int, rows: np.ndarray, offsets: np.ndarray) -> None:
        self._close(ch)
        self._pieces.append((ch, rows, offsets))

    def take(self) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """Rows and offsets per channel, in file order (pieces of one channel joined)."""
        for ch in list(self._singles):
            self._close(ch)
        grouped: dict[int, list[tuple[np.ndarray, np.ndarray]]] = {}
        for ch, rows, offsets in self._pieces:
            grouped.setdefault(ch, []).append((rows, offsets))
        self._pieces = []
        out = []
        for ch, parts in grouped.items():
            if len(parts) == 1:
                out.append((ch, parts[0][0], parts[0][1]))
            else:
                out.append((ch, np.concatenate([r for r, _ in parts]), np.concatenate([o for _, o in parts])))
        return out


class _FileWalker:
    """Walks an MCAP file record by record, front to back (no index needed)."""

    def __init__(self, buf: Any, scan: _Scan) -> None:
        self.buf = buf
        self.s = scan
        self._zstd: Any = None
        self._batch: _Batch | None = None
        self._run_hint = 16

    # ----------------------------------------------------------- top level
    def walk(self) -> None:
        buf, s = self.buf, self.s
        n = len(buf)
        pos = len(_MAGIC)
        while True:
            if pos == n:
                s.truncation = (
                    "it ends without a footer" if not s.data_end else "its summary section is cut off"
                )
                return
            if pos + 9 > n:
                s.truncation = f"its last record is cut off ({n - pos} of at least 9 bytes)"
                return
            op, length = _REC_HEAD.unpack_from(buf, pos)
            body = pos + 9
            end = body + length
            if end > n:
                what = "chunk" if op == _OP_CHUNK else "record"
                s.truncation = f"its last {what} is cut off ({n - pos:,} of {9 + length:,} bytes)"
                if op == _OP_CHUNK:
                    data = _chunk_start(buf, body, n)
                    if data is not None:
                        self._records(data, partial=True)
                return
            try:
                self._top_record(op, pos, body, end)
            except (struct.error, ValueError, UnicodeDecodeError, KeyError, IndexError) as exc:
                raise EpisodeFileError(f"{s.name}: corrupt MCAP record at byte {pos:,}: {exc}") from None
            if op == _OP_FOOTER:
                s.footer = True
                if bytes(buf[end : end + len(_MAGIC)]) != _MAGIC:
                    s.truncation = "its closing magic bytes are missing"
                return
            pos = end

    def _top_record(self, op: int, pos: int, body: int, end: int) -> None:
        buf, s = self.buf, self.s
        if op == _OP_CHUNK:
            start, stop, size, crc = struct.unpack_from("<QQQI", buf, body)
            p = body + 28
            (clen,) = _U32.unpack_from(buf, p)
            compression = bytes(buf[p + 4 : p + 4 + clen]).decode()
            p += 4 + clen
            (dlen,) = _U64.unpack_from(buf, p)
            p += 8
            if p + dlen > end:
                raise ValueError("chunk data runs past its record")
            data = self._decompress(compression, buf[p : p + dlen], size, pos)
            if crc and zlib.crc32(data) != crc:
                raise EpisodeFileError(f"{s.name}: chunk at byte {pos:,} is corrupt (CRC mismatch)")
            self._records(data, partial=False)
        elif op == _OP_MESSAGE:
            self._records(bytes(buf[pos:end]), partial=False)
        elif op in (_OP_SCHEMA, _OP_CHANNEL):
            self._definition(op, buf, body)
        elif op == _OP_METADATA:
            name, p = _read_string(buf, body)
            items, _ = _read_map(buf, p)
            if name == METADATA_NAME:
                s.meta = items
        elif op == _OP_HEADER:
            s.profile, p = _read_string(buf, body)
            s.library, _ = _read_string(buf, p)
        elif op == _OP_DATA_END:
            s.data_end = True

    def _decompress(self, compression: str, raw: Any, size: int, pos: int) -> bytes:
        if compression == "":
            return bytes(raw)
        if compression == "zstd":
            import zstandard

            if self._zstd is None:
                self._zstd = zstandard.ZstdDecompressor()
            try:
                return bytes(self._zstd.decompress(raw, max_output_size=size))
            except zstandard.ZstdError as exc:
                raise EpisodeFileError(
                    f"{self.s.name}: chunk at byte {pos:,} does not decompress: {exc}"
                ) from None
        if compression == "lz4":
            import lz4.frame

            try:
                return bytes(lz4.frame.decompress(bytes(raw)))
            except RuntimeError as exc:
                raise EpisodeFileError(
                    f"{self.s.name}: chunk at byte {pos:,} does not decompress: {exc}"
                ) from None
        raise EpisodeFileError(
            f"{self.s.name}: chunk at byte {pos:,} uses unknown compression {compression!r}"
        )

    def _definition(self, op: int, data: Any, p: int) -> None:
        s = self.s
        if op == _OP_SCHEMA:
            (sid,) = _U16.unpack_from(data, p)
            name, p = _read_string(data, p + 2)
            encoding, p = _read_string(data, p)
            (dlen,) = _U32.unpack_from(data, p)
            s.schemas.setdefault(sid, _Schema(sid, name, encoding, bytes(data[p + 4 : p + 4 + dlen])))
            return
        cid, sid = struct.unpack_from("<HH", data, p)
        topic, p = _read_string(data, p + 4)
        encoding, p = _read_string(data, p)
        if cid in s.channels:
            return
        s.channels[cid] = _Channel(cid, topic, encoding, sid)
        s.counts.setdefault(cid, 0)
        s.kinds[cid] = self._kind(s.channels[cid])

    def _kind(self, ch: _Channel) -> str:
        s = self.s
        schema = s.schemas.get(ch.schema_id)
        schema_name = schema.name if schema else ""
        if ch.topic in (TOPIC_JOINT_STATES, TOPIC_TF):
            want = (
                "sensor_msgs/msg/JointState" if ch.topic == TOPIC_JOINT_STATES else "tf2_msgs/msg/TFMessage"
            )
            if (
                ch.message_encoding != "cdr"
                or schema is None
                or schema_name.replace("/msg/", "/") != want.replace("/msg/", "/")
            ):
                raise EpisodeFileError(
                    f"{s.name}: channel {ch.topic} must carry {want} as CDR, "
                    f"it has {schema_name or 'no schema'} as {ch.message_encoding or 'no encoding'}"
                )
            return "js" if ch.topic == TOPIC_JOINT_STATES else "tf"
        if ch.topic in JSON_SCHEMAS:
            if ch.message_encoding != "json":
                raise EpisodeFileError(
                    f"{s.name}: channel {ch.topic} must be JSON, it is {ch.message_encoding!r}"
                )
            return "json"
        return "other"

    # --------------------------------------------------------- in a chunk
    def _records(self, data: bytes, *, partial: bool) -> None:
        s = self.s
        s.unit += 1
        unit_key = s.unit << _KEY_SHIFT
        unpack = _REC_HEAD.unpack_from
        u16 = _U16.unpack_from
        fast_length = s.fast_length
        arr = np.frombuffer(data, dtype=np.uint8)
        batch = self._batch = _Batch(data, arr)
        cooldown = 0
        p = 0
        m = len(data)
        try:
            while p < m:
                if p + 9 > m:
                    raise ValueError(f"record header at {p:,} runs past the end")
                op, length = unpack(data, p)
                e = p + 9 + length
                if e > m:
                    raise ValueError(f"record at {p:,} runs past the end")
                if op == _OP_MESSAGE:
                    (ch,) = u16(data, p + 9)
                    if fast_length.get(ch) == length:
                        if cooldown <= 0:
                            run = self._run(arr, p, e, ch, length)
                            if run:
                                p = run
                                continue
                            cooldown = 16
                        cooldown -= 1
                        batch.single(ch, p)
                    else:
                        if s.kinds.get(ch) in ("js", "tf"):
                            self._flush(batch, unit_key)  # keep joint states and transforms in file order
                        self._message(ch, data, p, e, unit_key + p)
                elif op in (_OP_SCHEMA, _OP_CHANNEL):
                    self._definition(op, data, p + 9)
                p = e
        except (struct.error, ValueError, UnicodeDecodeError) as exc:
            if not partial:
                raise EpisodeFileError(f"{s.name}: corrupt record inside a chunk: {exc}") from None
        self._flush(batch, unit_key)
        self._batch = None

    def _run(self, arr: np.ndarray, p: int, e: int, ch: int, length: int) -> int:
        """Take a periodic run of fast messages starting at ``p`` in one numpy step.

        Our writer emits (joint state, transform) pairs of constant size; every
        record of a run is checked (opcode, length, channel), so a run is only
        taken where walking record by record would find exactly the same.
        Returns the offset after the run, or 0 when there is none.
        """
        s = self.s
        m = arr.shape[0]
        if e + 11 > m:
            return 0
        assert self._batch is not None
        data = self._batch.data
        (length2,) = _U64.unpack_from(data, e + 1)
        (ch2,) = _U16.unpack_from(data, e + 9)
        if arr[e] != _OP_MESSAGE or s.fast_length.get(ch2) != length2:
            return 0
        first = e - p
        single = ch2 == ch  # one channel only: the period is one record
        period = first if single else first + 9 + length2
        count = (m - p) // period
        if count < 4:
            return 0
        head0 = arr[p : p + 11]
        head1 = arr[p + first : p + first + 11]
        done = 0
        step = self._run_hint
        while done < count:
            k = min(step, count - done)
            rows = arr[p + done * period : p + (done + k) * period].reshape(k, period)
            ok = (rows[:, :11] == head0).all(axis=1)
            if not single:
                ok &= (rows[:, first : first + 11] == head1).all(axis=1)
            if ok.all():
                done += k
                step *= 4
                continue
            done += int(np.argmin(ok))
            break
        # Runs between events tend to repeat their length: start there next time.
        self._run_hint = max(16, done + 1)
        if done < 4:
            return 0
        rows = arr[p : p + done * period].reshape(done, period)
        offsets = p + np.arange(done, dtype=np.int64) * period
        batch = self._batch
        assert batch is not None
        if single:
            batch.run(ch, rows, offsets)
        else:
            batch.run(ch, rows[:, :first], offsets)
            batch.run(ch2, rows[:, first:], offsets + first)
        return p + done * period

    def _flush(self, batch: _Batch, unit_key: int) -> None:
        s = self.s
        for ch, rows, offsets in batch.take():
            layout = s.fast[ch]
            payload = rows[:, _MSG_HEAD_SIZE:]
            ok = np.ones(len(offsets), dtype=bool)
            tmpl = layout.template
            for a, b in layout.fixed:
                if b > a:
                    ok &= (payload[:, a:b] == tmpl[a:b]).all(axis=1)
            keys = unit_key + offsets
            s.counts[ch] += len(offsets)
            if not ok.all():
                size = rows.shape[1]
                for i in np.flatnonzero(~ok):
                    o = int(offsets[i])
                    s.counts[ch] -= 1
                    self._message(ch, batch.data, o, o + size, int(keys[i]))
                payload, keys = payload[ok], keys[ok]
                if not len(keys):
                    continue
            if layout.kind == "js":
                stamp = np.ascontiguousarray(payload[:, 4:12]).view("<u4")
                stamps = stamp[:, 0].view("<i4").astype(np.int64) * _NS + stamp[:, 1].astype(np.int64)
                j = len(layout.names)
                a = layout.value_offset
                positions = (
                    np.ascontiguousarray(payload[:, a : a + 8 * j]).view("<f8").astype(np.float64, copy=False)
                )
                s.js_blocks.append((keys, stamps, layout.names, positions.reshape(-1, j)))
            else:
                stamp = np.ascontiguousarray(payload[:, 8:16]).view("<u4")
                stamps = stamp[:, 0].view("<i4").astype(np.int64) * _NS + stamp[:, 1].astype(np.int64)
                a = layout.value_offset
                xf = np.ascontiguousarray(payload[:, a : a + 56]).view("<f8").astype(np.float64, copy=False)
                s.tf_blocks.append((keys, stamps, xf.reshape(-1, 7)))
                pair = (MAP_FRAME, self._base_frame())
                s.tf_pairs[pair] = s.tf_pairs.get(pair, 0) + len(keys)

    def _base_frame(self) -> str:
        s = self.s
        if s.frame is None:
            s.frame = (s.meta or {}).get("base_frame") or s.base_frame or DEFAULT_BASE_FRAME
        return s.frame

    def _message(self, ch: int, data: bytes, p: int, e: int, key: int) -> None:
        """Decode one message record the slow way (and learn its layout)."""
        s = self.s
        channel = s.channels.get(ch)
        if channel is None:
            return  # a message before its channel: not valid MCAP, nothing to attach it to
        s.counts[ch] += 1
        kind = s.kinds[ch]
        if kind == "other":
            return
        payload = bytes(data[p + _MSG_HEAD_SIZE : e])
        if kind == "json":
            (seq,) = _U32.unpack_from(data, p + 11)
            (log_time,) = _U64.unpack_from(data, p + 15)
            s.json_msgs.setdefault(channel.topic, []).append((seq, log_time, key, payload))
            return
        try:
            if kind == "js":
                stamp, names, positions = self._joint_state(ch, payload)
                s.js_blocks.append(
                    (np.array([key]), np.array([stamp], dtype=np.int64), names, positions.reshape(1, -1))
                )
                if ch not in s.fast and payload[1] == 1 and names:
                    frame_id, n_velocity, n_effort = _joint_state_shape(payload)
                    lay = _joint_state_layout(names, frame_id, n_velocity=n_velocity, n_effort=n_effort)
                    self._learn(ch, "js", payload, lay.template, lay.position_offset, lay.free, names)
            else:
                for stamp, parent, child, values in self._transforms(ch, payload):
                    s.tf_pairs[(parent, child)] = s.tf_pairs.get((parent, child), 0) + 1
                    if parent.lstrip("/") == MAP_FRAME and child.lstrip("/") == self._base_frame():
                        s.tf_blocks.append(
                            (np.array([key]), np.array([stamp], dtype=np.int64), values.reshape(1, 7))
                        )
                        if ch not in s.fast and payload[1] == 1:
                            tf_lay = _tf_layout(parent, child)
                            to = tf_lay.transform_offset
                            self._learn(ch, "tf", payload, tf_lay.template, to, ((8, 16), (to, to + 56)), ())
        except (ValueError, struct.error, UnicodeDecodeError, IndexError, AttributeError, TypeError) as exc:
            raise EpisodeFileError(f"{s.name}: cannot decode a {channel.topic} message: {exc}") from None

    def _learn(
        self,
        ch: int,
        kind: str,
        payload: bytes,
        template: bytes,
        offset: int,
        free: tuple[tuple[int, int], ...],
        names: tuple[str, ...],
    ) -> None:
        s = self.s
        if s.std_decoders.get(ch) is not None or len(payload) != len(template):
            return
        fixed_list = []
        start = 0
        for a, b in sorted(free):
            fixed_list.append((start, a))
            start = b
        fixed_list.append((start, len(template)))
        fixed = tuple((a, b) for a, b in fixed_list if b > a)
        tmpl = np.frombuffer(template, dtype=np.uint8)
        got = np.frombuffer(payload, dtype=np.uint8)
        if all(np.array_equal(got[a:b], tmpl[a:b]) for a, b in fixed):
            s.fast[ch] = _FastLayout(kind, len(payload) + 22, tmpl, fixed, offset, names)
            s.fast_length[ch] = len(payload) + 22

    def _std_decoder(self, ch: int, expected: list[tuple[str, str]]) -> Callable[[bytes], Any] | None:
        s = self.s
        if ch not in s.std_decoders:
            schema = s.schemas[s.channels[ch].schema_id]
            decoder: Callable[[bytes], Any] | None = None
            if not _is_standard(schema, expected):
                from mcap.records import Schema
                from mcap_ros2.decoder import DecoderFactory

                schema_record = Schema(
                    id=schema.id, name=schema.name, encoding=schema.encoding, data=schema.data
                )
                try:
                    with contextlib.redirect_stderr(io.StringIO()):  # its parser prints before raising
                        decoder = DecoderFactory().decoder_for("cdr", schema_record)
                except Exception as exc:  # any schema parse failure is the file's problem
                    raise EpisodeFileError(
                        f"{s.name}: cannot parse the schema {schema.name}: {exc}"
                    ) from None
                if decoder is None:
                    raise EpisodeFileError(
                        f"{s.name}: no decoder for schema {schema.name} ({schema.encoding})"
                    )
            s.std_decoders[ch] = decoder
        return s.std_decoders[ch]

    def _joint_state(self, ch: int, payload: bytes) -> tuple[int, tuple[str, ...], np.ndarray]:
        decoder = self._std_decoder(ch, _STD_JOINT_STATE)
        if decoder is None:
            return _decode_joint_state(payload)
        msg = decoder(payload)
        names = tuple(msg.name)
        positions = np.asarray(msg.position, dtype=np.float64)
        if positions.shape[0] != len(names):
            raise ValueError(f"{len(names)} names but {positions.shape[0]} positions")
        return msg.header.stamp.sec * _NS + msg.header.stamp.nanosec, names, positions

    def _transforms(self, ch: int, payload: bytes) -> list[tuple[int, str, str, np.ndarray]]:
        decoder = self._std_decoder(ch, _STD_TF)
        if decoder is None:
            return _decode_tf(payload)
        out = []
        for t in decoder(payload).transforms:
            tr, rot = t.transform.translation, t.transform.rotation
            stamp = t.header.stamp.sec * _NS + t.header.stamp.nanosec
            values = np.array([tr.x, tr.y, tr.z, rot.x, rot.y, rot.z, rot.w], dtype=np.float64)
            out.append((stamp, t.header.frame_id, t.child_frame_id, values))
        return out
