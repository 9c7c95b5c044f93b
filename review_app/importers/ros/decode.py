"""Decoding a log's messages into the series an import needs (:class:`_Collected`).

Message types are registered from the definitions stored in the log, so
custom types (``pr2_msgs/PressureState``) and old ones (``tf/tfMessage``,
``roslib/Header``) decode; a type the log does not define falls back to the
standard ROS type of that name (:class:`_Types`).
"""

from __future__ import annotations

from collections import Counter, OrderedDict, defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .bags import _Conn, _Source
from .discovery import TopicPlan
from .topics import _frame

__all__: list[str] = []


#: Type stores already built, by (encoding, type, definition format, definition): a log of the same
#: types (the same robot's next log) reuses the store and the deserializers rosbags compiled into it.
_STORES: OrderedDict[tuple[str, str, str, str], tuple[Any, str, str]] = OrderedDict()
_STORES_KEPT = 64


class _Types:
    """Type stores built from the definitions the log carries, lazily per type (one store per type and
    definition, kept for later imports: see :data:`_STORES`)."""

    def __init__(self) -> None:
        self._ready: dict[tuple[str, str], str] = {}  # (encoding, type) -> "" ok / error text
        self._store_of: dict[tuple[str, str], Any] = {}
        self.from_log: set[str] = set()
        self.from_stock: set[str] = set()

    def ensure(self, conn: _Conn) -> str:
        """Make ``conn``'s type decodable; return "" or why it cannot be."""
        key = (conn.encoding, conn.msgtype)
        if key in self._ready:
            return self._ready[key]
        built = (conn.encoding, conn.msgtype, conn.defformat, conn.msgdef)
        if built in _STORES:
            _STORES.move_to_end(built)
            store, err, origin = _STORES[built]
        else:
            store, err, origin = _STORES[built] = _build_store(conn)
            while len(_STORES) > _STORES_KEPT:
                _STORES.popitem(last=False)
        if origin == "log":
            self.from_log.add(conn.msgtype)
        elif origin == "stock":
            self.from_stock.add(conn.msgtype)
        self._store_of[key] = store
        self._ready[key] = err
        return err

    def decoder(self, conn: _Conn) -> Callable[[bytes], Any]:
        store = self._store_of[(conn.encoding, conn.msgtype)]
        if conn.encoding == "ros1":
            return lambda raw: store.deserialize_ros1(raw, conn.msgtype)
        return lambda raw: store.deserialize_cdr(raw, conn.msgtype)


def _build_store(conn: _Conn) -> tuple[Any, str, str]:
    """A type store that decodes ``conn``'s type: (store, "" or why it cannot, "log"/"stock"/"" where
    the definition came from). The log's stored definition first; types it refers to but does not
    define (std_msgs/Header when an old bag defines only roslib/Header), or a type it does not define at
    all, from the standard ROS store of its encoding."""
    from rosbags.typesys import Stores, get_types_from_idl, get_types_from_msg, get_typestore

    if conn.encoding not in ("ros1", "cdr"):
        return None, f"message encoding {conn.encoding!r} is not ROS (ros1 or cdr)", ""
    store = get_typestore(Stores.EMPTY)
    stock = get_typestore(Stores.ROS1_NOETIC if conn.encoding == "ros1" else Stores.LATEST)
    typs: dict[str, Any] = {}
    err = origin = ""
    try:
        if conn.defformat == "msg" and conn.msgdef.strip():
            typs.update(get_types_from_msg(conn.msgdef, conn.msgtype))
            origin = "log"
        elif conn.defformat == "idl" and conn.msgdef.strip():
            sep = "=" * 80 + "\n"
            parts = conn.msgdef.split(sep)[1:] if conn.msgdef.startswith(sep + "IDL: ") else [conn.msgdef]
            for part in parts:
                typs.update(get_types_from_idl(part.split("\n", 1)[1] if part.startswith("IDL: ") else part))
            origin = "log"
    except Exception as exc:  # the typesys parser raises its own error types
        err = f"its stored definition of {conn.msgtype} does not parse ({exc})"
        origin = ""
    if not typs:
        if conn.msgtype in stock.fielddefs:
            origin = "stock"
        elif not err:
            err = f"the log stores no definition of {conn.msgtype} and it is not a standard ROS type"
    if err and conn.msgtype not in stock.fielddefs:
        return store, err, origin
    if not typs and conn.msgtype in stock.fielddefs:
        typs[conn.msgtype] = stock.fielddefs[conn.msgtype]
    todo = [ref for fields in list(typs.values()) for ref in _type_refs(fields)]
    while todo:
        ref = todo.pop()
        if ref in typs or ref not in stock.fielddefs:
            continue
        typs[ref] = stock.fielddefs[ref]
        todo.extend(_type_refs(typs[ref]))
    try:
        store.register(typs)
        store.get_msgdef(conn.msgtype)
    except Exception as exc:  # conflicting or incomplete definitions
        err = f"cannot register {conn.msgtype} ({exc})"
    return store, err, origin


