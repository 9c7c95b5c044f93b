"""An episode in memory (columnar arrays) and its native MCAP file format."""

from __future__ import annotations

from typing import TYPE_CHECKING

from review_app.faces import lazy_face

if TYPE_CHECKING:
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
    from .model import Episode as Episode
    from .model import Repair as Repair
    from .model import fill_nonfinite as fill_nonfinite
    from .model import nonfinite_warning as nonfinite_warning
    from .model import readonly as readonly
    from .overview import EpisodeOverview as EpisodeOverview
    from .overview import episode_overview as episode_overview
    from .overview import overview_path as overview_path
    from .overview import read_overview as read_overview
    from .overview import write_overview as write_overview
    from .values import OUTCOMES as OUTCOMES
    from .values import BaseTarget as BaseTarget
    from .values import CausalEvent as CausalEvent
    from .values import EpisodeMeta as EpisodeMeta
    from .values import ObjectState as ObjectState
    from .values import PlanStep as PlanStep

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

# Each name is imported from its module on first use (PEP 562), so importing the
# package costs nothing until a name is used.
__getattr__, __dir__ = lazy_face(
    __name__,
    {
        ".mcap": (
            "FORMAT_VERSION",
            "JSON_SCHEMAS",
            "METADATA_NAME",
            "REQUIRED_TOPICS",
            "TOPICS",
            "YAW_STEP_RAD",
            "EpisodeStream",
            "EpisodeURL",
            "EpisodeWindow",
            "Frame",
            "episode_location",
            "episode_summary",
            "ns_to_seconds",
            "open_episode_stream",
            "read_episode",
            "read_episode_summary",
            "seconds_to_ns",
            "write_episode",
        ),
        ".model": (
            "Episode",
            "Repair",
            "fill_nonfinite",
            "nonfinite_warning",
            "readonly",
        ),
        ".overview": (
            "EpisodeOverview",
            "episode_overview",
            "overview_path",
            "read_overview",
            "write_overview",
        ),
        ".values": ("OUTCOMES", "BaseTarget", "CausalEvent", "EpisodeMeta", "ObjectState", "PlanStep"),
    },
    __all__,
)
