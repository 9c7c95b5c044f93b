"""The kitchen the robot works in: facilities, marks, objects, from the maps and scenes."""

from __future__ import annotations

from .kitchen import Facility as Facility
from .kitchen import Kitchen as Kitchen
from .kitchen import Mark as Mark
from .kitchen import ObjectSpec as ObjectSpec
from .kitchen import available_kitchens as available_kitchens
from .kitchen import load_kitchen as load_kitchen
from .kitchen import read_toml as read_toml

__all__ = [
    "Facility",
    "Kitchen",
    "Mark",
    "ObjectSpec",
    "available_kitchens",
    "load_kitchen",
    "read_toml",
]
