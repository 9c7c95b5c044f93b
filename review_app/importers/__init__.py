"""Real logs into episodes: ROS 1 / ROS 2 bags, foreign MCAP files, ALFRED episodes."""

from __future__ import annotations

from .alfred import ALFRED_INTERACTIONS as ALFRED_INTERACTIONS
from .alfred import ALFRED_NAVIGATION as ALFRED_NAVIGATION
from .alfred import AlfredConfig as AlfredConfig
from .alfred import import_alfred as import_alfred
from .alfred import load_alfred_config as load_alfred_config
from .alfred import read_traj_data as read_traj_data
from .report import ImportReport as ImportReport
from .report import ImportResult as ImportResult
from .ros import BASE_SOURCES as BASE_SOURCES
from .ros import GripperSignal as GripperSignal
from .ros import TopicConfig as TopicConfig
from .ros import default_topic_config_path as default_topic_config_path
from .ros import detect_format as detect_format
from .ros import import_rosbag as import_rosbag
from .ros import load_topic_config as load_topic_config

__all__ = [
    "ALFRED_INTERACTIONS",
    "ALFRED_NAVIGATION",
    "AlfredConfig",
    "BASE_SOURCES",
    "GripperSignal",
    "ImportReport",
    "ImportResult",
    "TopicConfig",
    "default_topic_config_path",
    "detect_format",
    "import_alfred",
    "import_rosbag",
    "load_alfred_config",
    "load_topic_config",
    "read_traj_data",
]
