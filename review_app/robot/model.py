"""A robot from its URDF: Pinocchio model with a planar base, FK, TCPs, grippers.

The base is part of the model (a planar joint x, y, theta), so one
configuration vector poses the whole robot in the map frame. Logs give joint
positions by name; :meth:`Robot.configurations` turns those columns into
Pinocchio configurations, deriving mimic joints the log does not publish.

Nothing here knows about viser; the app wraps the geometry separately.
"""

from __future__ import annotations

import re
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from review_app.errors import RobotModelError, UnknownNameError
from review_app.paths import data_dir

from .description import bundled_robot, bundled_robots, package_search_dirs, repair_urdf_xml

__all__ = [
    "HAND_NAMES",
    "HandSpec",
    "Mimic",
    "Robot",
    "default_robot_path",
    "load_robot",
    "robot_from_description",
]

HAND_NAMES = ("left", "right")


@dataclass(frozen=True)
class HandSpec:
    """One hand: its TCP frame, the gripper joint and the arm base frame."""

    name: str
    tcp_frame: str
    gripper_joint: str
    arm_base_frame: str


@dataclass(frozen=True)
class Mimic:
    """A URDF ``<mimic>``: ``joint = multiplier * source + offset``."""

    joint: str
    source: str
    multiplier: float
    offset: float


def default_robot_path() -> Path:
    """The bundled PR2 description config (``robots/pr2.toml``)."""
    return data_dir("robots") / "pr2.toml"


