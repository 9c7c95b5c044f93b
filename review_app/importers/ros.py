"""Import a ROS log (ROS 1 ``.bag``, ROS 2 bag folder, plain MCAP) as an Episode.

No ROS installation is needed: ``rosbags`` reads ROS 1 bags and ROS 2 sqlite3
bags, ``mcap`` reads MCAP files (ROS 2 bags with mcap storage, and MCAP written
by other tools). Message types are registered from the definitions stored in
the log, so custom types (``pr2_msgs/PressureState``) and old ones
(``tf/tfMessage``, ``roslib/Header``) decode; a type the log does not define
falls back to the standard ROS type of that name.

A topic-mapping config (``data/topics/pr2.toml`` by default) names the
joint-state topic, where the base pose comes from and the gripper signals. The
joint-state header stamps are the sample clock; the base pose is interpolated
onto it. Everything the import could not use, fix or find is listed in the
report and the episode's warnings: nothing is dropped silently.
"""

from __future__ import annotations

import bz2
import io
import mmap
import struct
from collections import Counter, defaultdict
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from review_app.episode import Episode, EpisodeMeta, fill_nonfinite, nonfinite_warning
from review_app.errors import DataFileError, EpisodeFileError
from review_app.paths import data_dir
from review_app.robot import Robot, load_robot
from review_app.world import read_toml

__all__ = [
    "BASE_SOURCES",
    "GripperSignal",
    "ImportReport",
    "ImportResult",
    "TopicConfig",
    "default_topic_config_path",
    "detect_format",
    "import_rosbag",
    "load_topic_config",
]

#: Ways of getting the base pose a topic config may list under ``[base] sources``.
BASE_SOURCES = ("tf", "odometry", "tf_odom")

_MAX_LISTED = 8


# ------------------------------------------------------------------ config
@dataclass(frozen=True)
class GripperSignal:
    """Where one hand's gripper opening comes from in the log."""

    hand: str
    #: URDF joint whose position gives the opening.
    joint: str
    #: Gap-width joint (metres) used when the log lacks ``joint``; "" for none.
    gap_joint: str = ""
    gap_open_m: float = 0.088
    #: Fingertip pressure topic, summarised in the report; "" for none.
    pressure_topic: str = ""


@dataclass(frozen=True)
class TopicConfig:
    """Which topics and frames an import reads (see ``data/topics/pr2.toml``)."""

    path: str
    joint_state_topic: str = "/joint_states"
    gap_s: float = 0.25
    rename: dict[str, str] = field(default_factory=dict)
    base_sources: tuple[str, ...] = ("tf", "odometry", "tf_odom")
    tf_topics: tuple[str, ...] = ("/tf", "/tf_static")
    map_frame: str = "map"
    odom_frame: str = "odom"
    base_frame: str = "base_footprint"
    odometry_topic: str = ""
    grippers: tuple[GripperSignal, ...] = ()

    @property
    def wanted_topics(self) -> set[str]:
        topics = {self.joint_state_topic, *self.tf_topics}
        if self.odometry_topic:
            topics.add(self.odometry_topic)
        topics.update(g.pressure_topic for g in self.grippers if g.pressure_topic)
        return topics


def default_topic_config_path() -> Path:
    """The bundled PR2 topic mapping (``data/topics/pr2.toml``)."""
    return data_dir("data") / "topics" / "pr2.toml"


def _frame(name: str) -> str:
    return name.strip().lstrip("/")