def _type_refs(node: Any) -> list[str]:
    """Message type names (``pkg/msg/Name``) a type's field definitions refer to."""
    if isinstance(node, str):
        return [node] if "/msg/" in node else []
    if isinstance(node, tuple | list):
        return [ref for item in node for ref in _type_refs(item)]
    return []


def _stamp_ns(msg: Any) -> int:
    header = getattr(msg, "header", None)
    stamp = getattr(header, "stamp", None)
    if stamp is None:
        return 0
    sec = getattr(stamp, "sec", getattr(stamp, "secs", 0))
    nsec = getattr(stamp, "nanosec", getattr(stamp, "nsecs", 0))
    return int(sec) * 1_000_000_000 + int(nsec)


@dataclass
class _Collected:
    js_groups: dict[tuple[str, ...], tuple[list[int], list[np.ndarray]]] = field(default_factory=dict)
    js_receive_order: list[int] = field(default_factory=list)
    js_zero_stamps: int = 0
    js_bad_length: int = 0
    #: (parent, child) -> (stamp s, x, y, z, qx, qy, qz, qw) rows; not the edges below the base frame
    #: (the robot's own links: no base pose goes through them)
    tf_edges: dict[tuple[str, str], list[tuple[float, ...]]] = field(
        default_factory=lambda: defaultdict(list)
    )
    tf_static: set[tuple[str, str]] = field(default_factory=set)
    odom: list[tuple[float, ...]] = field(default_factory=list)
    odom_frames: Counter[str] = field(default_factory=Counter)
    amcl: list[tuple[float, ...]] = field(default_factory=list)
    amcl_frames: Counter[str] = field(default_factory=Counter)
    #: hand -> (stamp s, opening m) from GripperCommand feedback
    gripper: dict[str, list[tuple[float, float]]] = field(default_factory=lambda: defaultdict(list))
    #: hand -> (stamp s, opening m) of each GripperCommand goal or command (the opening asked for)
    gripper_goals: dict[str, list[tuple[float, float]]] = field(default_factory=lambda: defaultdict(list))
    #: hand -> (stamp s, opening m) of each GripperCommand result (the opening reached)
    gripper_results: dict[str, list[tuple[float, float]]] = field(default_factory=lambda: defaultdict(list))
    #: FollowJointTrajectory results: (stamp s, error code, error string)
    results: list[tuple[float, int, str]] = field(default_factory=list)
    #: The URDF text of a /robot_description topic ("" for none).
    robot_description: str = ""
    #: Joint trajectory commands: (start stamp ns, names, [(offset ns, positions)]).
    trajectories: list[tuple[int, tuple[str, ...], list[tuple[int, np.ndarray]]]] = field(
        default_factory=list
    )
    pressure: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    decode_errors: Counter[str] = field(default_factory=Counter)
    undecodable: dict[str, str] = field(default_factory=dict)
    #: Types the log does not define, decoded with the standard ROS definitions.
    stock_types: set[str] = field(default_factory=set)
    messages: int = 0


def _duration_ns(d: Any) -> int:
    sec = getattr(d, "sec", getattr(d, "secs", 0))
    nsec = getattr(d, "nanosec", getattr(d, "nsecs", 0))
    return int(sec) * 1_000_000_000 + int(nsec)


