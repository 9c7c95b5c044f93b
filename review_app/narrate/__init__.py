"""Verbalization: levels, information fusion, templates, narration segments, transcripts."""

from __future__ import annotations

from .fusion import COMPASS as COMPASS
from .fusion import REGIONS as REGIONS
from .fusion import Facing as Facing
from .fusion import FusionConfig as FusionConfig
from .fusion import GraspFacts as GraspFacts
from .fusion import Landmark as Landmark
from .fusion import ObjectInstance as ObjectInstance
from .fusion import ObjectMap as ObjectMap
from .fusion import PlatformFacts as PlatformFacts
from .fusion import TcpFacts as TcpFacts
from .fusion import angular_distance as angular_distance
from .fusion import base_tendency as base_tendency
from .fusion import compass as compass
from .fusion import fuse_grasps as fuse_grasps
from .fusion import fuse_platforms as fuse_platforms
from .fusion import fuse_tcp as fuse_tcp
from .fusion import heading_target as heading_target
from .fusion import nearest_facility as nearest_facility
from .fusion import nearest_mark as nearest_mark
from .fusion import region as region
from .fusion import tcp_tendency as tcp_tendency
from .fusion import wrap_angle as wrap_angle
from .narrator import LEVEL_RANGE as LEVEL_RANGE
from .narrator import PRIMITIVE_TYPES as PRIMITIVE_TYPES
from .narrator import Highlight as Highlight
from .narrator import Levels as Levels
from .narrator import NarrationQuery as NarrationQuery
from .narrator import Segment as Segment
from .narrator import TaskRule as TaskRule
from .narrator import available_languages as available_languages
from .narrator import format_number as format_number
from .narrator import load_task_rules as load_task_rules
from .narrator import narrate_query as narrate_query
from .narrator import narrate_records as narrate_records
from .transcripts import FORMATS as FORMATS
from .transcripts import LOG_SCHEMA as LOG_SCHEMA
from .transcripts import MIN_CUE_S as MIN_CUE_S
from .transcripts import NARRATION_TOPIC as NARRATION_TOPIC
from .transcripts import episode_start_for as episode_start_for
from .transcripts import query_transcript as query_transcript
from .transcripts import render_transcript as render_transcript
from .transcripts import transcript_title as transcript_title

__all__ = [
    "COMPASS",
    "FORMATS",
    "Facing",
    "FusionConfig",
    "GraspFacts",
    "Highlight",
    "LEVEL_RANGE",
    "LOG_SCHEMA",
    "Landmark",
    "Levels",
    "MIN_CUE_S",
    "NARRATION_TOPIC",
    "NarrationQuery",
    "ObjectInstance",
    "ObjectMap",
    "PRIMITIVE_TYPES",
    "PlatformFacts",
    "REGIONS",
    "Segment",
    "TaskRule",
    "TcpFacts",
    "angular_distance",
    "available_languages",
    "base_tendency",
    "compass",
    "episode_start_for",
    "format_number",
    "fuse_grasps",
    "fuse_platforms",
    "fuse_tcp",
    "heading_target",
    "load_task_rules",
    "narrate_query",
    "narrate_records",
    "nearest_facility",
    "nearest_mark",
    "query_transcript",
    "region",
    "render_transcript",
    "tcp_tendency",
    "transcript_title",
    "wrap_angle",
]