@dataclass(frozen=True, eq=False)
class Robot:
    """A loaded robot. Build with :func:`load_robot`."""

    name: str
    urdf_path: Path
    package_dirs: tuple[Path, ...]
    model: pin.Model
    base_frame: str
    hands: dict[str, HandSpec]
    #: Names of the URDF's movable joints (not the planar base), in model order.
    joint_names: tuple[str, ...]
    mimics: dict[str, Mimic]
    _data: pin.Data = field(repr=False)
    #: joint name -> (index in q, number of q entries: 1, or 2 for continuous)
    _columns: dict[str, tuple[int, int]] = field(repr=False)
    #: The URDF as parsed (after :func:`repair_urdf_xml`).
    urdf_text: str = field(default="", repr=False)
    #: What loading repaired or could not use, for ``info`` and the page.
    notes: tuple[str, ...] = ()

    # ----------------------------------------------------------------- joints
    @property
    def required_joints(self) -> tuple[str, ...]:
        """Joints a log must publish: every movable joint that is not a mimic."""
        return tuple(n for n in self.joint_names if n not in self.mimics)

    def joint_limits(self, name: str) -> tuple[float, float]:
        """Lower and upper position limit of a 1-DoF joint (radians or metres)."""
        jid = self._joint_id(name)
        iq = self.model.idx_qs[jid]
        if self.model.nqs[jid] != 1:
            return (-np.inf, np.inf)  # continuous joint: no limit
        return float(self.model.lowerPositionLimit[iq]), float(self.model.upperPositionLimit[iq])

    def neutral_joints(self) -> dict[str, float]:
        """A neutral value for every movable joint (0 clipped into its limits)."""
        out = {}
        for n in self.joint_names:
            lo, hi = self.joint_limits(n)
            out[n] = float(np.clip(0.0, lo, hi))
        return out

    def _joint_id(self, name: str) -> int:
        if not self.model.existJointName(name) or name == "root_joint":
            raise UnknownNameError("joint", name, self.joint_names)
        return int(self.model.getJointId(name))

    def _frame_id(self, name: str) -> int:
        if not self.model.existFrame(name):
            raise UnknownNameError("frame", name, [f.name for f in self.model.frames])
        return int(self.model.getFrameId(name))

    def hand(self, name: str) -> HandSpec:
        """The hand called ``name`` (``left`` or ``right`` for the PR2)."""
        if name not in self.hands:
            raise UnknownNameError("hand", name, list(self.hands))
        return self.hands[name]

    # ---------------------------------------------------------- configuration
    def configurations(
        self,
        joint_names: tuple[str, ...] | list[str],
        joint_positions: np.ndarray,
        base_poses: np.ndarray,
    ) -> np.ndarray:
        """Pinocchio configurations for many samples at once.

        Args:
            joint_names: names of the columns of ``joint_positions``.
            joint_positions: (N, J) joint values; names the URDF lacks are an error.
            base_poses: (N, 3) base pose ``x, y, theta`` in the map frame.

        Returns:
            (N, nq) configurations. Mimic joints missing from the log are
            derived; other missing joints are held at their neutral value.
        """
        positions = np.atleast_2d(np.asarray(joint_positions, dtype=float))
        bases = np.atleast_2d(np.asarray(base_poses, dtype=float))
        n = positions.shape[0]
        if bases.shape != (n, 3):
            raise ValueError(f"base_poses must be ({n}, 3), got {bases.shape}")
        unknown = [j for j in joint_names if j not in self._columns]
        if unknown:
            raise RobotModelError(f"joints not in the URDF {self.urdf_path.name}: {', '.join(unknown)}")
        q = np.tile(pin.neutral(self.model), (n, 1))
        q[:, 0] = bases[:, 0]
        q[:, 1] = bases[:, 1]
        q[:, 2] = np.cos(bases[:, 2])
        q[:, 3] = np.sin(bases[:, 2])
        given = {name: positions[:, k] for k, name in enumerate(joint_names)}
        for name in self.joint_names:
            if name in given:
                value = given[name]
            elif name in self.mimics and self.mimics[name].source in given:
                m = self.mimics[name]
                value = m.multiplier * given[m.source] + m.offset
            else:
                continue
            self._set_joint(q, name, value)
        return q

    def _set_joint(self, q: np.ndarray, name: str, value: np.ndarray) -> None:
        iq, nq = self._columns[name]
        if nq == 1:
            q[:, iq] = value
        else:  # continuous joint stored as (cos, sin)
            q[:, iq] = np.cos(value)
            q[:, iq + 1] = np.sin(value)

    def configuration_builder(self, joint_names: tuple[str, ...] | list[str]) -> ConfigurationBuilder:
        """A fast per-sample mapping from a log row to a configuration (for replay)."""
        return ConfigurationBuilder(self, tuple(joint_names))

    def configuration(self, joints: dict[str, float], base_pose: tuple[float, float, float]) -> np.ndarray:
        """One configuration from a joint-name dict and a base pose."""
        names = tuple(joints)
        values = np.array([[joints[k] for k in names]])
        return self.configurations(names, values, np.array([base_pose]))[0]

    # -------------------------------------------------------------- kinematics
    def forward_kinematics(self, q: np.ndarray) -> pin.Data:
        """Place every joint and frame for configuration ``q``; returns the data."""
        pin.framesForwardKinematics(self.model, self._data, q)
        return self._data

    def frame_pose(self, q: np.ndarray, frame: str) -> np.ndarray:
        """4x4 pose ``T_world_frame`` of one frame at configuration ``q``."""
        fid = self._frame_id(frame)
        pin.forwardKinematics(self.model, self._data, q)
        return np.array(pin.updateFramePlacement(self.model, self._data, fid).homogeneous)

    def tcp_positions(self, configurations: np.ndarray, hand: str) -> np.ndarray:
        """(N, 3) TCP positions in the world for (N, nq) configurations."""
        return self.frame_positions(configurations, self.hand(hand).tcp_frame)

    def frame_positions(self, configurations: np.ndarray, frame: str) -> np.ndarray:
        """(N, 3) positions of ``frame`` in the world for (N, nq) configurations."""
        fid = self._frame_id(frame)
        qs = np.atleast_2d(configurations)
        out = np.empty((qs.shape[0], 3))
        model, data = self.model, self._data
        for k in range(qs.shape[0]):
            pin.forwardKinematics(model, data, qs[k])
            out[k] = pin.updateFramePlacement(model, data, fid).translation
        return out

    def tcp_in_arm_base(self, configurations: np.ndarray, hand: str) -> np.ndarray:
        """(N, 3) TCP positions in the hand's arm base frame."""
        spec = self.hand(hand)
        tcp_id = self._frame_id(spec.tcp_frame)
        base_id = self._frame_id(spec.arm_base_frame)
        qs = np.atleast_2d(configurations)
        out = np.empty((qs.shape[0], 3))
        model, data = self.model, self._data
        for k in range(qs.shape[0]):
            pin.forwardKinematics(model, data, qs[k])
            t_world_tcp = pin.updateFramePlacement(model, data, tcp_id)
            t_world_base = pin.updateFramePlacement(model, data, base_id)
            out[k] = t_world_base.actInv(t_world_tcp).translation
        return out

    def gripper_opening(
        self, joint_names: tuple[str, ...] | list[str], joint_positions: np.ndarray, hand: str
    ) -> np.ndarray:
        """Gripper opening of ``hand`` as a fraction 0 (closed) to 1 (open), per sample."""
        joint = self.hand(hand).gripper_joint
        names = list(joint_names)
        if joint not in names:
            raise RobotModelError(f"the log has no {joint!r}, the {hand} gripper joint")
        lo, hi = self.joint_limits(joint)
        value = np.asarray(joint_positions)[:, names.index(joint)]
        return np.clip((value - lo) / (hi - lo), 0.0, 1.0)

    @staticmethod
    def base_pose(q: np.ndarray) -> tuple[float, float, float]:
        """The planar base pose ``x, y, theta`` encoded in configuration ``q``."""
        return float(q[0]), float(q[1]), float(np.arctan2(q[3], q[2]))


