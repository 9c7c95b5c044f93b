"""The native episode file: one MCAP file per episode that Foxglove opens.

Layout (MCAP profile ``ros2``):

* ``/joint_states``: ``sensor_msgs/msg/JointState`` as ROS 2 CDR, one message
  per sample, ``header.stamp`` = sample time, ``position`` = the joint values.
* ``/tf``: ``tf2_msgs/msg/TFMessage`` with one transform ``map`` -> base frame
  (``base_footprint`` for the PR2), yaw as a quaternion, same stamps.
* ``/plan`` (:class:`PlanStep`, logged at its ``t_stop``), ``/objects``
  (:class:`ObjectState`), ``/causal`` (:class:`CausalEvent`), ``/base_target``
  (:class:`BaseTarget`): JSON messages with JSON-schema schemas; times are
  integer nanoseconds (``t_ns``, ``t_start_ns``, ``t_stop_ns``) and each
  message's MCAP ``sequence`` is its index in the episode, so order survives.
* A metadata record ``review_app.episode.model``: the :class:`EpisodeMeta` fields
  (``start_time`` as ``start_time_ns``), ``base_frame``, ``base_yaw``
  (``wrapped`` or ``continuous``, with ``base_yaw_turns``) and
  ``format_version``.

Both ROS 2 schemas carry the full concatenated message definition, so
standard decoders (``mcap_ros2``, Foxglove) decode them.

**Exactness.** Times are float epoch seconds in an :class:`Episode` and
integer nanoseconds in the file (each time rounded to the nearest ns). Yaw is
stored as a quaternion and read back on a grid of ``2*pi / 2**34`` rad
(3.7e-10 rad); the metadata says whether the episode kept it wrapped into
[-pi, pi] (read back in [-pi, pi)) or continuous (unwrapped; whole turns
that unwrapping cannot recover are listed), so the numbers come back as they
were. So
``read(write(e))`` equals ``e`` up to that one rounding (exactly, for epoch
times, which float64 holds to 0.24 us anyway), and it is idempotent:
``write(read(write(e)))`` is byte for byte ``write(e)``.

**Reading** walks the file from the start, so a recording cut off by a crash
(no summary, no footer, a half-written last chunk) opens up to its last
complete message, with a warning in :attr:`Episode.warnings`. Joint states and
transforms in our own CDR layout are decoded in bulk with numpy; other
layouts fall back to a per-message decoder (the standard ``mcap_ros2`` one
when the schema is not the standard definition). NaN and infinite joint
positions and base poses are filled from their neighbours, as
``review-app import`` fills them (:func:`review_app.episode.model.fill_nonfinite`),
and listed in the warnings. Files that cannot be an episode raise
:class:`EpisodeFileError` naming the problem.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import mmap
import os
import re
import struct
import tomllib
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from review_app.episode.model import (
    OUTCOMES,
    BaseTarget,
    CausalEvent,
    Episode,
    EpisodeMeta,
    ObjectState,
    PlanStep,
    fill_nonfinite,
    nonfinite_warning,
)
from review_app.errors import EpisodeFileError
from review_app.paths import data_dir

if TYPE_CHECKING:
    from review_app.robot import Robot

__all__ = [
    "FORMAT_VERSION",
    "JSON_SCHEMAS",
    "METADATA_NAME",
    "REQUIRED_TOPICS",
    "TOPICS",
    "YAW_STEP_RAD",
    "episode_summary",
    "ns_to_seconds",
    "read_episode",
    "read_episode_summary",
    "seconds_to_ns",
    "write_episode",
]

FORMAT_VERSION = "1"
PROFILE = "ros2"
METADATA_NAME = "review_app.episode"
MAP_FRAME = "map"
DEFAULT_BASE_FRAME = "base_footprint"

TOPIC_JOINT_STATES = "/joint_states"
TOPIC_TF = "/tf"
TOPIC_PLAN = "/plan"
TOPIC_OBJECTS = "/objects"
TOPIC_CAUSAL = "/causal"
TOPIC_BASE_TARGET = "/base_target"
#: Every topic the writer creates, in channel-id order.
TOPICS = (TOPIC_JOINT_STATES, TOPIC_TF, TOPIC_PLAN, TOPIC_OBJECTS, TOPIC_CAUSAL, TOPIC_BASE_TARGET)
#: Topics a file must have to be an episode.
REQUIRED_TOPICS = (TOPIC_JOINT_STATES, TOPIC_TF)

_TAU = 2.0 * math.pi
_YAW_TURN = 1 << 34
#: Resolution of the base yaw in the file (one turn is 2**34 steps).
YAW_STEP_RAD = _TAU / _YAW_TURN
_NS = 1_000_000_000

#: Uncompressed bytes per chunk the writer aims at.
_CHUNK_BYTES = 1 << 20

_MAGIC = b"\x89MCAP0\r\n"
_LIBRARY = "review_app episode_io/" + FORMAT_VERSION

# MCAP opcodes
_OP_HEADER = 0x01
_OP_FOOTER = 0x02
_OP_SCHEMA = 0x03
_OP_CHANNEL = 0x04
_OP_MESSAGE = 0x05
_OP_CHUNK = 0x06
_OP_MESSAGE_INDEX = 0x07
_OP_CHUNK_INDEX = 0x08
_OP_STATISTICS = 0x0B
_OP_METADATA = 0x0C
_OP_METADATA_INDEX = 0x0D
_OP_SUMMARY_OFFSET = 0x0E
_OP_DATA_END = 0x0F

_REC_HEAD = struct.Struct("<BQ")
_MSG_HEAD = struct.Struct("<BQHIQQ")  # opcode, length, channel, sequence, log_time, publish_time
_MSG_HEAD_SIZE = _MSG_HEAD.size  # 31
_U16 = struct.Struct("<H")
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")

# ---------------------------------------------------------------- schemas
_TIME_DEF = "int32 sec\nuint32 nanosec\n"
_HEADER_DEF = "builtin_interfaces/Time stamp\nstring frame_id\n"
_SEP = "=" * 80 + "\n"

JOINT_STATE_MSGDEF = (
    "# The state of a set of torque controlled joints.\n"
    "std_msgs/Header header\n"
    "string[] name\n"
    "float64[] position\n"
    "float64[] velocity\n"
    "float64[] effort\n"
    f"{_SEP}MSG: std_msgs/Header\n{_HEADER_DEF}"
    f"{_SEP}MSG: builtin_interfaces/Time\n{_TIME_DEF}"
)

TF_MESSAGE_MSGDEF = (
    "geometry_msgs/TransformStamped[] transforms\n"
    f"{_SEP}MSG: geometry_msgs/TransformStamped\n"
    "std_msgs/Header header\n"
    "string child_frame_id\n"
    "Transform transform\n"
    f"{_SEP}MSG: std_msgs/Header\n{_HEADER_DEF}"
    f"{_SEP}MSG: builtin_interfaces/Time\n{_TIME_DEF}"
    f"{_SEP}MSG: geometry_msgs/Transform\n"
    "Vector3 translation\n"
    "Quaternion rotation\n"
    f"{_SEP}MSG: geometry_msgs/Vector3\n"
    "float64 x\nfloat64 y\nfloat64 z\n"
    f"{_SEP}MSG: geometry_msgs/Quaternion\n"
    "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"
)

_STD_JOINT_STATE = [
    ("std_msgs/Header", "header"),
    ("string[]", "name"),
    ("float64[]", "position"),
    ("float64[]", "velocity"),
    ("float64[]", "effort"),
]
_STD_TF = [("geometry_msgs/TransformStamped[]", "transforms")]


def _object_schema(title: str, properties: dict[str, Any], required: list[str]) -> dict[str, Any]:
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "type": "object",
        "properties": properties,
        "required": required,
    }


_NS_INT = {"type": "integer", "description": "nanoseconds since the Unix epoch"}

#: topic -> (schema name, JSON schema) of the JSON channels.
JSON_SCHEMAS: dict[str, tuple[str, dict[str, Any]]] = {
    TOPIC_PLAN: (
        "review_app.PlanStep",
        _object_schema(
            "review_app.PlanStep",
            {
                "name": {"type": "string"},
                "parameters": {"type": "array", "items": {"type": "string"}},
                "t_start_ns": _NS_INT,
                "t_stop_ns": _NS_INT,
                "outcome": {"type": "string", "enum": list(OUTCOMES)},
            },
            ["name", "parameters", "t_start_ns", "t_stop_ns", "outcome"],
        ),
    ),
    TOPIC_OBJECTS: (
        "review_app.ObjectState",
        _object_schema(
            "review_app.ObjectState",
            {
                "t_ns": _NS_INT,
                "name": {"type": "string"},
                "position": {
                    "type": "object",
                    "description": "object centre in the map frame, metres",
                    "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}},
                    "required": ["x", "y", "z"],
                },
                "facility": {"type": "string"},
                "characteristic": {"type": "string"},
                "held_by": {"type": "string"},
                "kind": {"type": "string"},
            },
            ["t_ns", "name", "position", "facility", "characteristic", "held_by", "kind"],
        ),
    ),
    TOPIC_CAUSAL: (
        "review_app.CausalEvent",
        _object_schema(
            "review_app.CausalEvent",
            {
                "t_ns": _NS_INT,
                "event": {"type": "string"},
                "causes": {"type": "array", "items": {"type": "string"}},
            },
            ["t_ns", "event", "causes"],
        ),
    ),
    TOPIC_BASE_TARGET: (
        "review_app.BaseTarget",
        _object_schema(
            "review_app.BaseTarget",
            {
                "t_ns": _NS_INT,
                "x": {"type": "number", "description": "map frame, metres"},
                "y": {"type": "number", "description": "map frame, metres"},
                "theta": {"type": "number", "description": "yaw, radians"},
            },
            ["t_ns", "x", "y", "theta"],
        ),
    ),
}


# ------------------------------------------------------------------- time
def seconds_to_ns(t: np.ndarray | float) -> np.ndarray:
    """Epoch seconds (float64) to integer nanoseconds, rounded to the nearest ns.

    Exact: the fraction ``t - floor(t)`` is exact in float64, so only the
    final rounding to an integer ns happens.
    """
    t = np.asarray(t, dtype=np.float64)
    whole = np.floor(t)
    frac_ns = np.rint((t - whole) * 1e9).astype(np.int64)
    return whole.astype(np.int64) * _NS + frac_ns


def ns_to_seconds(ns: np.ndarray | int) -> np.ndarray:
    """Integer nanoseconds to float64 epoch seconds (the nearest float, ~always)."""
    ns = np.asarray(ns, dtype=np.int64)
    whole = np.floor_divide(ns, _NS)
    return whole.astype(np.float64) + (ns - whole * _NS).astype(np.float64) / 1e9


def _ns(t: float) -> int:
    """:func:`seconds_to_ns` for one number (the same operations, no numpy overhead)."""
    t = float(t)
    if not math.isfinite(t):
        raise ValueError(f"time {t} is not finite")
    whole = math.floor(t)
    return whole * _NS + round((t - whole) * 1e9)


def _sec(ns: int) -> float:
    """:func:`ns_to_seconds` for one number."""
    whole, rest = divmod(int(ns), _NS)
    return float(whole) + rest / 1e9


def _yaw_steps(theta: np.ndarray) -> np.ndarray:
    """Yaw (radians) to integer steps of :data:`YAW_STEP_RAD`."""
    return np.rint(np.asarray(theta, dtype=np.float64) / YAW_STEP_RAD).astype(np.int64)


def _wrap_steps(steps: np.ndarray) -> np.ndarray:
    """Steps wrapped into [-turn/2, turn/2), exactly (integer arithmetic)."""
    half = _YAW_TURN // 2
    return np.mod(steps + half, _YAW_TURN) - half


def _unwrap_steps(wrapped: np.ndarray) -> np.ndarray:
    """Unwrap wrapped yaw steps into a continuous integer sequence."""
    if wrapped.size < 2:
        return wrapped.astype(np.int64)
    jumps = np.diff(wrapped)
    turns = -np.rint(jumps / _YAW_TURN).astype(np.int64)
    return wrapped + _YAW_TURN * np.concatenate([[0], np.cumsum(turns)])


def _yaw_from_quaternion(
    qx: np.ndarray, qy: np.ndarray, qz: np.ndarray, qw: np.ndarray, *, turns: dict[int, int] | None = None
) -> np.ndarray:
    """Continuous yaw (radians) from quaternions, on the file's yaw grid.

    Unwrapped from a first sample in [-pi, pi); ``turns`` (sample index ->
    whole turns added from there on) restores what unwrapping cannot know.
    """
    with np.errstate(over="ignore", invalid="ignore"):
        yaw = np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    if not np.all(np.isfinite(yaw)):
        i = int(np.flatnonzero(~np.isfinite(yaw))[0])
        raise ValueError(
            f"transform {i} has no valid rotation (quaternion {qx[i]}, {qy[i]}, {qz[i]}, {qw[i]})"
        )
    steps = _unwrap_steps(_wrap_steps(_yaw_steps(yaw)))
    if turns:
        extra = np.zeros(steps.shape[0], dtype=np.int64)
        for i, k in turns.items():
            if 0 <= i < extra.shape[0]:
                extra[i] += k
        steps = steps + np.cumsum(extra) * _YAW_TURN
    return steps.astype(np.float64) * YAW_STEP_RAD


def _parse_turns(text: str) -> dict[int, int]:
    out = {}
    for item in filter(None, text.split(",")):
        i, k = item.split(":")
        out[int(i)] = int(k)
    return out


def _yaw_mode(theta: np.ndarray) -> dict[str, str]:
    """How the episode keeps its yaw, so that reading gives the same numbers back.

    ``wrapped``: every sample in [-pi, pi] (read back in [-pi, pi)).
    ``continuous``: unwrapped; ``base_yaw_turns`` lists the samples
    (``index:turns``) where unwrapping from [-pi, pi) would not give the
    episode's own numbers: the first sample's whole turns, jumps over pi.
    """
    steps = _yaw_steps(theta)
    if steps.size == 0 or np.all(np.abs(steps) <= _YAW_TURN // 2):
        return {"base_yaw": "wrapped"}
    unwrapped = _unwrap_steps(_wrap_steps(steps))
    turns = np.diff(np.concatenate([[0], (steps - unwrapped) // _YAW_TURN]))
    where = np.flatnonzero(turns)
    mode = {"base_yaw": "continuous"}
    if where.size:
        mode["base_yaw_turns"] = ",".join(f"{i}:{turns[i]}" for i in where)
    return mode


# -------------------------------------------------------------------- CDR
def _align(buf: bytearray, size: int) -> None:
    pad = -(len(buf) - 4) % size
    if pad:
        buf += bytes(pad)


def _put_string(buf: bytearray, text: str) -> None:
    raw = text.encode() + b"\0"
    _align(buf, 4)
    buf += _U32.pack(len(raw))
    buf += raw


@dataclass(frozen=True)
class _JointStateLayout:
    """Our JointState CDR layout for one set of names: all but stamp/positions fixed."""

    names: tuple[str, ...]
    template: bytes
    position_offset: int
    #: byte ranges that vary from message to message (stamp, positions, velocity, effort)
    free: tuple[tuple[int, int], ...] = ()

    @property
    def size(self) -> int:
        return len(self.template)


def _joint_state_layout(
    names: tuple[str, ...], frame_id: str = "", *, n_velocity: int = 0, n_effort: int = 0
) -> _JointStateLayout:
    """The CDR bytes of a JointState with these names (values zero) and where the values go."""
    buf = bytearray(b"\x00\x01\x00\x00")
    buf += bytes(8)  # header.stamp sec (int32), nanosec (uint32) at 4..12
    _put_string(buf, frame_id)
    _align(buf, 4)
    buf += _U32.pack(len(names))
    for name in names:
        _put_string(buf, name)
    _align(buf, 4)
    buf += _U32.pack(len(names))
    if names:
        _align(buf, 8)
    offset = len(buf)
    buf += bytes(8 * len(names))
    free = [(4, 12), (offset, len(buf))]
    for count in (n_velocity, n_effort):  # velocity, effort: empty in our files
        _align(buf, 4)
        buf += _U32.pack(count)
        if count:
            _align(buf, 8)
            free.append((len(buf), len(buf) + 8 * count))
            buf += bytes(8 * count)
    return _JointStateLayout(tuple(names), bytes(buf), offset, tuple(free))


@dataclass(frozen=True)
class _TfLayout:
    """Our TFMessage CDR layout: one transform parent -> child."""

    parent: str
    child: str
    template: bytes
    #: offset of the seven float64: translation xyz, rotation xyzw
    transform_offset: int

    @property
    def size(self) -> int:
        return len(self.template)


def _tf_layout(parent: str, child: str) -> _TfLayout:
    buf = bytearray(b"\x00\x01\x00\x00")
    buf += _U32.pack(1)
    buf += bytes(8)  # stamp at 8..16
    _put_string(buf, parent)
    _put_string(buf, child)
    _align(buf, 8)
    offset = len(buf)
    buf += bytes(56)
    return _TfLayout(parent, child, bytes(buf), offset)


class _CdrReader:
    """Minimal CDR reader (both byte orders) for the per-message fallback."""

    def __init__(self, data: bytes) -> None:
        if len(data) < 4:
            raise ValueError("CDR data shorter than its 4-byte header")
        self.data = data
        self.little = data[1] & 1 == 1
        self.pos = 4
        e = "<" if self.little else ">"
        self._u32 = struct.Struct(e + "I")
        self._i32 = struct.Struct(e + "i")
        self._f64 = struct.Struct(e + "d")
        self._e = e

    def _align(self, size: int) -> None:
        self.pos += -(self.pos - 4) % size

    def u32(self) -> int:
        self._align(4)
        (v,) = self._u32.unpack_from(self.data, self.pos)
        self.pos += 4
        return int(v)

    def i32(self) -> int:
        self._align(4)
        (v,) = self._i32.unpack_from(self.data, self.pos)
        self.pos += 4
        return int(v)

    def string(self) -> str:
        n = self.u32()
        if n == 0 or self.pos + n > len(self.data):
            raise ValueError("bad CDR string length")
        raw = self.data[self.pos : self.pos + n - 1]
        self.pos += n
        return raw.decode()

    def f64s(self, n: int) -> np.ndarray:
        if n == 0:
            return np.zeros(0)
        self._align(8)
        end = self.pos + 8 * n
        if end > len(self.data):
            raise ValueError("CDR float64 array runs past the message")
        out = np.frombuffer(self.data, dtype=self._e + "f8", count=n, offset=self.pos).astype(np.float64)
        self.pos = end
        return out

    def stamp_ns(self) -> int:
        sec = self.i32()
        nanosec = self.u32()
        return sec * _NS + nanosec


def _decode_joint_state(data: bytes) -> tuple[int, tuple[str, ...], np.ndarray]:
    r = _CdrReader(data)
    stamp = r.stamp_ns()
    r.string()  # frame_id
    names = tuple(r.string() for _ in range(r.u32()))
    positions = r.f64s(r.u32())
    if positions.shape[0] != len(names):
        raise ValueError(f"{len(names)} names but {positions.shape[0]} positions")
    return stamp, names, positions


def _joint_state_shape(data: bytes) -> tuple[str, int, int]:
    """frame_id and the velocity and effort counts of one JointState message."""
    r = _CdrReader(data)
    r.stamp_ns()
    frame_id = r.string()
    for _ in range(r.u32()):
        r.string()
    r.f64s(r.u32())
    n_velocity = r.u32()
    r.f64s(n_velocity)
    return frame_id, n_velocity, r.u32()


def _decode_tf(data: bytes) -> list[tuple[int, str, str, np.ndarray]]:
    r = _CdrReader(data)
    out = []
    for _ in range(r.u32()):
        stamp = r.stamp_ns()
        parent = r.string()
        child = r.string()
        out.append((stamp, parent, child, r.f64s(7)))
    return out


def _msgdef_fields(text: str) -> list[tuple[str, str]]:
    """(type, name) of the main message of a concatenated ros2msg definition."""
    main = re.split(r"^={10,}\s*$", text, maxsplit=1, flags=re.M)[0]
    fields = []
    for line in main.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        if len(parts) >= 2 and "=" not in parts[1]:
            fields.append((parts[0], parts[1]))
    return fields


def _is_standard(schema: _Schema, expected: list[tuple[str, str]]) -> bool:
    if schema.encoding != "ros2msg":
        return False
    try:
        got = _msgdef_fields(schema.data.decode())
    except UnicodeDecodeError:
        return False
    norm = [(t.replace("/msg/", "/"), n) for t, n in got]
    alt = [(t.replace("std_msgs/Header", "Header"), n) for t, n in expected]
    return norm == expected or norm == alt


# ---------------------------------------------------------------- writing
def _pack_string(text: str) -> bytes:
    raw = text.encode()
    return _U32.pack(len(raw)) + raw


def _pack_map(items: dict[str, str]) -> bytes:
    body = b"".join(_pack_string(k) + _pack_string(v) for k, v in items.items())
    return _U32.pack(len(body)) + body


def _record(opcode: int, body: bytes) -> bytes:
    return _REC_HEAD.pack(opcode, len(body)) + body


def _message_record(channel: int, sequence: int, log_time: int, data: bytes) -> bytes:
    return (
        _MSG_HEAD.pack(_OP_MESSAGE, 22 + len(data), channel, sequence & 0xFFFFFFFF, log_time, log_time) + data
    )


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
    """Write ``episode`` as one MCAP file (see the module docstring for the layout).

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


