"""The messages of a ROS log, whichever its format: ROS 1 bag, ROS 2 bag (sqlite3 or mcap), plain MCAP.

No ROS installation is needed: ``rosbags`` reads ROS 1 bags and ROS 2 sqlite3
bags; MCAP files are walked record by record. A log cut off by a crash (a ROS
1 bag without index, an MCAP file without footer or with a half-written last
chunk) is read up to its last complete message, with a warning.
"""

from __future__ import annotations

import bz2
import io
import mmap
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from review_app.errors import EpisodeFileError

__all__ = ["detect_format"]


@dataclass
class _Conn:
    key: int
    topic: str
    #: ROS 2 style type name ``pkg/msg/Name``.
    msgtype: str
    msgdef: str
    #: "msg", "idl" or "" (no definition stored)
    defformat: str
    #: "ros1" or "cdr"
    encoding: str
    count: int = 0


def _normalize_type(name: str) -> str:
    parts = name.split("/")
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    return name


def detect_format(source: Path) -> str:
    """``rosbag1``, ``rosbag2-sqlite3``, ``rosbag2-mcap`` or ``mcap`` for a log path."""
    if not source.exists():
        raise EpisodeFileError(f"{source}: no such file or folder")
    if source.is_dir():
        meta = source / "metadata.yaml"
        if meta.is_file():
            text = meta.read_text(errors="replace")
            if "storage_identifier: mcap" in text:
                return "rosbag2-mcap"
            return "rosbag2-sqlite3"
        if list(source.glob("*.db3")):
            return "rosbag2-sqlite3"
        if list(source.glob("*.mcap")):
            return "rosbag2-mcap"
        raise EpisodeFileError(
            f"{source}: a folder without metadata.yaml, .db3 or .mcap files is not a ROS 2 bag"
        )
    with source.open("rb") as f:
        head = f.read(16)
    if head.startswith(b"#ROSBAG V"):
        return "rosbag1"
    if head.startswith(b"\x89MCAP"):
        return "mcap"
    if head.startswith(b"SQLite format 3"):
        return "rosbag2-sqlite3"
    raise EpisodeFileError(
        f"{source}: not a ROS 1 bag, a ROS 2 bag or an MCAP file (it starts with {head[:12]!r})"
    )


class _Source:
    """Messages of a log: ``messages(topics)`` yields (conn, t_ns, raw)."""

    format = ""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.connections: dict[int, _Conn] = {}
        self.warnings: list[str] = []

    def messages(self, topics: set[str]) -> Iterator[tuple[_Conn, int, bytes]]:
        raise NotImplementedError

    def expected_count(self, topics: set[str]) -> int | None:
        return None

    def close(self) -> None:
        """Let go of the file when the import stops before reading it."""
        reader = getattr(self, "_reader", None)
        if reader is not None:
            reader.close()


