"""Verbalization: levels and queries, fusion of records with the maps, content selection,
aggregation, templates, narration segments, transcripts."""

from __future__ import annotations

from .fusion import FusionConfig as FusionConfig
from .fusion import GraspFacts as GraspFacts
from .fusion import PlatformFacts as PlatformFacts
from .fusion import TcpFacts as TcpFacts
from .fusion import fuse_grasps as fuse_grasps
from .fusion import fuse_platforms as fuse_platforms
from .fusion import fuse_tcp as fuse_tcp
from .language import available_languages as available_languages
from .language import format_number as format_number
from .levels import LEVEL_RANGE as LEVEL_RANGE
from .levels import PRIMITIVE_TYPES as PRIMITIVE_TYPES
from .levels import Highlight as Highlight
from .levels import Levels as Levels
from .levels import NarrationQuery as NarrationQuery
from .levels import Segment as Segment
from .narrator import narrate_query as narrate_query
from .narrator import narrate_records as narrate_records
from .tasks import TaskRule as TaskRule
from .tasks import load_task_rules as load_task_rules
from .transcripts import FORMATS as FORMATS
from .transcripts import LOG_SCHEMA as LOG_SCHEMA
from .transcripts import MIN_CUE_S as MIN_CUE_S
from .transcripts import NARRATION_TOPIC as NARRATION_TOPIC
from .transcripts import episode_start_for as episode_start_for
from .transcripts import query_transcript as query_transcript
from .transcripts import render_transcript as render_transcript
from .transcripts import transcript_title as transcript_title

__all__ = [
    "FORMATS",
    "FusionConfig",
    "GraspFacts",
    "Highlight",
    "LEVEL_RANGE",
    "LOG_SCHEMA",
    "Levels",
    "MIN_CUE_S",
    "NARRATION_TOPIC",
    "NarrationQuery",
    "PRIMITIVE_TYPES",
    "PlatformFacts",
    "Segment",
    "TaskRule",
    "TcpFacts",
    "available_languages",
    "episode_start_for",
    "format_number",
    "fuse_grasps",
    "fuse_platforms",
    "fuse_tcp",
    "load_task_rules",
    "narrate_query",
    "narrate_records",
    "query_transcript",
    "render_transcript",
    "transcript_title",
]
