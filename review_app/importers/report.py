"""What an import read, used, ignored, derived and could not fix: the report every importer gives."""

from __future__ import annotations

from dataclasses import dataclass

from review_app.episode import Episode

__all__ = ["ImportReport", "ImportResult"]


@dataclass(frozen=True)
class ImportReport:
    """What an import read, used, ignored, derived and could not fix."""

    source: str
    #: "rosbag1", "rosbag2-sqlite3", "rosbag2-mcap", "mcap" or "alfred".
    source_format: str
    messages_read: int = 0
    #: (topic, type, messages) of the topics the import used.
    topics_used: tuple[tuple[str, str, int], ...] = ()
    #: (topic, type, messages) of the topics the config does not ask for.
    topics_ignored: tuple[tuple[str, str, int], ...] = ()
    #: Log joints imported into the episode (URDF names).
    joints_imported: tuple[str, ...] = ()
    #: Log joints the URDF lacks: ignored.
    joints_unknown: tuple[str, ...] = ()
    #: URDF joints the log lacks, derived (mimic joints, gripper from its gap joint).
    joints_derived: tuple[str, ...] = ()
    #: URDF joints the log lacks, held at their neutral value.
    joints_neutral: tuple[str, ...] = ()
    #: Where the base pose came from, in words.
    base_source: str = ""
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    #: ALFRED: the index of the high-level step each plan step came from.
    plan_sources: tuple[int, ...] = ()

    def lines(self) -> list[str]:
        """The report as lines for people."""
        unit = "low-level actions" if self.source_format == "alfred" else "messages"
        out = [f"source: {self.source} ({self.source_format}), {self.messages_read} {unit} read"]
        for topic, typ, n in self.topics_used:
            out.append(f"  used    {topic} ({typ}, {n} messages)")
        for topic, typ, n in self.topics_ignored:
            out.append(f"  ignored {topic} ({typ}, {n} messages): not named by the topic config")
        if self.joints_imported or self.joints_unknown:
            out.append(
                f"joints: {len(self.joints_imported)} imported, {len(self.joints_unknown)} not in the URDF (ignored), "
                f"{len(self.joints_derived)} derived, {len(self.joints_neutral)} held neutral"
            )
        if self.base_source:
            out.append(f"base pose: {self.base_source}")
        out.extend(self.notes)
        out.extend(f"warning: {w}" for w in self.warnings)
        return out


@dataclass(frozen=True)
class ImportResult:
    """An imported episode and the report of its import."""

    episode: Episode
    report: ImportReport
    #: The URDF text of the log's ``/robot_description`` when the robot came from it ("" otherwise):
    #: ``review-app import`` writes it beside the episode, which names it as its robot.
    robot_description: str = ""
    #: With ``robot_description``: the robot's ``.toml`` (name, base frame, hands) to write beside that URDF,
    #: so whoever loads the URDF later (``ingest``, ``serve``) finds its hands ("" when it has none).
    robot_config: str = ""
