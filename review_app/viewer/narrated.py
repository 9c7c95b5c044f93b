"""One query's narration as the panel shows it, computed once and shared read-only by every tab."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from review_app.viewer.markup import md

__all__ = ["CHOOSE", "MAX_OPTIONS", "PAGE_LINES", "Narrated"]

#: The most segments the segment dropdown lists (a search narrows them).
MAX_OPTIONS = 200
#: The segment dropdown's first option, so that any segment, the first too, can be chosen.
CHOOSE = "(choose a segment)"

#: The most segment lines the narration pane renders at once (the rest are paged out).
PAGE_LINES = 40
#: Lines kept above the current segment's, so it stays near the top of the pane while playing.
CONTEXT_LINES = 3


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

    def holds(self, index: int, t: float) -> bool:
        """Whether segment ``index``'s span holds ``t``."""
        return 0 <= index < self.starts.size and bool(self.starts[index] <= t <= self.ends[index])

    def next_after(self, t: float) -> int | None:
        """The first segment that starts after ``t``, or None."""
        k = int(np.searchsorted(self.starts, t + 1e-6, side="left"))
        return k if k < self.starts.size else None

    def last_before(self, t: float) -> int | None:
        """The last segment that starts before ``t``, or None."""
        k = int(np.searchsorted(self.starts, t - 1e-6, side="left")) - 1
        return k if k >= 0 else None

    @cached_property
    def options(self) -> tuple[str, ...]:
        """The segment dropdown's options with no search (shared by every tab showing this query)."""
        return (CHOOSE, *self.labels[:MAX_OPTIONS]) if self.labels else ()

    @cached_property
    def option_segment(self) -> dict[str, int]:
        """The segment each of :attr:`options` stands for."""
        return {label: k for k, label in enumerate(self.labels[:MAX_OPTIONS])}

    @cached_property
    def _folded(self) -> tuple[str, ...]:
        return tuple(seg.text.casefold() for seg in self.segments)

    def find(self, words: str) -> tuple[int, ...]:
        """Indices of the segments whose text holds every word of ``words`` (any case)."""
        wanted = words.casefold().split()
        return tuple(k for k, text in enumerate(self._folded) if all(w in text for w in wanted))

    def page(
        self,
        *,
        chosen: int | None,
        current: int | None,
        only: tuple[int, ...] | None = None,
        size: int = PAGE_LINES,
    ) -> str:
        """At most ``size`` lines of the pane, from a few above the current (else the chosen) segment.

        ``only`` limits the lines to those segments (a search's matches). A line above
        the list says which of how many are shown when not all are.
        """
        shown = range(len(self.lines)) if only is None else only
        n = len(shown)
        focus = current if current is not None else chosen
        at = 0
        if focus is not None and n:
            at = int(np.searchsorted(np.asarray(shown), focus))
        first = max(0, at - CONTEXT_LINES)
        picked = shown[first : first + size]
        lines = [self._line(k, chosen=chosen, current=current) for k in picked]
        if n > len(picked):
            lines.insert(0, f"_segments {first + 1}–{first + len(picked)} of {n:,} shown_\n")
        return "\n".join(lines)

    def _line(self, k: int, *, chosen: int | None, current: int | None) -> str:
        if k == current:
            return f"- ▶ **`{self.whens[k]}` {self.texts_md[k]}**"
        if k == chosen:
            return f"- ◆ _`{self.whens[k]}` {self.texts_md[k]}_"
        return self.lines[k]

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
