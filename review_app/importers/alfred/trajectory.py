"""An ALFRED trajectory file (``traj_data.json``): loading and checking it, its actions, its start time."""

from __future__ import annotations

import json
import re
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from review_app.errors import EpisodeFileError

__all__ = ["ALFRED_INTERACTIONS", "ALFRED_NAVIGATION", "read_traj_data"]

#: Low-level ALFRED actions that move the agent or its view.
ALFRED_NAVIGATION = (
    "MoveAhead",
    "MoveBack",
    "MoveLeft",
    "MoveRight",
    "RotateLeft",
    "RotateRight",
    "LookUp",
    "LookDown",
)
#: Low-level ALFRED actions that act on an object.
ALFRED_INTERACTIONS = (
    "PickupObject",
    "PutObject",
    "OpenObject",
    "CloseObject",
    "ToggleObjectOn",
    "ToggleObjectOff",
    "SliceObject",
)


def read_traj_data(path: str | Path) -> dict[str, Any]:
    """Load and check an ALFRED ``traj_data.json``."""
    p = Path(path)
    if not p.is_file():
        raise EpisodeFileError(f"{p}: no such file")
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise EpisodeFileError(f"{p}: not valid JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise EpisodeFileError(f"{p}: not an ALFRED traj_data.json (top level is not an object)")
    for key, sub in (("plan", "high_pddl"), ("plan", "low_actions"), ("scene", "init_action")):
        if not isinstance(doc.get(key), dict) or sub not in doc[key]:
            raise EpisodeFileError(f"{p}: not an ALFRED traj_data.json (missing {key}.{sub})")
    return doc


def _start_time(doc: dict[str, Any], warnings: list[str]) -> float:
    task_id = str(doc.get("task_id", ""))
    m = re.search(r"T(\d{8})_(\d{6})(?:_(\d+))?", task_id)
    if m:
        stamp = datetime.strptime(m.group(1) + m.group(2), "%Y%m%d%H%M%S").replace(tzinfo=UTC)
        frac = float("0." + m.group(3)) if m.group(3) else 0.0
        return stamp.timestamp() + frac
    warnings.append(
        f"task id {task_id!r} names no recording time; the episode starts at 2019-01-01 00:00 UTC"
    )
    return datetime(2019, 1, 1, tzinfo=UTC).timestamp()
