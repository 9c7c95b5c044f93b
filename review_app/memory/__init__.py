"""The episodic memory: the paper's records, segmentation of episodes into them, the store, ingest."""

from __future__ import annotations

from typing import TYPE_CHECKING

from review_app.faces import lazy_face

if TYPE_CHECKING:
    from .bookmarks import Bookmark as Bookmark
    from .bookmarks import UnknownBookmarkError as UnknownBookmarkError
    from .bookmarks import reviewer_name as reviewer_name
    from .grasps import UNKNOWN_OBJECT as UNKNOWN_OBJECT
    from .ingest import IngestReport as IngestReport
    from .ingest import PreparedEpisode as PreparedEpisode
    from .ingest import ingest_episode as ingest_episode
    from .ingest import ingest_records as ingest_records
    from .ingest import prepare_episode as prepare_episode
    from .ingest import store_prepared as store_prepared
    from .links import object_links as object_links
    from .logline import format_record as format_record
    from .logline import format_time as format_time
    from .logline import parse_record as parse_record
    from .logline import parse_time as parse_time
    from .logline import read_log as read_log
    from .logline import write_log as write_log
    from .motion import SegmentParams as SegmentParams
    from .postgres import is_memory_url as is_memory_url
    from .postgres import memory_location as memory_location
    from .reader import MemoryReader as MemoryReader
    from .records import RECORD_TYPES as RECORD_TYPES
    from .records import ActionRecord as ActionRecord
    from .records import EndEffectorRecord as EndEffectorRecord
    from .records import GraspRecord as GraspRecord
    from .records import PlatformRecord as PlatformRecord
    from .records import Record as Record
    from .records import record_from_dict as record_from_dict
    from .records import record_to_dict as record_to_dict
    from .schema import APPLICATION_ID as APPLICATION_ID
    from .schema import SCHEMA_VERSION as SCHEMA_VERSION
    from .segment import segment_episode as segment_episode
    from .segment import sort_records as sort_records
    from .store import EpisodeInfo as EpisodeInfo
    from .store import Memory as Memory
    from .store import StoredCausalEvent as StoredCausalEvent
    from .transfer import copy_memory as copy_memory
    from .validation import EpisodeCheck as EpisodeCheck
    from .validation import check_episode as check_episode
    from .validation import kitchen_for as kitchen_for
    from .validation import robot_for as robot_for
    from .validation import validate_for_ingest as validate_for_ingest

__all__ = [
    "APPLICATION_ID",
    "ActionRecord",
    "Bookmark",
    "EndEffectorRecord",
    "EpisodeCheck",
    "EpisodeInfo",
    "GraspRecord",
    "IngestReport",
    "Memory",
    "MemoryReader",
    "PlatformRecord",
    "PreparedEpisode",
    "RECORD_TYPES",
    "Record",
    "SCHEMA_VERSION",
    "SegmentParams",
    "StoredCausalEvent",
    "UNKNOWN_OBJECT",
    "UnknownBookmarkError",
    "check_episode",
    "copy_memory",
    "format_record",
    "format_time",
    "ingest_episode",
    "ingest_records",
    "is_memory_url",
    "kitchen_for",
    "memory_location",
    "object_links",
    "parse_record",
    "parse_time",
    "prepare_episode",
    "read_log",
    "record_from_dict",
    "record_to_dict",
    "reviewer_name",
    "robot_for",
    "segment_episode",
    "sort_records",
    "store_prepared",
    "validate_for_ingest",
    "write_log",
]

# Each name is imported from its module on first use (PEP 562), so importing the
# package costs nothing until a name is used.
__getattr__, __dir__ = lazy_face(
    __name__,
    {
        ".bookmarks": ("Bookmark", "UnknownBookmarkError", "reviewer_name"),
        ".grasps": ("UNKNOWN_OBJECT",),
        ".ingest": (
            "IngestReport",
            "PreparedEpisode",
            "ingest_episode",
            "ingest_records",
            "prepare_episode",
            "store_prepared",
        ),
        ".links": ("object_links",),
        ".logline": ("format_record", "format_time", "parse_record", "parse_time", "read_log", "write_log"),
        ".motion": ("SegmentParams",),
        ".postgres": ("is_memory_url", "memory_location"),
        ".reader": ("MemoryReader",),
        ".records": (
            "RECORD_TYPES",
            "ActionRecord",
            "EndEffectorRecord",
            "GraspRecord",
            "PlatformRecord",
            "Record",
            "record_from_dict",
            "record_to_dict",
        ),
        ".schema": ("APPLICATION_ID", "SCHEMA_VERSION"),
        ".segment": ("segment_episode", "sort_records"),
        ".store": ("EpisodeInfo", "Memory", "StoredCausalEvent"),
        ".transfer": ("copy_memory",),
        ".validation": ("EpisodeCheck", "check_episode", "kitchen_for", "robot_for", "validate_for_ingest"),
    },
    __all__,
)
