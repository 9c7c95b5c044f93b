"""Import an ALFRED trajectory (``traj_data.json``, AI2-THOR) as an Episode.

The PR2 stands in for ALFRED's agent: the base follows the grid actions
(``MoveAhead`` 0.25 m, ``RotateLeft``/``RotateRight`` 90 deg), the head the
``LookUp``/``LookDown`` actions, and each interaction becomes an arm motion:
a reach (inverse kinematics where the PR2 can reach, a fixed joint-space reach
where it cannot), the gripper closing for ``PickupObject`` and opening for
``PutObject`` (so the segmenter finds grasp and release), and a reach and
retract for open, close, toggle and slice. ALFRED gives no times; the
durations come from ``data/alfred.toml`` and the clock starts at the time in
the trial id.

Plan steps: one ``move`` per ``GotoLocation`` and one step per interaction
(``grasp``, ``put-down``, ``open``, ``close``, ``switch-on``, ``switch-off``,
``slice``), named as in the domain. A kitchen map is generated from the
receptacles the plan visits (``maps/<name>/`` and ``scenes/<name>.toml``):
each facility's map point is where the robot stood to use it.

Coordinates: AI2-THOR is y-up; the map frame is x = THOR x, y = THOR z,
z = THOR y, and the heading theta = 90 deg - THOR rotation.

Where things are: :mod:`.trajectory` (the file and its actions),
:mod:`.config` (``data/alfred.toml``), :mod:`.thor` (AI2-THOR's world in the
map frame), :mod:`.motion` (the stand-in's keyframes), :mod:`.kitchen_map`
(the generated map), :mod:`.importer` (:func:`import_alfred`).
"""

from __future__ import annotations

from .config import AlfredConfig as AlfredConfig
from .config import load_alfred_config as load_alfred_config
from .importer import import_alfred as import_alfred
from .trajectory import ALFRED_INTERACTIONS as ALFRED_INTERACTIONS
from .trajectory import ALFRED_NAVIGATION as ALFRED_NAVIGATION
from .trajectory import read_traj_data as read_traj_data

__all__ = [
    "ALFRED_INTERACTIONS",
    "ALFRED_NAVIGATION",
    "AlfredConfig",
    "import_alfred",
    "load_alfred_config",
    "read_traj_data",
]
