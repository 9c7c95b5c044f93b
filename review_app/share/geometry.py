"""What the exporters and the clip renderer draw: the robot's visual meshes, the kitchen's boxes.

The robot's geometry comes from its URDF through Pinocchio (boxes, cylinders and
spheres made into meshes, mesh files read with trimesh), each piece placed
relative to its link frame and to its parent joint. The kitchen is a floor and
one box per facility; dynamic objects are boxes of their drawn size. Loaded once
per robot and shared, read-only.
"""

from __future__ import annotations

import functools
import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import trimesh

from review_app.robot import Robot
from review_app.world import Kitchen

__all__ = [
    "FLOOR_RGB",
    "LinkMesh",
    "RobotGeometry",
    "SceneBox",
    "box_mesh",
    "kitchen_boxes",
    "rgb_of",
    "robot_geometry",
    "stl_bytes",
    "yaw_matrix",
]

#: Colour of the kitchen floor (the app's).
FLOOR_RGB = (235, 235, 228)
#: Colour of an object the kitchen does not describe.
UNKNOWN_OBJECT_RGB = (200, 200, 200)


def rgb_of(color: str) -> tuple[int, int, int]:
    """``#rrggbb`` as an RGB triple; anything else is a mid grey."""
    text = color.strip().lstrip("#")
    if len(text) != 6:
        return UNKNOWN_OBJECT_RGB
    try:
        return int(text[0:2], 16), int(text[2:4], 16), int(text[4:6], 16)
    except ValueError:
        return UNKNOWN_OBJECT_RGB


@dataclass(frozen=True)
class LinkMesh:
    """One visual geometry of the robot, as a triangle mesh in its own frame."""

    #: Pinocchio's geometry name (``base_link_0``).
    name: str
    #: The link it belongs to (a URDF link name, a TF frame).
    link: str
    #: The Pinocchio joint that moves it.
    parent_joint: int
    #: (V, 3) float32 vertices in the geometry's frame, metres.
    vertices: np.ndarray
    #: (F, 3) int32 vertex indices, counter-clockwise seen from outside where the mesh says so.
    faces: np.ndarray
    #: (F, 3) float32 unit face normals in the geometry's frame.
    normals: np.ndarray
    rgb: tuple[int, int, int]
    #: Whether the faces are consistently wound outwards, so back faces can be skipped.
    closed: bool
    #: 4x4 pose of the geometry in its link's frame.
    T_link_mesh: np.ndarray
    #: 4x4 pose of the geometry in its parent joint's frame.
    T_joint_mesh: np.ndarray


@dataclass(frozen=True)
class RobotGeometry:
    """The robot's visual meshes, and what could not be drawn (with the reason)."""

    meshes: tuple[LinkMesh, ...]
    skipped: tuple[str, ...]
    #: Pinocchio's geometry model and the geometry objects kept, in ``meshes`` order.
    geometry_model: pin.GeometryModel
    geometry_indices: tuple[int, ...]

    @property
    def n_triangles(self) -> int:
        return sum(int(m.faces.shape[0]) for m in self.meshes)


@dataclass(frozen=True)
class SceneBox:
    """A box of the kitchen standing on the floor: a facility, the floor itself."""

    name: str
    #: Box centre in the map, metres.
    center: tuple[float, float, float]
    #: Edge lengths (dx, dy, dz) before yaw, metres.
    size: tuple[float, float, float]
    yaw: float
    rgb: tuple[int, int, int]
    #: Whether to write its name beside it in a picture.
    labelled: bool = True


def _trimesh_of(obj: pin.GeometryObject) -> trimesh.Trimesh | None:
    import coal

    geom = obj.geometry
    if isinstance(geom, coal.Box):
        return trimesh.creation.box(extents=np.asarray(geom.halfSide) * 2.0)
    if isinstance(geom, coal.Cylinder):
        return trimesh.creation.cylinder(radius=geom.radius, height=geom.halfLength * 2.0, sections=16)
    if isinstance(geom, coal.Sphere):
        return trimesh.creation.icosphere(radius=geom.radius, subdivisions=1)
    path = obj.meshPath
    if path and Path(path).is_file():
        loaded = trimesh.load_mesh(path, force="mesh")
        loaded.apply_scale(np.asarray(obj.meshScale))
        return loaded
    return None


