"""Assembling an :class:`Episode` from what walking a file collected (a :class:`_Scan`).

Joint states and transforms are put in file order and checked (time must not
go backwards), NaN and infinite joint positions and base poses are filled
from their neighbours as ``review-app import`` fills them
(:func:`review_app.episode.model.fill_nonfinite`) and listed in the warnings,
the base pose is put on the joint-state clock, the yaw back on the file's
grid, and the JSON events are decoded with messages naming the field that is
wrong.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from review_app.episode.model import (
    BaseTarget,
    CausalEvent,
    Episode,
    EpisodeMeta,
    ObjectState,
    PlanStep,
    fill_nonfinite,
    nonfinite_warning,
)
from review_app.errors import EpisodeFileError

from .format import (
    DEFAULT_BASE_FRAME,
    FORMAT_VERSION,
    MAP_FRAME,
    REQUIRED_TOPICS,
    TOPIC_BASE_TARGET,
    TOPIC_CAUSAL,
    TOPIC_JOINT_STATES,
    TOPIC_OBJECTS,
    TOPIC_PLAN,
    TOPIC_TF,
    YAW_STEP_RAD,
)
from .recovery import _nothing_to_open, _recovered, _trim_to_base_poses
from .units import _iso, _parse_turns, _sec, _wrap_steps, _yaw_from_quaternion, _yaw_steps, ns_to_seconds
from .walker import _Scan

if TYPE_CHECKING:
    from review_app.robot import Robot

__all__: list[str] = []


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def _first_bad_step(stamps: np.ndarray, *, strict: bool) -> int | None:
    if stamps.size < 2:
        return None
    d = np.diff(stamps)
    bad = np.flatnonzero(d <= 0 if strict else d < 0)
    return int(bad[0]) + 1 if bad.size else None


def _order(keys: np.ndarray, *arrays: np.ndarray) -> list[np.ndarray]:
    if keys.size > 1 and not np.all(np.diff(keys) > 0):
        idx = np.argsort(keys, kind="stable")
        return [a[idx] for a in arrays]
    return list(arrays)


def _joint_columns(
    blocks: list[tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray]],
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray, np.ndarray | None]:
    """Keys, stamps, names and positions of all joint-state messages.

    The last item is None when every message names the same joints; else the
    (N, J) mask of the entries a message published (the union of the names).
    """
    keys = np.concatenate([b[0] for b in blocks])
    stamps = np.concatenate([b[1] for b in blocks])
    first = blocks[0][2]
    published: np.ndarray | None = None
    if all(b[2] == first for b in blocks):
        names = first
        positions = np.concatenate([b[3] for b in blocks], axis=0)
        keys, stamps, positions = _order(keys, keys, stamps, positions)
    else:
        # Messages name different joints: take the union, carry each joint's last value.
        order: dict[str, int] = {}
        for b in blocks:
            for n in b[2]:
                order.setdefault(n, len(order))
        names = tuple(order)
        positions = np.full((stamps.shape[0], len(names)), np.nan)
        published = np.zeros(positions.shape, dtype=bool)
        row = 0
        for b in blocks:
            k = b[3].shape[0]
            cols = [order[n] for n in b[2]]
            positions[row : row + k, cols] = b[3]
            published[row : row + k, cols] = True
            row += k
        keys, stamps, positions, published = _order(keys, keys, stamps, positions, published)
    return keys, stamps, names, positions, published


def _fill_gaps(positions: np.ndarray, published: np.ndarray) -> np.ndarray:
    """Forward-fill the entries no message published, then back-fill the leading ones."""
    out = positions.copy()
    for j in range(out.shape[1]):
        col = out[:, j]
        missing = ~published[:, j]
        if not missing.any():
            continue
        idx = np.where(~missing, np.arange(col.size), 0)
        np.maximum.accumulate(idx, out=idx)
        col[:] = col[idx]
        first = np.flatnonzero(~missing)
        if first.size:
            col[: first[0]] = col[first[0]]
    return out


def _repair_joints(
    name: str,
    js_ns: np.ndarray,
    joint_names: tuple[str, ...],
    positions: np.ndarray,
    published: np.ndarray | None,
    repairs: list[str],
) -> tuple[tuple[str, ...], np.ndarray]:
    """Joint positions with NaN/inf filled as ``review-app import`` fills them (noted in ``repairs``).

    A joint without a single finite position is left out, as import leaves
    out a joint the log lacks; gaps between messages naming other joints are
    then carried over from the joint's last value.
    """
    finite = np.isfinite(positions)
    bad = ~finite if published is None else published & ~finite
    if bad.any():
        repair = fill_nonfinite((js_ns - js_ns[0]).astype(np.float64), positions, where=published)
        positions = repair.values
        counts = {joint_names[j]: int(repair.n_filled[j]) for j in np.flatnonzero(repair.n_filled)}
        if counts:
            i = int(np.flatnonzero(bad[:, repair.n_filled > 0].any(axis=1))[0])
            repairs.append(
                f"{name}: {TOPIC_JOINT_STATES}: {nonfinite_warning('joint positions', counts)} "
                f"(the first at {_where(js_ns, i)})"
            )
        if repair.empty.any():
            gone = [joint_names[j] for j in np.flatnonzero(repair.empty)]
            repairs.append(
                f"{name}: {TOPIC_JOINT_STATES}: not one finite position for {', '.join(gone)}: "
                "left out of the episode (the robot model holds them at their default value)"
            )
            keep = ~repair.empty
            joint_names = tuple(n for n, k in zip(joint_names, keep, strict=True) if k)
            positions = positions[:, keep]
            if published is not None:
                published = published[:, keep]
    if published is not None:
        positions = _fill_gaps(positions, published)
    return joint_names, positions


def _json_field(obj: Any, key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if not isinstance(obj, dict) or key not in obj:
        raise EpisodeFileError(f"{where}: missing field {key!r}")
    value = obj[key]
    if kind is float:
        kind = (int, float)
    if not isinstance(value, kind) or isinstance(value, bool):
        raise EpisodeFileError(f"{where}: field {key!r} has the wrong type ({type(value).__name__})")
    return value


def _json_list(obj: Any, key: str, where: str) -> tuple[str, ...]:
    value = _json_field(obj, key, list, where)
    if not all(isinstance(v, str) for v in value):
        raise EpisodeFileError(f"{where}: field {key!r} must be a list of strings")
    return tuple(value)


def _json_events(s: _Scan) -> dict[str, list[tuple[int, dict[str, Any]]]]:
    out: dict[str, list[tuple[int, dict[str, Any]]]] = {}
    for topic, msgs in s.json_msgs.items():
        msgs = sorted(msgs, key=lambda m: (m[0], m[2]))
        decoded = []
        for i, (_, log_time, _, data) in enumerate(msgs):
            try:
                obj = json.loads(data, parse_constant=_reject_constant)
            except (ValueError, UnicodeDecodeError) as exc:
                raise EpisodeFileError(f"{s.name}: {topic} message {i} is not valid JSON: {exc}") from None
            decoded.append((log_time, obj))
        out[topic] = decoded
    return out


def _event_time(obj: Any, log_time: int, where: str) -> float:
    if isinstance(obj, dict) and "t_ns" in obj:
        return _sec(_json_field(obj, "t_ns", int, where))
    return _sec(log_time)


def _assemble_events(
    s: _Scan,
) -> tuple[tuple[PlanStep, ...], tuple[ObjectState, ...], tuple[CausalEvent, ...], tuple[BaseTarget, ...]]:
    ev = _json_events(s)
    plan = []
    for i, (_, obj) in enumerate(ev.get(TOPIC_PLAN, [])):
        where = f"{s.name}: {TOPIC_PLAN} message {i}"
        t0 = _sec(_json_field(obj, "t_start_ns", int, where))
        t1 = _sec(_json_field(obj, "t_stop_ns", int, where))
        if t1 < t0:
            raise EpisodeFileError(f"{where}: plan step stops before it starts (time going backwards)")
        plan.append(
            PlanStep(
                name=_json_field(obj, "name", str, where),
                parameters=_json_list(obj, "parameters", where),
                t_start=t0,
                t_stop=t1,
                outcome=_json_field(obj, "outcome", str, where),
            )
        )
    objects = []
    for i, (log_time, obj) in enumerate(ev.get(TOPIC_OBJECTS, [])):
        try:  # fast path: a well-formed message of our own
            p = obj["position"]
            fields = (obj["name"], obj["facility"], obj["characteristic"], obj["held_by"], obj["kind"])
            t_ns = obj["t_ns"]
            if type(t_ns) is int and all(type(f) is str for f in fields):
                position = (float(p["x"]), float(p["y"]), float(p["z"]))
                objects.append(ObjectState(_sec(t_ns), fields[0], position, *fields[1:]))
                continue
        except (KeyError, TypeError, ValueError):
            pass
        where = f"{s.name}: {TOPIC_OBJECTS} message {i}"
        p = _json_field(obj, "position", dict, where)
        objects.append(
            ObjectState(
                t=_event_time(obj, log_time, where),
                name=_json_field(obj, "name", str, where),
                position=(
                    float(_json_field(p, "x", float, where)),
                    float(_json_field(p, "y", float, where)),
                    float(_json_field(p, "z", float, where)),
                ),
                facility=_json_field(obj, "facility", str, where),
                characteristic=_json_field(obj, "characteristic", str, where),
                held_by=obj.get("held_by", "") if isinstance(obj.get("held_by", ""), str) else "",
                kind=obj.get("kind", "") if isinstance(obj.get("kind", ""), str) else "",
            )
        )
    causal = []
    for i, (log_time, obj) in enumerate(ev.get(TOPIC_CAUSAL, [])):
        where = f"{s.name}: {TOPIC_CAUSAL} message {i}"
        causal.append(
            CausalEvent(
                t=_event_time(obj, log_time, where),
                event=_json_field(obj, "event", str, where),
                causes=_json_list(obj, "causes", where) if "causes" in obj else (),
            )
        )
    targets = []
    for i, (log_time, obj) in enumerate(ev.get(TOPIC_BASE_TARGET, [])):
        where = f"{s.name}: {TOPIC_BASE_TARGET} message {i}"
        targets.append(
            BaseTarget(
                t=_event_time(obj, log_time, where),
                x=float(_json_field(obj, "x", float, where)),
                y=float(_json_field(obj, "y", float, where)),
                theta=float(_json_field(obj, "theta", float, where)),
            )
        )
    return tuple(plan), tuple(objects), tuple(causal), tuple(targets)


def _where(stamps: np.ndarray, i: int) -> str:
    t = _sec(int(stamps[i]))
    rel = (int(stamps[i]) - int(stamps[0])) / 1e9
    return f"message {i} (t = {_iso(t)}, {rel:+.3f} s from the first)"


def _episode_meta(name: str, meta_items: dict[str, str], robot: Robot | None, t_first: float) -> EpisodeMeta:
    """The :class:`EpisodeMeta` of the file's metadata record (``t_first``: the first sample's time)."""
    start_ns = meta_items.get("start_time_ns")
    try:
        start = _sec(int(start_ns)) if start_ns is not None else t_first
    except ValueError:
        raise EpisodeFileError(f"{name}: metadata start_time_ns {start_ns!r} is not an integer") from None
    return EpisodeMeta(
        episode_id=meta_items.get("episode_id", Path(name).stem),
        robot=meta_items.get("robot", robot.name if robot is not None else ""),
        map=meta_items.get("map", ""),
        scene=meta_items.get("scene", ""),
        task=meta_items.get("task", ""),
        start_time=start,
        timezone=meta_items.get("timezone", "UTC"),
        source=meta_items.get("source", "mcap"),
    )


def _assemble(s: _Scan, robot: Robot | None) -> Episode:
    name = s.name
    topics = {c.topic for c in s.channels.values()}
    missing = [t for t in REQUIRED_TOPICS if t not in topics]
    if missing:
        if s.truncation:
            raise _nothing_to_open(name, s.truncation, "its channels were written")
        present = ", ".join(sorted(topics)) or "none"
        raise EpisodeFileError(
            f"{name}: required channels missing: {', '.join(missing)} (channels present: {present})"
        )
    if not s.js_blocks:
        if s.truncation:
            raise _nothing_to_open(name, s.truncation, "its first joint state")
        raise EpisodeFileError(f"{name}: no messages on {TOPIC_JOINT_STATES}")
    base_frame = s.frame or (s.meta or {}).get("base_frame") or s.base_frame or DEFAULT_BASE_FRAME
    if not s.tf_blocks:
        if s.truncation:
            raise _nothing_to_open(name, s.truncation, "its first base pose")
        into = sorted(f"{p} -> {c}" for p, c in s.tf_pairs if c.lstrip("/") == base_frame)
        others = len(s.tf_pairs) - len(into)
        if not s.tf_pairs:
            seen = "no transforms at all"
        else:
            seen = f"into {base_frame}: {', '.join(into) or 'none'}; {others} other transform{'s' * (others != 1)}"
        raise EpisodeFileError(
            f"{name}: {TOPIC_TF} has no transform {MAP_FRAME} -> {base_frame} ({seen}); "
            "a recording with a longer transform chain imports with `review-app import`"
        )

    _, js_ns, joint_names, positions, published = _joint_columns(s.js_blocks)
    bad = _first_bad_step(js_ns, strict=True)
    if bad is not None:
        verb = "repeats the time of" if js_ns[bad] == js_ns[bad - 1] else "goes back in time from"
        raise EpisodeFileError(
            f"{name}: time going backwards in {TOPIC_JOINT_STATES}: {_where(js_ns, bad)} {verb} the message before, "
            f"by {(int(js_ns[bad - 1]) - int(js_ns[bad])) / 1e9:.9f} s"
        )
    repairs: list[str] = []
    joint_names, positions = _repair_joints(name, js_ns, joint_names, positions, published, repairs)

    tf_keys = np.concatenate([b[0] for b in s.tf_blocks])
    tf_ns = np.concatenate([b[1] for b in s.tf_blocks])
    xf = np.concatenate([b[2] for b in s.tf_blocks], axis=0)
    tf_ns, xf = _order(tf_keys, tf_ns, xf)
    bad = _first_bad_step(tf_ns, strict=False)
    if bad is not None:
        raise EpisodeFileError(
            f"{name}: time going backwards in {TOPIC_TF}: {_where(tf_ns, bad)} is "
            f"{(int(tf_ns[bad - 1]) - int(tf_ns[bad])) / 1e9:.9f} s before the message before"
        )
    # x, y and the rotation: a transform with any of them NaN or infinite is a gap.
    pose_ok = np.isfinite(xf[:, [0, 1, 3, 4, 5, 6]]).all(axis=1)
    if not pose_ok.any():
        raise EpisodeFileError(
            f"{name}: no usable base pose in {TOPIC_TF}: all {tf_ns.shape[0]:,} transforms "
            f"{MAP_FRAME} -> {base_frame} have NaN or infinite values"
        )

    warnings: list[str] = []
    dropped = 0
    if s.truncation:
        js_ns, positions, dropped = _trim_to_base_poses(name, s.truncation, js_ns, positions, tf_ns)
    meta_items = s.meta or {}
    try:
        turns = _parse_turns(meta_items.get("base_yaw_turns", ""))
    except ValueError:
        raise EpisodeFileError(f"{name}: metadata base_yaw_turns is not a list of index:turns") from None
    wrapped = meta_items.get("base_yaw") == "wrapped"
    try:
        if pose_ok.all():
            yaw = _yaw_from_quaternion(xf[:, 3], xf[:, 4], xf[:, 5], xf[:, 6], turns=turns)
        else:
            kept = np.flatnonzero(pose_ok)
            # A turn noted at a gap counts from the next usable transform.
            kept_turns = {int(np.searchsorted(kept, i)): k for i, k in turns.items()}
            yaw = np.full(tf_ns.shape[0], np.nan)
            yaw[kept] = _yaw_from_quaternion(*(xf[kept, c] for c in (3, 4, 5, 6)), turns=kept_turns)
    except ValueError as exc:
        raise EpisodeFileError(f"{name}: {TOPIC_TF}: {exc}") from None
    pose = np.column_stack([xf[:, 0], xf[:, 1], yaw])
    if not pose_ok.all():
        pose = fill_nonfinite((tf_ns - tf_ns[0]).astype(np.float64), pose).values
        pose[:, 2] = _yaw_steps(pose[:, 2]).astype(np.float64) * YAW_STEP_RAD
        counts = {f"{MAP_FRAME} -> {base_frame}": int((~pose_ok).sum())}
        repairs.append(
            f"{name}: {TOPIC_TF}: {nonfinite_warning('base poses', counts)} "
            f"(the first at {_where(tf_ns, int(np.flatnonzero(~pose_ok)[0]))})"
        )
    if js_ns.shape == tf_ns.shape and np.array_equal(js_ns, tf_ns):
        base = pose
    else:
        # Different clocks (imports): interpolate the base pose onto the joint-state times.
        tq = (js_ns - js_ns[0]).astype(np.float64)
        tp = (tf_ns - js_ns[0]).astype(np.float64)
        if tp.size > 1:
            keep_tf = np.concatenate([[True], np.diff(tp) > 0])
            tp, pose = tp[keep_tf], pose[keep_tf]
        theta = np.interp(tq, tp, pose[:, 2])
        theta = _yaw_steps(theta).astype(np.float64) * YAW_STEP_RAD
        base = np.column_stack([np.interp(tq, tp, pose[:, 0]), np.interp(tq, tp, pose[:, 1]), theta])
    if wrapped:
        base[:, 2] = _wrap_steps(_yaw_steps(base[:, 2])).astype(np.float64) * YAW_STEP_RAD

    t = ns_to_seconds(js_ns)
    version = meta_items.get("format_version", FORMAT_VERSION)
    if s.meta is not None and version.split(".")[0] != FORMAT_VERSION.split(".")[0]:
        raise EpisodeFileError(
            f"{name}: written in episode format version {version}; this review_app reads version {FORMAT_VERSION}"
        )
    meta = _episode_meta(name, meta_items, robot, float(t[0]))
    plan, objects, causal, targets = _assemble_events(s)
    # Warnings the writer was given (an import's list of ignored or derived joints, say).
    try:
        recorded = json.loads(meta_items.get("warnings", "[]"))
    except json.JSONDecodeError:
        recorded = [f"{name}: metadata 'warnings' is not a JSON list; ignored"]
    warnings.extend(str(w) for w in recorded if str(w) not in warnings)
    warnings.extend(w for w in repairs if w not in warnings)

    if s.truncation:
        n_msgs = sum(s.counts.values())
        warnings.append(_recovered(name, s.truncation, n_msgs, js_ns, float(t[-1]), meta.timezone, dropped))
    if robot is not None:
        from review_app.robot import joint_report

        report = joint_report(robot, joint_names)
        warnings.extend(f"{name}: {w}" for w in (report.refusal(), *report.warnings()) if w)
    return Episode(
        meta=meta,
        t=t,
        joint_names=joint_names,
        joint_positions=positions,
        base_poses=base,
        plan=plan,
        objects=objects,
        causal=causal,
        base_targets=targets,
        warnings=tuple(warnings),
    )