# ---------------------------------------------------------------- reading
@dataclass
class _Schema:
    id: int
    name: str
    encoding: str
    data: bytes


@dataclass
class _Channel:
    id: int
    topic: str
    message_encoding: str
    schema_id: int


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


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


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
                    self._partial_chunk(body, n)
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

    def _partial_chunk(self, body: int, n: int) -> None:
        """Recover the complete messages at the start of a half-written chunk."""
        buf = self.buf
        try:
            p = body + 28
            (clen,) = _U32.unpack_from(buf, p)
            compression = bytes(buf[p + 4 : p + 4 + clen]).decode()
            p += 4 + clen + 8
            if p >= n:
                return
            raw = bytes(buf[p:n])
            if compression == "":
                data = raw
            elif compression == "zstd":
                import zstandard

                data = zstandard.ZstdDecompressor().decompressobj().decompress(raw)
            elif compression == "lz4":
                import lz4.frame

                data = lz4.frame.LZ4FrameDecompressor().decompress(raw)
            else:
                return
        except Exception:  # noqa: BLE001 - whatever a cut-off chunk holds, recover what decodes
            return
        self._records(data, partial=True)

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
                except Exception as exc:  # noqa: BLE001 - any schema parse failure is the file's problem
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


def _read_string(data: Any, p: int) -> tuple[str, int]:
    (n,) = _U32.unpack_from(data, p)
    end = p + 4 + n
    if end > len(data):
        raise ValueError("string runs past its record")
    return bytes(data[p + 4 : end]).decode(), end