def load_topic_config(path: str | Path | None = None) -> TopicConfig:
    """Read a topic-mapping config; missing fields take the PR2 defaults."""
    cfg_path = Path(path) if path is not None else default_topic_config_path()
    doc = read_toml(cfg_path)
    where = str(cfg_path)
    known_sections = {"joint_states", "base", "grippers"}
    extra = sorted(set(doc) - known_sections)
    if extra:
        raise DataFileError(
            f"{where}: unknown sections {', '.join(extra)}; known: {', '.join(sorted(known_sections))}"
        )
    js = doc.get("joint_states", {})
    base = doc.get("base", {})
    sources = tuple(base.get("sources", BASE_SOURCES))
    bad = [s for s in sources if s not in BASE_SOURCES]
    if bad:
        raise DataFileError(
            f"{where}: [base] sources has {', '.join(map(repr, bad))}; valid: {', '.join(BASE_SOURCES)}"
        )
    rename = js.get("rename", {})
    if not isinstance(rename, dict) or not all(isinstance(v, str) for v in rename.values()):
        raise DataFileError(f"{where}: [joint_states.rename] must map log joint names to URDF joint names")
    grippers = []
    for hand, table in doc.get("grippers", {}).items():
        if "joint" not in table:
            raise DataFileError(f"{where}: [grippers.{hand}] missing field 'joint'")
        grippers.append(
            GripperSignal(
                hand=hand,
                joint=str(table["joint"]),
                gap_joint=str(table.get("gap_joint", "")),
                gap_open_m=float(table.get("gap_open_m", 0.088)),
                pressure_topic=str(table.get("pressure_topic", "")),
            )
        )
    topic = js.get("topic", "/joint_states")
    if not isinstance(topic, str) or not topic:
        raise DataFileError(f"{where}: [joint_states] topic must be a topic name")
    return TopicConfig(
        path=where,
        joint_state_topic=topic,
        gap_s=float(js.get("gap_s", 0.25)),
        rename=dict(rename),
        base_sources=sources,
        tf_topics=tuple(base.get("tf_topics", ("/tf", "/tf_static"))),
        map_frame=_frame(base.get("map_frame", "map")),
        odom_frame=_frame(base.get("odom_frame", "odom")),
        base_frame=_frame(base.get("base_frame", "base_footprint")),
        odometry_topic=str(base.get("odometry_topic", "")),
        grippers=tuple(grippers),
    )


# ------------------------------------------------------------------ report
@dataclass(frozen=True)
class ImportReport:
    """What an import read, used, ignored, derived and could not fix."""

    source: str
    #: "rosbag1", "rosbag2-sqlite3", "rosbag2-mcap", "mcap" or "alfred".
    source_format: str
    messages_read: int = 0
    #: (topic, type, messages) of the topics the import used.
    topics_used: tuple[tuple[str, str, int], ...] = ()
    #: (topic, type, messages) of the topics the config does not ask for.
    topics_ignored: tuple[tuple[str, str, int], ...] = ()
    #: Log joints imported into the episode (URDF names).
    joints_imported: tuple[str, ...] = ()
    #: Log joints the URDF lacks: ignored.
    joints_unknown: tuple[str, ...] = ()
    #: URDF joints the log lacks, derived (mimic joints, gripper from its gap joint).
    joints_derived: tuple[str, ...] = ()
    #: URDF joints the log lacks, held at their neutral value.
    joints_neutral: tuple[str, ...] = ()
    #: Where the base pose came from, in words.
    base_source: str = ""
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    #: ALFRED: the index of the high-level step each plan step came from.
    plan_sources: tuple[int, ...] = ()

    def lines(self) -> list[str]:
        """The report as lines for people."""
        unit = "low-level actions" if self.source_format == "alfred" else "messages"
        out = [f"source: {self.source} ({self.source_format}), {self.messages_read} {unit} read"]
        for topic, typ, n in self.topics_used:
            out.append(f"  used    {topic} ({typ}, {n} messages)")
        for topic, typ, n in self.topics_ignored:
            out.append(f"  ignored {topic} ({typ}, {n} messages): not named by the topic config")
        if self.joints_imported or self.joints_unknown:
            out.append(
                f"joints: {len(self.joints_imported)} imported, {len(self.joints_unknown)} not in the URDF (ignored), "
                f"{len(self.joints_derived)} derived, {len(self.joints_neutral)} held neutral"
            )
        if self.base_source:
            out.append(f"base pose: {self.base_source}")
        out.extend(self.notes)
        out.extend(f"warning: {w}" for w in self.warnings)
        return out


@dataclass(frozen=True)
class ImportResult:
    episode: Episode
    report: ImportReport


# ------------------------------------------------------------------ reading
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


_MCAP_MAGIC = b"\x89MCAP0\r\n"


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


