"""One query's narration as the panel shows it, computed once and shared read-only by every tab."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from review_app.viewer.markup import md

__all__ = ["Narrated"]


def _segment_label(k: int, seg, t_start: float) -> str:
    text = seg.text if len(seg.text) <= 70 else seg.text[:69] + "…"
    return f"{k + 1}. {seg.t_start - t_start:.1f} s · {text}"


@dataclass(frozen=True)
class Narrated:
    """One query's narration, shared read-only by every tab that shows it."""

    segments: tuple
    #: The segment dropdown's options.
    labels: tuple[str, ...]
    #: Each segment's start as the narration panel shows it, its text escaped for markdown,
    #: and its line in the panel when it is neither current nor chosen.
    whens: tuple[str, ...]
    texts_md: tuple[str, ...]
    lines: tuple[str, ...]
    #: Spans under which the playhead counts as inside a segment (epoch s).
    starts: np.ndarray
    ends: np.ndarray
    status: str

    @classmethod
    def of(cls, segments, levels: tuple[int, int, int], t_start: float) -> Narrated:
        starts = np.array([seg.t_start for seg in segments], dtype=float)
        ends = np.array([max(seg.t_stop, seg.t_start + 0.05) for seg in segments], dtype=float)
        starts.setflags(write=False)
        ends.setflags(write=False)
        whens = tuple(f"{seg.t_start - t_start:6.1f} s" for seg in segments)
        texts_md = tuple(md(seg.text) for seg in segments)
        return cls(
            segments=tuple(segments),
            labels=tuple(_segment_label(k, seg, t_start) for k, seg in enumerate(segments)),
            whens=whens,
            texts_md=texts_md,
            lines=tuple(f"- `{when}` {text}" for when, text in zip(whens, texts_md, strict=True)),
            starts=starts,
            ends=ends,
            status=f"E={levels[0]} A={levels[1]} S={levels[2]} · {len(segments)} segments",
        )

    def segment_at(self, t: float) -> int | None:
        """Index of the last segment whose span holds ``t``, or None."""
        inside = np.flatnonzero((self.starts <= t) & (t <= self.ends))
        return int(inside[-1]) if inside.size else None

    def markdown(self, *, chosen: int | None, current: int | None) -> str:
        """The panel's text: every segment's line, the chosen one and the current one marked."""
        lines = list(self.lines)
        if chosen is not None and chosen < len(lines):
            lines[chosen] = f"- ◆ _`{self.whens[chosen]}` {self.texts_md[chosen]}_"
        if current is not None and current < len(lines):
            lines[current] = f"- ▶ **`{self.whens[current]}` {self.texts_md[current]}**"
        return "\n".join(lines)


#: What a tab shows before its first narration, after it closes, or when narrating failed.
NOTHING_NARRATED = Narrated((), (), (), (), (), np.zeros(0), np.zeros(0), "")
