"""The 3D review app in the browser (viser): the only package that imports viser."""

from __future__ import annotations

from .app import EPISODE_STATE_FORMATS as EPISODE_STATE_FORMATS
from .app import PLAY_SPEEDS as PLAY_SPEEDS
from .app import ReviewApp as ReviewApp
from .app import Session as Session
from .app import check_port as check_port
from .app import start_app as start_app
from .app import start_error_page as start_error_page
from .markup import html_text as html_text
from .markup import md as md
from .narration_bridge import NarrationSource as NarrationSource
from .narration_bridge import narration_query as narration_query
from .narration_bridge import narration_source as narration_source
from .narration_bridge import provenance_highlight as provenance_highlight
from .replay import LinkPoses as LinkPoses
from .replay import Replay as Replay
from .replay import TimelineMark as TimelineMark
from .replay import wxyz_from_rotation as wxyz_from_rotation
from .robot_drawing import RobotDrawing as RobotDrawing
from .robot_drawing import RobotMeshes as RobotMeshes
from .robot_drawing import robot_meshes as robot_meshes

__all__ = [
    "EPISODE_STATE_FORMATS",
    "LinkPoses",
    "NarrationSource",
    "PLAY_SPEEDS",
    "Replay",
    "ReviewApp",
    "RobotDrawing",
    "RobotMeshes",
    "Session",
    "TimelineMark",
    "check_port",
    "html_text",
    "md",
    "narration_query",
    "narration_source",
    "provenance_highlight",
    "robot_meshes",
    "start_app",
    "start_error_page",
    "wxyz_from_rotation",
]