def _add_joint_sample(out: _Collected, names: tuple[str, ...], positions: Any, stamp: int, t_ns: int) -> None:
    pos = np.asarray(positions, dtype=float)
    if len(pos) != len(names):
        out.js_bad_length += 1
        return
    if stamp == 0:
        out.js_zero_stamps += 1
        stamp = t_ns
    group = out.js_groups.setdefault(names, ([], []))
    group[0].append(stamp)
    group[1].append(pos)
    out.js_receive_order.append(stamp)


def _joints(out: _Collected, msg: Any, t_ns: int) -> None:
    """One joint message, whichever type carries it, into the joint-state groups."""
    if hasattr(msg, "position") and hasattr(msg, "name"):  # sensor_msgs/JointState
        _add_joint_sample(out, tuple(msg.name), msg.position, _stamp_ns(msg), t_ns)
    elif hasattr(msg, "feedback"):  # FollowJointTrajectory feedback (ROS 1 action or ROS 2 message)
        fb = msg.feedback
        stamp = _stamp_ns(fb) or _stamp_ns(msg)
        _add_joint_sample(out, tuple(fb.joint_names), fb.actual.positions, stamp, t_ns)
    elif hasattr(msg, "actual") and hasattr(msg, "joint_names"):  # JointTrajectoryControllerState
        _add_joint_sample(out, tuple(msg.joint_names), msg.actual.positions, _stamp_ns(msg), t_ns)
    elif hasattr(msg, "points"):  # trajectory_msgs/JointTrajectory: a command, points relative to its stamp
        names = tuple(msg.joint_names)
        points = [(_duration_ns(p.time_from_start), np.asarray(p.positions, dtype=float)) for p in msg.points]
        if any(len(p) != len(names) for _, p in points):
            out.js_bad_length += 1
            return
        if points:
            out.trajectories.append((_stamp_ns(msg) or t_ns, names, points))


def _trajectory_samples(out: _Collected) -> None:
    """Joint trajectory commands as samples: each runs until the next one starts (it replaces it)."""
    trajs = sorted(out.trajectories, key=lambda tr: tr[0])
    for k, (start, names, points) in enumerate(trajs):
        until = trajs[k + 1][0] if k + 1 < len(trajs) else None
        for offset, pos in points:
            stamp = start + offset
            if until is not None and stamp >= until:
                break
            group = out.js_groups.setdefault(names, ([], []))
            group[0].append(stamp)
            group[1].append(pos)
            out.js_receive_order.append(stamp)


class _TfEdges:
    """Sorts /tf edges as they come: those below the base frame (its links, from robot_state_publisher:
    most of a real log's transforms) are skipped, for no base pose goes through them; the rest keep rows."""

    def __init__(self, out: _Collected, base_frame: str) -> None:
        self.out = out
        #: The base frame and the frames below it.
        self.below = {base_frame}
        #: (frame_id, child_frame_id) as logged -> the edge, or None for an edge below the base frame
        self.seen: dict[tuple[str, str], tuple[str, str] | None] = {}
        self.children: dict[str, list[tuple[str, tuple[str, str]]]] = defaultdict(list)

    def _new(self, logged: tuple[str, str]) -> tuple[str, str] | None:
        edge = (_frame(logged[0]), _frame(logged[1]))
        self.children[edge[0]].append((edge[1], logged))
        if edge[0] not in self.below:
            self.seen[logged] = edge
            return edge
        todo = [edge[1]]  # the child and, through the edges seen so far, what is below it
        while todo:
            frame = todo.pop()
            if frame in self.below:
                continue
            self.below.add(frame)
            for child, their in self.children.get(frame, ()):
                if self.seen.get(their) is not None:
                    self.out.tf_edges.pop((frame, child), None)
                    self.seen[their] = None
                todo.append(child)
        self.seen[logged] = None
        return None

    def add(self, msg: Any, t_ns: int, *, static: bool) -> None:
        """One /tf message's transforms onto their edges (the hot loop of a real log: ~15 per message)."""
        seen, tf_edges = self.seen, self.out.tf_edges
        for tr in getattr(msg, "transforms", ()):
            logged = (tr.header.frame_id, tr.child_frame_id)
            edge = seen[logged] if logged in seen else self._new(logged)
            if edge is None:
                continue
            stamp = tr.header.stamp
            try:
                ns = stamp.sec * 1_000_000_000 + stamp.nanosec
            except AttributeError:  # another time layout
                ns = _stamp_ns(tr)
            tl, rot = tr.transform.translation, tr.transform.rotation
            tf_edges[edge].append(((ns or t_ns) * 1e-9, tl.x, tl.y, tl.z, rot.x, rot.y, rot.z, rot.w))
            if static:
                self.out.tf_static.add(edge)


