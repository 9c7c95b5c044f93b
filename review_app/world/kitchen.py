"""The kitchen: the robot's three semantic maps plus the scene geometry.

``maps/<name>/`` holds the paper's three maps (static kitchen, static marks,
dynamic objects: the first instance); ``scenes/<name>.toml`` holds the shapes
used for drawing, planning and spatial descriptions. Each fact lives in one of
them only. Files state their unit; everything here is in metres and radians.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir

from .names import KitchenNames, load_kitchen_names

__all__ = [
    "Facility",
    "Kitchen",
    "Mark",
    "ObjectSpec",
    "available_kitchens",
    "load_kitchen",
    "read_toml",
]

_UNITS = {"mm": 0.001, "cm": 0.01, "m": 1.0}
#: The kinds of room a scene may say it is (its ``room`` field; a scene without one is a kitchen).
ROOMS = ("kitchen", "living_room", "bedroom", "bathroom")


@dataclass(frozen=True)
class Facility:
    """A static kitchen facility: landmark point plus its box on the floor."""

    name: str
    #: The static kitchen map's point (x, y) in the map frame, metres.
    position: tuple[float, float]
    #: Box centre (x, y) on the floor, metres.
    center: tuple[float, float]
    #: Box size (dx, dy, height), metres, before yaw.
    size: tuple[float, float, float]
    yaw: float
    #: Direction the functional front faces, radians in the map frame.
    front: float
    color: str
    kind: str
    container: bool

    @property
    def height(self) -> float:
        return self.size[2]

    def footprint(self) -> list[tuple[float, float]]:
        """The box's four floor corners, counter-clockwise, metres."""
        cx, cy = self.center
        hx, hy = self.size[0] / 2, self.size[1] / 2
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return [
            (cx + c * dx - s * dy, cy + s * dx + c * dy)
            for dx, dy in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
        ]

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether floor point (x, y) lies inside the box grown by ``margin``."""
        dx, dy = x - self.center[0], y - self.center[1]
        c, s = math.cos(-self.yaw), math.sin(-self.yaw)
        lx, ly = c * dx - s * dy, s * dx + c * dy
        return abs(lx) <= self.size[0] / 2 + margin and abs(ly) <= self.size[1] / 2 + margin


@dataclass(frozen=True)
class Mark:
    """A static mark on a facility (the paper's p = (m, x, y, z, r))."""

    name: str
    position: tuple[float, float, float]
    facility: str


@dataclass(frozen=True)
class ObjectSpec:
    """A dynamic object: its first map instance and its drawn shape."""

    name: str
    facility: str
    position: tuple[float, float, float]
    characteristic: str
    kind: str
    size: tuple[float, float, float]
    color: str


@dataclass(frozen=True)
class Kitchen:
    """One kitchen: the three maps and the scene geometry, in metres."""

    name: str
    facilities: dict[str, Facility]
    marks: dict[str, Mark]
    objects: dict[str, ObjectSpec]
    #: Drivable floor rectangle (x_min, y_min, x_max, y_max), metres.
    floor: tuple[float, float, float, float]
    map_dir: Path
    scene_path: Path
    #: What the map folder's ``names.toml`` calls its things, per language (see :mod:`.names`).
    names: KitchenNames = field(default_factory=KitchenNames)
    #: The kind of room (one of :data:`ROOMS`), from the scene's ``room`` field; "open_floor" for :func:`no_map`.
    room: str = "kitchen"

    @property
    def reference(self) -> str:
        """What :func:`load_kitchen` takes to load this map again: the bundled name, else the folder."""
        bundled = data_dir("maps") / self.name
        if bundled.is_dir() and bundled.resolve() == self.map_dir.resolve():
            return self.name
        return str(self.map_dir.resolve())

    def facility(self, name: str) -> Facility:
        if name not in self.facilities:
            raise UnknownNameError("facility", name, list(self.facilities))
        return self.facilities[name]

    def object(self, name: str) -> ObjectSpec:
        if name not in self.objects:
            raise UnknownNameError("object", name, list(self.objects))
        return self.objects[name]


def read_toml(path: Path) -> dict[str, Any]:
    """Read a TOML data file, turning any problem into a :class:`DataFileError`."""
    if not path.is_file():
        raise DataFileError(f"data file not found: {path}")
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: not valid TOML ({exc})") from None


def _scale(doc: dict[str, Any], path: Path) -> float:
    unit = doc.get("unit")
    if unit not in _UNITS:
        raise DataFileError(f"{path}: field 'unit' must be one of {', '.join(_UNITS)}, got {unit!r}")
    return _UNITS[unit]


def _vector(value: Any, n: int, scale: float, where: str) -> tuple[float, ...]:
    if (
        not isinstance(value, list)
        or len(value) != n
        or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
    ):
        raise DataFileError(f"{where}: expected a list of {n} numbers, got {value!r}")
    if not all(math.isfinite(v) for v in value):
        raise DataFileError(f"{where}: expected {n} finite numbers, got {_shown(value)}")
    return tuple(float(v) * scale for v in value)


def _number(table: dict[str, Any], key: str, default: float, where: str) -> float:
    value = table.get(key, default)
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise DataFileError(f"{where}: field {key!r} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise DataFileError(f"{where}: field {key!r} must be a finite number, got {value}")
    return float(value)


def _shown(values: list[Any]) -> str:
    """A TOML-like list: nan and inf as TOML writes them."""
    return "[" + ", ".join(str(v) for v in values) + "]"


def _field(table: dict[str, Any], key: str, where: str) -> Any:
    if key not in table:
        raise DataFileError(f"{where}: missing field {key!r}")
    return table[key]


def available_kitchens(maps_dir: Path | None = None) -> list[str]:
    """Names of the kitchens that have a map folder."""
    root = maps_dir or data_dir("maps")
    return (
        sorted(p.name for p in root.iterdir() if (p / "static_kitchen.toml").is_file())
        if root.is_dir()
        else []
    )


#: The name of the kitchen of a log without a map (:func:`no_map`).
NO_MAP = ""


def no_map(floor: tuple[float, float, float, float] = (-2.0, -2.0, 2.0, 2.0)) -> Kitchen:
    """The kitchen of a log without a map: a floor (x_min, y_min, x_max, y_max) and nothing on it, so
    places are told by coordinates and directions, not landmarks."""
    return Kitchen(
        name=NO_MAP,
        facilities={},
        marks={},
        objects={},
        floor=floor,
        map_dir=Path(),
        scene_path=Path(),
        room="open_floor",  # not a room: the narration names no regions of it (A = 3 tells tendencies)
    )


def load_kitchen(
    name: str,
    *,
    maps_dir: Path | None = None,
    scenes_dir: Path | None = None,
) -> Kitchen:
    """Load kitchen ``name`` from ``maps_dir/name/`` and ``scenes_dir/name.toml``.

    ``name`` may also be a path to a map folder; its scene is then looked up
    by the folder's name in ``scenes_dir`` (default: ``<root>/scenes/`` beside
    a ``<root>/maps/<name>`` folder when that has it, else the bundled scenes).
    """
    as_path = Path(name)
    if as_path.is_dir():
        map_dir = as_path
    else:
        map_dir = (maps_dir or data_dir("maps")) / name
        if not map_dir.is_dir():
            raise UnknownNameError("kitchen", name, available_kitchens(maps_dir))
    scene_path = (scenes_dir or data_dir("scenes")) / f"{map_dir.name}.toml"
    # A map folder that brings its scene: <root>/maps/<name>/ and <root>/scenes/<name>.toml.
    beside = map_dir.parent.parent / "scenes" / f"{map_dir.name}.toml"
    if scenes_dir is None and as_path.is_dir() and beside.is_file():
        scene_path = beside

    kitchen_doc_path = map_dir / "static_kitchen.toml"
    kitchen_doc = read_toml(kitchen_doc_path)
    marks_path = map_dir / "static_marks.toml"
    marks_doc = read_toml(marks_path)
    objects_path = map_dir / "dynamic_objects.toml"
    objects_doc = read_toml(objects_path)
    scene = read_toml(scene_path)

    k_scale = _scale(kitchen_doc, kitchen_doc_path)
    s_scale = _scale(scene, scene_path)
    points = _field(kitchen_doc, "facilities", str(kitchen_doc_path))
    shapes = _field(scene, "facilities", str(scene_path))

    facilities = {}
    for fname, point in points.items():
        where = f"{scene_path}: [facilities.{fname}]"
        if fname not in shapes:
            raise DataFileError(f"{scene_path}: facility {fname!r} of {kitchen_doc_path} has no shape")
        shape = shapes[fname]
        facilities[fname] = Facility(
            name=fname,
            position=_vector(point, 2, k_scale, f"{kitchen_doc_path}: facility {fname!r}"),  # type: ignore[arg-type]
            center=_vector(_field(shape, "center", where), 2, s_scale, where),  # type: ignore[arg-type]
            size=_vector(_field(shape, "size", where), 3, s_scale, where),  # type: ignore[arg-type]
            yaw=math.radians(_number(shape, "yaw_deg", 0.0, where)),
            front=math.radians(_number(shape, "front_deg", 0.0, where)),
            color=str(shape.get("color", "#999999")),
            kind=str(shape.get("kind", "furniture")),
            container=bool(shape.get("container", False)),
        )
    extra = sorted(set(shapes) - set(points))
    if extra:
        raise DataFileError(f"{scene_path}: shapes for facilities the map lacks: {', '.join(extra)}")

    m_scale = _scale(marks_doc, marks_path)
    marks = {}
    for mname, table in _field(marks_doc, "marks", str(marks_path)).items():
        where = f"{marks_path}: [marks.{mname}]"
        facility = str(_field(table, "facility", where))
        if facility not in facilities:
            raise UnknownNameError("facility", facility, list(facilities))
        marks[mname] = Mark(mname, _vector(_field(table, "position", where), 3, m_scale, where), facility)  # type: ignore[arg-type]

    o_scale = _scale(objects_doc, objects_path)
    object_shapes = scene.get("objects", {})
    objects = {}
    for oname, table in _field(objects_doc, "objects", str(objects_path)).items():
        where = f"{objects_path}: [objects.{oname}]"
        facility = str(_field(table, "facility", where))
        if facility not in facilities:
            raise UnknownNameError("facility", facility, list(facilities))
        shape = object_shapes.get(oname, {})
        objects[oname] = ObjectSpec(
            name=oname,
            facility=facility,
            position=_vector(_field(table, "position", where), 3, o_scale, where),  # type: ignore[arg-type]
            characteristic=str(table.get("characteristic", "")),
            kind=str(table.get("kind", oname)),
            size=_vector(shape.get("size", [80, 80, 100]), 3, s_scale, f"{scene_path}: [objects.{oname}]"),  # type: ignore[arg-type]
            color=str(shape.get("color", "#cccccc")),
        )
    floor = _vector(_field(scene, "floor", str(scene_path)), 4, s_scale, f"{scene_path}: floor")
    room = scene.get("room", "kitchen")
    if room not in ROOMS:
        raise DataFileError(f"{scene_path}: field 'room' must be one of {', '.join(ROOMS)}, got {room!r}")
    return Kitchen(
        name=map_dir.name,
        facilities=facilities,
        marks=marks,
        objects=objects,
        floor=floor,  # type: ignore[arg-type]
        map_dir=map_dir,
        scene_path=scene_path,
        names=load_kitchen_names(map_dir, {*facilities, *marks, *objects}),
        room=str(room),
    )