class _Ros1Source(_Source):
    format = "rosbag1"

    def __init__(self, path: Path) -> None:
        super().__init__(path)
        from rosbags.rosbag1 import Reader, ReaderError

        self._reader: Any = None
        self._cut = False
        try:
            reader = Reader(path)
            reader.open()
        except ReaderError as exc:
            text = str(exc)
            if "version" in text:
                raise EpisodeFileError(
                    f"{path}: {text} Only bag format 2.0 (ROS 1 since 2010) can be read; "
                    "convert older bags with `rosbag fix` on a ROS 1 machine"
                ) from None
            if "encryption" in text:
                raise EpisodeFileError(f"{path}: {text}") from None
            # Unindexed (recording crashed) or index cut off: read the chunks one by one.
            self.warnings.append(
                f"the bag is cut off or was never closed ({text.rstrip('.')}): read it chunk by chunk up to "
                "its last complete message"
            )
            return
        self._reader = reader
        for c in reader.connections:
            self.connections[c.id] = _Conn(c.id, c.topic, c.msgtype, c.msgdef.data, "msg", "ros1", c.msgcount)

    def expected_count(self, topics: set[str]) -> int | None:
        if self._reader is None:
            return None
        return sum(c.count for c in self.connections.values() if c.topic in topics)

    def messages(self, topics: set[str]) -> Iterator[tuple[_Conn, int, bytes]]:
        if self._reader is None:
            yield from self._scan(topics)
            return
        reader = self._reader
        try:
            wanted = [c for c in reader.connections if c.topic in topics]
            if not wanted:
                return
            for c, t_ns, raw in reader.messages(connections=wanted):
                yield self.connections[c.id], t_ns, raw
        finally:
            reader.close()

    # A bag without index: walk its records (format 2.0: header, data; chunks hold
    # connection and message records).
    def _scan(self, topics: set[str]) -> Iterator[tuple[_Conn, int, bytes]]:
        from rosbags.rosbag1.reader import Header, ReaderError, RecordType

        data = _map_file(self.path)
        pos = data.find(b"\n") + 1
        n_chunks = 0
        last_t = 0
        while pos < len(data):
            try:
                header, payload, pos, whole = _read_record(data, pos, Header)
            except _Truncated:
                self._cut = True
                break
            except ReaderError as exc:
                self.warnings.append(f"stopped at byte {pos}: damaged record ({exc})")
                break
            op = header.get_uint8("op")
            if op == RecordType.CHUNK:
                compression = header.get_string("compression")
                inner, complete = _decompress(compression, payload)
                complete = complete and whole
                if inner is None:
                    raise EpisodeFileError(f"{self.path}: chunk compression {compression!r} is not supported")
                n_chunks += 1
                for conn, t_ns, raw in self._chunk_records(inner, Header, topics):
                    last_t = t_ns
                    yield conn, t_ns, raw
                if not complete:
                    self._cut = True
                    break
            elif op == RecordType.CONNECTION:
                self._add_connection(header, payload, Header)
            elif op == RecordType.MSGDATA:
                conn_id = header.get_uint32("conn")
                if conn_id in self.connections:
                    self.connections[conn_id].count += 1
                    if self.connections[conn_id].topic in topics:
                        yield self.connections[conn_id], header.get_time("time"), payload
        recovered = sum(c.count for c in self.connections.values())
        ending = (
            f"the file ends inside a record at byte {len(data)}"
            if pos >= len(data) and self._cut
            else f"stopped at byte {pos} of {len(data)}"
        )
        self.warnings.append(
            f"recovered {recovered} messages from {n_chunks} chunks, the last at {last_t * 1e-9:.3f} s "
            f"({ending}); what was recorded after it is lost"
        )

    def _add_connection(self, header: Any, payload: bytes, header_cls: Any) -> None:
        conn_id = header.get_uint32("conn")
        topic = header.get_string("topic")
        fields = _parse_header_block(payload, header_cls)
        msgtype = _normalize_type(fields.get_string("type"))
        msgdef = fields.get_string("message_definition") if "message_definition" in fields else ""
        if conn_id not in self.connections:
            self.connections[conn_id] = _Conn(
                conn_id, topic, msgtype, msgdef, "msg" if msgdef else "", "ros1", 0
            )

    def _chunk_records(
        self, inner: bytes, header_cls: Any, topics: set[str]
    ) -> Iterator[tuple[_Conn, int, bytes]]:
        from rosbags.rosbag1.reader import ReaderError, RecordType

        pos = 0
        while pos < len(inner):
            try:
                header, payload, pos, _ = _read_record(inner, pos, header_cls)
            except (_Truncated, ReaderError):
                return
            op = header.get_uint8("op")
            if op == RecordType.CONNECTION:
                self._add_connection(header, payload, header_cls)
            elif op == RecordType.MSGDATA:
                conn_id = header.get_uint32("conn")
                conn = self.connections.get(conn_id)
                if conn is None:
                    continue
                conn.count += 1
                if conn.topic in topics:
                    yield conn, header.get_time("time"), payload


def _map_file(path: Path) -> Any:
    """The file's bytes, memory-mapped (a large log is not read into memory)."""
    with path.open("rb") as f:
        if path.stat().st_size == 0:
            return b""
        return mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)


class _Truncated(Exception):
    pass