def _collect(source: _Source, plan: TopicPlan, *, progress: bool, base_frame: str = "") -> _Collected:
    out = _Collected()
    types = _Types()
    decoders: dict[int, Callable[[bytes], Any] | None] = {}
    pressure_topics = plan.pressure_topics
    gripper_topics = {tp: hand for hand, tp in plan.gripper_topics.items()}
    goal_topics = {tp: hand for hand, tps in plan.gripper_command_topics.items() for tp in tps}
    result_topics = {tp: hand for hand, tps in plan.gripper_result_topics.items() for tp in tps}
    wanted = plan.wanted_topics
    tf = _TfEdges(out, base_frame)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=source.expected_count(wanted), unit="msg", desc="import", leave=False)
    for conn, t_ns, raw in source.messages(wanted):
        out.messages += 1
        if bar is not None:
            bar.update()
        dec = decoders.get(conn.key, False)
        if dec is False:
            err = types.ensure(conn)
            if err:
                out.undecodable[conn.topic] = err
                dec = None
            else:
                dec = types.decoder(conn)
            decoders[conn.key] = dec
        if dec is None:
            continue
        try:
            msg = dec(raw)  # type: ignore[operator]
        except Exception:  # a message cut short or of another layout than declared
            out.decode_errors[conn.topic] += 1
            continue
        topic = conn.topic
        if topic == plan.joint_topic:
            _joints(out, msg, t_ns)
        elif topic in plan.tf_topics:
            tf.add(msg, t_ns, static=topic.endswith("tf_static"))
        elif topic == plan.odometry_topic or topic == plan.amcl_topic:
            pose = msg.pose.pose if hasattr(msg.pose, "pose") else msg.pose
            stamp = _stamp_ns(msg) or t_ns
            p, o = pose.position, pose.orientation
            rows, frames = (
                (out.odom, out.odom_frames) if topic == plan.odometry_topic else (out.amcl, out.amcl_frames)
            )
            rows.append((stamp * 1e-9, p.x, p.y, p.z, o.x, o.y, o.z, o.w))
            frames[_frame(msg.header.frame_id)] += 1
        elif topic in gripper_topics:
            fb = msg.feedback
            out.gripper[gripper_topics[topic]].append(((_stamp_ns(msg) or t_ns) * 1e-9, float(fb.position)))
        elif topic in goal_topics:  # ROS 1 action goal, ROS 2 goal, or the command message itself
            goal = getattr(msg, "goal", msg)
            command = getattr(goal, "command", goal)
            stamp = _stamp_ns(msg) or t_ns
            out.gripper_goals[goal_topics[topic]].append((stamp * 1e-9, float(command.position)))
        elif topic in result_topics:
            result = getattr(msg, "result", msg)
            out.gripper_results[result_topics[topic]].append(
                ((_stamp_ns(msg) or t_ns) * 1e-9, float(result.position))
            )
        elif topic in plan.result_topics:
            result = msg.result
            out.results.append(
                ((_stamp_ns(msg) or t_ns) * 1e-9, int(result.error_code), str(result.error_string))
            )
        elif topic == plan.description_topic:
            out.robot_description = str(msg.data)
        elif topic in pressure_topics:
            values = [float(v) for name in ("l_finger_tip", "r_finger_tip") for v in getattr(msg, name, ())]
            if values:
                out.pressure[pressure_topics[topic]].append(max(values))
    if bar is not None:
        bar.close()
    _trajectory_samples(out)
    out.stock_types = set(types.from_stock)
    return out