# ------------------------------------------------------------------ types
class _Types:
    """Type stores built from the definitions the log carries, lazily per type."""

    def __init__(self) -> None:
        from rosbags.typesys import Stores, get_typestore

        self._stores = {
            "ros1": get_typestore(Stores.EMPTY),
            "cdr": get_typestore(Stores.EMPTY),
        }
        self._stock = {"ros1": Stores.ROS1_NOETIC, "cdr": Stores.LATEST}
        self._stock_stores: dict[str, Any] = {}
        self._ready: dict[tuple[str, str], str] = {}  # (encoding, type) -> "" ok / error text
        self.from_log: set[str] = set()
        self.from_stock: set[str] = set()

    def ensure(self, conn: _Conn) -> str:
        """Make ``conn``'s type decodable; return "" or why it cannot be."""
        key = (conn.encoding, conn.msgtype)
        if key in self._ready:
            return self._ready[key]
        from rosbags.typesys import get_types_from_idl, get_types_from_msg, get_typestore

        if conn.encoding not in self._stores:
            err = f"message encoding {conn.encoding!r} is not ROS (ros1 or cdr)"
            self._ready[key] = err
            return err
        store = self._stores[conn.encoding]
        if conn.encoding not in self._stock_stores:
            self._stock_stores[conn.encoding] = get_typestore(self._stock[conn.encoding])
        stock = self._stock_stores[conn.encoding]
        typs: dict[str, Any] = {}
        err = ""
        try:
            if conn.defformat == "msg" and conn.msgdef.strip():
                typs.update(get_types_from_msg(conn.msgdef, conn.msgtype))
                self.from_log.add(conn.msgtype)
            elif conn.defformat == "idl" and conn.msgdef.strip():
                sep = "=" * 80 + "\n"
                parts = conn.msgdef.split(sep)[1:] if conn.msgdef.startswith(sep + "IDL: ") else [conn.msgdef]
                for part in parts:
                    typs.update(
                        get_types_from_idl(part.split("\n", 1)[1] if part.startswith("IDL: ") else part)
                    )
                self.from_log.add(conn.msgtype)
        except Exception as exc:  # the typesys parser raises its own error types
            err = f"its stored definition of {conn.msgtype} does not parse ({exc})"
        if not typs:
            if conn.msgtype in stock.fielddefs:
                self.from_stock.add(conn.msgtype)
            elif not err:
                err = f"the log stores no definition of {conn.msgtype} and it is not a standard ROS type"
        if err and conn.msgtype not in stock.fielddefs:
            self._ready[key] = err
            return err
        # Types the definition refers to but does not define (std_msgs/Header when an
        # old bag defines only roslib/Header) come from the standard store.
        if not typs and conn.msgtype in stock.fielddefs:
            typs[conn.msgtype] = stock.fielddefs[conn.msgtype]
        todo = [ref for fields in list(typs.values()) for ref in _type_refs(fields)]
        while todo:
            ref = todo.pop()
            if ref in typs or ref in store.fielddefs or ref not in stock.fielddefs:
                continue
            typs[ref] = stock.fielddefs[ref]
            todo.extend(_type_refs(typs[ref]))
        new = {k: v for k, v in typs.items() if k not in store.fielddefs}
        try:
            store.register(new)
            store.get_msgdef(conn.msgtype)
        except Exception as exc:  # conflicting or incomplete definitions
            err = f"cannot register {conn.msgtype} ({exc})"
        self._ready[key] = err
        return err

    def decoder(self, conn: _Conn) -> Callable[[bytes], Any]:
        store = self._stores[conn.encoding]
        if conn.encoding == "ros1":
            return lambda raw: store.deserialize_ros1(raw, conn.msgtype)
        return lambda raw: store.deserialize_cdr(raw, conn.msgtype)


def _type_refs(node: Any) -> list[str]:
    """Message type names (``pkg/msg/Name``) a type's field definitions refer to."""
    if isinstance(node, str):
        return [node] if "/msg/" in node else []
    if isinstance(node, tuple | list):
        return [ref for item in node for ref in _type_refs(item)]
    return []


