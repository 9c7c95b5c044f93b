"""``grasp`` and ``release`` records: the gripper closing on, or opening from, an object.

A closing (or opening) of the fingers by more than ``gripper_change_threshold``
is a grasp (release); the object is the one nearest the TCP in the dynamic
objects map at that time (:class:`review_app.world.ObjectMap`; what the other
hand holds is out of reach), :data:`UNKNOWN_OBJECT` when none is near.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from review_app.episode import Episode
from review_app.robot import Robot
from review_app.world import ObjectMap

from .hand_moves import Kinematics
from .motion import SegmentParams, find_motion, median_dt, window_steps
from .records import GraspRecord

__all__ = ["UNKNOWN_OBJECT"]

#: Object name of a grasp or release with no known object near the TCP.
UNKNOWN_OBJECT = "unknown object"


def _gripper_changes(
    t: np.ndarray,
    opening: Callable[[np.ndarray], np.ndarray],
    values: np.ndarray,
    col: int,
    span: float,
    params: SegmentParams,
) -> list[tuple[int, int, float]]:
    """(first sample, last sample, change of opening) of each closing or opening of the fingers.

    The fingers' motions are found on the gripper joint column (rates scaled
    from opening fractions to joint units by ``span``); each is a closing or
    an opening by the sign of its change.
    """
    threshold = params.gripper_rate_threshold_per_s * span
    a, b = find_motion(
        t,
        values,
        [col],
        start=threshold,
        rest=threshold / 10,
        width=window_steps(median_dt(t), params.velocity_window_s),
        noise_margin=params.noise_margin,
        merge_gap_s=params.gripper_merge_gap_s,
    )
    if a.size == 0:
        return []
    change = opening(b) - opening(a)
    keep = np.abs(change) > params.gripper_change_threshold
    return list(zip(a[keep].tolist(), b[keep].tolist(), change[keep].tolist(), strict=True))


def grasp_records(
    episode: Episode,
    kin: Kinematics,
    robot: Robot,
    hand: str,
    objects: ObjectMap,
    params: SegmentParams,
) -> list[GraspRecord]:
    t = episode.t
    joint = robot.hand(hand).gripper_joint
    if joint not in episode.joint_names or t.shape[0] < 2:
        return []
    col = episode.joint_names.index(joint)
    lo, hi = robot.joint_limits(joint)
    span = hi - lo

    def opening_at(idx: np.ndarray) -> np.ndarray:
        """Gripper opening (0 closed .. 1 open) at samples ``idx``, as Robot.gripper_opening."""
        return np.clip((episode.joint_positions[idx, col] - lo) / span, 0.0, 1.0)

    changes = _gripper_changes(t, opening_at, episode.joint_positions, col, span, params)
    if not changes:
        return []
    ends = np.array(sorted({k for s, e, _ in changes for k in (s, e)} | {0}))
    opening = dict(zip(ends.tolist(), opening_at(ends).tolist(), strict=True))
    # The hand's state machine: "free", "empty" (closed on nothing), "unknown"
    # (the log starts with the fingers partly closed) or holding a named object.
    state, held = "free", ""
    if opening[0] < params.gripper_empty_below:
        state = "empty"
    elif opening[0] < 1.0 - params.gripper_change_threshold:
        state = "unknown"
    out = []
    for s, e, change in changes:
        if change < 0:  # closing: the grasp happens when the fingers come to rest on the object
            if opening[e] < params.gripper_empty_below:  # the fingers met: nothing between them
                if state == "holding":  # the object slipped out
                    out.append(
                        GraspRecord("release", held, float(t[e]), hand, episode_id=episode.meta.episode_id)
                    )
                state, held = "empty", ""
                continue
            if state == "holding":
                continue  # tightening the grip on the object already held
            k, kind = e, "grasp"
        else:  # opening: the release happens as the fingers start to open
            k, kind = s, "release"
            if state in ("free", "empty"):
                state = "free"
                continue
        tk = float(t[k])
        point = kin.tcp_world(np.array([k]), hand)[0]
        if kind == "release" and state == "holding":
            name = held
        else:
            name = objects.nearest(point, tk, hand=hand, max_distance_m=params.object_max_distance_m)
            name = name or UNKNOWN_OBJECT
            if kind == "release" and name == UNKNOWN_OBJECT:
                state = "free"  # started partly closed, nothing near: no evidence of a release
                continue
        state, held = ("holding", name) if kind == "grasp" else ("free", "")
        out.append(
            GraspRecord(
                kind=kind,
                object=name,
                t_happen=tk,
                hand=hand,
                episode_id=episode.meta.episode_id,
                position_world=(float(point[0]), float(point[1]), float(point[2])),
            )
        )
    return out
