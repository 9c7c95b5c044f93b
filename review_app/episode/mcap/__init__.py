"""The native episode file: one MCAP file per episode that Foxglove opens.

Layout (MCAP profile ``ros2``):

* ``/joint_states``: ``sensor_msgs/msg/JointState`` as ROS 2 CDR, one message
  per sample, ``header.stamp`` = sample time, ``position`` = the joint values.
* ``/tf``: ``tf2_msgs/msg/TFMessage`` with one transform ``map`` -> base frame
  (``base_footprint`` for the PR2), yaw as a quaternion, same stamps.
* ``/plan`` (:class:`PlanStep`, logged at its ``t_stop``), ``/objects``
  (:class:`ObjectState`), ``/causal`` (:class:`CausalEvent`), ``/base_target``
  (:class:`BaseTarget`): JSON messages with JSON-schema schemas; times are
  integer nanoseconds (``t_ns``, ``t_start_ns``, ``t_stop_ns``) and each
  message's MCAP ``sequence`` is its index in the episode, so order survives.
* A metadata record ``review_app.episode``: the :class:`EpisodeMeta` fields
  (``start_time`` as ``start_time_ns``), ``base_frame``, ``base_yaw``
  (``wrapped`` or ``continuous``, with ``base_yaw_turns``) and
  ``format_version``.

Both ROS 2 schemas carry the full concatenated message definition, so
standard decoders (``mcap_ros2``, Foxglove) decode them.

**Exactness.** Times are float epoch seconds in an :class:`Episode` and
integer nanoseconds in the file (each time rounded to the nearest ns). Yaw is
stored as a quaternion and read back on a grid of ``2*pi / 2**34`` rad
(3.7e-10 rad); the metadata says whether the episode kept it wrapped into
[-pi, pi] (read back in [-pi, pi)) or continuous (unwrapped; whole turns
that unwrapping cannot recover are listed), so the numbers come back as they
were. So
``read(write(e))`` equals ``e`` up to that one rounding (exactly, for epoch
times, which float64 holds to 0.24 us anyway), and it is idempotent:
``write(read(write(e)))`` is byte for byte ``write(e)``.

**Reading** walks the file from the start, so a recording cut off by a crash
(no summary, no footer, a half-written last chunk) opens up to its last
complete message, with a warning in :attr:`Episode.warnings`. Joint states and
transforms in our own CDR layout are decoded in bulk with numpy; other
layouts fall back to a per-message decoder (the standard ``mcap_ros2`` one
when the schema is not the standard definition). NaN and infinite joint
positions and base poses are filled from their neighbours, as
``review-app import`` fills them (:func:`review_app.episode.model.fill_nonfinite`),
and listed in the warnings. Files that cannot be an episode raise
:class:`EpisodeFileError` naming the problem.

**Where things are.** :mod:`.format` (version, topics, opcodes, schemas),
:mod:`.units` (nanoseconds and the yaw grid), :mod:`.records` (MCAP record
framing), :mod:`.codec` (ROS 2 CDR), :mod:`.writer`, :mod:`.walker` (one pass
over the records), :mod:`.assembly` (the scan into an :class:`Episode`),
:mod:`.recovery` (truncated files), :mod:`.reader` (the entry points) and
:mod:`.stream` (random access by time through the chunk index).
"""

from __future__ import annotations

from .format import FORMAT_VERSION as FORMAT_VERSION
from .format import JSON_SCHEMAS as JSON_SCHEMAS
from .format import METADATA_NAME as METADATA_NAME
from .format import REQUIRED_TOPICS as REQUIRED_TOPICS
from .format import TOPICS as TOPICS
from .format import YAW_STEP_RAD as YAW_STEP_RAD
from .reader import episode_summary as episode_summary
from .reader import read_episode as read_episode
from .reader import read_episode_summary as read_episode_summary
from .storage import EpisodeURL as EpisodeURL
from .storage import episode_location as episode_location
from .stream import EpisodeStream as EpisodeStream
from .stream import EpisodeWindow as EpisodeWindow
from .stream import Frame as Frame
from .stream import open_episode_stream as open_episode_stream
from .units import ns_to_seconds as ns_to_seconds
from .units import seconds_to_ns as seconds_to_ns
from .writer import write_episode as write_episode

__all__ = [
    "EpisodeStream",
    "EpisodeURL",
    "EpisodeWindow",
    "FORMAT_VERSION",
    "Frame",
    "JSON_SCHEMAS",
    "METADATA_NAME",
    "REQUIRED_TOPICS",
    "TOPICS",
    "YAW_STEP_RAD",
    "episode_location",
    "episode_summary",
    "ns_to_seconds",
    "open_episode_stream",
    "read_episode",
    "read_episode_summary",
    "seconds_to_ns",
    "write_episode",
]