# ------------------------------------------------------------------ math
def _stamp_ns(msg: Any) -> int:
    header = getattr(msg, "header", None)
    stamp = getattr(header, "stamp", None)
    if stamp is None:
        return 0
    sec = getattr(stamp, "sec", getattr(stamp, "secs", 0))
    nsec = getattr(stamp, "nanosec", getattr(stamp, "nsecs", 0))
    return int(sec) * 1_000_000_000 + int(nsec)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ax, ay, az, aw = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
    bx, by, bz, bw = b[:, 0], b[:, 1], b[:, 2], b[:, 3]
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=1,
    )


def _quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    u = q[:, :3]
    w = q[:, 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def _yaw(q: np.ndarray) -> np.ndarray:
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


@dataclass
class _PoseSeries:
    """Timestamped 3D poses (seconds, translation, quaternion xyzw)."""

    t: np.ndarray
    xyz: np.ndarray
    quat: np.ndarray

    @classmethod
    def build(cls, rows: list[tuple[float, ...]]) -> _PoseSeries:
        arr = np.array(rows, dtype=float).reshape(-1, 8)
        arr = arr[np.isfinite(arr).all(axis=1)]
        order = np.argsort(arr[:, 0], kind="stable")
        arr = arr[order]
        # keep the last of repeated stamps
        keep = np.append(np.diff(arr[:, 0]) > 0, True) if len(arr) else np.zeros(0, bool)
        arr = arr[keep]
        quat = arr[:, 4:8].copy()
        norms = np.linalg.norm(quat, axis=1, keepdims=True)
        quat = np.where(norms > 0, quat / np.where(norms > 0, norms, 1.0), np.array([0.0, 0.0, 0.0, 1.0]))
        for k in range(1, len(quat)):  # one hemisphere, so interpolation takes the short way
            if np.dot(quat[k], quat[k - 1]) < 0:
                quat[k] = -quat[k]
        return cls(arr[:, 0], arr[:, 1:4], quat)

    def at(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if len(self.t) == 1:
            return np.tile(self.xyz, (len(t), 1)), np.tile(self.quat, (len(t), 1))
        xyz = np.stack([np.interp(t, self.t, self.xyz[:, k]) for k in range(3)], axis=1)
        quat = np.stack([np.interp(t, self.t, self.quat[:, k]) for k in range(4)], axis=1)
        quat /= np.linalg.norm(quat, axis=1, keepdims=True)
        return xyz, quat


# ------------------------------------------------------------------ collect
@dataclass
class _Collected:
    js_groups: dict[tuple[str, ...], tuple[list[int], list[np.ndarray]]] = field(default_factory=dict)
    js_receive_order: list[int] = field(default_factory=list)
    js_zero_stamps: int = 0
    js_bad_length: int = 0
    tf_edges: dict[tuple[str, str], list[tuple[float, ...]]] = field(
        default_factory=lambda: defaultdict(list)
    )
    tf_static: set[tuple[str, str]] = field(default_factory=set)
    odom: list[tuple[float, ...]] = field(default_factory=list)
    odom_frames: Counter[str] = field(default_factory=Counter)
    pressure: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    decode_errors: Counter[str] = field(default_factory=Counter)
    undecodable: dict[str, str] = field(default_factory=dict)
    #: Types the log does not define, decoded with the standard ROS definitions.
    stock_types: set[str] = field(default_factory=set)
    messages: int = 0


def _collect(source: _Source, config: TopicConfig, *, progress: bool) -> _Collected:
    out = _Collected()
    types = _Types()
    decoders: dict[int, Callable[[bytes], Any] | None] = {}
    pressure_topics = {g.pressure_topic: g.hand for g in config.grippers if g.pressure_topic}
    wanted = config.wanted_topics
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=source.expected_count(wanted), unit="msg", desc="import", leave=False)
    for conn, t_ns, raw in source.messages(wanted):
        out.messages += 1
        if bar is not None:
            bar.update()
        dec = decoders.get(conn.key, False)
        if dec is False:
            err = types.ensure(conn)
            if err:
                out.undecodable[conn.topic] = err
                dec = None
            else:
                dec = types.decoder(conn)
            decoders[conn.key] = dec
        if dec is None:
            continue
        try:
            msg = dec(raw)  # type: ignore[operator]
        except Exception:  # a message cut short or of another layout than declared
            out.decode_errors[conn.topic] += 1
            continue
        topic = conn.topic
        if topic == config.joint_state_topic:
            names = tuple(msg.name)
            pos = np.asarray(msg.position, dtype=float)
            if len(pos) != len(names):
                out.js_bad_length += 1
                continue
            stamp = _stamp_ns(msg)
            if stamp == 0:
                out.js_zero_stamps += 1
                stamp = t_ns
            group = out.js_groups.setdefault(names, ([], []))
            group[0].append(stamp)
            group[1].append(pos)
            out.js_receive_order.append(stamp)
        elif topic in config.tf_topics:
            for tr in getattr(msg, "transforms", ()):
                edge = (_frame(tr.header.frame_id), _frame(tr.child_frame_id))
                stamp = _stamp_ns(tr) or t_ns
                tl, rot = tr.transform.translation, tr.transform.rotation
                out.tf_edges[edge].append((stamp * 1e-9, tl.x, tl.y, tl.z, rot.x, rot.y, rot.z, rot.w))
                if topic.endswith("tf_static"):
                    out.tf_static.add(edge)
        elif topic == config.odometry_topic:
            pose = msg.pose.pose
            stamp = _stamp_ns(msg) or t_ns
            p, o = pose.position, pose.orientation
            out.odom.append((stamp * 1e-9, p.x, p.y, p.z, o.x, o.y, o.z, o.w))
            out.odom_frames[_frame(msg.header.frame_id)] += 1
        elif topic in pressure_topics:
            values = [float(v) for name in ("l_finger_tip", "r_finger_tip") for v in getattr(msg, name, ())]
            if values:
                out.pressure[pressure_topics[topic]].append(max(values))
    if bar is not None:
        bar.close()
    out.stock_types = set(types.from_stock)
    return out


# ------------------------------------------------------------------ assemble
def _joint_clock(col: _Collected, config: TopicConfig, warnings: list[str]) -> np.ndarray:
    stamps = np.unique(np.concatenate([np.asarray(g[0], dtype=np.int64) for g in col.js_groups.values()]))
    order = np.asarray(col.js_receive_order, dtype=np.int64)
    back = int(np.sum(np.diff(order) < 0)) if len(order) > 1 else 0
    if back:
        warnings.append(
            f"{back} joint-state messages arrived with a stamp older than the one before; sorted by stamp"
        )
    dup = len(order) - len(np.unique(order)) - _shared_stamps(col)
    if dup > 0:
        warnings.append(f"{dup} joint-state messages repeated a stamp already seen; kept the last of each")
    if col.js_zero_stamps:
        warnings.append(
            f"{col.js_zero_stamps} joint-state messages had no header stamp; used the time they were recorded"
        )
    if col.js_bad_length:
        warnings.append(
            f"{col.js_bad_length} joint-state messages had a different number of names and positions; skipped them"
        )
    # Stamps closer than float64's resolution at epoch scale (~0.24 us) are one sample.
    t = np.unique(_seconds(stamps))
    if len(t) > 2:
        dt = np.diff(t)
        limit = max(config.gap_s, 5.0 * float(np.median(dt)))
        gaps = np.flatnonzero(dt > limit)
        if len(gaps):
            shown = ", ".join(f"{dt[k]:.2f} s after {t[k] - t[0]:.2f} s" for k in gaps[:_MAX_LISTED])
            more = f" and {len(gaps) - _MAX_LISTED} more" if len(gaps) > _MAX_LISTED else ""
            warnings.append(
                f"{len(gaps)} gaps in the joint states longer than {limit:.2f} s ({shown}{more}); "
                "not filled: replay interpolates across them"
            )
    return t


def _seconds(ns: np.ndarray) -> np.ndarray:
    """Integer nanoseconds to float epoch seconds, rounded once."""
    ns = np.asarray(ns, dtype=np.int64)
    return (ns // 1_000_000_000).astype(np.float64) + (ns % 1_000_000_000).astype(np.float64) * 1e-9


def _shared_stamps(col: _Collected) -> int:
    """Stamps published by more than one joint-state group (partial messages): not duplicates."""
    seen: Counter[int] = Counter()
    for stamps, _ in col.js_groups.values():
        seen.update(set(stamps))
    return sum(n - 1 for n in seen.values() if n > 1)


def _joint_columns(
    col: _Collected, t: np.ndarray, robot: Robot, config: TopicConfig, warnings: list[str]
) -> tuple[dict[str, np.ndarray], list[str]]:
    """Per URDF joint its (N,) column on clock ``t``; plus log names unknown to the URDF."""
    urdf = set(robot.joint_names)
    series: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    unknown: list[str] = []
    nan_count: Counter[str] = Counter()
    for names, (stamps, rows) in col.js_groups.items():
        st = _seconds(np.asarray(stamps, dtype=np.int64))
        mat = np.vstack(rows)
        order = np.argsort(st, kind="stable")
        st, mat = st[order], mat[order]
        keep = np.append(np.diff(st) > 0, True)
        st, mat = st[keep], mat[keep]
        repair = fill_nonfinite(st, mat)
        for k, name in enumerate(names):
            urdf_name = config.rename.get(name, name)
            if urdf_name not in urdf:
                if name not in unknown:
                    unknown.append(name)
                continue
            if repair.empty[k]:  # not one finite value: as if not published
                nan_count[urdf_name] += st.size
                continue
            nan_count[urdf_name] += int(repair.n_filled[k])
            values = repair.values[:, k]
            if urdf_name in series:  # the same joint from two publishers: merge
                t0, v0 = series[urdf_name]
                st2 = np.concatenate([t0, st])
                v2 = np.concatenate([v0, values])
                o2 = np.argsort(st2, kind="stable")
                series[urdf_name] = (st2[o2], v2[o2])
            else:
                series[urdf_name] = (st, values)
    nan_count = +nan_count  # drop the zero counts
    if nan_count:
        warnings.append(nonfinite_warning("joint positions", nan_count))
    columns = {}
    late = []
    for name, (st, values) in series.items():
        columns[name] = np.interp(t, st, values)
        if st[0] - t[0] > config.gap_s:
            late.append(f"{name} ({st[0] - t[0]:.2f} s)")
    if late:
        warnings.append(
            f"joints first published after the log starts, held at their first value before: {', '.join(late)}"
        )
    return columns, unknown


def _base_pose(
    col: _Collected, t: np.ndarray, config: TopicConfig, warnings: list[str]
) -> tuple[np.ndarray, str]:
    parents: dict[str, Counter[str]] = defaultdict(Counter)
    for (parent, child), rows in col.tf_edges.items():
        parents[child][parent] += len(rows)

    def chain(root: str) -> list[tuple[str, str]] | None:
        edges = []
        frame = config.base_frame
        seen = {frame}
        while frame != root:
            if frame not in parents:
                return None
            counts = parents[frame]
            parent = counts.most_common(1)[0][0]
            if len(counts) > 1:
                warnings.append(f"/tf: frame {frame!r} has several parents {sorted(counts)}; used {parent!r}")
            edges.append((parent, frame))
            frame = parent
            if frame in seen:
                return None
            seen.add(frame)
        return edges[::-1]

    tried = []
    for source in config.base_sources:
        if source in ("tf", "tf_odom"):
            root = config.map_frame if source == "tf" else config.odom_frame
            edges = chain(root)
            if not edges:
                tried.append(f"/tf chain {root} -> {config.base_frame} (not in the log)")
                continue
            xyz = np.zeros((len(t), 3))
            quat = np.tile([0.0, 0.0, 0.0, 1.0], (len(t), 1))
            stale = []
            for edge in edges:
                series = _PoseSeries.build(col.tf_edges[edge])
                e_xyz, e_quat = series.at(t)
                xyz = xyz + _quat_rotate(quat, e_xyz)
                quat = _quat_mul(quat, e_quat)
                if edge not in col.tf_static and len(series.t) > 1:
                    uncovered = max(0.0, series.t[0] - t[0]) + max(0.0, t[-1] - series.t[-1])
                    if uncovered > 1.0:
                        stale.append(f"{edge[0]} -> {edge[1]} ({uncovered:.2f} s)")
            if stale:
                warnings.append(
                    f"/tf edges that do not cover the whole log, held at their ends: {', '.join(stale)}"
                )
            poses = np.column_stack([xyz[:, 0], xyz[:, 1], np.unwrap(_yaw(quat))])
            path = " -> ".join([edges[0][0]] + [e[1] for e in edges])
            what = f"/tf chain {path}"
            if source == "tf_odom":
                warnings.append(
                    f"no /tf chain from {config.map_frame!r}: the base pose is in the odometry frame "
                    f"{config.odom_frame!r}, taken as the map frame"
                )
            for tr in tried:
                warnings.append(f"base pose: tried {tr}")
            return poses, what
        if source == "odometry":
            if not config.odometry_topic or not col.odom:
                tried.append(f"odometry topic {config.odometry_topic or '(none configured)'} (no messages)")
                continue
            series = _PoseSeries.build(col.odom)
            xyz, quat = series.at(t)
            poses = np.column_stack([xyz[:, 0], xyz[:, 1], np.unwrap(_yaw(quat))])
            frame = col.odom_frames.most_common(1)[0][0] if col.odom_frames else "?"
            if frame != config.map_frame:
                warnings.append(f"the base pose is in the odometry frame {frame!r}, taken as the map frame")
            for tr in tried:
                warnings.append(f"base pose: tried {tr}")
            return poses, f"odometry {config.odometry_topic} (frame {frame})"
    warnings.append(
        f"no base pose in the log (tried {'; '.join(tried) or 'nothing'}): the base is held at the map origin"
    )
    return np.zeros((len(t), 3)), "none (held at the map origin)"


def import_rosbag(
    source: str | Path,
    *,
    robot: Robot | None = None,
    robot_ref: str = "pr2",
    topics: TopicConfig | str | Path | None = None,
    map_ref: str = "",
    progress: bool = False,
) -> ImportResult:
    """Read a ROS 1 bag, ROS 2 bag folder or MCAP file into an Episode.

    Args:
        source: the log.
        robot: the robot the log is of (default: the bundled PR2).
        robot_ref: what the episode's metadata names as its robot (bundled name or path).
        topics: topic-mapping config or its path (default ``data/topics/pr2.toml``).
        map_ref: the kitchen map the episode's metadata names ("" for none).
        progress: show a progress bar on stderr.

    Raises:
        EpisodeFileError: the log cannot be read or lacks the joint states.
    """
    path = Path(source)
    robot = robot or load_robot()
    config = topics if isinstance(topics, TopicConfig) else load_topic_config(topics)
    src = _open_source(path)
    col = _collect(src, config, progress=progress)
    warnings: list[str] = list(src.warnings)

    by_topic: dict[str, tuple[str, int]] = {}
    for c in src.connections.values():
        typ, n = by_topic.get(c.topic, (c.msgtype, 0))
        by_topic[c.topic] = (typ, n + c.count)
    used = tuple((tp, ty, n) for tp, (ty, n) in sorted(by_topic.items()) if tp in config.wanted_topics)
    ignored = tuple((tp, ty, n) for tp, (ty, n) in sorted(by_topic.items()) if tp not in config.wanted_topics)
    for topic, err in sorted(col.undecodable.items()):
        warnings.append(f"topic {topic} cannot be decoded: {err}")
    for topic, n in sorted(col.decode_errors.items()):
        warnings.append(f"{n} messages on {topic} did not decode (cut short or another layout); skipped")

    if not col.js_groups:
        if config.joint_state_topic in col.undecodable:
            raise EpisodeFileError(
                f"{path}: the joint-state topic {config.joint_state_topic} cannot be decoded: "
                f"{col.undecodable[config.joint_state_topic]}"
            )
        known = ", ".join(f"{tp} ({ty})" for tp, (ty, _) in sorted(by_topic.items())) or "(none)"
        raise EpisodeFileError(
            f"{path}: no joint states on {config.joint_state_topic} (named by {config.path}); "
            f"topics in the log: {known}"
        )

    t = _joint_clock(col, config, warnings)
    columns, unknown = _joint_columns(col, t, robot, config, warnings)
    if unknown:
        warnings.append(
            f"{len(unknown)} joints in the log are not in the URDF {robot.urdf_path.name}, ignored: {', '.join(unknown)}"
        )
    imported = tuple(n for n in robot.joint_names if n in columns)
    derived: list[str] = []
    notes: list[str] = []
    # Grippers the log gives only as a gap width.
    log_columns = _log_columns(col, t)
    for g in config.grippers:
        if g.joint in columns or g.joint not in robot.joint_names:
            continue
        if g.gap_joint and g.gap_joint in log_columns:
            lo, hi = robot.joint_limits(g.joint)
            frac = np.clip(log_columns[g.gap_joint] / g.gap_open_m, 0.0, 1.0)
            columns[g.joint] = lo + frac * (hi - lo)
            derived.append(g.joint)
            notes.append(f"{g.hand} gripper: {g.joint} derived from the gap width {g.gap_joint}")
    for name, mimic in robot.mimics.items():
        if name not in columns and mimic.source in columns:
            columns[name] = mimic.multiplier * columns[mimic.source] + mimic.offset
            derived.append(name)
    neutral_values = robot.neutral_joints()
    neutral = [n for n in robot.joint_names if n not in columns]
    for name in neutral:
        columns[name] = np.full(len(t), neutral_values[name])
    if derived:
        warnings.append(f"URDF joints the log lacks, derived: {', '.join(derived)}")
    if neutral:
        warnings.append(f"URDF joints the log lacks, held at their neutral value: {', '.join(neutral)}")
    if col.stock_types:
        warnings.append(
            "the log stores no definition of "
            f"{', '.join(sorted(col.stock_types))}: decoded with the standard ROS definitions"
        )
    for hand, values in sorted(col.pressure.items()):
        arr = np.asarray(values)
        notes.append(
            f"{hand} fingertip pressure: {len(arr)} readings, highest {arr.max():.0f}, "
            f"largest rise over the first reading {arr.max() - arr[0]:.0f} (raw units)"
        )

    base_poses, base_what = _base_pose(col, t, config, warnings)
    joint_names = tuple(robot.joint_names)
    positions = np.column_stack([columns[n] for n in joint_names])
    meta = EpisodeMeta(
        episode_id=path.stem if path.is_file() else path.name,
        robot=robot_ref,
        map=map_ref,
        scene="",
        task="",
        start_time=float(t[0]),
        timezone="UTC",
        source=src.format.split("-")[0],
    )
    episode = Episode(
        meta=meta,
        t=t,
        joint_names=joint_names,
        joint_positions=positions,
        base_poses=base_poses,
        warnings=tuple(warnings),
    )
    report = ImportReport(
        source=str(path),
        source_format=src.format,
        messages_read=col.messages,
        topics_used=used,
        topics_ignored=ignored,
        joints_imported=imported,
        joints_unknown=tuple(unknown),
        joints_derived=tuple(derived),
        joints_neutral=tuple(neutral),
        base_source=base_what,
        notes=tuple(notes),
        warnings=tuple(warnings),
    )
    return ImportResult(episode, report)


def _log_columns(col: _Collected, t: np.ndarray) -> dict[str, np.ndarray]:
    """Every log joint (by its log name) on clock ``t``, for signals the URDF does not have."""
    out: dict[str, np.ndarray] = {}
    for names, (stamps, rows) in col.js_groups.items():
        st = _seconds(np.asarray(stamps, dtype=np.int64))
        mat = np.vstack(rows)
        order = np.argsort(st, kind="stable")
        st, mat = st[order], mat[order]
        for k, name in enumerate(names):
            ok = np.isfinite(mat[:, k])
            if ok.any() and name not in out:
                out[name] = np.interp(t, st[ok], mat[ok, k])
    return out