def _face_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    v = vertices.astype(np.float64)
    n = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return (n / np.maximum(length, 1e-12)).astype(np.float32)


def _readonly(*arrays: np.ndarray) -> None:
    for a in arrays:
        a.setflags(write=False)


@functools.lru_cache(maxsize=4)
def robot_geometry(robot: Robot) -> RobotGeometry:
    """The visual meshes of ``robot`` (loaded once per robot)."""
    geom_model = pin.buildGeomFromUrdf(
        robot.model,
        str(robot.urdf_path),
        pin.GeometryType.VISUAL,
        package_dirs=[str(p) for p in robot.package_dirs],
    )
    frames = robot.model.frames
    meshes, skipped, kept = [], [], []
    for k, obj in enumerate(geom_model.geometryObjects):
        mesh = _trimesh_of(obj)
        if mesh is None or len(mesh.faces) == 0:
            skipped.append(
                f"{obj.name}: no drawable geometry ({obj.meshPath or type(obj.geometry).__name__})"
            )
            continue
        vertices = np.asarray(mesh.vertices, dtype=np.float32)
        faces = np.asarray(mesh.faces, dtype=np.int32)
        link_frame = frames[obj.parentFrame]
        T_joint_mesh = np.array(obj.placement.homogeneous)
        T_link_mesh = np.array((link_frame.placement.inverse() * obj.placement).homogeneous)
        normals = _face_normals(vertices, faces)
        _readonly(vertices, faces, normals, T_joint_mesh, T_link_mesh)
        closed = bool(mesh.is_winding_consistent and mesh.volume > 0)
        r, g, b = (float(c) for c in obj.meshColor[:3])
        meshes.append(
            LinkMesh(
                name=obj.name,
                link=link_frame.name,
                parent_joint=int(obj.parentJoint),
                vertices=vertices,
                faces=faces,
                normals=normals,
                rgb=(round(255 * r), round(255 * g), round(255 * b)),
                closed=closed,
                T_link_mesh=T_link_mesh,
                T_joint_mesh=T_joint_mesh,
            )
        )
        kept.append(k)
    return RobotGeometry(tuple(meshes), tuple(skipped), geom_model, tuple(kept))


def box_mesh(size: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
    """(8, 3) vertices and (12, 3) outward counter-clockwise faces of a box centred at the origin."""
    box = trimesh.creation.box(extents=np.asarray(size, dtype=float))
    return np.asarray(box.vertices, dtype=np.float32), np.asarray(box.faces, dtype=np.int32)


def kitchen_boxes(kitchen: Kitchen) -> list[SceneBox]:
    """The floor (1 cm thick, its top at z = 0) and every facility's box, in the map frame."""
    x0, y0, x1, y1 = kitchen.floor
    boxes = [
        SceneBox(
            "floor", ((x0 + x1) / 2, (y0 + y1) / 2, -0.005), (x1 - x0, y1 - y0, 0.01), 0.0, FLOOR_RGB, False
        )
    ]
    for f in kitchen.facilities.values():
        dx, dy, h = f.size
        boxes.append(SceneBox(f.name, (f.center[0], f.center[1], h / 2), (dx, dy, h), f.yaw, rgb_of(f.color)))
    return boxes


def yaw_matrix(yaw: float) -> np.ndarray:
    """3x3 rotation about z by ``yaw`` radians."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def stl_bytes(vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray, *, name: str = "") -> bytes:
    """A binary STL file of a triangle mesh (what Foxglove's model primitive embeds)."""
    header = f"review_app {name}".encode("ascii", "replace")[:80].ljust(80, b" ")
    record = np.zeros(
        faces.shape[0],
        dtype=np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")]),
    )
    record["normal"] = normals
    record["v"] = vertices[faces]
    return header + struct.pack("<I", faces.shape[0]) + record.tobytes()
