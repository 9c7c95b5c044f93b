"""The robot: URDF loading with Pinocchio, FK, TCP and base frames, arm IK, a log's joints vs the URDF."""

from __future__ import annotations

from typing import TYPE_CHECKING

from review_app.faces import lazy_face

if TYPE_CHECKING:
    from .description import bundled_robots as bundled_robots
    from .description import resolve_mesh as resolve_mesh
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
    from .model import robot_from_description as robot_from_description
    from .visuals import visual_geometry as visual_geometry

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
    "bundled_robots",
    "resolve_mesh",
    "robot_from_description",
    "visual_geometry",
]

# Each name is imported from its module on first use (PEP 562), so importing the
# package costs nothing until a name is used.
__getattr__, __dir__ = lazy_face(
    __name__,
    {
        ".description": ("bundled_robots", "resolve_mesh"),
        ".ik": ("ArmIK", "IKResult", "UnreachableError", "grasp_rotation"),
        ".joints": ("JointReport", "joint_report"),
        ".model": (
            "HAND_NAMES",
            "HandSpec",
            "Mimic",
            "Robot",
            "default_robot_path",
            "load_robot",
            "robot_from_description",
        ),
        ".visuals": ("visual_geometry",),
    },
    __all__,
)
