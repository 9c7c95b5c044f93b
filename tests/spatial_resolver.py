"""An independent listener for spatial descriptions, used to test review_app.spatial.

It knows the world as a listener does (the kitchen's boxes, where each object
stands, what things are called) and reads only what a description says: each
RDT node's reference noun, direction and frame, and which node describes what.
It never uses review_app.spatial's geometry or the entity names in the chain:
its relations are its own, simpler, crisper ones. It scores every entity and
picks the best; a description works when that pick is the described object.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass

from review_app.paths import data_dir
from review_app.spatial import default_listener_pose
from review_app.world.kitchen import Kitchen

__all__ = ["Listener", "ListenerEntity", "Resolution"]


@dataclass(frozen=True)
class ListenerEntity:
    name: str
    noun: str
    cx: float
    cy: float
    #: Half sizes along x and y (objects are axis-aligned; facilities may be rotated).
    hx: float
    hy: float
    yaw: float
    z_bottom: float
    z_top: float
    front: float | None
    container: bool
    movable: bool

    def local(self, x: float, y: float) -> tuple[float, float]:
        c, s = math.cos(-self.yaw), math.sin(-self.yaw)
        dx, dy = x - self.cx, y - self.cy
        return c * dx - s * dy, s * dx + c * dy

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        lx, ly = self.local(x, y)
        return abs(lx) <= self.hx + margin and abs(ly) <= self.hy + margin

    def gap(self, other: ListenerEntity) -> float:
        """Floor distance between the two boxes, by sampling their outlines."""
        best = math.inf
        for px, py in other.outline():
            lx, ly = self.local(px, py)
            dx, dy = max(abs(lx) - self.hx, 0.0), max(abs(ly) - self.hy, 0.0)
            best = min(best, math.hypot(dx, dy))
        for px, py in self.outline():
            lx, ly = other.local(px, py)
            dx, dy = max(abs(lx) - other.hx, 0.0), max(abs(ly) - other.hy, 0.0)
            best = min(best, math.hypot(dx, dy))
        return best

    def outline(self, per_side: int = 5) -> list[tuple[float, float]]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        pts = []
        for i in range(per_side):
            f = -1 + 2 * i / (per_side - 1)
            for lx, ly in (
                (f * self.hx, -self.hy),
                (f * self.hx, self.hy),
                (-self.hx, f * self.hy),
                (self.hx, f * self.hy),
            ):
                pts.append((self.cx + c * lx - s * ly, self.cy + s * lx + c * ly))
        return pts


@dataclass(frozen=True)
class Resolution:
    """What the listener made of a description."""

    pick: str
    #: Score of every entity with the target's noun, best first.
    scores: tuple[tuple[str, float], ...]

    @property
    def unique(self) -> bool:
        return len(self.scores) < 2 or self.scores[0][1] > self.scores[1][1] + 1e-9


def _lexicon() -> tuple[dict[str, str], dict[str, str]]:
    doc = tomllib.loads((data_dir("templates") / "en" / "spatial.toml").read_text())
    return doc.get("names", {}), doc.get("kinds", {})


def _facility_noun(name: str, names: dict[str, str]) -> str:
    if name in names:
        return names[name]
    spaced = re.sub(r"(?<=[a-z])(?=[0-9])", " ", name)
    spaced = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", spaced).replace("_", " ")
    return "the " + spaced.lower()


class Listener:
    """A listener standing at ``listener_xy`` who knows where the robot stands."""

    def __init__(
        self,
        kitchen: Kitchen,
        states: dict,
        *,
        listener_xy: tuple[float, float] | None = None,
        robot_pose: tuple[float, float, float] | None = None,
    ) -> None:
        names, kinds = _lexicon()
        self.entities: list[ListenerEntity] = []
        for f in kitchen.facilities.values():
            self.entities.append(
                ListenerEntity(
                    f.name, _facility_noun(f.name, names), f.center[0], f.center[1], f.size[0] / 2, f.size[1] / 2,
                    f.yaw, 0.0, f.height, f.front, f.container, False,
                )
            )  # fmt: skip
        sizes = {o.kind: o.size for o in kitchen.objects.values()}
        for s in states.values():
            if s.held_by:
                continue
            spec = kitchen.objects.get(s.name)
            kind = s.kind or (spec.kind if spec else s.name)
            size = spec.size if spec else sizes.get(kind, (0.08, 0.08, 0.1))
            x, y, z = s.position
            self.entities.append(
                ListenerEntity(
                    s.name, kinds.get(kind, f"the {kind}"), x, y, size[0] / 2, size[1] / 2, 0.0,
                    z - size[2] / 2, z + size[2] / 2, None, False, True,
                )
            )  # fmt: skip
        self.by_name = {e.name: e for e in self.entities}
        # Where the listener stands when nobody says: the describer's documented default.
        self.listener_xy = listener_xy or default_listener_pose(kitchen)[:2]
        self.robot_pose = robot_pose

    # ------------------------------------------------------------------ relations

    def _axis(self, ref: ListenerEntity, direction: str, frame: str) -> float:
        if frame == "intrinsic":
            assert ref.front is not None
            base = ref.front  # the reference's front side
            return {
                "front": base,
                "behind": base + math.pi,
                "left": base + math.pi / 2,
                "right": base - math.pi / 2,
            }[direction]
        if frame == "robot":
            assert self.robot_pose is not None, "a robot-frame node needs the robot's pose"
            vx, vy = self.robot_pose[0], self.robot_pose[1]
        else:
            vx, vy = self.listener_xy
        sight = math.atan2(ref.cy - vy, ref.cx - vx)
        return {
            "behind": sight,
            "front": sight + math.pi,
            "left": sight + math.pi / 2,
            "right": sight - math.pi / 2,
        }[direction]

    def _same_support(self, a: ListenerEntity, b: ListenerEntity) -> bool:
        for f in self.entities:
            if not f.movable and (self._stands_on(a, f) or self._stands_in(a, f)):
                return self._stands_on(b, f) or self._stands_in(b, f)
        return False

    def _stands_on(self, a: ListenerEntity, b: ListenerEntity) -> bool:
        return b.contains(a.cx, a.cy, 0.01) and abs(a.z_bottom - b.z_top) < 0.08

    def _stands_in(self, a: ListenerEntity, b: ListenerEntity) -> bool:
        return b.container and b.contains(a.cx, a.cy, 0.01) and b.z_bottom <= a.z_bottom < b.z_top

    def relation(self, a: ListenerEntity, b: ListenerEntity, direction: str, frame: str) -> float:
        """How well ``a`` is ``direction`` of ``b``, in [0, 1]."""
        if a is b:
            return 0.0
        if direction == "on":
            return float(not b.container and self._stands_on(a, b))
        if direction == "in":
            return float(self._stands_in(a, b))
        if direction.endswith("_side"):
            if not (self._stands_on(a, b) or self._stands_in(a, b)):
                return 0.0
            side = {"left_side": "left", "right_side": "right", "front_side": "front", "back_side": "behind"}[
                direction
            ]
            axis = self._axis(b, side, frame)
            ux, uy = math.cos(axis), math.sin(axis)
            ex, ey = (math.cos(b.yaw), math.sin(b.yaw)), (-math.sin(b.yaw), math.cos(b.yaw))
            half = b.hx * abs(ux * ex[0] + uy * ex[1]) + b.hy * abs(ux * ey[0] + uy * ey[1])
            t = ((a.cx - b.cx) * ux + (a.cy - b.cy) * uy) / half
            # The side is the outer part: beyond 15 % of the half extent from the centre line.
            return 1.0 if t > 0.15 else 0.0
        touching = (
            self._stands_on(a, b) or self._stands_in(a, b) or self._stands_on(b, a) or b.contains(a.cx, a.cy)
        )
        if touching:
            return 0.0
        gap = a.gap(b)
        if direction == "near":
            return 1.0 if gap < 0.9 else 0.0
        if direction == "next_to":
            return 1.0 if gap < 0.3 and not self._something_between(a, b) else 0.0
        if gap > 1.8:
            return 0.0
        axis = self._axis(b, direction, frame)
        angle = math.atan2(a.cy - b.cy, a.cx - b.cx)
        off = abs((angle - axis + math.pi) % (2 * math.pi) - math.pi)
        # Full inside +-40 degrees, nothing beyond +-65.
        return min(1.0, max(0.0, (math.radians(65) - off) / math.radians(25)))

    def _something_between(self, a: ListenerEntity, b: ListenerEntity) -> bool:
        for c in self.entities:
            if c is a or c is b or not c.movable:
                continue
            for f in (0.25, 0.5, 0.75):
                if c.contains(a.cx + f * (b.cx - a.cx), a.cy + f * (b.cy - a.cy), 0.01):
                    return True
        return False

    def between(self, a: ListenerEntity, b: ListenerEntity, c: ListenerEntity) -> float:
        if a is b or a is c:
            return 0.0
        sx, sy = c.cx - b.cx, c.cy - b.cy
        length = math.hypot(sx, sy)
        if length < 1e-6:
            return 0.0
        u = ((a.cx - b.cx) * sx + (a.cy - b.cy) * sy) / length**2
        h = abs(sx * (a.cy - b.cy) - sy * (a.cx - b.cx)) / length
        return 1.0 if 0.1 < u < 0.9 and h < 0.3 * length + 0.1 else 0.0

    # ------------------------------------------------------------------ reading

    def candidates(self, noun: str) -> list[ListenerEntity]:
        return [e for e in self.entities if e.noun == noun]

    def _score(self, entity: ListenerEntity, chain, slot: int, target_noun: str, depth: int = 0) -> float:
        """Score of ``entity`` against every node that describes ``slot`` (-1: the target)."""
        score = 1.0
        for k, node in enumerate(chain):
            if node.describes != slot:
                continue
            score *= self._node(entity, chain, k, target_noun, depth)
        return score

    def _referents(self, chain, k: int, noun: str, entity: ListenerEntity, target_noun: str, depth: int):
        """(candidate, weight) for the reference of node ``k`` when locating ``entity``."""
        if noun.startswith("the other "):
            # The one other thing of this kind; with more about, the other one beside it.
            others = [e for e in self.candidates(target_noun) if e is not entity]
            if len(others) > 1:
                beside = [e for e in others if self._same_support(e, entity)]
                others = beside if beside else others
            return [(others[0], 1.0)] if len(others) == 1 else [(e, 0.5) for e in others]
        out = []
        for r in self.candidates(noun):
            if r is entity:
                continue
            out.append((r, self._score(r, chain, k, target_noun, depth + 1) if depth < 3 else 1.0))
        return out

    def _node(self, entity: ListenerEntity, chain, k: int, target_noun: str, depth: int) -> float:
        node = chain[k]
        refs = self._referents(chain, k, node.reference_noun, entity, target_noun, depth)
        if node.direction == "between":
            refs2 = [r for r in self.candidates(node.reference2_noun) if r is not entity]
            return max(
                (w * self.between(entity, r1, r2) for r1, w in refs for r2 in refs2 if r1 is not r2),
                default=0.0,
            )
        return max((w * self.relation(entity, r, node.direction, node.frame) for r, w in refs), default=0.0)

    def resolve(self, chain) -> Resolution:
        """Read an RDT chain and pick the entity it describes."""
        target_noun = chain[0].target_noun
        scored = [(e.name, self._score(e, chain, -1, target_noun)) for e in self.candidates(target_noun)]
        scored.sort(key=lambda p: -p[1])
        return Resolution(pick=scored[0][0] if scored and scored[0][1] > 0 else "", scores=tuple(scored))