def _parse_mimics(text: str, where: Path | str) -> dict[str, Mimic]:
    try:
        root = ET.fromstring(text.encode())
    except ET.ParseError as exc:
        raise RobotModelError(f"{where}: not valid URDF XML ({exc})") from None
    if root.tag != "robot":
        raise RobotModelError(f"{where}: not a URDF (its root element is <{root.tag}>, not <robot>)")
    out = {}
    for joint in root.iter("joint"):
        mimic = joint.find("mimic")
        if mimic is None:
            continue
        name = joint.get("name", "")
        out[name] = Mimic(
            joint=name,
            source=mimic.get("joint", ""),
            multiplier=float(mimic.get("multiplier", "1")),
            offset=float(mimic.get("offset", "0")),
        )
    return out


def load_robot(config_or_urdf: str | Path | None = None, *, package_path: tuple[Path, ...] = ()) -> Robot:
    """Load a robot from a description config (``.toml``), a bare URDF, or a bundled name.

    A bare URDF gets a ``.toml`` of the same stem beside it when present; with
    none, the robot has no hands (FK and the base still work). A name that is not
    a file (``pr2``, ``ur5``, ``panda``, ``tiago``, ...) loads a bundled description.
    ``package_path`` folders come first when ``package://`` mesh URIs are resolved.
    """
    path = Path(config_or_urdf) if config_or_urdf is not None else default_robot_path()
    config: dict = {}
    if not path.exists() and path.suffix == "":  # a bundled name (maybe joined to an episode's folder)
        if path.name == "pr2":
            path = default_robot_path()
        else:
            bundled = bundled_robot(path.name)
            config = {"name": bundled.name, "base_frame": bundled.base_frame, "hands": bundled.hands}
            return _build(bundled.urdf_path, bundled.urdf_path, config, package_path)
    if not path.exists():
        raise RobotModelError(f"robot description not found: {path}")
    if path.suffix == ".toml":
        config_path = path
        try:
            config = tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as exc:
            raise RobotModelError(f"{path}: not valid TOML ({exc})") from None
        if "urdf" not in config:
            raise RobotModelError(f"{path}: missing field 'urdf'")
        urdf_path = (path.parent / config["urdf"]).resolve()
    else:
        urdf_path = path.resolve()
        config_path = path.with_suffix(".toml")
        if config_path.exists():
            config = tomllib.loads(config_path.read_text())
    if not urdf_path.exists():
        raise RobotModelError(f"URDF not found: {urdf_path} (named by {config_path})")
    return _build(urdf_path, config_path, config, package_path)


def robot_from_description(text: str, *, name: str, package_path: tuple[Path, ...] = ()) -> Robot:
    """A robot from URDF text (a log's ``/robot_description``).

    When the URDF's ``<robot name>`` is a bundled robot's (``panda``), its hands and base
    frame are taken from there; otherwise it has no hands.
    """
    where = Path(f"{name}.robot_description.urdf")
    config: dict = {"name": name}
    found = re.search(r"<robot\b[^>]*\bname\s*=\s*[\"']([^\"']+)", text)
    if found:
        config["name"] = found.group(1)
        known = bundled_robots()
        if found.group(1) in known:
            entry = known[found.group(1)]
            config.update(base_frame=entry.base_frame, hands=entry.hands)
    return _build(where, where, config, package_path, text=text)


