"""The 3D review app in the browser (viser): the only package that imports viser.

``launch`` loads what the app opens and starts it; ``app`` is the server (one episode,
shared by every tab); ``session`` is one tab's state and controls, built from ``scene``
(3D drawing), ``panels`` (GUI) and ``playback`` (frame clock, coalesced seeks);
``replay`` and ``narration_bridge`` are what it shows.
"""

from __future__ import annotations

from .app import ReviewApp as ReviewApp
from .app import check_port as check_port
from .app import start_app as start_app
from .app import start_error_page as start_error_page
from .launch import ReviewInputs as ReviewInputs
from .launch import load_review as load_review
from .launch import serve as serve
from .markup import html_text as html_text
from .markup import md as md
from .narrated import Narrated as Narrated
from .narration_bridge import NarrationSource as NarrationSource
from .narration_bridge import narration_query as narration_query
from .narration_bridge import narration_source as narration_source
from .narration_bridge import provenance_highlight as provenance_highlight
from .panels import ASK_STYLES as ASK_STYLES
from .panels import EPISODE_STATE_FORMATS as EPISODE_STATE_FORMATS
from .panels import PLAY_SPEEDS as PLAY_SPEEDS
from .panels import AskPanel as AskPanel
from .panels import Panels as Panels
from .panels import build_panels as build_panels
from .playback import FPS as FPS
from .playback import PendingSeeks as PendingSeeks
from .playback import SeekRequest as SeekRequest
from .playback import run_frames as run_frames
from .replay import LinkPoses as LinkPoses
from .replay import Replay as Replay
from .replay import TimelineMark as TimelineMark
from .replay import wxyz_from_rotation as wxyz_from_rotation
from .robot_drawing import RobotDrawing as RobotDrawing
from .robot_drawing import RobotMeshes as RobotMeshes
from .robot_drawing import robot_meshes as robot_meshes
from .scene import TabScene as TabScene
from .scene import draw_kitchen as draw_kitchen
from .session import Session as Session
from .session import SessionHost as SessionHost

__all__ = [
    "ASK_STYLES",
    "AskPanel",
    "EPISODE_STATE_FORMATS",
    "FPS",
    "LinkPoses",
    "Narrated",
    "NarrationSource",
    "PLAY_SPEEDS",
    "Panels",
    "PendingSeeks",
    "Replay",
    "ReviewApp",
    "ReviewInputs",
    "RobotDrawing",
    "RobotMeshes",
    "SeekRequest",
    "Session",
    "SessionHost",
    "TabScene",
    "TimelineMark",
    "build_panels",
    "check_port",
    "draw_kitchen",
    "load_review",
    "html_text",
    "md",
    "narration_query",
    "narration_source",
    "provenance_highlight",
    "robot_meshes",
    "run_frames",
    "serve",
    "start_app",
    "start_error_page",
    "wxyz_from_rotation",
]
