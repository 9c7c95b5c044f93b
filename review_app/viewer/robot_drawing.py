"""Draw a Pinocchio robot in a viser scene: meshes sent once, then only poses move.

The scene tree is ``/robot`` (the base pose in the map) with one frame per
joint, ``/robot/j<id>``, posed relative to the base, and each visual geometry
as a child of its joint's frame at its fixed placement. A base move is then
one update, an arm move updates only that arm's joints, and
:meth:`RobotDrawing.show` sends only the poses that changed since the last
call. This is how the app beats :class:`pinocchio.visualize.ViserVisualizer`,
which re-sends every geometry's world pose each frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import trimesh
import viser

from review_app.robot import Robot, visual_geometry
from review_app.viewer.replay import LinkPoses, wxyz_from_rotation

__all__ = ["RobotDrawing", "RobotMeshes", "robot_meshes"]


@dataclass(frozen=True)
class _Mesh:
    name: str
    parent_joint: int
    vertices: np.ndarray
    faces: np.ndarray
    color: tuple[float, float, float]
    position: np.ndarray
    wxyz: np.ndarray


@dataclass(frozen=True)
class RobotMeshes:
    """The robot's visual geometry, loaded once per URDF and shared by all clients."""

    meshes: tuple[_Mesh, ...]
    #: Geometry objects that could not be drawn, with the reason.
    skipped: tuple[str, ...]
    #: What the page and ``info`` say: meshes not found (drawn from collision shapes or boxes),
    #: meshes that would not load.
    warnings: tuple[str, ...] = ()


#: Edge of the box drawn for a mesh file that exists but will not load (metres).
UNREADABLE_MESH_BOX_M = 0.05


def _trimesh_of(geometry_object: pin.GeometryObject) -> trimesh.Trimesh | None:
    """The geometry as a trimesh; None when it has nothing to draw.

    Raises:
        ValueError: a mesh file that exists but neither trimesh nor the loaded model can draw.
    """
    import coal

    geom = geometry_object.geometry
    if isinstance(geom, coal.Box):
        return trimesh.creation.box(extents=geom.halfSide * 2.0)
    if isinstance(geom, coal.Cylinder):
        return trimesh.creation.cylinder(radius=geom.radius, height=geom.halfLength * 2.0)
    if isinstance(geom, coal.Sphere):
        return trimesh.creation.icosphere(radius=geom.radius, subdivisions=2)
    path = geometry_object.meshPath
    if path and Path(path).is_file():
        try:
            loaded = trimesh.load_mesh(path, force="mesh")
        except Exception as exc:  # trimesh raises many kinds for a file it cannot read
            stand_in = _bvh_mesh(geom)
            if stand_in is None:
                raise ValueError(f"{path}: {exc}") from None
            return stand_in  # Pinocchio's copy is already scaled
        loaded.apply_scale(geometry_object.meshScale)
        return loaded
    return None


def _bvh_mesh(geom: object) -> trimesh.Trimesh | None:
    """The triangles Pinocchio (assimp) loaded for a mesh, when it has them."""
    try:
        vertices = np.asarray(geom.vertices())  # type: ignore[attr-defined]
        n_tris = int(geom.num_tris)  # type: ignore[attr-defined]
        triangles = (geom.tri_indices(i) for i in range(n_tris))  # type: ignore[attr-defined]
        faces = np.array([[t[0], t[1], t[2]] for t in triangles], dtype=np.int64).reshape(-1, 3)
    except (AttributeError, TypeError, IndexError):
        return None
    if len(vertices) == 0 or len(faces) == 0:
        return None
    return trimesh.Trimesh(vertices=vertices, faces=faces, process=False)


#: By the URDF's text and the folders its meshes resolve in (an ``id`` of a freed model can come back).
_MESH_CACHE: dict[tuple[str, tuple[str, ...]], RobotMeshes] = {}


