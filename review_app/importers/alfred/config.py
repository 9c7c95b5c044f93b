"""The ALFRED import's timing, poses and type table (``data/alfred.toml``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError
from review_app.paths import data_dir
from review_app.world import read_toml

__all__ = ["AlfredConfig", "load_alfred_config"]


@dataclass(frozen=True)
class AlfredConfig:
    """Timing, poses and type table of the ALFRED import (``data/alfred.toml``)."""

    doc: dict[str, Any]

    def __getattr__(self, name: str) -> Any:
        try:
            return self.doc[name]
        except KeyError:
            raise AttributeError(name) from None

    def type_info(self, thor_type: str) -> dict[str, Any]:
        types = self.doc.get("types", {})
        info = dict(types.get("default", {}))
        info.update(types.get(thor_type, {}))
        if not info.get("name"):
            info["name"] = thor_type.lower()
        return info

    def action_name(self, alfred_action: str) -> str:
        return str(self.doc.get("actions", {}).get(alfred_action, alfred_action.lower()))


_REQUIRED = (
    "rate_hz",
    "move_speed_m_s",
    "turn_speed_deg_s",
    "look_speed_deg_s",
    "reach_s",
    "retract_s",
    "gripper_s",
    "interact_hold_s",
    "pause_s",
    "gripper_open_rad",
    "gripper_holding_rad",
    "max_reach_m",
    "main_hand",
    "poses",
)


def load_alfred_config(path: str | Path | None = None) -> AlfredConfig:
    """Read ``data/alfred.toml`` (or another file of that shape)."""
    cfg_path = Path(path) if path is not None else data_dir("data") / "alfred.toml"
    doc = read_toml(cfg_path)
    missing = [k for k in _REQUIRED if k not in doc]
    if missing:
        raise DataFileError(f"{cfg_path}: missing fields {', '.join(missing)}")
    for pose in ("tucked", "carry", "reach"):
        if pose not in doc["poses"]:
            raise DataFileError(f"{cfg_path}: missing [poses.{pose}]")
    return AlfredConfig(doc)