def _read_map(data: Any, p: int) -> tuple[dict[str, str], int]:
    (n,) = _U32.unpack_from(data, p)
    end = p + 4 + n
    p += 4
    out = {}
    while p < end:
        k, p = _read_string(data, p)
        v, p = _read_string(data, p)
        out[k] = v
    return out, end


# --------------------------------------------------------------- assembly
def _iso(t: float, tz: str = "UTC") -> str:
    try:
        from zoneinfo import ZoneInfo

        zone: Any = ZoneInfo(tz)
    except Exception:  # noqa: BLE001 - unknown zone names fall back to UTC
        zone = UTC
    return datetime.fromtimestamp(t, zone).isoformat(timespec="milliseconds")


def _first_bad_step(stamps: np.ndarray, *, strict: bool) -> int | None:
    if stamps.size < 2:
        return None
    d = np.diff(stamps)
    bad = np.flatnonzero(d <= 0 if strict else d < 0)
    return int(bad[0]) + 1 if bad.size else None


def _order(keys: np.ndarray, *arrays: np.ndarray) -> list[np.ndarray]:
    if keys.size > 1 and not np.all(np.diff(keys) > 0):
        idx = np.argsort(keys, kind="stable")
        return [a[idx] for a in arrays]
    return list(arrays)


def _joint_columns(
    blocks: list[tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray]],
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray, np.ndarray | None]:
    """Keys, stamps, names and positions of all joint-state messages.

    The last item is None when every message names the same joints; else the
    (N, J) mask of the entries a message published (the union of the names).
    """
    keys = np.concatenate([b[0] for b in blocks])
    stamps = np.concatenate([b[1] for b in blocks])
    first = blocks[0][2]
    published: np.ndarray | None = None
    if all(b[2] == first for b in blocks):
        names = first
        positions = np.concatenate([b[3] for b in blocks], axis=0)
        keys, stamps, positions = _order(keys, keys, stamps, positions)
    else:
        # Messages name different joints: take the union, carry each joint's last value.
        order: dict[str, int] = {}
        for b in blocks:
            for n in b[2]:
                order.setdefault(n, len(order))
        names = tuple(order)
        positions = np.full((stamps.shape[0], len(names)), np.nan)
        published = np.zeros(positions.shape, dtype=bool)
        row = 0
        for b in blocks:
            k = b[3].shape[0]
            cols = [order[n] for n in b[2]]
            positions[row : row + k, cols] = b[3]
            published[row : row + k, cols] = True
            row += k
        keys, stamps, positions, published = _order(keys, keys, stamps, positions, published)
    return keys, stamps, names, positions, published


