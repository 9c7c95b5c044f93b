"""The topic mapping of an import: which topics and frames give the joint states, the base pose and the grippers.

``data/topics/pr2.toml`` is the bundled one; missing fields take the PR2 defaults.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from review_app.errors import DataFileError
from review_app.paths import data_dir
from review_app.world import read_toml

__all__ = [
    "BASE_SOURCES",
    "GripperSignal",
    "TopicConfig",
    "default_topic_config_path",
    "load_topic_config",
]

#: Ways of getting the base pose a topic config may list under ``[base] sources``.
BASE_SOURCES = ("tf", "amcl", "odometry", "tf_odom")


@dataclass(frozen=True)
class GripperSignal:
    """Where one hand's gripper opening comes from in the log."""

    hand: str
    #: URDF joint whose position gives the opening.
    joint: str
    #: Gap-width joint (metres) used when the log lacks ``joint``; "" for none.
    gap_joint: str = ""
    gap_open_m: float = 0.088
    #: Fingertip pressure topic, summarised in the report; "" for none.
    pressure_topic: str = ""
    #: ``control_msgs/GripperCommand`` action (its feedback gives the opening in metres); "" finds one
    #: whose name holds the hand's name.
    action_topic: str = ""


@dataclass(frozen=True)
class TopicConfig:
    """Which topics and frames an import reads (see ``data/topics/pr2.toml``)."""

    path: str
    joint_state_topic: str = "/joint_states"
    gap_s: float = 0.25
    rename: dict[str, str] = field(default_factory=dict)
    base_sources: tuple[str, ...] = BASE_SOURCES
    tf_topics: tuple[str, ...] = ("/tf", "/tf_static")
    map_frame: str = "map"
    odom_frame: str = "odom"
    base_frame: str = "base_footprint"
    odometry_topic: str = ""
    grippers: tuple[GripperSignal, ...] = ()

    @property
    def wanted_topics(self) -> set[str]:
        topics = {self.joint_state_topic, *self.tf_topics}
        if self.odometry_topic:
            topics.add(self.odometry_topic)
        topics.update(g.pressure_topic for g in self.grippers if g.pressure_topic)
        return topics


def default_topic_config_path() -> Path:
    """The bundled PR2 topic mapping (``data/topics/pr2.toml``)."""
    return data_dir("data") / "topics" / "pr2.toml"


def _frame(name: str) -> str:
    return name.strip().lstrip("/")


def load_topic_config(path: str | Path | None = None) -> TopicConfig:
    """Read a topic-mapping config; missing fields take the PR2 defaults."""
    cfg_path = Path(path) if path is not None else default_topic_config_path()
    doc = read_toml(cfg_path)
    where = str(cfg_path)
    known_sections = {"joint_states", "base", "grippers"}
    extra = sorted(set(doc) - known_sections)
    if extra:
        raise DataFileError(
            f"{where}: unknown sections {', '.join(extra)}; known: {', '.join(sorted(known_sections))}"
        )
    js = doc.get("joint_states", {})
    base = doc.get("base", {})
    sources = tuple(base.get("sources", BASE_SOURCES))
    bad = [s for s in sources if s not in BASE_SOURCES]
    if bad:
        raise DataFileError(
            f"{where}: [base] sources has {', '.join(map(repr, bad))}; valid: {', '.join(BASE_SOURCES)}"
        )
    rename = js.get("rename", {})
    if not isinstance(rename, dict) or not all(isinstance(v, str) for v in rename.values()):
        raise DataFileError(f"{where}: [joint_states.rename] must map log joint names to URDF joint names")
    grippers = []
    for hand, table in doc.get("grippers", {}).items():
        if "joint" not in table:
            raise DataFileError(f"{where}: [grippers.{hand}] missing field 'joint'")
        grippers.append(
            GripperSignal(
                hand=hand,
                joint=str(table["joint"]),
                gap_joint=str(table.get("gap_joint", "")),
                gap_open_m=float(table.get("gap_open_m", 0.088)),
                pressure_topic=str(table.get("pressure_topic", "")),
                action_topic=str(table.get("action_topic", "")),
            )
        )
    topic = js.get("topic", "/joint_states")
    if not isinstance(topic, str) or not topic:
        raise DataFileError(f"{where}: [joint_states] topic must be a topic name")
    return TopicConfig(
        path=where,
        joint_state_topic=topic,
        gap_s=float(js.get("gap_s", 0.25)),
        rename=dict(rename),
        base_sources=sources,
        tf_topics=tuple(base.get("tf_topics", ("/tf", "/tf_static"))),
        map_frame=_frame(base.get("map_frame", "map")),
        odom_frame=_frame(base.get("odom_frame", "odom")),
        base_frame=_frame(base.get("base_frame", "base_footprint")),
        odometry_topic=str(base.get("odometry_topic", "")),
        grippers=tuple(grippers),
    )