def _read_record(data: bytes, pos: int, header_cls: Any) -> tuple[Any, bytes, int, bool]:
    """Header, data, next position and whether the record is whole (only a chunk may be cut)."""
    if pos + 4 > len(data):
        raise _Truncated
    (hlen,) = struct.unpack_from("<I", data, pos)
    end = pos + 4 + hlen
    if end + 4 > len(data):
        raise _Truncated
    header = _parse_header_block(data[pos + 4 : end], header_cls)
    (dlen,) = struct.unpack_from("<I", data, end)
    if end + 4 + dlen > len(data):
        if header.get_uint8("op") == 5:  # a chunk cut off: hand back what is there
            return header, data[end + 4 :], len(data), False
        raise _Truncated
    return header, data[end + 4 : end + 4 + dlen], end + 4 + dlen, True


def _parse_header_block(block: bytes, header_cls: Any) -> Any:
    return header_cls.read(io.BytesIO(struct.pack("<I", len(block)) + block))


def _decompress(compression: str, payload: bytes) -> tuple[bytes | None, bool]:
    """Decompress a chunk; a cut-off chunk yields what decodes and ``complete=False``."""
    if compression == "none":
        return payload, True
    if compression == "bz2":
        decomp = bz2.BZ2Decompressor()
        try:
            out = decomp.decompress(payload)
        except OSError:
            return b"", False
        return out, decomp.eof
    if compression == "lz4":
        import lz4.frame

        ldecomp = lz4.frame.LZ4FrameDecompressor()
        try:
            out = ldecomp.decompress(payload)
        except RuntimeError:
            return b"", False
        return out, ldecomp.eof
    return None, False


class _Ros2SqliteSource(_Source):
    format = "rosbag2-sqlite3"

    def __init__(self, path: Path) -> None:
        super().__init__(path)
        from rosbags.rosbag2 import Reader

        try:
            self._reader = Reader(path)
            self._reader.open()
        except Exception as exc:  # rosbags raises several types for a bad bag
            raise EpisodeFileError(f"{path}: cannot read it as a ROS 2 bag ({exc})") from None
        for c in self._reader.connections:
            fmt = {"MSG": "msg", "IDL": "idl"}.get(c.msgdef.format.name, "")
            self.connections[c.id] = _Conn(c.id, c.topic, c.msgtype, c.msgdef.data, fmt, "cdr", c.msgcount)

    def expected_count(self, topics: set[str]) -> int | None:
        return sum(c.count for c in self.connections.values() if c.topic in topics)

    def messages(self, topics: set[str]) -> Iterator[tuple[_Conn, int, bytes]]:
        reader = self._reader
        try:
            wanted = [c for c in reader.connections if c.topic in topics]
            if not wanted:
                return
            try:
                for c, t_ns, raw in reader.messages(connections=wanted):
                    yield self.connections[c.id], t_ns, raw
            except Exception as exc:  # sqlite errors from a damaged database
                self.warnings.append(f"stopped reading: the database is damaged ({exc})")
        finally:
            reader.close()


_MCAP_MAGIC = b"\x89MCAP0\r\n"


class _McapSource(_Source):
    """MCAP files (plain, or the storage of a ROS 2 bag), walked record by record.

    Walking (rather than using the summary) opens a file cut off by a crash:
    a half-written last chunk yields the messages it holds completely.
    """

    def __init__(self, path: Path, *, files: list[Path], fmt: str) -> None:
        super().__init__(path)
        self.format = fmt
        self._files = files
        self._schemas: dict[tuple[int, int], tuple[str, str, str]] = {}

    def messages(self, topics: set[str]) -> Iterator[tuple[_Conn, int, bytes]]:
        for file_index, path in enumerate(self._files):
            data = _map_file(path)
            if data[: len(_MCAP_MAGIC)] != _MCAP_MAGIC:
                raise EpisodeFileError(f"{path}: not an MCAP file (bad magic)")
            state = {"complete": False, "cut": ""}
            for op, body in _mcap_records(data, len(_MCAP_MAGIC), state):
                if op == 0x05:  # Message
                    channel_id, log_time = struct.unpack_from("<H4xQ", body, 0)
                    conn = self.connections.get(file_index * 65536 + channel_id)
                    if conn is None:
                        continue
                    conn.count += 1
                    if conn.topic in topics:
                        yield conn, log_time, bytes(body[22:])
                elif op == 0x03:  # Schema
                    sid = struct.unpack_from("<H", body, 0)[0]
                    name, k = _mcap_str(body, 2)
                    encoding, k = _mcap_str(body, k)
                    (n,) = struct.unpack_from("<I", body, k)
                    self._schemas[(file_index, sid)] = (
                        name,
                        encoding,
                        bytes(body[k + 4 : k + 4 + n]).decode(),
                    )
                elif op == 0x04:  # Channel
                    cid, schema_id = struct.unpack_from("<HH", body, 0)
                    topic, k = _mcap_str(body, 4)
                    encoding, k = _mcap_str(body, k)
                    self._add_channel(file_index, cid, schema_id, topic, encoding)
            if state["cut"]:
                self.warnings.append(
                    f"{path.name} is cut off ({state['cut']}): read up to its last complete message"
                )
            elif not state["complete"]:
                self.warnings.append(
                    f"{path.name} is cut off (no footer): read up to its last complete message"
                )

    def _add_channel(
        self, file_index: int, cid: int, schema_id: int, topic: str, message_encoding: str
    ) -> None:
        name, encoding, text = self._schemas.get((file_index, schema_id), ("", "", ""))
        key = file_index * 65536 + cid
        if key in self.connections:
            return
        msgtype = _normalize_type(name) if name else ""
        defformat = {"ros2msg": "msg", "ros1msg": "msg", "ros2idl": "idl"}.get(encoding, "")
        self.connections[key] = _Conn(key, topic, msgtype, text, defformat, message_encoding, 0)


