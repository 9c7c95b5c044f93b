"""Where the bundled data folders live: robots/, scenes/, maps/, templates/.

In a source checkout they sit at the repository root; in an installed wheel
they are packed as ``review_app/_data/<name>``. Users point the CLI at their
own folders with options; these are only the defaults.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["DATA_FOLDERS", "DEMO_EPISODE", "checkout_dir", "data_dir", "demo_episode_path", "realdata_dir"]

DATA_FOLDERS = ("robots", "scenes", "maps", "templates", "data")
#: The bundled demo episode under ``scenes/``, made by ``review-app simulate pick_and_place --seed 0``.
DEMO_EPISODE = "demo/pick_and_place.mcap"

_PACKAGE_DIR = Path(__file__).resolve().parent


def checkout_dir() -> Path | None:
    """The source checkout the package runs from (its ``pyproject.toml`` beside it), or None when installed."""
    root = _PACKAGE_DIR.parent
    return root if (root / "pyproject.toml").is_file() else None


def data_dir(name: str) -> Path:
    """Return the bundled data folder ``name`` (one of :data:`DATA_FOLDERS`)."""
    if name not in DATA_FOLDERS:
        raise ValueError(f"unknown data folder {name!r}; valid: {', '.join(DATA_FOLDERS)}")
    packed = _PACKAGE_DIR / "_data" / name
    if packed.is_dir():
        return packed
    return _PACKAGE_DIR.parent / name


def demo_episode_path() -> Path:
    """The bundled demo episode (the paper's pick-and-place), which ``review-app demo`` opens."""
    return data_dir("scenes") / DEMO_EPISODE


def realdata_dir() -> Path:
    """The folder of real recordings (a PR2 bag, ALFRED samples) the benchmarks read.

    ``REVIEW_APP_REALDATA`` wins; else the checkout's ``tests/data`` (see its README for
    sources and licences). An installed wheel ships no recordings, so there the folder
    may not exist and the benchmarks that need it say so.
    """
    import os

    env = os.environ.get("REVIEW_APP_REALDATA")
    if env:
        return Path(env)
    return _PACKAGE_DIR.parent / "tests" / "data"
