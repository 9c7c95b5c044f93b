"""The ROS 2 CDR codec of the two CDR channels: JointState and TFMessage.

The writer fills templates of our own layout (:func:`_joint_state_layout`,
:func:`_tf_layout`), which the reader also decodes in bulk; other layouts go
through the per-message :class:`_CdrReader`, or the standard ``mcap_ros2``
decoder when a schema is not the standard definition (:func:`_is_standard`).
"""

from __future__ import annotations

import re
import struct
from dataclasses import dataclass

import numpy as np

from .format import _NS, _U32
from .records import _Schema

__all__: list[str] = []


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
