"""The robot's visual geometry, never failing on a mesh that cannot be found.

Every ``<mesh filename>`` of the URDF's visuals is resolved with
:func:`~review_app.robot.description.resolve_mesh`; one that cannot be found is
drawn from the link's collision shape (when that resolves) or as a small box,
and said so in the warnings the viewer shows on the page and ``info`` prints.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import pinocchio as pin

from .description import resolve_mesh
from .model import Robot

__all__ = ["VisualGeometry", "visual_geometry"]

#: Edge of the box drawn for a link whose meshes are all missing (metres).
STAND_IN_BOX_M = 0.05


@dataclass(frozen=True)
class VisualGeometry:
    """Pinocchio's visual geometry model and what had to stand in for missing meshes."""

    model: pin.GeometryModel
    warnings: tuple[str, ...]


def _resolved(geometry: ET.Element, robot: Robot, unreadable: frozenset[str] = frozenset()) -> bool:
    """Resolve the mesh of a ``<geometry>`` in place; False when it names a file that cannot be found
    (or one of ``unreadable``, files the mesh loader refused)."""
    mesh = geometry.find("mesh")
    if mesh is None:
        return True  # a box, cylinder or sphere
    uri = mesh.get("filename", "")
    urdf_dir = robot.urdf_path.parent if robot.urdf_path.exists() else None
    found = resolve_mesh(uri, urdf_dir=urdf_dir, search_dirs=robot.package_dirs)
    if found is None or str(found.resolve()) in unreadable:
        return False
    mesh.set("filename", str(found.resolve()))
    return True


#: How many unreadable mesh files are stood in for before giving up on a URDF.
MAX_UNREADABLE = 64
_NO_MESHES = re.compile(r"(?:No meshes found in file|file) (/\S+)")


def visual_geometry(robot: Robot) -> VisualGeometry:
    """The visual geometry of ``robot`` with every mesh resolved or stood in for.

    A mesh file the loader refuses (not a mesh, or one it cannot read) is stood in for as a
    missing one is, and said in the warnings.
    """
    unreadable: set[str] = set()
    while True:
        try:
            return _visual_geometry(robot, frozenset(unreadable))
        except ValueError as exc:
            match = _NO_MESHES.search(str(exc))
            if match is None or match.group(1) in unreadable or len(unreadable) >= MAX_UNREADABLE:
                raise
            unreadable.add(match.group(1))


def _visual_geometry(robot: Robot, unreadable: frozenset[str]) -> VisualGeometry:
    root = ET.fromstring(robot.urdf_text.encode())
    from_collision: list[str] = []
    boxes: list[str] = []
    unread: list[str] = []
    for link in root.iter("link"):
        name = link.get("name", "?")
        collisions = [c.find("geometry") for c in link.findall("collision")]
        for visual in link.findall("visual"):
            geometry = visual.find("geometry")
            if geometry is None or _resolved(geometry, robot, unreadable):
                continue
            uri = geometry.find("mesh").get("filename", "")  # type: ignore[union-attr]
            # found but refused by the loader (not a mesh), rather than not found
            refused = _resolved(geometry, robot)
            stand_in = next(
                (c for c in collisions if c is not None and _resolved(c, robot, unreadable)), None
            )
            for child in list(geometry):
                geometry.remove(child)
            if stand_in is not None:
                for child in stand_in:
                    geometry.append(child)
            else:
                size = f"{STAND_IN_BOX_M} {STAND_IN_BOX_M} {STAND_IN_BOX_M}"
                ET.SubElement(geometry, "box", size=size)
            if refused:
                shape = (
                    "its collision shape" if stand_in is not None else f"a {STAND_IN_BOX_M * 100:.0f} cm box"
                )
                unread.append(f"{name} ({uri}: drawn as {shape})")
            else:
                (from_collision if stand_in is not None else boxes).append(f"{name} ({uri})")
    warnings = []
    where = ", ".join(str(d) for d in robot.package_dirs[:4])
    if from_collision:
        warnings.append(
            f"{len(from_collision)} meshes of {robot.name} not found (searched --package-path, ROS_PACKAGE_PATH, "
            f"the URDF's folders and the bundled descriptions, first: {where}): drawn from the link's collision "
            f"shape: {', '.join(from_collision[:6])}{' ...' if len(from_collision) > 6 else ''}"
        )
    if boxes:
        warnings.append(
            f"{len(boxes)} meshes of {robot.name} not found and no collision shape to draw instead: drawn as "
            f"{STAND_IN_BOX_M * 100:.0f} cm boxes: {', '.join(boxes[:6])}{' ...' if len(boxes) > 6 else ''}"
        )
    if unread:
        warnings.append(
            f"{len(unread)} mesh files of {robot.name} could not be read (not a mesh the loader knows): "
            f"{', '.join(unread[:4])}{' ...' if len(unread) > 4 else ''}"
        )
    text = ET.tostring(root, encoding="unicode")
    model = pin.buildGeomFromUrdfString(robot.model, text, pin.GeometryType.VISUAL)
    return VisualGeometry(model, tuple(warnings))
