"""The narration an export or a clip carries: an episode's segments in a window, and clip cues.

Segments come from :func:`review_app.narrate.narrate_query` for one episode and a
time window. A clip shows each segment as a subtitle cue counted from the clip's
start, cut to the clip, and shown at least :data:`review_app.narrate.MIN_CUE_S`
(a grasp is an instant); the ``.srt`` beside the clip is the narrator's own
SubRip export of the same cut segments, so the two agree to the millisecond.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from review_app.narrate import MIN_CUE_S, Levels, NarrationQuery, Segment, narrate_query, render_transcript

__all__ = ["Cue", "clip_cues", "clip_segments", "clip_srt", "episode_segments", "levels_text"]


def levels_text(levels: Levels) -> str:
    """``E3 A2 S2``: the levels as people read them."""
    return f"E{levels.semantic} A{levels.abstraction} S{levels.specificity}"


def episode_segments(
    memory: Any,
    episode_id: str,
    levels: Levels,
    *,
    t_from: float | None = None,
    t_to: float | None = None,
    lang: str = "en",
    templates_dir: Path | None = None,
    maps_dir: Path | None = None,
) -> list[Segment]:
    """The narration of ``episode_id`` at ``levels`` overlapping ``[t_from, t_to]`` (empty: none there).

    A segment that only touches the window's end, or ended before its start, is left out.
    """
    if not memory.query(episode_id=episode_id, t_from=t_from, t_to=t_to):
        return []
    query = NarrationQuery(levels=levels, episode_id=episode_id, t_from=t_from, t_to=t_to)
    segments = narrate_query(memory, query, lang=lang, templates_dir=templates_dir, maps_dir=maps_dir)
    lo = float("-inf") if t_from is None else t_from
    hi = float("inf") if t_to is None else t_to
    return [
        s
        for s in segments
        if (s.t_start < hi or s.t_start == s.t_stop == hi == lo)
        and (s.t_stop > lo or s.t_start == s.t_stop == lo)
    ]


@dataclass(frozen=True)
class Cue:
    """A subtitle: seconds from the clip's start, and the text."""

    index: int
    start_s: float
    stop_s: float
    text: str


def clip_segments(segments: list[Segment], t_from: float, t_to: float) -> list[Segment]:
    """``segments`` cut to ``[t_from, t_to]`` (their start and stop clamped to it)."""
    return [
        dataclasses.replace(s, t_start=max(s.t_start, t_from), t_stop=min(max(s.t_stop, t_from), t_to))
        for s in segments
    ]


def clip_cues(segments: list[Segment], t_from: float, t_to: float) -> list[Cue]:
    """The cues of ``segments`` in a clip of ``[t_from, t_to]``, numbered from 1, in time order."""
    cues = []
    for i, s in enumerate(clip_segments(segments, t_from, t_to)):
        start = max(0.0, s.t_start - t_from)
        stop = max(s.t_stop - t_from, start + MIN_CUE_S)
        cues.append(Cue(i + 1, start, stop, s.text))
    return cues


def clip_srt(segments: list[Segment], t_from: float, t_to: float) -> bytes:
    """The clip's SubRip file: the narrator's srt export of the cut segments, timed from ``t_from``."""
    return render_transcript(clip_segments(segments, t_from, t_to), "srt", episode_start=t_from)
