"""Text burnt into clip frames: the narration's cues at the bottom, a title and clock at the top.

Drawn with Pillow's bundled scalable font (no system fonts needed). A cue's
overlay is drawn once and blended into every frame that shows it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from review_app.errors import ReviewAppError
from review_app.share.narration import Cue

__all__ = ["Overlay", "SubtitleDrawer", "scalable_font", "wrap_text"]

#: The most cues shown at once (the newest), and lines per cue.
MAX_CUES = 2
MAX_LINES = 3


def scalable_font(size: int) -> ImageFont.FreeTypeFont:
    """Pillow's bundled scalable font at ``size`` pixels."""
    font = ImageFont.load_default(size=size)
    if not isinstance(font, ImageFont.FreeTypeFont):
        raise ReviewAppError(
            "this Pillow has no FreeType support, so it cannot draw subtitles: reinstall pillow"
        )
    return font


def wrap_text(text: str, font: ImageFont.FreeTypeFont, width_px: float) -> list[str]:
    """``text`` broken at spaces into lines no wider than ``width_px`` (a long word gets its own line)."""
    lines: list[str] = []
    line = ""
    for word in text.split():
        trial = f"{line} {word}" if line else word
        if line and font.getlength(trial) > width_px:
            lines.append(line)
            line = word
        else:
            line = trial
    if line:
        lines.append(line)
    return lines


class Overlay:
    """An RGBA band to blend into frames at rows ``top`` to ``top + height``."""

    def __init__(self, rgba: np.ndarray, top: int) -> None:
        self.top = top
        self.rgb = rgba[:, :, :3].astype(np.float32)
        self.alpha = rgba[:, :, 3:4].astype(np.float32) / 255.0
        rows = np.flatnonzero(self.alpha[:, :, 0].max(axis=1) > 0)
        self.first, self.last = (int(rows[0]), int(rows[-1]) + 1) if rows.size else (0, 0)

    def blend(self, frame: np.ndarray) -> None:
        """Blend into ``frame`` (H, W, 3) uint8, in place."""
        if self.last <= self.first:
            return
        a, b = self.first, self.last
        region = frame[self.top + a : self.top + b]
        alpha = self.alpha[a:b]
        region[:] = (region * (1.0 - alpha) + self.rgb[a:b] * alpha).astype(np.uint8)


class SubtitleDrawer:
    """Draws cues and the header for frames of ``width`` x ``height`` pixels."""

    def __init__(self, width: int, height: int) -> None:
        self.width = width
        self.height = height
        self.font = scalable_font(max(12, round(height / 24)))
        self.small = scalable_font(max(10, round(height / 34)))
        self.line_px = round(self.font.size * 1.25)
        self._cues: dict[tuple[Cue, ...], Overlay] = {}

    def cue_overlay(self, cues: tuple[Cue, ...]) -> Overlay:
        """The bottom band showing ``cues`` (oldest first), each on up to :data:`MAX_LINES` lines."""
        cached = self._cues.get(cues)
        if cached is None:
            cached = self._cues[cues] = self._draw_cues(cues)
        return cached

    def _draw_cues(self, cues: tuple[Cue, ...]) -> Overlay:
        margin = round(self.width * 0.04)
        lines: list[str] = []
        for cue in cues[-MAX_CUES:]:
            wrapped = wrap_text(cue.text, self.font, self.width - 2 * margin - 16)
            if len(wrapped) > MAX_LINES:
                wrapped = wrapped[: MAX_LINES - 1] + [_ellipsized(" ".join(wrapped[MAX_LINES - 1 :]), self)]
            lines += wrapped
        band_h = self.line_px * len(lines) + 16
        top = self.height - band_h - round(self.height * 0.03)
        image = Image.new("RGBA", (self.width, band_h + 4), (0, 0, 0, 0))
        draw = ImageDraw.Draw(image)
        widest = max((self.font.getlength(line) for line in lines), default=0)
        x0 = round((self.width - widest) / 2) - 8
        draw.rounded_rectangle((x0, 0, x0 + widest + 16, band_h), radius=6, fill=(0, 0, 0, 165))
        for k, line in enumerate(lines):
            x = round((self.width - self.font.getlength(line)) / 2)
            draw.text((x, 8 + k * self.line_px), line, font=self.font, fill=(255, 255, 255, 255))
        return Overlay(np.asarray(image), top)

    def header_overlay(self, left: str, right: str) -> Overlay:
        """The top line: ``left`` (title, levels) and ``right`` (the clock)."""
        h = round(self.small.size * 1.6)
        image = Image.new("RGBA", (self.width, h), (0, 0, 0, 0))
        draw = ImageDraw.Draw(image)
        draw.rectangle((0, 0, self.width, h), fill=(255, 255, 255, 150))
        pad = round(self.small.size * 0.5)
        draw.text((pad, pad // 2), left, font=self.small, fill=(30, 30, 30, 255))
        draw.text(
            (self.width - pad - self.small.getlength(right), pad // 2),
            right,
            font=self.small,
            fill=(30, 30, 30, 255),
        )
        return Overlay(np.asarray(image), 0)

    def draw(self, frame: np.ndarray, cues: Sequence[Cue], *, header: tuple[str, str] | None = None) -> None:
        """Burn the ``cues`` shown now and the header into ``frame``, in place."""
        if header is not None:
            self.header_overlay(*header).blend(frame)
        if cues:
            self.cue_overlay(tuple(cues)).blend(frame)


def _ellipsized(text: str, drawer: SubtitleDrawer) -> str:
    limit = drawer.width * 0.92 - 16 - drawer.font.getlength("...")
    while text and drawer.font.getlength(text) > limit:
        text = text[: max(0, len(text) - 4)].rstrip()
    return text + "..."
