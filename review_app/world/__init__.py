"""The kitchen the robot works in: facilities, marks, objects, and the places they give.

One kitchen (:mod:`.kitchen`: the three maps and the scene), one dynamic objects
map over time (:mod:`.objects`), one geometry of places (:mod:`.landmarks`: the
nearest facility or mark, regions, headings, tendencies), shared by every stage.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from review_app.faces import lazy_face

if TYPE_CHECKING:
    from .kitchen import NO_MAP as NO_MAP
    from .kitchen import Facility as Facility
    from .kitchen import Kitchen as Kitchen
    from .kitchen import Mark as Mark
    from .kitchen import ObjectSpec as ObjectSpec
    from .kitchen import available_kitchens as available_kitchens
    from .kitchen import load_kitchen as load_kitchen
    from .kitchen import no_map as no_map
    from .kitchen import read_toml as read_toml
    from .landmarks import COMPASS as COMPASS
    from .landmarks import REGIONS as REGIONS
    from .landmarks import Facing as Facing
    from .landmarks import Landmark as Landmark
    from .landmarks import angular_distance as angular_distance
    from .landmarks import base_tendency as base_tendency
    from .landmarks import compass as compass
    from .landmarks import facing as facing
    from .landmarks import heading_target as heading_target
    from .landmarks import nearest_facility as nearest_facility
    from .landmarks import nearest_mark as nearest_mark
    from .landmarks import region as region
    from .landmarks import tcp_tendency as tcp_tendency
    from .landmarks import wrap_angle as wrap_angle
    from .names import KitchenNames as KitchenNames
    from .names import ThingName as ThingName
    from .names import default_phrases as default_phrases
    from .names import type_words as type_words
    from .names import words_of as words_of
    from .objects import ObjectInstance as ObjectInstance
    from .objects import ObjectMap as ObjectMap
    from .objects import ObjectStateLike as ObjectStateLike
    from .objects import latest_states as latest_states

__all__ = [
    "NO_MAP",
    "COMPASS",
    "REGIONS",
    "Facility",
    "Facing",
    "Kitchen",
    "KitchenNames",
    "Landmark",
    "Mark",
    "ObjectInstance",
    "ObjectMap",
    "ObjectSpec",
    "ObjectStateLike",
    "ThingName",
    "angular_distance",
    "available_kitchens",
    "base_tendency",
    "compass",
    "default_phrases",
    "facing",
    "heading_target",
    "latest_states",
    "load_kitchen",
    "no_map",
    "nearest_facility",
    "nearest_mark",
    "read_toml",
    "region",
    "tcp_tendency",
    "wrap_angle",
    "type_words",
    "words_of",
]

# Each name is imported from its module on first use (PEP 562), so importing the
# package costs nothing until a name is used.
__getattr__, __dir__ = lazy_face(
    __name__,
    {
        ".kitchen": (
            "NO_MAP",
            "Facility",
            "Kitchen",
            "Mark",
            "ObjectSpec",
            "available_kitchens",
            "load_kitchen",
            "no_map",
            "read_toml",
        ),
        ".landmarks": (
            "COMPASS",
            "REGIONS",
            "Facing",
            "Landmark",
            "angular_distance",
            "base_tendency",
            "compass",
            "facing",
            "heading_target",
            "nearest_facility",
            "nearest_mark",
            "region",
            "tcp_tendency",
            "wrap_angle",
        ),
        ".names": ("KitchenNames", "ThingName", "default_phrases", "type_words", "words_of"),
        ".objects": ("ObjectInstance", "ObjectMap", "ObjectStateLike", "latest_states"),
    },
    __all__,
)
