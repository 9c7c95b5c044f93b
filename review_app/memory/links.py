"""Which records involve which object: the links an object query follows."""

from __future__ import annotations

import bisect
from collections.abc import Sequence

from .records import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record

__all__ = ["object_links"]


def object_links(records: Sequence[Record], *, t_end: float | None = None) -> list[tuple[int, str, str]]:
    """Which records involve which object: ``(index into records, object, role)``.

    Roles: ``direct`` (its grasp and release, plan steps naming it),
    ``approach`` (the hand's motion that ends at the grasp and the platform
    move before it), ``carry`` (platform and holding-hand motions between grasp
    and release), ``retreat`` (the hand's motion after the release and the
    platform move that leaves) and ``during`` (the hand's motions during a plan
    step that names the object and the hand, e.g. a failed grasp). ``records``
    must be one episode, in time order. A record keeps its first role.
    """
    links: dict[tuple[int, str], str] = {}

    def add(k: int, obj: str, role: str) -> None:
        links.setdefault((k, obj), role)

    hand_moves: dict[str, list[int]] = {}
    platform: list[int] = []
    for k, r in enumerate(records):
        if isinstance(r, EndEffectorRecord):
            hand_moves.setdefault(r.hand, []).append(k)
        elif isinstance(r, PlatformRecord):
            platform.append(k)
        elif isinstance(r, ActionRecord):
            for role, value in zip(r.parameter_roles, r.parameters, strict=False):
                if role in ("object", "target") and value:
                    add(k, value, "direct")
    end = t_end if t_end is not None else max((r.t_stop for r in records), default=0.0)
    eps = 1e-6

    class _Track:
        """Moves of one kind (a hand's, or the platform's), which never overlap: bisectable."""

        def __init__(self, ks: list[int]) -> None:
            self.ks = sorted(ks, key=lambda k: (records[k].t_start, records[k].t_stop))
            self.starts = [records[k].t_start for k in self.ks]
            self.stops = [records[k].t_stop for k in self.ks]

        def overlapping(self, t0: float, t1: float) -> list[int]:
            return self.ks[bisect.bisect_right(self.stops, t0) : bisect.bisect_left(self.starts, t1)]

        def chain_before(self, t: float, whole: bool) -> list[int]:
            i = bisect.bisect_right(self.stops, t + eps) - 1
            out = []
            while i >= 0:
                out.append(self.ks[i])
                if not whole or i == 0 or self.starts[i] - self.stops[i - 1] > eps:
                    break
                i -= 1
            return out

        def chain_after(self, t: float, whole: bool) -> list[int]:
            i = bisect.bisect_left(self.starts, t - eps)
            out = []
            while i < len(self.ks):
                out.append(self.ks[i])
                if not whole or i + 1 == len(self.ks) or self.starts[i + 1] - self.stops[i] > eps:
                    break
                i += 1
            return out

    tracks = {hand: _Track(ks) for hand, ks in hand_moves.items()}
    base = _Track(platform)
    open_grasps: dict[str, tuple[str, float]] = {}  # hand -> (object, t)
    spans: list[tuple[str, str, float, float]] = []  # object, hand, grasp t, release t
    first_t = records[0].t_start if records else 0.0
    for k, r in enumerate(records):
        if isinstance(r, GraspRecord):
            add(k, r.object, "direct")
            if r.kind == "grasp":
                open_grasps[r.hand] = (r.object, r.t_happen)
            else:
                obj, t0 = open_grasps.pop(r.hand, (r.object, first_t))
                spans.append((obj, r.hand, t0, r.t_happen))
    for hand, (obj, t0) in open_grasps.items():
        spans.append((obj, hand, t0, end))
    empty = _Track([])
    for obj, hand, t0, t1 in spans:
        # a hand's approach and retreat are whole motions (touching segments); the platform's one move
        for track, whole in ((tracks.get(hand, empty), True), (base, False)):
            for k in track.overlapping(t0, t1):
                add(k, obj, "carry")
            for k in track.chain_before(t0, whole):
                add(k, obj, "approach")
            for k in track.chain_after(t1, whole):
                add(k, obj, "retreat")
    # the hand's moves during a plan step that names the object (a failed grasp has no grasp record)
    for r in records:
        if isinstance(r, ActionRecord):
            obj_name, hand_name = r.parameter("object"), r.parameter("hand")
            if obj_name and hand_name in tracks:
                for j in tracks[hand_name].overlapping(r.t_start, r.t_stop):
                    add(j, obj_name, "during")
    return sorted((k, obj, role) for (k, obj), role in links.items())
