"""The collected series on one clock: the joint-state stamps, a column per URDF joint, the base pose.

The joint-state header stamps are the sample clock; every joint and the base
pose (a ``/tf`` chain, odometry) are interpolated onto it. What the import
could not use, fix or find goes into its warnings.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from dataclasses import dataclass

import numpy as np

from review_app.episode import fill_nonfinite, nonfinite_warning
from review_app.robot import Robot

from .decode import _Collected
from .topics import TopicConfig

__all__: list[str] = []

_MAX_LISTED = 8


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ax, ay, az, aw = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
    bx, by, bz, bw = b[:, 0], b[:, 1], b[:, 2], b[:, 3]
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=1,
    )


def _quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    u = q[:, :3]
    w = q[:, 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def _yaw(q: np.ndarray) -> np.ndarray:
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


@dataclass
class _PoseSeries:
    """Timestamped 3D poses (seconds, translation, quaternion xyzw)."""

    t: np.ndarray
    xyz: np.ndarray
    quat: np.ndarray

    @classmethod
    def build(cls, rows: list[tuple[float, ...]]) -> _PoseSeries:
        arr = np.array(rows, dtype=float).reshape(-1, 8)
        arr = arr[np.isfinite(arr).all(axis=1)]
        order = np.argsort(arr[:, 0], kind="stable")
        arr = arr[order]
        # keep the last of repeated stamps
        keep = np.append(np.diff(arr[:, 0]) > 0, True) if len(arr) else np.zeros(0, bool)
        arr = arr[keep]
        quat = arr[:, 4:8].copy()
        norms = np.linalg.norm(quat, axis=1, keepdims=True)
        quat = np.where(norms > 0, quat / np.where(norms > 0, norms, 1.0), np.array([0.0, 0.0, 0.0, 1.0]))
        for k in range(1, len(quat)):  # one hemisphere, so interpolation takes the short way
            if np.dot(quat[k], quat[k - 1]) < 0:
                quat[k] = -quat[k]
        return cls(arr[:, 0], arr[:, 1:4], quat)

    def at(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if len(self.t) == 1:
            return np.tile(self.xyz, (len(t), 1)), np.tile(self.quat, (len(t), 1))
        xyz = np.stack([np.interp(t, self.t, self.xyz[:, k]) for k in range(3)], axis=1)
        quat = np.stack([np.interp(t, self.t, self.quat[:, k]) for k in range(4)], axis=1)
        quat /= np.linalg.norm(quat, axis=1, keepdims=True)
        return xyz, quat


def _joint_clock(col: _Collected, config: TopicConfig, warnings: list[str]) -> np.ndarray:
    stamps = np.unique(np.concatenate([np.asarray(g[0], dtype=np.int64) for g in col.js_groups.values()]))
    order = np.asarray(col.js_receive_order, dtype=np.int64)
    back = int(np.sum(np.diff(order) < 0)) if len(order) > 1 else 0
    if back:
        warnings.append(
            f"{back} joint-state messages arrived with a stamp older than the one before; sorted by stamp"
        )
    dup = len(order) - len(np.unique(order)) - _shared_stamps(col)
    if dup > 0:
        warnings.append(f"{dup} joint-state messages repeated a stamp already seen; kept the last of each")
    if col.js_zero_stamps:
        warnings.append(
            f"{col.js_zero_stamps} joint-state messages had no header stamp; used the time they were recorded"
        )
    if col.js_bad_length:
        warnings.append(
            f"{col.js_bad_length} joint-state messages had a different number of names and positions; skipped them"
        )
    # Stamps closer than float64's resolution at epoch scale (~0.24 us) are one sample.
    t = np.unique(_seconds(stamps))
    if len(t) > 2:
        dt = np.diff(t)
        limit = max(config.gap_s, 5.0 * float(np.median(dt)))
        gaps = np.flatnonzero(dt > limit)
        if len(gaps):
            shown = ", ".join(f"{dt[k]:.2f} s after {t[k] - t[0]:.2f} s" for k in gaps[:_MAX_LISTED])
            more = f" and {len(gaps) - _MAX_LISTED} more" if len(gaps) > _MAX_LISTED else ""
            warnings.append(
                f"{len(gaps)} gaps in the joint states longer than {limit:.2f} s ({shown}{more}); "
                "not filled: replay interpolates across them"
            )
    return t


def _seconds(ns: np.ndarray) -> np.ndarray:
    """Integer nanoseconds to float epoch seconds, rounded once."""
    ns = np.asarray(ns, dtype=np.int64)
    return (ns // 1_000_000_000).astype(np.float64) + (ns % 1_000_000_000).astype(np.float64) * 1e-9


def _shared_stamps(col: _Collected) -> int:
    """Stamps published by more than one joint-state group (partial messages): not duplicates."""
    seen: Counter[int] = Counter()
    for stamps, _ in col.js_groups.values():
        seen.update(set(stamps))
    return sum(n - 1 for n in seen.values() if n > 1)


def _joint_columns(
    col: _Collected, t: np.ndarray, robot: Robot, config: TopicConfig, warnings: list[str]
) -> tuple[dict[str, np.ndarray], list[str]]:
    """Per URDF joint its (N,) column on clock ``t``; plus log names unknown to the URDF."""
    urdf = set(robot.joint_names)
    series: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    unknown: list[str] = []
    nan_count: Counter[str] = Counter()
    for names, (stamps, rows) in col.js_groups.items():
        st = _seconds(np.asarray(stamps, dtype=np.int64))
        mat = np.vstack(rows)
        order = np.argsort(st, kind="stable")
        st, mat = st[order], mat[order]
        keep = np.append(np.diff(st) > 0, True)
        st, mat = st[keep], mat[keep]
        repair = fill_nonfinite(st, mat)
        for k, name in enumerate(names):
            urdf_name = config.rename.get(name, name)
            if urdf_name not in urdf:
                if name not in unknown:
                    unknown.append(name)
                continue
            if repair.empty[k]:  # not one finite value: as if not published
                nan_count[urdf_name] += st.size
                continue
            nan_count[urdf_name] += int(repair.n_filled[k])
            values = repair.values[:, k]
            if urdf_name in series:  # the same joint from two publishers: merge
                t0, v0 = series[urdf_name]
                st2 = np.concatenate([t0, st])
                v2 = np.concatenate([v0, values])
                o2 = np.argsort(st2, kind="stable")
                series[urdf_name] = (st2[o2], v2[o2])
            else:
                series[urdf_name] = (st, values)
    nan_count = +nan_count  # drop the zero counts
    if nan_count:
        warnings.append(nonfinite_warning("joint positions", nan_count))
    columns = {}
    late = []
    for name, (st, values) in series.items():
        columns[name] = np.interp(t, st, values)
        if st[0] - t[0] > config.gap_s:
            late.append(f"{name} ({st[0] - t[0]:.2f} s)")
    if late:
        warnings.append(
            f"joints first published after the log starts, held at their first value before: {', '.join(late)}"
        )
    return columns, unknown


def _log_columns(col: _Collected, t: np.ndarray) -> dict[str, np.ndarray]:
    """Every log joint (by its log name) on clock ``t``, for signals the URDF does not have."""
    out: dict[str, np.ndarray] = {}
    for names, (stamps, rows) in col.js_groups.items():
        st = _seconds(np.asarray(stamps, dtype=np.int64))
        mat = np.vstack(rows)
        order = np.argsort(st, kind="stable")
        st, mat = st[order], mat[order]
        for k, name in enumerate(names):
            ok = np.isfinite(mat[:, k])
            if ok.any() and name not in out:
                out[name] = np.interp(t, st[ok], mat[ok, k])
    return out


def _base_pose(
    col: _Collected,
    t: np.ndarray,
    config: TopicConfig,
    warnings: list[str],
    *,
    odometry_topic: str = "",
    amcl_topic: str = "",
    tf_topics: tuple[str, ...] = (),
    type_of: dict[str, str] | None = None,
) -> tuple[np.ndarray, str]:
    type_of = type_of or {}
    parents: dict[str, Counter[str]] = defaultdict(Counter)
    for (parent, child), rows in col.tf_edges.items():
        parents[child][parent] += len(rows)

    def chain(root: str) -> list[tuple[str, str]] | None:
        edges = []
        frame = config.base_frame
        seen = {frame}
        while frame != root:
            if frame not in parents:
                return None
            counts = parents[frame]
            parent = counts.most_common(1)[0][0]
            if len(counts) > 1:
                warnings.append(f"/tf: frame {frame!r} has several parents {sorted(counts)}; used {parent!r}")
            edges.append((parent, frame))
            frame = parent
            if frame in seen:
                return None
            seen.add(frame)
        return edges[::-1]

    tried = []
    for source in config.base_sources:
        if source in ("tf", "tf_odom"):
            root = config.map_frame if source == "tf" else config.odom_frame
            edges = chain(root)
            if not edges:
                tried.append(f"/tf chain {root} -> {config.base_frame} (not in the log)")
                continue
            xyz = np.zeros((len(t), 3))
            quat = np.tile([0.0, 0.0, 0.0, 1.0], (len(t), 1))
            stale = []
            for edge in edges:
                series = _PoseSeries.build(col.tf_edges[edge])
                e_xyz, e_quat = series.at(t)
                xyz = xyz + _quat_rotate(quat, e_xyz)
                quat = _quat_mul(quat, e_quat)
                if edge not in col.tf_static and len(series.t) > 1:
                    uncovered = max(0.0, series.t[0] - t[0]) + max(0.0, t[-1] - series.t[-1])
                    if uncovered > 1.0:
                        stale.append(f"{edge[0]} -> {edge[1]} ({uncovered:.2f} s)")
            if stale:
                warnings.append(
                    f"/tf edges that do not cover the whole log, held at their ends: {', '.join(stale)}"
                )
            poses = np.column_stack([xyz[:, 0], xyz[:, 1], np.unwrap(_yaw(quat))])
            path = " -> ".join([edges[0][0]] + [e[1] for e in edges])
            what = f"/tf chain {path} (from {', '.join(tf_topics) or '/tf'})"
            if source == "tf_odom":
                warnings.append(
                    f"no /tf chain from {config.map_frame!r}: the base pose is in the odometry frame "
                    f"{config.odom_frame!r}, taken as the map frame"
                )
            for tr in tried:
                warnings.append(f"base pose: tried {tr}")
            return poses, what
        if source in ("odometry", "amcl"):
            topic = odometry_topic if source == "odometry" else amcl_topic
            rows, frames = (
                (col.odom, col.odom_frames) if source == "odometry" else (col.amcl, col.amcl_frames)
            )
            what = "odometry topic" if source == "odometry" else "localisation topic (amcl_pose)"
            if not topic or not rows:
                tried.append(f"{what} {topic or '(none in the log)'} (no messages)")
                continue
            series = _PoseSeries.build(rows)
            xyz, quat = series.at(t)
            poses = np.column_stack([xyz[:, 0], xyz[:, 1], np.unwrap(_yaw(quat))])
            frame = frames.most_common(1)[0][0] if frames else "?"
            if frame != config.map_frame:
                warnings.append(f"the base pose is in the frame {frame!r} of {topic}, taken as the map frame")
            for tr in tried:
                warnings.append(f"base pose: tried {tr}")
            kind = "odometry" if source == "odometry" else "localisation"
            return poses, f"{kind} {topic} ({type_of.get(topic, '?')}, frame {frame})"
    warnings.append(
        f"no base pose in the log (tried {'; '.join(tried) or 'nothing'}): the base is held at the map origin"
    )
    return np.zeros((len(t), 3)), "none (held at the map origin)"
