"""Where things are: reference-direction-target descriptions of an object's place.

The steps, one module each: the environment model (:mod:`.environment`), the
spatial relations (:mod:`.relations`), the choice of references and directions
(:mod:`.selection`), surface realization through one language's templates
(:mod:`.templates`, :mod:`.realization`), and the public describe API
(:mod:`.describer`: a location from object states, or from the memory).
"""

from __future__ import annotations

from .describer import describe_location as describe_location
from .describer import objects_at as objects_at
from .describer import where as where
from .environment import Entity as Entity
from .environment import Environment as Environment
from .environment import default_listener_pose as default_listener_pose
from .environment import environment_model as environment_model
from .realization import realize as realize
from .relations import Relation as Relation
from .relations import relations as relations
from .selection import Description as Description
from .selection import RDTNode as RDTNode
from .templates import DIRECTIONS as DIRECTIONS
from .templates import SpatialTemplates as SpatialTemplates
from .templates import Viewpoint as Viewpoint
from .templates import load_spatial_templates as load_spatial_templates

__all__ = [
    "DIRECTIONS",
    "Description",
    "Entity",
    "Environment",
    "RDTNode",
    "Relation",
    "SpatialTemplates",
    "Viewpoint",
    "default_listener_pose",
    "describe_location",
    "environment_model",
    "load_spatial_templates",
    "objects_at",
    "realize",
    "relations",
    "where",
]
