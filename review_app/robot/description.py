"""Where a robot's URDF and meshes come from, read as tolerantly as ROS reads them.

* The URDF: a file (``--robot pr2.urdf``), the text of a log's ``/robot_description``
  topic, or a description bundled by name: ``pr2`` (``robots/``) and the robots that
  ship in the ``example-robot-data`` package (``robots/example_robot_data.toml``).
* ``package://pkg/...`` and relative mesh paths: resolved through ``--package-path``
  folders, ``ROS_PACKAGE_PATH`` / ``AMENT_PREFIX_PATH`` / ``CMAKE_PREFIX_PATH``, the
  URDF's own folder tree, and the bundled descriptions.
* XML that urdfdom accepts and Python's parser does not (``--`` inside a comment,
  the comment-like text ROS tools write) is repaired before parsing.
"""

from __future__ import annotations

import os
import re
import site
import sys
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from review_app.errors import RobotModelError, UnknownNameError
from review_app.paths import data_dir

__all__ = [
    "BundledRobot",
    "bundled_robots",
    "example_robot_data_dir",
    "package_search_dirs",
    "repair_urdf_xml",
    "resolve_mesh",
]

#: Mesh formats a package:// mesh may be found in when the named file is not there.
MESH_SUFFIXES = (".stl", ".STL", ".dae", ".obj")

_COMMENT = re.compile(r"<!--(.*?)-->", re.S)


def repair_urdf_xml(text: str) -> tuple[str, list[str]]:
    """The URDF text with what urdfdom tolerates but XML forbids repaired; and what was repaired."""
    fixes = []
    bad = 0

    def fix(m: re.Match[str]) -> str:
        nonlocal bad
        inner = m.group(1)
        if "--" in inner or inner.endswith("-"):
            bad += 1
            inner = inner.replace("--", "- -").rstrip("-")
        return f"<!--{inner}-->"

    text = _COMMENT.sub(fix, text)
    if bad:
        fixes.append(
            f"{bad} XML comments held '--', which XML forbids and ROS's parser accepts: read as text"
        )
    if text.startswith("\ufeff"):
        text = text[1:]
    return text, fixes


def example_robot_data_dir() -> Path | None:
    """The ``robots/`` folder of the installed ``example-robot-data`` package, or None."""
    env = os.environ.get("EXAMPLE_ROBOT_DATA_MODEL_DIR")
    if env and Path(env).is_dir():
        return Path(env)
    roots = [*site.getsitepackages(), site.getusersitepackages(), *sys.path]
    for root in roots:
        candidate = Path(root) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            return candidate
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        candidate = Path(prefix) / "share" / "example-robot-data" / "robots"
        if prefix and candidate.is_dir():
            return candidate
    return None


@dataclass(frozen=True)
class BundledRobot:
    """A robot known by name: its URDF and how review_app uses it."""

    name: str
    urdf_path: Path
    base_frame: str
    hands: dict[str, dict[str, str]]


def bundled_robots() -> dict[str, BundledRobot]:
    """Robots ``--robot NAME`` loads: those of ``robots/example_robot_data.toml`` whose package is installed."""
    table_path = data_dir("robots") / "example_robot_data.toml"
    try:
        table = tomllib.loads(table_path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise RobotModelError(f"{table_path}: cannot read it ({exc})") from None
    root = example_robot_data_dir()
    out = {}
    for name, entry in table.items():
        if root is None or "urdf" not in entry:
            continue
        urdf = root / entry["urdf"]
        if urdf.is_file():
            out[name] = BundledRobot(
                name=name,
                urdf_path=urdf,
                base_frame=str(entry.get("base_frame", "base_link")),
                hands={k: dict(v) for k, v in entry.get("hands", {}).items()},
            )
    return out


def bundled_robot(name: str) -> BundledRobot:
    """The bundled robot called ``name``; unknown names list the known ones."""
    known = bundled_robots()
    if name not in known:
        raise UnknownNameError("robot", name, ["pr2", *known])
    return known[name]


def package_search_dirs(urdf_path: Path | None, extra: Iterable[Path] = ()) -> tuple[Path, ...]:
    """Folders ``package://`` URIs are looked up in, first match wins.

    ``--package-path`` folders, the ROS path variables, the URDF's folder and its
    parents, the bundled ``robots/`` and example-robot-data's ``robots/`` and ``share/``.
    """
    dirs: list[Path] = [Path(p) for p in extra]
    for var in ("ROS_PACKAGE_PATH", "AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH"):
        for entry in os.environ.get(var, "").split(os.pathsep):
            if entry:
                dirs.append(Path(entry))
                if var != "ROS_PACKAGE_PATH":
                    dirs.append(Path(entry) / "share")
    if urdf_path is not None:
        parent = urdf_path.resolve().parent
        dirs.extend([parent, *list(parent.parents)[:3]])
    dirs.append(data_dir("robots"))
    erd = example_robot_data_dir()
    if erd is not None:
        dirs.extend([erd, erd.parent.parent])  # robots/<pkg>/..., share/example-robot-data/robots/...
    seen: list[Path] = []
    for d in dirs:
        if d not in seen and d.is_dir():
            seen.append(d)
    return tuple(seen)


def resolve_mesh(uri: str, *, urdf_dir: Path | None, search_dirs: Iterable[Path]) -> Path | None:
    """The file a URDF mesh ``filename`` names, or None when it cannot be found."""
    if uri.startswith("file://"):
        path = Path(uri[len("file://") :])
        return path if path.is_file() else None
    if uri.startswith("package://"):
        rest = uri[len("package://") :]
        package, _, inner = rest.partition("/")
        dirs = list(search_dirs)
        for d in dirs:
            for candidate in (d / package / inner, d / "share" / package / inner, d / rest):
                if candidate.is_file():
                    return candidate
        # The same mesh in another format (a bundled description ships base.stl for base.dae).
        for d in dirs:
            for folder in (d / package, d / "share" / package):
                stem = folder / Path(inner).with_suffix("")
                for suffix in MESH_SUFFIXES:
                    if stem.with_suffix(suffix).is_file():
                        return stem.with_suffix(suffix)
        return None
    path = Path(uri)
    if path.is_absolute():
        return path if path.is_file() else None
    if urdf_dir is not None and (urdf_dir / path).is_file():
        return urdf_dir / path
    for d in search_dirs:
        if (d / path).is_file():
            return d / path
    return None
