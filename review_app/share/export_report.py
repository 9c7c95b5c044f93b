"""What an export wrote, and the names both exports share."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["MAP_FRAME", "ExportReport"]

#: The frame the kitchen, the objects and the base pose are in (ROS's name for it).
MAP_FRAME = "map"


@dataclass(frozen=True)
class ExportReport:
    """What an export wrote."""

    path: Path
    format: str
    n_bytes: int
    #: Messages (MCAP) per topic, or rows (Rerun) per entity.
    counts: dict[str, int] = field(default_factory=dict)
    #: Robot geometry left out, with the reason.
    skipped: tuple[str, ...] = ()
