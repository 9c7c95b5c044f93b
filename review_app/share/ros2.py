"""ROS 2 messages the Foxglove export writes: ``sensor_msgs/msg/JointState`` and ``tf2_msgs/msg/TFMessage``.

Encoded as little-endian CDR (XCDR1, the ROS 2 default) with the full concatenated
message definitions as ``ros2msg`` schemas, so Foxglove and the standard
``mcap_ros2`` decoder read them.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np

__all__ = [
    "JOINT_STATE",
    "JOINT_STATE_MSGDEF",
    "TF_MESSAGE",
    "TF_MESSAGE_MSGDEF",
    "joint_state_cdr",
    "tf_message_cdr",
]

JOINT_STATE = "sensor_msgs/msg/JointState"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"

_SEP = "=" * 80 + "\n"
_TIME = "int32 sec\nuint32 nanosec\n"
_HEADER = "builtin_interfaces/Time stamp\nstring frame_id\n"

JOINT_STATE_MSGDEF = (
    "std_msgs/Header header\n\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n"
    f"{_SEP}MSG: std_msgs/Header\n{_HEADER}"
    f"{_SEP}MSG: builtin_interfaces/Time\n{_TIME}"
)
TF_MESSAGE_MSGDEF = (
    "geometry_msgs/TransformStamped[] transforms\n"
    f"{_SEP}MSG: geometry_msgs/TransformStamped\n"
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n"
    f"{_SEP}MSG: std_msgs/Header\n{_HEADER}"
    f"{_SEP}MSG: builtin_interfaces/Time\n{_TIME}"
    f"{_SEP}MSG: geometry_msgs/Transform\n"
    "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n"
    f"{_SEP}MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
    f"{_SEP}MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"
)

_ENCAPSULATION = b"\x00\x01\x00\x00"  # CDR, little endian


class _Cdr:
    """A CDR byte buffer; alignment counts from after the 4-byte encapsulation header."""

    def __init__(self) -> None:
        self.parts: list[bytes] = [_ENCAPSULATION]
        self.size = 0

    def _align(self, n: int) -> None:
        pad = (-self.size) % n
        if pad:
            self.parts.append(b"\x00" * pad)
            self.size += pad

    def raw(self, data: bytes, align: int) -> None:
        self._align(align)
        self.parts.append(data)
        self.size += len(data)

    def u32(self, value: int) -> None:
        self.raw(struct.pack("<I", value), 4)

    def stamp(self, ns: int) -> None:
        self.raw(struct.pack("<iI", ns // 1_000_000_000, ns % 1_000_000_000), 4)

    def string(self, text: str) -> None:
        data = text.encode("utf-8") + b"\x00"
        self.u32(len(data))
        self.raw(data, 1)

    def f64s(self, values: np.ndarray) -> None:
        self.raw(np.ascontiguousarray(values, dtype="<f8").tobytes(), 8)

    def bytes(self) -> bytes:
        return b"".join(self.parts)


def joint_state_cdr(stamp_ns: int, names: Sequence[str], positions: np.ndarray) -> bytes:
    """A JointState with ``names`` and ``positions`` (no velocities or efforts)."""
    w = _Cdr()
    w.stamp(stamp_ns)
    w.string("")
    w.u32(len(names))
    for name in names:
        w.string(name)
    w.u32(len(positions))
    w.f64s(np.asarray(positions))
    w.u32(0)
    w.u32(0)
    return w.bytes()


def tf_message_cdr(
    stamp_ns: int, frames: Sequence[tuple[str, str]], translations: np.ndarray, quaternions_xyzw: np.ndarray
) -> bytes:
    """A TFMessage: one transform per ``(parent, child)`` frame pair, translation and rotation ``xyzw``."""
    w = _Cdr()
    w.u32(len(frames))
    for (parent, child), t, q in zip(frames, translations, quaternions_xyzw, strict=True):
        w.stamp(stamp_ns)
        w.string(parent)
        w.string(child)
        w.f64s(np.concatenate([t, q]))
    return w.bytes()