def _mcap_str(body: memoryview | bytes, k: int) -> tuple[str, int]:
    (n,) = struct.unpack_from("<I", body, k)
    return bytes(body[k + 4 : k + 4 + n]).decode(), k + 4 + n


def _mcap_records(
    data: bytes | memoryview, pos: int, state: dict[str, Any]
) -> Iterator[tuple[int, memoryview]]:
    """(opcode, body) of each complete record from ``pos``; chunks are opened in place."""
    view = memoryview(data)
    end = len(view)
    while pos + 9 <= end:
        op, length = struct.unpack_from("<BQ", view, pos)
        body = view[pos + 9 : pos + 9 + length]
        if pos + 9 + length > end:
            if op == 0x06:  # a chunk cut off: read the records it holds completely
                yield from _chunk_records(body, state, complete=False)
            state["cut"] = state["cut"] or f"the last record ends after byte {end}"
            return
        pos += 9 + length
        if op == 0x06:
            yield from _chunk_records(body, state, complete=True)
        elif op == 0x02:  # Footer
            state["complete"] = True
            return
        else:
            yield op, body
    if pos < end:
        state["cut"] = state["cut"] or f"{end - pos} bytes of a record header at the end"


def _chunk_records(
    body: memoryview, state: dict[str, Any], *, complete: bool
) -> Iterator[tuple[int, memoryview]]:
    if len(body) < 32:
        return
    compression, k = _mcap_str(body, 28)
    if k + 8 > len(body):
        return
    (n,) = struct.unpack_from("<Q", body, k)
    raw = bytes(body[k + 8 : k + 8 + n])
    if compression == "":
        inner = raw
    elif compression == "zstd":
        import zstandard

        try:
            inner = zstandard.ZstdDecompressor().decompressobj().decompress(raw)
        except zstandard.ZstdError:
            inner = b""
    elif compression == "lz4":
        import lz4.frame

        try:
            inner = lz4.frame.LZ4FrameDecompressor().decompress(raw)
        except RuntimeError:
            inner = b""
    else:
        raise EpisodeFileError(f"MCAP chunk compression {compression!r} is not supported (none, zstd, lz4)")
    sub: dict[str, Any] = {"complete": False, "cut": ""}
    yield from _mcap_records(inner, 0, sub)
    if not complete:
        state["cut"] = "its last chunk is cut short"


def _open_source(path: Path) -> _Source:
    fmt = detect_format(path)
    if fmt == "rosbag1":
        return _Ros1Source(path)
    if fmt == "rosbag2-sqlite3":
        return _Ros2SqliteSource(path)
    if path.is_dir():
        files = sorted(path.glob("*.mcap"))
        if not files:
            raise EpisodeFileError(
                f"{path}: metadata.yaml names mcap storage but the folder has no .mcap file"
            )
        return _McapSource(path, files=files, fmt="rosbag2-mcap")
    return _McapSource(path, files=[path], fmt="mcap")