def _build(
    urdf_path: Path,
    config_path: Path,
    config: dict,
    package_path: tuple[Path, ...],
    *,
    text: str | None = None,
) -> Robot:
    if text is None:
        try:
            text = urdf_path.read_text(errors="replace")
        except OSError as exc:
            raise RobotModelError(f"{urdf_path}: cannot read it ({exc})") from None
    text, notes = repair_urdf_xml(text)
    extra = tuple((config_path.parent / d).resolve() for d in config.get("package_dirs", ["."]))
    package_dirs = package_search_dirs(urdf_path if urdf_path.exists() else None, (*package_path, *extra))
    mimics = _parse_mimics(text, urdf_path)
    try:
        model = pin.buildModelFromXML(text, pin.JointModelPlanar())
    except (RuntimeError, ValueError) as exc:
        raise RobotModelError(f"{urdf_path}: Pinocchio cannot load it ({exc})") from None
    joint_names = tuple(model.names[j] for j in range(2, model.njoints))
    hands = {}
    for hand_name, spec in config.get("hands", {}).items():
        try:
            hands[hand_name] = HandSpec(
                name=hand_name,
                tcp_frame=spec["tcp_frame"],
                gripper_joint=spec["gripper_joint"],
                arm_base_frame=spec.get("arm_base_frame", config.get("base_frame", "base_link")),
            )
        except KeyError as exc:
            raise RobotModelError(f"{config_path}: hand {hand_name!r} lacks field {exc}") from None
    columns = {}
    for name in joint_names:
        jid = model.getJointId(name)
        columns[name] = (int(model.idx_qs[jid]), int(model.nqs[jid]))
    robot = Robot(
        name=config.get("name", urdf_path.stem),
        urdf_path=urdf_path,
        package_dirs=package_dirs,
        model=model,
        base_frame=config.get("base_frame", "base_link"),
        hands=hands,
        joint_names=joint_names,
        mimics={k: v for k, v in mimics.items() if k in joint_names},
        _data=model.createData(),
        _columns=columns,
        urdf_text=text,
        notes=tuple(notes),
    )
    for spec in hands.values():
        robot._frame_id(spec.tcp_frame)
        robot._frame_id(spec.arm_base_frame)
        robot._joint_id(spec.gripper_joint)
    return robot


class ConfigurationBuilder:
    """Builds one configuration per log row with precomputed index arrays.

    Equivalent to :meth:`Robot.configurations` for a single row, but with no
    Python loop over joints: about a microsecond a row instead of tens.
    """

    def __init__(self, robot: Robot, joint_names: tuple[str, ...]) -> None:
        # Columns of q as linear functions of the row: q = neutral + A @ row for 1-DoF
        # joints; continuous joints need cos/sin of one column.
        unknown = [j for j in joint_names if j not in robot._columns]
        if unknown:
            raise RobotModelError(f"joints not in the URDF {robot.urdf_path.name}: {', '.join(unknown)}")
        self._neutral = pin.neutral(robot.model)
        nq = robot.model.nq
        linear = np.zeros((nq, len(joint_names)))
        offset = self._neutral.copy()
        cos_q, sin_q, cont_col = [], [], []
        col = {name: k for k, name in enumerate(joint_names)}
        for name in robot.joint_names:
            iq, n = robot._columns[name]
            if name in col:
                source, mult, off = col[name], 1.0, 0.0
            elif name in robot.mimics and robot.mimics[name].source in col:
                m = robot.mimics[name]
                source, mult, off = col[m.source], m.multiplier, m.offset
            else:
                continue
            if n == 1:
                linear[iq, source] = mult
                offset[iq] = off
            else:
                cos_q.append(iq)
                sin_q.append(iq + 1)
                cont_col.append(source)
        self._linear = linear
        self._offset = offset
        self._cos_q = np.array(cos_q, dtype=int)
        self._sin_q = np.array(sin_q, dtype=int)
        self._cont_col = np.array(cont_col, dtype=int)
        self._mask = linear.any(axis=1)

    def __call__(
        self, row: np.ndarray, base_pose: np.ndarray | tuple[float, float, float] = (0.0, 0.0, 0.0)
    ) -> np.ndarray:
        """Configuration for one log row and base pose ``x, y, theta``."""
        q = self._offset.copy()
        q[self._mask] += self._linear[self._mask] @ row
        if self._cont_col.size:
            angles = row[self._cont_col]
            q[self._cos_q] = np.cos(angles)
            q[self._sin_q] = np.sin(angles)
        x, y, theta = base_pose
        q[0], q[1], q[2], q[3] = x, y, np.cos(theta), np.sin(theta)
        return q
