"""What the stages above the memory read of it: the :class:`MemoryReader` protocol.

Narration, spatial descriptions, questions and the viewer only read the memory;
they take a :class:`MemoryReader`, which :class:`~review_app.memory.Memory`
is, and so is any stand-in with these methods (a test's memory of a few states).
Writing (ingest, remove) and opening files stay with the store and the commands.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Sequence
from typing import TYPE_CHECKING, Protocol

from review_app.episode import EpisodeMeta, ObjectState

from .records import Record

if TYPE_CHECKING:
    from .store import EpisodeInfo, Memory, StoredCausalEvent

__all__ = ["MemoryReader"]


class MemoryReader(Protocol):
    """The memory's queries, as :class:`~review_app.memory.Memory` answers them."""

    def episodes(self) -> list[EpisodeInfo]:
        """Every stored episode, by start time."""
        ...

    def episode_meta(self, episode_id: str) -> EpisodeMeta:
        """The metadata the episode was stored with."""
        ...

    def query(
        self,
        *,
        day: dt.date | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
        objects: Sequence[str] = (),
        types: Sequence[str] = (),
    ) -> list[Record]:
        """Records matching every given filter, in time order, each with its id."""
        ...

    def record(self, record_id: int) -> Record:
        """One record by id."""
        ...

    def object_names(self) -> list[str]:
        """Every object the memory knows: from records and from object states."""
        ...

    def object_states(
        self,
        *,
        name: str | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
    ) -> list[ObjectState]:
        """Instances of the dynamic objects map, in time order."""
        ...

    def causal_events(
        self,
        *,
        day: dt.date | None = None,
        t_from: float | None = None,
        t_to: float | None = None,
        episode_id: str | None = None,
    ) -> list[StoredCausalEvent]:
        """Causal-log entries in time order, each with its id."""
        ...


if TYPE_CHECKING:

    def _memory_is_a_reader(memory: Memory) -> MemoryReader:
        return memory  # mypy checks that the store answers every query of the protocol
