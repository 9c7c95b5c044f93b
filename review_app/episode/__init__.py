"""An episode in memory (columnar arrays) and its native MCAP file format."""

from __future__ import annotations

from .mcap import FORMAT_VERSION as FORMAT_VERSION
from .mcap import JSON_SCHEMAS as JSON_SCHEMAS
from .mcap import METADATA_NAME as METADATA_NAME
from .mcap import REQUIRED_TOPICS as REQUIRED_TOPICS
from .mcap import TOPICS as TOPICS
from .mcap import YAW_STEP_RAD as YAW_STEP_RAD
from .mcap import EpisodeStream as EpisodeStream
from .mcap import EpisodeURL as EpisodeURL
from .mcap import EpisodeWindow as EpisodeWindow
from .mcap import Frame as Frame
from .mcap import episode_location as episode_location
from .mcap import episode_summary as episode_summary
from .mcap import ns_to_seconds as ns_to_seconds
from .mcap import open_episode_stream as open_episode_stream
from .mcap import read_episode as read_episode
from .mcap import read_episode_summary as read_episode_summary
from .mcap import seconds_to_ns as seconds_to_ns
from .mcap import write_episode as write_episode
from .model import OUTCOMES as OUTCOMES
from .model import BaseTarget as BaseTarget
from .model import CausalEvent as CausalEvent
from .model import Episode as Episode
from .model import EpisodeMeta as EpisodeMeta
from .model import ObjectState as ObjectState
from .model import PlanStep as PlanStep
from .model import Repair as Repair
from .model import fill_nonfinite as fill_nonfinite
from .model import nonfinite_warning as nonfinite_warning
from .model import readonly as readonly
from .overview import EpisodeOverview as EpisodeOverview
from .overview import episode_overview as episode_overview
from .overview import overview_path as overview_path
from .overview import read_overview as read_overview
from .overview import write_overview as write_overview

__all__ = [
    "BaseTarget",
    "EpisodeURL",
    "episode_location",
    "CausalEvent",
    "Episode",
    "EpisodeMeta",
    "EpisodeOverview",
    "EpisodeStream",
    "EpisodeWindow",
    "FORMAT_VERSION",
    "Frame",
    "JSON_SCHEMAS",
    "METADATA_NAME",
    "OUTCOMES",
    "ObjectState",
    "PlanStep",
    "REQUIRED_TOPICS",
    "Repair",
    "TOPICS",
    "YAW_STEP_RAD",
    "episode_overview",
    "episode_summary",
    "fill_nonfinite",
    "nonfinite_warning",
    "ns_to_seconds",
    "open_episode_stream",
    "overview_path",
    "read_episode",
    "read_episode_summary",
    "read_overview",
    "readonly",
    "seconds_to_ns",
    "write_episode",
    "write_overview",
]
