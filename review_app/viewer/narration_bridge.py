"""What the app asks of the narrator, bound to one memory and one episode (no viser).

The app's narration panel, export button and ask box call these functions;
export goes through :func:`review_app.narrate.transcripts.query_transcript`, the same
call ``review-app narrate`` makes, so a download equals the CLI's bytes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from review_app.memory import ActionRecord, EndEffectorRecord, GraspRecord, MemoryReader, PlatformRecord

__all__ = ["NarrationSource", "narration_query", "narration_source", "provenance_highlight"]

LevelsTuple = tuple[int, int, int]


@dataclass(frozen=True)
class NarrationSource:
    """Narration, transcripts and answers for one episode."""

    #: (t_from, t_to, objects, (E, A, S)) -> list of narrate.Segment
    narrate: Callable[[float, float, tuple[str, ...], LevelsTuple], list]
    #: (segments, fmt, t_from, t_to, objects, levels) -> transcript bytes
    transcript: Callable[[list, str, float, float, tuple[str, ...], LevelsTuple], bytes]
    #: (question, llm) -> ask.Answer
    ask: Callable[[str, str], Any]
    #: answer -> narrate.Highlight of what its provenance rests on, or None
    answer_highlight: Callable[[Any], Any]


def narration_query(
    episode_id: str, t_from: float, t_to: float, objects: tuple[str, ...], levels: LevelsTuple
):
    """The :class:`~review_app.narrate.narrator.NarrationQuery` the app's controls describe."""
    from review_app.narrate import Levels, NarrationQuery

    return NarrationQuery(
        levels=Levels(*levels), episode_id=episode_id, t_from=t_from, t_to=t_to, objects=tuple(objects)
    )


def narration_source(memory: MemoryReader, episode_id: str) -> NarrationSource:
    """Bind the narrator and the ask feature to ``memory`` (the narrator loads the episode's own maps from it)."""
    from review_app.narrate import narrate_query, query_transcript

    def narrate(t_from: float, t_to: float, objects: tuple[str, ...], levels: LevelsTuple) -> list:
        return narrate_query(memory, narration_query(episode_id, t_from, t_to, objects, levels))

    def transcript(segments, fmt, t_from, t_to, objects, levels) -> bytes:
        query = narration_query(episode_id, t_from, t_to, objects, levels)
        return query_transcript(memory, query, fmt, segments=segments)

    from review_app.ask import ask as ask_memory

    def ask(question: str, llm: str = "none") -> Any:
        return ask_memory(memory, question, llm=llm)

    return NarrationSource(
        narrate=narrate,
        transcript=transcript,
        ask=ask,
        answer_highlight=lambda answer: provenance_highlight(memory, answer),
    )


def provenance_highlight(memory: MemoryReader, answer: Any):
    """What to light up for an answer: the records and events its provenance names.

    Platform records give the base span, end-effector records the hand and TCP
    span, grasps/releases and object states the objects; causal events widen
    the time span only. Returns a :class:`~review_app.narrate.narrator.Highlight`, or
    None when the answer rests on nothing in time.
    """
    from review_app.narrate import Highlight

    base: list[float] = []
    tcp: list[float] = []
    hand = None
    objects: list[str] = []
    for item in getattr(answer, "provenance", ()):
        if item.kind == "record":
            try:
                record = memory.record(item.id)
            except Exception:  # a record from another memory: nothing to draw
                continue
            if isinstance(record, PlatformRecord):
                base += [record.t_start, record.t_stop]
            elif isinstance(record, EndEffectorRecord):
                tcp += [record.t_start, record.t_stop]
                hand = hand or record.hand
            elif isinstance(record, GraspRecord):
                objects.append(record.object)
                hand = hand or record.hand or None
            elif isinstance(record, ActionRecord):
                base += [record.t_start, record.t_stop]
                obj = record.parameter("object")
                if obj:
                    objects.append(obj)
        elif item.kind == "object_state" and item.label:
            objects.append(item.label)
    if not (base or tcp or objects):
        return None
    return Highlight(
        base_span=(min(base), max(base)) if base else None,
        hand=hand if tcp else None,
        tcp_span=(min(tcp), max(tcp)) if tcp else None,
        objects=tuple(dict.fromkeys(objects)),
    )
