"""What the app asks of the narrator, bound to one memory and one episode (no viser).

The app's narration panel, export button and ask box call these functions;
export goes through :func:`review_app.transcripts.query_transcript`, the same
call ``review-app narrate`` makes, so a download equals the CLI's bytes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["NarrationSource", "narration_query", "narration_source"]

LevelsTuple = tuple[int, int, int]


@dataclass(frozen=True)
class NarrationSource:
    """Narration, transcripts and answers for one episode."""

    #: (t_from, t_to, objects, (E, A, S)) -> list of narrate.Segment
    narrate: Callable[[float, float, tuple[str, ...], LevelsTuple], list]
    #: (segments, fmt, t_from, t_to, objects, levels) -> transcript bytes
    transcript: Callable[[list, str, float, float, tuple[str, ...], LevelsTuple], bytes]
    #: question -> explain.Answer, or None when the ask feature is unavailable
    ask: Callable[[str], Any] | None = None


def narration_query(
    episode_id: str, t_from: float, t_to: float, objects: tuple[str, ...], levels: LevelsTuple
):
    """The :class:`~review_app.narrate.NarrationQuery` the app's controls describe."""
    from .narrate import Levels, NarrationQuery

    return NarrationQuery(
        levels=Levels(*levels), episode_id=episode_id, t_from=t_from, t_to=t_to, objects=tuple(objects)
    )


def narration_source(memory: Any, episode_id: str, kitchen: Any = None) -> NarrationSource:
    """Bind the narrator (and, when available, the ask feature) to ``memory``."""
    from .narrate import narrate_query
    from .transcripts import query_transcript

    del kitchen  # the narrator loads the episode's own maps from the memory

    def narrate(t_from: float, t_to: float, objects: tuple[str, ...], levels: LevelsTuple) -> list:
        return narrate_query(memory, narration_query(episode_id, t_from, t_to, objects, levels))

    def transcript(segments, fmt, t_from, t_to, objects, levels) -> bytes:
        query = narration_query(episode_id, t_from, t_to, objects, levels)
        return query_transcript(memory, query, fmt, segments=segments)

    ask = None
    try:
        from .explain import ask as ask_memory
    except ImportError:  # the ask feature is optional for the viewer
        ask_memory = None
    if ask_memory is not None:

        def ask(question: str) -> Any:
            return ask_memory(memory, question)

    return NarrationSource(narrate=narrate, transcript=transcript, ask=ask)
