"""The ``action`` records of an episode's plan.

The action domain (``data/domain.toml``, :mod:`review_app.domain`) names the meaning
of each action's parameters in plan order (the look-up table of the narration paper,
section III.B); one ``action`` record per executed plan step carries its parameters
with those meanings.
"""

from __future__ import annotations

from review_app.domain import Domain
from review_app.episode import Episode

from .records import ActionRecord

__all__: list[str] = []


def action_records(episode: Episode, domain: Domain) -> list[ActionRecord]:
    """One record per plan step, its parameters named by the domain (by position for unknown actions)."""
    out = []
    for step in episode.plan:
        out.append(
            ActionRecord(
                name=step.name,
                parameters=tuple(step.parameters),
                parameter_roles=domain.roles(step.name, len(step.parameters)),
                t_start=float(step.t_start),
                t_stop=float(step.t_stop),
                outcome=step.outcome,
                episode_id=episode.meta.episode_id,
            )
        )
    return out