def _fill_gaps(positions: np.ndarray, published: np.ndarray) -> np.ndarray:
    """Forward-fill the entries no message published, then back-fill the leading ones."""
    out = positions.copy()
    for j in range(out.shape[1]):
        col = out[:, j]
        missing = ~published[:, j]
        if not missing.any():
            continue
        idx = np.where(~missing, np.arange(col.size), 0)
        np.maximum.accumulate(idx, out=idx)
        col[:] = col[idx]
        first = np.flatnonzero(~missing)
        if first.size:
            col[: first[0]] = col[first[0]]
    return out


def _repair_joints(
    name: str,
    js_ns: np.ndarray,
    joint_names: tuple[str, ...],
    positions: np.ndarray,
    published: np.ndarray | None,
    repairs: list[str],
) -> tuple[tuple[str, ...], np.ndarray]:
    """Joint positions with NaN/inf filled as ``review-app import`` fills them (noted in ``repairs``).

    A joint without a single finite position is left out, as import leaves
    out a joint the log lacks; gaps between messages naming other joints are
    then carried over from the joint's last value.
    """
    finite = np.isfinite(positions)
    bad = ~finite if published is None else published & ~finite
    if bad.any():
        repair = fill_nonfinite((js_ns - js_ns[0]).astype(np.float64), positions, where=published)
        positions = repair.values
        counts = {joint_names[j]: int(repair.n_filled[j]) for j in np.flatnonzero(repair.n_filled)}
        if counts:
            i = int(np.flatnonzero(bad[:, repair.n_filled > 0].any(axis=1))[0])
            repairs.append(
                f"{name}: {TOPIC_JOINT_STATES}: {nonfinite_warning('joint positions', counts)} "
                f"(the first at {_where(js_ns, i)})"
            )
        if repair.empty.any():
            gone = [joint_names[j] for j in np.flatnonzero(repair.empty)]
            repairs.append(
                f"{name}: {TOPIC_JOINT_STATES}: not one finite position for {', '.join(gone)}: "
                "left out of the episode (the robot model holds them at their default value)"
            )
            keep = ~repair.empty
            joint_names = tuple(n for n, k in zip(joint_names, keep, strict=True) if k)
            positions = positions[:, keep]
            if published is not None:
                published = published[:, keep]
    if published is not None:
        positions = _fill_gaps(positions, published)
    return joint_names, positions