def robot_meshes(robot: Robot) -> RobotMeshes:
    """Load (once) the visual meshes of ``robot`` as vertex/face arrays."""
    key = (robot.urdf_text, tuple(str(d) for d in robot.package_dirs))
    if key in _MESH_CACHE:
        return _MESH_CACHE[key]
    geometry = visual_geometry(robot)  # every mesh resolved, or stood in for with a warning
    meshes, skipped = [], []
    warnings = list(geometry.warnings)
    unreadable = []
    for obj in geometry.model.geometryObjects:
        try:
            mesh = _trimesh_of(obj)
        except ValueError as exc:
            unreadable.append(f"{obj.name} ({exc})")
            mesh = trimesh.creation.box(extents=(UNREADABLE_MESH_BOX_M,) * 3)
        if mesh is None:
            skipped.append(
                f"{obj.name}: no drawable geometry ({obj.meshPath or type(obj.geometry).__name__})"
            )
            continue
        color = tuple(float(c) for c in obj.meshColor[:3])
        meshes.append(
            _Mesh(
                name=obj.name,
                parent_joint=int(obj.parentJoint),
                vertices=np.asarray(mesh.vertices, dtype=np.float32),
                faces=np.asarray(mesh.faces, dtype=np.uint32),
                color=color,  # type: ignore[arg-type]
                position=np.array(obj.placement.translation),
                wxyz=wxyz_from_rotation(obj.placement.rotation),
            )
        )
    if unreadable:
        warnings.append(
            f"{len(unreadable)} meshes of {robot.name} could not be read, drawn as "
            f"{UNREADABLE_MESH_BOX_M * 100:.0f} cm boxes: {'; '.join(unreadable[:4])}"
            f"{' ...' if len(unreadable) > 4 else ''}"
        )
    out = RobotMeshes(tuple(meshes), tuple(skipped), tuple(warnings))
    _MESH_CACHE[key] = out
    return out


class RobotDrawing:
    """One robot drawn in one scene (a client's or the server's).

    Args:
        scene: ``client.scene`` or ``server.scene``.
        robot: the robot.
        joint_ids: model joint ids posed by :class:`LinkPoses`, in its order.
        root: scene-tree name of the robot.
    """

    def __init__(
        self, scene: viser.SceneApi, robot: Robot, joint_ids: tuple[int, ...], *, root: str = "/robot"
    ) -> None:
        self.root = root
        self._base = scene.add_frame(root, show_axes=False)
        self._frames = [scene.add_frame(f"{root}/j{j}", show_axes=False) for j in joint_ids]
        parent_of = {j: f"{root}/j{j}" for j in joint_ids}
        for mesh in robot_meshes(robot).meshes:
            parent = parent_of.get(mesh.parent_joint, root)
            scene.add_mesh_simple(
                f"{parent}/{mesh.name}",
                mesh.vertices,
                mesh.faces,
                color=(int(255 * mesh.color[0]), int(255 * mesh.color[1]), int(255 * mesh.color[2])),
                position=mesh.position,
                wxyz=mesh.wxyz,
                cast_shadow=False,
                receive_shadow=False,
            )
        self._sent_positions = np.full((len(joint_ids), 3), np.nan)
        self._sent_wxyzs = np.full((len(joint_ids), 4), np.nan)
        self._sent_base = np.full(7, np.nan)

    @property
    def shown_positions(self) -> np.ndarray:
        """(n, 3) the joint frames' positions last sent (relative to the base; NaN before the first show)."""
        out = self._sent_positions.copy()
        out.setflags(write=False)
        return out

    def show(self, poses: LinkPoses, *, tolerance: float = 1e-6) -> int:
        """Move the drawing to ``poses``; returns how many poses were sent."""
        sent = 0
        base = np.concatenate([poses.base_position, poses.base_wxyz])
        if not np.allclose(base, self._sent_base, atol=tolerance, equal_nan=False):
            self._base.position = poses.base_position
            self._base.wxyz = poses.base_wxyz
            self._sent_base = base
            sent += 1
        moved = (np.abs(poses.positions - self._sent_positions) > tolerance).any(axis=1) | (
            np.abs(poses.wxyzs - self._sent_wxyzs) > tolerance
        ).any(axis=1)
        moved |= np.isnan(self._sent_positions).any(axis=1)
        for k in np.flatnonzero(moved):
            frame = self._frames[k]
            frame.position = poses.positions[k]
            frame.wxyz = poses.wxyzs[k]
            sent += 1
        self._sent_positions[moved] = poses.positions[moved]
        self._sent_wxyzs[moved] = poses.wxyzs[moved]
        return sent
