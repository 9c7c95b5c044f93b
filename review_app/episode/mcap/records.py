"""MCAP records: how strings, maps and records are framed, and the schema and channel definitions."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .format import _MSG_HEAD, _OP_MESSAGE, _REC_HEAD, _U32

__all__: list[str] = []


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