def _json_field(obj: Any, key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if not isinstance(obj, dict) or key not in obj:
        raise EpisodeFileError(f"{where}: missing field {key!r}")
    value = obj[key]
    if kind is float:
        kind = (int, float)
    if not isinstance(value, kind) or isinstance(value, bool):
        raise EpisodeFileError(f"{where}: field {key!r} has the wrong type ({type(value).__name__})")
    return value


def _json_list(obj: Any, key: str, where: str) -> tuple[str, ...]:
    value = _json_field(obj, key, list, where)
    if not all(isinstance(v, str) for v in value):
        raise EpisodeFileError(f"{where}: field {key!r} must be a list of strings")
    return tuple(value)


def _json_events(s: _Scan) -> dict[str, list[tuple[int, dict[str, Any]]]]:
    out: dict[str, list[tuple[int, dict[str, Any]]]] = {}
    for topic, msgs in s.json_msgs.items():
        msgs = sorted(msgs, key=lambda m: (m[0], m[2]))
        decoded = []
        for i, (_, log_time, _, data) in enumerate(msgs):
            try:
                obj = json.loads(data, parse_constant=_reject_constant)
            except (ValueError, UnicodeDecodeError) as exc:
                raise EpisodeFileError(f"{s.name}: {topic} message {i} is not valid JSON: {exc}") from None
            decoded.append((log_time, obj))
        out[topic] = decoded
    return out


def _event_time(obj: Any, log_time: int, where: str) -> float:
    if isinstance(obj, dict) and "t_ns" in obj:
        return _sec(_json_field(obj, "t_ns", int, where))
    return _sec(log_time)


def _assemble_events(
    s: _Scan,
) -> tuple[tuple[PlanStep, ...], tuple[ObjectState, ...], tuple[CausalEvent, ...], tuple[BaseTarget, ...]]:
    ev = _json_events(s)
    plan = []
    for i, (_, obj) in enumerate(ev.get(TOPIC_PLAN, [])):
        where = f"{s.name}: {TOPIC_PLAN} message {i}"
        t0 = _sec(_json_field(obj, "t_start_ns", int, where))
        t1 = _sec(_json_field(obj, "t_stop_ns", int, where))
        if t1 < t0:
            raise EpisodeFileError(f"{where}: plan step stops before it starts (time going backwards)")
        plan.append(
            PlanStep(
                name=_json_field(obj, "name", str, where),
                parameters=_json_list(obj, "parameters", where),
                t_start=t0,
                t_stop=t1,
                outcome=_json_field(obj, "outcome", str, where),
            )
        )
    objects = []
    for i, (log_time, obj) in enumerate(ev.get(TOPIC_OBJECTS, [])):
        try:  # fast path: a well-formed message of our own
            p = obj["position"]
            fields = (obj["name"], obj["facility"], obj["characteristic"], obj["held_by"], obj["kind"])
            t_ns = obj["t_ns"]
            if type(t_ns) is int and all(type(f) is str for f in fields):
                position = (float(p["x"]), float(p["y"]), float(p["z"]))
                objects.append(ObjectState(_sec(t_ns), fields[0], position, *fields[1:]))
                continue
        except (KeyError, TypeError, ValueError):
            pass
        where = f"{s.name}: {TOPIC_OBJECTS} message {i}"
        p = _json_field(obj, "position", dict, where)
        objects.append(
            ObjectState(
                t=_event_time(obj, log_time, where),
                name=_json_field(obj, "name", str, where),
                position=(
                    float(_json_field(p, "x", float, where)),
                    float(_json_field(p, "y", float, where)),
                    float(_json_field(p, "z", float, where)),
                ),
                facility=_json_field(obj, "facility", str, where),
                characteristic=_json_field(obj, "characteristic", str, where),
                held_by=obj.get("held_by", "") if isinstance(obj.get("held_by", ""), str) else "",
                kind=obj.get("kind", "") if isinstance(obj.get("kind", ""), str) else "",
            )
        )
    causal = []
    for i, (log_time, obj) in enumerate(ev.get(TOPIC_CAUSAL, [])):
        where = f"{s.name}: {TOPIC_CAUSAL} message {i}"
        causal.append(
            CausalEvent(
                t=_event_time(obj, log_time, where),
                event=_json_field(obj, "event", str, where),
                causes=_json_list(obj, "causes", where) if "causes" in obj else (),
            )
        )
    targets = []
    for i, (log_time, obj) in enumerate(ev.get(TOPIC_BASE_TARGET, [])):
        where = f"{s.name}: {TOPIC_BASE_TARGET} message {i}"
        targets.append(
            BaseTarget(
                t=_event_time(obj, log_time, where),
                x=float(_json_field(obj, "x", float, where)),
                y=float(_json_field(obj, "y", float, where)),
                theta=float(_json_field(obj, "theta", float, where)),
            )
        )
    return tuple(plan), tuple(objects), tuple(causal), tuple(targets)


def _where(stamps: np.ndarray, i: int) -> str:
    t = _sec(int(stamps[i]))
    rel = (int(stamps[i]) - int(stamps[0])) / 1e9
    return f"message {i} (t = {_iso(t)}, {rel:+.3f} s from the first)"


def _assemble(s: _Scan, robot: Robot | None) -> Episode:
    name = s.name
    topics = {c.topic for c in s.channels.values()}
    missing = [t for t in REQUIRED_TOPICS if t not in topics]
    if missing:
        if s.truncation:
            raise EpisodeFileError(
                f"{name} is truncated ({s.truncation}) before its channels were written: nothing to open"
            )
        present = ", ".join(sorted(topics)) or "none"
        raise EpisodeFileError(
            f"{name}: required channels missing: {', '.join(missing)} (channels present: {present})"
        )
    if not s.js_blocks:
        if s.truncation:
            raise EpisodeFileError(
                f"{name} is truncated ({s.truncation}) before its first joint state: nothing to open"
            )
        raise EpisodeFileError(f"{name}: no messages on {TOPIC_JOINT_STATES}")
    base_frame = s.frame or (s.meta or {}).get("base_frame") or s.base_frame or DEFAULT_BASE_FRAME
    if not s.tf_blocks:
        if s.truncation:
            raise EpisodeFileError(
                f"{name} is truncated ({s.truncation}) before its first base pose: nothing to open"
            )
        into = sorted(f"{p} -> {c}" for p, c in s.tf_pairs if c.lstrip("/") == base_frame)
        others = len(s.tf_pairs) - len(into)
        if not s.tf_pairs:
            seen = "no transforms at all"
        else:
            seen = f"into {base_frame}: {', '.join(into) or 'none'}; {others} other transform{'s' * (others != 1)}"
        raise EpisodeFileError(
            f"{name}: {TOPIC_TF} has no transform {MAP_FRAME} -> {base_frame} ({seen}); "
            "a recording with a longer transform chain imports with `review-app import`"
        )

    _, js_ns, joint_names, positions, published = _joint_columns(s.js_blocks)
    bad = _first_bad_step(js_ns, strict=True)
    if bad is not None:
        verb = "repeats the time of" if js_ns[bad] == js_ns[bad - 1] else "goes back in time from"
        raise EpisodeFileError(
            f"{name}: time going backwards in {TOPIC_JOINT_STATES}: {_where(js_ns, bad)} {verb} the message before, "
            f"by {(int(js_ns[bad - 1]) - int(js_ns[bad])) / 1e9:.9f} s"
        )
    repairs: list[str] = []
    joint_names, positions = _repair_joints(name, js_ns, joint_names, positions, published, repairs)

    tf_keys = np.concatenate([b[0] for b in s.tf_blocks])
    tf_ns = np.concatenate([b[1] for b in s.tf_blocks])
    xf = np.concatenate([b[2] for b in s.tf_blocks], axis=0)
    tf_ns, xf = _order(tf_keys, tf_ns, xf)
    bad = _first_bad_step(tf_ns, strict=False)
    if bad is not None:
        raise EpisodeFileError(
            f"{name}: time going backwards in {TOPIC_TF}: {_where(tf_ns, bad)} is "
            f"{(int(tf_ns[bad - 1]) - int(tf_ns[bad])) / 1e9:.9f} s before the message before"
        )
    # x, y and the rotation: a transform with any of them NaN or infinite is a gap.
    pose_ok = np.isfinite(xf[:, [0, 1, 3, 4, 5, 6]]).all(axis=1)
    if not pose_ok.any():
        raise EpisodeFileError(
            f"{name}: no usable base pose in {TOPIC_TF}: all {tf_ns.shape[0]:,} transforms "
            f"{MAP_FRAME} -> {base_frame} have NaN or infinite values"
        )

    warnings: list[str] = []
    dropped = 0
    if s.truncation and js_ns[-1] > tf_ns[-1]:
        keep = int(np.searchsorted(js_ns, tf_ns[-1], side="right"))
        if keep == 0:
            raise EpisodeFileError(
                f"{name} is truncated ({s.truncation}) before a joint state with a base pose: nothing to open"
            )
        dropped = js_ns.shape[0] - keep
        js_ns, positions = js_ns[:keep], positions[:keep]
    meta_items = s.meta or {}
    try:
        turns = _parse_turns(meta_items.get("base_yaw_turns", ""))
    except ValueError:
        raise EpisodeFileError(f"{name}: metadata base_yaw_turns is not a list of index:turns") from None
    wrapped = meta_items.get("base_yaw") == "wrapped"
    try:
        if pose_ok.all():
            yaw = _yaw_from_quaternion(xf[:, 3], xf[:, 4], xf[:, 5], xf[:, 6], turns=turns)
        else:
            kept = np.flatnonzero(pose_ok)
            # A turn noted at a gap counts from the next usable transform.
            kept_turns = {int(np.searchsorted(kept, i)): k for i, k in turns.items()}
            yaw = np.full(tf_ns.shape[0], np.nan)
            yaw[kept] = _yaw_from_quaternion(*(xf[kept, c] for c in (3, 4, 5, 6)), turns=kept_turns)
    except ValueError as exc:
        raise EpisodeFileError(f"{name}: {TOPIC_TF}: {exc}") from None
    pose = np.column_stack([xf[:, 0], xf[:, 1], yaw])
    if not pose_ok.all():
        pose = fill_nonfinite((tf_ns - tf_ns[0]).astype(np.float64), pose).values
        pose[:, 2] = _yaw_steps(pose[:, 2]).astype(np.float64) * YAW_STEP_RAD
        counts = {f"{MAP_FRAME} -> {base_frame}": int((~pose_ok).sum())}
        repairs.append(
            f"{name}: {TOPIC_TF}: {nonfinite_warning('base poses', counts)} "
            f"(the first at {_where(tf_ns, int(np.flatnonzero(~pose_ok)[0]))})"
        )
    if js_ns.shape == tf_ns.shape and np.array_equal(js_ns, tf_ns):
        base = pose
    else:
        # Different clocks (imports): interpolate the base pose onto the joint-state times.
        tq = (js_ns - js_ns[0]).astype(np.float64)
        tp = (tf_ns - js_ns[0]).astype(np.float64)
        if tp.size > 1:
            keep_tf = np.concatenate([[True], np.diff(tp) > 0])
            tp, pose = tp[keep_tf], pose[keep_tf]
        theta = np.interp(tq, tp, pose[:, 2])
        theta = _yaw_steps(theta).astype(np.float64) * YAW_STEP_RAD
        base = np.column_stack([np.interp(tq, tp, pose[:, 0]), np.interp(tq, tp, pose[:, 1]), theta])
    if wrapped:
        base[:, 2] = _wrap_steps(_yaw_steps(base[:, 2])).astype(np.float64) * YAW_STEP_RAD

    t = ns_to_seconds(js_ns)
    version = meta_items.get("format_version", FORMAT_VERSION)
    if s.meta is not None and version.split(".")[0] != FORMAT_VERSION.split(".")[0]:
        raise EpisodeFileError(
            f"{name}: written in episode format version {version}; this review_app reads version {FORMAT_VERSION}"
        )
    start_ns = meta_items.get("start_time_ns")
    try:
        start = _sec(int(start_ns)) if start_ns is not None else float(t[0])
    except ValueError:
        raise EpisodeFileError(f"{name}: metadata start_time_ns {start_ns!r} is not an integer") from None
    meta = EpisodeMeta(
        episode_id=meta_items.get("episode_id", Path(name).stem),
        robot=meta_items.get("robot", robot.name if robot is not None else ""),
        map=meta_items.get("map", ""),
        scene=meta_items.get("scene", ""),
        task=meta_items.get("task", ""),
        start_time=start,
        timezone=meta_items.get("timezone", "UTC"),
        source=meta_items.get("source", "mcap"),
    )
    plan, objects, causal, targets = _assemble_events(s)
    # Warnings the writer was given (an import's list of ignored or derived joints, say).
    try:
        recorded = json.loads(meta_items.get("warnings", "[]"))
    except json.JSONDecodeError:
        recorded = [f"{name}: metadata 'warnings' is not a JSON list; ignored"]
    warnings.extend(str(w) for w in recorded if str(w) not in warnings)
    warnings.extend(w for w in repairs if w not in warnings)

    if s.truncation:
        n_msgs = sum(s.counts.values())
        duration = (int(js_ns[-1]) - int(js_ns[0])) / 1e9
        text = (
            f"{name} is truncated ({s.truncation}); recovered {n_msgs:,} complete messages: "
            f"{js_ns.shape[0]:,} joint-state samples, {duration:.2f} s, up to {_iso(float(t[-1]), meta.timezone)}"
        )
        if dropped:
            text += f" ({dropped} last joint state{'s' if dropped > 1 else ''} without a base pose dropped)"
        warnings.append(text)
    if robot is not None:
        from review_app.robot import joint_report

        report = joint_report(robot, joint_names)
        warnings.extend(f"{name}: {w}" for w in (report.refusal(), *report.warnings()) if w)
    return Episode(
        meta=meta,
        t=t,
        joint_names=joint_names,
        joint_positions=positions,
        base_poses=base,
        plan=plan,
        objects=objects,
        causal=causal,
        base_targets=targets,
        warnings=tuple(warnings),
    )


def _scan(path: str | Path, robot: Robot | None) -> tuple[_Scan, Episode]:
    path = Path(path)
    name = path.name
    try:
        f = path.open("rb")
    except OSError as exc:
        raise EpisodeFileError(f"cannot open episode file {path}: {exc.strerror or exc}") from None
    with f:
        size = os.fstat(f.fileno()).st_size
        if size == 0:
            raise EpisodeFileError(f"{name} is empty (0 bytes): not an MCAP episode file")
        buf: Any
        try:
            buf = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        except (OSError, ValueError):  # not mappable (a pipe, some network file systems)
            buf = _Bytes(f.read())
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


def read_episode(path: str | Path, *, robot: Robot | None = None) -> Episode:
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


def episode_summary(path: str | Path) -> dict[str, Any]:
    """What ``review-app info`` shows: metadata, duration, joints, channels, plan, warnings."""
    return read_episode_summary(path)[1]


def read_episode_summary(path: str | Path) -> tuple[Episode, dict[str, Any]]:
    """The episode and its :func:`episode_summary`, from one read of the file."""
    scan, ep = _scan(path, None)
    return ep, _summary(path, scan, ep)


def _summary(path: str | Path, scan: _Scan, ep: Episode) -> dict[str, Any]:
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
        "start_time_iso": _iso(ep.meta.start_time, ep.meta.timezone),
        "first_sample_iso": _iso(t0, ep.meta.timezone),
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
