"""Import a ROS log (ROS 1 ``.bag``, ROS 2 bag folder, plain MCAP) as an Episode.

No ROS installation is needed: ``rosbags`` reads ROS 1 bags and ROS 2 sqlite3
bags, ``mcap`` reads MCAP files (ROS 2 bags with mcap storage, and MCAP written
by other tools). Message types are registered from the definitions stored in
the log, so custom types (``pr2_msgs/PressureState``) and old ones
(``tf/tfMessage``, ``roslib/Header``) decode; a type the log does not define
falls back to the standard ROS type of that name.

A topic-mapping config (``data/topics/pr2.toml`` by default) names the
joint-state topic, where the base pose comes from and the gripper signals. The
joint-state header stamps are the sample clock; the base pose is interpolated
onto it. Everything the import could not use, fix or find is listed in the
report and the episode's warnings: nothing is dropped silently.

Where things are: :mod:`.topics` (the topic mapping), :mod:`.bags` (the
messages of each log format), :mod:`.decode` (message types and decoding),
:mod:`.series` (joints and base pose on one clock), :mod:`.importer`
(:func:`import_rosbag`).
"""

from __future__ import annotations

from .bags import detect_format as detect_format
from .importer import import_rosbag as import_rosbag
from .topics import BASE_SOURCES as BASE_SOURCES
from .topics import GripperSignal as GripperSignal
from .topics import TopicConfig as TopicConfig
from .topics import default_topic_config_path as default_topic_config_path
from .topics import load_topic_config as load_topic_config

__all__ = [
    "BASE_SOURCES",
    "GripperSignal",
    "TopicConfig",
    "default_topic_config_path",
    "detect_format",
    "import_rosbag",
    "load_topic_config",
]
