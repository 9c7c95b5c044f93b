"""Base path planning on a kitchen's floor: a visibility graph over inflated boxes.

Every facility box is grown by the base's radius (PR2: about 0.45 m), so the
base centre, treated as a point, must stay outside the grown boxes and inside
the floor rectangle shrunk by the same radius. The shortest collision-free path
between two free points is then a chain of straight segments between corners
of grown boxes (a visibility graph, searched with Dijkstra). The chain's
corners are the navigation's intermediate targets.

Standing at a facility is a separate, exact step: :meth:`BasePlanner.stand_pose`
finds a pose facing the facility's front, close enough for the arm to reach,
whose base square overlaps no box, and an *approach* point straight behind it
that lies in the planner's free space. The base docks and undocks along that
short straight line.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from review_app.errors import ReviewAppError
from review_app.world import Facility, Kitchen

__all__ = [
    "BASE_HALF_EXTENT_M",
    "BASE_RADIUS_M",
    "BasePlanner",
    "NoPathError",
    "StandPose",
    "base_corners",
]

#: Radius the facility boxes are grown by for planning (PR2 base, circumscribed 0.472 m, so turning in place is safe too).
BASE_RADIUS_M = 0.48
#: Half the side of the PR2's square base (0.668 m), for the exact overlap test.
BASE_HALF_EXTENT_M = 0.334
_EPS = 1e-6


class NoPathError(ReviewAppError):
    """No collision-free path (or place to stand) exists in the kitchen."""


@dataclass(frozen=True)
class StandPose:
    """Where the base stands to work at a facility.

    ``pose`` (x, y, theta) faces the facility; ``approach`` (x, y) lies straight
    behind it in the planner's free space, so the base docks in a straight line.
    """

    facility: str
    pose: tuple[float, float, float]
    approach: tuple[float, float]


def base_corners(
    pose: tuple[float, float, float] | np.ndarray, half_extent: float = BASE_HALF_EXTENT_M
) -> np.ndarray:
    """(4, 2) floor corners of the square base at ``pose`` (x, y, theta)."""
    x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
    c, s = math.cos(theta), math.sin(theta)
    local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float) * half_extent
    return np.column_stack([x + c * local[:, 0] - s * local[:, 1], y + s * local[:, 0] + c * local[:, 1]])


def _polygons_overlap(a: np.ndarray, b: np.ndarray, tolerance: float = 1e-9) -> bool:
    """Separating-axis test for two convex polygons (strict overlap, touching is fine)."""
    for poly in (a, b):
        n = len(poly)
        for k in range(n):
            edge = poly[(k + 1) % n] - poly[k]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() <= pb.min() + tolerance or pb.max() <= pa.min() + tolerance:
                return False
    return True


@dataclass(frozen=True)
class _Box:
    name: str
    cx: float
    cy: float
    hx: float
    hy: float
    c: float  # cos(yaw)
    s: float  # sin(yaw)

    def to_local(self, x: float, y: float) -> tuple[float, float]:
        dx, dy = x - self.cx, y - self.cy
        return self.c * dx + self.s * dy, -self.s * dx + self.c * dy

    def to_world(self, lx: float, ly: float) -> tuple[float, float]:
        return self.cx + self.c * lx - self.s * ly, self.cy + self.s * lx + self.c * ly

    def contains(self, x: float, y: float, shrink: float = 0.0) -> bool:
        lx, ly = self.to_local(x, y)
        return abs(lx) < self.hx - shrink and abs(ly) < self.hy - shrink

    def segment_hits(self, p: tuple[float, float], q: tuple[float, float], shrink: float) -> bool:
        """Whether segment p-q passes through the box interior (Liang-Barsky clip)."""
        x0, y0 = self.to_local(*p)
        x1, y1 = self.to_local(*q)
        hx, hy = self.hx - shrink, self.hy - shrink
        dx, dy = x1 - x0, y1 - y0
        t0, t1 = 0.0, 1.0
        for pk, qk in ((-dx, x0 + hx), (dx, hx - x0), (-dy, y0 + hy), (dy, hy - y0)):
            if abs(pk) < 1e-12:
                if qk <= 0:
                    return False
                continue
            r = qk / pk
            if pk < 0:
                t0 = max(t0, r)
            else:
                t1 = min(t1, r)
            if t0 >= t1:
                return False
        return t1 - t0 > 1e-9


class BasePlanner:
    """Collision-free straight-segment paths for the base in one kitchen.

    Args:
        kitchen: the kitchen whose facility boxes are obstacles.
        radius: how far the base centre keeps from every box and wall.
        half_extent: half side of the square base, for exact overlap tests.
        reach_radius: how far the base centre keeps from facilities at least
            ``reach_height`` tall (the arms stick out above that height; lower
            furniture passes under them).
        reach_height: see ``reach_radius``.
        arm_points: (K, 3) points of the carried arms in the base frame; no
            stand pose or docking line puts one inside another facility's box.
    """

    def __init__(
        self,
        kitchen: Kitchen,
        *,
        radius: float = BASE_RADIUS_M,
        half_extent: float = BASE_HALF_EXTENT_M,
        reach_radius: float = 0.0,
        reach_height: float = math.inf,
        arm_points: np.ndarray | None = None,
    ) -> None:
        self.kitchen = kitchen
        self.radius = float(radius)
        self.half_extent = float(half_extent)
        self._facilities = kitchen.facilities
        self._arm_points = np.zeros((0, 3)) if arm_points is None else np.asarray(arm_points, dtype=float)
        #: name -> (centre x, centre y, half diagonal, (4, 2) corners), for quick overlap tests
        self._footprints = {
            f.name: (
                f.center[0],
                f.center[1],
                0.5 * math.hypot(f.size[0], f.size[1]),
                np.array(f.footprint()),
            )
            for f in kitchen.facilities.values()
        }
        self._grown = [
            self._box(f, max(self.radius, reach_radius) if f.height >= reach_height else self.radius)
            for f in kitchen.facilities.values()
        ]
        self._grow = {
            b.name: b.hx - f.size[0] / 2
            for b, f in zip(self._grown, kitchen.facilities.values(), strict=True)
        }
        xmin, ymin, xmax, ymax = kitchen.floor
        r = self.radius
        self._free_rect = (xmin + r, ymin + r, xmax - r, ymax - r)
        if self._free_rect[0] >= self._free_rect[2] or self._free_rect[1] >= self._free_rect[3]:
            raise NoPathError(f"kitchen {kitchen.name!r}: floor {kitchen.floor} is too small for the base")
        self._nodes = self._corner_nodes()
        self._graph = self._visibility(self._nodes)

    # ---------------------------------------------------------------- geometry
    @staticmethod
    def _box(f: Facility, grow: float) -> _Box:
        return _Box(
            f.name,
            f.center[0],
            f.center[1],
            f.size[0] / 2 + grow,
            f.size[1] / 2 + grow,
            math.cos(f.yaw),
            math.sin(f.yaw),
        )

    def _in_floor(self, x: float, y: float) -> bool:
        x0, y0, x1, y1 = self._free_rect
        return x0 - _EPS <= x <= x1 + _EPS and y0 - _EPS <= y <= y1 + _EPS

    def is_free(self, x: float, y: float) -> bool:
        """Whether the base centre may be at (x, y) on a planned path."""
        return self._in_floor(x, y) and not any(b.contains(x, y, shrink=1e-4) for b in self._grown)

    def segment_free(self, p: tuple[float, float], q: tuple[float, float]) -> bool:
        """Whether the straight segment p-q keeps the base centre in free space."""
        if not (self._in_floor(*p) and self._in_floor(*q)):
            return False
        return not any(b.segment_hits(p, q, shrink=1e-4) for b in self._grown)

    def base_overlaps(self, pose: tuple[float, float, float] | np.ndarray) -> list[str]:
        """Names of the facilities whose box the base square at ``pose`` overlaps."""
        x, y = float(pose[0]), float(pose[1])
        reach = self.half_extent * math.sqrt(2.0)
        near = [
            (name, box)
            for name, (cx, cy, r, box) in self._footprints.items()
            if math.hypot(x - cx, y - cy) < r + reach
        ]
        if not near:
            return []
        corners = base_corners(pose, self.half_extent)
        return [name for name, box in near if _polygons_overlap(corners, box)]

    def base_in_floor(self, pose: tuple[float, float, float] | np.ndarray) -> bool:
        """Whether the whole base square at ``pose`` lies on the floor rectangle."""
        corners = base_corners(pose, self.half_extent)
        xmin, ymin, xmax, ymax = self.kitchen.floor
        return bool(
            (corners[:, 0] >= xmin - 1e-6).all()
            and (corners[:, 0] <= xmax + 1e-6).all()
            and (corners[:, 1] >= ymin - 1e-6).all()
            and (corners[:, 1] <= ymax + 1e-6).all()
        )

    # ------------------------------------------------------------------ graph
    def _corner_nodes(self) -> list[tuple[float, float]]:
        push = 2e-3  # just outside the grown box, so corners count as free
        nodes = []
        for b in self._grown:
            for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                x, y = b.to_world(sx * (b.hx + push), sy * (b.hy + push))
                if self.is_free(x, y):
                    nodes.append((x, y))
        return nodes

    def _visibility(self, nodes: list[tuple[float, float]]) -> dict[int, list[tuple[int, float]]]:
        graph: dict[int, list[tuple[int, float]]] = {k: [] for k in range(len(nodes))}
        for i in range(len(nodes)):
            for j in range(i + 1, len(nodes)):
                if self.segment_free(nodes[i], nodes[j]):
                    d = math.dist(nodes[i], nodes[j])
                    graph[i].append((j, d))
                    graph[j].append((i, d))
        return graph

    def plan(self, start: tuple[float, float], goal: tuple[float, float]) -> list[tuple[float, float]]:
        """Shortest path of straight segments from ``start`` to ``goal`` (both included).

        Raises:
            NoPathError: when start or goal is not free, or no path connects them.
        """
        start = (float(start[0]), float(start[1]))
        goal = (float(goal[0]), float(goal[1]))
        for label, p in (("start", start), ("goal", goal)):
            if not self.is_free(*p):
                raise NoPathError(
                    f"kitchen {self.kitchen.name!r}: path {label} ({p[0]:.2f}, {p[1]:.2f}) m is not free "
                    f"(within {self.radius} m of a facility or wall)"
                )
        if math.dist(start, goal) < 1e-9:
            return [start]
        if self.segment_free(start, goal):
            return [start, goal]
        nodes = self._nodes + [start, goal]
        s_idx, g_idx = len(nodes) - 2, len(nodes) - 1
        graph = {k: list(v) for k, v in self._graph.items()}
        graph[s_idx], graph[g_idx] = [], []
        for extra in (s_idx, g_idx):
            for k in range(len(self._nodes)):
                if self.segment_free(nodes[extra], nodes[k]):
                    d = math.dist(nodes[extra], nodes[k])
                    graph[extra].append((k, d))
                    graph[k].append((extra, d))
        dist = {s_idx: 0.0}
        prev: dict[int, int] = {}
        heap = [(0.0, s_idx)]
        done = set()
        while heap:
            d, u = heapq.heappop(heap)
            if u in done:
                continue
            done.add(u)
            if u == g_idx:
                break
            for v, w in graph[u]:
                nd = d + w
                if nd < dist.get(v, math.inf) - 1e-12:
                    dist[v] = nd
                    prev[v] = u
                    heapq.heappush(heap, (nd, v))
        if g_idx not in done:
            raise NoPathError(
                f"kitchen {self.kitchen.name!r}: no collision-free path from ({start[0]:.2f}, {start[1]:.2f}) "
                f"to ({goal[0]:.2f}, {goal[1]:.2f})"
            )
        path = [g_idx]
        while path[-1] != s_idx:
            path.append(prev[path[-1]])
        return [nodes[k] for k in reversed(path)]

    # --------------------------------------------------------------- standing
    def stand_pose(
        self,
        facility: str,
        target: tuple[float, float] | None = None,
        *,
        lateral_offset: float = 0.0,
        standoff: float = 0.39,
    ) -> StandPose:
        """A pose facing ``facility``'s front, ``standoff`` m from its front face.

        Args:
            facility: facility name.
            target: floor point (x, y) the base should line up with, sideways
                (e.g. an object, shifted by the shoulder offset); default the
                middle of the front face.
            lateral_offset: extra sideways shift, metres (along the face).
            standoff: distance of the base centre from the front face, metres.

        Raises:
            NoPathError: when no pose near the wanted one is free.
        """
        f = self.kitchen.facility(facility)
        normal = np.array([math.cos(f.front), math.sin(f.front)])
        tangent = np.array([-normal[1], normal[0]])
        center = np.array(f.center)
        corners = np.array(f.footprint())
        face_dist = float(((corners - center) @ normal).max())
        half_face = float(np.abs((corners - center) @ tangent).max())
        if target is None:
            lateral = 0.0
        else:
            lateral = float((np.asarray(target, dtype=float) - center) @ tangent)
        lateral = float(np.clip(lateral + lateral_offset, -half_face, half_face))
        theta = math.atan2(-normal[1], -normal[0])
        approach_dist = self._grow[facility] + 0.1
        # Search outwards from the wanted sideways position, then further out.
        shifts = [0.0] + [s * k * 0.05 for k in range(1, 13) for s in (1, -1)]
        for extra in (0.0, 0.1, 0.25):
            for shift in shifts:
                lat = lateral + shift
                if abs(lat) > half_face + 0.3:
                    continue
                foot = center + normal * face_dist + tangent * lat
                pose_xy = foot + normal * (standoff + extra)
                pose = (float(pose_xy[0]), float(pose_xy[1]), theta)
                if self.base_overlaps(pose) or not self.base_in_floor(pose):
                    continue
                # Back out further rather than sideways: the arm needs the lateral line-up.
                for back in (0.0, 0.15, 0.3, 0.5, 0.75):
                    approach_xy = foot + normal * (max(approach_dist, standoff + extra) + back)
                    approach = (float(approach_xy[0]), float(approach_xy[1]))
                    if self.is_free(*approach) and self._dock_line_clear(approach, pose, facility):
                        return StandPose(facility=facility, pose=pose, approach=approach)
        raise NoPathError(f"kitchen {self.kitchen.name!r}: nowhere free to stand in front of {facility!r}")

    def stand_at(self, facility: str, pose: tuple[float, float, float]) -> StandPose | None:
        """The stand pose the base is in at ``pose``, if it stands docked at ``facility``.

        Docked means facing the facility's front (within 3 degrees) with a free approach
        point straight behind, as :meth:`stand_pose` gives; None when it is not (then the
        base is somewhere on the floor).
        """
        f = self.kitchen.facility(facility)
        normal = np.array([math.cos(f.front), math.sin(f.front)])
        theta = math.atan2(-normal[1], -normal[0])
        heading = math.remainder(float(pose[2]) - theta, math.tau)
        if abs(heading) > math.radians(3.0) or self.base_overlaps(pose) or not self.base_in_floor(pose):
            return None
        xy = np.array(pose[:2], dtype=float)
        docked = (float(pose[0]), float(pose[1]), float(pose[2]))
        for back in (0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0, 1.3):
            approach_xy = xy + normal * back
            approach = (float(approach_xy[0]), float(approach_xy[1]))
            if self.is_free(*approach) and self._dock_line_clear(approach, docked, facility):
                return StandPose(facility=facility, pose=docked, approach=approach)
        return None

    def _dock_line_clear(
        self, approach: tuple[float, float], pose: tuple[float, float, float], facility: str = ""
    ) -> bool:
        """The base square (and the carried arms, but over ``facility``) sweeping to ``pose`` hit nothing."""
        n = max(2, int(math.dist(approach, pose[:2]) / 0.02) + 1)
        for s in np.linspace(0.0, 1.0, n):
            p = (
                approach[0] + s * (pose[0] - approach[0]),
                approach[1] + s * (pose[1] - approach[1]),
                pose[2],
            )
            if self.base_overlaps(p) or not self.base_in_floor(p) or self.arms_inside(p, skip=facility):
                return False
        return True

    def arms_inside(self, pose: tuple[float, float, float] | np.ndarray, *, skip: str = "") -> list[str]:
        """Facilities (other than ``skip``) a carried arm point would be inside at base ``pose``."""
        if not len(self._arm_points):
            return []
        c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
        pts = self._arm_points
        xs = float(pose[0]) + c * pts[:, 0] - s * pts[:, 1]
        ys = float(pose[1]) + s * pts[:, 0] + c * pts[:, 1]
        hits = []
        for f in self._facilities.values():
            if f.name == skip:
                continue
            for x, y, z in zip(xs, ys, pts[:, 2], strict=True):
                if z < f.height and f.contains(x, y):
                    hits.append(f.name)
                    break
        return hits
