"""The log-file generator: episodic-memory records from an episode's sample stream.

Narration paper, sections III.B and III.C. Finite-state machines watch the
stream and emit the four record types:

* ``platform``: one record each time the navigation's straight-line target
  changes (``episode.base_targets``). Logs without targets (a real robot's) are
  split where the base stops and into straight runs of its pose path.
* ``endEffector``: for each hand, while the TCP moves, a new point is sampled
  each time the TCP has travelled about ``tcp_segment_distance_m`` or turned by
  ``tcp_turn_angle_rad``, so the sampling rate follows the TCP velocity.
  ``range`` is the facility nearest the platform while the hand moved.
* ``grasp`` / ``release``: the gripper opening closing (or opening) by more
  than ``gripper_change_threshold``; the object is the one nearest the TCP in
  the dynamic objects state at that time.
* ``action``: one per executed plan step, its parameters named by the look-up
  table, the action domain ``data/domain.toml``.

One module per record type (:mod:`.actions`, :mod:`.platform_moves`,
:mod:`.hand_moves`, :mod:`.grasps`), on one motion finder (:mod:`.motion`,
with the thresholds :class:`SegmentParams`). Forward kinematics runs only
where a TCP position is needed (at ``tcp_sample_rate_hz`` inside motions and
at event times).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from review_app.domain import Domain, load_domain
from review_app.episode import Episode
from review_app.robot import Robot
from review_app.world import Kitchen, ObjectMap

from .actions import action_records
from .grasps import grasp_records
from .hand_moves import Kinematics, end_effector_records
from .motion import SegmentParams
from .platform_moves import platform_from_poses, platform_from_targets
from .records import Record

__all__ = ["segment_episode", "sort_records"]

_TYPE_ORDER = {"action": 0, "platform": 1, "endEffector": 2, "grasp": 3, "release": 4}


# ------------------------------------------------------------------------ entry
def sort_records(records: Sequence[Record]) -> list[Record]:
    """Records in time order (start, then stop, then type: action, platform, ...)."""
    return sorted(records, key=lambda r: (r.t_start, r.t_stop, _TYPE_ORDER.get(r.type, 9)))


def segment_episode(
    episode: Episode,
    robot: Robot,
    kitchen: Kitchen | None = None,
    *,
    params: SegmentParams = SegmentParams(),  # noqa: B008 (frozen, immutable)
    domain: Domain | None = None,
    progress: Callable[[str, int, int], None] | None = None,
) -> list[Record]:
    """All episodic-memory records of one episode, in time order.

    Args:
        episode: the episode to segment.
        robot: its robot model (FK for TCP positions, gripper joints).
        kitchen: the kitchen map: facilities for ``range``, the first instance
            of the dynamic objects map where the episode has no object states.
        params: thresholds of the state machines.
        domain: the action domain naming each action's parameters (default: ``data/domain.toml``).
        progress: called as ``progress("segment", done, total)`` after each stage.
    """
    records: list[Record] = list(action_records(episode, domain if domain is not None else load_domain()))
    if episode.n_samples == 0:
        return sort_records(records)
    total = 1 + 2 * len(robot.hands)

    def done(k: int) -> None:
        if progress is not None:
            progress("segment", k, total)

    if episode.base_targets:
        records.extend(platform_from_targets(episode, params))
    else:
        records.extend(platform_from_poses(episode, params))
    done(1)
    kin = Kinematics(robot, episode)
    objects = ObjectMap(kitchen, episode.objects)
    for k, hand in enumerate(robot.hands):
        records.extend(end_effector_records(episode, kin, hand, kitchen, params))
        done(2 + 2 * k)
        records.extend(grasp_records(episode, kin, robot, hand, objects, params))
        done(3 + 2 * k)
    return sort_records(records)
