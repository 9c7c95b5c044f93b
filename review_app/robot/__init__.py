"""The robot: URDF loading with Pinocchio, FK, TCP and base frames, arm IK, a log's joints vs the URDF."""

from __future__ import annotations

from .ik import ArmIK as ArmIK
from .ik import IKResult as IKResult
from .ik import UnreachableError as UnreachableError
from .ik import grasp_rotation as grasp_rotation
from .joints import JointReport as JointReport
from .joints import joint_report as joint_report
from .model import HAND_NAMES as HAND_NAMES
from .model import HandSpec as HandSpec
from .model import Mimic as Mimic
from .model import Robot as Robot
from .model import default_robot_path as default_robot_path
from .model import load_robot as load_robot

__all__ = [
    "ArmIK",
    "HAND_NAMES",
    "HandSpec",
    "IKResult",
    "JointReport",
    "Mimic",
    "Robot",
    "UnreachableError",
    "default_robot_path",
    "grasp_rotation",
    "joint_report",
    "load_robot",
]
