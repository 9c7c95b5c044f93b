"""A small software rasterizer: flat-shaded triangles with a depth buffer, in numpy, no GPU.

Good enough for a replay clip: a few tens of thousands of triangles at 480p in
tens of milliseconds. Triangles become pixel spans row by row (every candidate
pixel is inside, so no work is wasted on bounding boxes); the nearest fragment
per pixel wins by inverse depth, which is linear in screen space.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["LIGHT_IN_WORLD", "Camera", "Canvas", "shade"]

#: Direction towards the light (from above, front left), world frame.
LIGHT_IN_WORLD = np.array([0.35, -0.55, 0.76]) / np.linalg.norm([0.35, -0.55, 0.76])
#: Nothing nearer the camera than this is drawn (metres).
NEAR_M = 0.05


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: x right, y down, z forward; pixels from the top left."""

    #: 3x3 rotation world -> camera, and the camera's position in the world.
    R_camera_world: np.ndarray
    position_in_world: np.ndarray
    focal_px: float
    width: int
    height: int

    @classmethod
    def look_at(
        cls, eye: np.ndarray, target: np.ndarray, *, width: int, height: int, fov_y_deg: float = 45.0
    ) -> Camera:
        """A camera at ``eye`` looking at ``target`` with the world's z up."""
        eye = np.asarray(eye, dtype=float)
        forward = np.asarray(target, dtype=float) - eye
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        if np.linalg.norm(right) < 1e-9:  # looking straight down
            right = np.array([1.0, 0.0, 0.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        R = np.stack([right, -up, forward])
        focal = height / 2 / math.tan(math.radians(fov_y_deg) / 2)
        return cls(R, eye, focal, width, height)

    def to_camera(self, points_in_world: np.ndarray) -> np.ndarray:
        """(N, 3) points in the camera frame."""
        return (np.asarray(points_in_world) - self.position_in_world) @ self.R_camera_world.T

    def project(self, points_in_world: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pixel x, y and depth (metres along the view) of (N, 3) world points."""
        p = self.to_camera(points_in_world)
        z = p[:, 2]
        safe = np.where(z > 1e-9, z, 1e-9)
        return (
            self.focal_px * p[:, 0] / safe + self.width / 2,
            self.focal_px * p[:, 1] / safe + self.height / 2,
            z,
        )


def shade(rgb: np.ndarray, normals_in_world: np.ndarray) -> np.ndarray:
    """(F, 3) uint8 flat-shaded face colours: ambient plus two-sided diffuse light."""
    lambert = np.abs(np.asarray(normals_in_world) @ LIGHT_IN_WORLD)
    factor = 0.42 + 0.58 * lambert
    return np.clip(np.asarray(rgb, dtype=np.float32) * factor[:, None], 0, 255).astype(np.uint8)


class Canvas:
    """An RGB image with an inverse-depth buffer (0: nothing drawn)."""

    def __init__(self, camera: Camera, background_rgb: tuple[int, int, int] = (246, 246, 243)) -> None:
        self.camera = camera
        self.color = np.empty((camera.height, camera.width, 3), dtype=np.uint8)
        self.color[:] = background_rgb
        self.inv_depth = np.zeros((camera.height, camera.width), dtype=np.float32)

    def copy(self) -> Canvas:
        out = Canvas.__new__(Canvas)
        out.camera = self.camera
        out.color = self.color.copy()
        out.inv_depth = self.inv_depth.copy()
        return out

    def draw_triangles(
        self,
        vertices_in_world: np.ndarray,
        faces: np.ndarray,
        face_rgb: np.ndarray,
        *,
        two_sided: np.ndarray | bool = True,
    ) -> int:
        """Draw triangles with the depth test; returns how many pixels were written.

        Args:
            vertices_in_world: (V, 3) points.
            faces: (F, 3) indices into them.
            face_rgb: (F, 3) uint8 colour of each face (already shaded).
            two_sided: per face (or for all), whether to draw it also when it faces away.
        """
        cam = self.camera
        W, H = cam.width, cam.height
        sx, sy, z = (a.astype(np.float32) for a in cam.project(vertices_in_world))
        f0, f1, f2 = faces[:, 0], faces[:, 1], faces[:, 2]
        x0, y0, x1, y1, x2, y2 = sx[f0], sy[f0], sx[f1], sy[f1], sx[f2], sy[f2]
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        # y points down on screen, so a face wound counter-clockwise seen from outside has area < 0
        back = area > 0
        keep = (np.abs(area) > 1e-6) & (np.minimum(np.minimum(z[f0], z[f1]), z[f2]) > NEAR_M)
        keep &= ~back | np.asarray(two_sided)
        y_lo = np.maximum(np.ceil(np.minimum(np.minimum(y0, y1), y2) - 0.5), 0)
        y_hi = np.minimum(np.floor(np.maximum(np.maximum(y0, y1), y2) - 0.5), H - 1)
        keep &= (
            (y_hi >= y_lo)
            & (np.maximum(np.maximum(x0, x1), x2) >= 0)
            & (np.minimum(np.minimum(x0, x1), x2) <= W)
        )
        tri = np.flatnonzero(keep)
        if tri.size == 0:
            return 0
        # the edge functions below want area > 0: swap two corners of the faces that have it negative
        swap = ~back[tri]
        x0, y0, x1, y1, x2, y2 = (a[tri] for a in (x0, y0, x1, y1, x2, y2))
        x1, x2 = np.where(swap, x2, x1), np.where(swap, x1, x2)
        y1, y2 = np.where(swap, y2, y1), np.where(swap, y1, y2)
        iz0 = 1.0 / z[f0[tri]]
        iz1 = np.where(swap, 1.0 / z[f2[tri]], 1.0 / z[f1[tri]])
        iz2 = np.where(swap, 1.0 / z[f1[tri]], 1.0 / z[f2[tri]])
        area = np.abs(area[tri])
        # edge functions e_k = A_k x + B_k y + C_k, all >= 0 inside; barycentric w_k = e_k / area
        A = (y1 - y2, y2 - y0, y0 - y1)
        B = (x2 - x1, x0 - x2, x1 - x0)
        C = (x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0)
        # inverse depth as a plane in screen space
        da = (A[0] * iz0 + A[1] * iz1 + A[2] * iz2) / area
        db = (B[0] * iz0 + B[1] * iz1 + B[2] * iz2) / area
        dc = (C[0] * iz0 + C[1] * iz1 + C[2] * iz2) / area
        rows = (y_hi[tri] - y_lo[tri] + 1).astype(np.int64)
        row_tri = np.repeat(np.arange(tri.size), rows)
        row_y = (
            np.arange(row_tri.size)
            - np.repeat(np.cumsum(rows) - rows, rows)
            + np.repeat(y_lo[tri].astype(np.int64), rows)
        )
        py = row_y.astype(np.float32) + 0.5
        lo = np.full(row_tri.size, -np.inf, dtype=np.float32)
        hi = np.full(row_tri.size, np.inf, dtype=np.float32)
        with np.errstate(divide="ignore", invalid="ignore"):
            for k in range(3):
                a = A[k][row_tri]
                b = B[k][row_tri] * py + C[k][row_tri]
                bound = -b / a
                lo = np.where(a > 0, np.maximum(lo, bound), lo)
                hi = np.where(a < 0, np.minimum(hi, bound), hi)
                hi = np.where((a == 0) & (b < 0), -np.inf, hi)
        first = np.maximum(np.ceil(lo - 0.5), 0)
        last = np.minimum(np.floor(hi - 0.5), W - 1)
        count = np.maximum(last - first + 1, 0).astype(np.int64)
        n = int(count.sum())
        if n == 0:
            return 0
        frag_row = np.repeat(np.arange(row_tri.size), count)
        px = (
            np.arange(n)
            - np.repeat(np.cumsum(count) - count, count)
            + np.repeat(first.astype(np.int64), count)
        )
        ft = row_tri[frag_row]
        fy = row_y[frag_row]
        inv = da[ft] * (px.astype(np.float32) + 0.5) + db[ft] * (fy.astype(np.float32) + 0.5) + dc[ft]
        pix = fy * W + px
        # nearest fragment per pixel: sort by pixel, then by inverse depth descending
        order = np.lexsort((-inv, pix))
        pix_sorted = pix[order]
        lead = np.ones(n, dtype=bool)
        lead[1:] = pix_sorted[1:] != pix_sorted[:-1]
        best = order[lead]
        depth = self.inv_depth.reshape(-1)
        wins = inv[best] > depth[pix[best]]
        best = best[wins]
        target = pix[best]
        depth[target] = inv[best]
        self.color.reshape(-1, 3)[target] = np.asarray(face_rgb)[tri[ft[best]]]
        return int(target.size)

    def draw_polyline(
        self, points_in_world: np.ndarray, rgb: tuple[int, int, int], *, width_px: int = 2, lift: float = 1.02
    ) -> None:
        """A polyline through (N, 3) points, dots every pixel, behind what is nearer (``lift`` biases it forward)."""
        pts = np.asarray(points_in_world, dtype=float)
        if len(pts) < 2:
            return
        sx, sy, z = self.camera.project(pts)
        steps = np.maximum(np.ceil(np.hypot(np.diff(sx), np.diff(sy))), 1).astype(np.int64)
        seg = np.repeat(np.arange(len(pts) - 1), steps)
        frac = (np.arange(seg.size) - np.repeat(np.cumsum(steps) - steps, steps)) / np.repeat(steps, steps)
        ok = (z[seg] > NEAR_M) & (z[seg + 1] > NEAR_M)
        seg, frac = seg[ok], frac[ok]
        x = sx[seg] + frac * (sx[seg + 1] - sx[seg])
        y = sy[seg] + frac * (sy[seg + 1] - sy[seg])
        inv = (1 / z[seg] + frac * (1 / z[seg + 1] - 1 / z[seg])) * lift
        W, H = self.camera.width, self.camera.height
        depth = self.inv_depth.reshape(-1)
        color = self.color.reshape(-1, 3)
        for dx in range(width_px):
            for dy in range(width_px):
                px = np.floor(x).astype(np.int64) + dx - width_px // 2
                py = np.floor(y).astype(np.int64) + dy - width_px // 2
                inside = (px >= 0) & (px < W) & (py >= 0) & (py < H)
                pix = py[inside] * W + px[inside]
                front = inv[inside] >= depth[pix]
                color[pix[front]] = rgb
