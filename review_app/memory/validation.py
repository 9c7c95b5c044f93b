"""What ingest checks before it stores an episode: nothing wrong goes in silently.

Segmentation trusts its inputs: a joint the URDF lacks is ignored and a URDF
joint the log lacks is held at its default value (a renamed torso puts every
hand 300 mm low); a plan step outside the samples, an outcome outside the
schema's enum or a facility the map lacks give records that look right and
are not. :func:`check_episode` finds these; :func:`validate_for_ingest`
turns them into warnings and refusals (:class:`EpisodeFileError` naming what
is wrong and what would be valid). ``review-app info`` shows the same list.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from review_app.clock import clock_text, local_time, zone
from review_app.domain import Domain, load_domain
from review_app.episode import OUTCOMES, Episode, EpisodeMeta, PlanStep
from review_app.errors import EpisodeFileError, TimezoneError
from review_app.robot import joint_report

if TYPE_CHECKING:
    from review_app.robot import Robot
    from review_app.world import Kitchen

__all__ = [
    "EpisodeCheck",
    "check_episode",
    "kitchen_for",
    "robot_for",
    "validate_for_ingest",
]

#: At most this many items are listed in one message.
_MAX_LISTED = 8


# ------------------------------------------------------------ robot and map
def _beside(name: str, source_path: str | Path | None) -> str:
    """A relative path in the metadata is relative to the episode file when it exists there."""
    path = Path(name)
    if source_path is not None and not path.is_absolute():
        candidate = Path(source_path).parent / path
        if candidate.exists():
            return str(candidate)
    return name


def robot_for(meta: EpisodeMeta, source_path: str | Path | None = None) -> Robot:
    """The robot the metadata names: "pr2" (or none) is the bundled PR2, else a description path."""
    from review_app.robot import load_robot

    if meta.robot in ("", "pr2"):
        return load_robot()
    return load_robot(_beside(meta.robot, source_path))


def kitchen_for(meta: EpisodeMeta, source_path: str | Path | None = None) -> Kitchen | None:
    """The kitchen the metadata names (bundled name or map folder); None when it names none."""
    from review_app.world import load_kitchen

    if not meta.map:
        return None
    return load_kitchen(_beside(meta.map, source_path))


# -------------------------------------------------------------------- plan
def _clock(t: float, clock_zone: dt.tzinfo, day: dt.date | None) -> str:
    """``HH:MM:SS.mmm``, with the date in front when it is not ``day``."""
    text = clock_text(t, clock_zone, date=False, milliseconds=True)
    when = local_time(t, clock_zone).date()
    return text if when == day else f"{when.isoformat()} {text}"


def _bad_timezone(episode: Episode) -> str:
    try:
        zone(episode.meta.timezone)
    except TimezoneError as exc:
        return f"the episode's {exc}"
    return ""


def _step_text(i: int, step: PlanStep) -> str:
    return f"plan step {i + 1} {step.name}({', '.join(step.parameters)})"


def _listed(items: Sequence[str]) -> str:
    shown = ", ".join(items[:_MAX_LISTED])
    more = len(items) - _MAX_LISTED
    return shown + (f" and {more} more" if more > 0 else "")


def _plan_outside(episode: Episode, tz: str) -> str:
    t = episode.t
    if not episode.plan or episode.n_samples == 0:
        return ""
    dt_s = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    tolerance = max(1e-3, dt_s)  # a step may end at the sample still to come
    t0, t1 = float(t[0]), float(t[-1])
    outside = [
        (i, s) for i, s in enumerate(episode.plan) if s.t_start < t0 - tolerance or s.t_stop > t1 + tolerance
    ]
    if not outside:
        return ""
    clock = zone(tz)
    day = local_time(t0, clock).date()
    steps = [
        f"{_step_text(i, s)} runs {_clock(s.t_start, clock, day)} .. {_clock(s.t_stop, clock, day)} "
        f"({s.t_stop - s.t_start:.3f} s)"
        for i, s in outside
    ]
    n = episode.n_samples
    return (
        f"{len(outside)} plan step{'s' * (len(outside) != 1)} outside the episode's samples: {_listed(steps)}; "
        f"the joint states cover only {_clock(t0, clock, day)} .. {_clock(t1, clock, day)} "
        f"({n:,} sample{'s' * (n != 1)}, {t1 - t0:.3f} s; {day.isoformat()}, {tz}): "
        "a plan cannot be longer than its episode"
    )


def _bad_outcomes(episode: Episode) -> str:
    bad = [
        f"{_step_text(i, s)} has {s.outcome!r}"
        for i, s in enumerate(episode.plan)
        if s.outcome not in OUTCOMES
    ]
    if not bad:
        return ""
    return f"plan outcome not in the schema's enum ({', '.join(OUTCOMES)}): {_listed(bad)}"


def _missing_facilities(episode: Episode, kitchen: Kitchen, table: Domain) -> str:
    uses: dict[str, list[str]] = {}
    facility_roles = table.roles_of_kind("facility")
    for i, s in enumerate(episode.plan):
        for role, value in zip(table.roles(s.name, len(s.parameters)), s.parameters, strict=True):
            if role in facility_roles and value and value not in kitchen.facilities:
                uses.setdefault(value, []).append(f"{_step_text(i, s)} as {role}")
    if not uses:
        return ""
    shown = [f"{name!r} ({_listed(where)})" for name, where in uses.items()]
    return (
        f"the map {kitchen.name} ({kitchen.map_dir / 'static_kitchen.toml'}) lacks "
        f"{'a facility' if len(uses) == 1 else 'facilities'} the plan uses: {_listed(shown)}; "
        f"the map has: {', '.join(sorted(kitchen.facilities)) or '(none)'}"
    )


# ------------------------------------------------------------------- check
@dataclass(frozen=True)
class EpisodeCheck:
    """What :func:`check_episode` found."""

    warnings: tuple[str, ...]
    #: Problems that refuse the episode.
    refusals: tuple[str, ...]
    #: Problems that refuse it unless forced (the hands cannot be placed).
    refusals_unless_forced: tuple[str, ...]

    def messages(self) -> list[str]:
        """Everything, refusals first, as ``review-app info`` lists it."""
        return [
            *(f"ingest refuses it: {r}" for r in self.refusals),
            *(f"ingest refuses it unless --force: {r}" for r in self.refusals_unless_forced),
            *self.warnings,
        ]


def check_episode(
    episode: Episode,
    robot: Robot,
    kitchen: Kitchen | None,
    *,
    domain: Domain | None = None,
) -> EpisodeCheck:
    """Check ``episode`` against its robot, its map and the plan schema.

    Args:
        episode: the episode to store.
        robot: the robot it is segmented with.
        kitchen: the map it is segmented with (None: no map).
        domain: the action domain naming plan parameters (default: ``data/domain.toml``).
    """
    joints = joint_report(robot, episode.joint_names)
    warnings = joints.warnings()
    forceable = [joints.refusal()] if joints.refusal() else []
    bad_zone = _bad_timezone(episode)  # refused; its plan's times are then shown in UTC
    plan_outside = _plan_outside(episode, "UTC" if bad_zone else episode.meta.timezone)
    refusals = [r for r in (bad_zone, plan_outside, _bad_outcomes(episode)) if r]
    if kitchen is not None:
        missing = _missing_facilities(episode, kitchen, domain if domain is not None else load_domain())
        if missing:
            refusals.append(missing)
        lying = sorted(
            {o.facility for o in episode.objects if o.facility and o.facility not in kitchen.facilities}
        )
        if lying:
            warnings.append(
                f"objects lie on facilities the map {kitchen.name} lacks: {_listed(lying)}; "
                "spatial descriptions cannot place them"
            )
    elif episode.n_samples:
        warnings.append("no map: the episode names none and none was given, so no record gets a range")
    return EpisodeCheck(tuple(warnings), tuple(refusals), tuple(forceable))


def validate_for_ingest(
    episode: Episode,
    robot: Robot,
    kitchen: Kitchen | None,
    *,
    force: bool = False,
    domain: Domain | None = None,
) -> tuple[str, ...]:
    """Refuse what must not be stored; return the warnings to show with what is.

    Raises:
        EpisodeFileError: a plan step outside the samples, an outcome outside
            the enum, a facility the map lacks, or (unless ``force``) hands
            whose TCP cannot be computed. The message lists every problem.
    """
    check = check_episode(episode, robot, kitchen, domain=domain)
    problems = list(check.refusals)
    warnings = list(check.warnings)
    if force:
        warnings.extend(f"stored anyway (--force): {r}" for r in check.refusals_unless_forced)
    else:
        problems.extend(f"{r}; --force stores it anyway" for r in check.refusals_unless_forced)
    if problems:
        head = f"episode {episode.meta.episode_id!r} refused, nothing stored"
        if len(problems) == 1:
            raise EpisodeFileError(f"{head}: {problems[0]}")
        raise EpisodeFileError(f"{head}:\n" + "\n".join(f"  - {p}" for p in problems))
    return tuple(warnings)
