"""The episode file's format: version, topics, frames, MCAP opcodes, and the schemas of its channels.

Both ROS 2 schemas carry the full concatenated message definition, so
standard decoders (``mcap_ros2``, Foxglove) decode them; the JSON channels
carry JSON schemas (times as integer nanoseconds).
"""

from __future__ import annotations

import math
import struct
from typing import Any

from review_app.episode.model import OUTCOMES

__all__ = [
    "FORMAT_VERSION",
    "JSON_SCHEMAS",
    "METADATA_NAME",
    "REQUIRED_TOPICS",
    "TOPICS",
    "YAW_STEP_RAD",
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
