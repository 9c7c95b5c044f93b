"""The in-memory episode: what a robot logged during one run, as numpy columns.

One clock everywhere: **absolute epoch seconds** (float64, UTC). Sample times,
plan steps, object states, causal events, memory records and narration
segments all use it, so any of them maps onto the app's timeline and back.
Positions are metres in the map frame; angles radians.

File IO (the native MCAP format) lives in :mod:`review_app.episode.mcap`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .values import OUTCOMES, BaseTarget, CausalEvent, EpisodeMeta, ObjectState, PlanStep

__all__ = [
    "OUTCOMES",
    "BaseTarget",
    "CausalEvent",
    "Episode",
    "EpisodeMeta",
    "ObjectState",
    "PlanStep",
    "Repair",
    "fill_nonfinite",
    "nonfinite_warning",
    "readonly",
]


def readonly(array: np.ndarray) -> np.ndarray:
    """Return ``array`` (as float64 when numeric) with its write flag cleared."""
    out = np.ascontiguousarray(array)
    out.setflags(write=False)
    return out


class Repair(NamedTuple):
    """What :func:`fill_nonfinite` did to a block of columns."""

    #: The values with their NaN and infinite samples filled (a copy).
    values: np.ndarray
    #: (K,) number of samples filled in each column.
    n_filled: np.ndarray
    #: (K,) columns without a single finite sample: left as they were.
    empty: np.ndarray


def fill_nonfinite(t: np.ndarray, values: np.ndarray, *, where: np.ndarray | None = None) -> Repair:
    """Fill the NaN and infinite samples of each column from its finite neighbours.

    The one repair both the episode reader and ``review-app import`` apply:
    each non-finite sample becomes the linear interpolation in ``t`` between
    the column's nearest finite samples before and after it (the first or
    last finite value before the first or after the last one).

    Args:
        t: (N,) increasing times of the rows.
        values: (N, K) samples, one column per signal (an (N,) array is one column).
        where: optional (N, K) mask of the entries that are samples at all
            (False: the signal was not published in that row); other entries
            are neither used nor filled.

    Returns:
        The filled copy, the count filled per column, and the columns that
        have no finite sample (nothing to fill from; left unchanged).
    """
    out = np.array(values, dtype=np.float64, copy=True)
    column = out.ndim == 1
    block = out[:, None] if column else out
    t = np.asarray(t, dtype=np.float64)
    mask = (
        np.ones(block.shape, dtype=bool)
        if where is None
        else np.asarray(where, dtype=bool).reshape(block.shape)
    )
    finite = np.isfinite(block)
    bad = mask & ~finite
    good = mask & finite
    n_filled = np.zeros(block.shape[1], dtype=np.int64)
    empty = np.zeros(block.shape[1], dtype=bool)
    for j in np.flatnonzero(bad.any(axis=0)):
        ok = good[:, j]
        if not ok.any():
            empty[j] = True
            continue
        rows = bad[:, j]
        block[rows, j] = np.interp(t[rows], t[ok], block[ok, j])
        n_filled[j] = int(rows.sum())
    return Repair(out, n_filled, empty)


def nonfinite_warning(what: str, counts: Mapping[str, int]) -> str:
    """The warning for samples :func:`fill_nonfinite` filled: ``what`` and per name how many."""
    shown = ", ".join(f"{n} ({c})" for n, c in sorted(counts.items()))
    return f"{what} that were NaN or infinite, interpolated from their neighbours: {shown}"


@dataclass(frozen=True)
class Episode:
    """One episode. Arrays are read-only; build new episodes instead of editing."""

    meta: EpisodeMeta
    #: (N,) sample times, absolute epoch seconds, strictly increasing.
    t: np.ndarray
    joint_names: tuple[str, ...]
    #: (N, J) joint positions (radians or metres), columns as ``joint_names``.
    joint_positions: np.ndarray
    #: (N, 3) base pose x, y, theta in the map frame.
    base_poses: np.ndarray
    plan: tuple[PlanStep, ...] = ()
    objects: tuple[ObjectState, ...] = ()
    causal: tuple[CausalEvent, ...] = ()
    #: Empty for logs that do not name the navigation's targets.
    base_targets: tuple[BaseTarget, ...] = ()
    #: Warnings from reading (e.g. recovered from a truncated file).
    warnings: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        n = self.t.shape[0]
        if self.joint_positions.shape != (n, len(self.joint_names)):
            raise ValueError(
                f"joint_positions must be ({n}, {len(self.joint_names)}), got {self.joint_positions.shape}"
            )
        if self.base_poses.shape != (n, 3):
            raise ValueError(f"base_poses must be ({n}, 3), got {self.base_poses.shape}")
        for name in ("t", "joint_positions", "base_poses"):
            object.__setattr__(self, name, readonly(np.asarray(getattr(self, name), dtype=np.float64)))

    @property
    def n_samples(self) -> int:
        return int(self.t.shape[0])

    @property
    def t_start(self) -> float:
        return float(self.t[0]) if self.n_samples else self.meta.start_time

    @property
    def t_stop(self) -> float:
        return float(self.t[-1]) if self.n_samples else self.meta.start_time

    @property
    def duration_s(self) -> float:
        return self.t_stop - self.t_start

    def joint(self, name: str) -> np.ndarray:
        """The (N,) column of one joint."""
        from review_app.errors import UnknownNameError

        if name not in self.joint_names:
            raise UnknownNameError("joint", name, self.joint_names)
        return self.joint_positions[:, self.joint_names.index(name)]

    def object_names(self) -> list[str]:
        """Names of the objects that occur in the episode, sorted."""
        return sorted({s.name for s in self.objects})
