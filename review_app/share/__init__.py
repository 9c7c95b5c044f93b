"""Share what was found: the other viewers' formats (Foxglove MCAP, Rerun .rrd) and narrated clips."""

from __future__ import annotations

from .clip import ClipReport as ClipReport
from .clip import ClipSettings as ClipSettings
from .clip import ReplayRenderer as ReplayRenderer
from .clip import clip_camera as clip_camera
from .clip import frame_times as frame_times
from .clip import render_clip as render_clip
from .export_report import MAP_FRAME as MAP_FRAME
from .export_report import ExportReport as ExportReport
from .foxglove import FOXGLOVE_TOPICS as FOXGLOVE_TOPICS
from .foxglove import bookmark_metadata as bookmark_metadata
from .foxglove import segment_metadata as segment_metadata
from .foxglove import write_foxglove_mcap as write_foxglove_mcap
from .geometry import RobotGeometry as RobotGeometry
from .geometry import robot_geometry as robot_geometry
from .inputs import ShareInputs as ShareInputs
from .inputs import load_share_inputs as load_share_inputs
from .motion import EpisodeMotion as EpisodeMotion
from .motion import LinkTree as LinkTree
from .motion import link_tree as link_tree
from .narration import Cue as Cue
from .narration import clip_cues as clip_cues
from .narration import clip_srt as clip_srt
from .narration import episode_segments as episode_segments
from .narration import levels_text as levels_text
from .raster import Camera as Camera
from .raster import Canvas as Canvas
from .rerun_rrd import RERUN_TIMELINE as RERUN_TIMELINE
from .rerun_rrd import rerun_entities as rerun_entities
from .rerun_rrd import write_rerun_recording as write_rerun_recording

__all__ = [
    "Camera",
    "Canvas",
    "ClipReport",
    "ClipSettings",
    "Cue",
    "EpisodeMotion",
    "ExportReport",
    "FOXGLOVE_TOPICS",
    "LinkTree",
    "MAP_FRAME",
    "RERUN_TIMELINE",
    "ReplayRenderer",
    "RobotGeometry",
    "ShareInputs",
    "bookmark_metadata",
    "clip_camera",
    "clip_cues",
    "clip_srt",
    "episode_segments",
    "frame_times",
    "levels_text",
    "link_tree",
    "load_share_inputs",
    "render_clip",
    "rerun_entities",
    "robot_geometry",
    "segment_metadata",
    "write_foxglove_mcap",
    "write_rerun_recording",
]
