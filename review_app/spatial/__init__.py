"""Where things are: reference-direction-target descriptions of an object's place."""

from __future__ import annotations

from .describer import DIRECTIONS as DIRECTIONS
from .describer import Description as Description
from .describer import Entity as Entity
from .describer import Environment as Environment
from .describer import RDTNode as RDTNode
from .describer import Relation as Relation
from .describer import SpatialTemplates as SpatialTemplates
from .describer import Viewpoint as Viewpoint
from .describer import default_listener_pose as default_listener_pose
from .describer import describe_location as describe_location
from .describer import environment_model as environment_model
from .describer import load_spatial_templates as load_spatial_templates
from .describer import objects_at as objects_at
from .describer import realize as realize
from .describer import relations as relations
from .describer import where as where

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
