"""The look-up table of action parameters, and the ``action`` records of an episode's plan.

``data/action_parameters.toml`` names the meaning of each action's parameters
in plan order (narration paper, section III.B); one ``action`` record per
executed plan step carries its parameters with those meanings.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from review_app.episode import Episode
from review_app.errors import DataFileError
from review_app.paths import data_dir
from review_app.world import read_toml

from .records import ActionRecord

__all__ = ["ActionTable", "load_action_table"]


@dataclass(frozen=True)
class ActionTable:
    """The look-up table: meaning of each action's parameters, in plan order."""

    roles_by_action: dict[str, tuple[str, ...]]
    path: Path | None = None

    def roles(self, name: str, n_parameters: int) -> tuple[str, ...]:
        """Meanings of the ``n_parameters`` parameters of action ``name``.

        Unknown actions, and parameters beyond the table's list, get
        ``parameter1``, ``parameter2``, ... (by position).
        """
        known = self.roles_by_action.get(name, ())
        return tuple(known[k] if k < len(known) else f"parameter{k + 1}" for k in range(n_parameters))

    @property
    def actions(self) -> tuple[str, ...]:
        return tuple(self.roles_by_action)


def load_action_table(path: str | Path | None = None) -> ActionTable:
    """Read the look-up table (default: the bundled ``data/action_parameters.toml``)."""
    file = Path(path) if path is not None else data_dir("data") / "action_parameters.toml"
    doc = read_toml(file)
    actions = doc.get("actions")
    if not isinstance(actions, dict) or not actions:
        raise DataFileError(f"{file}: needs an [actions.NAME] table per action")
    out: dict[str, tuple[str, ...]] = {}
    for name, table in actions.items():
        roles = table.get("parameters") if isinstance(table, dict) else None
        if not isinstance(roles, list) or not all(isinstance(r, str) and r for r in roles):
            raise DataFileError(f"{file}: [actions.{name}] needs 'parameters', a list of names")
        out[name] = tuple(roles)
    return ActionTable(out, file)


def action_records(episode: Episode, table: ActionTable) -> list[ActionRecord]:
    out = []
    for step in episode.plan:
        out.append(
            ActionRecord(
                name=step.name,
                parameters=tuple(step.parameters),
                parameter_roles=table.roles(step.name, len(step.parameters)),
                t_start=float(step.t_start),
                t_stop=float(step.t_stop),
                outcome=step.outcome,
                episode_id=episode.meta.episode_id,
            )
        )
    return out
