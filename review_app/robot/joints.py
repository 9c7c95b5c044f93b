"""How a log's joint names meet a robot's URDF: joints it lacks, joints the log lacks, hands left unplaced.

Segmentation and replay trust their inputs: a joint the URDF lacks is ignored
and a URDF joint the log lacks is held at its default value (a renamed torso
puts every hand 300 mm low). :func:`joint_report` finds these, so reading an
episode and ingesting it can say so.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .model import Robot

__all__ = ["JointReport", "joint_report"]

#: At most this many items are listed in one message.
_MAX_LISTED = 8


@dataclass(frozen=True)
class JointReport:
    """How a log's joint names meet a robot's URDF."""

    urdf: str
    #: Log joints the URDF lacks (segmentation and replay ignore them).
    unknown: tuple[str, ...]
    #: URDF joints (not mimics) the log lacks, with the value forward kinematics uses instead.
    missing: tuple[tuple[str, float], ...]
    #: hand -> the missing joints that move its TCP.
    hands_partial: dict[str, tuple[str, ...]]
    #: Hands none of whose own arm joints are in the log: their TCP cannot be computed.
    hands_without_tcp: tuple[str, ...]
    #: hand -> its gripper joint, for hands whose gripper joint the log lacks.
    grippers_missing: dict[str, str]

    def warnings(self) -> list[str]:
        """One sentence per finding (hands without a TCP are left to :meth:`refusal`)."""
        out = []
        if self.unknown:
            out.append(
                f"{len(self.unknown)} joint{'s' * (len(self.unknown) != 1)} in the log that the URDF "
                f"{self.urdf} lacks, ignored: {_listed(self.unknown)}"
            )
        if self.missing:
            shown = [f"{n} = {v:g}" for n, v in self.missing]
            one = len(self.missing) == 1
            out.append(
                f"{len(self.missing)} joint{'s' * (not one)} of the URDF {self.urdf} not in the log, held at "
                f"{'its' if one else 'their'} default value: {_listed(shown)}"
            )
        by_joints: dict[tuple[str, ...], list[str]] = {}
        for hand, joints in self.hands_partial.items():
            if hand not in self.hands_without_tcp:
                by_joints.setdefault(joints, []).append(hand)
        for joints, hands in by_joints.items():
            one = len(joints) == 1
            out.append(
                f"the {' and '.join(hands)} hand{'s' * (len(hands) > 1)}' positions are computed with "
                f"{_listed(joints)} at {'its' if one else 'their'} default value, not the logged one: "
                f"wrong by however far the robot moved {'it' if one else 'them'}"
            )
        for hand, joint in self.grippers_missing.items():
            out.append(
                f"no grasp or release records for the {hand} hand: the log lacks its gripper joint {joint}"
            )
        return out

    def refusal(self) -> str:
        """Why the hands cannot be placed ("" when they can)."""
        if not self.hands_without_tcp:
            return ""
        hands = " and ".join(self.hands_without_tcp)
        plural = len(self.hands_without_tcp) > 1
        return (
            f"the {hands} hand{'s' * plural}' TCP cannot be computed: the log has none of "
            f"{'their' if plural else 'its'} arm joints in the URDF {self.urdf}"
            + (f" (the log's joints the URDF lacks: {_listed(self.unknown)})" if self.unknown else "")
        )


def _chain(robot: Robot, frame: str) -> list[str]:
    """Names of the joints between the base and ``frame``, tip first."""
    model = robot.model
    joint = model.frames[model.getFrameId(frame)].parentJoint
    out = []
    while joint > 1:  # 0 is the universe, 1 the planar base
        out.append(str(model.names[joint]))
        joint = model.parents[joint]
    return out


def _default_values(robot: Robot) -> dict[str, float]:
    """The value forward kinematics uses for a joint the log lacks (Pinocchio's neutral)."""
    import pinocchio as pin

    model = robot.model
    q = pin.neutral(model)
    out = {}
    for name in robot.joint_names:
        jid = model.getJointId(name)
        iq, nq = int(model.idx_qs[jid]), int(model.nqs[jid])
        out[name] = float(q[iq]) if nq == 1 else float(np.arctan2(q[iq + 1], q[iq]))
    return out


def joint_report(robot: Robot, joint_names: Sequence[str]) -> JointReport:
    """Compare a log's joint names with ``robot``'s URDF (see :class:`JointReport`)."""
    logged = set(joint_names)
    urdf = set(robot.joint_names)
    derived = {n for n, m in robot.mimics.items() if m.source in logged}
    present = (logged & urdf) | derived
    defaults = _default_values(robot)
    missing = tuple((n, defaults[n]) for n in robot.required_joints if n not in present)
    chains = {hand: _chain(robot, spec.tcp_frame) for hand, spec in robot.hands.items()}
    partial: dict[str, tuple[str, ...]] = {}
    without: list[str] = []
    for hand, chain in chains.items():
        shared = {j for other, c in chains.items() if other != hand for j in c}
        own = [j for j in chain if j not in shared and j not in robot.mimics]
        absent = tuple(j for j in reversed(chain) if j not in present)
        if absent:
            partial[hand] = absent
        if own and not any(j in present for j in own):
            without.append(hand)
    grippers = {h: s.gripper_joint for h, s in robot.hands.items() if s.gripper_joint not in logged}
    return JointReport(
        urdf=robot.urdf_path.name,
        unknown=tuple(n for n in joint_names if n not in urdf),
        missing=missing,
        hands_partial=partial,
        hands_without_tcp=tuple(without),
        grippers_missing=grippers,
    )


def _listed(items: Sequence[str]) -> str:
    shown = ", ".join(items[:_MAX_LISTED])
    more = len(items) - _MAX_LISTED
    return shown + (f" and {more} more" if more > 0 else "")
